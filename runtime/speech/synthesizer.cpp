#include "synthesizer.h"

#include "speech/words.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QHash>
#include <QMutex>
#include <QPair>
#include <QSet>
#include <QStringList>
#include <QThreadPool>
#include <QWaitCondition>

#include <espeak-ng/espeak_ng.h>
#include <espeak-ng/speak_lib.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <optional>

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
    // Never destroyed: a prefetch may still hold it on its worker when the process ends.
    static QMutex *m = new QMutex;
    return *m;
}

std::atomic<bool> engineStarted{false};

/// Initializes espeak-ng once; returns the sample rate, or a negative value.
int sampleRate()
{
    static const int rate = [] {
        engineStarted = true;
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

static Utterance synthesizeUncached(const QString &text, const QString &voice,
                                    const Prosody &prosody);

namespace {

// espeak-ng 1.51 carries some state from one utterance to the next (a few samples'
// difference), so the same text is synthesized once per process and reused: a run
// that speaks the same texts in the same order gets the same timeline, and so does
// every later playback of a text within the process. It stays beside the engine it
// stands for, which is one per process too (espeak-ng's state is global); nothing it
// holds goes stale, since no file of ours feeds it. Its memory is bounded: at 4096
// utterances or 64 MiB of audio it starts again empty.
constexpr qsizetype kMaxUtterances = 4096;
constexpr qint64 kMaxSampleBytes = 64ll << 20;

struct Cache
{
    QMutex mutex;
    QWaitCondition done; ///< a synthesis in flight finished
    QHash<QPair<QString, QString>, Utterance> utterances;
    QSet<QPair<QString, QString>> inFlight; ///< being synthesized (synthesize, prefetch)
    qint64 bytes = 0;
};

Cache &cache()
{
    // Never destroyed: a prefetch may still be running on its worker when the process ends.
    static Cache *c = new Cache;
    return *c;
}

QThreadPool &prefetchPool()
{
    // One worker: espeak-ng synthesizes one utterance at a time anyway.
    static QThreadPool *pool = [] {
        auto *p = new QThreadPool;
        p->setMaxThreadCount(1);
        return p;
    }();
    return *pool;
}

/// The cache's key: the text, and the voice with the prosody when it is not the default.
QPair<QString, QString> keyOf(const QString &text, const QString &voice, const Prosody &p)
{
    if (p.isDefault()) return {text, voice};
    return {text, voice + QStringLiteral("\x1f%1,%2,%3").arg(p.rate).arg(p.pitch).arg(p.volume)};
}

} // namespace

Utterance synthesize(const QString &text, const QString &voice)
{
    return synthesize(text, voice, Prosody{});
}

Utterance synthesize(const QString &text, const QString &voice, const Prosody &prosody)
{
    Cache &c = cache();
    const QPair<QString, QString> key = keyOf(text, voice, prosody);
    {
        QMutexLocker lock(&c.mutex);
        // Spoken, or being spoken by another thread (a prefetch): one timeline per text.
        while (c.inFlight.contains(key))
            c.done.wait(&c.mutex);
        if (auto it = c.utterances.constFind(key); it != c.utterances.constEnd()) return *it;
        c.inFlight.insert(key);
    }
    Utterance u = synthesizeUncached(text, voice, prosody);
    const qint64 bytes = qint64(u.samples.size() * sizeof(int16_t));
    QMutexLocker lock(&c.mutex);
    c.inFlight.remove(key);
    c.done.wakeAll();
    if (c.utterances.size() >= kMaxUtterances || c.bytes + bytes > kMaxSampleBytes) {
        c.utterances.clear();
        c.bytes = 0;
    }
    if (bytes <= kMaxSampleBytes) {
        c.utterances.insert(key, u);
        c.bytes += bytes;
    }
    return u;
}

bool synthesized(const QString &text, const QString &voice, const Prosody &prosody)
{
    Cache &c = cache();
    QMutexLocker lock(&c.mutex);
    return c.utterances.contains(keyOf(text, voice, prosody));
}

void prefetch(const QString &text, const QString &voice, const Prosody &prosody)
{
    Cache &c = cache();
    {
        QMutexLocker lock(&c.mutex);
        const QPair<QString, QString> key = keyOf(text, voice, prosody);
        if (c.utterances.contains(key) || c.inFlight.contains(key)) return;
    }
    prefetchPool().start([text, voice, prosody] { synthesize(text, voice, prosody); });
}

namespace {

/// espeak-ng's voice files, as espeak_ng_SetVoiceByName() looks a voice up in them. Only
/// espeak_ng_InitializePath() is needed to list them; espeak_Initialize() also reads the
/// phoneme data and sets up the synthesizer, and selecting a voice reads its dictionary,
/// which is most of what checking a script's voices would cost.
struct VoiceFiles
{
    QString home;                                ///< espeak-ng-data; empty if incomplete
    QList<QPair<QByteArray, QByteArray>> voices; ///< name, identifier: every voice file
};

/// The voice files, listed once. Called with engineMutex() held (espeak-ng's voice list is
/// global state).
const VoiceFiles &voiceFiles()
{
    static const VoiceFiles files = [] {
        VoiceFiles f;
        espeak_ng_InitializePath(nullptr);
        const char *home = nullptr;
        espeak_Info(&home);
        if (!home) return f;
        const QDir dir(QFile::decodeName(home));
        // What espeak_Initialize() fails without: then only it can say (it says -1).
        for (const char *data : {"phontab", "phonindex", "phondata", "intonations"})
            if (!QFileInfo(dir.filePath(QLatin1StringView(data))).isFile()) return f;
        f.home = dir.path();
        // An empty selector lists every voice file: variants and MBROLA voices too, which
        // espeak_ListVoices(nullptr) leaves out and a voice name may select.
        espeak_VOICE all{};
        for (const espeak_VOICE **v = espeak_ListVoices(&all); v && *v; ++v)
            f.voices.append({QByteArray((*v)->name), QByteArray((*v)->identifier)});
        return f;
    }();
    return files;
}

/// Whether espeak-ng can load the voice file at `path` as it would select it: the file
/// opens and its dictionary (the `dictionary` line, else the first language up to `-`, else
/// en) is there. nullopt where that does not settle it: an MBROLA voice, a missing
/// dictionary (the engine says what it makes of those).
std::optional<bool> voiceFileLoads(const QString &home, const QString &path)
{
    // A folder opens, and reads as an empty voice file, as espeak-ng's fopen() sees it.
    QByteArray text;
    if (!QFileInfo(path).isDir()) {
        QFile file(path);
        if (!file.open(QIODevice::ReadOnly)) return std::nullopt;
        text = file.readAll();
    }
    QByteArray dictionary, language;
    for (QByteArray line : text.split('\n')) {
        // Its reading of a line: `#` and `//` start comments, the keyword starts the line.
        if (line.isEmpty() || line.startsWith('#') || std::isspace(uchar(line[0]))) continue;
        if (const qsizetype comment = line.indexOf("//"); comment >= 0) line.truncate(comment);
        const QList<QByteArray> words = line.simplified().split(' ');
        if (words.size() < 2) continue;
        if (words[0] == "mbrola") return std::nullopt;
        if (words[0] == "dictionary") dictionary = words[1];
        if (words[0] == "language" && language.isEmpty() && words[1] != "variant")
            language = words[1].split('-').first();
    }
    if (dictionary.isEmpty()) dictionary = language.isEmpty() ? QByteArray("en") : language;
    if (QFileInfo(QDir(home).filePath(QString::fromUtf8(dictionary + "_dict"))).size() > 0)
        return true;
    return std::nullopt;
}

/// What espeak_ng_SetVoiceByName(`voice`) returns, worked out from the voice files without
/// starting the engine: true (EE_OK), false (not found), nullopt where only the engine can
/// tell. As espeak-ng 1.51 does (voices.c): the part before `+` (the variant: whether its
/// file exists does not matter), in ASCII lower case, names a voice file under voices/ or
/// lang/; failing that, the voices of that name, else of that identifier, else those whose
/// identifier ends in "/" and the name are candidates (espeak-ng takes one of them: when
/// they all load, it does not matter which).
std::optional<bool> selectsWithoutEngine(const QString &voice)
{
    const VoiceFiles &files = voiceFiles();
    const QByteArray utf8 = voice.toUtf8();
    const QByteArray base = utf8.left(utf8.indexOf('+') < 0 ? utf8.size() : utf8.indexOf('+'));
    // espeak-ng cuts names at 39 bytes, and lowers the case of ASCII letters only.
    const bool ascii = std::all_of(utf8.begin(), utf8.end(), [](char c) { return c > 0; });
    if (files.home.isEmpty() || base.isEmpty() || utf8.size() >= 39 || !ascii) return std::nullopt;
    const QByteArray name = base.toLower();
    const QDir home(files.home);
    QString path = home.filePath(QStringLiteral("voices/") + QString::fromUtf8(name));
    if (!(QFileInfo(path).isFile() && QFileInfo(path).size() > 0))
        path = home.filePath(QStringLiteral("lang/") + QString::fromUtf8(name));
    if (QFileInfo::exists(path)) return voiceFileLoads(files.home, path);
    QList<QByteArray> candidates;
    for (int pass = 0; pass < 3 && candidates.isEmpty(); ++pass) {
        for (const auto &[voiceName, identifier] : files.voices) {
            const bool match = pass == 0   ? voiceName.compare(name, Qt::CaseInsensitive) == 0
                               : pass == 1 ? identifier.compare(name, Qt::CaseInsensitive) == 0
                                           : identifier.toLower().endsWith('/' + name);
            if (match) candidates << identifier;
        }
    }
    if (candidates.isEmpty()) return false; // espeak-ng loads nothing and says not found
    for (const QByteArray &identifier : candidates) {
        // An identifier is the file's path under voices/, else under lang/.
        QString file = home.filePath(QStringLiteral("voices/") + QString::fromUtf8(identifier));
        if (QFileInfo(file).size() <= 0)
            file = home.filePath(QStringLiteral("lang/") + QString::fromUtf8(identifier));
        if (voiceFileLoads(files.home, file) != true) return std::nullopt;
    }
    return true;
}

} // namespace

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
        QMutexLocker lock(&engineMutex());
        if (const std::optional<bool> selects = selectsWithoutEngine(name))
            answer = *selects ? 1 : 0;
        // Selecting a voice only sets what the next synthesis uses, and every synthesis
        // selects its own first.
        else if (sampleRate() > 0)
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
    // The list needs only the data folder (voiceFiles()); without it espeak-ng cannot speak.
    if (voiceFiles().home.isEmpty() && sampleRate() <= 0) return languages;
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

bool synthesizerStarted()
{
    return engineStarted;
}

static Utterance synthesizeUncached(const QString &text, const QString &voice,
                                    const Prosody &prosody)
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
        // Rate, pitch and volume are the engine's settings, kept from one synthesis to the
        // next: set (and set back) only around an utterance that changes them, so that
        // speech at the defaults is synthesized exactly as it always was.
        static bool changed = false;
        if (!prosody.isDefault() || changed) {
            espeak_SetParameter(espeakRATE, prosody.rate ? std::clamp(prosody.rate, 80, 450) : 175,
                                0);
            espeak_SetParameter(espeakPITCH,
                                prosody.pitch >= 0 ? std::clamp(prosody.pitch, 0, 99) : 50, 0);
            espeak_SetParameter(espeakVOLUME,
                                prosody.volume >= 0 ? std::clamp(prosody.volume, 0, 200) : 100, 0);
            changed = !prosody.isDefault();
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
