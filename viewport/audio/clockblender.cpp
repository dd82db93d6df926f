#include "clockblender.h"

#include <algorithm>

namespace mpml3d::audio {

void ClockBlender::anchor(double wall, std::optional<double> position)
{
    m_lastWall = wall;
    m_position = position;
    m_positionWall = wall;
    m_offset = position ? m_time - *position : 0;
    m_error = 0;
    m_freewheeling = !position;
}

double ClockBlender::update(double wall, std::optional<double> position)
{
    const double dt = std::max(0.0, wall - m_lastWall);
    m_lastWall = std::max(m_lastWall, wall);
    const double predicted = m_time + dt;
    if (position && (!m_position || *position != *m_position)) {
        if (!m_position) m_offset = predicted - *position; // the first position: no jump
        m_position = position;
        m_positionWall = m_lastWall;
    }
    m_freewheeling =
        !position || !m_position || m_lastWall - m_positionWall > m_settings.stallAfter;
    if (m_freewheeling) {
        m_error = 0;
        m_time = predicted;
        return m_time;
    }
    // Where the device is now: its last position, played on in real time since.
    const double device = *m_position + m_offset + (m_lastWall - m_positionWall);
    m_error = device - predicted;
    const double limit = m_settings.maxSlew * dt;
    m_time = predicted + std::clamp(m_error, -limit, limit);
    return m_time;
}

} // namespace mpml3d::audio
