// Simulated user input files: parsing, positions of mistakes, and checks against a script.
#include "mpml/parser.h"
#include "player/inputscript.h"

#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <sys/stat.h>

using namespace mpml3d;
using player::InputScript;
using player::InputValue;

class TestInput : public QObject
{
    Q_OBJECT

private slots:
    void parsesTimedChanges();
    void sortsByTimeKeepingOrder();
    void mistakesArePositioned_data();
    void mistakesArePositioned();
    void checksAgainstTheScript();
    void endlessFilesAreRefused_data();
    void endlessFilesAreRefused();
};

void TestInput::parsesTimedChanges()
{
    const QString text = QStringLiteral("# simulated input\n"
                                        "2.5 user.saysWord \"tomorrow\"\n"
                                        "\n"
                                        "3.0   user.attention 0.2   # looks away\n"
                                        "4 user.emotion happy\r\n"
                                        "5 user.interested true\n"
                                        "6 user.saysWord \"a # is not a comment here\"\n");
    const InputScript s = InputScript::parse(text, QStringLiteral("in.txt"));
    QVERIFY2(s.diagnostics.isEmpty(), qPrintable(formatDiagnosticsText(s.fileName, s.diagnostics)));
    QCOMPARE(s.events.size(), size_t(5));
    QCOMPARE(s.events[0].time, 2.5);
    QCOMPARE(s.events[0].entity, QStringLiteral("user"));
    QCOMPARE(s.events[0].state, QStringLiteral("saysWord"));
    QCOMPARE(s.events[0].value,
             (InputValue{InputValue::Type::String, 0, false, QStringLiteral("tomorrow")}));
    QCOMPARE(s.events[0].line, 2);
    QCOMPARE(s.events[1].value.type, InputValue::Type::Number);
    QCOMPARE(s.events[1].value.number, 0.2);
    QCOMPARE(s.events[1].range.start.column, 1);
    QCOMPARE(s.events[1].range.end.column, 25); // ends after "0.2": the comment is not part of it
    QCOMPARE(s.events[2].value.text, QStringLiteral("happy"));
    QCOMPARE(s.events[3].value.type, InputValue::Type::Bool);
    QVERIFY(s.events[3].value.boolean);
    QCOMPARE(s.events[4].value.text, QStringLiteral("a # is not a comment here"));
}

void TestInput::sortsByTimeKeepingOrder()
{
    const InputScript s = InputScript::parse(QStringLiteral("3 user.saysWord one\n"
                                                            "1 user.saysWord two\n"
                                                            "3 user.saysWord three\n"),
                                             QStringLiteral("in.txt"));
    QCOMPARE(s.events.size(), size_t(3));
    QCOMPARE(s.events[0].value.text, QStringLiteral("two"));
    QCOMPARE(s.events[1].value.text, QStringLiteral("one"));
    QCOMPARE(s.events[2].value.text, QStringLiteral("three"));
}

void TestInput::mistakesArePositioned_data()
{
    QTest::addColumn<QString>("line");
    QTest::addColumn<int>("column");
    QTest::addColumn<QString>("message");
    QTest::newRow("no time") << QStringLiteral("user.attention 0.2") << 1 << QStringLiteral("time");
    QTest::newRow("negative") << QStringLiteral("-1 user.attention 0.2") << 1
                              << QStringLiteral("0 or more");
    QTest::newRow("no dot") << QStringLiteral("1 user attention 0.2") << 8 << QStringLiteral("'.'");
    QTest::newRow("no value") << QStringLiteral("1 user.attention") << 17
                              << QStringLiteral("new value");
    QTest::newRow("two values") << QStringLiteral("1 user.attention 0.2 0.3") << 22
                                << QStringLiteral("one change per line");
    QTest::newRow("unterminated") << QStringLiteral("1 user.saysWord \"yes") << 17
                                  << QStringLiteral("closing");
    QTest::newRow("typographic") << QStringLiteral("1 user.saysWord “yes”") << 17
                                 << QStringLiteral("typographic");
    // Numbers that a double cannot hold, and digits of other scripts, are errors where
    // they are written (they used to read as 0).
    QTest::newRow("time 1e999") << QStringLiteral("1e999 user.attention 0.2") << 1
                                << QStringLiteral("out of range");
    QTest::newRow("value 1e999") << QStringLiteral("1 user.attention 1e999") << 18
                                 << QStringLiteral("out of range");
    QTest::newRow("value -1e400") << QStringLiteral("1 user.attention -1e400") << 19
                                  << QStringLiteral("out of range");
    QTest::newRow("value 1e-400") << QStringLiteral("1  user.attention 1e-400") << 19
                                  << QStringLiteral("out of range");
    QTest::newRow("Arabic-Indic time")
        << QStringLiteral("\u0663 user.attention 0.2") << 1 << QStringLiteral("0-9");
    QTest::newRow("fullwidth value")
        << QStringLiteral("1 user.attention \uFF10.\uFF15") << 18 << QStringLiteral("0-9");
    QTest::newRow("control character")
        << QStringLiteral("1 user.attention \u0001") << 18 << QStringLiteral("U+0001");
}

