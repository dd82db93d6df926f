#include "sourcelink.h"

#include "editor/scripteditor.h"
#include "plot/plot.h"
#include "workspace/workspace.h"

namespace mpml3d::editor {

SourceLink::SourceLink(ScriptEditor *editor, studio::Workspace *workspace)
    : QObject(editor), m_editor(editor), m_workspace(workspace)
{
    connect(editor, &QsciScintilla::cursorPositionChanged, this, &SourceLink::caretMoved);
    connect(workspace, &studio::Workspace::selectionChanged, this, &SourceLink::selectionChanged);
}

int SourceLink::elementAt(qsizetype index) const
{
    const auto check = m_editor->document()->lastCheck();
    if (!check || !check->result.plot) return -1;
    const plot::Plot &plot = *check->result.plot;
    int best = -1;
    qsizetype bestSize = 0;
    auto consider = [&](int id, script::Span s) {
        if (!s.isValid() || index < s.begin || index >= s.end) return;
        if (best < 0 || s.end - s.begin < bestSize) {
            best = id;
            bestSize = s.end - s.begin;
        }
    };
    for (const plot::Activity &a : plot.activities())
        consider(a.id, a.span);
    for (const plot::Perception &p : plot.perceptions())
        consider(p.id, p.span);
    if (plot.body() >= 0) consider(plot.body(), plot.document()->element(plot.body()).span);
    return best;
}

void SourceLink::caretMoved()
{
    if (m_selecting || m_workspace->front() != m_editor->document()) return;
    const auto check = m_editor->document()->lastCheck();
    if (!check || !m_editor->document()->checkCurrent()) return;
    const auto caret = qsizetype(m_editor->SendScintilla(QsciScintilla::SCI_GETCURRENTPOS));
    m_workspace->selectActivity(elementAt(utf16Index(check->text, caret)));
}

void SourceLink::selectionChanged(const studio::Selection &selection)
{
    if (selection.activity < 0 || m_workspace->front() != m_editor->document()) return;
    const auto check = m_editor->document()->lastCheck();
    if (!check || !check->result.plot || !m_editor->document()->checkCurrent()) return;
    const auto caret = qsizetype(m_editor->SendScintilla(QsciScintilla::SCI_GETCURRENTPOS));
    if (elementAt(utf16Index(check->text, caret)) == selection.activity) return; // already there
    const auto &document = *check->result.plot->document();
    if (selection.activity >= int(document.elements.size())) return;
    const script::Span span = document.element(selection.activity).span;
    if (!span.isValid()) return;
    m_selecting = true;
    m_editor->SendScintilla(QsciScintilla::SCI_SETSEL,
                            static_cast<unsigned long>(check->byteOffset(span.end)),
                            static_cast<long>(check->byteOffset(span.begin)));
    m_editor->SendScintilla(QsciScintilla::SCI_SCROLLCARET);
    m_selecting = false;
}

} // namespace mpml3d::editor
