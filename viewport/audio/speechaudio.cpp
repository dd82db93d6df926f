#include "speechaudio.h"

#include "player/playback.h"

#include <QAudioSink>
#include <QMediaDevices>

#include <algorithm>
#include <cmath>
#include <utility>

namespace mpml3d::audio {

namespace {

QAudioFormat trackFormat()
{
    QAudioFormat f;
    f.setSampleRate(player::SpeechTrack::kSampleRate);
    f.setChannelCount(1);
    f.setSampleFormat(QAudioFormat::Int16);
    return f;
}

} // namespace

SpeechAudio::SpeechAudio(player::Playback *playback, QObject *parent)
    : SpeechAudio(playback, QMediaDevices::defaultAudioOutput(), parent)
{
}

SpeechAudio::SpeechAudio(player::Playback *playback, const QAudioDevice &device, QObject *parent)
    : QObject(parent), m_playback(playback)
{
    playback->addObserver(this);
    connect(playback, &player::Playback::started, this, [this] {
        m_track.clear();
        resync();
        // What happens to the sound is said when there is first something to hear.
        if (!std::exchange(m_started, true) && !m_status.isEmpty()) Q_EMIT message(m_status);
    });
    connect(playback, &player::Playback::stopped, this, [this] {
        m_track.clear();
        if (m_sink) m_sink->suspend();
    });
    connect(playback, &player::Playback::stepped, this, &SpeechAudio::stepped);
    connect(playback, &player::Playback::speedChanged, this, &SpeechAudio::speedChanged);
    m_clock.setPositionSource([this]() -> std::optional<double> {
        if (!m_sink || m_output != Output::Audible || m_sink->state() == QAudio::StoppedState)
            return std::nullopt;
        return double(m_sink->processedUSecs()) / 1e6;
    });
    m_clock.setRunningHandler([this](bool running) {
        if (!m_sink || m_output != Output::Audible) return;
        if (running) {
            resync();
            m_sink->resume();
            pump();
        } else {
            m_sink->suspend();
        }
    });
    open(device);
}

SpeechAudio::~SpeechAudio()
{
    if (m_playback) {
        m_playback->removeObserver(this);
        if (m_playback->clock() == &m_clock) m_playback->setClock(nullptr);
    }
    if (m_sink) m_sink->stop();
}

void SpeechAudio::open(const QAudioDevice &device)
{
    if (device.isNull()) {
        fail(tr("No audio output device: speech is silent, and the presentation runs on the "
                "wall clock."));
        return;
    }
    const QAudioFormat format = trackFormat();
    if (!device.isFormatSupported(format)) {
        fail(tr("The audio device %1 cannot play 22050 Hz mono: speech is silent.")
                 .arg(device.description()));
        return;
    }
    m_sink = new QAudioSink(device, format, this);
    m_sink->setBufferSize(int(format.bytesForDuration(250000)));
    connect(m_sink, &QAudioSink::stateChanged, this, [this](QAudio::State) {
        if (!m_sink) return;
        const QAudio::Error e = m_sink->error();
        if (e == QAudio::OpenError || e == QAudio::FatalError || e == QAudio::IOError)
            fail(tr("The audio device failed: speech is silent, and the presentation runs on "
                    "the wall clock."));
    });
    m_io = m_sink->start();
    if (!m_io || m_sink->error() == QAudio::OpenError || m_sink->error() == QAudio::FatalError) {
        fail(tr("The audio device %1 could not be opened: speech is silent, and the "
                "presentation runs on the wall clock.")
                 .arg(device.description()));
        return;
    }
    m_sink->suspend();
    if (m_playback) {
        m_playback->setClock(&m_clock);
        speedChanged(m_playback->speed());
    }
    if (m_output != Output::Muted) setOutput(Output::Audible, {});
}

void SpeechAudio::fail(const QString &why)
{
    if (m_failed) return;
    m_failed = true;
    if (m_sink) {
        QAudioSink *sink = m_sink;
        m_sink = nullptr;
        m_io = nullptr;
        sink->disconnect(this);
        sink->stop();
        sink->deleteLater();
    }
    if (m_playback && m_playback->clock() == &m_clock) m_playback->setClock(nullptr);
    setOutput(Output::Silent, why);
}

void SpeechAudio::setOutput(Output output, const QString &status)
{
    const bool changed = output != m_output || status != m_status;
    m_output = output;
    m_status = status;
    if (changed && m_started && !status.isEmpty()) Q_EMIT message(status);
}

void SpeechAudio::speedChanged(double speed)
{
    if (!m_sink || !m_playback) return;
    if (speed != 1.0) {
        if (m_playback->clock() == &m_clock) m_playback->setClock(nullptr);
        m_sink->suspend();
        setOutput(Output::Muted,
                  tr("Speech is muted at %1\u00d7 (it plays at 1\u00d7 only, where it keeps its "
                     "pitch); the presentation runs on the wall clock.")
                      .arg(speed));
        return;
    }
    if (m_output == Output::Audible) return;
    setOutput(Output::Audible, tr("Speech is audible again at 1\u00d7."));
    resync();
    m_playback->setClock(&m_clock); // resumes the device if the playback runs
}

void SpeechAudio::resync()
{
    const double t = m_playback ? m_playback->time() : 0;
    m_cursor = m_track.sampleAt(t);
    m_pumpedAt = t;
    m_track.setEarliestStart(m_cursor);
    m_lead = qint64(std::llround(kLeadSeconds * m_track.sampleRate()));
    m_clock.reanchor();
}

void SpeechAudio::stepped()
{
    if (!m_playback) return;
    const double t = m_playback->time();
    // A step while paused, or a time that jumped (a seek): the stream starts again there.
    const double step = m_playback->player() ? m_playback->player()->options().step : 1.0 / 60;
    if (!m_playback->running() || t < m_pumpedAt || t > m_pumpedAt + 0.5 + step) {
        resync();
        return;
    }
    pump();
}

void SpeechAudio::pump()
{
    if (!m_playback || !m_sink || !m_io || m_output != Output::Audible) return;
    m_pumpedAt = m_playback->time();
    const qint64 target = m_track.sampleAt(m_pumpedAt);
    qint64 room = m_sink->bytesFree() / 2;
    std::vector<int16_t> buffer;
    if (m_lead > 0 && room > 0) {
        const qint64 n = std::min(m_lead, room);
        buffer.assign(size_t(n), 0);
        const qint64 wrote = m_io->write(reinterpret_cast<const char *>(buffer.data()), n * 2) / 2;
        m_lead -= std::max<qint64>(0, wrote);
        m_written += std::max<qint64>(0, wrote);
        room -= std::max<qint64>(0, wrote);
    }
    // A device that took nothing for a while (PulseAudio's null sink does so for a second
    // when it wakes up) leaves the stream behind the picture: what it missed is dropped, so
    // that what is heard stays with what is seen, and the clock follows the device from
    // its position now.
    const qint64 maxBehind = qint64(kMaxBehindSeconds * m_track.sampleRate());
    if (target - m_cursor > std::max<qint64>(room, maxBehind)) {
        const qint64 next = target - std::max<qint64>(room, 0);
        m_skipped += next - m_cursor + m_lead;
        m_cursor = next;
        m_lead = 0;
        m_clock.reanchor();
    }
    if (m_lead > 0) return;
    const qint64 n = std::min(target - m_cursor, room);
    if (n <= 0) return;
    buffer.resize(size_t(n));
    m_track.mix(m_cursor, qsizetype(n), buffer.data());
    const qint64 wrote =
        std::max<qint64>(0, m_io->write(reinterpret_cast<const char *>(buffer.data()), n * 2) / 2);
    m_cursor += wrote;
    m_written += wrote;
    m_track.setEarliestStart(m_cursor);
    m_track.forgetBefore(m_cursor - m_track.sampleRate());
}

} // namespace mpml3d::audio
