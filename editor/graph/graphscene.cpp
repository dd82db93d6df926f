#include "graphscene.h"

#include <QGraphicsSceneContextMenuEvent>
#include <QGraphicsSceneMouseEvent>
#include <QPaintEngine>
#include <QPainter>
#include <QStyleOptionGraphicsItem>

#include <cmath>

namespace mpml3d::editor::graph {

using plot::GraphEdge;
using plot::GraphNode;

namespace {

constexpr qreal kBadge = 14;

/// A frame behind a task's or container's nodes, or a lane with its manager's name.
class FrameItem : public QGraphicsItem
{
public:
    FrameItem(const QRectF &rect, QString label, bool lane)
        : m_rect(rect), m_label(std::move(label)), m_lane(lane)
    {
        setZValue(lane ? -20 : -10);
    }
    QRectF boundingRect() const override { return m_rect.adjusted(-1, -1, 1, 1); }
    void paint(QPainter *p, const QStyleOptionGraphicsItem *, QWidget *) override
    {
        p->setPen(QPen(m_lane ? QColor(0x9a, 0xa5, 0xb1) : QColor(0xc8, 0xd0, 0xd8), 1));
        p->setBrush(m_lane ? QColor(0xf4, 0xf7, 0xfa) : QColor(0xfb, 0xfc, 0xfd));
        p->drawRoundedRect(m_rect, 6, 6);
        if (!m_label.isEmpty()) {
            QFont f = p->font();
            f.setBold(true);
            p->setFont(f);
            p->setPen(QColor(0x44, 0x55, 0x66));
            p->drawText(m_rect.adjusted(8, 2, -8, 0), Qt::AlignLeft | Qt::AlignTop, m_label);
        }
    }

private:
    QRectF m_rect;
    QString m_label;
    bool m_lane;
};

QPolygonF arrowHead(EdgeStyle::Head head, QPointF tip, QPointF from)
{
    QLineF line(tip, from);
    if (line.length() < 0.01) line = QLineF(tip, tip - QPointF(1, 0));
    line.setLength(9);
    const QPointF back = line.p2();
    const QPointF n(-(back - tip).y() * 0.45, (back - tip).x() * 0.45);
    switch (head) {
    case EdgeStyle::Head::None:
        return {};
    case EdgeStyle::Head::Tee: {
        QLineF t(tip, from);
        t.setLength(2.5);
        const QPointF b = t.p2();
        const QPointF m(-(b - tip).y() * 2.6, (b - tip).x() * 2.6);
        return QPolygonF({tip + m, b + m, b - m, tip - m});
    }
    case EdgeStyle::Head::Normal:
        return QPolygonF({tip, back + n, back - n});
    }
    return {};
}

} // namespace

// --- NodeItem ---------------------------------------------------------------------------

NodeItem::NodeItem(const GraphNode &node, int index, const QRectF &rect)
    : m_node(node), m_index(index), m_rect(rect)
{
    setAcceptHoverEvents(true);
    setCursor(Qt::PointingHandCursor);
    // A repaint of the region around a node that changes (a lit edge, a neighbour) blits
    // the unchanged ones rather than drawing their text again.
    setCacheMode(QGraphicsItem::DeviceCoordinateCache);
}

QRectF NodeItem::boundingRect() const
{
    return m_rect.adjusted(-kBadge / 2 - 2, -kBadge / 2 - 2, kBadge / 2 + 2, 4);
}

void NodeItem::paint(QPainter *p, const QStyleOptionGraphicsItem *option, QWidget *)
{
    const qreal lod = option->levelOfDetailFromTransform(p->worldTransform());
    QColor fill = m_state == LiveState::Idle ? nodeColour(m_node.kind) : liveStateColour(m_state);
    if (m_flash > 0) fill = QColor::fromRgbF(1, 0.85 - 0.25 * m_flash, 0.2 * (1 - m_flash));
    QPen border(m_selected ? QColor(0x15, 0x65, 0xc0)
                : m_found  ? QColor(0xff, 0x8c, 0x00)
                           : QColor(0x5d, 0x6d, 0x7e),
                m_selected || m_found ? 2.5 : 1);
    if (m_node.kind == GraphNode::Kind::Container) border.setStyle(Qt::DashLine);
    p->setPen(border);
    p->setBrush(fill);
    if (m_node.kind == GraphNode::Kind::Perception || m_node.kind == GraphNode::Kind::Start)
        p->drawEllipse(m_rect);
    else
        p->drawRoundedRect(m_rect, 4, 4);
    if (m_node.kind == GraphNode::Kind::Start) // a double circle, as toDot draws it
        p->drawEllipse(m_rect.adjusted(4, 4, -4, -4));
    if (lod < 0.25) return; // too small to read: the colours say enough
    // The size dot laid the labels out with (10 points, a point per scene unit).
    QFont f = p->font();
    f.setPixelSize(10);
    f.setBold(m_node.kind == GraphNode::Kind::Task);
    p->setFont(f);
    const QFontMetricsF fm(f);
    const QRectF inner = m_rect.adjusted(4, 1, -4, -1);
    p->setPen(QColor(0x1b, 0x26, 0x31));
    if (m_node.kind == GraphNode::Kind::Task) {
        // Two lines, as toDot writes a task: the name, then its priority (and what it hides).
        QString second = QObject::tr("priority %1").arg(m_node.priority);
        if (m_hidden > 0) second += QStringLiteral(" · +%1").arg(m_hidden);
        if (fm.horizontalAdvance(second) > inner.width()) // a collapsed task's narrow box
            second = QStringLiteral("P%1").arg(m_node.priority) +
                     (m_hidden > 0 ? QStringLiteral(" · +%1").arg(m_hidden) : QString());
        const QRectF top(inner.left(), inner.center().y() - fm.height(), inner.width(),
                         fm.height());
        const QRectF bottom(inner.left(), inner.center().y(), inner.width(), fm.height());
        p->drawText(top, Qt::AlignCenter,
                    fm.elidedText(m_node.label, Qt::ElideRight, inner.width()));
        QFont small = f;
        small.setBold(false);
        p->setFont(small);
        p->setPen(QColor(0x1f, 0x3a, 0x93));
        p->drawText(bottom, Qt::AlignCenter, second);
        p->setFont(f);
    } else {
        QString text = m_node.label.isEmpty() ? QObject::tr("(unnamed)") : m_node.label;
        if (m_hidden > 0) text += QStringLiteral(" +%1").arg(m_hidden);
        const QRectF textRect =
            m_node.kind == GraphNode::Kind::Perception
                ? inner.adjusted(m_rect.height() / 4, 0, -m_rect.height() / 4, 0)
                : inner;
        p->drawText(textRect, Qt::AlignCenter,
                    fm.elidedText(text, Qt::ElideRight, textRect.width()));
    }
    if (m_mark != Mark::None) {
        const QRectF dot(m_rect.left() - kBadge / 2, m_rect.top() - kBadge / 2, kBadge, kBadge);
        const QColor red(0xc6, 0x28, 0x28);
        p->setPen(QPen(m_mark == Mark::Active ? Qt::white : red, m_mark == Mark::Active ? 1 : 2));
        p->setBrush(m_mark == Mark::Active ? QBrush(red) : QBrush(Qt::white));
        p->drawEllipse(dot.adjusted(1, 1, -1, -1));
    }
    if (m_hit) {
        p->setPen(QPen(QColor(0xc6, 0x28, 0x28), 3));
        p->setBrush(Qt::NoBrush);
        if (m_node.kind == GraphNode::Kind::Perception)
            p->drawEllipse(m_rect.adjusted(-2, -2, 2, 2));
        else
            p->drawRoundedRect(m_rect.adjusted(-2, -2, 2, 2), 5, 5);
    }
    if (m_errors + m_warnings > 0) {
        const QRectF badge(m_rect.right() - kBadge / 2, m_rect.top() - kBadge / 2, kBadge, kBadge);
        p->setPen(Qt::white);
        p->setBrush(m_errors ? QColor(0xd3, 0x2f, 0x2f) : QColor(0xf5, 0xa6, 0x23));
        p->drawEllipse(badge);
        QFont b = f;
        b.setBold(true);
        b.setPixelSize(9);
        p->setFont(b);
        p->drawText(badge, Qt::AlignCenter, QString::number(m_errors ? m_errors : m_warnings));
    }
}

void NodeItem::setBreakpointMark(Mark mark, const QString &text)
{
    m_markText = text;
    if (mark == m_mark) return;
    m_mark = mark;
    update();
}

void NodeItem::setHit(bool on)
{
    if (on == m_hit) return;
    m_hit = on;
    setZValue(on ? 3 : m_selected ? 2 : 0);
    update();
}

void NodeItem::setState(LiveState s)
{
    if (s == m_state) return;
    m_state = s;
    update();
}

void NodeItem::setSelectedNode(bool on)
{
    if (on == m_selected) return;
    m_selected = on;
    setZValue(on ? 2 : 0);
    update();
}

void NodeItem::setFound(bool on)
{
    if (on == m_found) return;
    m_found = on;
    update();
}

void NodeItem::setDiagnostics(int errors, int warnings, const QString &text)
{
    m_errors = errors;
    m_warnings = warnings;
    setToolTip(text);
    update();
}

void NodeItem::setFlash(qreal level)
{
    if (qFuzzyCompare(level + 1, m_flash + 1)) return;
    m_flash = level;
    update();
}

// --- EdgeItem ---------------------------------------------------------------------------

EdgeItem::EdgeItem(const GraphEdge &edge, int index, QPainterPath path, std::optional<QPointF> head,
                   QPointF headFrom, std::optional<QPointF> labelAt)
    : m_edge(edge), m_index(index), m_path(std::move(path)),
      m_style(qtEdgeStyle(edge.kind, edge.point, edge.broken)), m_labelAt(labelAt)
{
    if (head) m_head = arrowHead(m_style.head, *head, headFrom);
    m_bounds = m_path.boundingRect().united(m_head.boundingRect()).adjusted(-6, -6, 6, 6);
    if (m_labelAt && !edge.broken && !edge.label.isEmpty())
        m_bounds |= QRectF(*m_labelAt - QPointF(40, 8), QSizeF(80, 16));
    if (edge.broken)
        m_bounds |= QRectF(m_path.pointAtPercent(edge.from < 0 ? 0 : 1) - QPointF(120, 12),
                           QSizeF(240, 24));
    setZValue(edge.kind == GraphEdge::Kind::Contains ? -5 : 1);
    setFlag(ItemUsesExtendedStyleOption); // paint() needs the exposed rect
    if (edge.broken) {
        setCursor(Qt::PointingHandCursor);
        setToolTip(
            QObject::tr("Unresolved reference: %1 (click to go there)").arg(edge.unresolved));
    } else if (!edge.label.isEmpty()) {
        setToolTip(edge.label);
    }
}

QRectF EdgeItem::boundingRect() const
{
    return m_bounds;
}

QPainterPath EdgeItem::shape() const
{
    QPainterPathStroker s;
    s.setWidth(8);
    return s.createStroke(m_path) + QPainterPath().united([this] {
        QPainterPath h;
        h.addPolygon(m_head);
        return h;
    }());
}

namespace {

/// The longest side of a piece of an edge's stroke, in scene units.
constexpr qreal kPiece = 120;

/// Appends `path`'s elements [from, to) to `out` (which starts with a move).
void appendElements(QPainterPath &out, const QPainterPath &path, int from, int to)
{
    for (int i = from; i < to; ++i) {
        const QPainterPath::Element e = path.elementAt(i);
        if (e.isMoveTo()) {
            out.moveTo(e);
        } else if (e.isLineTo()) {
            out.lineTo(e);
        } else if (e.isCurveTo() && i + 2 < to) {
            out.cubicTo(e, path.elementAt(i + 1), path.elementAt(i + 2));
            i += 2;
        }
    }
}

/// Appends the cubic (p0 is the current point) to `out`, halved until no part's control
/// points span more than kPiece (the same curve: de Casteljau's split is exact).
void appendCubic(QPainterPath &out, QPointF p0, QPointF c1, QPointF c2, QPointF p3, int depth = 0)
{
    const QRectF b = QPolygonF({p0, c1, c2, p3}).boundingRect();
    if (depth >= 10 || (b.width() <= kPiece && b.height() <= kPiece)) {
        out.cubicTo(c1, c2, p3);
        return;
    }
    const QPointF a = (p0 + c1) / 2, m = (c1 + c2) / 2, c = (c2 + p3) / 2;
    const QPointF l2 = (a + m) / 2, r1 = (m + c) / 2, mid = (l2 + r1) / 2;
    appendCubic(out, p0, a, l2, mid, depth + 1);
    appendCubic(out, mid, r1, c, p3, depth + 1);
}

/// `path` with its segments cut until none spans more than kPiece.
QPainterPath subdivided(const QPainterPath &path)
{
    QPainterPath out;
    for (int i = 0; i < path.elementCount(); ++i) {
        const QPainterPath::Element e = path.elementAt(i);
        if (e.isMoveTo()) {
            out.moveTo(e);
        } else if (e.isLineTo()) {
            const QPointF from = out.currentPosition();
            const QLineF line(from, e);
            const int parts = std::max(1, int(std::ceil(line.length() / kPiece)));
            for (int k = 1; k <= parts; ++k)
                out.lineTo(line.pointAt(qreal(k) / parts));
        } else if (e.isCurveTo() && i + 2 < path.elementCount()) {
            appendCubic(out, out.currentPosition(), e, path.elementAt(i + 1),
                        path.elementAt(i + 2));
            i += 2;
        }
    }
    return out;
}

/// Where each subpath of `path` begins, and its element count at the end.
QList<int> subpathStarts(const QPainterPath &path)
{
    QList<int> starts;
    for (int i = 0; i < path.elementCount(); ++i)
        if (path.elementAt(i).isMoveTo()) starts << i;
    starts << path.elementCount();
    return starts;
}

} // namespace

void EdgeItem::stroke(qreal width)
{
    m_pieces.clear();
    m_strokedWidth = width;
    QPainterPathStroker stroker;
    stroker.setWidth(width);
    stroker.setCapStyle(Qt::RoundCap);
    stroker.setJoinStyle(Qt::BevelJoin); // QPen's default, as the line was drawn with
    auto add = [this](QPainterPath outline) {
        outline.setFillRule(Qt::WindingFill);
        const QRectF bounds = outline.controlPointRect();
        m_pieces.push_back({std::move(outline), bounds});
    };
    if (m_style.dash != Qt::SolidLine) {
        // Dashed: the whole line stroked at once (the dashes keep their phase), its dashes
        // (one closed subpath each) grouped by neighbourhood.
        stroker.setDashPattern(m_style.dash);
        const QPainterPath outline = stroker.createStroke(m_path);
        const QList<int> starts = subpathStarts(outline);
        QPainterPath piece;
        QRectF bounds;
        for (qsizetype k = 0; k + 1 < starts.size(); ++k) {
            QPainterPath dash;
            appendElements(dash, outline, starts[k], starts[k + 1]);
            const QRectF b = dash.controlPointRect();
            const QRectF grown = bounds.isNull() ? b : bounds | b;
            if (!piece.isEmpty() && (grown.width() > kPiece || grown.height() > kPiece)) {
                add(std::exchange(piece, {}));
                bounds = b;
            } else {
                bounds = grown;
            }
            piece.addPath(dash);
        }
        if (!piece.isEmpty()) add(piece);
        return;
    }
    // Solid: runs of the line's segments (cut short) stroked one by one (where two meet,
    // their round caps lie inside the line).
    const QPainterPath path = subdivided(m_path);
    QPainterPath run;
    QRectF bounds;
    for (int i = 0; i < path.elementCount(); ++i) {
        const QPainterPath::Element e = path.elementAt(i);
        if (e.isMoveTo()) {
            if (run.elementCount() > 1) add(stroker.createStroke(run));
            run = QPainterPath(e);
            bounds = QRectF(e, QSizeF(0, 0));
            continue;
        }
        QPolygonF points({run.currentPosition(), e});
        const int last = e.isCurveTo() ? i + 2 : i;
        for (int j = i + 1; j <= last && j < path.elementCount(); ++j)
            points << path.elementAt(j);
        const QRectF b = points.boundingRect();
        if (run.elementCount() > 1 &&
            ((bounds | b).width() > kPiece || (bounds | b).height() > kPiece)) {
            add(stroker.createStroke(run));
            run = QPainterPath(run.currentPosition());
            bounds = b;
        } else {
            bounds |= b;
        }
        if (e.isCurveTo() && last < path.elementCount())
            run.cubicTo(e, path.elementAt(i + 1), path.elementAt(i + 2));
        else
            run.lineTo(e);
        i = last;
    }
    if (run.elementCount() > 1) add(stroker.createStroke(run));
}

void EdgeItem::paint(QPainter *p, const QStyleOptionGraphicsItem *option, QWidget *)
{
    QColor colour = m_style.colour;
    qreal width = m_style.width;
    if (m_lit > 0) {
        colour = QColor::fromRgbF(colour.redF() + (1 - colour.redF()) * m_lit * 0.3,
                                  colour.greenF() * (1 - m_lit) + 0.8 * m_lit,
                                  colour.blueF() * (1 - m_lit));
        width += 3 * m_lit;
    }
    if (width != m_strokedWidth) stroke(width);
    const QRectF exposed =
        option->exposedRect.isValid() ? option->exposedRect.adjusted(-1, -1, 1, 1) : boundingRect();
    // On a widget, the area being repainted (the view's dirty rects, in device pixels):
    // pieces in none of them are left out.
    const QPaintEngine *engine = p->paintEngine();
    const QRegion dirty = engine ? engine->systemClip() : QRegion();
    const QTransform toDevice = p->deviceTransform();
    p->setPen(Qt::NoPen);
    p->setBrush(colour);
    for (const Piece &piece : m_pieces) {
        if (!piece.bounds.intersects(exposed)) continue;
        if (!dirty.isEmpty() &&
            !dirty.intersects(
                toDevice.mapRect(piece.bounds).toAlignedRect().adjusted(-1, -1, 1, 1)))
            continue;
        p->drawPath(piece.outline);
    }
    if (!m_head.isEmpty() && m_head.boundingRect().adjusted(-2, -2, 2, 2).intersects(exposed)) {
        p->setPen(QPen(colour, 1));
        p->setBrush(colour);
        p->drawPolygon(m_head);
    }
    if (m_labelAt && !m_edge.broken && !m_edge.label.isEmpty()) {
        QFont f = p->font();
        f.setPixelSize(9);
        p->setFont(f);
        p->setPen(colour);
        p->drawText(QRectF(*m_labelAt - QPointF(40, 8), QSizeF(80, 16)), Qt::AlignCenter,
                    m_edge.label);
    }
    if (m_edge.broken) { // a cross where the missing end would be, and the name written
        const QPointF end = m_edge.from < 0 ? m_path.pointAtPercent(0) : m_path.pointAtPercent(1);
        p->setPen(QPen(colour, 2.2));
        p->drawLine(end + QPointF(-5, -5), end + QPointF(5, 5));
        p->drawLine(end + QPointF(-5, 5), end + QPointF(5, -5));
        const QString name = m_edge.unresolved.isEmpty() ? QStringLiteral("?") : m_edge.unresolved;
        QFont f = p->font();
        f.setPixelSize(10);
        p->setFont(f);
        const QFontMetricsF fm(f);
        const qreal w = fm.horizontalAdvance(name);
        const QPointF at = m_edge.from < 0 ? end + QPointF(-w - 8, 4) : end + QPointF(8, 4);
        p->drawText(at, name);
    }
}

void EdgeItem::setLit(qreal level)
{
    if (qFuzzyCompare(level + 1, m_lit + 1)) return;
    m_lit = level;
    QGraphicsScene *s = scene();
    if (!s || m_pieces.empty()) {
        update();
        return;
    }
    // The scene's views take each piece's rect apart; the item's update() would mark the
    // rect around them all (most of the picture for a long edge) and repaint what it holds.
    // The margin takes in the widest lit stroke.
    constexpr qreal kMargin = 3;
    for (const Piece &piece : m_pieces)
        s->update(mapRectToScene(piece.bounds.adjusted(-kMargin, -kMargin, kMargin, kMargin)));
    if (!m_head.isEmpty())
        s->update(mapRectToScene(
            m_head.boundingRect().adjusted(-kMargin - 1, -kMargin - 1, kMargin + 1, kMargin + 1)));
    if (m_labelAt && !m_edge.broken && !m_edge.label.isEmpty())
        s->update(mapRectToScene(QRectF(*m_labelAt - QPointF(40, 8), QSizeF(80, 16))));
    if (m_edge.broken) update();
}

// --- GraphScene -------------------------------------------------------------------------

GraphScene::GraphScene(QObject *parent) : QGraphicsScene(parent)
{
    setItemIndexMethod(QGraphicsScene::BspTreeIndex);
}

void GraphScene::clearGraph()
{
    clear();
    m_graph = {};
    m_nodes.clear();
    m_edges.clear();
    m_byKey.clear();
    m_edgeByKey.clear();
    m_byElement.clear();
    m_selected = nullptr;
    m_found.clear();
}

void GraphScene::setGraph(const plot::Graph &full, const plot::Graph &shown, const Layout &layout,
                          const QStringList &managers, const QHash<QString, int> &hidden)
{
    clearGraph();
    m_graph = shown;
    for (auto it = layout.frames.cbegin(); it != layout.frames.cend(); ++it) {
        const bool lane = it.key().startsWith(u"lane:");
        QString label;
        if (lane) {
            const int m = QStringView(it.key()).mid(5).toInt();
            label = m >= 0 && m < managers.size() ? managers[m] : QString();
        }
        addItem(new FrameItem(*it, label, lane));
    }
    // Nodes the layout lacks go in a column right of the picture.
    qreal spareY = layout.bounds.top();
    const qreal spareX = layout.bounds.right() + 40;
    for (size_t i = 0; i < shown.nodes.size(); ++i) {
        const GraphNode &n = shown.nodes[i];
        QRectF r = layout.nodes.value(n.key);
        if (r.isNull()) {
            r = QRectF(spareX, spareY, 120, 24);
            spareY += 32;
        }
        auto *item = new NodeItem(n, int(i), r);
        item->setHidden(hidden.value(n.key));
        addItem(item);
        m_nodes << item;
        m_byKey.insert(n.key, item);
        if (n.id >= 0) m_byElement.insert(n.id, item);
    }
    for (const GraphNode &n : full.nodes) {
        if (n.id < 0 || m_byElement.contains(n.id)) continue;
        for (int a = n.parent; a >= 0; a = full.nodes[size_t(a)].parent)
            if (NodeItem *rep = m_byKey.value(full.nodes[size_t(a)].key)) {
                m_byElement.insert(n.id, rep);
                break;
            }
    }
    const QStringList keys = edgeKeys(shown);
    for (size_t k = 0; k < shown.edges.size(); ++k) {
        const GraphEdge &e = shown.edges[k];
        QPainterPath path;
        std::optional<QPointF> head, labelAt;
        QPointF headFrom;
        const auto route = keys[qsizetype(k)].isEmpty()
                               ? layout.edges.cend()
                               : layout.edges.constFind(keys[qsizetype(k)]);
        if (route != layout.edges.cend() && route->spline.size() >= 4) {
            const QPolygonF &s = route->spline;
            path.moveTo(s[0]);
            for (qsizetype j = 1; j + 2 < s.size(); j += 3)
                path.cubicTo(s[j], s[j + 1], s[j + 2]);
            head = route->head;
            headFrom = s.last();
            labelAt = route->label;
            if (!head) { // dot drew none (arrowhead=none): ours at the end of the spline
                head = s.last();
                headFrom = s[s.size() - 2];
            }
        } else if (e.kind == GraphEdge::Kind::Contains) {
            continue; // not laid out (toDot leaves structure to the nested frames)
        } else if (e.from >= 0 && e.to >= 0) {
            const QRectF a = m_nodes[e.from]->rect(), b = m_nodes[e.to]->rect();
            const QPointF p0(a.right(), a.center().y()), p3(b.left(), b.center().y());
            const qreal dx = std::max(30.0, std::abs(p3.x() - p0.x()) / 2);
            path.moveTo(p0);
            path.cubicTo(p0 + QPointF(dx, 0), p3 - QPointF(dx, 0), p3);
            head = p3;
            headFrom = p3 - QPointF(dx, 0);
        } else if (e.from >= 0 || e.to >= 0) { // broken: a stub off the end that resolves
            const QRectF r = m_nodes[e.from >= 0 ? e.from : e.to]->rect();
            if (e.to < 0) {
                const QPointF p0(r.right(), r.center().y() + 4);
                path.moveTo(p0);
                path.lineTo(p0 + QPointF(46, 14));
            } else {
                const QPointF p1(r.left(), r.center().y() + 4);
                path.moveTo(p1 - QPointF(46, 14));
                path.lineTo(p1);
            }
        } else {
            continue;
        }
        auto *item = new EdgeItem(e, int(k), path, head, headFrom, labelAt);
        addItem(item);
        m_edges << item;
        if (!keys[qsizetype(k)].isEmpty()) m_edgeByKey.insert(keys[qsizetype(k)], item);
    }
    setSceneRect(itemsBoundingRect().adjusted(-30, -30, 30, 30));
}

NodeItem *GraphScene::nodeOfElement(int element) const
{
    return m_byElement.value(element);
}

void GraphScene::setDiagnostics(const Diagnostics &diagnostics,
                                const std::function<qsizetype(const Diagnostic &)> &indexOf)
{
    struct Count
    {
        int errors = 0, warnings = 0;
        QStringList text;
    };
    QHash<NodeItem *, Count> counts;
    for (const Diagnostic &d : diagnostics) {
        if (d.severity == Severity::Note) continue;
        const qsizetype at = indexOf(d);
        NodeItem *best = nullptr;
        qsizetype bestSize = 0;
        for (NodeItem *n : std::as_const(m_nodes)) {
            const script::Span s = n->node().span;
            if (!s.isValid() || at < s.begin || at >= s.end) continue;
            if (!best || s.end - s.begin < bestSize) {
                best = n;
                bestSize = s.end - s.begin;
            }
        }
        if (!best) continue;
        Count &c = counts[best];
        (d.severity == Severity::Error ? c.errors : c.warnings)++;
        c.text << severityName(d.severity) + QStringLiteral(": ") + d.message;
    }
    for (NodeItem *n : std::as_const(m_nodes)) {
        const Count c = counts.value(n);
        n->setDiagnostics(c.errors, c.warnings, c.text.join(u'\n'));
    }
}

void GraphScene::selectElement(int element)
{
    NodeItem *n = element >= 0 ? nodeOfElement(element) : nullptr;
    if (n == m_selected) return;
    if (m_selected) m_selected->setSelectedNode(false);
    m_selected = n;
    if (n) n->setSelectedNode(true);
}

QList<NodeItem *> GraphScene::find(const QString &text)
{
    for (NodeItem *n : std::as_const(m_found))
        n->setFound(false);
    m_found.clear();
    if (text.isEmpty()) return {};
    for (NodeItem *n : std::as_const(m_nodes))
        if (n->node().label.contains(text, Qt::CaseInsensitive)) {
            n->setFound(true);
            m_found << n;
        }
    return m_found;
}

void GraphScene::contextMenuEvent(QGraphicsSceneContextMenuEvent *e)
{
    for (QGraphicsItem *i : items(e->scenePos()))
        if (auto *n = dynamic_cast<NodeItem *>(i)) {
            e->accept();
            Q_EMIT nodeMenuRequested(n->node().key, e->screenPos());
            return;
        }
    QGraphicsScene::contextMenuEvent(e);
}

void GraphScene::mousePressEvent(QGraphicsSceneMouseEvent *e)
{
    QGraphicsScene::mousePressEvent(e);
    if (e->button() != Qt::LeftButton) return;
    for (QGraphicsItem *i : items(e->scenePos())) {
        if (auto *n = dynamic_cast<NodeItem *>(i)) {
            Q_EMIT nodeClicked(n->node().id);
            return;
        }
        if (auto *edge = dynamic_cast<EdgeItem *>(i); edge && edge->edge().broken) {
            Q_EMIT brokenEdgeClicked(edge->edge().span);
            return;
        }
    }
}

void GraphScene::mouseDoubleClickEvent(QGraphicsSceneMouseEvent *e)
{
    QGraphicsScene::mouseDoubleClickEvent(e);
    for (QGraphicsItem *i : items(e->scenePos()))
        if (auto *n = dynamic_cast<NodeItem *>(i)) {
            const auto k = n->node().kind;
            if (k == GraphNode::Kind::Task || k == GraphNode::Kind::Container)
                Q_EMIT toggleRequested(n->node().key);
            return;
        }
}

} // namespace mpml3d::editor::graph
