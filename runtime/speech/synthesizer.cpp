#include "synthesizer.h"

#include "speech/words.h"

#include <QHash>
#include <QMutex>
#include <QPair>
#include <QStringList>

#include <espeak-ng/speak_lib.h>

#include <algorithm>

namespace mpml3d::speech {

namespace {

struct Event
{
    espeak_EVENT_TYPE type;
    int textPosition; ///< 1-based code point index
    double time;      ///< seconds
    QString phoneme;
};

struct Collector
{
    std::vector<int16_t> samples;
    std::vector<Event> events;
};

int onSynth(short *wav, int count, espeak_EVENT *events)
{
    auto *collector = static_cast<Collector *>(events ? events->user_data : nullptr);
    if (!collector) return 0;
    if (wav && count > 0) collector->samples.insert(collector->samples.end(), wav, wav + count);
    for (espeak_EVENT *e = events; e->type != espeakEVENT_LIST_TERMINATED; ++e) {
        if (e->type == espeakEVENT_WORD || e->type == espeakEVENT_END ||
            e->type == espeakEVENT_SENTENCE || e->type == espeakEVENT_PHONEME) {
            Event ev{e->type, e->text_position, e->audio_position / 1000.0, {}};
            if (e->type == espeakEVENT_PHONEME)
                ev.phoneme = QString::fromUtf8(e->id.string, int(qstrnlen(e->id.string, 8)));
            collector->events.push_back(ev);
        }
    }
    return 0;
}

QMutex &engineMutex()
{
    static QMutex m;
    return m;
}

/// Initializes espeak-ng once; returns the sample rate, or a negative value.
int sampleRate()
{
    static const int rate = [] {
        const int r =
            espeak_Initialize(AUDIO_OUTPUT_SYNCHRONOUS, 0, nullptr,
                              espeakINITIALIZE_PHONEME_EVENTS | espeakINITIALIZE_PHONEME_IPA |
                                  espeakINITIALIZE_DONT_EXIT);
        if (r > 0) espeak_SetSynthCallback(onSynth);
        return r;
    }();
    return rate;
}

void estimate(Utterance &u)
{
    const auto words = speech::utteranceWords(u.text);
    double t = 0;
    for (const auto &[b, e] : words) {
        u.words.append({b, e, t, t + 0.3});
        t += 0.3;
    }
    u.duration = t;
}

} // namespace

static Utterance synthesizeUncached(const QString &text, const QString &voice);

Utterance synthesize(const QString &text, const QString &voice)
{
    // espeak-ng 1.51 carries some state from one utterance to the next (a few samples'
    // difference), so the same text is synthesized once per process and reused: a run
    // that speaks the same texts in the same order gets the same timeline, and so does
    // every later playback of a text within the process.
    static QMutex cacheMutex;
    static QHash<QPair<QString, QString>, Utterance> cache;
    const QPair<QString, QString> key{text, voice};
    {
        QMutexLocker lock(&cacheMutex);
        if (auto it = cache.constFind(key); it != cache.constEnd()) return *it;
    }
    Utterance u = synthesizeUncached(text, voice);
    QMutexLocker lock(&cacheMutex);
    if (cache.size() >= 4096) cache.clear();
    cache.insert(key, u);
    return u;
}

int voiceKnown(const QString &voice)
{
    static QMutex knownMutex;
    static QHash<QString, int> known;
    const QString name = voice.isEmpty() ? QStringLiteral("en") : voice;
    {
        QMutexLocker lock(&knownMutex);
        if (auto it = known.constFind(name); it != known.constEnd()) return *it;
    }
    int answer = -1;
    {
        // Selecting a voice only sets what the next synthesis uses, and every synthesis
        // selects its own first.
        QMutexLocker lock(&engineMutex());
        if (sampleRate() > 0)
            answer = espeak_SetVoiceByName(name.toUtf8().constData()) == EE_OK ? 1 : 0;
    }
    QMutexLocker lock(&knownMutex);
    if (known.size() >= 256) known.clear();
    known.insert(name, answer);
    return answer;
}

QStringList voiceLanguages()
{
    QStringList languages;
    QMutexLocker lock(&engineMutex());
    if (sampleRate() <= 0) return languages;
    const espeak_VOICE **voices = espeak_ListVoices(nullptr);
    for (int i = 0; voices && voices[i]; ++i) {
        // Pairs of a priority byte and a language name, ended by a zero byte.
        for (const char *p = voices[i]->languages; p && *p;) {
            ++p;
            const QString language = QString::fromUtf8(p);
            if (!language.isEmpty() && !languages.contains(language)) languages << language;
            p += qstrlen(p) + 1;
        }
    }
    languages.sort();
    return languages;
}

static Utterance synthesizeUncached(const QString &text, const QString &voice)
{
    Utterance u;
    u.text = text;
    u.voice = voice.isEmpty() ? QStringLiteral("en") : voice;
    Collector collector;
    {
        QMutexLocker lock(&engineMutex());
        const int rate = sampleRate();
        if (rate <= 0) {
            u.error = QStringLiteral("espeak-ng could not be initialized (is espeak-ng-data "
                                     "installed?); word times are estimated");
            estimate(u);
            return u;
        }
        u.sampleRate = rate;
        const QByteArray voiceName = u.voice.toUtf8();
        if (espeak_SetVoiceByName(voiceName.constData()) != EE_OK) {
            u.error = QStringLiteral("espeak-ng has no voice '%1' (try en, en+f3, en-us+m1); "
                                     "word times are estimated")
                          .arg(u.voice);
            estimate(u);
            return u;
        }
        const QByteArray utf8 = text.toUtf8();
        const espeak_ERROR err =
            espeak_Synth(utf8.constData(), size_t(utf8.size() + 1), 0, POS_CHARACTER, 0,
                         espeakCHARS_UTF8, nullptr, &collector);
        if (err != EE_OK) {
            u.error = QStringLiteral("espeak-ng failed to synthesize the text; word times are "
                                     "estimated");
            estimate(u);
            return u;
        }
        espeak_Synchronize();
    }
    u.samples = std::move(collector.samples);
    u.duration = double(u.samples.size()) / u.sampleRate;

    // Code point index (espeak's 1-based text_position) -> UTF-16 index.
    std::vector<qsizetype> utf16OfCodePoint;
    utf16OfCodePoint.reserve(size_t(text.size() + 1));
    for (qsizetype i = 0; i < text.size(); ++i) {
        utf16OfCodePoint.push_back(i);
        if (text[i].isHighSurrogate() && i + 1 < text.size() && text[i + 1].isLowSurrogate()) ++i;
    }
    utf16OfCodePoint.push_back(text.size());
    auto toUtf16 = [&](int position) {
        const size_t cp = size_t(std::max(0, position - 1));
        return utf16OfCodePoint[std::min(cp, utf16OfCodePoint.size() - 1)];
    };

    // Word starts from espeak's WORD events; a word ends where the next begins or where
    // its sentence or clause ends, whichever comes first.
    std::vector<const Event *> wordEvents, boundaries;
    for (const Event &e : collector.events) {
        if (e.type == espeakEVENT_WORD)
            wordEvents.push_back(&e);
        else if (e.type == espeakEVENT_END)
            boundaries.push_back(&e);
    }
    const auto words = speech::utteranceWords(text);
    double previousEnd = 0;
    size_t next = 0;
    for (const auto &[b, e] : words) {
        WordTiming w{b, e, previousEnd, previousEnd};
        // The first WORD event that starts inside this word.
        while (next < wordEvents.size() && toUtf16(wordEvents[next]->textPosition) < b)
            ++next;
        if (next < wordEvents.size() && toUtf16(wordEvents[next]->textPosition) < e)
            w.begin = std::max(previousEnd, wordEvents[next]->time);
        u.words.append(w);
        previousEnd = w.begin;
    }
    for (qsizetype i = 0; i < u.words.size(); ++i) {
        WordTiming &w = u.words[i];
        double end = i + 1 < u.words.size() ? u.words[i + 1].begin : u.duration;
        for (const Event *boundary : boundaries)
            if (boundary->time > w.begin) {
                end = std::min(end, boundary->time);
                break;
            }
        w.end = std::max(w.begin, end);
    }
    // Phonemes: each lasts until the next event of any kind.
    for (size_t i = 0; i < collector.events.size(); ++i) {
        const Event &e = collector.events[i];
        if (e.type != espeakEVENT_PHONEME || e.phoneme.isEmpty()) continue;
        const double end =
            i + 1 < collector.events.size() ? collector.events[i + 1].time : u.duration;
        u.phonemes.append({e.phoneme, e.time, std::max(e.time, end)});
    }
    return u;
}

} // namespace mpml3d::speech
