// The debugger of the plot (issue 18), without a display: breakpoints kept in a sidecar file
// beside the script (written atomically, read defensively, there before a run and after a
// restart), a run pausing at exactly the step of the event a breakpoint is on, the same
// trace whether or not it paused, "disable all", "Fire now" as an input that a run played
// again repeats, and seeking (the timeline's rewind) giving the state of a fresh run stepped
// to that time.
#include "documents/scriptdocument.h"
#include "player/playback.h"
#include "player/trace.h"
#include "waits.h"
#include "workspace/debugger.h"
#include "workspace/workspace.h"

#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

#include <set>

using namespace mpml3d;
using namespace mpml3d::studio;
using mpml3d::test::kEventTimeoutMs;
using namespace Qt::StringLiterals;

namespace {

const QString kExample = QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d");

/// The user's attention drops at 2 s (userDrifts fires, regain preempts talk) and they say
/// "stop" at 9 s (talk stops, goodbye and credits run).
const QByteArray kInput = "2.0 user.attention 0.2\n9.0 user.saysWord \"stop\"\n";

/// Each task start, preemption and perception fire with the player's step it came in.
class StepRecorder : public player::PlayerObserver
{
public:
    explicit StepRecorder(player::Playback *p) : m_playback(p) {}
    struct Entry
    {
        Breakpoint::On on;
        QString name;
        quint64 step;
    };
    std::vector<Entry> entries;
    void taskChanged(const player::TaskEvent &e) override
    {
        if (e.state == player::TaskState::Running || e.state == player::TaskState::Restarted)
            add(Breakpoint::On::Start, e.name);
        else if (e.state == player::TaskState::Preempted)
            add(Breakpoint::On::Preempt, e.name);
    }
    void perceptionFired(const player::PerceptionEvent &e) override
    {
        add(Breakpoint::On::Fire, e.name);
    }

private:
    void add(Breakpoint::On on, const QString &name)
    {
        if (m_playback->replaying()) return;
        entries.push_back({on, name, m_playback->player()->steps()});
    }
    player::Playback *m_playback;
};

/// What a snapshot holds, as text: two snapshots are equal when their texts are.
QString snapshotText(const player::Player &p)
{
    const player::Player::Snapshot s = p.snapshot();
    QStringList out{QString::number(s.time, 'f', 6)};
    for (const auto &a : s.activities)
        out << QStringLiteral("a %1 %2 %3 %4 %5")
                   .arg(a.id)
                   .arg(int(a.phase))
                   .arg(a.since, 0, 'f', 6)
                   .arg(a.preempted)
                   .arg(a.channel);
    for (const auto &m : s.managers) {
        QStringList waiting;
        for (int w : m.waiting)
            waiting << QString::number(w);
        out << QStringLiteral("m %1 %2 %3").arg(m.name).arg(m.running).arg(waiting.join(u','));
    }
    for (const auto &c : s.channels) {
        QStringList ids;
        for (int r : c.running)
            ids << QString::number(r);
        ids << QStringLiteral("|");
        for (int q : c.queued)
            ids << QString::number(q);
        out << QStringLiteral("c %1 %2 %3").arg(c.entity).arg(int(c.kind)).arg(ids.join(u' '));
    }
    for (const auto &st : s.states)
        out << QStringLiteral("s %1.%2 %3").arg(st.entity, st.state, st.value.toJson());
    for (const QString &e : p.bodies()) {
        const player::Player::AgentStatus a = p.agentStatus(e);
        out << QStringLiteral("b %1 %2 %3 %4 %5").arg(e, a.task, a.gesture, a.speech, a.written);
    }
    return out.join(u'\n');
}

/// A copy of the example and its input in a folder of the test's own, opened in `ws`.
struct Fixture
{
    QTemporaryDir dir;
    QString script, input;
    bool ok = false;
    Fixture()
    {
        script = dir.filePath(QStringLiteral("regain.mpml3d"));
        input = dir.filePath(QStringLiteral("input.txt"));
        QFile in(input);
        ok = QFile::copy(kExample, script) && in.open(QIODevice::WriteOnly) &&
             in.write(kInput) == kInput.size();
        QFile(script).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    }
};

ScriptDocument *openChecked(Workspace &ws, const QString &path)
{
    QString error;
    ScriptDocument *d = ws.open(path, &error);
    if (!d) qWarning("%s", qPrintable(error));
    if (d && !QTest::qWaitFor([d] { return d->validationCurrent(); }, kEventTimeoutMs))
        return nullptr;
    return d;
}

/// Plays until the presentation ends or `limit` steps, in clock readings of `chunk` s; a
/// pause at a breakpoint is continued after `onPause` ran. The number of pauses.
int playThrough(Workspace &ws, player::VirtualClock &clock, double chunk,
                const std::function<void()> &onPause = {}, quint64 limit = 3000)
{
    player::Playback *p = ws.playback();
    QSignalSpy finished(p, &player::Playback::finished);
    int pauses = 0;
    while (finished.isEmpty() && p->player() && p->player()->steps() < limit) {
        clock.advance(chunk);
        if (!p->running() && finished.isEmpty()) {
            ++pauses;
            if (onPause) onPause();
            p->play();
        }
    }
    return pauses;
}

} // namespace

