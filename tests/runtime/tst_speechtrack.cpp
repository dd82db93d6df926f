// The speech track: every utterance where its speech act started, word events at the
// audio's sample positions, agents mixed, stopped speech cut, and the WAVE file of it.
#include "mpml/validator.h"
#include "player/player.h"
#include "player/speechtrack.h"
#include "speech/synthesizer.h"
#include "speech/wav.h"

#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace mpml3d;
using player::SpeechTrack;

namespace {

QString script(const QString &body)
{
    return QStringLiteral("<MPML3D><Head><Entities>"
                          "<Entity type=\"human\" name=\"yuki\"><Property name=\"voice\">en+f3"
                          "</Property></Entity>"
                          "<Entity type=\"human\" name=\"ken\"><Property name=\"voice\">en+m3"
                          "</Property></Entity>"
                          "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">") +
           body + QStringLiteral("</Task></Body></MPML3D>");
}

/// What a run said and when: the utterances as the events gave them, and the words.
struct Recorder : player::PlayerObserver
{
    struct Spoken
    {
        double time;
        int action;
        speech::Utterance utterance;
    };
    std::vector<Spoken> spoken;
    std::vector<player::WordEvent> words;
    void speechStarted(const player::SpeechEvent &e) override
    {
        spoken.push_back({e.time, e.action.id, *e.utterance});
    }
    void speechWord(const player::WordEvent &e) override { words.push_back(e); }
};

/// Runs `body` to its end with a track and a recorder; the end time.
double run(const QString &body, SpeechTrack &track, Recorder &recorder)
{
    const CheckResult r = checkText(script(body), QStringLiteral("speech.mpml3d"));
    if (hasErrors(r.diagnostics)) {
        qWarning() << r.diagnostics.first().message;
        return -1;
    }
    player::Player p(r.plot, {});
    p.addObserver(&track);
    p.addObserver(&recorder);
    p.start();
    while (!p.finished() && p.time() < 60)
        p.step();
    return p.time();
}

double rms(const std::vector<int16_t> &s, qint64 from, qint64 to)
{
    double e = 0;
    from = std::max<qint64>(from, 0);
    to = std::min<qint64>(to, qint64(s.size()));
    for (qint64 i = from; i < to; ++i)
        e += double(s[size_t(i)]) * s[size_t(i)];
    return to > from ? std::sqrt(e / double(to - from)) : 0;
}

} // namespace

class TestSpeechTrack : public QObject
{
    Q_OBJECT

private slots:
    void wordsAtTheAudiosSamples_data();
    void wordsAtTheAudiosSamples();
    void stoppedSpeechIsCut();
    void failedSynthesisIsSilence();
    void lateStartIsPlayedLateNotCut();
    void wavRoundTrip();
    void prosodyFromPropertiesAndArguments();
};

void TestSpeechTrack::wordsAtTheAudiosSamples_data()
{
    QTest::addColumn<QString>("body");
    QTest::newRow("one utterance")
        << QStringLiteral("<Action>yuki.speak(\"Now what do you think, ken?\")</Action>");
    QTest::newRow("sequence with a pause")
        << QStringLiteral("<Action>yuki.speak(\"First.\")</Action><Action>yuki.wait(0.7)</Action>"
                          "<Action>ken.speak(\"Second, after a pause.\")</Action>");
    QTest::newRow("two agents at once")
        << QStringLiteral("<Parallel><Action>yuki.speak(\"Let's talk about this tomorrow.\")"
                          "</Action><Sequential><Action>ken.wait(0.31)</Action>"
                          "<Action>ken.speak(\"I would rather not.\")</Action></Sequential>"
                          "</Parallel>");
    QTest::newRow("word-linked start")
        << QStringLiteral("<Parallel><Action name=\"q\">yuki.speak(\"One two three four.\")"
                          "</Action><Action startOn=\"q[3].begin\">ken.speak(\"Yes.\")</Action>"
                          "</Parallel>");
}

void TestSpeechTrack::wordsAtTheAudiosSamples()
{
    QFETCH(QString, body);
    SpeechTrack track;
    Recorder rec;
    const double end = run(body, track, rec);
    QVERIFY(end > 0);
    QVERIFY(!rec.spoken.empty());
    const QList<SpeechTrack::Clip> clips = track.clips();
    QCOMPARE(qsizetype(clips.size()), qsizetype(rec.spoken.size()));
    const std::vector<int16_t> mixed = track.render(track.sampleAt(end));
    // The track is the sum of the utterances, each at the sample of its start.
    std::vector<int32_t> expected(mixed.size(), 0);
    for (size_t k = 0; k < rec.spoken.size(); ++k) {
        const auto &s = rec.spoken[k];
        QVERIFY2(s.utterance.ok(), qPrintable(s.utterance.error));
        QCOMPARE(clips[qsizetype(k)].start, qint64(std::llround(s.time * 22050)));
        QCOMPARE(clips[qsizetype(k)].late, qint64(0));
        for (size_t i = 0; i < s.utterance.samples.size(); ++i) {
            const size_t at = size_t(clips[qsizetype(k)].start) + i;
            if (at < expected.size()) expected[at] += s.utterance.samples[i];
        }
    }
    for (size_t i = 0; i < mixed.size(); ++i)
        if (mixed[i] != std::clamp<int32_t>(expected[i], -32768, 32767))
            QFAIL(qPrintable(
                QStringLiteral("sample %1: %2, not %3").arg(i).arg(mixed[i]).arg(expected[i])));
    // Every word event is at the sample where the synthesizer says the word starts, and
    // the track sounds during the word.
    QVERIFY(!rec.words.empty());
    for (const player::WordEvent &w : rec.words) {
        const auto it = std::find_if(rec.spoken.rbegin(), rec.spoken.rend(), [&](const auto &s) {
            return s.action == w.action && s.time <= w.time;
        });
        QVERIFY(it != rec.spoken.rend());
        const speech::WordTiming &timing = it->utterance.words[w.index];
        const qint64 eventSample = track.sampleAt(w.time);
        const qint64 audioSample =
            track.sampleAt(it->time) + qint64(std::llround(timing.begin * 22050));
        QVERIFY2(std::abs(eventSample - audioSample) <= 1,
                 qPrintable(QStringLiteral("%1 at %2, audio at %3")
                                .arg(w.word)
                                .arg(eventSample)
                                .arg(audioSample)));
        const qint64 wordEnd = track.sampleAt(it->time) + qint64(std::llround(timing.end * 22050));
        QVERIFY2(rms(mixed, eventSample, wordEnd) > 300,
                 qPrintable(QStringLiteral("'%1' is silent").arg(w.word)));
    }
    // Silence after the last utterance ends.
    QCOMPARE(rms(mixed, track.end(), qint64(mixed.size())), 0.0);
}

void TestSpeechTrack::stoppedSpeechIsCut()
{
    SpeechTrack track;
    Recorder rec;
    const double end =
        run(QStringLiteral("<Parallel><Action name=\"q\" stopOn=\"w.end\">yuki.speak(\"This is "
                           "a long sentence that is cut off in the middle of it.\")</Action>"
                           "<Action name=\"w\">ken.wait(0.8)</Action></Parallel>"),
            track, rec);
    QVERIFY(end > 0);
    QCOMPARE(int(rec.spoken.size()), 1);
    const auto clips = track.clips();
    QCOMPARE(clips.size(), 1);
    QCOMPARE(clips[0].stop, qint64(0.8 * 22050));
    QVERIFY(rec.spoken[0].utterance.duration > 2);
    const std::vector<int16_t> mixed = track.render(qint64(3 * 22050));
    QVERIFY(rms(mixed, qint64(0.3 * 22050), qint64(0.75 * 22050)) > 300);
    QCOMPARE(rms(mixed, clips[0].stop, qint64(mixed.size())), 0.0);
    // It fades out rather than clicks: the last sample before the cut is near zero.
    QVERIFY(std::abs(mixed[size_t(clips[0].stop - 1)]) <= 32768 / 100);
}

void TestSpeechTrack::failedSynthesisIsSilence()
{
    SpeechTrack track;
    player::SpeechEvent e;
    speech::Utterance u;
    u.error = QStringLiteral("no voice");
    e.utterance = &u;
    track.speechStarted(e);
    QCOMPARE(track.clips().size(), 0);
    QCOMPARE(track.end(), qint64(0));
    const auto s = track.render(100);
    QCOMPARE(rms(s, 0, 100), 0.0);
}

void TestSpeechTrack::lateStartIsPlayedLateNotCut()
{
    SpeechTrack track;
    speech::Utterance u = speech::synthesize(QStringLiteral("Hello."), QStringLiteral("en"));
    QVERIFY(u.ok());
    player::SpeechEvent e;
    e.time = 1.0;
    e.action.id = 3;
    e.utterance = &u;
    track.setEarliestStart(22050 + 500);
    track.speechStarted(e);
    const auto clips = track.clips();
    QCOMPARE(clips.size(), 1);
    QCOMPARE(clips[0].start, qint64(22050 + 500));
    QCOMPARE(clips[0].late, qint64(500));
    std::vector<int16_t> out(u.samples.size());
    track.mix(clips[0].start, qsizetype(out.size()), out.data());
    QCOMPARE(out, u.samples); // whole, from its first sample
}

void TestSpeechTrack::wavRoundTrip()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("t.wav"));
    std::vector<int16_t> s{0, 1, -1, 32767, -32768, 1234};
    QString error;
    QVERIFY2(speech::writeWav(path, s, 22050, &error), qPrintable(error));
    const speech::WavFile w = speech::readWav(path);
    QVERIFY2(w.ok, qPrintable(w.error));
    QCOMPARE(w.sampleRate, 22050);
    QCOMPARE(w.samples, s);
    QCOMPARE(QFileInfo(path).size(), qint64(44 + 2 * s.size()));
    // A folder that does not exist: false and why, nothing written.
    QVERIFY(!speech::writeWav(dir.filePath(QStringLiteral("no/such/t.wav")), s, 22050, &error));
    QVERIFY2(error.contains(QStringLiteral("no/such")), qPrintable(error));
    QVERIFY(!speech::readWav(dir.filePath(QStringLiteral("missing.wav"))).ok);
}

