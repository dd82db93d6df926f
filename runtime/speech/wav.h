#pragma once

#include <QString>

#include <cstdint>
#include <vector>

namespace mpml3d::speech {

/// Writes `samples` (mono, 16 bit) as a RIFF WAVE file at `sampleRate`, atomically (the
/// file is whole or not there: QSaveFile). False, with `error` saying why, on failure.
bool writeWav(const QString &path, const std::vector<int16_t> &samples, int sampleRate,
              QString *error = nullptr);

/// A mono 16-bit WAVE file as writeWav() writes it: its samples and rate. `ok` false (and
/// `error` set) when the file cannot be read or is not such a file.
struct WavFile
{
    bool ok = false;
    QString error;
    int sampleRate = 0;
    std::vector<int16_t> samples;
};
WavFile readWav(const QString &path);

} // namespace mpml3d::speech
