#include "graphlayout.h"

#include <QCoreApplication>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QPointer>
#include <QThreadPool>

#include <algorithm>
#include <functional>

namespace mpml3d::editor::graph {

using plot::Graph;
using plot::GraphEdge;
using plot::GraphNode;

namespace {

/// "x,y" in dot's points, y up, to scene coordinates.
QPointF point(QStringView text, qreal top)
{
    const qsizetype comma = text.indexOf(u',');
    if (comma < 0) return {};
    return {text.left(comma).toDouble(), top - text.mid(comma + 1).toDouble()};
}

QRectF box(QStringView bb, qreal top)
{
    const auto parts = bb.split(u',');
    if (parts.size() != 4) return {};
    const qreal x0 = parts[0].toDouble(), y0 = parts[1].toDouble();
    const qreal x1 = parts[2].toDouble(), y1 = parts[3].toDouble();
    return QRectF(QPointF(x0, top - y1), QPointF(x1, top - y0)).normalized();
}

/// Whether `i` lies inside `ancestor` (itself included).
bool within(const Graph &g, int i, int ancestor)
{
    for (; i >= 0; i = g.nodes[size_t(i)].parent)
        if (i == ancestor) return true;
    return false;
}

} // namespace

QStringList edgeKeys(const Graph &graph)
{
    QStringList keys;
    keys.reserve(qsizetype(graph.edges.size()));
    QHash<QString, int> seen;
    for (const GraphEdge &e : graph.edges) {
        auto end = [&](int i) { return i >= 0 ? graph.nodes[size_t(i)].key : QStringLiteral("?"); };
        QString k = end(e.from) + QStringLiteral(" -> ") + end(e.to) +
                    QStringLiteral(" %1.%2.%3").arg(int(e.kind)).arg(int(e.point)).arg(e.subaction);
        if (e.broken) k = QStringLiteral("broken ") + k + u' ' + e.unresolved;
        const int n = ++seen[k];
        if (n > 1) k += QStringLiteral("#%1").arg(n);
        keys << k;
    }
    return keys;
}

QSet<QString> nodeKeySet(const Graph &graph)
{
    QSet<QString> keys;
    for (const GraphNode &n : graph.nodes)
        keys.insert(n.key);
    return keys;
}

Graph collapseGraph(const Graph &graph, const QSet<QString> &collapsed, QHash<QString, int> *hidden)
{
    const size_t count = graph.nodes.size();
    // Each node's representative: itself, or its outermost collapsed ancestor.
    std::vector<int> rep(count);
    for (size_t i = 0; i < count; ++i) {
        int r = int(i);
        for (int a = graph.nodes[i].parent; a >= 0; a = graph.nodes[size_t(a)].parent)
            if (collapsed.contains(graph.nodes[size_t(a)].key)) r = a;
        rep[i] = r;
    }
    Graph out;
    std::vector<int> index(count, -1);
    for (size_t i = 0; i < count; ++i) {
        if (rep[i] != int(i)) {
            if (hidden) ++(*hidden)[graph.nodes[size_t(rep[i])].key];
            continue;
        }
        index[i] = int(out.nodes.size());
        out.nodes.push_back(graph.nodes[i]);
    }
    for (GraphNode &n : out.nodes)
        if (n.parent >= 0) n.parent = index[size_t(n.parent)];
    QSet<QString> seen;
    for (GraphEdge e : graph.edges) {
        if (e.from >= 0) e.from = index[size_t(rep[size_t(e.from)])];
        if (e.to >= 0) e.to = index[size_t(rep[size_t(e.to)])];
        if (!e.broken && e.from == e.to) continue;
        out.edges.push_back(e);
    }
    // Several edges that became one (the same ends and kind) are drawn once.
    std::vector<GraphEdge> unique;
    for (const GraphEdge &e : out.edges) {
        const QString k = QStringLiteral("%1 %2 %3 %4 %5")
                              .arg(e.from)
                              .arg(e.to)
                              .arg(int(e.kind))
                              .arg(int(e.point))
                              .arg(e.broken ? e.span.begin : -1);
        if (seen.contains(k)) continue;
        seen.insert(k);
        unique.push_back(e);
    }
    out.edges = std::move(unique);
    return out;
}

QString layoutDot(const Graph &graph, const plot::Plot &plot)
{
    QString dot = plot::toDot(graph, plot);
    // Rank across the lanes' clusters: without it dot ranks each lane on its own, and the
    // tasks of a collapsed plot stand in one column per lane whatever their links.
    if (const qsizetype open = dot.indexOf(u'{'); open >= 0 && !dot.contains(u"newrank"))
        dot.insert(open + 1, QStringLiteral("\n  newrank=true;"));
    // toDot leaves the structure to the clusters, which stacks a task's insides in one
    // column; a graph small enough to lay out fast gets its Contains edges back, so that a
    // task reads left to right: itself, its containers, their actions.
    if (graph.nodes.size() > kContainsEdgesUpTo) return dot;
    const qsizetype end = dot.lastIndexOf(u'}');
    if (end < 0) return dot;
    QString extra;
    for (const GraphEdge &e : graph.edges)
        if (e.kind == GraphEdge::Kind::Contains && e.from >= 0 && e.to >= 0)
            extra += QStringLiteral("  n%1 -> n%2 [color=\"#b0b0b0\", arrowhead=none];\n")
                         .arg(e.from)
                         .arg(e.to);
    dot.insert(end, extra);
    return dot;
}

std::optional<Layout> parseJson0(const QByteArray &json, const Graph &graph, QString *error)
{
    QJsonParseError pe;
    const QJsonDocument doc = QJsonDocument::fromJson(json, &pe);
    if (!doc.isObject()) {
        if (error) *error = QStringLiteral("dot's output is not JSON: %1").arg(pe.errorString());
        return std::nullopt;
    }
    const QJsonObject root = doc.object();
    const QString bb = root.value(u"bb").toString();
    const auto bbParts = QStringView(bb).split(u',');
    if (bbParts.size() != 4) {
        if (error) *error = QStringLiteral("dot's output has no bounding box");
        return std::nullopt;
    }
    const qreal top = bbParts[3].toDouble();
    Layout layout;
    layout.bounds = box(bb, top);
    const QJsonArray objects = root.value(u"objects").toArray();
    // Object (_gvid) -> graph node index, for the nodes; the missing ends of broken edges
    // ("u<edge index>") -> their edge.
    QHash<int, int> nodeOfObject, brokenOfObject;
    for (const QJsonValue &v : objects) {
        const QJsonObject o = v.toObject();
        const QString name = o.value(u"name").toString();
        if (o.contains(u"pos") && name.startsWith(u'u')) {
            bool ok = false;
            const int k = QStringView(name).mid(1).toInt(&ok);
            if (ok && k >= 0 && k < int(graph.edges.size()))
                brokenOfObject.insert(o.value(u"_gvid").toInt(), k);
            continue;
        }
        if (!o.contains(u"pos") || !name.startsWith(u'n')) continue;
        bool ok = false;
        const int i = QStringView(name).mid(1).toInt(&ok);
        if (!ok || i < 0 || i >= int(graph.nodes.size())) continue;
        nodeOfObject.insert(o.value(u"_gvid").toInt(), i);
        const QPointF c = point(o.value(u"pos").toString(), top);
        const qreal w = o.value(u"width").toString().toDouble() * 72;
        const qreal h = o.value(u"height").toString().toDouble() * 72;
        layout.nodes.insert(graph.nodes[size_t(i)].key, QRectF(c.x() - w / 2, c.y() - h / 2, w, h));
    }
    // Subtree sizes, to tell which task or container a cluster frames.
    std::vector<int> subtree(graph.nodes.size(), 1);
    for (size_t i = graph.nodes.size(); i-- > 0;)
        if (graph.nodes[i].parent >= 0) subtree[size_t(graph.nodes[i].parent)] += subtree[i];
    // Clusters, the smallest first: of two with the same nodes (a lane of one task), the
    // inner one frames the task and the outer one is the lane.
    std::vector<QJsonObject> clusters;
    for (const QJsonValue &v : objects)
        if (v.toObject().contains(u"bb") && v.toObject().contains(u"nodes"))
            clusters.push_back(v.toObject());
    auto area = [top](const QJsonObject &o) {
        const QRectF r = box(o.value(u"bb").toString(), top);
        return r.width() * r.height();
    };
    std::stable_sort(clusters.begin(), clusters.end(),
                     [&](const QJsonObject &a, const QJsonObject &b) { return area(a) < area(b); });
    for (const QJsonObject &o : clusters) {
        std::vector<int> members;
        for (const QJsonValue &m : o.value(u"nodes").toArray())
            if (auto it = nodeOfObject.constFind(m.toInt()); it != nodeOfObject.cend())
                members.push_back(*it);
        if (members.empty()) continue;
        const QRectF frame = box(o.value(u"bb").toString(), top);
        // The outermost member: a cluster of a task or container holds exactly its subtree.
        int outer = members.front();
        for (int m : members)
            if (within(graph, outer, m)) outer = m;
        const bool exact = int(members.size()) == subtree[size_t(outer)] &&
                           std::all_of(members.begin(), members.end(),
                                       [&](int m) { return within(graph, m, outer); });
        const GraphNode &on = graph.nodes[size_t(outer)];
        const QString name = o.value(u"name").toString();
        if (exact && !name.contains(u"lane") && !layout.frames.contains(on.key) &&
            (on.kind == GraphNode::Kind::Task || on.kind == GraphNode::Kind::Container) &&
            members.size() > 1) {
            layout.frames.insert(on.key, frame);
            continue;
        }
        const int manager = graph.nodes[size_t(members.front())].manager;
        const bool oneLane =
            manager >= 0 && std::all_of(members.begin(), members.end(), [&](int m) {
                return graph.nodes[size_t(m)].manager == manager;
            });
        const QString lane = QStringLiteral("lane:%1").arg(manager);
        if (oneLane && frame.width() * frame.height() >
                           layout.frames.value(lane).width() * layout.frames.value(lane).height())
            layout.frames.insert(lane, frame);
    }
    // Edges: by their id ("e<index>") where the DOT gave one, else in order by their ends.
    const QStringList keys = edgeKeys(graph);
    std::vector<bool> taken(graph.edges.size(), false);
    for (const QJsonValue &v : root.value(u"edges").toArray()) {
        const QJsonObject o = v.toObject();
        int k = -1;
        const QString id = o.value(u"id").toString();
        if (id.startsWith(u'e')) {
            bool ok = false;
            k = QStringView(id).mid(1).toInt(&ok);
            if (!ok || k < 0 || k >= int(graph.edges.size())) k = -1;
        }
        if (k < 0) {
            const int tail = o.value(u"tail").toInt(), head = o.value(u"head").toInt();
            k = brokenOfObject.value(tail, brokenOfObject.value(head, -1));
        }
        if (k < 0) {
            const int from = nodeOfObject.value(o.value(u"tail").toInt(), -1);
            const int to = nodeOfObject.value(o.value(u"head").toInt(), -1);
            for (size_t j = 0; j < graph.edges.size() && k < 0; ++j)
                if (!taken[j] && graph.edges[j].from == from && graph.edges[j].to == to) k = int(j);
        }
        if (k < 0 || keys[k].isEmpty()) continue;
        taken[size_t(k)] = true;
        EdgeRoute route;
        for (QStringView part :
             QStringView(o.value(u"pos").toString()).split(u' ', Qt::SkipEmptyParts)) {
            if (part.startsWith(u"e,"))
                route.head = point(part.mid(2), top);
            else if (part.startsWith(u"s,"))
                route.tail = point(part.mid(2), top);
            else
                route.spline << point(part, top);
        }
        if (o.contains(u"lp")) route.label = point(o.value(u"lp").toString(), top);
        if (!route.spline.isEmpty()) layout.edges.insert(keys[k], route);
    }
    return layout;
}

void anchorTo(Layout &next, const Layout &previous)
{
    QPointF sum;
    int n = 0;
    for (auto it = next.nodes.cbegin(); it != next.nodes.cend(); ++it) {
        const auto old = previous.nodes.constFind(it.key());
        if (old == previous.nodes.cend()) continue;
        sum += old->center() - it->center();
        ++n;
    }
    if (n == 0) return;
    const QPointF d = sum / n;
    next.bounds.translate(d);
    for (QRectF &r : next.nodes)
        r.translate(d);
    for (QRectF &r : next.frames)
        r.translate(d);
    for (EdgeRoute &e : next.edges) {
        e.spline.translate(d);
        if (e.head) *e.head += d;
        if (e.tail) *e.tail += d;
        if (e.label) *e.label += d;
    }
}

Layouter::Layouter(QObject *parent) : QObject(parent) {}

Layouter::~Layouter()
{
    *m_alive = false;
    if (m_process) {
        m_process->disconnect(this);
        m_process->kill();
        m_process->waitForFinished(1000);
        delete m_process;
    }
}

void Layouter::start(const Graph &graph, const QString &dot)
{
    const quint64 generation = ++m_generation;
    if (m_process) { // superseded: its result is of no use
        m_process->disconnect(this);
        m_process->kill();
        m_process->deleteLater();
        m_process = nullptr;
    }
    m_graph = graph;
    auto *p = new QProcess(this);
    m_process = p;
    connect(p, &QProcess::errorOccurred, this, [this, p, generation](QProcess::ProcessError e) {
        if (e != QProcess::FailedToStart || p != m_process) return;
        m_process = nullptr;
        p->deleteLater();
        if (generation == m_generation)
            Q_EMIT failed(tr("Graphviz's dot program could not be started (%1): install Graphviz "
                             "(the graphviz package) to see the plot graph.")
                              .arg(p->errorString()));
    });
    connect(p, &QProcess::finished, this, [this, p, generation](int code, QProcess::ExitStatus s) {
        finishProcess(p, generation, code, s);
    });
    p->start(m_program, {QStringLiteral("-Tjson0")});
    p->write(dot.toUtf8());
    p->closeWriteChannel();
}

void Layouter::finishProcess(QProcess *p, quint64 generation, int exitCode, QProcess::ExitStatus s)
{
    if (p != m_process) return;
    m_process = nullptr;
    p->deleteLater();
    if (generation != m_generation) return;
    if (s != QProcess::NormalExit || exitCode != 0) {
        const QString said = QString::fromUtf8(p->readAllStandardError()).trimmed();
        Q_EMIT failed(s != QProcess::NormalExit
                          ? tr("Graphviz's dot crashed while laying out the graph.")
                          : tr("Graphviz's dot could not lay out the graph: %1").arg(said));
        return;
    }
    const QByteArray out = p->readAllStandardOutput();
    ++m_parsing;
    QPointer<Layouter> self(this);
    QThreadPool::globalInstance()->start([self, out, graph = m_graph, generation, alive = m_alive] {
        QString error;
        std::optional<Layout> layout = parseJson0(out, graph, &error);
        QMetaObject::invokeMethod(
            QCoreApplication::instance(),
            [self, alive, generation, layout = std::move(layout), error] {
                if (!*alive || !self) return;
                --self->m_parsing;
                if (generation != self->m_generation) return;
                if (layout)
                    Q_EMIT self->laidOut(*layout);
                else
                    Q_EMIT self->failed(error);
            },
            Qt::QueuedConnection);
    });
}

} // namespace mpml3d::editor::graph
