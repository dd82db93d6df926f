#pragma once

// The plot as a graph (issue 18): what the graph view draws and `mpml3d graph` prints.
// GUI-free; built from a plot::Plot, nothing is resolved here.

#include "plot/plot.h"

#include <QString>

#include <vector>

namespace mpml3d::plot {

/// One node of the plot graph.
struct GraphNode
{
    enum class Kind {
        Start,      ///< the Body: the source of startImmediately links
        Task,       ///< a Task
        Container,  ///< Parallel, Sequential or Selected inside a task
        Action,     ///< an Action
        Perception, ///< a Perception
    };
    Kind kind = Kind::Task;
    /// The element it stands for: an activity or perception id, the Body for Start. Stable
    /// across edits that do not add or remove elements before it; key() is stable across
    /// more (use it to keep a node's place after an edit).
    int id = -1;
    /// The enclosing node's index in Graph::nodes (a task for its top containers and
    /// actions, a container for its children); -1 for tasks, perceptions and Start.
    int parent = -1;
    /// The lane: index into Plot::managers() for tasks and everything inside them; -1 for
    /// perceptions and Start.
    int manager = -1;
    int priority = 0; ///< tasks: their priority
    QString label;    ///< what the node shows: the name, or for an unnamed action its command
    /// Stable identity across edits of attribute values and elements added elsewhere:
    /// "start"; "task:NAME", "perception:NAME"; a named container or action
    /// "ELEMENT:NAME" ("action:q1", "parallel:p"); an unnamed one its parent's key, '/',
    /// its element and its place among the parent's children ("task:intro/Parallel0").
    /// Unique in a graph: a repeated key (duplicate names, an error) gets "#2", "#3", ...
    QString key;
    lang::ElementKind element = lang::ElementKind::Unknown; ///< Sequential, Parallel, ...
    Span span;    ///< the element in the document (UTF-16 indices)
    int line = 0; ///< 1-based line of the element's start tag
};

/// One edge of the plot graph.
struct GraphEdge
{
    enum class Kind {
        Contains,         ///< a task or container holds a child (structure, not a link)
        StartImmediately, ///< Body startImmediately → task
        StartOn,          ///< source's event (point) starts target
        StopOn,           ///< source's event (point) stops target
        StartTask,        ///< an action's scene.startTask(...) → the task it starts
        StopTask,         ///< an action's scene.stopTask(...) → the task it stops
    };
    /// Which event of the source it listens to (StartOn, StopOn).
    enum class Point {
        None,  ///< Contains, StartImmediately, StartTask, StopTask
        Begin, ///< the source activity begins
        End,   ///< the source activity ends
        Word,  ///< a word of the source's utterance (subaction)
        Phase, ///< a gesture phase of the source (subaction or label)
        Fires, ///< the source perception fires
    };
    Kind kind = Kind::StartOn;
    Point point = Point::None;
    int from = -1; ///< node index; -1 for a broken link (see `broken`)
    int to = -1;   ///< node index; -1 for a broken link
    int subaction = -1;
    QString label; ///< what the edge shows: "end", "word 3", "stroke", ...
    Span span;     ///< the reference in the document that makes the link
    /// The reference makes no link (an unknown name, the wrong kind of thing, a subaction
    /// that does not exist; Plot::unresolved()): the edge leads to the problem at `span`,
    /// one of from/to is -1 (the source for startOn/stopOn, the task for startImmediately
    /// and startTask/stopTask), point is None and `unresolved` (and `label`) is the
    /// reference as written.
    bool broken = false;
    QString unresolved;
};

/// One entry of the legend: an edge style the view draws, described from the language
/// registry's text for the attribute or command that makes it.
struct GraphLegendEntry
{
    GraphEdge::Kind kind = GraphEdge::Kind::StartOn;
    GraphEdge::Point point = GraphEdge::Point::None;
    QString name;        ///< "startOn … end", "scene.startTask"
    QString description; ///< from the registry
    bool broken = false; ///< the entry for broken edges (drawn with edgeStyle(..., true))
};

/// How an edge is drawn, the same in the view and in toDot().
struct GraphEdgeStyle
{
    enum class Line { Solid, Dashed, Dotted };
    enum class Head { Normal, Tee, None }; ///< Tee: the link stops its target
    QString color;                         ///< "#rrggbb"
    Line line = Line::Solid;
    double width = 1; ///< in points
    Head head = Head::Normal;
};
/// The style of an edge kind at a point; broken edges have one style for every kind
/// (the head still says start or stop).
GraphEdgeStyle edgeStyle(GraphEdge::Kind kind, GraphEdge::Point point, bool broken = false);
inline GraphEdgeStyle edgeStyle(const GraphEdge &e)
{
    return edgeStyle(e.kind, e.point, e.broken);
}

/// The names `mpml3d graph --format json` writes: "task", "startOn", "end", ...; the
/// point None is "".
QString kindName(GraphNode::Kind kind);
QString kindName(GraphEdge::Kind kind);
QString pointName(GraphEdge::Point point);

struct Graph
{
    std::vector<GraphNode> nodes; ///< Start (if any), then in document order
    /// Contains in document order, then the plot's links (Plot::links() order), then the
    /// startTask/stopTask arguments, then the broken edges in document order.
    std::vector<GraphEdge> edges;
    /// The node index of an element (activity, perception, Body), -1 if it has none.
    int nodeOf(int element) const;
};

/// Every node and edge of a plot, also one with errors (what does not resolve becomes a
/// broken edge when the reference is to a task, activity or perception).
Graph buildGraph(const Plot &plot);

/// The legend for every edge kind the graph view draws.
std::vector<GraphLegendEntry> graphLegend();

/// Graphviz DOT text for `graph`: lanes as clusters by manager (priority in the label),
/// tasks with their containers and actions as nested clusters, each edge kind with its
/// own style (the same the view uses). Node names are "n<index>"; a broken edge's missing
/// end is a node "u<edge index>" labelled with what does not resolve. Contains edges are
/// not written: the nested clusters show them (and dot lays out ten times faster).
QString toDot(const Graph &graph, const Plot &plot);

/// The JSON of `mpml3d graph --format json`: {"nodes": [{"id", "kind", "name", "line",
/// "manager", ...}], "edges": [{"from", "to", "kind", "point", ...}]}. A node's "id" is
/// its index in "nodes" (what an edge's "from" and "to" name; null for the missing end of
/// a broken edge), its "element" the GraphNode::id; "manager" is the manager's name (null
/// for perceptions and Start); "parent" a node index or null.
QByteArray toJson(const Graph &graph, const Plot &plot);

} // namespace mpml3d::plot
