#pragma once

#include "player/clock.h"
#include "player/events.h"
#include "player/player.h"

#include <QObject>
#include <QTimer>

#include <memory>

namespace mpml3d::player {

/// Plays a presentation in time (the IDE, the player window): the player in its fixed
/// steps (Player::Options::step), paced by a clock (the wall clock unless told otherwise)
/// at a speed from 0.1x (slow motion) to 2x; pause, stop, single steps. Every event goes to
/// the observers (the event log, the inspector), and stepped() tells the views to redraw.
/// The speeds the transport controls offer (1 is real time, 0.1 slow motion).
inline constexpr double kPlaybackSpeeds[] = {0.1, 0.25, 0.5, 1.0, 1.5, 2.0};

class Playback : public QObject
{
    Q_OBJECT

public:
    explicit Playback(QObject *parent = nullptr);
    ~Playback() override;

    /// Builds the player of a checked plot (CheckResult::plot of a document without errors)
    /// and starts it paused or running. Nothing is parsed or validated again. Its speech is
    /// synthesized ahead (Player::Options::synthesizeAhead): on a polled (real-time) clock
    /// the player's start() waits, without blocking, until that is done.
    void load(std::shared_ptr<const plot::Plot> plot, const InputScript *input, bool running);
    /// Takes a player that was built but not started, and starts it paused or running.
    void load(std::unique_ptr<Player> player, bool running);
    void play();
    void pause();
    /// Ends the run; the player is gone.
    void stop();
    /// One player step (pauses first).
    void stepOnce();
    /// Changes the speed (clamped to 0.1-2); the time the clock moved before the change
    /// plays at the speed it had.
    void setSpeed(double speed);
    double speed() const { return m_speed; }

    /// The clock that paces the playback from now on (not owned: it outlives the
    /// playback, or is replaced first); null: the wall clock. Running goes on, from the
    /// new clock's present.
    void setClock(Clock *clock);
    Clock *clock() const { return m_clock; }

    bool loaded() const { return bool(m_player); }
    bool running() const { return m_running; }
    Player *player() const { return m_player.get(); }
    double time() const { return m_player ? m_player->time() : 0; }
    /// The player steps taken since load() (single steps included).
    quint64 steps() const { return m_steps; }

    /// The characters of the players load() builds come from here (null: each loads its
    /// own); a running player takes up a character the cache reloads, loaded on a worker
    /// thread and swapped in at a step boundary once complete (Player::Options::
    /// reloadInBackground): a save while playing does not stall the thread that steps.
    void setResourceCache(formats::ResourceCache *cache) { m_cache = cache; }
    formats::ResourceCache *resourceCache() const { return m_cache; }

    /// Receives every event of the player (added before load(): kept across runs).
    void addObserver(PlayerObserver *o) { m_observers.add(o); }
    void removeObserver(PlayerObserver *o) { m_observers.remove(o); }

    /// Plays `seconds` of clock time at the current speed, running or not (tests, and
    /// what the clock's readings come to). While running on a polled (real-time) clock, a
    /// player still synthesizing its speech ahead (Player::synthesizing()) lets the time
    /// pass without playing it: the presentation starts once its speech is ready, and no
    /// step waits for espeak-ng.
    void advance(double seconds);

    /// Pauses at the end of the step that runs now (an observer's breakpoint): no further
    /// step runs, the time owed is dropped, pausedOnRequest() tells why. Outside a step
    /// (before the first, between two), the next advance() pauses before stepping. The
    /// player is only paused, never changed: played on, it gives the events it would have
    /// given without the pause.
    void requestPause();
    /// Whether a pause was asked for and has not yet been taken.
    bool pauseRequested() const { return m_pauseRequested; }

    /// Plays the run again from its start to `steps` steps (Player::rerun(): the same plot,
    /// input and inputs from outside), paused there, without pacing or redrawing in
    /// between: a rewind. Forward of the present, the player steps on instead. Observers
    /// see the events from the start again (after stopped() and started()), with
    /// replaying() true; stepped() comes once at the end. A rewind replaces the player, as
    /// load() does: whoever holds player() takes the new one (the IDE rewinds through
    /// Workspace::seek(), which says so). Breakpoints do not stop a seek. False without a
    /// player.
    bool seek(quint64 steps);
    /// Within seek(): the events are those of a run played again.
    bool replaying() const { return m_replaying; }

Q_SIGNALS:
    /// A pause asked for with requestPause() was taken (after stepped()).
    void pausedOnRequest();

    void stepped();
    void started();
    void stopped();
    void runningChanged(bool running);
    /// setSpeed() changed the speed (an audio output mutes or unmutes).
    void speedChanged(double speed);
    /// The presentation reached its end (nothing left to run).
    void finished();

private:
    /// Takes a requested pause (true), if there is one.
    bool takePause();

    /// Reads the clock and plays the time it moved since the last reading.
    void tick();
    void attachClock(bool running);

    std::unique_ptr<Player> m_player;
    formats::ResourceCache *m_cache = nullptr;
    ObserverList m_observers; ///< what the player reports to: every observer in turn
    QTimer m_timer;           ///< polls a clock that needs it
    WallClock m_wall;
    Clock *m_clock = &m_wall;
    QMetaObject::Connection m_clockConnection;
    double m_lastReading = 0; ///< the clock's time at the last reading
    double m_owed = 0;        ///< presentation time not yet stepped (less than one step)
    double m_speed = 1;
    quint64 m_steps = 0;
    bool m_running = false, m_finishedReported = false;
    bool m_pauseRequested = false, m_replaying = false;
    bool m_inStep = false;       ///< the player steps (or starts): a pause waits for its end
    bool m_startPending = false; ///< loaded, its start waits for the speech synthesized ahead
};

} // namespace mpml3d::player
