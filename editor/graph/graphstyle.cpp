#include "graphstyle.h"

namespace mpml3d::editor::graph {

using Kind = plot::GraphEdge::Kind;
using Point = plot::GraphEdge::Point;

EdgeStyle qtEdgeStyle(Kind kind, Point point, bool broken)
{
    const plot::GraphEdgeStyle s = plot::edgeStyle(kind, point, broken);
    EdgeStyle q;
    q.colour = QColor(s.color);
    q.dash = s.line == plot::GraphEdgeStyle::Line::Dashed   ? Qt::DashLine
             : s.line == plot::GraphEdgeStyle::Line::Dotted ? Qt::DotLine
                                                            : Qt::SolidLine;
    q.head = s.head == plot::GraphEdgeStyle::Head::Tee    ? EdgeStyle::Head::Tee
             : s.head == plot::GraphEdgeStyle::Head::None ? EdgeStyle::Head::None
                                                          : EdgeStyle::Head::Normal;
    q.width = s.width;
    return q;
}

QString liveStateName(LiveState s)
{
    switch (s) {
    case LiveState::Idle:
        return QStringLiteral("idle");
    case LiveState::Waiting:
        return QStringLiteral("waiting");
    case LiveState::Queued:
        return QStringLiteral("queued");
    case LiveState::Running:
        return QStringLiteral("running");
    case LiveState::Preempted:
        return QStringLiteral("preempted");
    case LiveState::Finished:
        return QStringLiteral("finished");
    case LiveState::Stopped:
        return QStringLiteral("stopped");
    }
    return {};
}

QColor liveStateColour(LiveState s)
{
    switch (s) {
    case LiveState::Idle:
        return QColor(0xff, 0xff, 0xff);
    case LiveState::Waiting:
        return QColor(0xfd, 0xeb, 0xd0);
    case LiveState::Queued:
        return QColor(0xfc, 0xf3, 0xcf);
    case LiveState::Running:
        return QColor(0x82, 0xe0, 0x8a);
    case LiveState::Preempted:
        return QColor(0xf8, 0xc4, 0x71);
    case LiveState::Finished:
        return QColor(0xc8, 0xcf, 0xd6);
    case LiveState::Stopped:
        return QColor(0xf1, 0x94, 0x8a);
    }
    return Qt::white;
}

QColor nodeColour(plot::GraphNode::Kind kind)
{
    using K = plot::GraphNode::Kind;
    switch (kind) {
    case K::Start:
        return QColor(0xd5, 0xf5, 0xe3);
    case K::Task:
        return QColor(0xd6, 0xea, 0xf8);
    case K::Container:
        return QColor(0xf2, 0xf3, 0xf4);
    case K::Action:
        return QColor(0xff, 0xff, 0xff);
    case K::Perception:
        return QColor(0xfd, 0xeb, 0xd0);
    }
    return Qt::white;
}

} // namespace mpml3d::editor::graph
