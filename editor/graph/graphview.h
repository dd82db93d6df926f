#pragma once

#include "graphlayout.h"
#include "graphscene.h"
#include "livestate.h"
#include "timeline.h"
#include "workspace/debugger.h"

#include <QElapsedTimer>
#include <QGraphicsView>
#include <QPointer>
#include <QTimer>
#include <QWidget>

#include <memory>

class QAction;
class QLabel;
class QLineEdit;
class QListWidget;
class QMenu;
class QToolBar;

namespace mpml3d::player {
class Playback;
}
namespace mpml3d::studio {
class Workspace;
class ScriptDocument;
struct Selection;
} // namespace mpml3d::studio
namespace mpml3d::editor {
struct Validation;
}

namespace mpml3d::editor::graph {

/// The graphics view: wheel and Ctrl+± zoom about the pointer, drag to pan, F fits. Its
/// tooltips come from the graph view (the why of a node).
class ZoomView : public QGraphicsView
{
    Q_OBJECT

public:
    using QGraphicsView::QGraphicsView;
    void zoomBy(qreal factor);
    void fit();
    qreal zoom() const { return transform().m11(); }
    std::function<QString(QPointF)> toolTipAt;

protected:
    void wheelEvent(QWheelEvent *e) override;
    bool viewportEvent(QEvent *e) override;
};

/// The plot graph of the front script (issue 18): tasks in lanes by task manager with
/// their priorities, their containers and actions (double click collapses), perceptions,
/// every link kind drawn in its own style with a legend, diagnostics as badges, broken
/// references as broken edges that lead to the problem; laid out by Graphviz dot in a
/// process of its own, again only when the nodes change. Linked with the editor through the
/// workspace's selection; while a run plays, each node shows its state, perceptions flash,
/// links light, and a list shows what runs now.
class GraphView : public QWidget
{
    Q_OBJECT

public:
    explicit GraphView(studio::Workspace *workspace, QWidget *parent = nullptr);
    ~GraphView() override;

    GraphScene *scene() const { return m_scene; }
    ZoomView *view() const { return m_view; }
    Layouter *layouter() const { return m_layouter; }
    LiveModel *live() { return &m_live; }
    /// The run's events in time under the graph; dragging its cursor seeks the run.
    TimelineWidget *timeline() const { return m_timeline; }
    /// What the view says about itself: empty while the graph is shown and current, else
    /// "laying out", or why there is no graph (dot missing or failing).
    QString status() const;
    /// How many layouts dot made (a test sees that a small edit makes none).
    int layoutCount() const { return m_layoutCount; }
    /// The check the scene shows.
    const std::shared_ptr<const Validation> &shownCheck() const { return m_shown; }
    /// Whether the scene shows the document's newest check.
    bool current() const;

    /// Collapses (hides the insides of) or expands a task or container, by key.
    void setCollapsed(const QString &key, bool collapsed);
    void collapseAll(bool collapsed);
    /// Marks the nodes whose label contains `text` and shows the first; how many match.
    int search(const QString &text);
    /// Centres a node and selects its element in the workspace.
    void jumpTo(const QString &key);
    /// The tooltip of a node: its name, state, why it does not run, its diagnostics.
    QString toolTipOf(const QString &key) const;
    /// The list of what runs now (node keys, in document order).
    QStringList runningNow() const;
    /// Applies the live events since the last call (what each player step does); not
    /// `animated`: the states only, no perception flashes or lit links.
    void applyLive(bool animated = true);

    bool exportSvg(const QString &path, QString *error = nullptr);
    bool exportPng(const QString &path, QString *error = nullptr);

    // --- Debugging (graphdebug.cpp) ----------------------------------------------------
    /// The debugger's actions, in the view's toolbar and (the main window adds them) the
    /// Run menu: Toggle Breakpoint (F9: the selected task's start, the selected perception's
    /// fire), Disable All Breakpoints (Ctrl+F9), Fire Now (Shift+F9: the selected
    /// perception fires at the next step), Continue and Step.
    QList<QAction *> debugActions() const;
    /// The breakpoints of the script the view shows (null: none shown).
    studio::BreakpointSet *breakpoints() const;
    /// The context menu of a node: its breakpoints (checkable), Fire Now for a perception;
    /// the caller owns it (the view shows it on a right click).
    QMenu *nodeMenu(const QString &key);
    /// The node the run is paused at (a breakpoint hit), empty if none.
    const QString &hitNode() const { return m_hitKey; }

Q_SIGNALS:
    /// The scene was rebuilt from a check (a new layout, or the same one with new spans).
    void shown();
    /// dot failed or is missing (status()).
    void layoutFailed(const QString &message);
    /// Something to tell the user (for the status bar): why Fire Now did nothing.
    void message(const QString &text);

protected:
    /// The view's keys (F, Ctrl+F, Ctrl++, Ctrl+-) before the window's shortcuts.
    bool eventFilter(QObject *watched, QEvent *e) override;

private:
    void setDocument(studio::ScriptDocument *document);
    void showCheck(const std::shared_ptr<const Validation> &check);
    void rebuild();
    void laidOut(const Layout &layout);
    void runLoaded();
    void selectionChanged(const studio::Selection &selection);
    void updateRunningList();
    void animate();
    void setStatus(const QString &text);
    void buildDebugUi(QToolBar *bar);
    /// The marks of the breakpoints on the nodes, and the actions' states.
    void showBreakpoints();
    void breakpointHit(const studio::Debugger::Hit &hit);
    void clearHit();
    /// The key of the selected element's node in the whole graph, empty if none.
    QString selectedKey() const;

    studio::Workspace *m_workspace;
    /// The playback m_live observes; the main window may destroy it (with the workspace)
    /// before its docks and this view.
    QPointer<player::Playback> m_playback;
    QPointer<studio::ScriptDocument> m_document;
    GraphScene *m_scene;
    ZoomView *m_view;
    QLineEdit *m_search;
    QLabel *m_status;
    QListWidget *m_running;
    QListWidget *m_legend;
    TimelineWidget *m_timeline;
    Layouter *m_layouter;
    LiveModel m_live;
    std::shared_ptr<const Validation> m_check; ///< the newest check of the document
    std::shared_ptr<const Validation> m_shown; ///< the check the scene shows
    plot::Graph m_full, m_graph;               ///< of m_check: whole, and as shown
    QHash<QString, int> m_hidden;
    QSet<QString> m_collapsed;
    bool m_collapseDecided = false;
    Layout m_layout;
    QSet<QString> m_layoutKeys; ///< the node keys m_layout was made for
    QSet<QString> m_pendingKeys;
    int m_layoutCount = 0;
    QString m_statusText;
    int m_searchIndex = 0;
    bool m_fitted = false;
    QTimer m_animation;
    QElapsedTimer m_clock;
    QHash<QString, qint64> m_flashUntil; ///< node key -> ms on m_clock
    QHash<QString, qint64> m_litUntil;   ///< edge key -> ms
    QAction *m_toggleBreakpoint = nullptr, *m_disableAll = nullptr, *m_fireNow = nullptr;
    QAction *m_continue = nullptr, *m_step = nullptr;
    QString m_hitKey;
    QMetaObject::Connection m_breakpointsChanged;
};

} // namespace mpml3d::editor::graph
