#pragma once

#include <QDateTime>
#include <QList>
#include <QMap>
#include <QString>

#include <map>
#include <memory>

class QLockFile;

namespace mpml3d::editor {

/// Unsaved text kept on disk so that a crash loses nothing: one file per open document in
/// a recovery folder, written atomically (QSaveFile) by the autosave and removed when the
/// document is saved or closed on purpose. At start the IDE offers what it finds.
///
/// Several IDEs may share the folder: each entry belongs to the process that wrote it,
/// through a lock file next to it (QLockFile, with that process's PID). entries() offers
/// only those whose process is gone (crashed, killed, or ended with the text unsaved),
/// never the live work of another instance; an entry it offers is then locked by this
/// store, so that a third instance does not offer it too.
class RecoveryStore
{
public:
    /// `folder` empty: the per-user folder (QStandardPaths::AppLocalDataLocation/recovery).
    explicit RecoveryStore(QString folder = {});
    /// Releases every lock: what is still here is then "ended without saving" for the
    /// next start.
    ~RecoveryStore();
    RecoveryStore(const RecoveryStore &) = delete;
    RecoveryStore &operator=(const RecoveryStore &) = delete;

    struct Entry
    {
        QString id;   ///< names the recovery file
        QString path; ///< the document's file; empty for an untitled one
        QString text; ///< the unsaved text
        /// Files saved with the document (a catalog's animation files): the unsaved text of
        /// each, by absolute path.
        QMap<QString, QString> files;
        QDateTime written;
    };

    /// Writes (replaces) the entry for `id`, which this process owns from then on; false
    /// with the reason in `error` (also when another live process owns `id`).
    bool write(const QString &id, const QString &path, const QString &text,
               QString *error = nullptr);
    /// The same, with the unsaved text of the files saved with the document (Entry::files).
    bool write(const QString &id, const QString &path, const QString &text,
               const QMap<QString, QString> &files, QString *error = nullptr);
    /// Deletes the entry (one of ours, or one entries() offered) and its lock.
    void remove(const QString &id);
    /// Gives an entry that entries() offered back, unchanged: the next start offers it again.
    void release(const QString &id);
    /// The entries whose owner is no longer running (and those of ours offered before),
    /// newest first; unreadable files are skipped. Two entries for the same file are both
    /// listed.
    QList<Entry> entries();

    /// A fresh id for a document opened in this process.
    static QString newId();
    const QString &folder() const { return m_folder; }

private:
    QString fileOf(const QString &id) const;
    QString lockOf(const QString &id) const;
    /// Takes the lock of `id` unless a live process holds it.
    bool lock(const QString &id);

    QString m_folder;
    struct Held
    {
        std::unique_ptr<QLockFile> lock;
        bool ours = false; ///< written by this process (never offered), else offered
    };
    /// The entries this process holds: those it writes and those entries() offered.
    std::map<QString, Held> m_held;
};

} // namespace mpml3d::editor