class TestDebugger : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase();
    void sidecarRoundTrip();
    void brokenSidecar_data();
    void brokenSidecar();
    void keptWithTheDocument();
    void pausesAtTheEvent_data();
    void pausesAtTheEvent();
    void sameTraceWhenPaused();
    void disableAll();
    void fireNow();
    void seekEqualsFreshRun_data();
    void seekEqualsFreshRun();
};

void TestDebugger::initTestCase()
{
    QStandardPaths::setTestModeEnabled(true);
}

void TestDebugger::sidecarRoundTrip()
{
    QTemporaryDir dir;
    const QString path = BreakpointSet::sidecarPath(dir.filePath(QStringLiteral("a.mpml3d")));
    QCOMPARE(path, dir.filePath(QStringLiteral("a.mpml3d.breakpoints")));
    BreakpointSet set;
    QSignalSpy changed(&set, &BreakpointSet::changed);
    QVERIFY(set.toggle(QStringLiteral("task:talk"), Breakpoint::On::Start));
    QVERIFY(set.set(QStringLiteral("task:talk"), Breakpoint::On::Preempt, true));
    QVERIFY(set.set(QStringLiteral("perception:userDrifts"), Breakpoint::On::Fire, true));
    // What does not fit a node is refused: a task does not fire, a perception does not start,
    // actions and containers have no breakpoints.
    QVERIFY(!set.set(QStringLiteral("task:talk"), Breakpoint::On::Fire, true));
    QVERIFY(!set.set(QStringLiteral("perception:userDrifts"), Breakpoint::On::Start, true));
    QVERIFY(!set.set(QStringLiteral("action:part1"), Breakpoint::On::Start, true));
    QVERIFY(!set.set(QStringLiteral("task:"), Breakpoint::On::Start, true));
    QVERIFY(set.setEnabled(QStringLiteral("task:talk"), Breakpoint::On::Preempt, false));
    QCOMPARE(changed.size(), 4);
    QVERIFY(set.stopsAt(QStringLiteral("task:talk"), Breakpoint::On::Start));
    QVERIFY(!set.stopsAt(QStringLiteral("task:talk"), Breakpoint::On::Preempt));
    QString error;
    QVERIFY2(set.write(path, &error), qPrintable(error));
    BreakpointSet back;
    QVERIFY2(back.read(path, &error), qPrintable(error));
    QCOMPARE(back.breakpoints(), set.breakpoints());
    QCOMPARE(back.allDisabled(), false);
    set.setAllDisabled(true);
    QVERIFY(!set.stopsAt(QStringLiteral("task:talk"), Breakpoint::On::Start));
    QVERIFY(set.write(path, &error));
    QVERIFY(back.read(path, &error));
    QVERIFY(back.allDisabled());
    QVERIFY(!back.stopsAt(QStringLiteral("task:talk"), Breakpoint::On::Start));
    // No leftovers of the atomic write beside it.
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files), QStringList{QFileInfo(path).fileName()});
    // An empty set leaves no file behind; a missing file is an empty set.
    set.clear();
    QVERIFY(set.write(path, &error));
    QVERIFY(!QFileInfo::exists(path));
    QVERIFY(back.read(path, &error));
    QVERIFY(back.isEmpty());
}

