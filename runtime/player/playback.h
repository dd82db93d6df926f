#pragma once

#include "player/player.h"
#include "player/trace.h"

#include <QElapsedTimer>
#include <QObject>
#include <QTimer>

#include <functional>
#include <memory>

namespace mpml3d::player {

/// Plays a presentation in real time (the IDE, the player window): the player in its fixed
/// steps, paced by the wall clock at a speed from 0.1x (slow motion) to 2x; pause, stop,
/// single steps. Every event goes to the observers (the event log, the inspector), and
/// stepped() tells the views to redraw.
/// The speeds the transport controls offer (1 is real time, 0.1 slow motion).
inline constexpr double kPlaybackSpeeds[] = {0.1, 0.25, 0.5, 1.0, 1.5, 2.0};

class Playback : public QObject
{
    Q_OBJECT

public:
    explicit Playback(QObject *parent = nullptr);
    ~Playback() override;

    /// Builds the player of a checked document (no errors) and starts it paused or running.
    void load(std::shared_ptr<const Document> document, const InputScript *input, bool running);
    /// Takes a player that was built but not started, and starts it paused or running.
    void load(std::unique_ptr<Player> player, bool running);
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
    Player *player() const { return m_player.get(); }
    double time() const { return m_player ? m_player->time() : 0; }

    /// The characters of the players load() builds come from here (null: each loads its
    /// own); a running player takes up a character the cache reloads (Player::Options).
    void setResourceCache(formats::ResourceCache *cache) { m_cache = cache; }
    formats::ResourceCache *resourceCache() const { return m_cache; }

    /// Receives every event of the player (added before load(): kept across runs).
    void addObserver(PlayerObserver *o) { m_observers.push_back(o); }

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

    std::unique_ptr<Player> m_player;
    formats::ResourceCache *m_cache = nullptr;
    std::vector<PlayerObserver *> m_observers;
    FunctionObserver m_forward; ///< what the player reports to: every observer in turn
    QTimer m_timer;
    QElapsedTimer m_wall;
    double m_owed = 0, m_speed = 1;
    bool m_running = false, m_finishedReported = false;
};

} // namespace mpml3d::player
