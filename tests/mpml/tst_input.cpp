// Simulated user input files: parsing, positions of mistakes, and checks against a script.
#include "mpml/parser.h"
#include "player/inputscript.h"

#include <QtTest>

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
    QCOMPARE(d[0].range.start.line, 2);
    QVERIFY2(d[0].message.contains(QStringLiteral("did you mean 'user'")),
             qPrintable(d[0].message));
    QCOMPARE(d[1].code, QStringLiteral("unknown-state"));
    QVERIFY(d[1].message.contains(QStringLiteral("did you mean 'attention'")));
    QCOMPARE(d[2].code, QStringLiteral("type-mismatch"));
    QCOMPARE(d[2].range.start.line, 4);
    QCOMPARE(d[3].range.start.line, 5);
}

QTEST_GUILESS_MAIN(TestInput)
#include "tst_input.moc"