void TestDebugger::brokenSidecar_data()
{
    QTest::addColumn<QByteArray>("bytes");
    QTest::addColumn<QString>("says"); ///< part of the message
    QTest::addColumn<int>("kept");     ///< good entries kept
    QTest::newRow("empty") << QByteArray() << "line 1, column 1" << 0;
    QTest::newRow("not JSON") << QByteArray("{\n  \"breakpoints\": [\n    oops\n") << "line 3" << 0;
    QTest::newRow("binary") << QByteArray("\x00\xff\xfe\x01garbage", 11) << "line 1" << 0;
    QTest::newRow("truncated") << QByteArray("{\"version\": 1, \"breakpoints\": [{\"node\": \"ta")
                               << "column" << 0;
    QTest::newRow("a list") << QByteArray("[1, 2]") << "not a breakpoints file" << 0;
    QTest::newRow("no list") << QByteArray("{\"version\": 1}") << "not a breakpoints file" << 0;
    QTest::newRow("list of the wrong kind")
        << QByteArray("{\"breakpoints\": {\"node\": \"task:a\"}}") << "not a breakpoints file" << 0;
    QTest::newRow("future version")
        << QByteArray("{\"version\": 7, \"breakpoints\": []}") << "version 7" << 0;
    QTest::newRow("bad entries kept out")
        << QByteArray("{\"version\": 1, \"breakpoints\": [{\"node\": \"task:a\", \"on\": "
                      "\"start\"}, 5, {\"node\": \"task:b\", \"on\": \"fire\"}, {\"on\": "
                      "\"start\"}, {\"node\": \"perception:p\", \"on\": \"fire\"}, {\"node\": "
                      "\"task:c\", \"on\": \"later\"}]}")
        << "entry 2, entry 3, entry 4, entry 6" << 2;
    QTest::newRow("too large") << QByteArray(BreakpointSet::kMaxBytes + 10, ' ') << "larger" << 0;
}

