// Speech you hear: the clock that blends the device's position into a monotonic clock
// (made-up positions), the output on a PulseAudio null sink that the test starts, and the
// fall-back to the wall clock without a device.
#include "audio/audioclock.h"
#include "audio/clockblender.h"
#include "audio/speechaudio.h"
#include "mpml/validator.h"
#include "player/playback.h"

#include <QAudioSink>
#include <QMediaDevices>
#include <QProcess>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace mpml3d;
using audio::AudioClock;
using audio::ClockBlender;
using audio::SpeechAudio;

namespace {

std::shared_ptr<const plot::Plot> dialogue()
{
    static const CheckResult r = checkText(
        QStringLiteral("<MPML3D><Head><Entities>"
                       "<Entity type=\"human\" name=\"yuki\"/><Entity type=\"human\" name=\"ken\">"
                       "<Property name=\"voice\">en+m3</Property></Entity>"
                       "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">"
                       "<Parallel><Action>yuki.speak(\"Let's talk about this tomorrow.\")"
                       "</Action><Sequential><Action>ken.wait(0.4)</Action>"
                       "<Action>ken.speak(\"Fine with me.\")</Action></Sequential></Parallel>"
                       "</Task></Body></MPML3D>"),
        QStringLiteral("dialogue.mpml3d"));
    return r.plot;
}

/// Feeds a blender readings every `dt` of wall time for `seconds`, the device at
/// `device(wall)`; checks that the clock never goes back and that its rate stays within
/// the slew. Returns the clock at the end.
template<class Device>
double feed(ClockBlender &b, double &wall, double seconds, double dt, Device device)
{
    double previous = b.now();
    const double slew = b.settings().maxSlew;
    for (double end = wall + seconds; wall < end - 1e-12;) {
        wall += dt;
        const double t = b.update(wall, device(wall));
        const double rate = (t - previous) / dt;
        if (!(rate >= 1 - slew - 1e-9 && rate <= 1 + slew + 1e-9)) {
            qWarning("rate %f at wall %f", rate, wall);
            return NAN;
        }
        previous = t;
    }
    return b.now();
}

} // namespace

class TestAudio : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void cleanupTestCase();

    void blenderFollowsAnEvenDevice();
    void blenderSmoothsAChunkyDevice();
    void blenderFreewheelsOnAStall();
    void blenderPullsTowardsADeviceThatFellBehind();
    void blenderStartsWithoutAJump();
    void clockStandsStillWhilePaused();
    void noDeviceFallsBackToTheWallClock();
    void nullSinkPlaysInTime();

private:
    QTemporaryDir m_pulseDir;
    QProcess m_pulse;
    QString m_pulseProblem; ///< why there is no null sink (empty: there is)
};

void TestAudio::initTestCase()
{
    // A PulseAudio daemon of the test's own with a null sink, before Qt Multimedia looks for
    // devices; none on this machine means the null sink test says so and skips.
    const QString exe = QStandardPaths::findExecutable(QStringLiteral("pulseaudio"));
    if (exe.isEmpty()) {
        m_pulseProblem = QStringLiteral("pulseaudio is not installed (apt-get install pulseaudio)");
        return;
    }
    const QString socket = m_pulseDir.filePath(QStringLiteral("native"));
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("HOME"), m_pulseDir.path());
    env.insert(QStringLiteral("XDG_RUNTIME_DIR"), m_pulseDir.path());
    env.insert(QStringLiteral("XDG_CONFIG_HOME"), m_pulseDir.path());
    m_pulse.setProcessEnvironment(env);
    m_pulse.setProcessChannelMode(QProcess::MergedChannels);
    m_pulse.start(
        exe, {QStringLiteral("-n"), QStringLiteral("--daemonize=no"),
              QStringLiteral("--exit-idle-time=-1"), QStringLiteral("--disallow-exit"),
              QStringLiteral("--use-pid-file=no"), QStringLiteral("--log-target=stderr"),
              QStringLiteral("-L"), QStringLiteral("module-null-sink sink_name=tst_audio"),
              QStringLiteral("-L"),
              QStringLiteral("module-native-protocol-unix auth-anonymous=1 socket=") + socket});
    if (!m_pulse.waitForStarted(30000)) {
        m_pulseProblem = QStringLiteral("pulseaudio did not start: ") + m_pulse.errorString();
        return;
    }
    QElapsedTimer waited;
    waited.start();
    QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(socket) || m_pulse.state() != QProcess::Running ||
                                 waited.elapsed() > 20000,
                             30000);
    if (!QFile::exists(socket)) {
        m_pulseProblem = QStringLiteral("pulseaudio did not open its socket: ") +
                         QString::fromLocal8Bit(m_pulse.readAll()).trimmed();
        return;
    }
    qputenv("PULSE_SERVER", ("unix:" + socket).toLocal8Bit());
}

