// The player: task managers, preemption and resumption, links, Selected, runaway loops,
// determinism. Traces are filtered to the events a case is about.
#include "mpml/validator.h"
#include "player/player.h"

#include <QRegularExpression>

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
    player::Player p(r.document, options);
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
    void tracesAreIdentical();
    void charactersOutsideAreNotLoaded();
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
        const player::Player p(r.document, player::Player::Options{});
        QCOMPARE(p.bodies(), (QStringList{QStringLiteral("yuki"), QStringLiteral("ken")}));
    }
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
    player::Player p(r.document, player::Player::Options{});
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
    auto p = std::make_unique<player::Player>(r.document, player::Player::Options{});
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
