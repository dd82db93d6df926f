#include "editor/adverbs/adverbplot.h"

#include "anim/verb.h"
#include "documents/catalogdocument.h"

#include <QElapsedTimer>
#include <QFileInfo>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QToolTip>

#include <algorithm>
#include <cmath>

namespace mpml3d::editor {

namespace {
constexpr int kSampleRadius = 6;
constexpr int kHitRadius = 10;
/// The field's budget while a sample is dragged: one frame at 60 Hz, with room to paint.
constexpr double kDragFieldMs = 12.0;

QString number(double v)
{
    return QString::number(v, 'g', 3);
}
} // namespace

AdverbPlot::AdverbPlot(QWidget *parent) : QWidget(parent)
{
    setMouseTracking(true);
    setAttribute(Qt::WA_OpaquePaintEvent);
    setFocusPolicy(Qt::ClickFocus);
}

void AdverbPlot::setCatalog(studio::CatalogDocument *catalog)
{
    if (m_catalog) m_catalog->disconnect(this);
    m_catalog = catalog;
    m_gesture = -1;
    if (catalog)
        connect(catalog, &studio::CatalogDocument::catalogChanged, this, &AdverbPlot::reread);
    reread();
}

void AdverbPlot::setGesture(int gesture)
{
    m_gesture = gesture;
    m_probe.clear(); // the defaults of the new gesture
    m_x = 0;
    m_y = 1;
    m_selected = -1;
    reread();
}

void AdverbPlot::reread()
{
    const std::vector<float> before = m_probe;
    const anim::GestureDefinition *g = nullptr;
    if (m_catalog && m_gesture >= 0 && m_gesture < int(m_catalog->catalog().gestures.size()))
        g = &m_catalog->catalog().gestures[size_t(m_gesture)];
    m_space = g ? AdverbSpace(*g) : AdverbSpace();
    m_positions.clear();
    m_labels.clear();
    if (g) {
        for (const anim::GestureSample &s : g->samples) {
            m_positions.push_back(s.position);
            m_positions.back().resize(g->adverbs.size(), 0.0f);
            QString name = QFileInfo(QString::fromStdString(s.animation)).fileName();
            if (name.endsWith(u".anim.xml")) name.chop(9);
            m_labels.push_back(name);
        }
    }
    const int dims = m_space.dimensions();
    if (int(m_probe.size()) != dims) {
        m_probe.clear();
        for (const anim::AdverbDimension &a : m_space.adverbs())
            m_probe.push_back(a.defaultValue);
    }
    for (int d = 0; d < dims; ++d) {
        const anim::AdverbDimension &a = m_space.adverbs()[size_t(d)];
        m_probe[size_t(d)] = std::clamp(m_probe[size_t(d)], a.min, a.max);
    }
    if (dims < 2) {
        m_x = 0;
        m_y = -1;
    } else if (m_x < 0 || m_x >= dims || m_y < 0 || m_y >= dims || m_x == m_y) {
        m_x = 0;
        m_y = 1;
    }
    if (m_selected >= m_space.sampleCount()) m_selected = -1;
    m_hover.clear();
    invalidateField();
    update();
    if (m_probe != before) Q_EMIT probeChanged();
}

void AdverbPlot::setAxes(int x, int y)
{
    m_x = x;
    m_y = y;
    const int dims = m_space.dimensions();
    if (dims < 2) {
        m_x = 0;
        m_y = -1;
    } else if (x < 0 || x >= dims || y < 0 || y >= dims || x == y) {
        m_x = 0;
        m_y = 1;
    }
    invalidateField();
    update();
}

void AdverbPlot::setProbe(const std::vector<float> &probe)
{
    std::vector<float> next = m_probe;
    for (size_t d = 0; d < next.size() && d < probe.size(); ++d) {
        const anim::AdverbDimension &a = m_space.adverbs()[d];
        if (std::isfinite(probe[d])) next[d] = std::clamp(probe[d], a.min, a.max);
    }
    if (next == m_probe) return;
    // The field is a slice through the probe: it changes with the pinned adverbs only.
    for (size_t d = 0; d < next.size(); ++d)
        if (int(d) != m_x && int(d) != m_y && next[d] != m_probe[d]) invalidateField();
    m_probe = std::move(next);
    update();
    Q_EMIT probeChanged();
}

std::vector<float> AdverbPlot::probeWeights() const
{
    std::vector<float> w;
    m_space.weights(m_probe, w);
    return w;
}

void AdverbPlot::setSnap(bool on)
{
    m_snap = on;
    update();
}

void AdverbPlot::setSelectedSample(int sample)
{
    m_selected = sample >= 0 && sample < m_space.sampleCount() ? sample : -1;
    update();
}

QRect AdverbPlot::plotRect() const
{
    const int text = fontMetrics().height();
    return rect().adjusted(text + 54, text, -text - 8, -(text * 2 + 14));
}

double AdverbPlot::fractionOf(int adverb, float value) const
{
    return anim::normalizedAdverb(m_space.adverbs()[size_t(adverb)], value);
}

float AdverbPlot::valueOf(int adverb, double fraction) const
{
    const anim::AdverbDimension &a = m_space.adverbs()[size_t(adverb)];
    fraction = std::clamp(fraction, 0.0, 1.0);
    if (m_snap) fraction = std::round(fraction * gridSteps()) / gridSteps();
    return std::clamp(float(a.min + fraction * (double(a.max) - a.min)), a.min, a.max);
}

QPointF AdverbPlot::samplePoint(int sample) const
{
    const QRectF r = plotRect();
    const std::vector<float> &pos = m_positions[size_t(sample)];
    const double x = r.left() + fractionOf(m_x, pos[size_t(m_x)]) * r.width();
    if (m_y < 0) return {x, r.top()}; // its own weight is 1 where it sits
    return {x, r.bottom() - fractionOf(m_y, pos[size_t(m_y)]) * r.height()};
}

QPointF AdverbPlot::probePoint() const
{
    const QRectF r = plotRect();
    if (m_probe.empty()) return r.center();
    const double x = r.left() + fractionOf(m_x, m_probe[size_t(m_x)]) * r.width();
    if (m_y < 0) return {x, r.center().y()};
    return {x, r.bottom() - fractionOf(m_y, m_probe[size_t(m_y)]) * r.height()};
}

std::vector<float> AdverbPlot::valuesAt(QPointF pos) const
{
    std::vector<float> v = m_probe;
    if (v.empty()) return v;
    const QRectF r = plotRect();
    const anim::AdverbDimension &ax = m_space.adverbs()[size_t(m_x)];
    v[size_t(m_x)] =
        std::clamp(float(ax.min + std::clamp((pos.x() - r.left()) / r.width(), 0.0, 1.0) *
                                      (double(ax.max) - ax.min)),
                   ax.min, ax.max);
    if (m_y >= 0) {
        const anim::AdverbDimension &ay = m_space.adverbs()[size_t(m_y)];
        v[size_t(m_y)] =
            std::clamp(float(ay.min + std::clamp((r.bottom() - pos.y()) / r.height(), 0.0, 1.0) *
                                          (double(ay.max) - ay.min)),
                       ay.min, ay.max);
    }
    return v;
}

int AdverbPlot::sampleAt(QPointF pos) const
{
    int best = -1;
    double bestDistance = kHitRadius;
    for (int s = 0; s < int(m_positions.size()); ++s) {
        const QPointF d = samplePoint(s) - pos;
        const double distance = std::hypot(d.x(), d.y());
        if (distance <= bestDistance) { // the later one is drawn on top
            best = s;
            bestDistance = distance;
        }
    }
    return best;
}

QString AdverbPlot::sampleLabel(int sample) const
{
    return m_labels[size_t(sample)];
}

void AdverbPlot::updateField()
{
    const bool dragging = m_drag == Drag::Sample;
    if (!m_fieldDirty && !(m_fieldStep > 1 && !dragging)) return;
    const QRect r = plotRect();
    const QSize size = m_y < 0 ? QSize(r.width(), 1) : r.size();
    int step = 1;
    if (dragging && m_fullFieldMs > kDragFieldMs)
        step = std::clamp(int(std::ceil(std::sqrt(m_fullFieldMs / kDragFieldMs))), 2, 8);
    FieldSlice slice{m_x, m_y, std::vector<float>(size_t(m_space.dimensions()))};
    anim::normalizeAdverbs(m_space.adverbs(), m_probe, slice.point);
    QElapsedTimer timer;
    timer.start();
    m_field = regionField(m_space, slice, size, sampleColours(), step);
    if (step == 1) m_fullFieldMs = double(timer.nsecsElapsed()) / 1e6;
    m_fieldStep = step;
    m_fieldDirty = false;
}

void AdverbPlot::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), palette().window());
    const QRect r = plotRect();
    auto message = [&](const QString &text) {
        p.setPen(palette().color(QPalette::PlaceholderText));
        p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, text);
    };
    if (!m_catalog || m_gesture < 0 || m_space.sampleCount() == 0) {
        message(m_catalog ? tr("Choose a gesture with samples to see its adverb space.")
                          : tr("Open a gestures file to see its adverb spaces."));
        return;
    }
    if (m_space.dimensions() == 0) {
        message(tr("This gesture has no adverbs: it plays its sample as it is."));
        return;
    }
    if (r.width() < 8 || r.height() < 8) return;
    updateField();
    p.drawImage(r, m_field);
    p.setRenderHint(QPainter::Antialiasing);
    if (m_snap) {
        p.setPen(QPen(QColor(0, 0, 0, 40), 1));
        for (int i = 1; i < gridSteps(); ++i) {
            const double x = r.left() + r.width() * double(i) / gridSteps();
            p.drawLine(QPointF(x, r.top()), QPointF(x, r.bottom()));
            if (m_y < 0) continue;
            const double y = r.top() + r.height() * double(i) / gridSteps();
            p.drawLine(QPointF(r.left(), y), QPointF(r.right(), y));
        }
    }
    paintAxes(p, r);
    if (m_y < 0) paintCurves(p, r);
    // The probe: a ring, with lines to the axes.
    const QPointF probe = probePoint();
    p.setPen(QPen(QColor(0, 0, 0, 90), 1, Qt::DashLine));
    p.drawLine(QPointF(probe.x(), r.top()), QPointF(probe.x(), r.bottom()));
    if (m_y >= 0) p.drawLine(QPointF(r.left(), probe.y()), QPointF(r.right(), probe.y()));
    paintSamples(p, r);
    p.setBrush(Qt::NoBrush);
    p.setPen(QPen(Qt::white, 4));
    p.drawEllipse(probe, 8, 8);
    p.setPen(QPen(Qt::black, 2));
    p.drawEllipse(probe, 8, 8);
}

