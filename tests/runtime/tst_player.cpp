// The player: task managers, preemption and resumption, links, Selected, runaway loops,
// determinism. Traces are filtered to the events a case is about.
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"

#include <QDir>
#include <QFile>
#include <QRegularExpression>
#include <QTemporaryDir>

#include <QtTest>
#include <glm/gtc/matrix_transform.hpp>
#include <memory>

using namespace mpml3d;

namespace {

QString document(const QString &entities, const QString &body, const QString &start)
{
    return QStringLiteral("<MPML3D><Head><Entities>"
                          "<Entity type=\"human\" name=\"yuki\">"
                          "<StateParameter name=\"x\" type=\"int\" value=\"0\"/>"
                          "<StateParameter name=\"y\" type=\"int\" value=\"0\"/></Entity>"
                          "<Entity type=\"human\" name=\"ken\"/>"
                          "<Entity type=\"user\" name=\"user\"/>%1"
                          "</Entities></Head><Body startImmediately=\"%3\">%2</Body></MPML3D>")
        .arg(entities, body, start);
}

/// Runs a script and returns its trace lines whose event kind matches `kinds`, shortened
/// to "t kind name".
QStringList run(const QString &text, const QString &input = {}, quint32 seed = 0,
                const QString &kinds = QStringLiteral("task\\."), double until = 60)
{
    const CheckResult r = checkText(text, QStringLiteral("t.mpml3d"));
    if (hasErrors(r.diagnostics))
        qWarning("%s",
                 qPrintable(formatDiagnosticsText(QStringLiteral("t.mpml3d"), r.diagnostics)));
    player::Player::Options options;
    options.seed = seed;
    player::Player p(r.plot, options);
    if (!input.isEmpty()) p.setInput(player::InputScript::parse(input, QStringLiteral("in.txt")));
    player::TraceRecorder rec;
    p.addObserver(&rec);
    p.start();
    while (!p.finished() && p.time() < until)
        p.step();
    QStringList out;
    static const QRegularExpression line(
        QStringLiteral("^\\{\"t\":([0-9.]+),\"ev\":\"([a-z.]+)\"(?:,\"name\":\"([^\"]*)\")?"));
    const QRegularExpression filter(QStringLiteral("^(%1)").arg(kinds));
    for (const QString &l : rec.lines().split(u'\n', Qt::SkipEmptyParts)) {
        const auto m = line.match(l);
        if (m.hasMatch() && filter.match(m.captured(2)).hasMatch())
            out << QStringLiteral("%1 %2 %3")
                       .arg(m.captured(1), m.captured(2), m.captured(3))
                       .trimmed();
    }
    return out;
}

/// The whole trace of a script, line by line.
QStringList trace(const QString &text, const QString &input = {}, double until = 60,
                  bool *finished = nullptr)
{
    const CheckResult r = checkText(text, QStringLiteral("t.mpml3d"));
    if (hasErrors(r.diagnostics))
        qWarning("%s",
                 qPrintable(formatDiagnosticsText(QStringLiteral("t.mpml3d"), r.diagnostics)));
    player::Player p(r.plot, player::Player::Options{});
    if (!input.isEmpty()) p.setInput(player::InputScript::parse(input, QStringLiteral("in.txt")));
    player::TraceRecorder rec;
    p.addObserver(&rec);
    p.start();
    while (!p.finished() && p.time() < until)
        p.step();
    if (finished) *finished = p.finished();
    return rec.lines().split(u'\n', Qt::SkipEmptyParts);
}

const QString kPreemption = QStringLiteral(
    "<Perception name=\"drift\" condition=\"user.attention &lt; 0.3\"/>"
    "<Task name=\"talk\" priority=\"1\" %1>"
    "<Action>yuki.wait(1)</Action><Action>yuki.wait(1)</Action><Action>yuki.wait(1)</Action></Task>"
    "<Task name=\"urgent\" priority=\"5\" "
    "startOn=\"drift\"><Action>yuki.wait(0.5)</Action></Task>");

} // namespace

class TestPlayer : public QObject
{
    Q_OBJECT

private slots:
    void preemptionContinues();
    void preemptionRestarts();
    void equalPriorityQueues();
    void managersRunConcurrently();
    void stopOnStopsATask();
    void wordSyncStartsAtTheWord();
    void selectedIsSeeded();
    void runawayLoopIsBounded();
    void taskHandOversNeverRecurse_data();
    void taskHandOversNeverRecurse();
    void longRunsOfInstantStepsNeedNoDeepStack_data();
    void longRunsOfInstantStepsNeedNoDeepStack();
    void tinyTimesDoNotHideARunaway_data();
    void tinyTimesDoNotHideARunaway();
    void startsQueueInStartOrder_data();
    void startsQueueInStartOrder();
    void startAndStopTakeEffectInOrder_data();
    void startAndStopTakeEffectInOrder();
    void stoppingAContainerDoesNotAdvanceItsChannels_data();
    void stoppingAContainerDoesNotAdvanceItsChannels();
    void cutOffSubactionsEnd_data();
    void cutOffSubactionsEnd();
    void cutOffPhasesEndWithoutACharacter();
    void transitionsSayWhereTheyComeFrom();
    void rampsInterpolateExactly_data();
    void rampsInterpolateExactly();
    void tracesAreIdentical();
    void charactersOutsideAreNotLoaded();
    void aCharacterThatFailsToLoadIsReported();
    void gestureNamesIgnoreCase();
    void agentStatusTellsWhatAnAgentDoes();
    void theScriptsCameraIsWhereTheUserSits();
    void rotationAndScalePlaceTheEntity();
    void expressionShowsOnTheFace();
};

