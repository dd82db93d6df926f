#pragma once

#include <QElapsedTimer>
#include <QObject>

#include <limits>

namespace mpml3d::player {

/// What paces a Playback: a time in seconds that only moves forward. The playback reads
/// now() when it starts running and again whenever it may have moved on, and plays the
/// difference (times its speed) in the player's steps. A clock says how the playback
/// learns that its time moved:
/// - a clock that moves by itself without telling (the wall clock) asks to be polled;
///   the playback then reads it from a timer, about once per frame;
/// - a clock that knows when it moves (the virtual clock of tests and headless runs, an
///   audio clock that hears from the device after each period it played) emits
///   advanced() instead, and is not polled.
///
/// An audio clock (the speech issue) is the audio device's position: now() is the number
/// of frames the device has played, in seconds (QAudioSink::processedUSecs() or the
/// period callback's count), so that the picture follows the sound; setRunning() starts
/// and suspends the device with the playback, so that its position stands still while
/// paused; it emits advanced() from the thread the playback lives in (queue the signal
/// from an audio thread). Its now() must never go back, also across a device restart.
class Clock : public QObject
{
    Q_OBJECT

public:
    using QObject::QObject;

    /// Seconds since an origin of the clock's own; never less than an earlier reading.
    virtual double now() const = 0;
    /// Whether the playback has to read now() from a timer (no advanced() signals).
    virtual bool needsPolling() const = 0;
    /// The most presentation time one reading may play (seconds, whatever the speed): a
    /// longer gap (a stalled GUI, a suspended laptop) is cut to it, so that the
    /// presentation does not race through the missed time in one burst of steps.
    /// Unlimited unless a clock says otherwise.
    virtual double maxCatchUp() const { return std::numeric_limits<double>::infinity(); }
    /// The playback starts (true) or pauses (false) running on this clock: an audio
    /// clock starts or suspends its device. The default does nothing.
    virtual void setRunning(bool running) { Q_UNUSED(running); }

Q_SIGNALS:
    /// The time moved on (clocks that are not polled).
    void advanced();
};

/// Real time, from the monotonic clock (QElapsedTimer); polled. A gap of more than a
/// quarter second between two readings plays as a quarter second.
class WallClock : public Clock
{
    Q_OBJECT

public:
    explicit WallClock(QObject *parent = nullptr);
    double now() const override;
    bool needsPolling() const override { return true; }
    double maxCatchUp() const override { return 0.25; }

private:
    QElapsedTimer m_timer;
};

/// Time that moves only when told (tests, headless runs, rendering a video frame by
/// frame): advance() moves it and emits advanced(), so the playback plays exactly that
/// much, however long it takes.
class VirtualClock : public Clock
{
    Q_OBJECT

public:
    using Clock::Clock;
    double now() const override { return m_now; }
    bool needsPolling() const override { return false; }
    /// Moves the time on by `seconds` (nothing if it is not above 0).
    void advance(double seconds);

private:
    double m_now = 0;
};

} // namespace mpml3d::player
