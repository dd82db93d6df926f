#pragma once

#include <QList>
#include <QString>

#include <cstdint>
#include <vector>

/// Text to speech with the timing of every word and phoneme, by espeak-ng in
/// synchronous mode (no audio device needed). Speech actions take their subaction
/// timeline from here: word i of an utterance begins and ends where the synthesizer
/// says it does. The same text and voice always give the same timeline.
namespace mpml3d::speech {

/// One word of the utterance, as speech::utteranceWords() counts them.
struct WordTiming
{
    qsizetype textBegin = 0; ///< UTF-16 indices into Utterance::text
    qsizetype textEnd = 0;
    double begin = 0; ///< seconds from the start of the utterance
    double end = 0;
};

/// One phoneme (IPA name) with its start and end, for lip synchronization.
struct PhonemeTiming
{
    QString name;
    double begin = 0;
    double end = 0;
};

struct Utterance
{
    QString text;
    QString voice;
    int sampleRate = 0;
    std::vector<int16_t> samples; ///< mono, 16 bit
    QList<WordTiming> words;      ///< one per word of the text, in order, begin <= end
    QList<PhonemeTiming> phonemes;
    double duration = 0; ///< seconds of audio, trailing pause included
    QString error;       ///< empty on success (then words has one entry per word)

    bool ok() const { return error.isEmpty(); }
};

/// How an utterance is spoken beyond its voice: espeak-ng's rate, pitch and volume. Values
/// outside the ranges are clamped to them.
struct Prosody
{
    int rate = 0;    ///< words per minute, 80-450; 0: espeak-ng's default (175)
    int pitch = -1;  ///< 0-99; -1: the default (50)
    int volume = -1; ///< percent, 0-200; -1: the default (100)

    bool isDefault() const { return rate == 0 && pitch < 0 && volume < 0; }
    /// Over `base`, what this one sets (a speak's arguments over the entity's properties).
    Prosody over(const Prosody &base) const
    {
        return {rate ? rate : base.rate, pitch >= 0 ? pitch : base.pitch,
                volume >= 0 ? volume : base.volume};
    }
};

/// Synthesizes `text` with the espeak-ng `voice` (e.g. "en+f3"; empty: "en").
/// Thread-safe (espeak-ng has global state; calls are serialized). Results are cached per
/// process, as the engine is: espeak-ng 1.51 lets one utterance influence the next by a few
/// samples, so a text is synthesized once and reused (up to 4096 utterances or 64 MiB of
/// audio, then the cache starts again empty). A voice espeak-ng
/// does not know, or a missing espeak-ng installation, gives an Utterance whose error
/// says so; its words then carry an estimate of 0.3 s per word so that a plot still runs.
Utterance synthesize(const QString &text, const QString &voice = {});
/// The same, with `prosody` (the default prosody gives exactly what synthesize(text, voice)
/// gives).
Utterance synthesize(const QString &text, const QString &voice, const Prosody &prosody);

/// Starts synthesizing `text` with `voice` on a worker thread (one, shared by the process),
/// unless it is synthesized or being synthesized already; a synthesize() of it meanwhile
/// waits for that one rather than starting again. What a player knows it will say, it
/// synthesizes ahead so that the thread that steps it does not wait for espeak-ng.
void prefetch(const QString &text, const QString &voice = {}, const Prosody &prosody = {});
/// Whether synthesize(text, voice, prosody) would answer at once from the cache.
bool synthesized(const QString &text, const QString &voice = {}, const Prosody &prosody = {});

/// Whether espeak-ng selects `voice` ("en+f3": a voice or language, then optionally `+`
/// and a variant) the way synthesize() does: 1 yes, 0 no, -1 when espeak-ng cannot be
/// initialized. Thread-safe; the answer is remembered per voice. Answered from espeak-ng's
/// voice files where they settle it, without starting the synthesizer (which reads the
/// phoneme data and the voice's dictionary: most of the time a script's check would take).
int voiceKnown(const QString &voice);

/// The languages espeak-ng has voices for ("en", "en-us", "de", ...), sorted; empty
/// without espeak-ng.
QStringList voiceLanguages();

/// Whether this process has started espeak-ng's synthesizer (synthesize() does; voiceKnown()
/// and voiceLanguages() only where the voice files cannot tell).
bool synthesizerStarted();

} // namespace mpml3d::speech