void TestPlayer::preemptionContinues()
{
    const QStringList t = run(document({}, kPreemption.arg(QString()), QStringLiteral("talk")),
                              QStringLiteral("1.5 user.attention 0.2\n"));
    QCOMPARE(t, (QStringList{"0.000 task.start talk", "1.500 task.preempt talk",
                             "1.500 task.start urgent", "2.000 task.end urgent",
                             "2.000 task.resume talk", "4.000 task.end talk"}));
}

void TestPlayer::preemptionRestarts()
{
    const QStringList t = run(
        document({}, kPreemption.arg(QStringLiteral("resume=\"restart\"")), QStringLiteral("talk")),
        QStringLiteral("1.5 user.attention 0.2\n"));
    QCOMPARE(t, (QStringList{"0.000 task.start talk", "1.500 task.preempt talk",
                             "1.500 task.start urgent", "2.000 task.end urgent",
                             "2.000 task.restart talk", "5.000 task.end talk"}));
}

void TestPlayer::equalPriorityQueues()
{
    const QStringList t =
        run(document({},
                     QStringLiteral("<Task name=\"a\"><Action>yuki.wait(1)</Action></Task>"
                                    "<Task name=\"b\"><Action>yuki.wait(1)</Action></Task>"),
                     QStringLiteral("a, b")));
    QCOMPARE(t, (QStringList{"0.000 task.start a", "1.000 task.end a", "1.000 task.start b",
                             "2.000 task.end b"}));
}

void TestPlayer::managersRunConcurrently()
{
    const QStringList t = run(document(
        {},
        QStringLiteral("<Task name=\"y\" manager=\"yuki\"><Action>yuki.wait(1)</Action></Task>"
                       "<Task name=\"k\" manager=\"ken\"><Action>ken.wait(2)</Action></Task>"
                       "<Task name=\"s\"><Action>scene.wait(0.5)</Action></Task>"),
        QStringLiteral("y, k, s")));
    QCOMPARE(t, (QStringList{"0.000 task.start y", "0.000 task.start k", "0.000 task.start s",
                             "0.500 task.end s", "1.000 task.end y", "2.000 task.end k"}));
}

void TestPlayer::stopOnStopsATask()
{
    const QStringList t =
        run(document(
                {},
                QStringLiteral(
                    "<Perception name=\"stop\"> onEvent(user, \"saysWord\", \"stop\") </Perception>"
                    "<Task name=\"a\" stopOn=\"stop\"><Action>yuki.wait(5)</Action></Task>"),
                QStringLiteral("a")),
            QStringLiteral("1.25 user.saysWord stop\n"));
    QCOMPARE(t, (QStringList{"0.000 task.start a", "1.250 task.stop a"}));
}

void TestPlayer::wordSyncStartsAtTheWord()
{
    const QString text = document(
        {},
        QStringLiteral("<Task name=\"t\"><Parallel>"
                       "<Action name=\"q\">yuki.speak(\"Now what do you think, ken?\")</Action>"
                       "<Action name=\"look\" startOn=\"q[4].begin\">yuki.gaze(ken)</Action>"
                       "</Parallel></Task>"),
        QStringLiteral("t"));
    const QStringList words = run(text, {}, 0, QStringLiteral("speech\\.word|action\\.begin"));
    // The gaze begins in the same instant as the fourth word.
    const qsizetype look =
        words.indexOf(QRegularExpression(QStringLiteral(".* action.begin look")));
    QVERIFY(look > 0);
    QCOMPARE(words[look].section(u' ', 0, 0), words[look - 1].section(u' ', 0, 0));
    QVERIFY(words[look - 1].contains(QStringLiteral("speech.word")));
    QCOMPARE(words.filter(QRegularExpression(QStringLiteral("speech.word"))).size(), 6);
}

void TestPlayer::selectedIsSeeded()
{
    const QString text =
        document({},
                 QStringLiteral("<Task name=\"t\"><Selected>"
                                "<Action name=\"a\" weight=\"1\">yuki.wait(1)</Action>"
                                "<Action name=\"b\" weight=\"3\">yuki.wait(1)</Action>"
                                "</Selected></Task>"),
                 QStringLiteral("t"));
    QSet<QString> chosen;
    for (quint32 seed = 0; seed < 20; ++seed) {
        const QStringList a = run(text, {}, seed, QStringLiteral("action\\.begin"));
        QCOMPARE(a, run(text, {}, seed, QStringLiteral("action\\.begin"))); // reproducible
        QCOMPARE(a.size(), 1);
        chosen.insert(a.first());
    }
    QCOMPARE(chosen.size(), 2); // both children are drawn for some seed
}

void TestPlayer::runawayLoopIsBounded()
{
    // Each task's state change starts the other in the same instant, forever.
    const QString text = document(
        {},
        QStringLiteral(
            "<Perception name=\"px\"> onChange(yuki, \"x\") </Perception>"
            "<Perception name=\"py\"> onChange(yuki, \"y\") </Perception>"
            "<Task name=\"ta\" startOn=\"px\"><Action>yuki.setStateParameter(\"y\", 1)</Action>"
            "<Action>yuki.setStateParameter(\"y\", 0)</Action></Task>"
            "<Task name=\"tb\" startOn=\"py\"><Action>yuki.setStateParameter(\"x\", 1)</Action>"
            "<Action>yuki.setStateParameter(\"x\", 0)</Action></Task>"),
        QStringLiteral("tb"));
    const QStringList d = run(text, {}, 0, QStringLiteral("diag"), 1.0);
    QCOMPARE(d.size(), 1);
    QVERIFY(d.first().startsWith(QStringLiteral("0.000 diag")));
}

