// Speech timing from espeak-ng: the subaction timeline of speak actions.
#include "mpml/registry.h"
#include "speech/synthesizer.h"
#include "speech/words.h"
#include "waits.h"

#include <QProcess>
#include <QtTest>

#include <espeak-ng/speak_lib.h>

#include <cstdio>

// voiceCheckAgreesWithTheSynthesizer asks espeak-ng about some 1,850 voice names, unknown
// ones and variants among them; espeak-ng 1.51 keeps (and never frees) memory on some of
// those look-ups. That is the library's, not ours: the leak checker of the asan preset
// leaves out what libespeak-ng allocated itself, in this suite only.
extern "C" const char *__lsan_default_suppressions()
{
    return "leak:libespeak-ng.so\n";
}

using namespace mpml3d;

class TestSpeech : public QObject
{
    Q_OBJECT

private slots:
    void wordsFollowTheSynthesizer();
    void sameTextSameTimeline();
    void voicesDiffer();
    void unknownVoiceIsReported();
    void voiceCheckLeavesTheSynthesizerAlone();
    void voiceCheckAgreesWithTheSynthesizer();
    void punctuationAndNumbers();
    void emptyText();
};

void TestSpeech::wordsFollowTheSynthesizer()
{
    const QString text = QStringLiteral("Now what do you think, ken?");
    const speech::Utterance u = speech::synthesize(text, QStringLiteral("en+f3"));
    QVERIFY2(u.ok(), qPrintable(u.error));
    QCOMPARE(u.sampleRate, 22050);
    QVERIFY(u.duration > 0.8 && u.duration < 5.0);
    QCOMPARE(qsizetype(u.samples.size()), qsizetype(std::llround(u.duration * u.sampleRate)));
    QCOMPARE(u.words.size(), 6);
    QCOMPARE(text.mid(u.words[3].textBegin, u.words[3].textEnd - u.words[3].textBegin),
             QStringLiteral("you"));
    for (qsizetype i = 0; i < u.words.size(); ++i) {
        const speech::WordTiming &w = u.words[i];
        QVERIFY2(w.end > w.begin, qPrintable(QString::number(i)));
        QVERIFY(w.end <= u.duration + 1e-9);
        if (i > 0) QVERIFY2(w.begin > u.words[i - 1].begin, qPrintable(QString::number(i)));
    }
    // The audio is not silent while a word is spoken.
    const speech::WordTiming &you = u.words[3];
    double energy = 0;
    const size_t from = size_t(you.begin * u.sampleRate), to = size_t(you.end * u.sampleRate);
    for (size_t s = from; s < to; ++s)
        energy += std::abs(double(u.samples[s]));
    QVERIFY(energy / double(to - from) > 100);
    QVERIFY(!u.phonemes.isEmpty());
}

/// Prints the timeline of each text of MPML3D_SPEECH_DUMP (separated by '|'), spoken in that
/// order by one voice, a line each (run in a child process).
static void dumpTimeline()
{
    for (const QString &t : qEnvironmentVariable("MPML3D_SPEECH_DUMP").split(u'|')) {
        const speech::Utterance u = speech::synthesize(t, QStringLiteral("en+m3"));
        QString line = QStringLiteral("%1 %2").arg(u.samples.size()).arg(u.duration, 0, 'f', 6);
        for (const speech::WordTiming &w : u.words)
            line += QStringLiteral(" %1-%2").arg(w.begin, 0, 'f', 6).arg(w.end, 0, 'f', 6);
        std::printf("%s\n", qPrintable(line));
    }
}

/// The timelines a fresh process prints for `texts` spoken in order, a line each.
static QList<QByteArray> timelines(const QStringList &texts)
{
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("MPML3D_SPEECH_DUMP"), texts.join(u'|'));
    p.setProcessEnvironment(env);
    p.start(QCoreApplication::applicationFilePath(), {});
    if (!p.waitForFinished(mpml3d::test::kProcessTimeoutMs) || p.exitCode() != 0) return {};
    QList<QByteArray> lines = p.readAllStandardOutput().split('\n');
    if (!lines.isEmpty() && lines.back().isEmpty()) lines.removeLast();
    return lines;
}

void TestSpeech::sameTextSameTimeline()
{
    const QString question = QStringLiteral("Now what do you think, ken?");
    const QString answer = QStringLiteral("Let's talk about this tomorrow.");
    const QString other = QStringLiteral("Hello, my name is Yuki.");
    // Two fresh processes speaking the same texts in the same order get the same
    // timeline and the same audio length, sample for sample.
    const QList<QByteArray> a = timelines({question, answer}), b = timelines({question, answer});
    QCOMPARE(a.size(), qsizetype(2));
    QCOMPARE(a, b);
    // A text spoken again later in a process, after others, keeps the timeline it had the
    // first time, as an independent process that spoke only what came before it the first
    // time gets it. (espeak-ng carries state from one utterance to the next: synthesized
    // afresh after other texts, the same text comes out a few samples longer or shorter.)
    const QList<QByteArray> again = timelines({question, answer, other, question, answer});
    QCOMPARE(again.size(), qsizetype(5));
    QCOMPARE(again[0], a[0]);
    QCOMPARE(again[1], a[1]);
    QCOMPARE(again[3], a[0]);
    QCOMPARE(again[4], a[1]);
}

void TestSpeech::voicesDiffer()
{
    const QString text = QStringLiteral("Hello, my name is Yuki.");
    const speech::Utterance slow = speech::synthesize(text, QStringLiteral("en+f3"));
    const speech::Utterance other = speech::synthesize(text, QStringLiteral("en-us+m1"));
    QVERIFY(slow.ok() && other.ok());
    QVERIFY(slow.samples != other.samples);
}