void TestDebugger::brokenSidecar()
{
    QFETCH(QByteArray, bytes);
    QFETCH(QString, says);
    QFETCH(int, kept);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("s.mpml3d.breakpoints"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(bytes);
    f.close();
    BreakpointSet set;
    QSignalSpy changed(&set, &BreakpointSet::changed);
    QString error;
    QVERIFY(!set.read(path, &error));
    QVERIFY2(error.contains(QDir::toNativeSeparators(path)), qPrintable(error));
    QVERIFY2(error.contains(says), qPrintable(error));
    QCOMPARE(set.breakpoints().size(), kept);
    QVERIFY(changed.isEmpty());

    // A script whose sidecar is broken opens, says why, and has the good breakpoints.
    const QString script = dir.filePath(QStringLiteral("s.mpml3d"));
    QVERIFY(QFile::copy(kExample, script));
    Workspace ws(dir.filePath(QStringLiteral("recovery")));
    QSignalSpy message(ws.debugger(), &Debugger::message);
    QString openError;
    ScriptDocument *d = ws.open(script, &openError);
    QVERIFY2(d, qPrintable(openError));
    QCOMPARE(message.size(), 1);
    QVERIFY(message.first().first().toString().contains(says));
    QCOMPARE(ws.debugger()->breakpointsOf(d)->breakpoints().size(), kept);

    // A folder where the file should be: a message, never a crash.
    QVERIFY(QFile::remove(path));
    QVERIFY(QDir().mkpath(path));
    QVERIFY(!set.read(path, &error));
    QVERIFY2(error.contains(QDir::toNativeSeparators(path)), qPrintable(error));
    QVERIFY(!set.write(path, &error));
    QVERIFY2(error.contains(QDir::toNativeSeparators(path)), qPrintable(error));
}

void TestDebugger::keptWithTheDocument()
{
    Fixture fx;
    QVERIFY(fx.ok);
    const QString sidecar = BreakpointSet::sidecarPath(fx.script);
    {
        Workspace ws(fx.dir.filePath(QStringLiteral("recovery")));
        ScriptDocument *d = openChecked(ws, fx.script);
        QVERIFY(d);
        BreakpointSet *set = ws.debugger()->breakpointsOf(d);
        QVERIFY(set && set->isEmpty());
        QVERIFY(!QFileInfo::exists(sidecar));
        set->toggle(QStringLiteral("task:regain"), Breakpoint::On::Start);
        QVERIFY(QFileInfo::exists(sidecar)); // written at once, before any run
        // Saved as another file: the breakpoints go with it.
        const QString other = fx.dir.filePath(QStringLiteral("other.mpml3d"));
        QString error;
        QVERIFY2(d->saveAs(other, &error), qPrintable(error));
        BreakpointSet there;
        QVERIFY(there.read(BreakpointSet::sidecarPath(other), &error));
        QCOMPARE(there.breakpoints(), set->breakpoints());
    }
    // A restart: a new workspace opens the file with its breakpoints, and the first run
    // stops at them.
    player::VirtualClock clock; // outlives the workspace
    Workspace ws(fx.dir.filePath(QStringLiteral("recovery")));
    ws.playback()->setClock(&clock);
    ScriptDocument *d = openChecked(ws, fx.script);
    QVERIFY(d);
    QVERIFY(ws.debugger()->breakpointsOf(d)->stopsAt(QStringLiteral("task:regain"),
                                                     Breakpoint::On::Start));
    QVERIFY(ws.play(d, fx.input).started);
    QSignalSpy hit(ws.debugger(), &Debugger::hit);
    playThrough(ws, clock, 0.5, {}, 200);
    QVERIFY(!hit.isEmpty());
    QCOMPARE(hit.first().first().value<Debugger::Hit>().node, QStringLiteral("task:regain"));
    const int regainBefore = hit.first().first().value<Debugger::Hit>().element;
    ws.stop();

    // The script changed by another program (a task and a perception before regain: every
    // element after them has another index) and reloaded: the breakpoint is on regain still.
    QFile f(fx.script);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QByteArray text = f.readAll();
    f.close();
    const qsizetype at = text.indexOf("    <Task name=\"regain\"");
    QVERIFY(at > 0);
    text.insert(at, "    <Perception name=\"never\" condition=\"user.attention &lt; 0\"/>\n"
                    "    <Task name=\"extra\" startOn=\"never\"><Action> yuki.wait(1) "
                    "</Action></Task>\n");
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate) && f.write(text) == text.size());
    f.close();
    QString error;
    QVERIFY2(d->reload(&error), qPrintable(error));
    QVERIFY(QTest::qWaitFor([d] { return d->validationCurrent(); }, kEventTimeoutMs));
    QVERIFY(ws.debugger()->breakpointsOf(d)->stopsAt(QStringLiteral("task:regain"),
                                                     Breakpoint::On::Start));
    hit.clear();
    QVERIFY(ws.play(d, fx.input).started);
    playThrough(ws, clock, 0.5, {}, 200);
    QVERIFY(!hit.isEmpty());
    const Debugger::Hit h = hit.first().first().value<Debugger::Hit>();
    QCOMPARE(h.node, QStringLiteral("task:regain"));
    QCOMPARE(h.name, QStringLiteral("regain"));
    QVERIFY(h.element != regainBefore);
}

