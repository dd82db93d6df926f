#include "editor/curves/curveplot.h"

#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

namespace mpml3d::curves {

namespace {

constexpr int kLeft = 58, kTop = 18, kBottom = 20, kRight = 10, kLaneGap = 4, kMinLane = 56;

/// 1, 2 or 5 times a power of ten, about `span / count`.
double niceStep(double span, int count)
{
    const double raw = span / std::max(count, 1);
    const double p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

} // namespace

CurvePlot::CurvePlot(QWidget *parent) : QWidget(parent)
{
    setFocusPolicy(Qt::StrongFocus);
    setMinimumSize(240, 160);
    setAttribute(Qt::WA_OpaquePaintEvent);
}

void CurvePlot::setContent(PlotContent content)
{
    m_content = std::move(content);
    if (m_content.lanes.isEmpty()) m_content.lanes << QString();
    m_laneScroll = 0;
    m_laneBase.assign(size_t(m_content.lanes.size()), {0.0f, 1.0f});
    update();
}

void CurvePlot::frameAll()
{
    float t0 = 0, t1 = 0;
    bool any = false;
    for (const PlotSeries &s : m_content.series)
        if (s.times && !s.times->empty()) {
            t0 = any ? std::min(t0, s.times->front()) : s.times->front();
            t1 = any ? std::max(t1, s.times->back()) : s.times->back();
            any = true;
        }
    if (!any) t1 = 1;
    frameRange(t0, t1);
}

void CurvePlot::frameRange(float t0, float t1)
{
    if (!(t1 > t0)) {
        frameAll();
        return;
    }
    setTimeRange(t0, t1);
    std::vector<std::pair<float, float>> range(m_laneBase.size(), {INFINITY, -INFINITY});
    for (const PlotSeries &s : m_content.series) {
        if (!s.times || s.lane < 0 || size_t(s.lane) >= range.size()) continue;
        auto &r = range[size_t(s.lane)];
        const std::vector<float> &t = *s.times;
        for (size_t k = 0; k < t.size() && k < s.values.size(); ++k)
            if (t[k] >= t0 && t[k] <= t1 && std::isfinite(s.values[k])) {
                r.first = std::min(r.first, s.values[k]);
                r.second = std::max(r.second, s.values[k]);
            }
    }
    for (size_t i = 0; i < range.size(); ++i) {
        auto [lo, hi] = range[i];
        if (!(hi >= lo)) lo = 0, hi = 1;
        const float margin = std::max((hi - lo) * 0.06f, 1e-6f);
        m_laneBase[i] = {lo - margin, hi + margin};
    }
    m_valueScale = 1;
    m_valueOffset = 0;
    update();
}

void CurvePlot::setFocusRange(float t0, float t1)
{
    m_focus0 = t0;
    m_focus1 = t1;
}

void CurvePlot::setTimeRange(float t0, float t1)
{
    if (!(t1 > t0)) return;
    m_t0 = t0;
    m_t1 = t1;
    update();
}

void CurvePlot::pan(double dx, double dy)
{
    const float span = m_t1 - m_t0;
    m_t0 += float(dx) * span;
    m_t1 += float(dx) * span;
    m_valueOffset += dy * m_valueScale;
    update();
}

void CurvePlot::zoom(float t, double timeFactor, double valueFactor)
{
    timeFactor = std::clamp(timeFactor, 0.05, 20.0);
    const float a = t + (m_t0 - t) * float(timeFactor), b = t + (m_t1 - t) * float(timeFactor);
    if (b - a > 1e-4f && b - a < 1e5f) {
        m_t0 = a;
        m_t1 = b;
    }
    m_valueScale = std::clamp(m_valueScale * valueFactor, 1e-4, 1e4);
    update();
}

std::pair<float, float> CurvePlot::laneRange(int lane) const
{
    const auto [lo, hi] = m_laneBase[size_t(std::clamp(lane, 0, int(m_laneBase.size()) - 1))];
    const double half = (hi - lo) / 2.0 * m_valueScale;
    const double centre = (lo + hi) / 2.0 + m_valueOffset * (hi - lo);
    return {float(centre - half), float(centre + half)};
}

void CurvePlot::setCursorTime(float t)
{
    if (t == m_cursor) return;
    m_cursor = t;
    update();
}

QRect CurvePlot::plotArea(const QRect &target) const
{
    return target.adjusted(kLeft, kTop, -kRight, -kBottom);
}

QRect CurvePlot::laneRect(int lane, const QRect &area) const
{
    const int n = std::max(1, int(m_content.lanes.size()));
    const double h = std::max(double(kMinLane), double(area.height() + kLaneGap) / n);
    const int top = area.top() + int(lane * h) - m_laneScroll;
    return QRect(area.left(), top, area.width(), std::max(1, int(h) - kLaneGap));
}

void CurvePlot::scrollLanes(int pixels)
{
    const int n = std::max(1, int(m_content.lanes.size()));
    const int area = plotArea(rect()).height();
    const int total = std::max(area, n * kMinLane);
    m_laneScroll = std::clamp(m_laneScroll + pixels, 0, std::max(0, total - area));
    update();
}

float CurvePlot::timeAt(double x, const QRect &area) const
{
    return m_t0 + float((x - area.left()) / std::max(1, area.width())) * (m_t1 - m_t0);
}

QPointF CurvePlot::toScreen(int lane, float t, float y, const QRect &target) const
{
    const QRect area = plotArea(target), r = laneRect(lane, area);
    const auto [lo, hi] = laneRange(lane);
    return {r.left() + double(t - m_t0) / double(m_t1 - m_t0) * r.width(),
            r.bottom() - double(y - lo) / double(hi - lo) * r.height()};
}

void CurvePlot::decimate(const PlotSeries &s, const QRect &r, float low, float high,
                         QPolygonF &out) const
{
    const std::vector<float> &t = *s.times;
    const size_t n = std::min(t.size(), s.values.size());
    if (n == 0) return;
    // The samples in view and one on either side, so lines run to the edges.
    size_t lo = size_t(std::lower_bound(t.begin(), t.begin() + long(n), m_t0) - t.begin());
    size_t hi = size_t(std::upper_bound(t.begin(), t.begin() + long(n), m_t1) - t.begin());
    lo = lo > 0 ? lo - 1 : 0;
    hi = std::min(n, hi + 1);
    const double sx = r.width() / double(m_t1 - m_t0), x0 = r.left() - m_t0 * sx;
    const double sy = -r.height() / double(high - low), y0 = r.bottom() - low * sy;
    const float *v = s.values.data();
    const float *tt = t.data();
    int column = INT_MIN;
    double first = 0, last = 0, mn = 0, mx = 0;
    size_t imn = 0, imx = 0;
    double colX = 0;
    auto flush = [&] {
        if (column == INT_MIN) return;
        out.append(QPointF(colX, first));
        if (imn < imx) {
            if (mn != first) out.append(QPointF(colX, mn));
            if (mx != mn) out.append(QPointF(colX, mx));
        } else if (imx < imn) {
            if (mx != first) out.append(QPointF(colX, mx));
            if (mn != mx) out.append(QPointF(colX, mn));
        }
        if (last != out.last().y()) out.append(QPointF(colX, last));
    };
    for (size_t k = lo; k < hi; ++k) {
        const double x = x0 + tt[k] * sx, y = y0 + v[k] * sy;
        const int c = int(std::floor(x));
        if (c != column) {
            flush();
            column = c;
            colX = x;
            first = last = mn = mx = y;
            imn = imx = k;
            continue;
        }
        last = y;
        if (y < mn) mn = y, imn = k;
        if (y > mx) mx = y, imx = k;
    }
    flush();
}

void CurvePlot::rasterize(const PlotSeries &s, const QRect &r, float low, float high,
                          const QImage &image, std::vector<QRgb> &columns, QPoint origin) const
{
    const std::vector<float> &t = *s.times;
    const size_t n = std::min(t.size(), s.values.size());
    if (n == 0) return;
    size_t lo = size_t(std::lower_bound(t.begin(), t.begin() + long(n), m_t0) - t.begin());
    size_t hi = size_t(std::upper_bound(t.begin(), t.begin() + long(n), m_t1) - t.begin());
    lo = lo > 0 ? lo - 1 : 0;
    hi = std::min(n, hi + 1);
    // Image coordinates.
    const QRect lane = r.translated(-origin);
    const float sx = float(lane.width()) / (m_t1 - m_t0), x0 = float(lane.left()) - m_t0 * sx;
    const float sy = -float(lane.height()) / (high - low),
                y0 = float(lane.bottom()) + 0.5f - low * sy;
    const int left = lane.left(), right = lane.right(), top = lane.top(), bottom = lane.bottom();
    const QRgb colour = s.color.rgba() | 0xff000000u;
    // Column-major, so that a span is contiguous memory.
    QRgb *bits = columns.data();
    const int height = image.height();
    auto span = [&](int x, int a, int b) {
        if (x < left || x > right) return;
        if (a > b) std::swap(a, b);
        a = std::max(a, top);
        b = std::min(b, bottom);
        if (a <= b)
            std::fill(bits + qsizetype(x) * height + a, bits + qsizetype(x) * height + b + 1,
                      colour);
    };
    const float *tt = t.data(), *v = s.values.data();
    // Coordinates far outside are clamped so that the integer arithmetic stays in range.
    auto px = [&](size_t k) { return int(std::clamp(x0 + tt[k] * sx, -1e6f, 1e6f)); };
    auto py = [&](size_t k) { return int(std::clamp(y0 + v[k] * sy, -1e6f, 1e6f)); };
    int cx = px(lo), last = py(lo), cmin = last, cmax = last;
    for (size_t k = lo + 1; k < hi; ++k) {
        const int x = px(k), y = py(k);
        if (x == cx) {
            cmin = std::min(cmin, y);
            cmax = std::max(cmax, y);
            last = y;
            continue;
        }
        // Leaving column cx: the line to (x, y) crosses the columns between.
        const int dx = x - cx;
        if (dx == 1) {
            const int mid = (last + y) / 2;
            span(cx, std::min(cmin, mid), std::max(cmax, mid));
            cmin = std::min(mid, y);
            cmax = std::max(mid, y);
        } else {
            const float slope = float(y - last) / float(dx);
            const int first = last + int(slope * 0.5f);
            span(cx, std::min(cmin, first), std::max(cmax, first));
            const int from = std::max(cx + 1, left - 1), to = std::min(x - 1, right + 1);
            for (int c = from; c <= to; ++c) {
                const float a = float(last) + slope * (float(c - cx) - 0.5f);
                span(c, int(a), int(a + slope));
            }
            const int entry = y - int(slope * 0.5f);
            cmin = std::min(entry, y);
            cmax = std::max(entry, y);
        }
        cx = x;
        last = y;
    }
    span(cx, cmin, cmax);
}

void CurvePlot::render(QPainter &p, const QRect &target)
{
    p.save();
    p.fillRect(target, palette().base());
    const QRect area = plotArea(target);
    const QColor text = palette().text().color();
    QColor grid = palette().mid().color();
    grid.setAlpha(90);
    QFont small = font();
    small.setPointSizeF(std::max(6.0, small.pointSizeF() * 0.85));
    p.setFont(small);
    const QFontMetrics fm(small);
    // Time ticks.
    const double step = niceStep(m_t1 - m_t0, std::max(2, area.width() / 90));
    p.setPen(QPen(grid, 0));
    for (double t = std::ceil(m_t0 / step) * step; t <= m_t1; t += step) {
        const double x = area.left() + (t - m_t0) / (m_t1 - m_t0) * area.width();
        p.drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
        p.setPen(text);
        p.drawText(QPointF(x - 12, target.bottom() - 5),
                   QString::number(std::abs(t) < step / 1e3 ? 0.0 : t, 'g', 4));
        p.setPen(QPen(grid, 0));
    }
    p.setPen(text);
    p.drawText(QPointF(area.right() - 14, target.bottom() - 5), QStringLiteral("s"));
    const int lanes = int(m_content.lanes.size());
    for (int l = 0; l < lanes; ++l) {
        const QRect r = laneRect(l, area);
        if (!r.intersects(area)) continue;
        const auto [lo, hi] = laneRange(l);
        p.setPen(QPen(grid, 0));
        p.drawRect(r.adjusted(0, 0, -1, -1));
        // Three value ticks per lane.
        const double vs = niceStep(hi - lo, std::clamp(r.height() / 40, 1, 6));
        for (double y = std::ceil(lo / vs) * vs; y <= hi; y += vs) {
            const double py = r.bottom() - (y - lo) / (hi - lo) * r.height();
            p.setPen(QPen(grid, 0));
            p.drawLine(QPointF(r.left(), py), QPointF(r.right(), py));
            p.setPen(text);
            p.drawText(QRectF(target.left(), py - 7, kLeft - 4, 14),
                       Qt::AlignRight | Qt::AlignVCenter,
                       QString::number(std::abs(y) < vs / 1e3 ? 0.0 : y, 'g', 4));
        }
        if (!m_content.lanes[l].isEmpty()) {
            p.setPen(text);
            p.drawText(r.adjusted(4, 1, -4, 0), Qt::AlignLeft | Qt::AlignTop, m_content.lanes[l]);
        }
    }
    p.setClipRect(area);
    for (const PlotBand &b : m_content.bands) {
        if (b.lane < 0 || b.lane >= lanes) continue;
        const QRect r = laneRect(b.lane, area);
        const QPointF a = toScreen(b.lane, b.t0, std::max(b.y0, b.y1), target),
                      c = toScreen(b.lane, b.t1, std::min(b.y0, b.y1), target);
        p.fillRect(QRectF(a, c).normalized().intersected(r), b.color);
    }
    // Labels move down until they overlap no label drawn before them.
    std::vector<QRectF> labels;
    auto place = [&](QPointF at, const QString &label) {
        QRectF r(at.x(), at.y() - fm.ascent(), fm.horizontalAdvance(label) + 2, fm.height());
        for (int guard = 0; guard < 12; ++guard) {
            const bool clash = std::any_of(labels.begin(), labels.end(),
                                           [&](const QRectF &o) { return o.intersects(r); });
            if (!clash) break;
            r.translate(0, fm.height());
        }
        labels.push_back(r);
        return QPointF(r.left(), r.top() + fm.ascent());
    };
    for (const PlotLine &line : m_content.lines) {
        const double x = area.left() + double(line.t - m_t0) / double(m_t1 - m_t0) * area.width();
        p.setPen(QPen(line.color, 1, Qt::DashLine));
        p.drawLine(QPointF(x, area.top()), QPointF(x, area.bottom()));
        if (!line.label.isEmpty()) {
            p.setPen(line.color);
            p.drawText(place(QPointF(x + 2, area.top() + fm.ascent()), line.label), line.label);
        }
    }
    // A heavy plot is drawn by pixel columns: QPainter's polylines are far too slow for a
    // million segments.
    size_t points = 0;
    for (const PlotSeries &s : m_content.series)
        if (s.lane >= 0 && s.lane < lanes && laneRect(s.lane, area).intersects(area))
            points += std::min<size_t>(s.values.size(), size_t(area.width()) * 2);
    const bool light = points < m_heavyPoints;
    p.setRenderHint(QPainter::Antialiasing, light);
    if (!light) {
        // Heavy: every curve by pixel columns into a layer, the layer drawn once.
        if (m_layer.size() != area.size())
            m_layer = QImage(area.size(), QImage::Format_ARGB32_Premultiplied);
        m_columns.assign(size_t(area.width()) * size_t(area.height()), 0);
        for (const PlotSeries &s : m_content.series) {
            if (!s.times || s.lane < 0 || s.lane >= lanes) continue;
            const QRect r = laneRect(s.lane, area).intersected(area);
            if (r.isEmpty()) continue;
            const auto [lo, hi] = laneRange(s.lane);
            rasterize(s, laneRect(s.lane, area), lo, hi, m_layer, m_columns, area.topLeft());
        }
        // Into rows, in tiles that stay in the cache.
        const int w = area.width(), h = area.height();
        constexpr int kTile = 32;
        for (int ty = 0; ty < h; ty += kTile)
            for (int tx = 0; tx < w; tx += kTile) {
                const int ey = std::min(h, ty + kTile), ex = std::min(w, tx + kTile);
                for (int y = ty; y < ey; ++y) {
                    QRgb *row = reinterpret_cast<QRgb *>(m_layer.scanLine(y));
                    const QRgb *c = m_columns.data() + y;
                    for (int x = tx; x < ex; ++x)
                        row[x] = c[qsizetype(x) * h];
                }
            }
    }
    for (const PlotSeries &s : m_content.series) {
        if (!s.times || s.lane < 0 || s.lane >= lanes) continue;
        if (!laneRect(s.lane, area).intersects(area)) continue;
        // Flagged values: under the curve, thick and red.
        if (!s.flagged.empty()) {
            QPen flag(QColor(220, 30, 30, 110), 3);
            flag.setCapStyle(Qt::RoundCap);
            p.setPen(flag);
            const std::vector<float> &t = *s.times;
            const size_t n = std::min({t.size(), s.values.size(), s.flagged.size()});
            for (size_t k = 1; k < n; ++k)
                if (s.flagged[k] && s.flagged[k - 1] && t[k] >= m_t0 && t[k - 1] <= m_t1)
                    p.drawLine(toScreen(s.lane, t[k - 1], s.values[k - 1], target),
                               toScreen(s.lane, t[k], s.values[k], target));
        }
        if (!light) continue;
        const auto [lo, hi] = laneRange(s.lane);
        m_buffer.clear();
        decimate(s, laneRect(s.lane, area), lo, hi, m_buffer);
        if (m_buffer.size() < 2) continue;
        p.setPen(QPen(s.color, 1.3));
        p.drawPolyline(m_buffer);
    }
    if (!light) p.drawImage(area.topLeft(), m_layer);
    p.setRenderHint(QPainter::Antialiasing, true);
    for (const PlotMarker &m : m_content.markers) {
        if (m.lane < 0 || m.lane >= lanes) continue;
        const QPointF c = toScreen(m.lane, m.t, m.y, target);
        p.setPen(QPen(m.color.darker(130), 1.2));
        p.setBrush(m.shape == PlotMarker::Square ? QBrush(Qt::NoBrush) : QBrush(m.color));
        if (m.shape == PlotMarker::Circle) p.drawEllipse(c, 3.5, 3.5);
        if (m.shape == PlotMarker::Square) p.drawRect(QRectF(c.x() - 3, c.y() - 3, 6, 6));
        if (m.shape == PlotMarker::Triangle)
            p.drawPolygon(QPolygonF({c + QPointF(0, -7), c + QPointF(-5, 2), c + QPointF(5, 2)}));
        if (!m.label.isEmpty()) {
            p.setPen(m.color.darker(150));
            p.drawText(place(c + QPointF(6, -6), m.label), m.label);
        }
    }
    p.setBrush(Qt::NoBrush);
    const double cx = area.left() + double(m_cursor - m_t0) / double(m_t1 - m_t0) * area.width();
    p.setPen(QPen(palette().highlight().color(), 1.5));
    p.drawLine(QPointF(cx, target.top()), QPointF(cx, area.bottom()));
    p.setClipping(false);
    p.setPen(palette().highlight().color());
    p.drawText(QPointF(cx + 3, target.top() + fm.ascent() + 1),
               QString::number(double(m_cursor), 'f', 3) + QStringLiteral(" s"));
    p.restore();
}

void CurvePlot::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    render(p, rect());
}

void CurvePlot::mousePressEvent(QMouseEvent *e)
{
    m_last = e->position();
    if (e->button() == Qt::MiddleButton ||
        (e->button() == Qt::LeftButton && (e->modifiers() & Qt::ShiftModifier))) {
        m_panning = true;
    } else if (e->button() == Qt::LeftButton) {
        m_scrubbing = true;
        setCursorTime(timeAt(e->position().x(), plotArea(rect())));
        Q_EMIT cursorMoved(m_cursor);
    }
}

void CurvePlot::mouseMoveEvent(QMouseEvent *e)
{
    const QRect area = plotArea(rect());
    if (m_panning) {
        const QPointF d = e->position() - m_last;
        const double laneHeight = laneRect(0, area).height();
        pan(-d.x() / std::max(1, area.width()), d.y() / std::max(1.0, laneHeight));
    } else if (m_scrubbing) {
        setCursorTime(timeAt(e->position().x(), area));
        Q_EMIT cursorMoved(m_cursor);
    }
    m_last = e->position();
}

void CurvePlot::mouseReleaseEvent(QMouseEvent *)
{
    m_panning = m_scrubbing = false;
}

void CurvePlot::wheelEvent(QWheelEvent *e)
{
    const double f = std::pow(0.85, e->angleDelta().y() / 120.0);
    if (e->modifiers() & Qt::AltModifier)
        scrollLanes(-e->angleDelta().y() / 2 - e->angleDelta().x() / 2);
    else if (e->modifiers() & Qt::ControlModifier)
        zoom(m_t0, 1, f);
    else
        zoom(timeAt(e->position().x(), plotArea(rect())), f);
}

void CurvePlot::keyPressEvent(QKeyEvent *e)
{
    if (e->key() == Qt::Key_A || e->key() == Qt::Key_Home)
        frameAll();
    else if (e->key() == Qt::Key_F)
        frameSelection();
    else
        QWidget::keyPressEvent(e);
}

} // namespace mpml3d::curves
