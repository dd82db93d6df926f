#pragma once

#include "player/events.h"
#include "plot/plot.h"

#include <QPointer>
#include <QString>
#include <QTimer>
#include <QWidget>

#include <memory>
#include <vector>

namespace mpml3d::studio {
class Workspace;
}

namespace mpml3d::editor::graph {

/// The events of a run on a time axis (issue 18): what the timeline under the graph draws.
/// It observes the playback (callbacks on the thread that steps it, the GUI thread). A
/// rewind (Workspace::seek) plays the run again: the events that come again are those it
/// holds (the runtime is deterministic) and are not added twice; the first one that differs
/// (new input given after the rewind) drops what it holds from there on, the future that
/// will not happen any more.
class TimelineModel : public player::PlayerObserver
{
public:
    struct Mark
    {
        enum class Kind { Task, Action, Perception, Link };
        double time = 0;
        Kind kind = Kind::Task;
        int element = -1; ///< the task, action or perception; a link's target
        int state = 0;    ///< the TaskState or ActionState; a link: 1 for stopOn
        QString text;     ///< "talk preempted by regain", ...
        friend bool operator==(const Mark &, const Mark &) = default;
    };
    const std::vector<Mark> &marks() const { return m_marks; }
    /// The furthest time the run reached (the end of the axis).
    double end() const { return m_end; }
    void setEnd(double time);
    /// A new run: nothing recorded.
    void clear();
    /// The plot that plays: it names the links' ends.
    void setPlot(std::shared_ptr<const plot::Plot> plot) { m_plot = std::move(plot); }
    /// The run is played again from its start: what comes now is compared with what is held.
    void replayFromStart();

    void taskChanged(const player::TaskEvent &e) override;
    void actionChanged(const player::ActionEvent &e) override;
    void linkFired(const player::LinkEvent &e) override;
    void perceptionFired(const player::PerceptionEvent &e) override;

private:
    void add(Mark m);
    /// An activity's or perception's name for the marks' texts.
    QString nameOf(int element) const;

    std::shared_ptr<const plot::Plot> m_plot;
    std::vector<Mark> m_marks;
    double m_end = 0;
    size_t m_replayed = 0; ///< marks confirmed by the run played again
    bool m_replaying = false;
};

/// The timeline under the graph: a row per kind of event (tasks, actions, perceptions,
/// links), a time axis, and the cursor at the time the run is at. Dragging the cursor
/// seeks the run there (Workspace::seek): forward it steps on, back it plays the run again
/// from the start without pacing, so that every view (the graph, the event log, the state
/// inspector, the viewport) shows the run as it was at that moment.
class TimelineWidget : public QWidget
{
    Q_OBJECT

public:
    explicit TimelineWidget(studio::Workspace *workspace, QWidget *parent = nullptr);
    ~TimelineWidget() override;

    TimelineModel *model() { return &m_model; }
    /// The time at a point of the widget, and back (the axis spans 0 to the model's end).
    double timeAt(int x) const;
    int xOf(double time) const;
    /// Seeks the run to `time` now (what a drag does, at most every few frames).
    void seekTo(double time);
    QSize sizeHint() const override;

Q_SIGNALS:
    /// The run was moved to a time by the timeline.
    void sought(double time);

protected:
    void paintEvent(QPaintEvent *e) override;
    void mousePressEvent(QMouseEvent *e) override;
    void mouseMoveEvent(QMouseEvent *e) override;
    void mouseReleaseEvent(QMouseEvent *e) override;
    bool event(QEvent *e) override;

private:
    QRectF plotArea() const;
    /// The marks near a point, for the tooltip.
    QString marksNear(int x) const;

    studio::Workspace *m_workspace;
    QPointer<QObject> m_playback;
    TimelineModel m_model;
    QTimer m_seekTimer; ///< coalesces a drag's seeks
    double m_pendingSeek = -1;
    bool m_dragging = false;
};

} // namespace mpml3d::editor::graph