void TestDebugger::pausesAtTheEvent_data()
{
    QTest::addColumn<QString>("node");
    QTest::addColumn<int>("on");
    QTest::addColumn<int>("hits"); ///< how often the run passes it
    QTest::newRow("task starts at load") << "task:talk" << int(Breakpoint::On::Start) << 1;
    QTest::newRow("task starts") << "task:regain" << int(Breakpoint::On::Start) << 1;
    QTest::newRow("task preempted") << "task:talk" << int(Breakpoint::On::Preempt) << 1;
    QTest::newRow("perception fires") << "perception:userDrifts" << int(Breakpoint::On::Fire) << 1;
    QTest::newRow("perception on a word")
        << "perception:userSaysStop" << int(Breakpoint::On::Fire) << 1;
    QTest::newRow("task started by another") << "task:credits" << int(Breakpoint::On::Start) << 1;
}

void TestDebugger::pausesAtTheEvent()
{
    QFETCH(QString, node);
    QFETCH(int, on);
    QFETCH(int, hits);
    Fixture fx;
    QVERIFY(fx.ok);
    player::VirtualClock clock; // outlives the workspace
    Workspace ws(fx.dir.filePath(QStringLiteral("recovery")));
    ws.playback()->setClock(&clock);
    StepRecorder steps(ws.playback());
    ws.playback()->addObserver(&steps);
    ScriptDocument *d = openChecked(ws, fx.script);
    QVERIFY(d);
    const QString name = node.section(u':', 1);

    // Where the event happens in a run without breakpoints.
    QVERIFY(ws.play(d, fx.input).started);
    QCOMPARE(playThrough(ws, clock, 1.0), 0);
    std::vector<quint64> expected;
    for (const auto &e : steps.entries)
        if (e.on == Breakpoint::On(on) && e.name == name) expected.push_back(e.step);
    QCOMPARE(int(expected.size()), hits);

    // With the breakpoint: each pause comes in exactly that step, before the next runs, and
    // shows the element.
    ws.debugger()->breakpointsOf(d)->set(node, Breakpoint::On(on), true);
    QSignalSpy hitSpy(ws.debugger(), &Debugger::hit);
    std::vector<quint64> pausedAt;
    QVERIFY(ws.play(d, fx.input).started);
    // Played in readings of 2.5 s: many steps per reading, the pause cuts the rest off.
    const int pauses = playThrough(ws, clock, 2.5, [&] {
        pausedAt.push_back(ws.playback()->player()->steps());
        QCOMPARE(hitSpy.size(), int(pausedAt.size()));
        const Debugger::Hit h = hitSpy.last().first().value<Debugger::Hit>();
        QCOMPARE(h.node, node);
        QCOMPARE(int(h.on), on);
        QCOMPARE(h.name, name);
        QCOMPARE(ws.selection().activity, h.element);
        QVERIFY(h.line > 0);
        QVERIFY2(h.message().contains(name), qPrintable(h.message()));
        QVERIFY(!ws.playback()->running());
    });
    QCOMPARE(pauses, hits);
    QCOMPARE(pausedAt, expected);
}