void AdverbPlot::paintAxes(QPainter &p, QRect r)
{
    p.setPen(palette().color(QPalette::WindowText));
    p.setBrush(Qt::NoBrush);
    p.drawRect(QRectF(r).adjusted(-0.5, -0.5, 0.5, 0.5));
    const QFontMetrics fm = fontMetrics();
    const auto &adverbs = m_space.adverbs();
    const anim::AdverbDimension &ax = adverbs[size_t(m_x)];
    for (int i = 0; i <= 4; ++i) {
        const double f = i / 4.0, x = r.left() + f * r.width();
        p.drawLine(QPointF(x, r.bottom()), QPointF(x, r.bottom() + 4));
        const QString t = number(ax.min + f * (double(ax.max) - ax.min));
        p.drawText(QRectF(x - 40, r.bottom() + 5, 80, fm.height()), Qt::AlignHCenter, t);
    }
    const QString xTitle =
        QStringLiteral("%1  [%2, %3]")
            .arg(QString::fromStdString(ax.name), number(ax.min), number(ax.max));
    p.drawText(QRectF(r.left(), r.bottom() + 6 + fm.height(), r.width(), fm.height() + 4),
               Qt::AlignHCenter, xTitle);
    const double yMin = m_y < 0 ? 0 : adverbs[size_t(m_y)].min,
                 yMax = m_y < 0 ? 1 : adverbs[size_t(m_y)].max;
    for (int i = 0; i <= 4; ++i) {
        const double f = i / 4.0, y = r.bottom() - f * r.height();
        p.drawLine(QPointF(r.left() - 4, y), QPointF(r.left(), y));
        p.drawText(QRectF(r.left() - 46, y - fm.height() / 2.0, 40, fm.height()),
                   Qt::AlignRight | Qt::AlignVCenter, number(yMin + f * (yMax - yMin)));
    }
    const QString yTitle = m_y < 0 ? tr("weight")
                                   : QStringLiteral("%1  [%2, %3]")
                                         .arg(QString::fromStdString(adverbs[size_t(m_y)].name),
                                              number(yMin), number(yMax));
    p.save();
    p.translate(2 + fm.height(), r.center().y());
    p.rotate(-90);
    p.drawText(QRectF(-r.height() / 2.0, -fm.height(), r.height(), fm.height()), Qt::AlignHCenter,
               yTitle);
    p.restore();
}

