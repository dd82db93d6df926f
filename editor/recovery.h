#pragma once

#include <QDateTime>
#include <QList>
#include <QString>

namespace mpml3d::editor {

/// Unsaved text kept on disk so that a crash loses nothing: one file per open document in
/// a recovery folder, written atomically (QSaveFile) by the autosave and removed when the
/// document is saved or closed on purpose. At start the IDE offers what it finds.
class RecoveryStore
{
public:
    /// `folder` empty: the per-user folder (QStandardPaths::AppLocalDataLocation/recovery).
    explicit RecoveryStore(QString folder = {});

    struct Entry
    {
        QString id;   ///< names the recovery file
        QString path; ///< the document's file; empty for an untitled one
        QString text; ///< the unsaved text
        QDateTime written;
    };

    /// Writes (replaces) the entry for `id`; false with the reason in `error`.
    bool write(const QString &id, const QString &path, const QString &text,
               QString *error = nullptr) const;
    void remove(const QString &id) const;
    /// Every entry there is, newest first; unreadable files are skipped.
    QList<Entry> entries() const;

    /// A fresh id for a document opened in this process.
    static QString newId();
    const QString &folder() const { return m_folder; }

private:
    QString fileOf(const QString &id) const;
    QString m_folder;
};

} // namespace mpml3d::editor