void TestDebugger::sameTraceWhenPaused()
{
    Fixture fx;
    QVERIFY(fx.ok);
    player::VirtualClock clock; // outlives the workspace
    Workspace ws(fx.dir.filePath(QStringLiteral("recovery")));
    ws.playback()->setClock(&clock);
    player::TraceRecorder uninterrupted, paused;
    ScriptDocument *d = openChecked(ws, fx.script);
    QVERIFY(d);
    StepRecorder steps(ws.playback());
    ws.playback()->addObserver(&uninterrupted);
    ws.playback()->addObserver(&steps);
    QVERIFY(ws.play(d, fx.input).started);
    QCOMPARE(playThrough(ws, clock, 0.7), 0);
    ws.playback()->removeObserver(&uninterrupted);
    ws.playback()->removeObserver(&steps);
    std::set<quint64> hitSteps; // each task's start and preemption and each fire stops
    for (const auto &e : steps.entries)
        hitSteps.insert(e.step);
    QVERIFY(hitSteps.size() >= 4);
    QVERIFY(uninterrupted.lines().count(u'\n') > 50);

    BreakpointSet *set = ws.debugger()->breakpointsOf(d);
    for (const QString &task :
         {u"talk"_s, u"idle"_s, u"regain"_s, u"cheerUp"_s, u"goodbye"_s, u"credits"_s}) {
        set->set(u"task:"_s + task, Breakpoint::On::Start, true);
        set->set(u"task:"_s + task, Breakpoint::On::Preempt, true);
    }
    for (const QString &p : {u"userDrifts"_s, u"userSaysStop"_s, u"emotionChanged"_s})
        set->set(u"perception:"_s + p, Breakpoint::On::Fire, true);
    ws.playback()->addObserver(&paused);
    QVERIFY(ws.play(d, fx.input).started);
    // Continued by steps and by play, in turns.
    bool stepNext = false;
    const int pauses = playThrough(ws, clock, 0.7, [&] {
        if (std::exchange(stepNext, !stepNext)) ws.playback()->stepOnce();
    });
    QCOMPARE(size_t(pauses), hitSteps.size());
    QCOMPARE(paused.lines(), uninterrupted.lines());
}

void TestDebugger::disableAll()
{
    Fixture fx;
    QVERIFY(fx.ok);
    player::VirtualClock clock; // outlives the workspace
    Workspace ws(fx.dir.filePath(QStringLiteral("recovery")));
    ws.playback()->setClock(&clock);
    ScriptDocument *d = openChecked(ws, fx.script);
    QVERIFY(d);
    BreakpointSet *set = ws.debugger()->breakpointsOf(d);
    set->set(QStringLiteral("task:regain"), Breakpoint::On::Start, true);
    set->set(QStringLiteral("perception:userDrifts"), Breakpoint::On::Fire, true);
    set->setAllDisabled(true);
    QVERIFY(ws.play(d, fx.input).started);
    QCOMPARE(playThrough(ws, clock, 1.0), 0);
    // One disabled, the rest on: only the rest stops.
    set->setAllDisabled(false);
    set->setEnabled(QStringLiteral("perception:userDrifts"), Breakpoint::On::Fire, false);
    QSignalSpy hit(ws.debugger(), &Debugger::hit);
    QVERIFY(ws.play(d, fx.input).started);
    QCOMPARE(playThrough(ws, clock, 1.0), 1);
    QCOMPARE(hit.first().first().value<Debugger::Hit>().node, QStringLiteral("task:regain"));
}

