#include "wav.h"

#include <QFile>
#include <QSaveFile>
#include <QtEndian>

#include <cstring>

namespace mpml3d::speech {

namespace {

void put32(QByteArray &b, quint32 v)
{
    char c[4];
    qToLittleEndian(v, c);
    b.append(c, 4);
}

void put16(QByteArray &b, quint16 v)
{
    char c[2];
    qToLittleEndian(v, c);
    b.append(c, 2);
}

} // namespace

bool writeWav(const QString &path, const std::vector<int16_t> &samples, int sampleRate,
              QString *error)
{
    const auto fail = [&](const QString &why) {
        if (error) *error = QStringLiteral("cannot write %1: %2").arg(path, why);
        return false;
    };
    const quint64 dataBytes = quint64(samples.size()) * 2;
    if (dataBytes > 0xffffffffull - 36) return fail(QStringLiteral("the track is over 4 GiB"));
    QByteArray header;
    header.append("RIFF", 4);
    put32(header, quint32(36 + dataBytes));
    header.append("WAVEfmt ", 8);
    put32(header, 16);
    put16(header, 1); // PCM
    put16(header, 1); // mono
    put32(header, quint32(sampleRate));
    put32(header, quint32(sampleRate) * 2);
    put16(header, 2);
    put16(header, 16);
    header.append("data", 4);
    put32(header, quint32(dataBytes));
    QSaveFile file(path);
    if (!file.open(QIODevice::WriteOnly)) return fail(file.errorString());
    file.write(header);
    std::vector<char> le(static_cast<size_t>(dataBytes));
    for (size_t i = 0; i < samples.size(); ++i)
        qToLittleEndian(quint16(samples[i]), le.data() + 2 * i);
    if (!le.empty()) file.write(le.data(), qint64(le.size()));
    if (!file.commit()) return fail(file.errorString());
    return true;
}

WavFile readWav(const QString &path)
{
    WavFile w;
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly)) {
        w.error = file.errorString();
        return w;
    }
    const QByteArray b = file.readAll();
    const auto u16 = [&](qsizetype at) { return qFromLittleEndian<quint16>(b.constData() + at); };
    const auto u32 = [&](qsizetype at) { return qFromLittleEndian<quint32>(b.constData() + at); };
    if (b.size() < 12 || !b.startsWith("RIFF") || b.mid(8, 4) != "WAVE") {
        w.error = QStringLiteral("not a RIFF WAVE file");
        return w;
    }
    bool format = false;
    for (qsizetype at = 12; at + 8 <= b.size();) {
        const QByteArray id = b.mid(at, 4);
        const qsizetype size = qsizetype(u32(at + 4));
        const qsizetype body = at + 8;
        if (size < 0 || body + size > b.size()) break;
        if (id == "fmt " && size >= 16) {
            if (u16(body) != 1 || u16(body + 2) != 1 || u16(body + 14) != 16) {
                w.error = QStringLiteral("not mono 16-bit PCM");
                return w;
            }
            w.sampleRate = int(u32(body + 4));
            format = true;
        } else if (id == "data" && format) {
            w.samples.resize(size_t(size / 2));
            for (size_t i = 0; i < w.samples.size(); ++i)
                w.samples[i] = qint16(u16(body + qsizetype(2 * i)));
            w.ok = true;
            return w;
        }
        at = body + size + (size & 1);
    }
    w.error = QStringLiteral("no format or data chunk");
    return w;
}

} // namespace mpml3d::speech