void TestAudio::cleanupTestCase()
{
    if (m_pulse.state() == QProcess::Running) {
        m_pulse.terminate();
        if (!m_pulse.waitForFinished(10000)) m_pulse.kill();
    }
}

void TestAudio::blenderFollowsAnEvenDevice()
{
    ClockBlender b;
    double wall = 10;
    b.anchor(wall, 0.0);
    const double t = feed(b, wall, 5, 0.016, [](double w) { return w - 10; });
    QCOMPARE(t, wall - 10);
    QVERIFY(!b.freewheeling());
}

void TestAudio::blenderSmoothsAChunkyDevice()
{
    // The device reports in 40 ms periods, with a reading up to a period late.
    ClockBlender b;
    double wall = 0;
    b.anchor(wall, 0.0);
    int k = 0;
    const double t = feed(b, wall, 10, 0.016, [&k](double w) {
        ++k;
        const double late = (k % 7) * 0.005;
        return std::floor(std::max(0.0, w - late) / 0.04) * 0.04;
    });
    QVERIFY(std::isfinite(t));
    QVERIFY2(std::abs(t - wall) < 0.06, qPrintable(QString::number(t - wall)));
}

void TestAudio::blenderFreewheelsOnAStall()
{
    // The position stops for 1.6 s, then goes on as if the device had played on.
    ClockBlender b;
    double wall = 0;
    b.anchor(wall, 0.0);
    QVERIFY(std::isfinite(feed(b, wall, 2, 0.016, [](double w) { return w; })));
    const double before = b.now();
    QVERIFY(std::isfinite(feed(b, wall, 1.6, 0.016, [](double) { return 2.0; })));
    QVERIFY(b.freewheeling());
    // Freewheeling runs in real time: at most the slew's worth short of the wall time.
    QVERIFY2(b.now() - before > 1.6 * (1 - b.settings().maxSlew),
             qPrintable(QString::number(b.now() - before)));
    const double t = feed(b, wall, 1, 0.016, [](double w) { return w; });
    QVERIFY(!b.freewheeling());
    QVERIFY2(std::abs(t - wall) < 0.02, qPrintable(QString::number(t - wall)));
}

void TestAudio::blenderPullsTowardsADeviceThatFellBehind()
{
    // The device really stopped for 0.5 s: it plays on from where it was, behind the clock.
    ClockBlender b;
    double wall = 0;
    b.anchor(wall, 0.0);
    QVERIFY(std::isfinite(feed(b, wall, 1, 0.016, [](double w) { return w; })));
    QVERIFY(std::isfinite(feed(b, wall, 0.5, 0.016, [](double) { return 1.0; })));
    // The clock slows by at most the slew (feed checks it) until it meets the device.
    const double w0 = wall;
    QVERIFY(std::isfinite(feed(b, wall, 3, 0.016, [w0](double w) { return 1.0 + (w - w0); })));
    QVERIFY(b.error() < 0);
    QVERIFY(std::isfinite(feed(b, wall, 4, 0.016, [w0](double w) { return 1.0 + (w - w0); })));
    const double device = 1.0 + (wall - w0);
    QVERIFY2(std::abs(b.now() - device) < 1e-6, qPrintable(QString::number(b.now() - device)));
}

