#pragma once

#include "player/player.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <functional>
#include <memory>

namespace mpml3d::editor {

/// An observer that calls a function for each event.
class FunctionObserver : public player::PlayerObserver
{
public:
    explicit FunctionObserver(std::function<void(const player::TraceEvent &)> fn)
        : m_fn(std::move(fn))
    {
    }
    void event(const player::TraceEvent &e) override { m_fn(e); }

private:
    std::function<void(const player::TraceEvent &)> m_fn;
};

/// Plays a presentation in the IDE: the player in its fixed steps, paced by the wall clock
/// at a speed from 0.1x (slow motion) to 2x; pause, stop, single steps. Every event goes
/// to the observers (the event log, the inspector), and stepped() tells the views to
/// redraw.
class Playback : public QObject
{
    Q_OBJECT

public:
    explicit Playback(QObject *parent = nullptr);
    ~Playback() override;

    /// Builds the player of a checked document (no errors) and starts it paused or running.
    void load(std::shared_ptr<const Document> document, const player::InputScript *input,
              bool running);
    void play();
    void pause();
    /// Ends the run; the player is gone.
    void stop();
    /// One player step (pauses first).
    void stepOnce();
    void setSpeed(double speed);
    double speed() const { return m_speed; }

    bool loaded() const { return bool(m_player); }
    bool running() const { return m_running; }
    player::Player *player() const { return m_player.get(); }
    double time() const { return m_player ? m_player->time() : 0; }

    /// Receives every event of the player (added before load(): kept across runs).
    void addObserver(player::PlayerObserver *o) { m_observers.push_back(o); }

    /// Advances as if `seconds` of wall time passed (tests drive the clock with it).
    void advance(double seconds);

Q_SIGNALS:
    void stepped();
    void started();
    void stopped();
    void runningChanged(bool running);
    /// The presentation reached its end (nothing left to run).
    void finished();

private:
    void tick();

    std::unique_ptr<player::Player> m_player;
    std::vector<player::PlayerObserver *> m_observers;
    FunctionObserver m_forward; ///< what the player reports to: every observer in turn
    QTimer m_timer;
    QElapsedTimer m_wall;
    double m_owed = 0, m_speed = 1;
    bool m_running = false, m_finishedReported = false;
};

} // namespace mpml3d::editor