void TestInput::mistakesArePositioned()
{
    QFETCH(QString, line);
    QFETCH(int, column);
    QFETCH(QString, message);
    const InputScript s = InputScript::parse(QStringLiteral("# first line\n") + line + u'\n',
                                             QStringLiteral("in.txt"));
    QVERIFY(!s.diagnostics.isEmpty());
    const Diagnostic &d = s.diagnostics.first();
    QCOMPARE(d.range.start.line, 2);
    QCOMPARE(d.range.start.column, column);
    QVERIFY2(d.message.contains(message), qPrintable(d.message));
}

void TestInput::checksAgainstTheScript()
{
    const auto doc = Parser().parseText(
        QStringLiteral("<MPML3D><Head><Entities>"
                       "<Entity type=\"user\" name=\"user\">"
                       "<StateParameter name=\"patience\" type=\"int\" value=\"2\"/></Entity>"
                       "<Entity type=\"human\" name=\"yuki\"/>"
                       "</Entities></Head></MPML3D>"),
        QStringLiteral("s.mpml3d"));
    const InputScript s = InputScript::parse(QStringLiteral("1 user.attention 0.5\n"
                                                            "2 usr.attention 0.5\n"
                                                            "3 user.atention 0.5\n"
                                                            "4 user.attention high\n"
                                                            "5 user.patience 1.5\n"
                                                            "6 user.patience 3\n"
                                                            "7 yuki.saysWord hello\n"),
                                             QStringLiteral("in.txt"));
    QVERIFY(s.diagnostics.isEmpty());
    const Diagnostics d = s.check(*doc);
    QCOMPARE(d.size(), 4);
    // Each at the part that is wrong: the entity, the state or the value.
    QCOMPARE(d[0].range.start.line, 2);
    QCOMPARE(d[0].range.start.column, 3);
    QCOMPARE(d[0].range.end.column, 6);
    QCOMPARE(d[1].range.start.column, 8);
    QCOMPARE(d[1].range.end.column, 16);
    QCOMPARE(d[2].range.start.column, 18);
    QCOMPARE(d[3].range.start.column, 17);
    QVERIFY2(d[0].message.contains(QStringLiteral("did you mean 'user'")),
             qPrintable(d[0].message));
    QCOMPARE(d[1].code, QStringLiteral("unknown-state"));
    QVERIFY(d[1].message.contains(QStringLiteral("did you mean 'attention'")));
    QCOMPARE(d[2].code, QStringLiteral("type-mismatch"));
    QCOMPARE(d[2].range.start.line, 4);
    QCOMPARE(d[3].range.start.line, 5);
}

void TestInput::endlessFilesAreRefused_data()
{
    QTest::addColumn<bool>("fifo");
    QTest::newRow("symlink to /dev/zero") << false;
    QTest::newRow("FIFO fed without end") << true;
}

void TestInput::endlessFilesAreRefused()
{
    // size() says 0 for both; reading stops at the limit and one byte more.
    QFETCH(bool, fifo);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("in.txt"));
    QProcess writer;
    if (fifo) {
        QVERIFY(::mkfifo(QFile::encodeName(path).constData(), 0600) == 0);
        writer.start(
            QStringLiteral("/bin/sh"),
            {QStringLiteral("-c"), QStringLiteral("yes '1 user.attention 0.5' > \"$0\""), path});
        QVERIFY(writer.waitForStarted(30000));
    } else {
        QVERIFY(QFile::link(QStringLiteral("/dev/zero"), path));
    }
    const InputScript s = InputScript::parseFile(path);
    if (fifo) {
        writer.kill();
        writer.waitForFinished(30000);
    }
    QCOMPARE(s.events.size(), size_t(0));
    QCOMPARE(s.diagnostics.size(), 1);
    QCOMPARE(s.diagnostics[0].code, QStringLiteral("too-large"));
    QVERIFY2(s.diagnostics[0].message.contains(QStringLiteral("does not end")),
             qPrintable(s.diagnostics[0].message));
}

QTEST_GUILESS_MAIN(TestInput)
#include "tst_input.moc"
