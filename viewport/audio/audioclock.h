#pragma once

#include "audio/clockblender.h"
#include "player/clock.h"

#include <QElapsedTimer>

#include <functional>
#include <optional>

namespace mpml3d::audio {

/// The clock of a playback that is heard: the audio device's position (seconds it has
/// played) blended into the monotonic clock by a ClockBlender, so that the presentation
/// follows the sound without jumping when the device reports unevenly, and runs on (in
/// real time) when the device stalls or says nothing. Polled. Paused (setRunning(false)) it
/// stands still; it goes on from there when running again, whatever the device's position
/// did meanwhile (a device restart starts its position again from 0).
class AudioClock : public player::Clock
{
    Q_OBJECT

public:
    using Position = std::function<std::optional<double>()>;
    using Wall = std::function<double()>;

    explicit AudioClock(QObject *parent = nullptr, ClockBlender::Settings settings = {});

    /// Where the device's position comes from (seconds; nullopt when it has none now). An
    /// empty function: the wall time alone.
    void setPositionSource(Position position);
    /// The monotonic time it runs on (seconds); the default is a QElapsedTimer. Tests give
    /// a made-up one.
    void setWallSource(Wall wall);
    /// Follows the device from its present position on, from the clock's present time (the
    /// output restarted or dropped what it had buffered).
    void reanchor();
    /// Called with true when the playback starts running on the clock, false when it pauses
    /// (the output resumes or suspends the device), after the clock has anchored.
    void setRunningHandler(std::function<void(bool)> handler) { m_onRunning = std::move(handler); }

    double now() const override;
    bool needsPolling() const override { return true; }
    double maxCatchUp() const override { return 0.25; }
    void setRunning(bool running) override;
    bool running() const { return m_running; }
    /// Whether the last reading ran on the wall time alone (no device position, or stalled).
    bool freewheeling() const { return m_blender.freewheeling(); }
    const ClockBlender &blender() const { return m_blender; }

private:
    double wall() const;
    std::optional<double> position() const;

    QElapsedTimer m_timer;
    Position m_position;
    Wall m_wall;
    std::function<void(bool)> m_onRunning;
    mutable ClockBlender m_blender; ///< readings move it on: now() is a reading
    bool m_running = false;
};

} // namespace mpml3d::audio
