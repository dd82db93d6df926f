// The graph view's side of debugging (issue 18): breakpoint marks on the nodes, their
// context menu, the debugger's actions, and the node a run is paused at.
#include "documents/scriptdocument.h"
#include "graphview.h"
#include "player/playback.h"
#include "workspace/workspace.h"

#include <QAction>
#include <QMenu>
#include <QToolBar>

namespace mpml3d::editor::graph {

using plot::GraphNode;
using studio::Breakpoint;

namespace {

/// What a breakpoint of a node stops at, for the menu and the tooltip.
QString breakpointLabel(Breakpoint::On on)
{
    switch (on) {
    case Breakpoint::On::Start:
        return GraphView::tr("Break when it starts");
    case Breakpoint::On::Preempt:
        return GraphView::tr("Break when it is preempted");
    case Breakpoint::On::Fire:
        return GraphView::tr("Break when it fires");
    }
    return {};
}

/// Whether the node of `key` in `graph` is a task or a perception: what has breakpoints (an
/// unnamed action's key starts with its task's).
bool breakable(const plot::Graph &graph, const QString &key)
{
    for (const GraphNode &n : graph.nodes)
        if (n.key == key)
            return n.kind == GraphNode::Kind::Task || n.kind == GraphNode::Kind::Perception;
    return false;
}

constexpr Breakpoint::On kAll[] = {Breakpoint::On::Start, Breakpoint::On::Preempt,
                                   Breakpoint::On::Fire};

} // namespace

void GraphView::buildDebugUi(QToolBar *bar)
{
    auto action = [this](const QString &text, const QKeySequence &key, const QString &tip) {
        auto *a = new QAction(text, this);
        a->setShortcut(key);
        a->setToolTip(QStringLiteral("%1 (%2)").arg(tip, key.toString(QKeySequence::NativeText)));
        return a;
    };
    m_toggleBreakpoint =
        action(tr("Toggle Breakpoint"), QKeySequence(Qt::Key_F9),
               tr("A breakpoint on the selected node: a task's start, a perception's fire"));
    m_disableAll = action(tr("Disable All Breakpoints"), QKeySequence(Qt::CTRL | Qt::Key_F9),
                          tr("Runs stop at no breakpoint (each keeps its own setting)"));
    m_disableAll->setCheckable(true);
    m_fireNow = action(tr("Fire Now"), QKeySequence(Qt::SHIFT | Qt::Key_F9),
                       tr("The selected perception fires at the next step, as if its condition "
                          "became true (an input the run keeps)"));
    // Continue and Step are the Run controls' Play (F5) and Step (F10); the buttons here
    // do the same without shortcuts of their own.
    m_continue = new QAction(tr("Continue"), this);
    m_continue->setToolTip(tr("Play on from the breakpoint (F5)"));
    m_step = new QAction(tr("Step"), this);
    m_step->setToolTip(tr("One player step (F10)"));
    connect(m_toggleBreakpoint, &QAction::triggered, this, [this] {
        const QString key = selectedKey();
        studio::BreakpointSet *set = breakpoints();
        if (!set || !breakable(m_full, key)) return;
        set->toggle(key,
                    key.startsWith(u"perception:") ? Breakpoint::On::Fire : Breakpoint::On::Start);
    });
    connect(m_disableAll, &QAction::toggled, this, [this](bool on) {
        if (studio::BreakpointSet *set = breakpoints()) set->setAllDisabled(on);
    });
    connect(m_fireNow, &QAction::triggered, this, [this] {
        const int element = m_workspace->selection().activity;
        QString error;
        if (!m_workspace->debugger()->fireNow(element, &error)) Q_EMIT message(error);
    });
    player::Playback *playback = m_workspace->playback();
    connect(m_continue, &QAction::triggered, playback, &player::Playback::play);
    connect(m_step, &QAction::triggered, playback, &player::Playback::stepOnce);
    bar->addSeparator();
    for (QAction *a : {m_toggleBreakpoint, m_disableAll, m_fireNow, m_continue, m_step})
        bar->addAction(a);

    connect(m_scene, &GraphScene::nodeMenuRequested, this,
            [this](const QString &key, const QPoint &at) {
                QMenu *menu = nodeMenu(key);
                if (!menu) return;
                menu->setAttribute(Qt::WA_DeleteOnClose);
                menu->popup(at);
            });
    studio::Debugger *debugger = m_workspace->debugger();
    connect(debugger, &studio::Debugger::hit, this, &GraphView::breakpointHit);
    connect(playback, &player::Playback::runningChanged, this, [this](bool running) {
        if (running) clearHit();
        showBreakpoints();
    });
    connect(playback, &player::Playback::stopped, this, [this] {
        clearHit();
        showBreakpoints();
    });
    connect(playback, &player::Playback::started, this, &GraphView::clearHit);
    connect(m_workspace, &studio::Workspace::selectionChanged, this, &GraphView::showBreakpoints);
}

QList<QAction *> GraphView::debugActions() const
{
    return {m_toggleBreakpoint, m_disableAll, m_fireNow};
}

studio::BreakpointSet *GraphView::breakpoints() const
{
    // The debugger goes first when the workspace does (its playback's stop still reaches
    // this view).
    const studio::Debugger *debugger = m_workspace->debugger();
    return debugger && m_document ? debugger->breakpointsOf(m_document) : nullptr;
}

QString GraphView::selectedKey() const
{
    const int n = m_full.nodeOf(m_workspace->selection().activity);
    return n < 0 ? QString() : m_full.nodes[size_t(n)].key;
}

QMenu *GraphView::nodeMenu(const QString &key)
{
    studio::BreakpointSet *set = breakpoints();
    if (!set || !breakable(m_full, key)) return nullptr;
    auto *menu = new QMenu(this);
    for (Breakpoint::On on : kAll) {
        if (!studio::breakpointFits(key, on)) continue;
        QAction *a = menu->addAction(breakpointLabel(on));
        a->setCheckable(true);
        a->setChecked(set->find(key, on));
        a->setData(int(on));
        connect(a, &QAction::triggered, set, [set, key, on] { set->toggle(key, on); });
        if (const Breakpoint *b = set->find(key, on)) {
            QAction *enable = menu->addAction(b->enabled ? tr("    Disable this breakpoint")
                                                         : tr("    Enable this breakpoint"));
            const bool next = !b->enabled;
            connect(enable, &QAction::triggered, set,
                    [set, key, on, next] { set->setEnabled(key, on, next); });
        }
    }
    if (key.startsWith(u"perception:")) {
        menu->addSeparator();
        QAction *fire = menu->addAction(tr("Fire Now"));
        fire->setObjectName(QStringLiteral("fireNow"));
        fire->setEnabled(m_workspace->playback()->loaded() && m_live.plot() &&
                         m_live.nodeOfKey(key) >= 0);
        const int i = m_live.nodeOfKey(key);
        const int element = i >= 0 ? m_live.graph().nodes[size_t(i)].id : -1;
        connect(fire, &QAction::triggered, this, [this, element] {
            QString error;
            if (!m_workspace->debugger()->fireNow(element, &error)) Q_EMIT message(error);
        });
    }
    if (menu->isEmpty()) {
        delete menu;
        return nullptr;
    }
    return menu;
}

void GraphView::showBreakpoints()
{
    studio::BreakpointSet *set = breakpoints();
    for (NodeItem *n : m_scene->nodes()) {
        const QString &key = n->node().key;
        NodeItem::Mark mark = NodeItem::Mark::None;
        QStringList text;
        if (set)
            for (Breakpoint::On on : kAll)
                if (const Breakpoint *b = set->find(key, on)) {
                    const bool stops = b->enabled && !set->allDisabled();
                    if (stops || mark == NodeItem::Mark::None)
                        mark = stops ? NodeItem::Mark::Active : NodeItem::Mark::Off;
                    text << (stops ? breakpointLabel(on) : tr("%1 (off)").arg(breakpointLabel(on)));
                }
        n->setBreakpointMark(mark, text.join(u'\n'));
        n->setHit(!m_hitKey.isEmpty() && key == m_hitKey);
    }
    const QString selected = selectedKey();
    const bool fits = set && breakable(m_full, selected);
    m_toggleBreakpoint->setEnabled(fits);
    {
        const QSignalBlocker quiet(m_disableAll);
        m_disableAll->setChecked(set && set->allDisabled());
    }
    m_disableAll->setEnabled(set);
    m_fireNow->setEnabled(m_workspace->playback()->loaded() && breakable(m_full, selected) &&
                          studio::breakpointFits(selected, Breakpoint::On::Fire));
    const bool paused = m_workspace->playback()->loaded() && !m_workspace->playback()->running();
    m_continue->setEnabled(paused);
    m_step->setEnabled(paused);
}

void GraphView::breakpointHit(const studio::Debugger::Hit &hit)
{
    m_hitKey = hit.node;
    if (NodeItem *n = m_scene->nodeByKey(hit.node)) m_view->centerOn(n);
    showBreakpoints();
}

void GraphView::clearHit()
{
    if (m_hitKey.isEmpty()) return;
    m_hitKey.clear();
    showBreakpoints();
}

} // namespace mpml3d::editor::graph
