#pragma once

#include <QObject>

namespace mpml3d::studio {
class Workspace;
struct Selection;
} // namespace mpml3d::studio

namespace mpml3d::editor {

class ScriptEditor;

/// Ties a script editor's caret to the workspace's selected activity, both ways, so that the
/// graph view and the text follow each other through the workspace (never directly):
/// moving the caret selects the innermost activity or perception it is in (-1 outside any),
/// and a selection made elsewhere (a click on a graph node) selects that element's source
/// range in the editor, the caret at its start. Only while the editor's document is the
/// front one and its check belongs to the text as it is. Owned by the editor.
class SourceLink : public QObject
{
    Q_OBJECT

public:
    SourceLink(ScriptEditor *editor, studio::Workspace *workspace);

    /// The innermost activity or perception (or the Body) of the editor's current check
    /// whose element holds the UTF-16 index, -1 if none.
    int elementAt(qsizetype index) const;

private:
    void caretMoved();
    void selectionChanged(const studio::Selection &selection);

    ScriptEditor *m_editor;
    studio::Workspace *m_workspace;
    bool m_selecting = false; ///< the caret moves because of a selection made here
};

} // namespace mpml3d::editor