void TestPlayer::taskHandOversNeverRecurse_data()
{
    QTest::addColumn<QString>("body");
    QTest::addColumn<QString>("start");
    QTest::newRow("itself") << QStringLiteral(
                                   "<Task name=\"a\"><Action>scene.startTask(a)</Action></Task>")
                            << QStringLiteral("a");
    QTest::newRow("each other")
        << QStringLiteral("<Task name=\"a\"><Action>scene.startTask(b)</Action></Task>"
                          "<Task name=\"b\"><Action>scene.startTask(a)</Action></Task>")
        << QStringLiteral("a");
    QTest::newRow("a ring of three, on two managers")
        << QStringLiteral(
               "<Task name=\"a\"><Action>scene.startTask(b)</Action></Task>"
               "<Task name=\"b\" manager=\"yuki\"><Action>scene.startTask(c)</Action></Task>"
               "<Task name=\"c\"><Action>scene.startTask(a)</Action></Task>")
        << QStringLiteral("a");
    QTest::newRow("itself, after a parallel")
        << QStringLiteral(
               "<Task name=\"a\"><Parallel><Action>yuki.setStateParameter(\"x\", 1)</Action>"
               "<Action>yuki.setStateParameter(\"x\", 0)</Action></Parallel>"
               "<Action>scene.startTask(a)</Action></Task>")
        << QStringLiteral("a");
    QTest::newRow("itself, on an entity's manager")
        << QStringLiteral(
               "<Task name=\"a\" manager=\"yuki\"><Action>scene.startTask(a)</Action></Task>")
        << QStringLiteral("a");
}

void TestPlayer::taskHandOversNeverRecurse()
{
    // Tasks that (re)start themselves or each other in no time take turns without nesting
    // (no stack overflow), and the loop is reported as a runaway and cut.
    QFETCH(QString, body);
    QFETCH(QString, start);
    bool finished = false;
    const QStringList t = trace(document({}, body, start), {}, 1.0, &finished);
    const QStringList diags = t.filter(QStringLiteral("\"ev\":\"diag\""));
    QCOMPARE(diags.size(), 1);
    QVERIFY2(diags.first().contains(QStringLiteral("runaway loop")), qPrintable(diags.first()));
    QVERIFY(diags.first().contains(QStringLiteral("\"line\":1")));
    QVERIFY(finished);
    const qsizetype starts = t.filter(QStringLiteral("\"ev\":\"task.start\"")).size();
    QVERIFY2(starts > 100 && starts <= player::Player::Options{}.eventsPerStep + 1,
             qPrintable(QString::number(starts)));
}

void TestPlayer::longRunsOfInstantStepsNeedNoDeepStack_data()
{
    QTest::addColumn<QString>("step");
    QTest::addColumn<QString>("container");
    QTest::addColumn<int>("actions"); // action.begin events per step
    const QString set = QStringLiteral("<Action>yuki.setStateParameter(\"x\", 1)</Action>");
    QTest::newRow("instant actions") << set << QStringLiteral("Sequential") << 1;
    QTest::newRow("instant actions in a parallel") << set << QStringLiteral("Parallel") << 1;
    QTest::newRow("empty sequentials")
        << QStringLiteral("<Sequential/>") << QStringLiteral("Sequential") << 0;
    QTest::newRow("empty parallels")
        << QStringLiteral("<Parallel/>") << QStringLiteral("Sequential") << 0;
    QTest::newRow("selected instant actions")
        << QStringLiteral("<Selected>%1</Selected>").arg(set) << QStringLiteral("Sequential") << 1;
}

void TestPlayer::longRunsOfInstantStepsNeedNoDeepStack()
{
    // Children that end as soon as they start, by the ten thousand (a script may hold a
    // million elements): the plot moves on without nesting a call per child.
    QFETCH(QString, step);
    QFETCH(QString, container);
    QFETCH(int, actions);
    constexpr int n = 20000;
    const QString body = QStringLiteral("<Task name=\"t\"><%1>%2</%1>"
                                        "<Action>scene.wait(0.1)</Action></Task>")
                             .arg(container, step.repeated(n));
    bool finished = false;
    const QStringList t = trace(document({}, body, QStringLiteral("t")), {}, 1, &finished);
    QVERIFY(finished);
    QCOMPARE(t.filter(QStringLiteral("\"ev\":\"action.begin\"")).size(), n * actions + 1);
    QCOMPARE(t.last(), QStringLiteral("{\"t\":0.100,\"ev\":\"task.end\",\"name\":\"t\","
                                      "\"manager\":\"scene\"}"));
}

