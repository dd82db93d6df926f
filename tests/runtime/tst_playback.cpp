// Playback paced by a clock: the virtual clock gives exactly the steps its time is worth at
// the player's step and the playback's speed; pause, single steps and speed changes; the
// wall clock by default.
#include "mpml/validator.h"
#include "player/playback.h"
#include "player/trace.h"
#include "speech/synthesizer.h"
#include "waits.h"

#include <QSignalSpy>
#include <QtTest>

#include <cmath>

using namespace mpml3d;
using player::Playback;
using player::Player;
using player::VirtualClock;

namespace {

/// A presentation that runs for 100 s: nothing ends it within the tests' times.
std::shared_ptr<const Document> longScript()
{
    static const CheckResult r =
        checkText(QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
                                 "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">"
                                 "<Action>yuki.wait(100)</Action></Task></Body></MPML3D>"),
                  QStringLiteral("long.mpml3d"));
    return r.document;
}

/// A paused playback of the long script on `clock`, its player stepping `step` seconds.
void load(Playback &playback, VirtualClock &clock, double step, bool running = true)
{
    Player::Options options;
    options.step = step;
    playback.setClock(&clock);
    playback.load(std::make_unique<Player>(longScript(), options), running);
}

/// a (0.5 s), then b starts on a's end and waits 100 s.
std::shared_ptr<const plot::Plot> twoTasks()
{
    static const CheckResult r =
        checkText(QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
                                 "</Entities></Head><Body startImmediately=\"a\"><Task name=\"a\">"
                                 "<Action>yuki.wait(0.5)</Action></Task><Task name=\"b\" "
                                 "startOn=\"a.end\"><Action>yuki.wait(100)</Action></Task>"
                                 "</Body></MPML3D>"),
                  QStringLiteral("two.mpml3d"));
    return r.plot;
}

/// Asks the playback to pause when a task of that name starts.
class PauseOnStart : public player::PlayerObserver
{
public:
    PauseOnStart(Playback &p, QString task) : m_playback(p), m_task(std::move(task)) {}
    void taskChanged(const player::TaskEvent &e) override
    {
        if (e.state == player::TaskState::Running && e.name == m_task) {
            stepAt = m_playback.player()->steps();
            m_playback.requestPause();
        }
    }
    quint64 stepAt = ~quint64(0);

private:
    Playback &m_playback;
    QString m_task;
};

} // namespace

class TestPlayback : public QObject
{
    Q_OBJECT

private slots:
    void stepsOfClockTime_data();
    void stepsOfClockTime();
    void pauseAndStepOnce();
    void speedChange();
    void clockChange();
    void finishes();
    void wallClockByDefault();
    void pauseOnRequest();
    void seekPlaysAgain();
    void speechIsSynthesizedAhead();
};

void TestPlayback::stepsOfClockTime_data()
{
    QTest::addColumn<double>("step");
    QTest::addColumn<double>("speed");
    QTest::addColumn<int>("readings"); ///< the clock moves in this many equal parts
    QTest::addColumn<double>("seconds");
    QTest::addColumn<int>("steps");
    // Steps per second of clock time: 1/step at speed 1, in any partition of the time.
    for (const double step : {1.0 / 60, 1.0 / 30, 1.0 / 24, 0.1, 0.005})
        for (const int readings : {1, 3, 7, 60, 1000}) {
            const int perSecond = int(std::lround(1 / step));
            QTest::addRow("1/%d s, %d readings", perSecond, readings)
                << step << 1.0 << readings << 2.0 << 2 * perSecond;
        }
    for (const double speed : {0.1, 0.25, 0.5, 1.5, 2.0})
        for (const int readings : {1, 13, 240})
            QTest::addRow("1/60 s at %gx, %d readings", speed, readings)
                << 1.0 / 60 << speed << readings << 4.0 << int(std::lround(4 * 60 * speed));
    // Less than a step of clock time plays nothing yet.
    QTest::newRow("half a step") << 1.0 / 30 << 1.0 << 1 << 1.0 / 60 << 0;
    QTest::newRow("half a step at 0.5x") << 1.0 / 60 << 0.5 << 1 << 1.0 / 60 << 0;
}

void TestPlayback::stepsOfClockTime()
{
    QFETCH(double, step);
    QFETCH(double, speed);
    QFETCH(int, readings);
    QFETCH(double, seconds);
    QFETCH(int, steps);
    VirtualClock clock;
    Playback playback;
    playback.setSpeed(speed);
    load(playback, clock, step);
    QSignalSpy stepped(&playback, &Playback::stepped);
    QVERIFY(playback.running());
    for (int i = 0; i < readings; ++i)
        clock.advance(seconds / readings);
    QCOMPARE(playback.steps(), quint64(steps));
    // The player's time is its steps, each as long as the player says.
    QVERIFY(std::abs(playback.time() - steps * step) < 1e-9);
    QCOMPARE(stepped.isEmpty(), steps == 0);
}

