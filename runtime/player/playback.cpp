#include "playback.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mpml3d::player {

Playback::Playback(QObject *parent) : QObject(parent)
{
    m_timer.setInterval(16);
    connect(&m_timer, &QTimer::timeout, this, &Playback::tick);
    attachClock(false);
}

Playback::~Playback() = default;

void Playback::load(std::shared_ptr<const plot::Plot> plot, const InputScript *input, bool running)
{
    Player::Options options;
    options.cache = m_cache;
    options.reloadInBackground = true; // a saved character never stalls the GUI thread
    options.synthesizeAhead = true;    // nor does espeak-ng
    auto player = std::make_unique<Player>(std::move(plot), options);
    if (input) player->setInput(*input);
    load(std::move(player), running);
}

void Playback::load(std::unique_ptr<Player> player, bool running)
{
    stop();
    m_player = std::move(player);
    m_player->addObserver(&m_observers);
    m_finishedReported = false;
    m_owed = 0;
    m_steps = 0;
    m_pauseRequested = false;
    // A player still synthesizing its speech ahead, paced in real time, starts once the
    // speech is ready (at the first reading of the clock after that): its first speech act
    // would otherwise wait for espeak-ng in this thread.
    m_startPending = m_clock->needsPolling() && m_player->synthesizing();
    if (!m_startPending) {
        m_inStep = true;
        m_player->start();
        m_inStep = false;
    }
    Q_EMIT started();
    Q_EMIT stepped();
    if (takePause()) { // an observer asked to pause at what the start did
        Q_EMIT pausedOnRequest();
        return;
    }
    if (running) play();
}

void Playback::requestPause()
{
    m_pauseRequested = true;
    if (m_inStep) return; // taken when the step returns
    // Between steps (a perception fired from outside): once the call that led here returns.
    QMetaObject::invokeMethod(
        this,
        [this] {
            if (takePause()) Q_EMIT pausedOnRequest();
        },
        Qt::QueuedConnection);
}

bool Playback::takePause()
{
    if (!m_pauseRequested) return false;
    m_pauseRequested = false;
    m_owed = 0;
    pause();
    return true;
}

bool Playback::seek(quint64 steps)
{
    if (!m_player) return false;
    m_replaying = true;
    if (steps < m_player->steps())
        load(m_player->rerun(), false); // from the start again
    else
        pause();
    m_inStep = true;
    if (std::exchange(m_startPending, false)) m_player->start(); // a rewind waits for no speech
    while (m_player->steps() < steps) {
        m_player->step();
        ++m_steps;
    }
    m_inStep = false;
    m_replaying = false;
    m_pauseRequested = false; // what the run played again hit was hit before
    m_owed = 0;
    Q_EMIT stepped();
    return true;
}

void Playback::attachClock(bool running)
{
    disconnect(m_clockConnection);
    m_clockConnection = connect(m_clock, &Clock::advanced, this, &Playback::tick);
    m_timer.stop();
    if (!running) return;
    m_lastReading = m_clock->now();
    m_clock->setRunning(true);
    if (m_clock->needsPolling()) m_timer.start();
}

void Playback::setClock(Clock *clock)
{
    Clock *next = clock ? clock : &m_wall;
    if (next == m_clock) return;
    if (m_running) {
        tick(); // what the old clock moved plays first
        m_clock->setRunning(false);
    }
    m_clock = next;
    attachClock(m_running);
}

void Playback::play()
{
    if (!m_player || m_running) return;
    m_running = true;
    attachClock(true);
    Q_EMIT runningChanged(true);
}

void Playback::pause()
{
    if (!m_running) return;
    m_running = false;
    m_timer.stop();
    m_clock->setRunning(false);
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
    m_inStep = true;
    if (std::exchange(m_startPending, false)) m_player->start();
    m_player->step();
    m_inStep = false;
    ++m_steps;
    Q_EMIT stepped();
    if (takePause()) Q_EMIT pausedOnRequest();
}

void Playback::setSpeed(double speed)
{
    if (m_running) tick(); // the time so far at the speed it had
    const double next = std::clamp(speed, 0.1, 2.0);
    if (next == m_speed) return;
    m_speed = next;
    Q_EMIT speedChanged(m_speed);
}

void Playback::tick()
{
    if (!m_running) return;
    const double now = m_clock->now();
    const double moved = std::max(0.0, now - m_lastReading);
    m_lastReading = now;
    // A gap longer than the clock allows (a stalled GUI) plays as that much of the
    // presentation, not as a burst of steps afterwards.
    advance(std::min(moved, m_clock->maxCatchUp() / m_speed));
}

void Playback::advance(double seconds)
{
    if (!m_player || !(seconds > 0)) return;
    // Until the speech synthesized ahead is ready a presentation in real time waits (its
    // time does not move), rather than the thread that steps it. On a clock that moves when
    // told (tests, headless), the steps wait for the speech they need instead.
    if (m_running && m_clock->needsPolling() && m_player->synthesizing()) return;
    if (std::exchange(m_startPending, false)) {
        m_inStep = true;
        m_player->start();
        m_inStep = false;
        if (takePause()) { // an observer asked to pause at what the start did
            Q_EMIT stepped();
            Q_EMIT pausedOnRequest();
            return;
        }
    }
    const double step = m_player->options().step > 0 ? m_player->options().step : 1.0 / 60;
    m_owed += seconds * m_speed;
    // Whole steps of what is owed; a hair short of a step counts as one, so that n
    // readings of 1/n s play n steps of 1/n s however the sums round.
    const double whole = std::floor(m_owed / step + 1e-6);
    bool any = false;
    for (double i = 0; i < whole && !m_pauseRequested; ++i) {
        m_inStep = true;
        m_player->step();
        m_inStep = false;
        ++m_steps;
        any = true;
    }
    m_owed = std::max(0.0, m_owed - whole * step);
    const bool paused = takePause();
    if (any) Q_EMIT stepped();
    if (paused) {
        Q_EMIT pausedOnRequest();
        return;
    }
    if (m_player->finished() && !m_finishedReported) {
        m_finishedReported = true;
        pause();
        Q_EMIT finished();
    }
}

} // namespace mpml3d::player
