#pragma once

#include "plot/graph.h"

#include <QColor>
#include <QPen>

namespace mpml3d::editor::graph {

/// How the view draws one kind of edge: plot::edgeStyle (what toDot and `mpml3d graph`
/// use too) in Qt's terms.
struct EdgeStyle
{
    enum class Head { None, Normal, Tee };
    QColor colour;
    Qt::PenStyle dash = Qt::SolidLine;
    Head head = Head::Normal;
    qreal width = 1.4;
};

/// The style of an edge of `kind` listening to `point`, or of a broken one.
EdgeStyle qtEdgeStyle(plot::GraphEdge::Kind kind, plot::GraphEdge::Point point,
                      bool broken = false);

/// What a node shows while the presentation plays.
enum class LiveState {
    Idle,    ///< not started (or no run)
    Waiting, ///< its container reached it; it waits for its startOn event
    Queued,  ///< a task waiting for its manager, an action for its channel
    Running,
    Preempted, ///< a task interrupted by one of higher priority, waiting to resume
    Finished,
    Stopped,
};
QString liveStateName(LiveState s);
/// The fill of a node in that state (Idle: the kind's own colour).
QColor liveStateColour(LiveState s);
/// The fill of an idle node of that kind.
QColor nodeColour(plot::GraphNode::Kind kind);

} // namespace mpml3d::editor::graph
