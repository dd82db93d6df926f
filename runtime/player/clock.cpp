#include "clock.h"

namespace mpml3d::player {

WallClock::WallClock(QObject *parent) : Clock(parent)
{
    m_timer.start();
}

double WallClock::now() const
{
    return double(m_timer.nsecsElapsed()) / 1e9;
}

void VirtualClock::advance(double seconds)
{
    if (!(seconds > 0)) return;
    m_now += seconds;
    Q_EMIT advanced();
}

} // namespace mpml3d::player
