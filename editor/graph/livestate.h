#pragma once

#include "graphstyle.h"
#include "player/events.h"
#include "player/player.h"
#include "plot/graph.h"

#include <QHash>
#include <QMutex>
#include <QStringList>

#include <memory>
#include <vector>

namespace mpml3d::editor::graph {

/// What the graph shows of a running presentation, by node key (GraphNode::key), so that it
/// carries over to the graph of the text as it is edited while it plays: each node's state,
/// the perceptions that fired and the links that carried an event since the last take.
///
/// It is the player's observer: the callbacks only queue the events (under a mutex, from the
/// thread that steps the player); take() applies them on the GUI thread, once per step.
class LiveModel : public player::PlayerObserver
{
public:
    /// The plot that plays (its ids are what the events name); forgets every state.
    void setPlot(std::shared_ptr<const plot::Plot> plot);
    const std::shared_ptr<const plot::Plot> &plot() const { return m_plot; }
    /// The graph of the playing plot.
    const plot::Graph &graph() const { return m_graph; }
    /// Every node idle again (a new run).
    void reset();
    /// The states a running player has now (the view opens, or a run is loaded, mid-run).
    void setSnapshot(const player::Player::Snapshot &snapshot);

    void taskChanged(const player::TaskEvent &e) override;
    void actionChanged(const player::ActionEvent &e) override;
    void linkFired(const player::LinkEvent &e) override;
    void perceptionFired(const player::PerceptionEvent &e) override;

    /// What changed since the last take, applied to the states.
    struct Changes
    {
        QHash<QString, LiveState> states; ///< node key -> its new state
        QStringList fired;                ///< perceptions' keys
        QStringList links;                ///< edge keys (graph::edgeKeys of the playing graph)
        bool empty() const { return states.isEmpty() && fired.isEmpty() && links.isEmpty(); }
    };
    Changes take();

    LiveState state(const QString &key) const { return m_states.value(key, LiveState::Idle); }
    /// The tasks and actions running now, by node key, in document order.
    QStringList running() const;
    /// The node of a key in graph(), -1 if none.
    int nodeOfKey(const QString &key) const { return m_nodeOfKey.value(key, -1); }
    /// The task that preempted a preempted task (its name), empty if none.
    QString preemptedBy(const QString &key) const { return m_preemptedBy.value(key); }

private:
    struct Pending
    {
        enum class Kind { Task, Action, Link, Perception } kind;
        int id = -1, other = -1;
        int state = 0;
        QString text;
    };
    void push(Pending p);
    void set(int node, LiveState s, Changes &changes);
    void apply(const Pending &p, Changes &changes);

    std::shared_ptr<const plot::Plot> m_plot;
    plot::Graph m_graph;
    QStringList m_edgeKeys;
    QHash<QString, QString> m_linkEdge; ///< "from to stop point" -> edge key
    QHash<QString, int> m_nodeOfKey;
    QHash<QString, LiveState> m_states;
    QHash<QString, QString> m_preemptedBy;
    QMutex m_mutex;
    std::vector<Pending> m_pending;
};

/// Why a node is not running, for the tooltip of a waiting task or a silent perception:
/// queued behind X (priority P), preempted by Y, startOn waiting for Z, a condition false
/// because a state has a value. `snapshot` (null: no run) gives the states and the managers;
/// `preemptedBy` is what the live model knows. Empty for a node that runs or has nothing
/// to explain.
QString whyText(const plot::Plot &plot, const plot::Graph &graph, int node, LiveState state,
                const player::Player::Snapshot *snapshot, const QString &preemptedBy = {});

/// A condition as an author writes it: `user.attention < 0.3`.
QString conditionText(const script::ExprTree &tree);

} // namespace mpml3d::editor::graph
