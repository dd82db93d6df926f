#include "audioclock.h"

namespace mpml3d::audio {

AudioClock::AudioClock(QObject *parent, ClockBlender::Settings settings)
    : player::Clock(parent), m_blender(settings)
{
    m_timer.start();
    m_blender.anchor(wall(), std::nullopt);
}

void AudioClock::setPositionSource(Position position)
{
    m_position = std::move(position);
    reanchor();
}

void AudioClock::setWallSource(Wall w)
{
    m_wall = std::move(w);
    reanchor();
}

double AudioClock::wall() const
{
    return m_wall ? m_wall() : double(m_timer.nsecsElapsed()) / 1e9;
}

std::optional<double> AudioClock::position() const
{
    return m_position ? m_position() : std::nullopt;
}

void AudioClock::reanchor()
{
    m_blender.anchor(wall(), position());
}

double AudioClock::now() const
{
    if (!m_running) return m_blender.now();
    return m_blender.update(wall(), position());
}

void AudioClock::setRunning(bool running)
{
    if (running == m_running) return;
    if (!running) m_blender.update(wall(), position()); // it stops where it got to
    m_running = running;
    if (m_onRunning) m_onRunning(running);
    reanchor();
}

} // namespace mpml3d::audio