void TestPlayer::tinyTimesDoNotHideARunaway_data()
{
    QTest::addColumn<QString>("body");
    const QString pingPong = QStringLiteral(
        "<Task name=\"a\"><Action>scene.wait(%1)</Action><Action>scene.startTask(b)</Action></Task>"
        "<Task "
        "name=\"b\"><Action>scene.wait(%1)</Action><Action>scene.startTask(a)</Action></Task>");
    const QString onItsEnd =
        QStringLiteral("<Task name=\"a\" startOn=\"a.end\"><Action>scene.wait(%1)</Action></Task>");
    const QString perception =
        QStringLiteral("<Perception name=\"px\"> onChange(yuki, \"x\") </Perception>"
                       "<Perception name=\"py\"> onChange(yuki, \"y\") </Perception>"
                       "<Task name=\"a\" startOn=\"px\"><Action>scene.wait(%1)</Action>"
                       "<Action>yuki.setStateParameter(\"y\", 1)</Action>"
                       "<Action>yuki.setStateParameter(\"y\", 0)</Action></Task>"
                       "<Task name=\"b\" startOn=\"py\"><Action>scene.wait(%1)</Action>"
                       "<Action>yuki.setStateParameter(\"x\", 1)</Action>"
                       "<Action>yuki.setStateParameter(\"x\", 0)</Action></Task>");
    for (const char *time : {"1e-12", "1e-7", "1e-6"}) {
        QTest::addRow("ping-pong, %s s", time) << pingPong.arg(QLatin1String(time));
        QTest::addRow("restart on its end, %s s", time) << onItsEnd.arg(QLatin1String(time));
        QTest::addRow("perception loop, %s s", time) << perception.arg(QLatin1String(time));
    }
}

void TestPlayer::tinyTimesDoNotHideARunaway()
{
    // A loop whose rounds let a tiny time pass is still a runaway: the events of one step
    // are bounded, whatever the times inside it.
    QFETCH(QString, body);
    bool finished = false;
    const QStringList t = trace(document({}, body, QStringLiteral("a")), {}, 0.5, &finished);
    const QStringList diags = t.filter(QStringLiteral("\"ev\":\"diag\""));
    QCOMPARE(diags.size(), 1);
    QVERIFY2(diags.first().contains(QStringLiteral("runaway loop")), qPrintable(diags.first()));
    QVERIFY(finished); // the loop is cut, not left to run on
    QVERIFY2(t.size() < 10 * player::Player::Options{}.eventsPerStep,
             qPrintable(QString::number(t.size())));
}

void TestPlayer::startsQueueInStartOrder_data()
{
    QTest::addColumn<QString>("body");
    QTest::addColumn<QStringList>("expected");
    const QString tasks = QStringLiteral("<Task name=\"a\"><Action>scene.wait(1)</Action></Task>"
                                         "<Task name=\"b\"><Action>scene.wait(1)</Action></Task>"
                                         "<Task name=\"c\"><Action>scene.wait(1)</Action></Task>");
    const QString starts = QStringLiteral("<Action>scene.startTask(a)</Action>"
                                          "<Action>scene.startTask(b)</Action>"
                                          "<Action>scene.startTask(c)</Action>");
    const QStringList abc{"1.000 task.start b", "2.000 task.start c"};
    QTest::newRow("from another manager")
        << QStringLiteral("<Task name=\"m\" manager=\"yuki\">%1</Task>").arg(starts) + tasks
        << (QStringList{"0.000 task.start m", "0.000 task.start a"} + abc);
    QTest::newRow("from the same manager")
        << QStringLiteral("<Task name=\"m\">%1</Task>").arg(starts) + tasks
        << (QStringList{"0.000 task.start m", "0.000 task.start a"} + abc);
    QTest::newRow("from a parallel")
        << QStringLiteral("<Task name=\"m\" manager=\"yuki\"><Parallel>%1</Parallel></Task>")
                   .arg(starts) +
               tasks
        << (QStringList{"0.000 task.start m", "0.000 task.start a"} + abc);
    QTest::newRow("from nested sequences")
        << QStringLiteral("<Task name=\"m\" manager=\"yuki\"><Sequential>"
                          "<Action>scene.startTask(a)</Action><Sequential>"
                          "<Action>scene.startTask(b)</Action></Sequential></Sequential>"
                          "<Action>scene.startTask(c)</Action></Task>") +
               tasks
        << (QStringList{"0.000 task.start m", "0.000 task.start a"} + abc);
    QTest::newRow("by links on one event")
        << QStringLiteral(
               "<Task name=\"m\" manager=\"yuki\"><Action>yuki.wait(0)</Action></Task>"
               "<Task name=\"a\" startOn=\"m.end\"><Action>scene.wait(1)</Action></Task>"
               "<Task name=\"b\" startOn=\"m.end\"><Action>scene.wait(1)</Action></Task>"
               "<Task name=\"c\" startOn=\"m.end\"><Action>scene.wait(1)</Action></Task>")
        << (QStringList{"0.000 task.start m", "0.000 task.start a"} + abc);
}

void TestPlayer::startsQueueInStartOrder()
{
    // Equal priorities on one manager queue in the order they were started.
    QFETCH(QString, body);
    QFETCH(QStringList, expected);
    const QStringList t =
        run(document({}, body, QStringLiteral("m")), {}, 0, QStringLiteral("task\\.start"));
    QCOMPARE(t, expected);
}

void TestPlayer::startAndStopTakeEffectInOrder_data()
{
    QTest::addColumn<QString>("body");
    QTest::addColumn<QString>("start");
    QTest::addColumn<QStringList>("expected");
    const QString a = QStringLiteral("<Task name=\"a\"><Action>scene.wait(1)</Action></Task>");
    QTest::newRow("start, then stop")
        << QStringLiteral("<Task name=\"m\" manager=\"yuki\"><Action>scene.startTask(a)</Action>"
                          "<Action>scene.stopTask(a)</Action></Task>") +
               a
        << QStringLiteral("m") << QStringList{"0.000 task.start a", "0.000 task.stop a"};
    QTest::newRow("stop, then start again")
        << QStringLiteral("<Task name=\"m\" manager=\"yuki\"><Action>scene.stopTask(a)</Action>"
                          "<Action>scene.startTask(a)</Action></Task>") +
               a
        << QStringLiteral("a, m")
        << QStringList{"0.000 task.start a", "0.000 task.stop a", "0.000 task.start a",
                       "1.000 task.end a"};
}