void AdverbPlot::paintCurves(QPainter &p, QRect r)
{
    // Over a line, each sample's weight as a curve: where the others take over shows.
    const int n = m_space.sampleCount();
    std::vector<QPolygonF> curves(static_cast<size_t>(n));
    std::vector<float> point(size_t(m_space.dimensions())), w;
    anim::normalizeAdverbs(m_space.adverbs(), m_probe, point);
    for (int x = 0; x <= r.width(); x += 2) {
        point[size_t(m_x)] = float(x) / float(r.width());
        m_space.weightsAt(point, w);
        for (int s = 0; s < n; ++s)
            curves[size_t(s)] << QPointF(r.left() + x, r.bottom() - w[size_t(s)] * r.height());
    }
    const auto colours = sampleColours();
    for (int s = 0; s < n; ++s) {
        p.setPen(QPen(QColor::fromRgb(colours[size_t(s) % colours.size()]), 1.5));
        p.drawPolyline(curves[size_t(s)]);
    }
}

void AdverbPlot::paintSamples(QPainter &p, QRect r)
{
    const auto colours = sampleColours();
    const int dims = m_space.dimensions();
    std::vector<float> probe(static_cast<size_t>(dims));
    anim::normalizeAdverbs(m_space.adverbs(), m_probe, probe);
    for (int s = 0; s < int(m_positions.size()); ++s) {
        // A sample off the slice (pinned adverbs elsewhere) fades with its distance from it.
        double off = 0;
        const auto at = m_space.normalizedPosition(s);
        for (int d = 0; d < dims; ++d)
            if (d != m_x && d != m_y) off += std::pow(double(at[size_t(d)]) - probe[size_t(d)], 2);
        const int alpha = int(255 * std::clamp(1.0 - 2.0 * std::sqrt(off), 0.3, 1.0));
        const QPointF c = samplePoint(s);
        QColor fill = QColor::fromRgb(colours[size_t(s) % colours.size()]);
        fill.setAlpha(alpha);
        if (s == m_selected) {
            p.setPen(QPen(palette().color(QPalette::Highlight), 3));
            p.setBrush(Qt::NoBrush);
            p.drawEllipse(c, kSampleRadius + 4, kSampleRadius + 4);
        }
        p.setPen(QPen(QColor(0, 0, 0, alpha), 1.5));
        p.setBrush(fill);
        p.drawEllipse(c, kSampleRadius, kSampleRadius);
        const QString label = sampleLabel(s);
        const QFontMetrics fm = fontMetrics();
        QPointF at2 = c + QPointF(kSampleRadius + 4, -kSampleRadius);
        if (at2.x() + fm.horizontalAdvance(label) > r.right())
            at2.setX(c.x() - kSampleRadius - 4 - fm.horizontalAdvance(label));
        if (at2.y() - fm.ascent() < r.top()) at2.setY(c.y() + kSampleRadius + fm.ascent());
        QPainterPath text;
        text.addText(at2, font(), label);
        p.setPen(QPen(QColor(255, 255, 255, alpha * 3 / 4), 3));
        p.setBrush(Qt::NoBrush);
        p.drawPath(text);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor(0, 0, 0, alpha));
        p.drawPath(text);
    }
}

