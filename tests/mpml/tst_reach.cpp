// The static checks of issue 18 item 3 as `check` reports them: tasks that nothing starts
// (unstarted-task), perceptions that start nothing (unused-perception), startOn/stopOn on
// events that never happen (unreachable-event); each on constructed scripts, with the place
// it is reported at, and the scripts it must leave alone.
#include "mpml/validator.h"

#include <QtTest>

using namespace mpml3d;

namespace {

/// A script with yuki, ken and the user, and `body` as the Body's content (from line 8).
QString scriptWith(const QString &bodyAttributes, const QString &body)
{
    return QStringLiteral("<MPML3D version=\"1.0\">\n<Head>\n<Entities>\n"
                          "<Entity type=\"human\" name=\"yuki\"/>\n"
                          "<Entity type=\"user\" name=\"user\"/>\n"
                          "</Entities>\n</Head>\n<Body%1>\n%2</Body>\n</MPML3D>\n")
        .arg(bodyAttributes.isEmpty() ? QString() : u' ' + bodyAttributes, body);
}

/// "LINE:COLUMN code" of every diagnostic of the three checks, in order.
QStringList reachDiagnostics(const CheckResult &r)
{
    QStringList out;
    for (const Diagnostic &d : r.diagnostics)
        if (d.code == u"unstarted-task" || d.code == u"unused-perception" ||
            d.code == u"unreachable-event") {
            // They are warnings: a script that has them still plays.
            if (d.severity != Severity::Warning) out << QStringLiteral("not a warning");
            out << QStringLiteral("%1:%2 %3")
                       .arg(d.range.start.line)
                       .arg(d.range.start.column)
                       .arg(d.code);
        }
    return out;
}

const Diagnostic *find(const CheckResult &r, const QString &code)
{
    for (const Diagnostic &d : r.diagnostics)
        if (d.code == code) return &d;
    return nullptr;
}

} // namespace

class TestReach : public QObject
{
    Q_OBJECT

private slots:
    void unstartedTask()
    {
        const CheckResult r = checkText(
            scriptWith(
                QStringLiteral("startImmediately=\"main\""),
                QStringLiteral("<Task name=\"main\"><Action>yuki.wait(1)</Action></Task>\n"
                               "  <Task name=\"orphan\"><Action>yuki.wait(1)</Action></Task>\n")),
            QStringLiteral("t.mpml3d"));
        QCOMPARE(reachDiagnostics(r), QStringList{QStringLiteral("10:15 unstarted-task")});
        const Diagnostic *d = find(r, QStringLiteral("unstarted-task"));
        QVERIFY(d->message.contains(QStringLiteral("nothing starts task 'orphan'")));
        QVERIFY(d->message.contains(QStringLiteral("scene.startTask(\"orphan\")")));
        QCOMPARE(r.count(Severity::Error), 0);
    }

    // Each way of starting a task is enough, wherever it is written.
    void startedTasks_data()
    {
        QTest::addColumn<QString>("attributes");
        QTest::addColumn<QString>("body");
        const QString t =
            QStringLiteral("<Task name=\"t\"%1><Action>yuki.wait(1)</Action></Task>\n");
        QTest::newRow("startImmediately") << "startImmediately=\"t\"" << t.arg(QString());
        QTest::newRow("startImmediately, second name")
            << "startImmediately=\"u, t\""
            << t.arg(QString()) + "<Task name=\"u\"><Action>yuki.wait(1)</Action></Task>\n";
        QTest::newRow("startOn a perception")
            << ""
            << "<Perception name=\"p\">onChange(user, \"attention\")</Perception>\n" +
                   t.arg(QStringLiteral(" startOn=\"p\""));
        QTest::newRow("startOn another task's end")
            << "startImmediately=\"u\""
            << "<Task name=\"u\"><Action>yuki.wait(1)</Action></Task>\n" +
                   t.arg(QStringLiteral(" startOn=\"u.end\""));
        QTest::newRow("scene.startTask")
            << "startImmediately=\"u\""
            << "<Task name=\"u\"><Action>scene.startTask(\"t\")</Action></Task>\n" +
                   t.arg(QString());
        // Errors of their own, with no warning on top: an unknown element between an action
        // and its task (the action still counts as run with the task), a task misplaced
        // inside a container.
        QTest::newRow("action inside an unknown element")
            << "startImmediately=\"main\""
            << "<Task name=\"main\"><Foo><Action name=\"x\">yuki.wait(1)</Action></Foo></Task>\n"
               "<Task name=\"t\" startOn=\"x.end\"><Action>yuki.wait(1)</Action></Task>\n";
        QTest::newRow("task inside a container")
            << "startImmediately=\"main\""
            << "<Task name=\"main\"><Sequential>" + t.arg(QString()) + "</Sequential></Task>\n";
        QTest::newRow("unresolved startOn (an error, no warning on top)")
            << "" << t.arg(QStringLiteral(" startOn=\"nothing.end\""));
    }

