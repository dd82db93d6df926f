#include "editor/adverbs/phasetimeline.h"

#include "documents/catalogdocument.h"
#include "editor/adverbs/adverbspace.h"

#include <QFileInfo>
#include <QMouseEvent>
#include <QPainter>
#include <QUndoStack>

#include <algorithm>
#include <cmath>
#include <iterator>

namespace mpml3d::editor {

namespace {

/// Boundaries closer than this are one keytime (as anim::Clip::keytimes counts them).
constexpr float kSameTime = 1e-5f;
constexpr int kGrab = 5; ///< pixels either side of a boundary that grab it

QColor phaseColour(int index)
{
    static const QRgb colours[] = {0xffaec7e8, 0xffffbb78, 0xff98df8a, 0xffff9896,
                                   0xffc5b0d5, 0xffc49c94, 0xfff7b6d2, 0xffdbdb8d};
    return QColor::fromRgb(colours[size_t(index) % std::size(colours)]);
}

QString seconds(double t)
{
    return QString::number(t, 'g', 4);
}

} // namespace

PhaseTimeline::PhaseTimeline(QWidget *parent) : QWidget(parent)
{
    setMouseTracking(true);
    setSizePolicy(QSizePolicy::Expanding, QSizePolicy::Fixed); // as tall as its rows
}

void PhaseTimeline::setCatalog(studio::CatalogDocument *catalog)
{
    if (m_catalog) m_catalog->disconnect(this);
    m_catalog = catalog;
    m_gesture = -1;
    if (catalog) {
        connect(catalog, &studio::CatalogDocument::catalogChanged, this, &PhaseTimeline::reread);
        connect(catalog, &studio::CatalogDocument::phasesChanged, this, &PhaseTimeline::reread);
        connect(catalog, &studio::CatalogDocument::animationTextChanged, this,
                &PhaseTimeline::reread);
    }
    reread();
}

void PhaseTimeline::setGesture(int gesture)
{
    m_gesture = gesture;
    m_selSample = m_selPhase = -1;
    m_drag = {};
    reread();
}

void PhaseTimeline::setWeights(const std::vector<float> &weights)
{
    m_weights = weights;
    blend();
    updateGeometry();
    update();
}

const std::vector<anim::Phase> &PhaseTimeline::phases(int sample) const
{
    static const std::vector<anim::Phase> none;
    return sample >= 0 && sample < sampleCount() ? m_rows[size_t(sample)].phases : none;
}

float PhaseTimeline::duration(int sample) const
{
    return sample >= 0 && sample < sampleCount() ? m_rows[size_t(sample)].duration : 0.0f;
}

void PhaseTimeline::reread()
{
    m_rows.clear();
    m_phaseNames.clear();
    if (m_catalog && m_gesture >= 0 && m_gesture < int(m_catalog->catalog().gestures.size())) {
        const auto &samples = m_catalog->catalog().gestures[size_t(m_gesture)].samples;
        for (int s = 0; s < int(samples.size()); ++s) {
            Row row;
            row.animation = QString::fromStdString(samples[size_t(s)].animation);
            row.label = QFileInfo(row.animation).fileName().remove(QStringLiteral(".anim.xml"));
            if (const auto clip = m_catalog->clip(row.animation)) {
                row.read = true;
                row.duration = clip->duration;
                row.phases = clip->phases;
                for (const anim::Phase &p : row.phases)
                    if (std::find(m_phaseNames.begin(), m_phaseNames.end(),
                                  QString::fromStdString(p.name)) == m_phaseNames.end())
                        m_phaseNames.push_back(QString::fromStdString(p.name));
            }
            m_rows.push_back(std::move(row));
        }
    }
    if (m_selSample >= sampleCount() || m_selPhase >= int(phases(m_selSample).size()))
        m_selSample = m_selPhase = -1;
    if (m_drag.sample >= sampleCount()) m_drag = {};
    blend();
    update();
}

void PhaseTimeline::blend()
{
    // As anim::GestureState::setAdverbs blends them: in float, sample by sample.
    m_blended.clear();
    if (m_weights.size() != m_rows.size() || m_rows.empty() || !m_catalog) return;
    std::vector<std::vector<float>> keys;
    for (const Row &row : m_rows) {
        const auto clip = row.read ? m_catalog->clip(row.animation) : nullptr;
        if (!clip) return;
        keys.push_back(clip->keytimes());
        if (keys.back().size() != keys.front().size()) return;
    }
    m_blended.assign(keys.front().size(), 0.0f);
    for (size_t s = 0; s < keys.size(); ++s) {
        const float w = m_weights[s];
        if (w == 0) continue;
        for (size_t k = 0; k < m_blended.size(); ++k)
            m_blended[k] += w * keys[s][k];
    }
}

void PhaseTimeline::selectPhase(int sample, int phase)
{
    if (sample < 0 || sample >= sampleCount() || phase < 0 || phase >= int(phases(sample).size()))
        sample = phase = -1;
    m_selSample = sample;
    m_selPhase = phase;
    update();
}

int PhaseTimeline::labelWidth() const
{
    int w = fontMetrics().horizontalAdvance(tr("At the probe"));
    for (const Row &row : m_rows)
        w = std::max(w, fontMetrics().horizontalAdvance(row.label));
    return std::min(w + 18, std::max(60, width() / 3));
}

QRectF PhaseTimeline::axisRect() const
{
    // Under the rows (the samples' and the blended one): the time axis.
    const double left = labelWidth() + 6, right = std::max(left + 10, double(width()) - 12);
    return QRectF(QPointF(left, 4), QPointF(right, rowRect(sampleCount()).bottom() + 2));
}

double PhaseTimeline::axisEnd() const
{
    double end = 0;
    for (const Row &row : m_rows)
        end = std::max(end, double(row.duration));
    if (!m_blended.empty()) end = std::max(end, double(m_blended.back()));
    return end > 0 ? end : 1.0;
}

double PhaseTimeline::xOf(double t) const
{
    const QRectF r = axisRect();
    return r.left() + std::clamp(t / axisEnd(), 0.0, 1.0) * r.width();
}

double PhaseTimeline::timeAt(double x) const
{
    const QRectF r = axisRect();
    return std::clamp((x - r.left()) / r.width(), 0.0, 1.0) * axisEnd();
}

QRectF PhaseTimeline::rowRect(int sample) const
{
    const double h = fontMetrics().height() + 10;
    const double gap = sample >= sampleCount() ? 6 : 0; // the blended row stands apart
    return QRectF(0, 4 + gap + sample * (h + 3), width(), h);
}

int PhaseTimeline::rowAt(double y) const
{
    for (int s = 0; s < sampleCount(); ++s)
        if (rowRect(s).top() <= y && y < rowRect(s).bottom()) return s;
    return -1;
}

QPointF PhaseTimeline::boundaryPoint(int sample, int phase, bool end) const
{
    const auto &list = phases(sample);
    if (phase < 0 || phase >= int(list.size())) return {};
    const anim::Phase &p = list[size_t(phase)];
    return {xOf(double(end ? p.end : p.begin)), rowRect(sample).center().y()};
}

int PhaseTimeline::adjacent(const Row &row, int phase, bool end) const
{
    const int other = end ? phase + 1 : phase - 1;
    if (other < 0 || other >= int(row.phases.size())) return -1;
    const anim::Phase &p = row.phases[size_t(phase)], &o = row.phases[size_t(other)];
    return std::abs((end ? p.end : p.begin) - (end ? o.begin : o.end)) < kSameTime ? other : -1;
}

std::pair<float, float> PhaseTimeline::boundaryRange(int sample, int phase, bool end) const
{
    const auto &list = phases(sample);
    if (phase < 0 || phase >= int(list.size())) return {0.0f, 0.0f};
    const Row &row = m_rows[size_t(sample)];
    const anim::Phase &p = list[size_t(phase)];
    const int other = adjacent(row, phase, end);
    if (end) {
        const float hi = other >= 0                     ? list[size_t(other)].end
                         : phase + 1 < int(list.size()) ? list[size_t(phase) + 1].begin
                                                        : row.duration;
        return {p.begin, hi};
    }
    const float lo = other >= 0  ? list[size_t(other)].begin
                     : phase > 0 ? list[size_t(phase) - 1].end
                                 : 0.0f;
    return {lo, p.end};
}

bool PhaseTimeline::moveBoundary(int sample, int phase, bool end, float time)
{
    m_refusal.clear();
    if (!m_catalog || sample < 0 || sample >= sampleCount() ||
        phase >= int(phases(sample).size()) || phase < 0) {
        m_refusal = tr("No such phase.");
        return false;
    }
    const Row &row = m_rows[size_t(sample)];
    const auto [lo, hi] = boundaryRange(sample, phase, end);
    if (!std::isfinite(time) || time < lo || time > hi) {
        m_refusal = tr("The %1 of %2 can move from %3 s to %4 s (its neighbours and the ends "
                       "of the clip).")
                        .arg(end ? tr("end") : tr("begin"),
                             QString::fromStdString(row.phases[size_t(phase)].name), seconds(lo),
                             seconds(hi));
        return false;
    }
    const int other = adjacent(row, phase, end);
    anim::Phase mine = row.phases[size_t(phase)];
    const float old = end ? mine.end : mine.begin;
    if (time == old) return true;
    (end ? mine.end : mine.begin) = time;
    // Both phases that meet there, the one that shrinks first, so that no step overlaps.
    std::vector<std::pair<int, anim::Phase>> steps{{phase, mine}};
    if (other >= 0) {
        anim::Phase theirs = row.phases[size_t(other)];
        (end ? theirs.begin : theirs.end) = time;
        const bool rightShrinks = time > old; // the phase on the right loses time
        const bool otherIsRight = end;
        if (rightShrinks == otherIsRight)
            steps.insert(steps.begin(), {other, theirs});
        else
            steps.emplace_back(other, theirs);
    }
    const QString animation = row.animation; // rows are read again by the edits
    QUndoStack *stack = m_catalog->undoStack();
    if (steps.size() > 1)
        stack->beginMacro(tr("Move the %1 of %2 in %3")
                              .arg(end ? tr("end") : tr("begin"),
                                   QString::fromStdString(row.phases[size_t(phase)].name),
                                   row.label));
    bool ok = true;
    for (const auto &[index, value] : steps)
        if (ok && !m_catalog->setPhase(animation, index, value)) {
            m_refusal = m_catalog->refusal();
            ok = false;
        }
    if (steps.size() > 1) stack->endMacro();
    return ok;
}

bool PhaseTimeline::boundaryAt(QPointF pos, int &sample, int &phase, bool &end) const
{
    sample = rowAt(pos.y());
    if (sample < 0) return false;
    double best = kGrab + 1;
    const auto &list = phases(sample);
    for (int p = 0; p < int(list.size()); ++p)
        for (bool e : {true, false}) { // an end before the begin that meets it
            const double d = std::abs(boundaryPoint(sample, p, e).x() - pos.x());
            if (d < best) {
                best = d;
                phase = p;
                end = e;
            }
        }
    return best <= kGrab;
}

void PhaseTimeline::mousePressEvent(QMouseEvent *event)
{
    if (event->button() != Qt::LeftButton) return QWidget::mousePressEvent(event);
    int s = -1, p = -1;
    bool end = false;
    if (boundaryAt(event->position(), s, p, end)) {
        m_drag = {s, p, end, end ? phases(s)[size_t(p)].end : phases(s)[size_t(p)].begin, false};
        return;
    }
    s = rowAt(event->position().y());
    const double t = timeAt(event->position().x());
    const auto &list = phases(s);
    for (int k = 0; k < int(list.size()); ++k)
        if (double(list[size_t(k)].begin) <= t && t <= double(list[size_t(k)].end)) {
            selectPhase(s, k);
            Q_EMIT phaseSelected(s, k);
            return;
        }
}

void PhaseTimeline::mouseMoveEvent(QMouseEvent *event)
{
    if (m_drag.sample < 0) {
        int s = -1, p = -1;
        bool end = false;
        setCursor(boundaryAt(event->position(), s, p, end) ? Qt::SizeHorCursor : Qt::ArrowCursor);
        return;
    }
    const auto [lo, hi] = boundaryRange(m_drag.sample, m_drag.phase, m_drag.end);
    const float t = float(std::round(timeAt(event->position().x()) * 1000.0) / 1000.0);
    m_drag.time = std::clamp(t, lo, hi);
    m_drag.moved = true;
    update();
}

void PhaseTimeline::mouseReleaseEvent(QMouseEvent *event)
{
    if (event->button() != Qt::LeftButton || m_drag.sample < 0)
        return QWidget::mouseReleaseEvent(event);
    const Drag drag = m_drag;
    m_drag = {};
    if (drag.moved && !moveBoundary(drag.sample, drag.phase, drag.end, drag.time))
        Q_EMIT message(m_refusal);
    selectPhase(drag.sample, drag.phase);
    Q_EMIT phaseSelected(drag.sample, drag.phase);
    update();
}

QSize PhaseTimeline::sizeHint() const
{
    return {360, int(rowRect(std::max(1, sampleCount())).bottom()) + fontMetrics().height() + 12};
}

QSize PhaseTimeline::minimumSizeHint() const
{
    return {200, sizeHint().height()};
}

void PhaseTimeline::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    p.fillRect(rect(), palette().base());
    const QRectF axis = axisRect();
    const auto colours = sampleColours();
    if (m_rows.empty()) {
        p.setPen(palette().color(QPalette::PlaceholderText));
        p.drawText(rect(), Qt::AlignCenter, tr("No samples to show."));
        return;
    }
    auto nameIndex = [this](const std::string &name) {
        const auto it =
            std::find(m_phaseNames.begin(), m_phaseNames.end(), QString::fromStdString(name));
        return int(it - m_phaseNames.begin());
    };
    // A row of phases: bars with names and flags, the performing span above them.
    auto drawPhases = [&](QRectF row, const std::vector<anim::Phase> &list, int sample) {
        float performBegin = -1, performEnd = -1;
        for (int k = 0; k < int(list.size()); ++k) {
            const anim::Phase &ph = list[size_t(k)];
            const QRectF bar(QPointF(xOf(double(ph.begin)), row.top() + 4),
                             QPointF(xOf(double(ph.end)), row.bottom() - 1));
            p.setPen(Qt::NoPen);
            p.setBrush(phaseColour(nameIndex(ph.name)));
            p.drawRect(bar);
            if (ph.vital || ph.vitalHold) {
                p.setBrush(QBrush(QColor(0, 0, 0, 70), Qt::BDiagPattern));
                p.drawRect(bar);
            }
            const bool selected = sample == m_selSample && k == m_selPhase;
            p.setPen(QPen(selected ? palette().color(QPalette::Highlight) : QColor(90, 90, 90),
                          selected ? 2.0 : 1.0));
            p.setBrush(Qt::NoBrush);
            p.drawRect(bar);
            QString text = QString::fromStdString(ph.name);
            if (ph.vitalHold)
                text += QStringLiteral(" VH");
            else if (ph.vital)
                text += QStringLiteral(" V");
            p.setPen(palette().color(QPalette::Text));
            p.drawText(bar.adjusted(3, 0, -2, 0), Qt::AlignVCenter | Qt::AlignLeft,
                       fontMetrics().elidedText(text, Qt::ElideRight, int(bar.width()) - 4));
            if (ph.performing) {
                if (performBegin < 0) performBegin = ph.begin;
                performEnd = ph.end;
            }
        }
        if (performBegin >= 0) {
            p.setPen(Qt::NoPen);
            p.setBrush(QColor(40, 40, 40));
            p.drawRect(QRectF(QPointF(xOf(double(performBegin)), row.top() + 1),
                              QPointF(xOf(double(performEnd)), row.top() + 3)));
        }
    };
    std::vector<std::vector<float>> keys(m_rows.size());
    for (int s = 0; s < sampleCount(); ++s) {
        const Row &row = m_rows[size_t(s)];
        const QRectF r = rowRect(s);
        p.setPen(Qt::NoPen);
        p.setBrush(QColor::fromRgb(colours[size_t(s) % colours.size()]));
        p.drawEllipse(QPointF(6, r.center().y()), 4, 4);
        p.setPen(palette().color(QPalette::Text));
        p.drawText(QRectF(13, r.top(), axis.left() - 16, r.height()),
                   Qt::AlignVCenter | Qt::AlignLeft,
                   fontMetrics().elidedText(row.label, Qt::ElideMiddle, int(axis.left()) - 16));
        if (!row.read) {
            p.setPen(palette().color(QPalette::PlaceholderText));
            p.drawText(QRectF(axis.left(), r.top(), axis.width(), r.height()),
                       Qt::AlignVCenter | Qt::AlignLeft, tr("(its animation file is not read)"));
            continue;
        }
        std::vector<anim::Phase> list = row.phases;
        if (m_drag.sample == s && m_drag.moved) { // where the drag takes it
            const int other = adjacent(row, m_drag.phase, m_drag.end);
            (m_drag.end ? list[size_t(m_drag.phase)].end : list[size_t(m_drag.phase)].begin) =
                m_drag.time;
            if (other >= 0)
                (m_drag.end ? list[size_t(other)].begin : list[size_t(other)].end) = m_drag.time;
        }
        p.setPen(QPen(palette().color(QPalette::Mid), 1));
        p.drawLine(QPointF(xOf(0), r.bottom()), QPointF(xOf(double(row.duration)), r.bottom()));
        drawPhases(r, list, s);
        anim::Clip c;
        c.duration = row.duration;
        c.phases = list;
        keys[size_t(s)] = c.keytimes();
    }
    // The keytimes the engine aligns: the same one of neighbouring rows joined.
    p.setPen(QPen(QColor(0, 0, 0, 90), 1, Qt::DotLine));
    for (int s = 0; s + 1 < sampleCount(); ++s) {
        const auto &a = keys[size_t(s)], &b = keys[size_t(s) + 1];
        if (a.size() != b.size()) continue;
        for (size_t k = 0; k < a.size(); ++k)
            p.drawLine(QPointF(xOf(double(a[k])), rowRect(s).bottom()),
                       QPointF(xOf(double(b[k])), rowRect(s + 1).top() + 4));
    }
    const QRectF blendedRow = rowRect(sampleCount());
    p.setPen(palette().color(QPalette::Text));
    p.drawText(QRectF(4, blendedRow.top(), axis.left() - 6, blendedRow.height()),
               Qt::AlignVCenter | Qt::AlignLeft, tr("At the probe"));
    if (!m_blended.empty() && !m_rows.front().phases.empty()) {
        // The first sample's phases on the blended keytimes, as the engine's phase table.
        const auto &first = keys.front().empty() ? std::vector<float>{} : keys.front();
        std::vector<anim::Phase> list = m_rows.front().phases;
        auto blendedTime = [&](float t) {
            size_t best = 0;
            for (size_t k = 1; k < first.size(); ++k)
                if (std::abs(first[k] - t) < std::abs(first[best] - t)) best = k;
            return best < m_blended.size() ? m_blended[best] : t;
        };
        for (anim::Phase &ph : list) {
            ph.begin = blendedTime(ph.begin);
            ph.end = blendedTime(ph.end);
        }
        drawPhases(blendedRow, list, -1);
    } else {
        p.setPen(palette().color(QPalette::PlaceholderText));
        p.drawText(QRectF(axis.left(), blendedRow.top(), axis.width(), blendedRow.height()),
                   Qt::AlignVCenter | Qt::AlignLeft,
                   tr("(the samples' phases do not align: nothing to blend)"));
    }
    // The axis, in seconds.
    const double end = axisEnd();
    const double step = end > 4 ? 1.0 : end > 2 ? 0.5 : end > 0.8 ? 0.2 : 0.1;
    const double y = axis.bottom() + 2;
    p.setPen(palette().color(QPalette::Text));
    p.drawLine(QPointF(axis.left(), y), QPointF(axis.right(), y));
    for (double t = 0; t <= end + 1e-9; t += step) {
        const double x = xOf(t);
        p.drawLine(QPointF(x, y), QPointF(x, y + 3));
        p.drawText(QRectF(x - 30, y + 3, 60, fontMetrics().height()), Qt::AlignHCenter,
                   t == 0 ? QStringLiteral("0 s") : seconds(t));
    }
}

} // namespace mpml3d::editor
