#include "scriptdocument.h"

#include <algorithm>

namespace mpml3d::studio {

ScriptDocument::ScriptDocument(editor::RecoveryStore *recovery, QObject *parent)
    : Document(recovery, parent)
{
    connect(&m_validator, &editor::LiveValidator::finished, this,
            [this](const std::shared_ptr<const editor::Validation> &v) { setCheck(v); });
    connect(this, &TextDocument::contentsChanged, this, [this] {
        if (!isReadOnly()) m_validator.schedule(text());
    });
    connect(this, &TextDocument::reset, this, [this] {
        m_checkedPath = path();
        m_validator.setFileName(path());
        if (!isReadOnly()) m_validator.checkNow(text());
    });
    connect(this, &Document::pathChanged, this, [this] {
        // Resource paths resolve from the file's folder: another file, another check (a load
        // checked the new file's text under its name already).
        if (path() == m_checkedPath) return;
        m_checkedPath = path();
        m_validator.setFileName(path());
        if (!isReadOnly()) m_validator.checkNow(text());
    });
}

ScriptDocument::~ScriptDocument() = default;

void ScriptDocument::setValidationDelay(int milliseconds)
{
    m_validator.setDelay(std::clamp(milliseconds, 0, 5000));
}

bool ScriptDocument::validationCurrent() const
{
    const auto v = validation();
    return v && v->generation == m_validator.generation() && !m_validator.busy();
}

std::shared_ptr<const editor::Validation> ScriptDocument::checkNow()
{
    if (isReadOnly()) return nullptr;
    if (validationCurrent()) return validation();
    if (m_validator.generation() == 0) m_validator.checkNow(text()); // never checked yet
    auto v = m_validator.waitForNewest();
    return v && v->text == text() ? v : nullptr;
}

bool ScriptDocument::checkOfCurrentText() const
{
    const auto v = validation();
    return v && v->generation == m_validator.generation() && v->text == text();
}

void ScriptDocument::requestCheck()
{
    if (isReadOnly()) return;
    if (m_validator.generation() == 0)
        m_validator.checkNow(text()); // never checked yet
    else
        m_validator.flush();
}

bool ScriptDocument::isCatalog() const
{
    return editor::rootElementName(text()) == u"Gestures";
}

bool ScriptDocument::applyFix(const Fix &fix)
{
    const auto v = validation();
    if (!v || !validationCurrent() || isReadOnly()) return false; // offsets of another text
    QList<TextEdit> edits = fix.edits;
    std::sort(edits.begin(), edits.end(), [](const TextEdit &a, const TextEdit &b) {
        return a.range.start.offset > b.range.start.offset; // back to front
    });
    undoStack()->beginMacro(tr("Fix"));
    for (const TextEdit &e : edits) {
        const qsizetype begin = editor::utf16Index(text(), e.range.start.offset);
        const qsizetype end = editor::utf16Index(text(), e.range.end.offset);
        replace(begin, end - begin, e.newText);
    }
    undoStack()->endMacro();
    return true;
}

void ScriptDocument::setRuntimeDiagnostics(const QList<QPair<int, QString>> &lineMessages)
{
    m_runtimeDiagnostics = lineMessages;
    Q_EMIT runtimeDiagnosticsChanged();
}

void ScriptDocument::addRuntimeDiagnostic(int line, const QString &message)
{
    m_runtimeDiagnostics << qMakePair(line, message);
    Q_EMIT runtimeDiagnosticsChanged();
}

} // namespace mpml3d::studio
