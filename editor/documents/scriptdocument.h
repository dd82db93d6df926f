#pragma once

#include "documents/document.h"
#include "documents/livevalidator.h"

#include <QList>
#include <QPair>

namespace mpml3d::studio {

/// An MPML3D script (or a gesture catalog, a model, any of the native XML formats, as
/// text) with its live validation: every edit schedules a check on a worker thread
/// (LiveValidator) and the result becomes lastCheck(); a reset (open, reload, recovery)
/// checks at once. A read-only document is not checked.
class ScriptDocument : public Document
{
    Q_OBJECT

public:
    explicit ScriptDocument(editor::RecoveryStore *recovery, QObject *parent = nullptr);
    ~ScriptDocument() override;

    editor::LiveValidator &validator() { return m_validator; }
    /// How long typing pauses before a check (0 to 5000 ms).
    void setValidationDelay(int milliseconds);
    /// The newest validation (of the current text or one being checked): lastCheck().
    std::shared_ptr<const editor::Validation> validation() const { return lastCheck(); }
    /// Whether the validation shown belongs to the current text and no newer check waits.
    bool validationCurrent() const;
    bool checkCurrent() const override { return validationCurrent(); }
    /// The check of the text as it is now: lastCheck() when current, else the pending check,
    /// started now if its delay still runs and waited for (the worker parses; the caller
    /// blocks until it is done). Null for a read-only document.
    std::shared_ptr<const editor::Validation> checkNow();
    /// Whether lastCheck() is of the text as it is now (a check of an older text may still
    /// run beside it).
    bool checkOfCurrentText() const;
    /// The check of the text as it is now, without waiting: starts the pending check at once
    /// if its delay still runs (or the first check, if none ran yet); checked() brings it.
    void requestCheck();

    /// Whether this is a gesture catalog (gestures XML) rather than a presentation.
    bool isCatalog() const;
    /// Applies a fix (its edits, in UTF-8 byte offsets of the validated text) as one undo
    /// step; false (and nothing changed) when the validation is not of the current text.
    bool applyFix(const Fix &fix);

    /// Diagnostics from running the presentation (e.g. a runaway loop), by 1-based line.
    const QList<QPair<int, QString>> &runtimeDiagnostics() const { return m_runtimeDiagnostics; }
    void setRuntimeDiagnostics(const QList<QPair<int, QString>> &lineMessages);
    void addRuntimeDiagnostic(int line, const QString &message);

Q_SIGNALS:
    void runtimeDiagnosticsChanged();

private:
    editor::LiveValidator m_validator;
    QString m_checkedPath; ///< the file name the validator checks under
    QList<QPair<int, QString>> m_runtimeDiagnostics;
};

} // namespace mpml3d::studio