void AdverbPlot::mousePressEvent(QMouseEvent *event)
{
    if (event->button() != Qt::LeftButton || m_space.dimensions() == 0) return;
    const QPointF pos = event->position();
    if (const int s = sampleAt(pos); s >= 0) {
        m_drag = Drag::Sample;
        m_dragSample = s;
        m_dragMoved = false;
        m_dragOffset = samplePoint(s) - pos;
        m_selected = s;
        update();
        Q_EMIT sampleClicked(s);
        return;
    }
    if (!plotRect()
             .adjusted(-kHitRadius, -kHitRadius, kHitRadius, kHitRadius)
             .contains(pos.toPoint()))
        return;
    m_drag = Drag::Probe;
    mouseMoveEvent(event);
}

void AdverbPlot::mouseMoveEvent(QMouseEvent *event)
{
    const QPointF pos = event->position();
    const QRectF r = plotRect();
    if (m_drag == Drag::Sample && m_catalog && m_dragSample < int(m_positions.size())) {
        const QPointF target = pos + m_dragOffset;
        std::vector<float> next = m_positions[size_t(m_dragSample)];
        next[size_t(m_x)] = valueOf(m_x, (target.x() - r.left()) / r.width());
        if (m_y >= 0) next[size_t(m_y)] = valueOf(m_y, (r.bottom() - target.y()) / r.height());
        // Onto another sample the document refuses; the sample waits where it was.
        if (next != m_positions[size_t(m_dragSample)] &&
            m_catalog->moveSample(m_gesture, m_dragSample, next, false))
            m_dragMoved = true;
        return;
    }
    if (m_drag == Drag::Probe) {
        std::vector<float> next = m_probe;
        next[size_t(m_x)] = valueOf(m_x, (pos.x() - r.left()) / r.width());
        if (m_y >= 0) next[size_t(m_y)] = valueOf(m_y, (r.bottom() - pos.y()) / r.height());
        setProbe(next);
    }
    if (m_space.sampleCount() == 0 || m_space.dimensions() == 0 || !r.contains(pos)) {
        if (!m_hover.empty()) {
            m_hover.clear();
            QToolTip::hideText();
            Q_EMIT hoverChanged();
        }
        return;
    }
    const std::vector<float> at = valuesAt(pos);
    m_space.weights(at, m_hover);
    m_hoverAt = at;
    QStringList lines;
    QStringList coordinates;
    for (int d = 0; d < m_space.dimensions(); ++d)
        coordinates << QStringLiteral("%1 %2").arg(
            QString::fromStdString(m_space.adverbs()[size_t(d)].name), number(at[size_t(d)]));
    lines << coordinates.join(QStringLiteral(", "));
    for (int s = 0; s < int(m_hover.size()); ++s)
        lines << QStringLiteral("%1: %2 %")
                     .arg(sampleLabel(s), QString::number(100.0 * m_hover[size_t(s)], 'f', 1));
    QToolTip::showText(event->globalPosition().toPoint(), lines.join(u'\n'), this);
    Q_EMIT hoverChanged();
}

void AdverbPlot::mouseReleaseEvent(QMouseEvent *event)
{
    if (event->button() != Qt::LeftButton) return;
    if (m_drag == Drag::Sample && m_dragMoved && m_catalog) {
        // Ends the drag's undo step where the sample is now.
        const auto &gestures = m_catalog->catalog().gestures;
        if (m_gesture < int(gestures.size()) &&
            m_dragSample < int(gestures[size_t(m_gesture)].samples.size()))
            m_catalog->moveSample(
                m_gesture, m_dragSample,
                gestures[size_t(m_gesture)].samples[size_t(m_dragSample)].position, true);
    }
    m_drag = Drag::None;
    m_dragSample = -1;
    if (m_fieldStep > 1) update(); // the full field again
}

void AdverbPlot::leaveEvent(QEvent *)
{
    if (m_hover.empty()) return;
    m_hover.clear();
    Q_EMIT hoverChanged();
}

void AdverbPlot::resizeEvent(QResizeEvent *)
{
    invalidateField();
}

} // namespace mpml3d::editor
