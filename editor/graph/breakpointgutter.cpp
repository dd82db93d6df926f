#include "breakpointgutter.h"

#include "editor/scripteditor.h"
#include "plot/graph.h"
#include "workspace/debugger.h"
#include "workspace/workspace.h"

namespace mpml3d::editor::graph {

namespace {

constexpr int kMarker = 8; // the diagnostics use 1 to 3

} // namespace

BreakpointGutter::BreakpointGutter(ScriptEditor *editor, studio::Workspace *workspace)
    : QObject(editor), m_editor(editor), m_workspace(workspace)
{
    editor->setMarginType(kMargin, QsciScintilla::SymbolMargin);
    editor->setMarginWidth(kMargin, 14);
    editor->setMarginSensitivity(kMargin, true);
    editor->setMarginMarkerMask(kMargin, 1 << kMarker);
    editor->markerDefine(QsciScintilla::Circle, kMarker);
    editor->setMarkerBackgroundColor(QColor(0xc6, 0x28, 0x28), kMarker);
    editor->setMarkerForegroundColor(QColor(0xc6, 0x28, 0x28), kMarker);
    connect(editor, &QsciScintilla::marginClicked, this,
            [this](int margin, int line, Qt::KeyboardModifiers) {
                if (margin == kMargin) toggleAtLine(line + 1);
            });
    studio::ScriptDocument *document = editor->document();
    connect(document, &studio::Document::checked, this, &BreakpointGutter::refresh);
    if (studio::BreakpointSet *set = workspace->debugger()->breakpointsOf(document))
        connect(set, &studio::BreakpointSet::changed, this, &BreakpointGutter::refresh);
    refresh();
}

QString BreakpointGutter::keyAtLine(int line) const
{
    const auto check = m_editor->document()->lastCheck();
    if (!check || !check->result.plot) return {};
    const plot::Graph g = plot::buildGraph(*check->result.plot);
    for (const plot::GraphNode &n : g.nodes)
        if (n.line == line &&
            (n.kind == plot::GraphNode::Kind::Task || n.kind == plot::GraphNode::Kind::Perception))
            return n.key;
    return {};
}

bool BreakpointGutter::toggleAtLine(int line)
{
    const QString key = keyAtLine(line);
    studio::Debugger *debugger = m_workspace->debugger();
    studio::BreakpointSet *set = debugger ? debugger->breakpointsOf(m_editor->document()) : nullptr;
    if (key.isEmpty() || !set) return false;
    return set->toggle(key, key.startsWith(u"perception:") ? studio::Breakpoint::On::Fire
                                                           : studio::Breakpoint::On::Start);
}

QList<int> BreakpointGutter::markedLines() const
{
    QList<int> lines;
    for (int line = m_editor->markerFindNext(0, 1 << kMarker); line >= 0;
         line = m_editor->markerFindNext(line + 1, 1 << kMarker))
        lines << line + 1;
    return lines;
}

void BreakpointGutter::refresh()
{
    m_editor->markerDeleteAll(kMarker);
    studio::Debugger *debugger = m_workspace->debugger();
    const studio::BreakpointSet *set =
        debugger ? debugger->breakpointsOf(m_editor->document()) : nullptr;
    const auto check = m_editor->document()->lastCheck();
    if (!set || set->isEmpty() || !check || !check->result.plot) return;
    const plot::Graph g = plot::buildGraph(*check->result.plot);
    for (const plot::GraphNode &n : g.nodes) {
        if (n.line <= 0) continue;
        for (const studio::Breakpoint &b : set->breakpoints())
            if (b.node == n.key) {
                m_editor->markerAdd(n.line - 1, kMarker);
                break;
            }
    }
}

} // namespace mpml3d::editor::graph