    void startedTasks()
    {
        QFETCH(QString, attributes);
        QFETCH(QString, body);
        const CheckResult r = checkText(scriptWith(attributes, body), QStringLiteral("t.mpml3d"));
        QCOMPARE(reachDiagnostics(r), QStringList());
    }

    void unusedPerception()
    {
        const CheckResult r = checkText(
            scriptWith(
                QStringLiteral("startImmediately=\"t\""),
                QStringLiteral(
                    "<Perception name=\"idle\">onChange(user, \"attention\")</Perception>\n"
                    "<Perception name=\"stopper\">onChange(user, \"attention\")</Perception>\n"
                    "<Perception name=\"starter\">onChange(user, \"attention\")</Perception>\n"
                    "<Task name=\"t\" stopOn=\"stopper\"><Action>yuki.wait(1)</Action></Task>\n"
                    "<Task name=\"u\" startOn=\"starter\"><Action>yuki.wait(1)</Action></Task>\n")),
            QStringLiteral("t.mpml3d"));
        QCOMPARE(reachDiagnostics(r), QStringList{QStringLiteral("9:19 unused-perception")});
        QVERIFY(find(r, QStringLiteral("unused-perception"))
                    ->message.contains(QStringLiteral("perception 'idle' starts nothing")));
    }

    // A link to an action in a task that never starts never fires; the warning is at the
    // reference and points at the task.
    void unreachableEvent_data()
    {
        QTest::addColumn<QString>("attributes");
        QTest::addColumn<QString>("body");
        QTest::addColumn<QStringList>("expected");
        QTest::addColumn<QString>("message");
        QTest::newRow("action in a task nothing starts")
            << "startImmediately=\"main\""
            << "<Task name=\"main\" stopOn=\"say.end\"><Action>yuki.wait(9)</Action></Task>\n"
               "<Task name=\"never\"><Action name=\"say\">yuki.speak(\"Hello there.\")</Action>"
               "</Task>\n"
               "<Task name=\"after\" "
               "startOn=\"say[2].begin\"><Action>yuki.wait(1)</Action></Task>\n"
            << QStringList{QStringLiteral("9:27 unreachable-event"),
                           QStringLiteral("10:13 unstarted-task"),
                           QStringLiteral("11:29 unreachable-event")}
            << "'say[2].begin' never happens, so this startOn never fires: 'say' is in task "
               "'never', which nothing starts";
        QTest::newRow("task started only by a task that never starts")
            << "startImmediately=\"main\""
            << "<Task name=\"main\"><Action>yuki.wait(1)</Action></Task>\n"
               "<Task name=\"a\"><Action>scene.startTask(\"b\")</Action></Task>\n"
               "<Task name=\"b\"><Action name=\"w\">yuki.wait(1)</Action></Task>\n"
               "<Task name=\"c\" startOn=\"w.end\"><Action>yuki.wait(1)</Action></Task>\n"
            << QStringList{QStringLiteral("10:13 unstarted-task"),
                           QStringLiteral("12:25 unreachable-event")}
            << "'w.end' never happens, so this startOn never fires: 'w' is in task 'b', which "
               "never starts";
        QTest::newRow("task that starts only on its own end")
            << "startImmediately=\"main\""
            << "<Task name=\"main\"><Action>yuki.wait(1)</Action></Task>\n"
               "<Task name=\"loop\" startOn=\"loop.end\"><Action>yuki.wait(1)</Action></Task>\n"
            << QStringList{QStringLiteral("10:28 unreachable-event")}
            << "'loop.end' never happens, so this startOn never fires: task 'loop' never starts "
               "(what would start it never happens)";
        QTest::newRow("action waiting for a startOn that never happens")
            << "startImmediately=\"main\""
            << "<Task name=\"main\"><Parallel><Action>yuki.wait(1)</Action>\n"
               "<Action name=\"late\" startOn=\"off.end\">yuki.wait(1)</Action></Parallel>"
               "</Task>\n"
               "<Task name=\"off\"><Action>yuki.wait(1)</Action></Task>\n"
               "<Task name=\"next\" startOn=\"late.end\"><Action>yuki.wait(1)</Action></Task>\n"
            << QStringList{QStringLiteral("10:30 unreachable-event"),
                           QStringLiteral("11:13 unstarted-task"),
                           QStringLiteral("12:28 unreachable-event")}
            << "'late.end' never happens, so this startOn never fires: 'late' waits for a "
               "startOn that never happens";
    }

