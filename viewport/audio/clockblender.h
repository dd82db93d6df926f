#pragma once

#include <optional>

namespace mpml3d::audio {

/// Blends an audio device's position into a monotonic clock. The device reports how much it
/// has played unevenly (in periods, sometimes not at all for a second or more), so the
/// clock runs on a monotonic wall time and is pulled towards the position at a bounded rate
/// (the slew): it never goes back, never jumps, and never runs slower than 1 - maxSlew or
/// faster than 1 + maxSlew times real time. Between two changes of the position the device
/// is taken to play on in real time; when the position has not moved for `stallAfter`
/// seconds the clock freewheels on the wall time alone until the position moves again.
/// Pure arithmetic on the readings it is given (the unit tests feed it made-up ones).
class ClockBlender
{
public:
    struct Settings
    {
        double maxSlew = 0.1;    ///< the most the correction changes the rate (10 %)
        double stallAfter = 0.2; ///< seconds without a new position before freewheeling
    };

    ClockBlender() = default;
    explicit ClockBlender(Settings s) : m_settings(s) {}

    /// Starts (or restarts, after a pause or a device restart) following a device whose
    /// position is `position` at wall time `wall`; the clock goes on from where it stood.
    void anchor(double wall, std::optional<double> position);
    /// The clock at wall time `wall` (not before the previous call's) with the device at
    /// `position` (nullopt: the device says nothing; the clock freewheels).
    double update(double wall, std::optional<double> position);
    double now() const { return m_time; }
    /// Whether the last update ran on the wall time alone (no position, or a stalled one).
    bool freewheeling() const { return m_freewheeling; }
    /// The device's time minus the clock's at the last update (0 while freewheeling).
    double error() const { return m_error; }
    const Settings &settings() const { return m_settings; }

private:
    Settings m_settings;
    double m_time = 0;                ///< the clock
    double m_lastWall = 0;            ///< wall time of the last update
    double m_offset = 0;              ///< clock time minus device position, set at anchor()
    std::optional<double> m_position; ///< the last position seen...
    double m_positionWall = 0;        ///< ...and when it last changed
    bool m_freewheeling = true;
    double m_error = 0;
};

} // namespace mpml3d::audio
