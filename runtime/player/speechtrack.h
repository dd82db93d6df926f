#pragma once

#include "player/events.h"

#include <QList>
#include <QMutex>

#include <cstdint>
#include <memory>
#include <vector>

namespace mpml3d::player {

/// The speech of a presentation as one audio track (mono, 16 bit): every utterance placed
/// at the time its speech act started (SpeechEvent::time), cut where the act was stopped
/// (with a 5 ms fade, not a click), the voices of agents speaking at once summed and
/// clipped to 16 bits. Observe a player with it (Player::addObserver, Playback::
/// addObserver); mix() reads any stretch of the track, from any thread, while the player
/// goes on adding to it (the live audio output reads it from the audio side).
class SpeechTrack : public PlayerObserver
{
public:
    static constexpr int kSampleRate = 22050; ///< espeak-ng's rate; other rates are resampled

    explicit SpeechTrack(int sampleRate = kSampleRate);

    int sampleRate() const { return m_rate; }
    /// The sample at presentation time `seconds` (rounded to the nearest).
    qint64 sampleAt(double seconds) const;

    /// One utterance on the track.
    struct Clip
    {
        int action = -1; ///< the speech act (activity id)
        QString entity;
        qint64 start = 0;                                    ///< its first sample on the track
        qint64 stop = 0;                                     ///< one past its last (cut or not)
        std::shared_ptr<const std::vector<int16_t>> samples; ///< at sampleRate()
        qint64 late = 0; ///< samples it starts after its speech act (setEarliestStart)
    };
    /// The clips so far, in the order their speech acts started.
    QList<Clip> clips() const;
    /// One past the last sample that sounds (0 when nothing was said).
    qint64 end() const;

    /// Writes samples [from, from + count) of the track to `out`: silence where nobody
    /// speaks. Thread-safe.
    void mix(qint64 from, qsizetype count, int16_t *out) const;
    /// Samples [0, length) of the track.
    std::vector<int16_t> render(qint64 length) const;

    /// Utterances that start from now on begin at `sample` at the earliest: a live output
    /// that has already handed the device the audio past their start plays them that late
    /// rather than cut off their beginning (Clip::late says by how much). 0 by default.
    void setEarliestStart(qint64 sample);
    /// Forgets the clips that end before `sample` (a long live run keeps what it may still
    /// play, not all it said).
    void forgetBefore(qint64 sample);
    /// Forgets every clip (a restart).
    void clear();

    void speechStarted(const SpeechEvent &e) override;
    void actionChanged(const ActionEvent &e) override;

private:
    const int m_rate;
    mutable QMutex m_mutex;
    QList<Clip> m_clips;
    qint64 m_earliest = 0;
};

} // namespace mpml3d::player
