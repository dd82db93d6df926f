#pragma once

#include "documents/livevalidator.h"
#include "documents/scriptdocument.h"

#include <Qsci/qsciscintilla.h>

#include <QPointer>

#include <memory>

class QLabel;
class QsciLexerXML;

namespace mpml3d::editor {

class RecoveryStore;

/// The view of one ScriptDocument: an MPML3D script (or a gesture catalog, any XML) in a
/// QScintilla editor with XML highlighting, colouring inside command text, folding, the
/// document's validation (squiggles, gutter markers, hover text), completion and hover docs.
///
/// The document holds the text and its one undo history: what is typed here goes to the
/// document's QUndoStack (QScintilla's own undo collection is off), and every change of the
/// document (undo, redo, a structured edit, a reload) is mirrored into the widget, the
/// caret after the change. The file, its recovery and its changes on disk are the
/// document's; the functions of them here forward to it.
class ScriptEditor : public QsciScintilla
{
    Q_OBJECT

public:
    /// A view of `document` (not owned: it must outlive the view).
    explicit ScriptEditor(studio::ScriptDocument *document, QWidget *parent = nullptr);
    /// An editor with a document of its own (owned), whose unsaved text goes to `recovery`.
    explicit ScriptEditor(RecoveryStore *recovery, QWidget *parent = nullptr);
    ~ScriptEditor() override;

    studio::ScriptDocument *document() const { return m_document; }

    /// The document's file (see studio::Document): load, save, reload, recovery.
    bool load(const QString &path, QString *error) { return m_document->load(path, error); }
    bool save(QString *error) { return m_document->save(error); }
    bool saveAs(const QString &path, QString *error) { return m_document->saveAs(path, error); }
    bool reload(QString *error) { return m_document->reload(error); }
    QString path() const { return m_document->path(); }
    QString readOnlyReason() const { return m_document->readOnlyReason(); }
    /// The banner above the text that shows readOnlyReason() (hidden when it is empty).
    QLabel *banner() const { return m_banner; }
    bool hasUnsavedChanges() const { return m_document->hasUnsavedChanges(); }
    void markUnsaved() { m_document->markUnsaved(); }
    QString title() const { return m_document->title(); }
    QString displayName() const { return m_document->displayName(); }
    bool isCatalog() const { return m_document->isCatalog(); }
    void restore(const QString &path, const QString &text) { m_document->restore(path, text); }
    QString recoveryId() const { return m_document->recoveryId(); }
    void autosaveNow() { m_document->autosaveNow(); }
    void discardRecovery() { m_document->discardRecovery(); }
    /// The document's modified state (its undo stack's clean index).
    bool isModified() const { return m_document->isModified(); }
    void setModified(bool modified) override { m_document->setModified(modified); }

    /// Undo and redo act on the document's undo stack.
    void undo() override;
    void redo() override;
    /// Edits made between these are one undo step (nested pairs count as one).
    void beginUndoAction();
    void endUndoAction();
    /// Replaces the whole text, as one undo step.
    void setText(const QString &text) override;
    void paste() override;
    void cut() override;
    void replace(const QString &replaceStr) override;
    void replaceSelectedText(const QString &text) override;

    /// Shows a validation's squiggles, markers and colouring (what arrives from the
    /// document; public for the benchmark of the GUI thread's share).
    void showValidation(const std::shared_ptr<const Validation> &v);
    /// The preferences: the text's point size, how long typing pauses before a check, how
    /// soon after the first unsaved edit the recovery file is written (at most 15 s).
    void setPreferences(int pointSize, int validationDelayMs, int autosaveDelayMs);
    int autosaveDelay() const { return m_document->autosaveDelay(); }
    /// The newest validation (of the current text or one being checked).
    std::shared_ptr<const Validation> validation() const { return m_document->validation(); }
    /// Whether the diagnostics shown belong to the current text.
    bool validationCurrent() const { return m_document->validationCurrent(); }
    LiveValidator &validator() { return m_document->validator(); }

    /// Moves the cursor to a UTF-8 byte offset and shows it.
    void goToOffset(qsizetype byteOffset);
    /// Applies a fix (its edits, in UTF-8 byte offsets of the validated text).
    bool applyFix(const Fix &fix) { return m_document->applyFix(fix); }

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

    /// Diagnostics from running the presentation (e.g. a runaway loop), by 1-based line:
    /// the document's, shown here.
    void setRuntimeDiagnostics(const QList<QPair<int, QString>> &lineMessages)
    {
        m_document->setRuntimeDiagnostics(lineMessages);
    }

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
    /// ignored rather than typed (QScintilla would insert Ctrl+, as a `,`). Undo and redo
    /// keys act on the document where no window shortcut took them.
    void keyPressEvent(QKeyEvent *e) override;
    void inputMethodEvent(QInputMethodEvent *e) override;
    void dropEvent(QDropEvent *e) override;
    void resizeEvent(QResizeEvent *e) override;

private:
    /// The language service over the document's resource cache.
    const LanguageService &language() const;
    /// One change of the widget's text, in UTF-16 code units of the text it applied to.
    struct Edit
    {
        qsizetype position = 0, removed = 0;
        QString inserted;
    };
    void setUp();
    /// Scintilla changed its text (typing, paste, a find bar replacement): to the document.
    void onScintillaModified(int position, int type, const char *text, int length);
    /// The edits since the outermost beginUndoAction() (or one outside it) as one step.
    void pushEdits();
    /// The document changed (not from here): the widget follows.
    void mirror(qsizetype position, qsizetype removed, qsizetype added);
    void mirrorReset();
    /// Read-only with the banner, or editable without it, as the document is.
    void showReadOnly();
    void showRuntimeDiagnostics();
    void placeBanner();
    /// Makes the line-number margin as wide as the largest line number (and one more digit).
    void fitLineNumbers();
    void insertCompletion(const QString &item);

    studio::ScriptDocument *m_document;
    mutable std::unique_ptr<LanguageService> m_language;
    mutable std::shared_ptr<formats::ResourceCache> m_languageCache;
    QLabel *m_banner = nullptr;
    QsciLexerXML *m_lexer = nullptr;
    std::shared_ptr<const Validation> m_validation; ///< the one shown
    QList<Edit> m_edits;      ///< the open step's edits, not yet on the document
    int m_editDepth = 0;      ///< open beginUndoAction()s
    bool m_applying = false;  ///< the document changes from this view's edits
    bool m_mirroring = false; ///< the widget changes from the document's
    int m_marginDigits = 0;
    qsizetype m_completionBegin = -1; ///< UTF-16 index the chosen completion replaces from
    QStringList m_completionLabels, m_completionInserts, m_completionDetails;
};

} // namespace mpml3d::editor
