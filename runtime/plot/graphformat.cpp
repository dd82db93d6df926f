// The plot graph as text: Graphviz DOT (what the view lays out and `mpml3d graph` prints)
// and the JSON of `mpml3d graph --format json`.
#include "graph.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>

#include <functional>

namespace mpml3d::plot {

namespace {

/// A DOT string literal.
QString quoted(const QString &s)
{
    QString out;
    out.reserve(s.size() + 2);
    out += u'"';
    for (QChar c : s) {
        if (c == u'"' || c == u'\\')
            out += u'\\';
        else if (c == u'\n') {
            out += QStringLiteral("\\n");
            continue;
        } else if (c == u'\r')
            continue;
        out += c;
    }
    out += u'"';
    return out;
}

QString dotAttributes(const GraphEdgeStyle &s, const QString &label)
{
    QString out = QStringLiteral("color=%1, penwidth=%2").arg(quoted(s.color)).arg(s.width);
    if (s.line == GraphEdgeStyle::Line::Dashed) out += QStringLiteral(", style=dashed");
    if (s.line == GraphEdgeStyle::Line::Dotted) out += QStringLiteral(", style=dotted");
    if (s.head == GraphEdgeStyle::Head::Tee) out += QStringLiteral(", arrowhead=tee");
    if (s.head == GraphEdgeStyle::Head::None) out += QStringLiteral(", arrowhead=none");
    if (!label.isEmpty())
        out += QStringLiteral(", label=%1, fontcolor=%2").arg(quoted(label), quoted(s.color));
    return out;
}

QString nodeStatement(const Graph &graph, int i)
{
    const GraphNode &n = graph.nodes[size_t(i)];
    QString label = n.label.isEmpty() ? QStringLiteral("(unnamed)") : n.label;
    QString shape;
    switch (n.kind) {
    case GraphNode::Kind::Start:
        shape = QStringLiteral("shape=doublecircle, style=filled, fillcolor=\"#c8e6c9\"");
        break;
    case GraphNode::Kind::Task:
        label += QStringLiteral("\npriority %1").arg(n.priority);
        shape = QStringLiteral("shape=box, style=\"rounded,filled,bold\", fillcolor=\"#e3f2fd\"");
        break;
    case GraphNode::Kind::Container:
        shape = QStringLiteral("shape=box, style=\"rounded,dashed\"");
        break;
    case GraphNode::Kind::Action:
        shape = QStringLiteral("shape=box");
        break;
    case GraphNode::Kind::Perception:
        shape = QStringLiteral("shape=ellipse, style=filled, fillcolor=\"#fff3e0\"");
        break;
    }
    return QStringLiteral("n%1 [label=%2, %3];\n").arg(i).arg(quoted(label), shape);
}

} // namespace

QString toDot(const Graph &graph, const Plot &plot)
{
    const int n = int(graph.nodes.size());
    std::vector<std::vector<int>> children(static_cast<size_t>(n));
    for (int i = 0; i < n; ++i)
        if (graph.nodes[size_t(i)].parent >= 0)
            children[size_t(graph.nodes[size_t(i)].parent)].push_back(i);

    QString out;
    out += QStringLiteral("digraph plot {\n"
                          "  rankdir=LR;\n"
                          "  node [fontname=\"sans-serif\", fontsize=10];\n"
                          "  edge [fontname=\"sans-serif\", fontsize=9];\n");
    // A task or container and everything in it: a cluster holding its own node.
    std::function<void(int, int)> nest = [&](int i, int depth) {
        const QString indent(2 * depth, u' ');
        if (children[size_t(i)].empty()) {
            out += indent + nodeStatement(graph, i);
            return;
        }
        out += indent + QStringLiteral("subgraph cluster_n%1 {\n").arg(i);
        out += indent + QStringLiteral("  label=\"\";\n");
        out += indent + QStringLiteral("  style=rounded;\n");
        out += indent + QStringLiteral("  ") + nodeStatement(graph, i);
        for (int c : children[size_t(i)])
            nest(c, depth + 1);
        out += indent + QStringLiteral("}\n");
    };
    // Lanes: one cluster per manager that has tasks, labelled with its name; its tasks in
    // document order.
    const auto &managers = plot.managers();
    std::vector<std::vector<int>> lanes(managers.size());
    for (int i = 0; i < n; ++i) {
        const GraphNode &node = graph.nodes[size_t(i)];
        if (node.kind == GraphNode::Kind::Task && node.manager >= 0 &&
            size_t(node.manager) < managers.size())
            lanes[size_t(node.manager)].push_back(i);
    }
    for (size_t m = 0; m < managers.size(); ++m) {
        if (lanes[m].empty()) continue;
        out += QStringLiteral("  subgraph cluster_manager%1 {\n    label=%2;\n"
                              "    style=filled;\n    fillcolor=\"#fafafa\";\n")
                   .arg(m)
                   .arg(quoted(managers[m].name.toString()));
        for (int task : lanes[m])
            nest(task, 2);
        out += QStringLiteral("  }\n");
    }
    // Start, perceptions, and anything not in a lane (a task whose manager is unknown).
    for (int i = 0; i < n; ++i) {
        const GraphNode &node = graph.nodes[size_t(i)];
        const bool laned = node.kind == GraphNode::Kind::Task && node.manager >= 0 &&
                           size_t(node.manager) < managers.size();
        if (node.kind == GraphNode::Kind::Task && !laned) nest(i, 1);
        if (node.kind == GraphNode::Kind::Start || node.kind == GraphNode::Kind::Perception)
            out += QStringLiteral("  ") + nodeStatement(graph, i);
    }
    for (size_t k = 0; k < graph.edges.size(); ++k) {
        const GraphEdge &e = graph.edges[k];
        // The nested clusters show what contains what; as edges too they cost dot ten
        // times the layout time and add nothing to the picture.
        if (e.kind == GraphEdge::Kind::Contains) continue;
        const QString attributes = dotAttributes(edgeStyle(e), e.label);
        if (e.broken) {
            // The missing end: a node of its own that says what does not resolve.
            out += QStringLiteral("  u%1 [label=%2, shape=plaintext, fontcolor=\"#d50000\"];\n")
                       .arg(k)
                       .arg(quoted(QStringLiteral("? ") + e.unresolved));
            const QString from =
                e.from >= 0 ? QStringLiteral("n%1").arg(e.from) : QStringLiteral("u%1").arg(k);
            const QString to =
                e.to >= 0 ? QStringLiteral("n%1").arg(e.to) : QStringLiteral("u%1").arg(k);
            out += QStringLiteral("  %1 -> %2 [%3];\n")
                       .arg(from, to, dotAttributes(edgeStyle(e), QString()));
            continue;
        }
        out += QStringLiteral("  n%1 -> n%2 [%3];\n").arg(e.from).arg(e.to).arg(attributes);
    }
    out += QStringLiteral("}\n");
    return out;
}

QByteArray toJson(const Graph &graph, const Plot &plot)
{
    const SourceMap &lines = plot.document()->sourceMap();
    const auto &managers = plot.managers();
    auto nodeRef = [](int i) { return i >= 0 ? QJsonValue(i) : QJsonValue(QJsonValue::Null); };
    QJsonArray nodes;
    for (size_t i = 0; i < graph.nodes.size(); ++i) {
        const GraphNode &n = graph.nodes[i];
        QJsonObject o;
        o[QStringLiteral("id")] = int(i);
        o[QStringLiteral("element")] = n.id;
        o[QStringLiteral("kind")] = kindName(n.kind);
        o[QStringLiteral("name")] = n.label;
        o[QStringLiteral("key")] = n.key;
        o[QStringLiteral("line")] = n.line;
        o[QStringLiteral("manager")] = n.manager >= 0 && size_t(n.manager) < managers.size()
                                           ? QJsonValue(managers[size_t(n.manager)].name.toString())
                                           : QJsonValue(QJsonValue::Null);
        if (n.kind == GraphNode::Kind::Task) o[QStringLiteral("priority")] = n.priority;
        o[QStringLiteral("parent")] = nodeRef(n.parent);
        if (n.kind == GraphNode::Kind::Container || n.kind == GraphNode::Kind::Action)
            o[QStringLiteral("elementKind")] = plot.document()->element(n.id).name.toString();
        nodes.append(o);
    }
    QJsonArray edges;
    for (const GraphEdge &e : graph.edges) {
        QJsonObject o;
        o[QStringLiteral("kind")] = kindName(e.kind);
        o[QStringLiteral("point")] = pointName(e.point);
        o[QStringLiteral("from")] = nodeRef(e.from);
        o[QStringLiteral("to")] = nodeRef(e.to);
        if (!e.label.isEmpty()) o[QStringLiteral("label")] = e.label;
        if (e.subaction >= 0) o[QStringLiteral("subaction")] = e.subaction + 1;
        o[QStringLiteral("line")] = lines.pos(e.span.begin).line;
        if (e.broken) {
            o[QStringLiteral("broken")] = true;
            o[QStringLiteral("unresolved")] = e.unresolved;
        }
        edges.append(o);
    }
    QJsonObject root;
    root[QStringLiteral("file")] = plot.document()->fileName;
    root[QStringLiteral("nodes")] = nodes;
    root[QStringLiteral("edges")] = edges;
    return QJsonDocument(root).toJson(QJsonDocument::Indented);
}

} // namespace mpml3d::plot
