#pragma once

#include "documents/livevalidator.h"

#include <Qsci/qsciscintilla.h>

#include <QFileSystemWatcher>
#include <QTimer>

#include <memory>

class QLabel;
class QsciLexerXML;

namespace mpml3d::editor {

class RecoveryStore;

/// One open document: an MPML3D script (or a gesture catalog, any XML) in a QScintilla
/// editor with XML highlighting, colouring inside command text, folding, validation while
/// typing (squiggles, gutter markers, hover text), completion and hover docs. The file
/// behind it is written atomically (QSaveFile: a failed save leaves the old file as it
/// was); unsaved text goes to the recovery store at most the autosave delay after the first
/// unsaved edit, however long the typing goes on; a change of the file by another program
/// is reported by changedOnDisk(). A file that is not UTF-8 text opens read-only, with a
/// banner that says why, and is never written back.
class ScriptEditor : public QsciScintilla
{
    Q_OBJECT

public:
    explicit ScriptEditor(RecoveryStore *recovery, QWidget *parent = nullptr);
    ~ScriptEditor() override;

    /// Reads a file; false with the reason in `error`. A file the editor cannot hold byte
    /// for byte (a NUL byte, a sequence that is not UTF-8) loads read-only: its text is
    /// shown with replacement characters, readOnlyReason() and the banner say why.
    bool load(const QString &path, QString *error);
    /// Writes the text to path() (or `path`, which becomes the document's); false with the
    /// reason in `error`, and the file on disk is as it was. Refused for a document that
    /// is read-only because it is not text: what it shows is not what the file holds.
    bool save(QString *error);
    bool saveAs(const QString &path, QString *error);
    /// Re-reads the file from disk (after changedOnDisk, if the user chooses so).
    bool reload(QString *error);
    QString path() const { return m_path; }
    /// Why the document is read-only (its file is not UTF-8 text: where and what the first
    /// offending byte is); empty while it is editable text.
    QString readOnlyReason() const { return m_readOnlyReason; }
    /// The banner above the text that shows readOnlyReason() (hidden when it is empty).
    QLabel *banner() const { return m_banner; }
    /// Whether the text differs from the file: edited since the last save, or kept when
    /// the file changed on disk (never for a read-only document).
    bool hasUnsavedChanges() const { return isModified() || m_diverged; }
    /// The text no longer matches the file (the user kept it over a change on disk).
    void markUnsaved();
    /// The name shown on the tab: the file name, `*` when modified.
    QString title() const;
    /// The document's name in messages: the file name (untitled.mpml3d if it has none),
    /// without the modified marker.
    QString displayName() const;
    /// Whether this is a gesture catalog (gestures XML) rather than a presentation.
    bool isCatalog() const;

    /// Sets the text as unsaved edits over `path` (recovering after a crash).
    void restore(const QString &path, const QString &text);
    /// The recovery entry of this document; removed when it is saved or closed on purpose.
    QString recoveryId() const { return m_recoveryId; }
    /// Writes the recovery entry now if there are unsaved edits.
    void autosaveNow();
    /// Forgets the recovery entry (the user closed the document without saving).
    void discardRecovery();

    /// Shows a validation's squiggles, markers and colouring (what arrives from the
    /// validator; public for the benchmark of the GUI thread's share).
    void showValidation(const std::shared_ptr<const Validation> &v);
    /// The preferences: the text's point size, how long typing pauses before a check, how
    /// soon after the first unsaved edit the recovery file is written (at most 15 s).
    void setPreferences(int pointSize, int validationDelayMs, int autosaveDelayMs);
    int autosaveDelay() const { return m_autosaveDelay; }
    /// The newest validation (of the current text or one being checked).
    std::shared_ptr<const Validation> validation() const { return m_validation; }
    /// Whether the diagnostics shown belong to the current text.
    bool validationCurrent() const;
    LiveValidator &validator() { return m_validator; }

    /// Moves the cursor to a UTF-8 byte offset and shows it.
    void goToOffset(qsizetype byteOffset);
    /// Applies a fix (its edits, in UTF-8 byte offsets of the validated text).
    bool applyFix(const Fix &fix);

    /// Opens completion at the cursor (Ctrl+Space; also after '<', '.', '(' and quotes).
    void complete();
    /// The proposals complete() showed last (labels), and picks one as a click would.
    QStringList completionLabels() const { return m_completionLabels; }
    void chooseCompletion(const QString &label) { insertCompletion(label); }
    /// What hovering at a UTF-8 byte offset shows: a diagnostic's message or the docs of
    /// the name there (empty if nothing).
    QString hoverText(qsizetype byteOffset) const;

    /// The definition of the name at the cursor (F12): moves there; false if there is none.
    bool goToDefinition();
    /// Every occurrence of the name at the cursor (Shift+F12), highlighted in the text and
    /// reported by referencesFound().
    QList<Occurrence> findReferences();

    /// Diagnostics from running the presentation (e.g. a runaway loop), by 1-based line.
    void setRuntimeDiagnostics(const QList<QPair<int, QString>> &lineMessages);

    /// Lets the window's shortcuts have these keys: the editor's own bindings of them
    /// (QScintilla's key map) are removed, except where they do what the window's would.
    void releaseKeys(const QList<QKeySequence> &keys);

Q_SIGNALS:
    void validated(const std::shared_ptr<const mpml3d::editor::Validation> &validation);
    void changedOnDisk();
    void referencesFound(const QList<mpml3d::editor::Occurrence> &occurrences);
    void titleChanged();

protected:
    /// A key with Ctrl, Alt or Meta that neither the key map nor a shortcut takes is
    /// ignored rather than typed (QScintilla would insert Ctrl+, as a `,`).
    void keyPressEvent(QKeyEvent *e) override;
    void resizeEvent(QResizeEvent *e) override;

private:
    /// Read-only with the banner for `reason`, or editable without it (reason empty).
    void setReadOnlyReason(const QString &reason);
    void placeBanner();
    /// Makes the line-number margin as wide as the largest line number (and one more digit).
    void fitLineNumbers();
    void onTextChanged();
    void watch();
    QByteArray currentBytes() const;
    bool writeFile(const QString &path, QString *error);
    void insertCompletion(const QString &item);

    RecoveryStore *m_recovery;
    QString m_path, m_recoveryId;
    QByteArray m_diskBytes; ///< what the file held when we last read or wrote it
    bool m_bom = false;     ///< the file starts with a UTF-8 byte order mark (kept on save)
    QString m_readOnlyReason;
    QLabel *m_banner = nullptr;
    QsciLexerXML *m_lexer = nullptr;
    LiveValidator m_validator;
    std::shared_ptr<const Validation> m_validation;
    QTimer m_autosave; ///< runs from the first unsaved edit since the last recovery write
    int m_autosaveDelay = 2000;
    QFileSystemWatcher m_watcher;
    bool m_loading = false;
    bool m_diverged = false;
    int m_marginDigits = 0;
    qsizetype m_completionBegin = -1; ///< UTF-16 index the chosen completion replaces from
    QStringList m_completionLabels, m_completionInserts, m_completionDetails;
};

} // namespace mpml3d::editor