void TestAudio::blenderStartsWithoutAJump()
{
    // A device whose position is not 0 at the start, or that has none at first.
    ClockBlender b;
    double wall = 3;
    b.anchor(wall, 57.0);
    QVERIFY(std::isfinite(feed(b, wall, 1, 0.016, [](double w) { return 57.0 + (w - 3); })));
    QVERIFY(std::abs(b.now() - (wall - 3)) < 1e-9);
    ClockBlender c;
    wall = 0;
    c.anchor(wall, std::nullopt);
    QVERIFY(std::isfinite(feed(c, wall, 1, 0.016, [](double) { return std::optional<double>(); })));
    QVERIFY(c.freewheeling());
    QVERIFY(std::isfinite(feed(c, wall, 1, 0.016, [](double w) { return 100 + w; })));
    QVERIFY(std::abs(c.now() - wall) < 1e-9);
}

void TestAudio::clockStandsStillWhilePaused()
{
    double wall = 0, device = 0;
    AudioClock clock;
    clock.setWallSource([&] { return wall; });
    clock.setPositionSource([&]() -> std::optional<double> { return device; });
    std::vector<bool> handled;
    clock.setRunningHandler([&](bool r) { handled.push_back(r); });
    clock.setRunning(true);
    for (int i = 0; i < 60; ++i) {
        wall += 1.0 / 60;
        device += 1.0 / 60;
        clock.now();
    }
    const double paused = clock.now();
    QVERIFY(std::abs(paused - 1) < 1e-9);
    clock.setRunning(false);
    wall += 5;
    device = 0; // the device restarted
    QCOMPARE(clock.now(), paused);
    clock.setRunning(true);
    for (int i = 0; i < 30; ++i) {
        wall += 1.0 / 60;
        device += 1.0 / 60;
        QVERIFY(clock.now() >= paused);
    }
    QVERIFY(std::abs(clock.now() - 1.5) < 1e-9);
    QCOMPARE(handled, (std::vector<bool>{true, false, true}));
}

void TestAudio::noDeviceFallsBackToTheWallClock()
{
    player::Playback playback;
    SpeechAudio sound(&playback, QAudioDevice());
    QCOMPARE(sound.output(), SpeechAudio::Output::Silent);
    QVERIFY2(sound.status().contains(QStringLiteral("No audio output")),
             qPrintable(sound.status()));
    QVERIFY(playback.clock() != &sound.clock());
    QSignalSpy messages(&sound, &SpeechAudio::message);
    QSignalSpy finished(&playback, &player::Playback::finished);
    playback.load(dialogue(), nullptr, true);
    QTRY_COMPARE_WITH_TIMEOUT(finished.size(), 1, 30000);
    QVERIFY(playback.time() > 1.5);
    QCOMPARE(sound.samplesWritten(), qint64(0));
    // Said once, when the first presentation started; not again on a restart or a speed
    // change.
    QCOMPARE(messages.size(), 1);
    QCOMPARE(messages.first().first().toString(), sound.status());
    playback.load(dialogue(), nullptr, false);
    playback.setSpeed(0.5);
    QCOMPARE(messages.size(), 1);
}