void TestPlayer::startAndStopTakeEffectInOrder()
{
    // The actions of m start and stop a in the order they come in.
    QFETCH(QString, body);
    QFETCH(QString, start);
    QFETCH(QStringList, expected);
    QCOMPARE(run(document({}, body, start)).filter(QRegularExpression(QStringLiteral(" a$"))),
             expected);
}

void TestPlayer::stoppingAContainerDoesNotAdvanceItsChannels_data()
{
    QTest::addColumn<QString>("command");
    QTest::addColumn<QString>("state");
    QTest::newRow("speech") << QStringLiteral("speak(\"one two three four five six\")")
                            << QStringLiteral("speaking");
    QTest::newRow("text") << QStringLiteral("write(\"one two three\")") << QString();
    QTest::newRow("gaze") << QStringLiteral("gaze(ken)") << QString();
}

void TestPlayer::stoppingAContainerDoesNotAdvanceItsChannels()
{
    // A preempted task's parallel has one action running on a channel and one waiting
    // behind it: the preemption stops the first and must not begin the second.
    QFETCH(QString, command);
    QFETCH(QString, state);
    const QString body =
        QStringLiteral("<Perception name=\"drift\" condition=\"user.attention &lt; 0.3\"/>"
                       "<Task name=\"talk\" priority=\"1\"><Sequential><Parallel>"
                       "<Action name=\"first\">yuki.%1</Action>"
                       "<Action name=\"second\">yuki.%1</Action></Parallel>"
                       "<Action>scene.wait(0)</Action></Sequential></Task>"
                       "<Task name=\"urgent\" priority=\"5\" startOn=\"drift\">"
                       "<Action>scene.wait(0.5)</Action></Task>")
            .arg(command);
    const QStringList t = trace(document({}, body, QStringLiteral("talk")),
                                QStringLiteral("0.1 user.attention 0.2\n"), 10);
    const qsizetype preempt = t.indexOf(QRegularExpression(QStringLiteral(".*task\\.preempt.*")));
    const qsizetype resume = t.indexOf(QRegularExpression(QStringLiteral(".*task\\.resume.*")));
    QVERIFY(preempt > 0 && resume > preempt);
    for (qsizetype i = preempt; i < resume; ++i) {
        QVERIFY2(!t[i].contains(QStringLiteral("\"name\":\"second\"")), qPrintable(t[i]));
        if (!state.isEmpty() && t[i].contains(QStringLiteral("\"state\":\"%1\"").arg(state)))
            QVERIFY2(!t[i].contains(QStringLiteral("true")),
                     qPrintable(t[i])); // the state is reset, never set again
    }
    // Resumed, the parallel plays both, one after the other.
    QCOMPARE(t.filter(QStringLiteral("\"ev\":\"action.begin\",\"name\":\"second\"")).size(), 1);
}

void TestPlayer::cutOffSubactionsEnd_data()
{
    QTest::addColumn<QString>("command");
    QTest::addColumn<QString>("label");
    QTest::newRow("a word") << QStringLiteral("speak(\"Wonderful extraordinary afternoon\")")
                            << QStringLiteral("word");
    QTest::newRow("a gesture phase")
        << QStringLiteral("gesture(\"wave\")") << QStringLiteral("phase");
    QTest::newRow("a posture phase")
        << QStringLiteral("posture(\"think\")") << QStringLiteral("phase");
}

void TestPlayer::cutOffSubactionsEnd()
{
    // Every subaction that begins ends, also when a stop cuts it off.
    QFETCH(QString, command);
    QFETCH(QString, label);
    const QString body =
        QStringLiteral("<Perception name=\"halt\"> onEvent(user, \"saysWord\", \"stop\") "
                       "</Perception><Task name=\"t\">"
                       "<Action name=\"q\" stopOn=\"halt\">yuki.%1</Action></Task>")
            .arg(command);
    const QStringList t = trace(document({}, body, QStringLiteral("t")),
                                QStringLiteral("0.3 user.saysWord stop\n"), 10);
    const QStringList begins = t.filter(QStringLiteral("\"ev\":\"subaction.begin\""));
    const QStringList ends = t.filter(QStringLiteral("\"ev\":\"subaction.end\""));
    QVERIFY(!begins.isEmpty());
    QCOMPARE(ends.size(), begins.size());
    QVERIFY2(ends.last().contains(QStringLiteral("\"stopped\":true")), qPrintable(ends.last()));
    QVERIFY(ends.last().contains(QStringLiteral("\"%1\":").arg(label)));
    QVERIFY(ends.last().startsWith(QStringLiteral("{\"t\":0.300")));
    // It ends before its action does.
    const qsizetype end =
        t.indexOf(QRegularExpression(QStringLiteral(".*\"ev\":\"action\\.end\",\"name\":\"q\".*")));
    QVERIFY(end > t.indexOf(ends.last()));
}

