#include "readfile.h"

#include <QFile>

#include <algorithm>

namespace mpml3d::formats {

namespace {

/// Opens `f` for reading and refuses a file whose size already says it is above
/// `maxBytes`; false with `r` saying why. size() is a hint only: exact for regular files,
/// 0 for streams and devices.
bool openBounded(QFile &f, qint64 maxBytes, FileRead &r, qint64 &hint)
{
    if (!f.open(QIODevice::ReadOnly | QIODevice::Unbuffered)) {
        r.error = f.errorString();
        return false;
    }
    hint = f.size();
    if (hint > maxBytes) {
        r.status = FileRead::Status::TooLarge;
        return false;
    }
    return true;
}

} // namespace

FileRead readFileBounded(const QString &path, qint64 maxBytes)
{
    FileRead r;
    QFile f(path);
    qint64 hint = 0;
    if (!openBounded(f, maxBytes, r, hint)) return r;
    // Chunks grow with what was read; the first is the whole regular file and one byte more,
    // so that its end shows without a second allocation.
    QByteArray &out = r.bytes;
    qint64 chunk = hint > 0 ? hint + 1 : qint64(64) << 10;
    for (;;) {
        const qint64 have = out.size();
        const qint64 room = maxBytes + 1 - have;
        if (room <= 0) break;
        // After a short read (most likely the end) a small buffer probes for more.
        char probe[4096];
        const bool small = chunk == 0;
        const qint64 asked = std::min(small ? qint64(sizeof probe) : chunk, room);
        if (!small) out.resize(qsizetype(have + asked));
        const qint64 n = small ? f.read(probe, asked) : f.read(out.data() + have, asked);
        if (n < 0) {
            r.status = FileRead::Status::ReadError;
            r.error = f.errorString();
            r.bytes = {};
            return r;
        }
        if (small)
            out.append(probe, qsizetype(n));
        else
            out.resize(qsizetype(have + n));
        if (n == 0) break;
        chunk = n < asked ? 0 : std::clamp<qint64>(have + n, qint64(64) << 10, qint64(16) << 20);
    }
    if (out.size() > maxBytes) {
        r.status = FileRead::Status::TooLarge;
        r.bytes = {};
        return r;
    }
    r.status = FileRead::Status::Ok;
    return r;
}

FileRead readFileChunked(const QString &path, qint64 maxBytes, qint64 chunkBytes,
                         const std::function<void(qint64 sizeHint)> &sizeHint,
                         const std::function<void(QByteArrayView chunk)> &consume)
{
    FileRead r;
    QFile f(path);
    qint64 hint = 0;
    if (!openBounded(f, maxBytes, r, hint)) return r;
    sizeHint(hint);
    QByteArray buffer(qsizetype(std::clamp<qint64>(chunkBytes, 1, maxBytes + 1)),
                      Qt::Uninitialized);
    qint64 total = 0;
    for (;;) {
        const qint64 n = f.read(buffer.data(), buffer.size());
        if (n < 0) {
            r.status = FileRead::Status::ReadError;
            r.error = f.errorString();
            return r;
        }
        if (n == 0) break;
        if (n > maxBytes - total) {
            r.status = FileRead::Status::TooLarge;
            return r;
        }
        total += n;
        consume(QByteArrayView(buffer.constData(), qsizetype(n)));
    }
    r.status = FileRead::Status::Ok;
    return r;
}

QString tooLargeMessage(qint64 maxBytes)
{
    return QStringLiteral("the file is larger than %1 MiB, or does not end (a device or an endless "
                          "stream); give a smaller regular file")
        .arg(maxBytes >> 20);
}

} // namespace mpml3d::formats
