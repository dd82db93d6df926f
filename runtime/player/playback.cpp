#include "playback.h"

#include <algorithm>

namespace mpml3d::player {

Playback::Playback(QObject *parent)
    : QObject(parent), m_forward([this](const TraceEvent &e) {
          for (PlayerObserver *o : m_observers)
              o->event(e);
      })
{
    m_timer.setInterval(16);
    connect(&m_timer, &QTimer::timeout, this, &Playback::tick);
}

Playback::~Playback() = default;

void Playback::load(std::shared_ptr<const Document> document, const InputScript *input,
                    bool running)
{
    Player::Options options;
    options.cache = m_cache;
    auto player = std::make_unique<Player>(std::move(document), options);
    if (input) player->setInput(*input);
    load(std::move(player), running);
}

void Playback::load(std::unique_ptr<Player> player, bool running)
{
    stop();
    m_player = std::move(player);
    m_player->addObserver(&m_forward);
    m_finishedReported = false;
    m_owed = 0;
    m_player->start();
    Q_EMIT started();
    Q_EMIT stepped();
    if (running) play();
}

void Playback::play()
{
    if (!m_player) return;
    m_running = true;
    m_wall.restart();
    m_timer.start();
    Q_EMIT runningChanged(true);
}

void Playback::pause()
{
    if (!m_running) return;
    m_running = false;
    m_timer.stop();
    Q_EMIT runningChanged(false);
}

void Playback::stop()
{
    pause();
    if (!m_player) return;
    m_player.reset();
    Q_EMIT stopped();
}

void Playback::stepOnce()
{
    pause();
    if (!m_player) return;
    m_player->step();
    Q_EMIT stepped();
}

void Playback::setSpeed(double speed)
{
    m_speed = std::clamp(speed, 0.1, 2.0);
}

void Playback::tick()
{
    // At most a quarter second of catching up per tick: a stalled GUI does not freeze in
    // a burst of steps afterwards.
    advance(std::min(double(m_wall.restart()) / 1000.0, 0.25 / m_speed));
}

void Playback::advance(double seconds)
{
    if (!m_player) return;
    m_owed += seconds * m_speed;
    const double step = 1.0 / 60;
    bool any = false;
    while (m_owed >= step) {
        m_player->step();
        m_owed -= step;
        any = true;
    }
    if (any) Q_EMIT stepped();
    if (m_player->finished() && !m_finishedReported) {
        m_finishedReported = true;
        pause();
        Q_EMIT finished();
    }
}

} // namespace mpml3d::player
