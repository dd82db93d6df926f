#include "livestate.h"

#include "graphlayout.h"

#include <QMutexLocker>

#include <algorithm>
#include <functional>

namespace mpml3d::editor::graph {

using plot::GraphEdge;
using plot::GraphNode;
using Snapshot = player::Player::Snapshot;

namespace {

QString linkKey(int from, int to, bool stop, QChar point)
{
    return QStringLiteral("%1 %2 %3 %4").arg(from).arg(to).arg(stop ? 1 : 0).arg(point);
}

QChar pointCode(GraphEdge::Point p)
{
    switch (p) {
    case GraphEdge::Point::Begin:
    case GraphEdge::Point::None:
        return u'b';
    case GraphEdge::Point::End:
        return u'e';
    case GraphEdge::Point::Word:
    case GraphEdge::Point::Phase:
        return u's';
    case GraphEdge::Point::Fires:
        return u'f';
    }
    return u'b';
}

bool active(LiveState s)
{
    return s == LiveState::Running || s == LiveState::Waiting || s == LiveState::Queued ||
           s == LiveState::Preempted;
}

} // namespace

void LiveModel::setPlot(std::shared_ptr<const plot::Plot> plot)
{
    m_plot = std::move(plot);
    m_graph = m_plot ? plot::buildGraph(*m_plot) : plot::Graph();
    m_edgeKeys = edgeKeys(m_graph);
    m_nodeOfKey.clear();
    for (size_t i = 0; i < m_graph.nodes.size(); ++i)
        m_nodeOfKey.insert(m_graph.nodes[i].key, int(i));
    m_linkEdge.clear();
    for (size_t k = 0; k < m_graph.edges.size(); ++k) {
        const GraphEdge &e = m_graph.edges[k];
        if (e.broken || e.from < 0 || e.to < 0) continue;
        const bool stop = e.kind == GraphEdge::Kind::StopOn;
        if (e.kind != GraphEdge::Kind::StartOn && !stop &&
            e.kind != GraphEdge::Kind::StartImmediately)
            continue;
        const int from = m_graph.nodes[size_t(e.from)].id, to = m_graph.nodes[size_t(e.to)].id;
        const QString exact = linkKey(from, to, stop, pointCode(e.point));
        if (!m_linkEdge.contains(exact)) m_linkEdge.insert(exact, m_edgeKeys[qsizetype(k)]);
        const QString any = linkKey(from, to, stop, u'*');
        if (!m_linkEdge.contains(any)) m_linkEdge.insert(any, m_edgeKeys[qsizetype(k)]);
    }
    reset();
}

void LiveModel::reset()
{
    const QMutexLocker lock(&m_mutex);
    m_pending.clear();
    m_states.clear();
    m_preemptedBy.clear();
}

void LiveModel::setSnapshot(const Snapshot &snapshot)
{
    reset();
    for (const Snapshot::Activity &a : snapshot.activities) {
        const int node = m_graph.nodeOf(a.id);
        if (node < 0) continue;
        LiveState s = LiveState::Idle;
        switch (a.phase) {
        case Snapshot::Phase::Idle:
            s = LiveState::Idle;
            break;
        case Snapshot::Phase::Waiting:
            s = LiveState::Waiting;
            break;
        case Snapshot::Phase::Queued:
            s = a.preempted ? LiveState::Preempted : LiveState::Queued;
            break;
        case Snapshot::Phase::Running:
            s = LiveState::Running;
            break;
        case Snapshot::Phase::Done:
            s = LiveState::Finished;
            break;
        }
        if (s != LiveState::Idle) m_states.insert(m_graph.nodes[size_t(node)].key, s);
    }
}

void LiveModel::push(Pending p)
{
    const QMutexLocker lock(&m_mutex);
    m_pending.push_back(std::move(p));
}

void LiveModel::taskChanged(const player::TaskEvent &e)
{
    push({Pending::Kind::Task, e.task, e.by, int(e.state), e.byName});
}

void LiveModel::actionChanged(const player::ActionEvent &e)
{
    push({Pending::Kind::Action, e.action.id, -1, int(e.state), {}});
}

void LiveModel::linkFired(const player::LinkEvent &e)
{
    const QChar point = e.point == player::LinkEvent::Point::Fires ? u'f'
                        : e.index >= 0                             ? u's'
                        : e.point == player::LinkEvent::Point::End ? u'e'
                                                                   : u'b';
    push({Pending::Kind::Link, e.from, e.to, e.stop ? 1 : 0, point});
}

void LiveModel::perceptionFired(const player::PerceptionEvent &e)
{
    push({Pending::Kind::Perception, e.perception, -1, 0, {}});
}

void LiveModel::set(int node, LiveState s, Changes &changes)
{
    const QString &key = m_graph.nodes[size_t(node)].key;
    auto it = m_states.find(key);
    if (it == m_states.end() ? s == LiveState::Idle : *it == s) return;
    m_states.insert(key, s);
    changes.states.insert(key, s);
}

void LiveModel::apply(const Pending &p, Changes &changes)
{
    const int node = m_graph.nodeOf(p.id);
    switch (p.kind) {
    case Pending::Kind::Task: {
        if (node < 0) return;
        const auto ts = player::TaskState(p.state);
        LiveState s = LiveState::Running;
        switch (ts) {
        case player::TaskState::Queued:
            s = LiveState::Queued;
            break;
        case player::TaskState::Running:
        case player::TaskState::Resumed:
        case player::TaskState::Restarted:
            s = LiveState::Running;
            break;
        case player::TaskState::Preempted:
            s = LiveState::Preempted;
            break;
        case player::TaskState::Ended:
            s = LiveState::Finished;
            break;
        case player::TaskState::Stopped:
            s = LiveState::Stopped;
            break;
        }
        const QString &key = m_graph.nodes[size_t(node)].key;
        if (ts == player::TaskState::Preempted)
            m_preemptedBy.insert(key, p.text);
        else
            m_preemptedBy.remove(key);
        if (ts == player::TaskState::Restarted || ts == player::TaskState::Ended ||
            ts == player::TaskState::Stopped) {
            // What ran inside the task is over (or starts again).
            const LiveState inner = ts == player::TaskState::Restarted ? LiveState::Idle
                                    : ts == player::TaskState::Ended   ? LiveState::Finished
                                                                       : LiveState::Stopped;
            for (size_t i = size_t(node) + 1; i < m_graph.nodes.size(); ++i) {
                int a = m_graph.nodes[i].parent;
                while (a >= 0 && a != node)
                    a = m_graph.nodes[size_t(a)].parent;
                if (a != node) break; // descendants follow their task in document order
                if (ts == player::TaskState::Restarted || active(state(m_graph.nodes[i].key)))
                    set(int(i), inner, changes);
            }
        }
        set(node, s, changes);
        return;
    }
    case Pending::Kind::Action: {
        if (node < 0) return;
        const auto as = player::ActionState(p.state);
        set(node,
            as == player::ActionState::Began   ? LiveState::Running
            : as == player::ActionState::Ended ? LiveState::Finished
                                               : LiveState::Stopped,
            changes);
        if (as == player::ActionState::Began) // its containers run
            for (int a = m_graph.nodes[size_t(node)].parent; a >= 0;
                 a = m_graph.nodes[size_t(a)].parent)
                if (m_graph.nodes[size_t(a)].kind == GraphNode::Kind::Container)
                    set(a, LiveState::Running, changes);
        return;
    }
    case Pending::Kind::Link: {
        const QString exact = linkKey(p.id, p.other, p.state != 0, p.text.at(0));
        QString edge = m_linkEdge.value(exact);
        if (edge.isEmpty()) edge = m_linkEdge.value(linkKey(p.id, p.other, p.state != 0, u'*'));
        if (!edge.isEmpty() && !changes.links.contains(edge)) changes.links << edge;
        return;
    }
    case Pending::Kind::Perception:
        if (node >= 0) {
            const QString &key = m_graph.nodes[size_t(node)].key;
            if (!changes.fired.contains(key)) changes.fired << key;
        }
        return;
    }
}

LiveModel::Changes LiveModel::take()
{
    std::vector<Pending> pending;
    {
        const QMutexLocker lock(&m_mutex);
        pending.swap(m_pending);
    }
    Changes changes;
    for (const Pending &p : pending)
        apply(p, changes);
    return changes;
}

QStringList LiveModel::running() const
{
    std::vector<int> nodes;
    for (auto it = m_states.cbegin(); it != m_states.cend(); ++it) {
        if (*it != LiveState::Running) continue;
        const int i = nodeOfKey(it.key());
        if (i < 0) continue;
        const GraphNode::Kind k = m_graph.nodes[size_t(i)].kind;
        if (k == GraphNode::Kind::Task || k == GraphNode::Kind::Action) nodes.push_back(i);
    }
    std::sort(nodes.begin(), nodes.end());
    QStringList keys;
    for (int i : nodes)
        keys << m_graph.nodes[size_t(i)].key;
    return keys;
}

QString conditionText(const script::ExprTree &tree)
{
    using Op = script::Expr::Op;
    std::function<QString(int)> text = [&](int i) -> QString {
        if (i < 0 || i >= int(tree.nodes.size())) return {};
        const script::Expr &e = tree.node(i);
        switch (e.op) {
        case Op::Literal:
            return e.literal.display();
        case Op::State:
            return e.entity.toString() + u'.' + e.state.toString();
        case Op::Not:
            return u'!' + text(e.lhs);
        case Op::Neg:
            return u'-' + text(e.lhs);
        default: {
            if (e.lhs < 0 || e.rhs < 0) return {};
            const script::Expr &l = tree.node(e.lhs);
            const bool group = l.op == Op::And || l.op == Op::Or;
            QString left = text(e.lhs);
            if (group && e.op != l.op) left = u'(' + left + u')';
            return left + u' ' + script::opSymbol(e.op) + u' ' + text(e.rhs);
        }
        }
    };
    return text(tree.root);
}

namespace {

QString nodeName(const plot::Graph &graph, int node)
{
    return node >= 0 ? graph.nodes[size_t(node)].label : QString();
}

/// "user.attention = 0.7" for each state a perception reads.
QStringList readValues(const plot::Plot &plot, const plot::Perception &p, const Snapshot *snapshot)
{
    QStringList out;
    for (const auto &[entity, state] : p.reads) {
        if (entity < 0 || entity >= int(plot.entities().size())) continue;
        const plot::Entity &en = plot.entities()[size_t(entity)];
        if (state < 0 || state >= int(en.states.size())) continue;
        const QString name = en.name.toString() + u'.' + en.states[size_t(state)].name.toString();
        QString value = QStringLiteral("?");
        if (snapshot)
            for (const Snapshot::State &s : snapshot->states)
                if (s.entity == en.name && s.state == en.states[size_t(state)].name) {
                    value = s.value.toJson();
                    break;
                }
        out << name + QStringLiteral(" = ") + value;
    }
    return out;
}

QString sourceText(const plot::Plot &plot, const plot::Graph &graph, const plot::Link &l)
{
    const int n = graph.nodeOf(l.source);
    QString s = n >= 0 ? nodeName(graph, n) : QStringLiteral("?");
    switch (l.point) {
    case plot::Link::Point::Begin:
        s += QStringLiteral(".begin");
        break;
    case plot::Link::Point::End:
        s += QStringLiteral(".end");
        break;
    case plot::Link::Point::Fires:
        s += QStringLiteral(" (perception) to fire");
        break;
    }
    if (!l.label.isEmpty())
        s.insert(s.indexOf(u'.') < 0 ? s.size() : s.indexOf(u'.'),
                 u'[' + l.label.toString() + u']');
    Q_UNUSED(plot);
    return s;
}

} // namespace

QString whyText(const plot::Plot &plot, const plot::Graph &graph, int node, LiveState state,
                const Snapshot *snapshot, const QString &preemptedBy)
{
    if (node < 0 || node >= int(graph.nodes.size())) return {};
    const GraphNode &n = graph.nodes[size_t(node)];
    if (n.kind == GraphNode::Kind::Perception) {
        const plot::Perception *p = plot.perception(n.id);
        if (!p) return {};
        QStringList lines;
        if (p->trigger)
            lines << QObject::tr("It fires on its %1 trigger.")
                         .arg(p->trigger->kind == script::Trigger::Kind::OnEvent
                                  ? QStringLiteral("onEvent")
                                  : QStringLiteral("onChange"));
        if (p->condition)
            lines << (p->trigger ? QObject::tr("Condition %1 must hold then.")
                                 : QObject::tr("It fires when %1 turns true."))
                         .arg(conditionText(*p->condition));
        const QStringList values = readValues(plot, *p, snapshot);
        if (!values.isEmpty())
            lines << (snapshot ? QObject::tr("Now: %1.") : QObject::tr("Reads %1."))
                         .arg(values.join(QStringLiteral(", ")));
        if (snapshot && p->condition && !p->trigger)
            lines.prepend(QObject::tr("Silent: the condition is false because %1.")
                              .arg(values.join(QStringLiteral(", "))));
        return lines.join(u'\n');
    }
    if (n.kind != GraphNode::Kind::Task && n.kind != GraphNode::Kind::Action &&
        n.kind != GraphNode::Kind::Container)
        return {};
    const plot::Activity *a = plot.activity(n.id);
    if (!a) return {};
    if (state == LiveState::Queued && n.kind == GraphNode::Kind::Task) {
        QString behind;
        int priority = 0;
        if (snapshot && a->manager >= 0 && a->manager < int(snapshot->managers.size())) {
            const int running = snapshot->managers[size_t(a->manager)].running;
            if (const plot::Activity *r = plot.activity(running)) {
                behind = r->name.toString();
                priority = r->priority;
            }
        }
        const QString manager = a->manager >= 0 && a->manager < int(plot.managers().size())
                                    ? plot.managers()[size_t(a->manager)].name.toString()
                                    : QString();
        if (behind.isEmpty())
            return QObject::tr("Queued for task manager %1 (priority %2).")
                .arg(manager)
                .arg(a->priority);
        return QObject::tr(
                   "Queued behind %1 (priority %2) on task manager %3; its own priority is %4.")
            .arg(behind)
            .arg(priority)
            .arg(manager)
            .arg(a->priority);
    }
    if (state == LiveState::Preempted) {
        QString by = preemptedBy;
        int priority = 0;
        if (const plot::Activity *b = plot.activityNamed(by)) priority = b->priority;
        if (by.isEmpty() && snapshot && a->manager >= 0 &&
            a->manager < int(snapshot->managers.size()))
            if (const plot::Activity *r =
                    plot.activity(snapshot->managers[size_t(a->manager)].running)) {
                by = r->name.toString();
                priority = r->priority;
            }
        return QObject::tr("Preempted by %1 (priority %2); it %3 when that ends.")
            .arg(by.isEmpty() ? QObject::tr("a task of higher priority") : by)
            .arg(priority)
            .arg(a->resume == plot::Resume::Restart ? QObject::tr("restarts")
                                                    : QObject::tr("resumes"));
    }
    if (state == LiveState::Running || state == LiveState::Finished || state == LiveState::Stopped)
        return {};
    QStringList waits;
    for (const plot::Link *l : plot.linksTo(a->id))
        if (l->kind == plot::Link::Kind::StartOn) waits << sourceText(plot, graph, *l);
    if (!waits.isEmpty())
        return QObject::tr("startOn waiting for %1.").arg(waits.join(QObject::tr(" or ")));
    if (n.kind != GraphNode::Kind::Task) return {};
    QStringList starters;
    for (const plot::GraphEdge &e : graph.edges)
        if (e.to == node &&
            (e.kind == GraphEdge::Kind::StartImmediately || e.kind == GraphEdge::Kind::StartTask) &&
            e.from >= 0)
            starters << nodeName(graph, e.from);
    if (!starters.isEmpty())
        return QObject::tr("Not started yet: %1 starts it.")
            .arg(starters.join(QStringLiteral(", ")));
    return QObject::tr(
        "Nothing starts this task: no startImmediately, startOn or startTask names it.");
}

} // namespace mpml3d::editor::graph
