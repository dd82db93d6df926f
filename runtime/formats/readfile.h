#pragma once

#include <QByteArray>
#include <QString>

#include <functional>

/// Reading whole files with a size limit that holds for any kind of file: a regular file,
/// a pipe, a FIFO, a device such as /dev/zero or a symlink to one. `QFile::size()` is 0 for
/// those, so a check of the size alone lets an endless stream be read until memory runs
/// out. Every reader of the project (scripts, input files, characters, catalogs, models,
/// meshes, animations, imported files) reads through this.
namespace mpml3d::formats {

struct FileRead
{
    enum class Status {
        Ok,         ///< `bytes` holds the whole file
        CannotOpen, ///< it does not exist, is a folder or is not readable (`error` says why)
        TooLarge,   ///< more than `maxBytes` bytes (or an endless stream); `bytes` is empty
        ReadError,  ///< reading failed part way (`error` says why); `bytes` is empty
    };
    Status status = Status::CannotOpen;
    QByteArray bytes;
    QString error; ///< the system's reason for CannotOpen and ReadError

    bool ok() const { return status == Status::Ok; }
};

/// Reads the file at `path`, at most `maxBytes` + 1 bytes of it whatever its size() says: a
/// file with more than `maxBytes` is TooLarge. Memory stays within about `maxBytes` (for a
/// regular file, about its size). Blocks while a pipe or FIFO has no data, as a read does.
FileRead readFileBounded(const QString &path, qint64 maxBytes);

/// Reads as readFileBounded() does, but hands the bytes to `consume` as they are read, a
/// chunk of at most `chunkBytes` at a time (in order; a chunk is valid during the call
/// only), rather than keeping them: `bytes` stays empty, and memory stays within a chunk
/// whatever the file's size. `sizeHint` receives the file's size() before the first
/// chunk (0 for streams). `consume` sees at most `maxBytes` bytes; a file with more is
/// TooLarge (what `consume` saw of it then does not count), as is a regular file whose
/// size() says so before anything is read.
FileRead readFileChunked(const QString &path, qint64 maxBytes, qint64 chunkBytes,
                         const std::function<void(qint64 sizeHint)> &sizeHint,
                         const std::function<void(QByteArrayView chunk)> &consume);

/// The usual message for a TooLarge result: "the file is larger than N MiB (or does not
/// end); ..." with what to do about it.
QString tooLargeMessage(qint64 maxBytes);

} // namespace mpml3d::formats