    void unreachableEvent()
    {
        QFETCH(QString, attributes);
        QFETCH(QString, body);
        QFETCH(QStringList, expected);
        QFETCH(QString, message);
        const CheckResult r = checkText(scriptWith(attributes, body), QStringLiteral("t.mpml3d"));
        QCOMPARE(r.count(Severity::Error), 0);
        QCOMPARE(reachDiagnostics(r), expected);
        const Diagnostic *last = nullptr;
        for (const Diagnostic &d : r.diagnostics)
            if (d.code == u"unreachable-event") last = &d;
        QVERIFY(last);
        QVERIFY2(last->message.contains(message), qPrintable(last->message));
    }

    // The warning of an action in another task names that task in a note at its name.
    void unreachableEventPointsAtTheTask()
    {
        const CheckResult r =
            checkText(scriptWith(QStringLiteral("startImmediately=\"main\""),
                                 QStringLiteral(
                                     "<Task name=\"main\" startOn=\"x.begin\"><Action>yuki.wait(1)"
                                     "</Action></Task>\n"
                                     "<Task name=\"never\"><Action name=\"x\">yuki.wait(1)</Action>"
                                     "</Task>\n")),
                      QStringLiteral("t.mpml3d"));
        const Diagnostic *d = find(r, QStringLiteral("unreachable-event"));
        QVERIFY(d);
        QCOMPARE(d->range.start.line, 9);
        QCOMPARE(d->range.start.column, 28);
        QCOMPARE(d->related.size(), qsizetype(1));
        QCOMPARE(d->related.front().range.start.line, 10);
        QCOMPARE(d->related.front().range.start.column, 13);
        QCOMPARE(d->related.front().message, QStringLiteral("task 'never'"));
    }

    // A word beyond what the utterance has is already an error, not one of these warnings.
    void wordBeyondTheUtteranceIsAnError()
    {
        const CheckResult r = checkText(
            scriptWith(QStringLiteral("startImmediately=\"main\""),
                       QStringLiteral("<Task name=\"main\"><Parallel><Action name=\"q\">yuki.speak("
                                      "\"one two three\")</Action>\n<Action startOn=\"q[4].begin\">"
                                      "yuki.wait(1)</Action></Parallel></Task>\n")),
            QStringLiteral("t.mpml3d"));
        QCOMPARE(reachDiagnostics(r), QStringList());
        const Diagnostic *d = find(r, QStringLiteral("invalid-subaction"));
        QVERIFY(d);
        QCOMPARE(d->severity, Severity::Error);
        QCOMPARE(d->range.start.line, 10);
        QCOMPARE(d->range.start.column, 20);
    }
};

QTEST_GUILESS_MAIN(TestReach)
#include "tst_reach.moc"
