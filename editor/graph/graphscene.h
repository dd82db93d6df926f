#pragma once

#include "graphlayout.h"
#include "graphstyle.h"
#include "mpml/diagnostic.h"

#include <QGraphicsItem>
#include <QGraphicsScene>

namespace mpml3d::editor::graph {

class GraphScene;

/// A node: a task (with its priority), container, action, perception or the Body; filled by
/// its live state, a badge with its diagnostics, outlined when selected or found.
class NodeItem : public QGraphicsItem
{
public:
    NodeItem(const plot::GraphNode &node, int index, const QRectF &rect);
    QRectF boundingRect() const override;
    void paint(QPainter *p, const QStyleOptionGraphicsItem *, QWidget *) override;

    const plot::GraphNode &node() const { return m_node; }
    int index() const { return m_index; } ///< in the shown graph
    QRectF rect() const { return m_rect; }
    LiveState state() const { return m_state; }
    /// Repaints only when the state differs.
    void setState(LiveState s);
    void setSelectedNode(bool on);
    bool selectedNode() const { return m_selected; }
    void setFound(bool on);
    bool found() const { return m_found; }
    /// The diagnostics of its element (errors, warnings), shown as a badge.
    void setDiagnostics(int errors, int warnings, const QString &text);
    int errors() const { return m_errors; }
    int warnings() const { return m_warnings; }
    /// How many nodes a collapsed task or container hides (0: expanded).
    void setHidden(int count) { m_hidden = count; }
    int hiddenCount() const { return m_hidden; }
    /// Lights a perception that fired (fades by `level` 0..1).
    void setFlash(qreal level);
    qreal flash() const { return m_flash; }
    /// A breakpoint mark at its top left: none, one that stops (a red dot) or one that
    /// is off (a red ring); `text` says what it stops at (the tooltip).
    enum class Mark { None, Active, Off };
    void setBreakpointMark(Mark mark, const QString &text = {});
    Mark breakpointMark() const { return m_mark; }
    const QString &breakpointText() const { return m_markText; }
    /// The run is paused at this node's breakpoint (a red frame).
    void setHit(bool on);
    bool hit() const { return m_hit; }

private:
    plot::GraphNode m_node;
    int m_index;
    QRectF m_rect;
    LiveState m_state = LiveState::Idle;
    bool m_selected = false, m_found = false;
    int m_errors = 0, m_warnings = 0, m_hidden = 0;
    qreal m_flash = 0;
    Mark m_mark = Mark::None;
    QString m_markText;
    bool m_hit = false;
};

/// An edge: its route from the layout, the style of its kind, lit while it carries an event.
/// A broken edge (an unresolved reference) is a red stub with a cross and the name.
class EdgeItem : public QGraphicsItem
{
public:
    EdgeItem(const plot::GraphEdge &edge, int index, QPainterPath path, std::optional<QPointF> head,
             QPointF headFrom, std::optional<QPointF> labelAt = {});
    QRectF boundingRect() const override;
    QPainterPath shape() const override;
    void paint(QPainter *p, const QStyleOptionGraphicsItem *, QWidget *) override;
    const plot::GraphEdge &edge() const { return m_edge; }
    int index() const { return m_index; }
    const QPainterPath &path() const { return m_path; }
    void setLit(qreal level);
    qreal lit() const { return m_lit; }

private:
    /// A piece of the stroked line: painting fills only the pieces in the exposed area, and
    /// the rasterizer's cost grows with the size of what it fills (a long edge filled whole
    /// costs milliseconds, whatever little of it is exposed).
    struct Piece
    {
        QPainterPath outline;
        QRectF bounds;
    };
    /// The pieces of m_path stroked `width` wide in the style's dash pattern and caps.
    void stroke(qreal width);

    plot::GraphEdge m_edge;
    int m_index;
    QPainterPath m_path;
    QPolygonF m_head;
    EdgeStyle m_style;
    QRectF m_bounds;
    std::optional<QPointF> m_labelAt;
    qreal m_lit = 0;
    std::vector<Piece> m_pieces;
    qreal m_strokedWidth = -1; ///< the width m_pieces were stroked at
};

/// The plot graph as items: lanes by task manager, task and container frames, nodes, edges.
class GraphScene : public QGraphicsScene
{
    Q_OBJECT

public:
    explicit GraphScene(QObject *parent = nullptr);

    /// Shows `shown` (the graph with its collapsed parts left out) at `layout`'s places;
    /// `managers` names the lanes, `hidden` says what each collapsed node hides. A node or
    /// edge the layout lacks (the structure is the same but an edge is new) is drawn at
    /// its ends' places.
    /// `full` is the whole graph: its hidden nodes' elements map to their collapsed node.
    void setGraph(const plot::Graph &full, const plot::Graph &shown, const Layout &layout,
                  const QStringList &managers, const QHash<QString, int> &hidden = {});
    void clearGraph();
    const plot::Graph &graph() const { return m_graph; }

    NodeItem *nodeByKey(const QString &key) const { return m_byKey.value(key); }
    /// The node of an element (activity or perception id): its own, or the collapsed node
    /// that holds it; null if none.
    NodeItem *nodeOfElement(int element) const;
    const QList<NodeItem *> &nodes() const { return m_nodes; }
    const QList<EdgeItem *> &edges() const { return m_edges; }
    EdgeItem *edgeByKey(const QString &key) const { return m_edgeByKey.value(key); }

    /// Diagnostics as badges on the innermost node whose element holds each (by its start,
    /// a UTF-16 index given by `indexOf`).
    void setDiagnostics(const Diagnostics &diagnostics,
                        const std::function<qsizetype(const Diagnostic &)> &indexOf);
    /// The selected node (the workspace's activity), -1 for none.
    void selectElement(int element);
    /// Marks the nodes whose label contains `text` (case-insensitive); their items, in
    /// document order. Empty text: none.
    QList<NodeItem *> find(const QString &text);

Q_SIGNALS:
    /// A click on a node (its element) or on a broken edge (where its reference is).
    void nodeClicked(int element);
    void brokenEdgeClicked(const mpml3d::script::Span &span);
    /// A double click on a task or container: collapse or expand it.
    void toggleRequested(const QString &key);
    /// The context menu on a node (its key), at a global position.
    void nodeMenuRequested(const QString &key, const QPoint &screenPos);

protected:
    void contextMenuEvent(QGraphicsSceneContextMenuEvent *e) override;
    void mousePressEvent(QGraphicsSceneMouseEvent *e) override;
    void mouseDoubleClickEvent(QGraphicsSceneMouseEvent *e) override;

private:
    plot::Graph m_graph;
    QList<NodeItem *> m_nodes;
    QList<EdgeItem *> m_edges;
    QHash<QString, NodeItem *> m_byKey;
    QHash<QString, EdgeItem *> m_edgeByKey;
    QHash<int, NodeItem *> m_byElement;
    NodeItem *m_selected = nullptr;
    QList<NodeItem *> m_found;
};

} // namespace mpml3d::editor::graph
