// The plot graph (issue 18) from the resolved plot: nodes for the Body, tasks, their
// containers and actions, and perceptions; an edge per link of the plot, per start/stopTask
// argument and per reference that makes no link.
#include "graph.h"

#include "mpml/registry.h"

#include <QHash>

#include <algorithm>

namespace mpml3d::plot {

int Graph::nodeOf(int element) const
{
    // Start is the Body, which comes before every activity and perception in the document:
    // the nodes are in element order.
    auto it = std::lower_bound(nodes.begin(), nodes.end(), element,
                               [](const GraphNode &n, int e) { return n.id < e; });
    return it != nodes.end() && it->id == element ? int(it - nodes.begin()) : -1;
}

namespace {

bool isTaskCommand(const Activity &a, QStringView name)
{
    return a.spec && a.command && a.command->entity == u"scene" && a.spec->name == name;
}

/// What an unnamed action shows: its command as written, `yuki.speak`.
QString commandLabel(const Activity &a, const Document &doc)
{
    if (!a.command) return doc.element(a.id).name.toString();
    if (a.command->entity.isEmpty()) return a.command->name.toString();
    return a.command->entity.toString() + u'.' + a.command->name.toString();
}

/// The point of a startOn/stopOn link: which event of the source it listens to.
GraphEdge::Point pointOf(const Link &l, const Plot &plot)
{
    if (l.point == Link::Point::Fires) return GraphEdge::Point::Fires;
    if (!l.label.isEmpty()) {
        const Activity *source = plot.activity(l.source);
        if (source && source->spec && source->spec->behaviour.subactions == lang::Subactions::Words)
            return GraphEdge::Point::Word;
        return GraphEdge::Point::Phase;
    }
    return l.point == Link::Point::End ? GraphEdge::Point::End : GraphEdge::Point::Begin;
}

QString linkLabel(const Link &l, GraphEdge::Point point)
{
    const QString event =
        l.point == Link::Point::End ? QStringLiteral("end") : QStringLiteral("begin");
    switch (point) {
    case GraphEdge::Point::Word:
        return QStringLiteral("word %1 %2").arg(l.label, event);
    case GraphEdge::Point::Phase:
        return QStringLiteral("%1 %2").arg(l.label, event);
    case GraphEdge::Point::Fires:
        return QStringLiteral("fires");
    default:
        return event;
    }
}

/// A key not yet taken: `key`, else `key#2`, `key#3`, ... (duplicate names are errors, but
/// their graph is still drawn).
QString uniqueKey(QHash<QString, int> &taken, const QString &key)
{
    int &count = taken[key];
    ++count;
    return count == 1 ? key : key + u'#' + QString::number(count);
}

} // namespace

Graph buildGraph(const Plot &plot)
{
    Graph g;
    const Document &doc = *plot.document();
    const SourceMap &lines = doc.sourceMap();
    auto lineOf = [&](Span s) { return lines.pos(s.begin).line; };
    QHash<QString, int> taken;

    if (plot.body() >= 0) {
        GraphNode start;
        start.kind = GraphNode::Kind::Start;
        start.id = plot.body();
        start.label = QStringLiteral("start");
        start.key = uniqueKey(taken, QStringLiteral("start"));
        start.element = lang::ElementKind::Body;
        start.span = doc.element(plot.body()).span;
        start.line = lineOf(start.span);
        g.nodes.push_back(std::move(start));
    }

    // Activities and perceptions, merged in document order.
    const auto &activities = plot.activities();
    const auto &perceptions = plot.perceptions();
    QHash<int, int> childIndex; ///< activity id -> its place among its parent's children
    for (const Activity &a : activities)
        for (size_t k = 0; k < a.children.size(); ++k)
            childIndex.insert(a.children[k], int(k));
    int unnamedTasks = 0, unnamedPerceptions = 0;
    size_t ai = 0, pi = 0;
    while (ai < activities.size() || pi < perceptions.size()) {
        const bool takeActivity =
            pi == perceptions.size() ||
            (ai < activities.size() && activities[ai].id < perceptions[pi].id);
        GraphNode n;
        if (takeActivity) {
            const Activity &a = activities[ai++];
            n.id = a.id;
            n.element = a.kind;
            n.span = a.span;
            if (a.kind == lang::ElementKind::Task) {
                n.kind = GraphNode::Kind::Task;
                n.manager = a.manager;
                n.priority = a.priority;
                n.label = a.name.toString();
                n.key = uniqueKey(taken, a.name.isEmpty()
                                             ? QStringLiteral("task#%1").arg(++unnamedTasks)
                                             : QStringLiteral("task:") + n.label);
            } else {
                n.kind = a.kind == lang::ElementKind::Action ? GraphNode::Kind::Action
                                                             : GraphNode::Kind::Container;
                n.parent = g.nodeOf(a.parent);
                const GraphNode *parent = n.parent >= 0 ? &g.nodes[size_t(n.parent)] : nullptr;
                n.manager = parent ? parent->manager : -1;
                const QString elementName = doc.element(a.id).name.toString();
                n.label = !a.name.isEmpty()                     ? a.name.toString()
                          : a.kind == lang::ElementKind::Action ? commandLabel(a, doc)
                                                                : elementName;
                // Named: the name (unique among activities); unnamed: its place in its
                // parent, so that an edit elsewhere leaves it alone.
                n.key =
                    uniqueKey(taken, !a.name.isEmpty()
                                         ? elementName.toLower() + u':' + a.name.toString()
                                         : (parent ? parent->key : QString()) + u'/' + elementName +
                                               QString::number(childIndex.value(a.id, 0)));
            }
        } else {
            const Perception &p = perceptions[pi++];
            n.kind = GraphNode::Kind::Perception;
            n.id = p.id;
            n.element = lang::ElementKind::Perception;
            n.span = p.span;
            n.label = p.name.toString();
            n.key = uniqueKey(taken, p.name.isEmpty()
                                         ? QStringLiteral("perception#%1").arg(++unnamedPerceptions)
                                         : QStringLiteral("perception:") + n.label);
        }
        n.line = lineOf(n.span);
        g.nodes.push_back(std::move(n));
    }

    // Structure.
    for (size_t i = 0; i < g.nodes.size(); ++i)
        if (g.nodes[i].parent >= 0) {
            GraphEdge e;
            e.kind = GraphEdge::Kind::Contains;
            e.from = g.nodes[i].parent;
            e.to = int(i);
            e.span = g.nodes[i].span;
            g.edges.push_back(std::move(e));
        }
    // The plot's links.
    for (const Link &l : plot.links()) {
        GraphEdge e;
        e.from = g.nodeOf(l.source);
        e.to = g.nodeOf(l.target);
        if (e.from < 0 || e.to < 0) continue; // not in the body: the plot has no such link
        e.span = l.span;
        e.subaction = l.subaction;
        if (l.kind == Link::Kind::StartImmediately) {
            e.kind = GraphEdge::Kind::StartImmediately;
        } else {
            e.kind =
                l.kind == Link::Kind::StartOn ? GraphEdge::Kind::StartOn : GraphEdge::Kind::StopOn;
            e.point = pointOf(l, plot);
            e.label = linkLabel(l, e.point);
        }
        g.edges.push_back(std::move(e));
    }
    // scene.startTask / stopTask: the action to the task its argument names.
    for (const Reference &r : plot.references()) {
        if (r.use != Use::Argument || r.target != Target::Activity) continue;
        const Activity *a = plot.activity(r.element);
        if (!a || a->task != r.index) continue;
        const bool starts = isTaskCommand(*a, u"startTask");
        if (!starts && !isTaskCommand(*a, u"stopTask")) continue;
        GraphEdge e;
        e.kind = starts ? GraphEdge::Kind::StartTask : GraphEdge::Kind::StopTask;
        e.from = g.nodeOf(a->id);
        e.to = g.nodeOf(r.index);
        if (e.from < 0 || e.to < 0) continue;
        e.span = r.span;
        e.label = starts ? QStringLiteral("startTask") : QStringLiteral("stopTask");
        g.edges.push_back(std::move(e));
    }
    // References that make no link: broken edges from (or to) the element they are in.
    for (const Unresolved &u : plot.unresolved()) {
        GraphEdge e;
        e.broken = true;
        e.span = u.span;
        e.unresolved = doc.text.mid(u.span.begin, u.span.end - u.span.begin);
        e.label = e.unresolved;
        const int at = g.nodeOf(u.element);
        if (at < 0) continue;
        switch (u.use) {
        case Use::StartOn:
        case Use::StopOn:
            // The name is the source: what would fire the link.
            e.kind = u.use == Use::StartOn ? GraphEdge::Kind::StartOn : GraphEdge::Kind::StopOn;
            e.to = at;
            break;
        case Use::StartImmediately:
            e.kind = GraphEdge::Kind::StartImmediately;
            e.from = at;
            break;
        case Use::Argument: {
            const Activity *a = plot.activity(u.element);
            if (!a) continue;
            e.kind = isTaskCommand(*a, u"stopTask") ? GraphEdge::Kind::StopTask
                                                    : GraphEdge::Kind::StartTask;
            e.from = at;
            break;
        }
        default:
            continue;
        }
        g.edges.push_back(std::move(e));
    }
    return g;
}

GraphEdgeStyle edgeStyle(GraphEdge::Kind kind, GraphEdge::Point point, bool broken)
{
    using K = GraphEdge::Kind;
    using P = GraphEdge::Point;
    using L = GraphEdgeStyle::Line;
    using H = GraphEdgeStyle::Head;
    GraphEdgeStyle s;
    if (broken) {
        s.color = QStringLiteral("#d50000");
        s.line = L::Dashed;
        s.width = 2;
        s.head = kind == K::StopOn || kind == K::StopTask ? H::Tee : H::Normal;
        return s;
    }
    switch (kind) {
    case K::Contains:
        s.color = QStringLiteral("#9e9e9e");
        s.head = H::None;
        break;
    case K::StartImmediately:
        s.color = QStringLiteral("#2e7d32");
        s.width = 2.5;
        break;
    case K::StartOn:
    case K::StopOn: {
        const bool start = kind == K::StartOn;
        s.head = start ? H::Normal : H::Tee;
        s.width = 1.5;
        switch (point) {
        case P::Fires:
            s.color = start ? QStringLiteral("#ef6c00") : QStringLiteral("#ad1457");
            s.width = 2;
            break;
        case P::Begin:
            s.color = start ? QStringLiteral("#1565c0") : QStringLiteral("#c62828");
            break;
        case P::End:
            s.color = start ? QStringLiteral("#0d47a1") : QStringLiteral("#8e0000");
            s.width = 2;
            break;
        case P::Word:
            s.color = start ? QStringLiteral("#00838f") : QStringLiteral("#c62828");
            s.line = L::Dashed;
            break;
        case P::Phase:
            s.color = start ? QStringLiteral("#558b2f") : QStringLiteral("#c62828");
            s.line = L::Dotted;
            break;
        case P::None:
            s.color = start ? QStringLiteral("#1565c0") : QStringLiteral("#c62828");
            break;
        }
        break;
    }
    case K::StartTask:
        s.color = QStringLiteral("#6a1b9a");
        s.line = L::Dashed;
        s.width = 2;
        break;
    case K::StopTask:
        s.color = QStringLiteral("#6a1b9a");
        s.line = L::Dashed;
        s.width = 2;
        s.head = H::Tee;
        break;
    }
    return s;
}

std::vector<GraphLegendEntry> graphLegend()
{
    using K = GraphEdge::Kind;
    using P = GraphEdge::Point;
    const lang::Registry &r = lang::Registry::builtin();
    auto attributeDoc = [&](QStringView element, QStringView attribute) {
        const lang::ElementSpec *e = r.element(element);
        const lang::AttributeSpec *a = e ? e->attribute(attribute) : nullptr;
        return a ? a->doc : QString();
    };
    auto commandDoc = [&](QStringView command) {
        const lang::EntityTypeSpec *scene = r.entityType(u"scene");
        const lang::CommandSpec *c = scene ? scene->command(command) : nullptr;
        return c ? c->doc : QString();
    };
    std::vector<GraphLegendEntry> out;
    out.push_back({K::Contains, P::None, QStringLiteral("contains"),
                   QStringLiteral("A task or container and what it performs (structure, not "
                                  "a link)."),
                   false});
    out.push_back({K::StartImmediately, P::None, QStringLiteral("startImmediately"),
                   attributeDoc(u"Body", u"startImmediately"), false});
    const struct
    {
        P point;
        const char *name;
    } points[] = {{P::Begin, "begin"},
                  {P::End, "end"},
                  {P::Word, "word"},
                  {P::Phase, "phase"},
                  {P::Fires, "perception"}};
    for (K kind : {K::StartOn, K::StopOn}) {
        const QString attribute =
            kind == K::StartOn ? QStringLiteral("startOn") : QStringLiteral("stopOn");
        for (const auto &p : points)
            out.push_back({kind, p.point,
                           attribute + QStringLiteral(" \u2026 ") + QLatin1String(p.name),
                           attributeDoc(u"Action", attribute), false});
    }
    out.push_back({K::StartTask, P::None, QStringLiteral("scene.startTask"),
                   commandDoc(u"startTask"), false});
    out.push_back(
        {K::StopTask, P::None, QStringLiteral("scene.stopTask"), commandDoc(u"stopTask"), false});
    out.push_back({K::StartOn, P::None, QStringLiteral("unresolved"),
                   QStringLiteral("A reference that names nothing, or the wrong kind of thing, "
                                  "or a subaction that does not exist: an error; it leads to "
                                  "the problem."),
                   true});
    return out;
}

QString kindName(GraphNode::Kind kind)
{
    switch (kind) {
    case GraphNode::Kind::Start:
        return QStringLiteral("start");
    case GraphNode::Kind::Task:
        return QStringLiteral("task");
    case GraphNode::Kind::Container:
        return QStringLiteral("container");
    case GraphNode::Kind::Action:
        return QStringLiteral("action");
    case GraphNode::Kind::Perception:
        return QStringLiteral("perception");
    }
    return {};
}

QString kindName(GraphEdge::Kind kind)
{
    switch (kind) {
    case GraphEdge::Kind::Contains:
        return QStringLiteral("contains");
    case GraphEdge::Kind::StartImmediately:
        return QStringLiteral("startImmediately");
    case GraphEdge::Kind::StartOn:
        return QStringLiteral("startOn");
    case GraphEdge::Kind::StopOn:
        return QStringLiteral("stopOn");
    case GraphEdge::Kind::StartTask:
        return QStringLiteral("startTask");
    case GraphEdge::Kind::StopTask:
        return QStringLiteral("stopTask");
    }
    return {};
}

QString pointName(GraphEdge::Point point)
{
    switch (point) {
    case GraphEdge::Point::None:
        return {};
    case GraphEdge::Point::Begin:
        return QStringLiteral("begin");
    case GraphEdge::Point::End:
        return QStringLiteral("end");
    case GraphEdge::Point::Word:
        return QStringLiteral("word");
    case GraphEdge::Point::Phase:
        return QStringLiteral("phase");
    case GraphEdge::Point::Fires:
        return QStringLiteral("fires");
    }
    return {};
}

} // namespace mpml3d::plot
