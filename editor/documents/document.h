#pragma once

#include "documents/textdocument.h"

#include <QByteArray>
#include <QFileSystemWatcher>
#include <QMap>
#include <QTimer>

#include <memory>

namespace mpml3d::editor {
class RecoveryStore;
struct Validation;
} // namespace mpml3d::editor

namespace mpml3d::studio {

/// Files that are saved, recovered and reloaded with a document's own: a gesture catalog's
/// animation files, whose phases its CatalogDocument edits on the document's undo stack.
/// The document asks its companion (Document::setCompanion) at each of those moments.
class DocumentCompanion
{
public:
    virtual ~DocumentCompanion() = default;
    /// Whether any of the files has text that is not on disk.
    virtual bool hasUnsavedFiles() const = 0;
    /// Writes every file with unsaved text, each atomically (QSaveFile). False when one or
    /// more could not be written, with one line per such file (its path and why) in `error`:
    /// those keep their text and stay unsaved; the others are saved.
    virtual bool saveFiles(QString *error) = 0;
    /// The unsaved text of each file, by absolute path: what the recovery entry keeps.
    virtual QMap<QString, QString> unsavedFiles() const = 0;
    /// Reads the files from disk again (the user chose to reload after a change on disk):
    /// those that changed there, and those without unsaved text; unsaved text of a file
    /// that did not change on disk stays.
    virtual void reloadFiles() = 0;
    /// The user keeps the text over a change on disk: files changed there stay unsaved.
    virtual void keepFiles() = 0;
    /// The files (absolute paths) changed on disk while their text here is unsaved, that
    /// neither reloadFiles() nor keepFiles() answered yet: what the question names.
    virtual QStringList changedOnDiskFiles() const { return {}; }
};

/// A text document that owns its file: the path, the bytes last read or written, atomic
/// saves, the recovery entry of its unsaved text, the watch for changes by other programs
/// and the latest check result. GUI-free: views (the script editor) mirror it.
///
/// A file that is not UTF-8 text (a NUL byte, a sequence that does not decode and encode
/// back to the same bytes) loads read-only: the text shows what decodes (NULs as U+2400),
/// readOnlyReason() says why, and nothing ever writes it back (save, save as, autosave).
///
/// Modified means the undo stack is away from its clean index (saved or loaded text);
/// hasUnsavedChanges() also counts a text the user kept over a change on disk.
class Document : public TextDocument
{
    Q_OBJECT

public:
    /// `recovery` (not owned) keeps the unsaved text; it must outlive the document.
    explicit Document(editor::RecoveryStore *recovery, QObject *parent = nullptr);
    ~Document() override;

    /// Reads a file; false with the reason in `error` (and the document as it was).
    bool load(const QString &path, QString *error);
    /// Writes the text to path() (or `path`, which becomes the document's) through
    /// QSaveFile; false with the reason in `error`, and the file on disk as it was. Refused
    /// for a read-only document.
    bool save(QString *error);
    bool saveAs(const QString &path, QString *error);
    /// Re-reads the file (after changedOnDisk(), if the user chooses so) and forgets the
    /// recovery entry.
    bool reload(QString *error);
    /// Sets `text` as unsaved edits over `path` (empty: untitled): recovering after a crash.
    void restore(const QString &path, const QString &text);

    /// The file's absolute path; empty while untitled.
    const QString &path() const { return m_path; }
    /// The file name (untitled.mpml3d without one), without the modified marker.
    QString displayName() const;
    /// displayName() with `*` while there are unsaved changes.
    QString title() const;
    /// Why the document is read-only (its file is not UTF-8 text); empty while editable.
    const QString &readOnlyReason() const { return m_readOnlyReason; }
    bool isReadOnly() const { return !m_readOnlyReason.isEmpty(); }

    /// The undo stack is away from its clean index.
    bool isModified() const;
    /// Saved (false: the undo stack's current index becomes the clean one) or not.
    void setModified(bool modified);
    /// The text differs from the file: modified, or kept over a change on disk, or a
    /// companion's file has unsaved text.
    bool hasUnsavedChanges() const
    {
        return isModified() || m_diverged || (m_companion && m_companion->hasUnsavedFiles());
    }
    /// The text no longer matches the file (the user kept it over a change on disk).
    void markUnsaved();

    /// The files saved, recovered and reloaded with this one (not owned; null: none). Its
    /// save() writes them first, then its own file; the recovery entry holds their unsaved
    /// text; reload() reads them again, markUnsaved() keeps them.
    void setCompanion(DocumentCompanion *companion) { m_companion = companion; }
    DocumentCompanion *companion() const { return m_companion; }
    /// What a change on disk (changedOnDisk()) is about: the document's own file when it
    /// holds other bytes than those last read or written, then the companion's files changed
    /// there (DocumentCompanion::changedOnDiskFiles()); absolute paths.
    QStringList changedOnDiskFiles() const;
    /// A companion's text changed: the title and the autosave follow.
    void companionEdited();
    /// A companion's file changed on disk while its text here is unsaved: changedOnDisk(),
    /// so that the views ask, as for the document's own file, whether to reload.
    void companionChangedOnDisk();

    /// The recovery entry; removed when the document is saved or closed on purpose.
    const QString &recoveryId() const { return m_recoveryId; }
    /// How soon after the first unsaved edit the recovery entry is written (0.5 to 15 s).
    void setAutosaveDelay(int milliseconds);
    int autosaveDelay() const { return m_autosaveDelay; }
    /// Writes the recovery entry now if there are unsaved edits (removes it if none).
    void autosaveNow();
    /// Forgets the recovery entry (the user closed the document without saving).
    void discardRecovery();

    /// The newest check result: of the current text, or of an older one while a check runs.
    std::shared_ptr<const editor::Validation> lastCheck() const { return m_check; }
    /// Whether lastCheck() belongs to the text as it is now.
    virtual bool checkCurrent() const;

Q_SIGNALS:
    /// The file behind the document changed by another program (its bytes differ from
    /// those last read or written). Whether to reload is the views' question.
    void changedOnDisk();
    /// path(), the modified state or the unsaved state changed: the title to show.
    void titleChanged();
    /// path() is another file now (after reset(), when the text is the new file's too).
    void pathChanged();
    /// The document became read-only or editable (readOnlyReason()).
    void readOnlyChanged();
    /// The text was written to `path` (save, save as): whoever reads that file (the
    /// resource cache) reads it again.
    void saved(const QString &path);
    /// A new check result (lastCheck()).
    void checked(const std::shared_ptr<const mpml3d::editor::Validation> &check);

protected:
    void setCheck(std::shared_ptr<const editor::Validation> check);

private:
    void setReadOnlyReason(const QString &reason);
    void setPath(const QString &absolute);
    void watch();
    void onEdited();
    QByteArray currentBytes() const;

    editor::RecoveryStore *m_recovery;
    QString m_path, m_recoveryId, m_readOnlyReason;
    QByteArray m_diskBytes; ///< what the file held when we last read or wrote it
    bool m_bom = false;     ///< the file starts with a UTF-8 byte order mark (kept on save)
    bool m_diverged = false;
    QTimer m_autosave; ///< runs from the first unsaved edit since the last recovery write
    int m_autosaveDelay = 2000;
    QFileSystemWatcher m_watcher;
    std::shared_ptr<const editor::Validation> m_check;
    DocumentCompanion *m_companion = nullptr;
};

} // namespace mpml3d::studio