void TestPlayer::cutOffPhasesEndWithoutACharacter()
{
    // Without any character gestures have fixed phases; a stop in the stroke (0.3-0.6 s)
    // ends it.
    QTemporaryDir empty;
    const ResourceLocator nowhere(QStringList{empty.path()});
    player::Player::Options options;
    options.resources = &nowhere;
    const CheckResult r = checkText(
        document({},
                 QStringLiteral("<Perception name=\"halt\"> onEvent(user, \"saysWord\", "
                                "\"stop\") </Perception><Task name=\"t\"><Action name=\"g\" "
                                "stopOn=\"halt\">yuki.gesture(\"wave\")</Action></Task>"),
                 QStringLiteral("t")),
        QStringLiteral("t.mpml3d"));
    player::Player p(r.plot, options);
    QVERIFY(p.bodies().isEmpty());
    p.setInput(player::InputScript::parse(QStringLiteral("0.45 user.saysWord stop\n"),
                                          QStringLiteral("in.txt")));
    player::TraceRecorder rec;
    p.addObserver(&rec);
    p.start();
    while (!p.finished() && p.time() < 5)
        p.step();
    const QStringList ends =
        rec.lines().split(u'\n', Qt::SkipEmptyParts).filter(QStringLiteral("subaction.end"));
    QCOMPARE(ends.size(), 2);
    QVERIFY2(ends[1].startsWith(QStringLiteral("{\"t\":0.450")) &&
                 ends[1].contains(QStringLiteral("\"phase\":\"stroke\",\"stopped\":true")),
             qPrintable(ends[1]));
}

void TestPlayer::transitionsSayWhereTheyComeFrom()
{
    // A gesture queued while the body moves back to rest cuts that transition: it comes
    // from the gesture the body was leaving, never from nowhere.
    const QString body = QStringLiteral(
        "<Task name=\"t\"><Parallel><Action>yuki.gesture(\"wave\")</Action><Sequential>"
        "<Action>yuki.wait(0.5)</Action><Action>yuki.stopGesture()</Action>"
        "<Action>yuki.wait(0.1)</Action><Action>yuki.gesture(\"nod\")</Action>"
        "</Sequential></Parallel></Task>");
    const QStringList t = trace(document({}, body, QStringLiteral("t")), {}, 10)
                              .filter(QStringLiteral("\"ev\":\"gesture.transition\""));
    QCOMPARE(t.size(), 2);
    QVERIFY2(t[0].contains(QStringLiteral("\"from\":\"wave\",\"to\":\"rest\"")), qPrintable(t[0]));
    QVERIFY2(t[1].contains(QStringLiteral("\"from\":\"wave\",\"to\":\"nod\"")), qPrintable(t[1]));
    // No trace of the shipped examples names an empty origin either.
    const QDir examples(QStringLiteral(MPML3D_SOURCE_DIR "/examples"));
    for (const QString &name : examples.entryList({QStringLiteral("*.mpml3d")})) {
        QFile f(examples.filePath(name));
        QVERIFY(f.open(QIODevice::ReadOnly));
        const QStringList all = trace(QString::fromUtf8(f.readAll()), {}, 60);
        QVERIFY2(all.filter(QStringLiteral("\"from\":\"\"")).isEmpty(), qPrintable(name));
    }
}

void TestPlayer::rampsInterpolateExactly_data()
{
    QTest::addColumn<QString>("from");
    QTest::addColumn<QString>("to");
    QTest::addColumn<QString>("middle");
    // Pairs whose midpoint from + (to - from) / 2 misses the decimal by one unit.
    QTest::newRow("0.3 to 0.9") << "0.3"
                                << "0.9"
                                << "0.6";
    QTest::newRow("0.1 to 0.5") << "0.1"
                                << "0.5"
                                << "0.3";
    QTest::newRow("0.1 to 0.8") << "0.1"
                                << "0.8"
                                << "0.45";
    QTest::newRow("0.2 to 1") << "0.2"
                              << "1"
                              << "0.6";
    QTest::newRow("0.3 to 1") << "0.3"
                              << "1"
                              << "0.65";
}

void TestPlayer::rampsInterpolateExactly()
{
    // Halfway through a ramp the state holds the value the trace prints, so that a
    // condition comparing with it holds.
    QFETCH(QString, from);
    QFETCH(QString, to);
    QFETCH(QString, middle);
    const QString text = document(
        QStringLiteral("<Entity type=\"human\" name=\"ann\">"
                       "<StateParameter name=\"level\" type=\"float\" value=\"%1\"/></Entity>")
            .arg(from),
        QStringLiteral("<Perception name=\"half\" condition=\"ann.level == %2\"/>"
                       "<Task name=\"t\"><Action>ann.setStateParameter(\"level\", %1, 2)</Action>"
                       "</Task>")
            .arg(to, middle),
        QStringLiteral("t"));
    const QStringList t = trace(text, {}, 5);
    QVERIFY2(
        t.contains(QStringLiteral("{\"t\":1.000,\"ev\":\"perception.fire\",\"name\":\"half\"}")),
        qPrintable(t.filter(QStringLiteral("level")).join(u'\n')));
}