void TestDebugger::fireNow()
{
    Fixture fx;
    QVERIFY(fx.ok);
    player::VirtualClock clock; // outlives the workspace
    Workspace ws(fx.dir.filePath(QStringLiteral("recovery")));
    ws.playback()->setClock(&clock);
    StepRecorder steps(ws.playback());
    ws.playback()->addObserver(&steps);
    player::TraceRecorder trace;
    ws.playback()->addObserver(&trace);
    ScriptDocument *d = openChecked(ws, fx.script);
    QVERIFY(d);
    QVERIFY(ws.play(d).started); // no input: the user's attention never drops
    player::Playback *p = ws.playback();
    p->seek(30);
    int drifts = -1;
    for (const plot::Perception &x : ws.playingCheck()->result.plot->perceptions())
        if (x.name == u"userDrifts") drifts = x.id;
    QVERIFY(drifts >= 0);
    QString error;
    QVERIFY(!ws.debugger()->fireNow(ws.playingCheck()->result.plot->tasks().front(), &error));
    QVERIFY(!error.isEmpty());
    QVERIFY2(ws.debugger()->fireNow(drifts, &error), qPrintable(error));
    QVERIFY(steps.entries.empty() ||
            steps.entries.back().on != Breakpoint::On::Fire); // not before the next step
    p->stepOnce();
    // It fired in step 31, and its startOn link started regain, preempting talk.
    auto fired = std::find_if(steps.entries.begin(), steps.entries.end(), [](const auto &e) {
        return e.on == Breakpoint::On::Fire && e.name == u"userDrifts";
    });
    QVERIFY(fired != steps.entries.end());
    QCOMPARE(fired->step, quint64(31));
    QVERIFY(std::any_of(steps.entries.begin(), steps.entries.end(), [](const auto &e) {
        return e.on == Breakpoint::On::Start && e.name == u"regain" && e.step == 31;
    }));
    p->seek(400);
    const QString original = trace.lines();
    // Played again from the start, the forced fire comes again at the same step.
    p->removeObserver(&trace);
    player::TraceRecorder again;
    p->addObserver(&again);
    QVERIFY(ws.seek(0));
    p->seek(400);
    p->removeObserver(&again);
    QCOMPARE(again.lines(), original);
}

void TestDebugger::seekEqualsFreshRun_data()
{
    QTest::addColumn<double>("to");
    QTest::addColumn<double>("from"); ///< where the run is when it seeks
    QTest::newRow("back to the start") << 0.0 << 6.0;
    QTest::newRow("back before the preemption") << 1.5 << 6.0;
    QTest::newRow("back into the preemption") << 3.0 << 12.0;
    QTest::newRow("forward") << 8.0 << 4.0;
    QTest::newRow("back after the end of the input") << 10.0 << 14.0;
}

void TestDebugger::seekEqualsFreshRun()
{
    QFETCH(double, to);
    QFETCH(double, from);
    Fixture fx;
    QVERIFY(fx.ok);
    player::VirtualClock clock; // outlives the workspace
    Workspace ws(fx.dir.filePath(QStringLiteral("recovery")));
    ws.playback()->setClock(&clock);
    ScriptDocument *d = openChecked(ws, fx.script);
    QVERIFY(d);
    player::Playback *p = ws.playback();
    const double step = 1.0 / 60;
    const auto target = quint64(std::llround(to / step));

    // A fresh run stepped to the time, with input from outside at 1 s too (as the
    // inspector gives it): a rewind plays it again.
    player::InputEvent mood;
    mood.entity = QStringLiteral("yuki");
    mood.state = QStringLiteral("mood");
    mood.value.text = QStringLiteral("cheerful");
    const auto inputStep = quint64(std::llround(1.0 / step));
    QVERIFY(ws.play(d, fx.input).started);
    if (target >= inputStep) {
        p->seek(inputStep);
        p->player()->inject(mood);
    }
    p->seek(target);
    const QString fresh = snapshotText(*p->player());

    // A run that went past it (or not as far) and seeks there.
    QVERIFY(ws.play(d, fx.input).started);
    p->seek(inputStep);
    p->player()->inject(mood);
    p->seek(quint64(std::llround(from / step)));
    QSignalSpy loaded(&ws, &Workspace::runLoaded);
    QVERIFY(ws.seek(to));
    QCOMPARE(loaded.size(), to < from ? 1 : 0); // a rewind is announced as a run
    QVERIFY(!p->running());
    QCOMPARE(p->player()->steps(), target);
    QCOMPARE(snapshotText(*p->player()), fresh);
    QVERIFY(fresh.contains(u"cheerful") == (to >= 1.0));
}

QTEST_GUILESS_MAIN(TestDebugger)
#include "tst_debugger.moc"