void TestSpeech::unknownVoiceIsReported()
{
    const speech::Utterance u =
        speech::synthesize(QStringLiteral("one two three"), QStringLiteral("nosuchvoice"));
    QVERIFY(!u.ok());
    QVERIFY(u.error.contains(QStringLiteral("nosuchvoice")));
    QCOMPARE(u.words.size(), 3); // estimated, so that a plot still runs
    QVERIFY(u.words[2].begin > u.words[1].begin);
}

/// Prints, for each voice of MPML3D_VOICE_CHECK (separated by '|'), voiceKnown()'s answer,
/// then whether the languages are listed and whether the synthesizer has started (run in a
/// child process, so that nothing before has started it).
static void checkVoices()
{
    for (const QString &v : qEnvironmentVariable("MPML3D_VOICE_CHECK").split(u'|'))
        std::printf("%d ", speech::voiceKnown(v));
    const QStringList languages = speech::voiceLanguages();
    std::printf("languages:%d started:%d\n", int(languages.contains(QStringLiteral("en"))),
                int(speech::synthesizerStarted()));
}

void TestSpeech::voiceCheckLeavesTheSynthesizerAlone()
{
    if (speech::voiceKnown(QStringLiteral("en")) != 1) QSKIP("espeak-ng is not installed");
    // Checking a script's voices (and suggesting languages for an unknown one) reads
    // espeak-ng's voice files; it does not start the synthesizer, which a check never uses.
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("MPML3D_VOICE_CHECK"),
               QStringLiteral("en+f3|en+m3|en|de|en-us+m1|EN-US|gmw/en|f3|enn+f3|nosuchvoice"));
    p.setProcessEnvironment(env);
    p.start(QCoreApplication::applicationFilePath(), {});
    QVERIFY(p.waitForFinished(mpml3d::test::kProcessTimeoutMs));
    QCOMPARE(p.exitCode(), 0);
    QCOMPARE(p.readAllStandardOutput(), QByteArray("1 1 1 1 1 1 1 1 0 0 languages:1 started:0\n"));
}

void TestSpeech::voiceCheckAgreesWithTheSynthesizer()
{
    if (speech::voiceKnown(QStringLiteral("en")) != 1) QSKIP("espeak-ng is not installed");
    // Every way of naming an installed voice (its name, its file's path, the file's name; in
    // another case; with a variant, a missing variant or none), and names that select
    // nothing or a folder: voiceKnown() answers as selecting the voice for synthesis does.
    // (MBROLA voices are left out: the answer for them is the synthesizer's own, and each
    // look-up starts mbrola.)
    QStringList names = {QString(),
                         QStringLiteral("+f3"),
                         QStringLiteral("gmw"),
                         QStringLiteral("mb"),
                         QStringLiteral("!v"),
                         QStringLiteral("en+"),
                         QStringLiteral("zz"),
                         QStringLiteral("enn+f3"),
                         QStringLiteral("../lang/gmw/en")};
    espeak_VOICE everyVoice{};
    std::vector<std::pair<QString, QString>> voices; // copied: the next listing frees them
    for (const espeak_VOICE **v = espeak_ListVoices(&everyVoice); v && *v; ++v)
        voices.emplace_back(QString::fromUtf8((*v)->name), QString::fromUtf8((*v)->identifier));
    QVERIFY(voices.size() > 100);
    for (const auto &[name, identifier] : voices) {
        if (identifier.startsWith(QStringLiteral("mb/"))) continue;
        const QString file = identifier.section(u'/', -1);
        names << name << name.toUpper() << identifier << identifier.toUpper() << file
              << file.toUpper() << file + QStringLiteral("+f3") << file + QStringLiteral("+nosuch");
    }
    QHash<QString, int> answers;
    for (const QString &n : names)
        answers.insert(n, speech::voiceKnown(n));
    // The synthesizer's answer, from the engine synthesize() uses (started by it).
    QVERIFY(speech::synthesize(QStringLiteral("a")).ok());
    int known = 0;
    for (const QString &n : names) {
        const QString voice = n.isEmpty() ? QStringLiteral("en") : n;
        const int engine = espeak_SetVoiceByName(voice.toUtf8().constData()) == EE_OK ? 1 : 0;
        QVERIFY2(answers.value(n) == engine,
                 qPrintable(QStringLiteral("'%1': %2, the synthesizer %3")
                                .arg(n)
                                .arg(answers.value(n))
                                .arg(engine)));
        known += engine;
    }
    QVERIFY(known > 500 && known < names.size()); // both answers are among them
}

void TestSpeech::punctuationAndNumbers()
{
    const QString text = QStringLiteral("It is about 1600 years old - really!");
    const speech::Utterance u = speech::synthesize(text, QStringLiteral("en"));
    QVERIFY(u.ok());
    QCOMPARE(u.words.size(), speech::utteranceWordCount(text)); // "-" is not a word
    QCOMPARE(u.words.size(), 7);
    for (qsizetype i = 1; i < u.words.size(); ++i)
        QVERIFY(u.words[i].begin >= u.words[i - 1].end - 1e-9);
}

void TestSpeech::emptyText()
{
    const speech::Utterance u = speech::synthesize(QString(), QStringLiteral("en"));
    QVERIFY(u.ok());
    QCOMPARE(u.words.size(), 0);
}

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    if (qEnvironmentVariableIsSet("MPML3D_SPEECH_DUMP")) {
        dumpTimeline();
        return 0;
    }
    if (qEnvironmentVariableIsSet("MPML3D_VOICE_CHECK")) {
        checkVoices();
        return 0;
    }
    TestSpeech test;
    return QTest::qExec(&test, argc, argv);
}
#include "tst_speech.moc"