void TestAudio::nullSinkPlaysInTime()
{
    if (!m_pulseProblem.isEmpty()) QSKIP(qPrintable(m_pulseProblem));
    const QAudioDevice device = QMediaDevices::defaultAudioOutput();
    if (device.isNull())
        QSKIP("pulseaudio runs, but Qt Multimedia sees no output device on it (is the Qt "
              "PulseAudio backend installed?)");
    player::Playback playback;
    SpeechAudio sound(&playback, device);
    QVERIFY2(sound.output() == SpeechAudio::Output::Audible, qPrintable(sound.status()));
    QCOMPARE(playback.clock(),
             static_cast<player::Clock *>(const_cast<AudioClock *>(&sound.clock())));
    // The clock read from the playback's steps: never back.
    double last = -1;
    bool monotonic = true;
    // Real time counts from the first step (the presentation waits for its speech to be
    // synthesized first).
    QElapsedTimer wall;
    connect(&playback, &player::Playback::stepped, this, [&] {
        const double t = playback.time();
        monotonic = monotonic && t >= last;
        last = t;
        if (t > 0 && !wall.isValid()) wall.start();
    });
    // Every utterance goes on the track when it starts, on time (none is late or cut).
    struct Starts : player::PlayerObserver
    {
        const SpeechAudio *sound;
        QList<qint64> late;
        void speechStarted(const player::SpeechEvent &) override
        {
            late << sound->track().clips().last().late;
        }
    } starts;
    starts.sound = &sound;
    playback.addObserver(&starts);
    QSignalSpy finished(&playback, &player::Playback::finished);
    playback.load(dialogue(), nullptr, true);
    QTRY_COMPARE_WITH_TIMEOUT(finished.size(), 1, 30000);
    const double seconds = double(wall.elapsed()) / 1000;
    QVERIFY(monotonic);
    // In about real time (the audio clock neither raced nor crawled).
    QVERIFY2(playback.time() > 0.8 * seconds - 0.1 && playback.time() < 1.2 * seconds + 0.1,
             qPrintable(QStringLiteral("%1 s played in %2 s").arg(playback.time()).arg(seconds)));
    // The speech went to the device, up to the player's time.
    QCOMPARE(starts.late, (QList<qint64>{0, 0}));
    QVERIFY(sound.cursor() >=
            sound.track().sampleAt(playback.time() - SpeechAudio::kMaxBehindSeconds - 0.1));
    // Every sample up to there was written, or dropped while the device took nothing.
    QVERIFY(sound.samplesWritten() > 0);
    QCOMPARE(sound.samplesWritten() + sound.samplesSkipped(),
             sound.cursor() + qint64(std::llround(SpeechAudio::kLeadSeconds * 22050)));
    playback.removeObserver(&starts);

    // Paused, the clock and the presentation stand still.
    playback.load(dialogue(), nullptr, true);
    QTRY_VERIFY_WITH_TIMEOUT(playback.time() > 0.3, 30000);
    playback.pause();
    const double at = playback.time(), clockAt = sound.clock().now();
    QElapsedTimer paused;
    paused.start();
    QTRY_VERIFY_WITH_TIMEOUT(paused.elapsed() > 300, 30000);
    QCOMPARE(playback.time(), at);
    QCOMPARE(sound.clock().now(), clockAt);
    // A step is silent: the stream starts again at the new time.
    playback.stepOnce();
    QCOMPARE(sound.cursor(), sound.track().sampleAt(playback.time()));
    // Another speed mutes, and says so; 1x is heard again.
    QSignalSpy messages(&sound, &SpeechAudio::message);
    playback.setSpeed(2);
    QCOMPARE(sound.output(), SpeechAudio::Output::Muted);
    QCOMPARE(messages.size(), 1);
    QVERIFY(messages.first().first().toString().contains(QStringLiteral("muted")));
    QVERIFY(playback.clock() != &sound.clock());
    playback.setSpeed(1);
    QCOMPARE(sound.output(), SpeechAudio::Output::Audible);
    QCOMPARE(playback.clock(),
             static_cast<player::Clock *>(const_cast<AudioClock *>(&sound.clock())));
    playback.play();
    QTRY_COMPARE_WITH_TIMEOUT(finished.size(), 2, 30000);
}

QTEST_GUILESS_MAIN(TestAudio)
#include "tst_audio.moc"