void TestSpeechTrack::prosodyFromPropertiesAndArguments()
{
    // The same text at several rates and volumes, set by the entity's properties or by the
    // speak's arguments (which win).
    const auto say = [](const QString &properties, const QString &arguments) {
        const QString doc =
            QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"ann\">%1"
                           "</Entity></Entities></Head><Body startImmediately=\"t\">"
                           "<Task name=\"t\"><Action>ann.speak(\"Prosody is how it is said.\"%2)"
                           "</Action></Task></Body></MPML3D>")
                .arg(properties, arguments);
        const CheckResult r = checkText(doc, QStringLiteral("prosody.mpml3d"));
        Recorder rec;
        if (hasErrors(r.diagnostics)) {
            qWarning() << r.diagnostics.first().message;
            return rec;
        }
        player::Player p(r.plot, {});
        p.addObserver(&rec);
        p.start();
        while (!p.finished() && p.time() < 30)
            p.step();
        return rec;
    };
    const auto property = [](const char *name, int v) {
        return QStringLiteral("<Property name=\"%1\">%2</Property>")
            .arg(QLatin1StringView(name))
            .arg(v);
    };
    const Recorder normal = say({}, {});
    QCOMPARE(int(normal.spoken.size()), 1);
    const speech::Utterance &n = normal.spoken[0].utterance;
    // Slower and faster: the audio and the word times stretch and shrink with the rate.
    double previous = INFINITY;
    for (const Recorder &r :
         {say(property("rate", 100), {}), normal, say(property("rate", 300), {}),
          say(property("rate", 100), QStringLiteral(", rate=400"))}) {
        QCOMPARE(int(r.spoken.size()), 1);
        const speech::Utterance &u = r.spoken[0].utterance;
        QVERIFY2(u.duration < previous, qPrintable(QString::number(u.duration)));
        QCOMPARE(u.words.size(), n.words.size());
        QCOMPARE(r.words.back().time, r.spoken[0].time + u.words.back().begin);
        previous = u.duration;
    }
    // Half the volume: about half the amplitude, the same timing.
    for (const Recorder &r : {say(property("volume", 50), {}),
                              say(property("volume", 150), QStringLiteral(", volume=50"))}) {
        const speech::Utterance &u = r.spoken[0].utterance;
        // (espeak-ng 1.51 lets one utterance move the next by a sample or so.)
        QVERIFY2(std::abs(u.duration - n.duration) < 0.005,
                 qPrintable(QString::number(u.duration)));
        const double ratio = rms(u.samples, 0, qint64(u.samples.size())) /
                             rms(n.samples, 0, qint64(n.samples.size()));
        QVERIFY2(ratio > 0.35 && ratio < 0.65, qPrintable(QString::number(ratio)));
    }
    // Another pitch: other samples.
    const Recorder high = say(property("pitch", 90), {});
    QVERIFY(high.spoken[0].utterance.samples != n.samples);
    // Back at the defaults, the utterance is the default one again.
    QCOMPARE(say({}, {}).spoken[0].utterance.samples, n.samples);
}

QTEST_GUILESS_MAIN(TestSpeechTrack)
#include "tst_speechtrack.moc"