void TestPlayer::tracesAreIdentical()
{
    const QString text = QString::fromUtf8([] {
        QFile f(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        f.open(QIODevice::ReadOnly);
        return f.readAll();
    }());
    const QStringList a = run(text, {}, 7, QStringLiteral(".*"));
    QVERIFY(a.size() > 100);
    QCOMPARE(a, run(text, {}, 7, QStringLiteral(".*")));
}

void TestPlayer::charactersOutsideAreNotLoaded()
{
    // A resourcePath outside the document's folder and the shipped characters: check
    // refuses it; a player given the document anyway opens nothing there, and the default
    // character does not stand in either.
    for (const char *path : {"/etc", "../../../../../../../../../../etc"}) {
        const QString text =
            document(QStringLiteral("<Entity type=\"human\" name=\"amy\" resourcePath=\"%1\"/>")
                         .arg(QLatin1StringView(path)),
                     QStringLiteral("<Task name=\"t\"><Action>yuki.wait(0.1)</Action></Task>"),
                     QStringLiteral("t"));
        const CheckResult r = checkText(text, QStringLiteral("t.mpml3d"), nullptr);
        const player::Player p(r.plot, player::Player::Options{});
        QCOMPARE(p.bodies(), (QStringList{QStringLiteral("yuki"), QStringLiteral("ken")}));
    }
}

void TestPlayer::aCharacterThatFailsToLoadIsReported()
{
    // check refuses a character that does not load, but the files can break between the
    // check and the start (an author editing the model while the IDE plays): the player's
    // trace then says why the entity has no body, although observers are added after the
    // player is built.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    const QString broken =
        QStringLiteral(MPML3D_SOURCE_DIR "/tests/mpml/cases/character-load/broken");
    QVERIFY(QDir().mkpath(dir.filePath(QStringLiteral("broken"))));
    for (const QString &f : QDir(broken).entryList(QDir::Files))
        QVERIFY(QFile::copy(broken + u'/' + f, dir.filePath(QStringLiteral("broken/")) + f));
    const QString text =
        document(QStringLiteral("<Entity type=\"human\" name=\"amy\" resourcePath=\"broken\"/>"),
                 QStringLiteral("<Task name=\"t\"><Action>yuki.wait(0.1)</Action></Task>"),
                 QStringLiteral("t"));
    const ResourceLocator resources;
    const CheckResult r = checkText(text, dir.filePath(QStringLiteral("t.mpml3d")), &resources);
    QVERIFY(hasErrors(r.diagnostics));
    player::Player p(r.plot, player::Player::Options{});
    QVERIFY(!p.bodies().contains(QStringLiteral("amy")));
    player::TraceRecorder rec;
    p.addObserver(&rec);
    p.start();
    const QStringList lines = rec.lines().split(u'\n', Qt::SkipEmptyParts);
    QVERIFY(!lines.isEmpty());
    QVERIFY2(lines.front().startsWith(QStringLiteral("{\"t\":0.000,\"ev\":\"diag\"")) &&
                 lines.front().contains(QStringLiteral("broken.model.xml:4:39")),
             qPrintable(lines.front()));
}

void TestPlayer::gestureNamesIgnoreCase()
{
    // Thesis 4.2 writes gesture("Invite") for the catalog's invite: it plays, and the trace
    // and the gesture state carry the catalog's spelling, as does an adverb binding.
    const QString text = QStringLiteral(
        "<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\">"
        "<StateParameter name=\"a\" type=\"float\" value=\"0.25\"/>"
        "<AdverbBinding parameter=\"a\" gesture=\"INVITE\" adverb=\"amplitude\"/>"
        "</Entity></Entities></Head><Body startImmediately=\"t\">"
        "<Perception name=\"p\"> onEvent(yuki, \"gesture\", \"invite\") </Perception>"
        "<Task name=\"t\"><Action>yuki.gesture(\"Invite\")</Action>"
        "<Action>yuki.posture(\"ARMSFOLDED\")</Action></Task>"
        "<Task name=\"seen\" startOn=\"p\"><Action>yuki.wait(0.1)</Action></Task>"
        "</Body></MPML3D>");
    const CheckResult r = checkText(text, QStringLiteral("t.mpml3d"));
    QVERIFY2(!hasErrors(r.diagnostics),
             qPrintable(formatDiagnosticsText(QStringLiteral("t.mpml3d"), r.diagnostics)));
    player::Player p(r.plot, player::Player::Options{});
    player::TraceRecorder rec;
    p.addObserver(&rec);
    p.start();
    while (!p.finished() && p.time() < 30)
        p.step();
    const QString trace = rec.lines();
    QVERIFY2(!trace.contains(QStringLiteral("\"ev\":\"diag\"")), qPrintable(trace));
    QVERIFY2(trace.contains(QStringLiteral("\"gesture\":\"invite\",\"amplitude\":0.25,"
                                           "\"amplitudeBoundTo\":\"a\"")),
             qPrintable(trace));
    QVERIFY(trace.contains(QStringLiteral("\"gesture\":\"armsFolded\"")));
    QVERIFY(trace.contains(QStringLiteral("\"ev\":\"task.start\",\"name\":\"seen\"")));
}

namespace {

std::unique_ptr<player::Player> started(const QString &text)
{
    const CheckResult r = checkText(text, QStringLiteral("t.mpml3d"));
    if (hasErrors(r.diagnostics)) {
        qWarning("%s",
                 qPrintable(formatDiagnosticsText(QStringLiteral("t.mpml3d"), r.diagnostics)));
        return nullptr;
    }
    auto p = std::make_unique<player::Player>(r.plot, player::Player::Options{});
    p->start();
    return p;
}

void stepFor(player::Player &p, double seconds)
{
    const double until = p.time() + seconds;
    while (p.time() < until - 1e-9)
        p.step();
}

float morph(const player::Player &p, const char *name)
{
    for (const auto &[n, w] : p.bodyMorphs(QStringLiteral("yuki")))
        if (n == name) return w;
    return 0;
}

} // namespace

void TestPlayer::agentStatusTellsWhatAnAgentDoes()
{
    // What the viewport's overlays show: the task, the gesture, the word being spoken, the
    // text bubble and the gaze target of each agent, now.
    const auto p =
        started(document({},
                         QStringLiteral("<Task name=\"greet\"><Parallel>"
                                        "<Action>yuki.speak(\"Hello there, ken.\")</Action>"
                                        "<Action>yuki.write(\"Welcome!\", 3)</Action>"
                                        "<Action>yuki.gesture(\"wave\")</Action>"
                                        "<Action>yuki.gaze(ken)</Action>"
                                        "</Parallel></Task>"),
                         QStringLiteral("greet")));
    QVERIFY(p);
    const player::Player::AgentStatus idle = p->agentStatus(QStringLiteral("ken"));
    QVERIFY(idle.task.isEmpty() && idle.speech.isEmpty() && idle.gesture.isEmpty());
    stepFor(*p, 0.2);
    const player::Player::AgentStatus s = p->agentStatus(QStringLiteral("yuki"));
    QCOMPARE(s.task, QStringLiteral("greet"));
    QCOMPARE(s.speech, QStringLiteral("Hello there, ken."));
    QCOMPARE(s.speech.mid(s.wordBegin, s.wordEnd - s.wordBegin), QStringLiteral("Hello"));
    QCOMPARE(s.written, QStringLiteral("Welcome!"));
    QCOMPARE(s.gesture, QStringLiteral("wave"));
    QCOMPARE(s.gazeTarget, QStringLiteral("ken"));
    QVERIFY(s.gazePoint.has_value());
    // Later words follow the speech; once everything has ended nothing is left.
    stepFor(*p, 0.5);
    const player::Player::AgentStatus later = p->agentStatus(QStringLiteral("yuki"));
    QVERIFY(later.wordBegin > s.wordBegin || later.wordBegin < 0);
    stepFor(*p, 6);
    const player::Player::AgentStatus done = p->agentStatus(QStringLiteral("yuki"));
    QVERIFY(done.speech.isEmpty() && done.written.isEmpty() && done.gesture.isEmpty());
    QVERIFY(done.task.isEmpty());
}

void TestPlayer::theScriptsCameraIsWhereTheUserSits()
{
    const QString body =
        QStringLiteral("<Task name=\"t\"><Action>yuki.gaze(camera)</Action></Task>");
    QString text = document({}, body, QStringLiteral("t"));
    const auto p = started(text);
    QVERIFY(p);
    QVERIFY(!p->camera().fromScript);
    QCOMPARE(p->agentStatus(QStringLiteral("yuki")).gazePoint.value(), p->camera().position);
    text.replace(
        QStringLiteral("<Head>"),
        QStringLiteral("<Head><Camera position=\"2 1.4 3\" target=\"0 1 0\" fov=\"40\"/>"));
    const auto q = started(text);
    QVERIFY(q);
    QVERIFY(q->camera().fromScript);
    QCOMPARE(q->camera().position, glm::vec3(2, 1.4f, 3));
    QCOMPARE(q->camera().target, glm::vec3(0, 1, 0));
    QCOMPARE(q->camera().fovY, 40.0f);
    QCOMPARE(q->agentStatus(QStringLiteral("yuki")).gazePoint.value(), glm::vec3(2, 1.4f, 3));
}

void TestPlayer::rotationAndScalePlaceTheEntity()
{
    const auto p =
        started(document(QStringLiteral("<Entity type=\"object\" name=\"box\">"
                                        "<Property name=\"position\">1 0 -2</Property>"
                                        "<Property name=\"rotation\">90</Property>"
                                        "<Property name=\"scale\">2</Property></Entity>"),
                         QStringLiteral("<Task name=\"t\"><Action>yuki.wait(0)</Action></Task>"),
                         QStringLiteral("t")));
    QVERIFY(p);
    const glm::mat4 m = p->entityTransform(QStringLiteral("box"));
    // Facing the camera (+z) turned a quarter turn to the left faces +x, twice as large.
    const glm::vec3 front = glm::vec3(m * glm::vec4(0, 0, 1, 1));
    QVERIFY(glm::length(front - glm::vec3(3, 0, -2)) < 1e-5f);
    QCOMPARE(p->entityPosition(QStringLiteral("box")), glm::vec3(1, 0, -2));
    QCOMPARE(p->entityTransform(QStringLiteral("yuki")), glm::mat4(1.0f));
}

void TestPlayer::expressionShowsOnTheFace()
{
    const auto p = started(document(
        {},
        QStringLiteral("<Task name=\"t\">"
                       "<Action>yuki.setStateParameter(\"expression\", \"happy\")</Action>"
                       "<Action>yuki.wait(1)</Action>"
                       "<Action>yuki.setStateParameter(\"expression\", \"surprised\")</Action>"
                       "<Action>yuki.wait(1)</Action>"
                       "<Action>yuki.setStateParameter(\"expression\", \"neutral\")</Action>"
                       "<Action>yuki.wait(1)</Action></Task>"),
        QStringLiteral("t")));
    QVERIFY(p);
    stepFor(*p, 0.05);
    const float early = morph(*p, "smile");
    QVERIFY2(early > 0.05f && early < 0.6f, qPrintable(QString::number(early))); // fades in
    stepFor(*p, 0.9);
    QVERIFY(morph(*p, "smile") > 0.95f);
    stepFor(*p, 1);
    QVERIFY(morph(*p, "surprise") > 0.95f);
    QVERIFY(morph(*p, "smile") < 0.05f);
    stepFor(*p, 1);
    QVERIFY(morph(*p, "surprise") < 0.05f && morph(*p, "smile") < 0.05f);
}

QTEST_GUILESS_MAIN(TestPlayer)
#include "tst_player.moc"
