#pragma once

#include <QObject>

namespace mpml3d::studio {
class Workspace;
}

namespace mpml3d::editor {

class ScriptEditor;

namespace graph {

/// Breakpoints in a script editor's gutter (issue 18): a margin of its own beside the
/// diagnostics' where a click on the start tag's line of a task (it stops when the task
/// starts) or a perception (when it fires) toggles its breakpoint, and a red dot marks each
/// line whose task or perception has one, enabled or not. The same breakpoints as the plot
/// graph's, by node key. Owned by the editor.
class BreakpointGutter : public QObject
{
    Q_OBJECT

public:
    BreakpointGutter(ScriptEditor *editor, studio::Workspace *workspace);

    /// The margin it uses.
    static constexpr int kMargin = 3;
    /// The node key ("task:NAME", "perception:NAME") of the task or perception whose start
    /// tag is on `line` (from 1) in the editor's last check; empty if none.
    QString keyAtLine(int line) const;
    /// Toggles the breakpoint of the task or perception on `line` (from 1); false if none.
    bool toggleAtLine(int line);
    /// The lines (from 1) that show a breakpoint.
    QList<int> markedLines() const;

private:
    void refresh();

    ScriptEditor *m_editor;
    studio::Workspace *m_workspace;
};

} // namespace graph
} // namespace mpml3d::editor
