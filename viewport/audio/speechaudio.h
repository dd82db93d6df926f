#pragma once

#include "audio/audioclock.h"
#include "player/events.h"
#include "player/speechtrack.h"

#include <QAudioDevice>
#include <QObject>
#include <QPointer>

class QAudioSink;
class QIODevice;

namespace mpml3d::player {
class Playback;
}

namespace mpml3d::audio {

/// The speech of a playback, heard: what its agents say (player::SpeechTrack, two agents at
/// once mixed) goes to an audio device through a QAudioSink (22050 Hz mono, 16 bit), and the
/// playback runs on an AudioClock that follows the device, so that the words heard, the word
/// events, the subtitles, the visemes and the gestures stay together.
///
/// The audio written is what the presentation has reached, behind a lead of silence
/// written when the stream (re)starts (kLeadSeconds): an utterance is never moved, and the
/// sound is heard at most that lead (plus the device's own latency) after the picture. A
/// device that stops taking audio for a while loses what it missed (kMaxBehindSeconds),
/// rather than being heard later and later.
/// - Pause suspends the device, and the clock stands still; play resumes both.
/// - A single step, a restart, a seek (the time moving while paused or jumping) move the
///   stream to the player's time: stepping is silent (what the device had buffered, at most
///   the lead, still plays).
/// - At a speed other than 1x the speech is muted (the sound would have to be resampled and
///   its pitch would change) and the playback runs on the wall clock; back at 1x it is heard
///   again from the next word on. status() and message() say so.
/// - Without an output device, or when the device cannot be opened or fails, the playback
///   runs on the wall clock, silent, and message() says so once.
class SpeechAudio : public QObject, public player::PlayerObserver
{
    Q_OBJECT

public:
    /// The silence written ahead of the sound when the stream starts: what the device buffers.
    static constexpr double kLeadSeconds = 0.08;
    /// The most the stream may fall behind the picture (a device that stopped taking audio)
    /// before what it missed is dropped.
    static constexpr double kMaxBehindSeconds = 0.15;

    enum class Output {
        Audible, ///< the device plays the speech; the playback runs on the audio clock
        Muted,   ///< a speed other than 1x: silent, the wall clock
        Silent,  ///< no device, or it failed: silent, the wall clock
    };

    /// Plays the speech of `playback` on `device`; the default is the system's default
    /// output (QMediaDevices), a null device means none. Sets the playback's clock (it
    /// outlives this object's clock use: the destructor gives the playback the wall clock
    /// back).
    explicit SpeechAudio(player::Playback *playback, const QAudioDevice &device,
                         QObject *parent = nullptr);
    explicit SpeechAudio(player::Playback *playback, QObject *parent = nullptr);
    ~SpeechAudio() override;

    Output output() const { return m_output; }
    /// What the user is told about the sound now (the status bar's text).
    QString status() const { return m_status; }
    const AudioClock &clock() const { return m_clock; }
    const player::SpeechTrack &track() const { return m_track; }
    /// Samples handed to the device since it was opened (the lead of silence included).
    qint64 samplesWritten() const { return m_written; }
    /// Samples of the track dropped because the device fell behind (kMaxBehindSeconds).
    qint64 samplesSkipped() const { return m_skipped; }
    /// The track sample the stream has been written up to.
    qint64 cursor() const { return m_cursor; }

    void speechStarted(const player::SpeechEvent &e) override { m_track.speechStarted(e); }
    void actionChanged(const player::ActionEvent &e) override { m_track.actionChanged(e); }

Q_SIGNALS:
    /// What happens to the sound changed (muted, no device...): once per change, the first
    /// time when the playback first starts a presentation.
    void message(const QString &text);

private:
    void open(const QAudioDevice &device);
    void fail(const QString &why);
    void setOutput(Output output, const QString &status);
    /// The stream goes on from the player's time, after a new lead of silence.
    void resync();
    /// Writes the track up to the player's time (as much as the device takes).
    void pump();
    void speedChanged(double speed);
    void stepped();

    QPointer<player::Playback> m_playback;
    player::SpeechTrack m_track;
    AudioClock m_clock;
    QAudioSink *m_sink = nullptr;
    QIODevice *m_io = nullptr;
    Output m_output = Output::Silent;
    QString m_status;
    qint64 m_cursor = 0; ///< the next track sample to write
    qint64 m_lead = 0;   ///< samples of silence still to write ahead of it
    qint64 m_written = 0;
    qint64 m_skipped = 0;
    double m_pumpedAt = -1; ///< the player time of the last pump (a jump is a seek)
    bool m_failed = false;
    bool m_started = false; ///< the playback has started a presentation
};

} // namespace mpml3d::audio