void TestPlayback::pauseAndStepOnce()
{
    VirtualClock clock;
    Playback playback;
    load(playback, clock, 1.0 / 30);
    clock.advance(1.0);
    QCOMPARE(playback.steps(), quint64(30));
    playback.pause();
    QVERIFY(!playback.running());
    // Paused, the clock's time plays nothing, and is not made up for later.
    clock.advance(5.0);
    QCOMPARE(playback.steps(), quint64(30));
    // A single step is one of the player's steps.
    playback.stepOnce();
    QCOMPARE(playback.steps(), quint64(31));
    QVERIFY(std::abs(playback.time() - 31.0 / 30) < 1e-9);
    QVERIFY(!playback.running());
    clock.advance(1.0);
    QCOMPARE(playback.steps(), quint64(31));
    // Running again goes on from the clock's present.
    playback.play();
    QVERIFY(playback.running());
    clock.advance(0.5);
    QCOMPARE(playback.steps(), quint64(46));
    // stepOnce while running pauses first.
    playback.stepOnce();
    QVERIFY(!playback.running());
    QCOMPARE(playback.steps(), quint64(47));
}

void TestPlayback::speedChange()
{
    VirtualClock clock;
    Playback playback;
    load(playback, clock, 1.0 / 60);
    clock.advance(0.5);
    QCOMPARE(playback.steps(), quint64(30));
    playback.setSpeed(2.0);
    clock.advance(0.5);
    QCOMPARE(playback.steps(), quint64(90));
    playback.setSpeed(0.25);
    clock.advance(2.0);
    QCOMPARE(playback.steps(), quint64(120));
    // Out of range: clamped to 0.1x-2x.
    playback.setSpeed(10);
    QCOMPARE(playback.speed(), 2.0);
    playback.setSpeed(0);
    QCOMPARE(playback.speed(), 0.1);
    clock.advance(1.0);
    QCOMPARE(playback.steps(), quint64(126));
    // A fraction of a step carries over a speed change: 0.75 step at 1x, then 0.25 step.
    Playback fine;
    VirtualClock c2;
    load(fine, c2, 0.1);
    c2.advance(0.075);
    QCOMPARE(fine.steps(), quint64(0));
    fine.setSpeed(0.5);
    c2.advance(0.05);
    QCOMPARE(fine.steps(), quint64(1));
}

void TestPlayback::clockChange()
{
    VirtualClock a, b;
    Playback playback;
    load(playback, a, 1.0 / 60);
    a.advance(1.0);
    QCOMPARE(playback.steps(), quint64(60));
    playback.setClock(&b);
    QCOMPARE(playback.clock(), &b);
    a.advance(1.0); // no longer paces it
    QCOMPARE(playback.steps(), quint64(60));
    b.advance(0.5);
    QCOMPARE(playback.steps(), quint64(90));
    playback.setClock(nullptr);
    QVERIFY(playback.clock()->needsPolling()); // the wall clock
    b.advance(1.0);
    QCOMPARE(playback.steps(), quint64(90)); // no event loop ran: the wall clock was not read
    playback.pause();
}

void TestPlayback::finishes()
{
    // A presentation of 0.5 s: the playback stops stepping at its end and says so once.
    const CheckResult r =
        checkText(QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
                                 "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">"
                                 "<Action>yuki.wait(0.5)</Action></Task></Body></MPML3D>"),
                  QStringLiteral("short.mpml3d"));
    QVERIFY(!hasErrors(r.diagnostics));
    VirtualClock clock;
    Playback playback;
    playback.setClock(&clock);
    QSignalSpy finished(&playback, &Playback::finished);
    playback.load(r.plot, nullptr, true);
    clock.advance(0.25);
    QVERIFY(finished.isEmpty());
    clock.advance(1.0);
    QCOMPARE(finished.size(), 1);
    QVERIFY(!playback.running());
    QVERIFY(playback.player()->finished());
    const quint64 steps = playback.steps();
    clock.advance(1.0);
    QCOMPARE(playback.steps(), steps);
    QCOMPARE(finished.size(), 1);
}

void TestPlayback::wallClockByDefault()
{
    Playback playback;
    QVERIFY(playback.clock());
    QVERIFY(playback.clock()->needsPolling());
    Player::Options options;
    options.step = 1.0 / 30;
    playback.load(std::make_unique<Player>(longScript(), options), true);
    // Real time passes: the playback steps by itself, in the player's steps.
    QTRY_VERIFY_WITH_TIMEOUT(playback.steps() >= 3, test::kEventTimeoutMs);
    QVERIFY(std::abs(playback.time() - double(playback.steps()) / 30) < 1e-9);
    const double before = playback.clock()->now();
    QTRY_VERIFY_WITH_TIMEOUT(playback.clock()->now() > before, test::kEventTimeoutMs);
}

