#pragma once

#include "player/speechtrack.h"

#include <QString>

namespace mpml3d::cli {

/// Writes the first `seconds` of `track` to the WAVE file `path` (22050 Hz mono, 16 bit;
/// `run --wav`, `render --wav`). False after writing to stderr why not.
bool writeSpeechTrack(const player::SpeechTrack &track, double seconds, const QString &path,
                      const char *command);

} // namespace mpml3d::cli
