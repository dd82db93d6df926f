#include "speechtrack.h"

#include "speech/synthesizer.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::player {

namespace {

/// The fade at a cut: 5 ms.
qint64 fadeSamples(int rate)
{
    return std::max<qint64>(1, rate / 200);
}

/// `in` at `from` Hz as `to` Hz, by linear interpolation.
std::vector<int16_t> resample(const std::vector<int16_t> &in, int from, int to)
{
    if (from == to || in.empty() || from <= 0) return in;
    const size_t n = size_t(std::llround(double(in.size()) * to / from));
    std::vector<int16_t> out(n);
    for (size_t i = 0; i < n; ++i) {
        const double x = double(i) * from / to;
        const size_t k = std::min(size_t(x), in.size() - 1);
        const double f = x - double(k);
        const double b = k + 1 < in.size() ? in[k + 1] : in[k];
        out[i] = int16_t(std::lround(in[k] * (1 - f) + b * f));
    }
    return out;
}

} // namespace

SpeechTrack::SpeechTrack(int sampleRate) : m_rate(sampleRate > 0 ? sampleRate : kSampleRate) {}

qint64 SpeechTrack::sampleAt(double seconds) const
{
    return qint64(std::llround(seconds * m_rate));
}

QList<SpeechTrack::Clip> SpeechTrack::clips() const
{
    QMutexLocker lock(&m_mutex);
    return m_clips;
}

qint64 SpeechTrack::end() const
{
    QMutexLocker lock(&m_mutex);
    qint64 e = 0;
    for (const Clip &c : m_clips)
        e = std::max(e, c.stop);
    return e;
}

void SpeechTrack::mix(qint64 from, qsizetype count, int16_t *out) const
{
    if (count <= 0) return;
    std::vector<int32_t> sum(size_t(count), 0);
    const qint64 to = from + count;
    const qint64 fade = fadeSamples(m_rate);
    {
        QMutexLocker lock(&m_mutex);
        for (const Clip &c : m_clips) {
            const qint64 b = std::max(from, c.start), e = std::min(to, c.stop);
            const qint64 natural = c.start + qint64(c.samples->size());
            for (qint64 s = b; s < e; ++s) {
                int32_t v = (*c.samples)[size_t(s - c.start)];
                // A cut fades out over its last samples.
                if (c.stop < natural && c.stop - s <= fade)
                    v = v * int32_t(c.stop - s) / int32_t(fade);
                sum[size_t(s - from)] += v;
            }
        }
    }
    for (qsizetype i = 0; i < count; ++i)
        out[i] = int16_t(std::clamp<int32_t>(sum[size_t(i)], -32768, 32767));
}

std::vector<int16_t> SpeechTrack::render(qint64 length) const
{
    std::vector<int16_t> out(size_t(std::max<qint64>(0, length)));
    mix(0, qsizetype(out.size()), out.data());
    return out;
}

void SpeechTrack::setEarliestStart(qint64 sample)
{
    QMutexLocker lock(&m_mutex);
    m_earliest = sample;
}

void SpeechTrack::forgetBefore(qint64 sample)
{
    QMutexLocker lock(&m_mutex);
    m_clips.removeIf([sample](const Clip &c) { return c.stop < sample; });
}

void SpeechTrack::clear()
{
    QMutexLocker lock(&m_mutex);
    m_clips.clear();
    m_earliest = 0;
}

void SpeechTrack::speechStarted(const SpeechEvent &e)
{
    if (!e.utterance || e.utterance->samples.empty()) return; // estimated timings: silence
    Clip c;
    c.action = e.action.id;
    c.entity = e.action.entity;
    c.samples = std::make_shared<const std::vector<int16_t>>(
        resample(e.utterance->samples, e.utterance->sampleRate, m_rate));
    const qint64 at = sampleAt(e.time);
    QMutexLocker lock(&m_mutex);
    c.start = std::max(at, m_earliest);
    c.late = c.start - at;
    c.stop = c.start + qint64(c.samples->size());
    m_clips.append(std::move(c));
}

void SpeechTrack::actionChanged(const ActionEvent &e)
{
    if (e.state != ActionState::Stopped) return;
    const qint64 at = sampleAt(e.time);
    QMutexLocker lock(&m_mutex);
    for (Clip &c : m_clips)
        if (c.action == e.action.id && c.stop > at) c.stop = std::max(c.start, at + c.late);
}

} // namespace mpml3d::player
