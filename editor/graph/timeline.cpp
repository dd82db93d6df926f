#include "timeline.h"

#include "documents/livevalidator.h"
#include "player/playback.h"
#include "workspace/workspace.h"

#include <QHelpEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QToolTip>

#include <cmath>

namespace mpml3d::editor::graph {

namespace {

constexpr int kLabelWidth = 78;
constexpr int kRowHeight = 14;
constexpr int kAxisHeight = 16;
constexpr int kRows = 4;
/// A drag seeks at most this often (ms): a rewind plays the run again from its start.
constexpr int kSeekEveryMs = 60;

QString taskText(const player::TaskEvent &e)
{
    switch (e.state) {
    case player::TaskState::Queued:
        return TimelineWidget::tr("%1 queued").arg(e.name);
    case player::TaskState::Running:
        return TimelineWidget::tr("%1 starts").arg(e.name);
    case player::TaskState::Preempted:
        return TimelineWidget::tr("%1 preempted by %2").arg(e.name, e.byName);
    case player::TaskState::Resumed:
        return TimelineWidget::tr("%1 resumes").arg(e.name);
    case player::TaskState::Restarted:
        return TimelineWidget::tr("%1 restarts").arg(e.name);
    case player::TaskState::Ended:
        return TimelineWidget::tr("%1 ends").arg(e.name);
    case player::TaskState::Stopped:
        return TimelineWidget::tr("%1 stopped").arg(e.name);
    }
    return {};
}

QColor markColour(const TimelineModel::Mark &m)
{
    using Kind = TimelineModel::Mark::Kind;
    switch (m.kind) {
    case Kind::Task:
        switch (player::TaskState(m.state)) {
        case player::TaskState::Preempted:
            return QColor(0xe6, 0x51, 0x00);
        case player::TaskState::Ended:
        case player::TaskState::Stopped:
            return QColor(0x60, 0x7d, 0x8b);
        default:
            return QColor(0x2e, 0x7d, 0x32);
        }
    case Kind::Action:
        return player::ActionState(m.state) == player::ActionState::Began
                   ? QColor(0x15, 0x65, 0xc0)
                   : QColor(0x90, 0xa4, 0xae);
    case Kind::Perception:
        return QColor(0xf9, 0xa8, 0x25);
    case Kind::Link:
        return m.state ? QColor(0xc6, 0x28, 0x28) : QColor(0x6a, 0x1b, 0x9a);
    }
    return Qt::black;
}

} // namespace

// --- TimelineModel -----------------------------------------------------------------------

void TimelineModel::setEnd(double time)
{
    m_end = std::max(m_end, time);
}

void TimelineModel::clear()
{
    m_marks.clear();
    m_end = 0;
    m_replayed = 0;
    m_replaying = false;
}

void TimelineModel::replayFromStart()
{
    m_replayed = 0;
    m_replaying = !m_marks.empty();
}

void TimelineModel::add(Mark m)
{
    if (m_replaying) {
        if (m_replayed < m_marks.size() && m_marks[m_replayed] == m) {
            if (++m_replayed == m_marks.size()) m_replaying = false;
            return;
        }
        // The run goes another way from here: what it held beyond is no longer its future.
        m_marks.resize(m_replayed);
        m_end = m.time;
        m_replaying = false;
    }
    m_end = std::max(m_end, m.time);
    m_marks.push_back(std::move(m));
}

void TimelineModel::taskChanged(const player::TaskEvent &e)
{
    add({e.time, Mark::Kind::Task, e.task, int(e.state), taskText(e)});
}

void TimelineModel::actionChanged(const player::ActionEvent &e)
{
    const QString what =
        !e.action.name.isEmpty() ? e.action.name : e.action.entity + u'.' + e.action.command;
    const QString text = e.state == player::ActionState::Began   ? TimelineWidget::tr("%1 begins")
                         : e.state == player::ActionState::Ended ? TimelineWidget::tr("%1 ends")
                                                                 : TimelineWidget::tr("%1 stopped");
    add({e.time, Mark::Kind::Action, e.action.id, int(e.state), text.arg(what)});
}

QString TimelineModel::nameOf(int element) const
{
    if (!m_plot) return QString::number(element);
    if (const plot::Activity *a = m_plot->activity(element); a && !a->name.isEmpty())
        return a->name.toString();
    for (const plot::Perception &p : m_plot->perceptions())
        if (p.id == element) return p.name.toString();
    const plot::Activity *a = m_plot->activity(element);
    return a && a->command ? a->command->entity.toString() + u'.' + a->command->name.toString()
                           : QString::number(element);
}

void TimelineModel::linkFired(const player::LinkEvent &e)
{
    add({e.time, Mark::Kind::Link, e.to, e.stop ? 1 : 0,
         e.stop ? TimelineWidget::tr("%1 stops %2 (stopOn)").arg(nameOf(e.from), nameOf(e.to))
                : TimelineWidget::tr("%1 starts %2 (startOn)").arg(nameOf(e.from), nameOf(e.to))});
}

void TimelineModel::perceptionFired(const player::PerceptionEvent &e)
{
    add({e.time, Mark::Kind::Perception, e.perception, 0,
         TimelineWidget::tr("%1 fires").arg(e.name)});
}

// --- TimelineWidget ----------------------------------------------------------------------

TimelineWidget::TimelineWidget(studio::Workspace *workspace, QWidget *parent)
    : QWidget(parent), m_workspace(workspace)
{
    setObjectName(QStringLiteral("timeline"));
    setMouseTracking(false);
    setToolTip(tr("The run's events in time: drag the cursor to see the run as it was then "
                  "(back plays it again from its start, without pacing)."));
    player::Playback *playback = workspace->playback();
    m_playback = playback;
    playback->addObserver(&m_model);
    connect(workspace, &studio::Workspace::aboutToPlay, this, [this] {
        if (m_workspace->seeking())
            m_model.replayFromStart();
        else
            m_model.clear();
    });
    connect(workspace, &studio::Workspace::runLoaded, this, [this] {
        const auto check = m_workspace->playingCheck();
        m_model.setPlot(check ? check->result.plot : nullptr);
        update();
    });
    connect(playback, &player::Playback::stepped, this, [this, playback] {
        if (!playback->replaying()) m_model.setEnd(playback->time());
        update();
    });
    connect(playback, &player::Playback::stopped, this, qOverload<>(&QWidget::update));
    m_seekTimer.setSingleShot(true);
    m_seekTimer.setInterval(kSeekEveryMs);
    connect(&m_seekTimer, &QTimer::timeout, this, [this] {
        if (m_pendingSeek >= 0) seekTo(std::exchange(m_pendingSeek, -1));
    });
}

TimelineWidget::~TimelineWidget()
{
    if (m_playback) static_cast<player::Playback *>(m_playback.data())->removeObserver(&m_model);
}

QSize TimelineWidget::sizeHint() const
{
    return {400, kAxisHeight + kRows * kRowHeight + 6};
}

QRectF TimelineWidget::plotArea() const
{
    return QRectF(kLabelWidth, 2, std::max(10, width() - kLabelWidth - 8), kRows * kRowHeight);
}

double TimelineWidget::timeAt(int x) const
{
    const QRectF a = plotArea();
    const double end = std::max(m_model.end(), 1e-9);
    return std::clamp((x - a.left()) / a.width(), 0.0, 1.0) * end;
}

int TimelineWidget::xOf(double time) const
{
    const QRectF a = plotArea();
    const double end = std::max(m_model.end(), 1e-9);
    return int(std::lround(a.left() + std::clamp(time / end, 0.0, 1.0) * a.width()));
}

void TimelineWidget::seekTo(double time)
{
    time = std::clamp(time, 0.0, m_model.end());
    if (m_workspace->seek(time)) Q_EMIT sought(time);
    update();
}

void TimelineWidget::paintEvent(QPaintEvent *)
{
    QPainter p(this);
    p.fillRect(rect(), QColor(0xfa, 0xfb, 0xfc));
    const QRectF a = plotArea();
    static const char *const labels[kRows] = {QT_TR_NOOP("Tasks"), QT_TR_NOOP("Actions"),
                                              QT_TR_NOOP("Perceptions"), QT_TR_NOOP("Links")};
    QFont f = font();
    f.setPixelSize(10);
    p.setFont(f);
    for (int r = 0; r < kRows; ++r) {
        const QRectF row(a.left(), a.top() + r * kRowHeight, a.width(), kRowHeight);
        p.fillRect(row, r % 2 ? QColor(0xf0, 0xf3, 0xf6) : Qt::white);
        p.setPen(QColor(0x37, 0x47, 0x4f));
        p.drawText(QRectF(4, row.top(), kLabelWidth - 8, kRowHeight),
                   Qt::AlignVCenter | Qt::AlignRight, tr(labels[r]));
    }
    for (const TimelineModel::Mark &m : m_model.marks()) {
        const int x = xOf(m.time);
        const int r = int(m.kind);
        p.setPen(QPen(markColour(m), 2));
        p.drawLine(QPointF(x, a.top() + r * kRowHeight + 2),
                   QPointF(x, a.top() + (r + 1) * kRowHeight - 2));
    }
    // The axis: seconds, a tick about every 60 pixels.
    const double end = m_model.end();
    p.setPen(QColor(0x60, 0x7d, 0x8b));
    p.drawLine(QPointF(a.left(), a.bottom() + 1), QPointF(a.right(), a.bottom() + 1));
    if (end > 0) {
        const double raw = end * 60 / a.width();
        const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
        double every = magnitude;
        for (double m : {1.0, 2.0, 5.0, 10.0})
            if (m * magnitude >= raw) {
                every = m * magnitude;
                break;
            }
        for (double t = 0; t <= end + 1e-9; t += every) {
            const int x = xOf(t);
            p.drawLine(QPointF(x, a.bottom() + 1), QPointF(x, a.bottom() + 4));
            p.drawText(QRectF(x - 30, a.bottom() + 3, 60, kAxisHeight - 2), Qt::AlignCenter,
                       QStringLiteral("%1 s").arg(t, 0, 'g', 4));
        }
    }
    // The cursor: the time the run is at.
    player::Player *player = m_workspace->playback()->player();
    if (player) {
        const int x = xOf(player->time());
        p.setPen(QPen(QColor(0xc6, 0x28, 0x28), 2));
        p.drawLine(QPointF(x, a.top()), QPointF(x, a.bottom() + 4));
        p.setBrush(QColor(0xc6, 0x28, 0x28));
        p.drawPolygon(
            QPolygonF({QPointF(x - 5, a.top()), QPointF(x + 5, a.top()), QPointF(x, a.top() + 6)}));
    }
}

void TimelineWidget::mousePressEvent(QMouseEvent *e)
{
    if (e->button() != Qt::LeftButton || !m_workspace->playback()->loaded()) return;
    m_dragging = true;
    m_workspace->playback()->pause();
    m_pendingSeek = timeAt(int(e->position().x()));
    if (!m_seekTimer.isActive()) m_seekTimer.start();
}

void TimelineWidget::mouseMoveEvent(QMouseEvent *e)
{
    if (!m_dragging) return;
    m_pendingSeek = timeAt(int(e->position().x()));
    if (!m_seekTimer.isActive()) m_seekTimer.start();
}

void TimelineWidget::mouseReleaseEvent(QMouseEvent *e)
{
    if (!m_dragging || e->button() != Qt::LeftButton) return;
    m_dragging = false;
    m_seekTimer.stop();
    m_pendingSeek = -1;
    seekTo(timeAt(int(e->position().x())));
}

QString TimelineWidget::marksNear(int x) const
{
    QStringList out;
    for (const TimelineModel::Mark &m : m_model.marks())
        if (std::abs(xOf(m.time) - x) <= 3 && out.size() < 12)
            out << QStringLiteral("%1 s  %2").arg(m.time, 0, 'f', 3).arg(m.text);
    return out.join(u'\n');
}

bool TimelineWidget::event(QEvent *e)
{
    if (e->type() == QEvent::ToolTip) {
        auto *h = static_cast<QHelpEvent *>(e);
        const QString near = marksNear(h->pos().x());
        QToolTip::showText(h->globalPos(), near.isEmpty() ? toolTip() : near, this);
        return true;
    }
    return QWidget::event(e);
}

} // namespace mpml3d::editor::graph