void TestPlayback::pauseOnRequest()
{
    // Asked within a step: that step is the last; the time owed beyond it is dropped.
    for (const double reading : {0.1, 2.0, 30.0}) {
        VirtualClock clock;
        Playback playback;
        PauseOnStart observer(playback, QStringLiteral("b"));
        playback.addObserver(&observer);
        playback.setClock(&clock);
        QSignalSpy paused(&playback, &Playback::pausedOnRequest);
        playback.load(std::make_unique<Player>(twoTasks(), Player::Options{}), true);
        while (playback.running())
            clock.advance(reading);
        QCOMPARE(paused.size(), 1);
        QCOMPARE(observer.stepAt, quint64(30)); // a ends at 0.5 s: b starts in step 30
        QCOMPARE(playback.player()->steps(), observer.stepAt);
        QVERIFY(!playback.pauseRequested());
        clock.advance(1.0); // paused: nothing plays
        QCOMPARE(playback.player()->steps(), quint64(30));
        playback.play(); // continues from there
        clock.advance(1.0);
        QCOMPARE(playback.player()->steps(), quint64(90));
    }
    // Asked at the start (a task that starts at once): it does not run.
    VirtualClock clock;
    Playback playback;
    PauseOnStart observer(playback, QStringLiteral("a"));
    playback.addObserver(&observer);
    playback.setClock(&clock);
    QSignalSpy paused(&playback, &Playback::pausedOnRequest);
    playback.load(std::make_unique<Player>(twoTasks(), Player::Options{}), true);
    QVERIFY(!playback.running());
    QCOMPARE(paused.size(), 1);
    QCOMPARE(playback.player()->steps(), quint64(0));
    // Asked between steps: taken once the call returns; play() then plays.
    playback.requestPause();
    QVERIFY(playback.pauseRequested());
    QTRY_VERIFY_WITH_TIMEOUT(!playback.pauseRequested(), test::kEventTimeoutMs);
    QCOMPARE(paused.size(), 2);
    playback.play();
    clock.advance(0.25);
    QCOMPARE(playback.player()->steps(), quint64(15));
}

void TestPlayback::seekPlaysAgain()
{
    VirtualClock clock;
    Playback playback;
    playback.setClock(&clock);
    player::TraceRecorder first, again;
    playback.addObserver(&first);
    playback.load(std::make_unique<Player>(twoTasks(), Player::Options{}), false);
    QSignalSpy started(&playback, &Playback::started);
    QVERIFY(playback.seek(120));
    QCOMPARE(started.size(), 0); // forward: the same player steps on
    QCOMPARE(playback.player()->steps(), quint64(120));
    playback.removeObserver(&first);
    playback.addObserver(&again);
    QVERIFY(playback.seek(45)); // back: the run played again from its start
    QCOMPARE(started.size(), 1);
    QCOMPARE(playback.player()->steps(), quint64(45));
    QVERIFY(!playback.running());
    QVERIFY(playback.seek(120));
    QCOMPARE(again.lines(), first.lines());
    QVERIFY(first.lines().contains(u"\"name\":\"b\""));
}

namespace {

/// A polled clock that stands still: the test plays its time with advance().
class StillClock : public player::Clock
{
public:
    double now() const override { return 0; }
    bool needsPolling() const override { return true; }
};

} // namespace

void TestPlayback::speechIsSynthesizedAhead()
{
    // Texts no other test says: nothing of them is synthesized yet.
    QStringList texts;
    QString actions;
    for (int k = 0; k < 6; ++k) {
        texts << QStringLiteral("Ahead number %1, said in the playback test.").arg(k);
        actions += QStringLiteral("<Action>yuki.speak(\"%1\")</Action>").arg(texts.last());
    }
    const CheckResult r =
        checkText(QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
                                 "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">"
                                 "<Sequential>%1</Sequential></Task></Body></MPML3D>")
                      .arg(actions),
                  QStringLiteral("ahead.mpml3d"));
    QVERIFY(r.plot);
    for (const QString &t : texts)
        QVERIFY(!speech::synthesized(t));
    Player::Options options;
    options.synthesizeAhead = true;
    StillClock clock;
    Playback playback;
    playback.setClock(&clock);
    playback.load(std::make_unique<Player>(r.plot, options), true);
    // While the worker synthesizes, real time does not play: no step waits for espeak-ng.
    while (playback.player()->synthesizing()) {
        playback.advance(1.0 / 60);
        if (playback.player()->synthesizing()) QCOMPARE(playback.steps(), quint64(0));
        QTest::qWait(1); // lets the worker on (the test waits for it, not for a time)
    }
    for (const QString &t : texts)
        QVERIFY(speech::synthesized(t));
    const quint64 before = playback.steps();
    playback.advance(1.0 / 60);
    QCOMPARE(playback.steps(), before + 1);
}

QTEST_GUILESS_MAIN(TestPlayback)
#include "tst_playback.moc"
