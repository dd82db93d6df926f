// The languages inside MPML3D's XML: commands, triggers, conditions, sync references.
#include "mpml/registry.h"
#include "mpml/script.h"
#include "speech/words.h"

#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::script;

namespace {

QString slice(QStringView text, Span s)
{
    return text.sliced(s.begin, s.end - s.begin).toString();
}

/// Renders an expression tree fully parenthesized, to check precedence.
QString render(const ExprTree &t, int i)
{
    const Expr &e = t.node(i);
    switch (e.op) {
    case Expr::Op::Literal:
        return e.literal.display();
    case Expr::Op::State:
        return QStringLiteral("%1.%2").arg(e.entity, e.state);
    case Expr::Op::Not:
        return QStringLiteral("!") + render(t, e.lhs);
    case Expr::Op::Neg:
        return QStringLiteral("-") + render(t, e.lhs);
    default:
        return QStringLiteral("(%1 %2 %3)").arg(render(t, e.lhs), opSymbol(e.op), render(t, e.rhs));
    }
}

} // namespace

class TestScript : public QObject
{
    Q_OBJECT

private slots:
    void command();
    void commandNamedArguments();
    void commandErrors_data();
    void commandErrors();
    void trigger();
    void triggerErrors();
    void conditionPrecedence_data();
    void conditionPrecedence();
    void conditionErrorPosition();
    void eventRefs();
    void eventRefErrors_data();
    void eventRefErrors();
    void utteranceWords();
    void typographicQuotesInsideStringsAreText();
    void numbersOutOfRangeAreErrors_data();
    void numbersOutOfRangeAreErrors();
    void digitsOfOtherScriptsAreErrors_data();
    void digitsOfOtherScriptsAreErrors();
    void longNumbersReadExactly();
};

void TestScript::command()
{
    const QString text = QStringLiteral("  yuki.setStateParameter(\"arousal\", -0.9, 2e0); ");
    const auto p = parseCommand(text);
    QVERIFY(p.value);
    QVERIFY(p.problems.isEmpty());
    const Command &c = *p.value;
    QCOMPARE(c.entity, QStringLiteral("yuki"));
    QCOMPARE(c.name, QStringLiteral("setStateParameter"));
    QCOMPARE(c.args.size(), 3);
    QCOMPARE(c.args[0].value.kind, Value::Kind::String);
    QCOMPARE(c.args[0].value.text, QStringLiteral("arousal"));
    QCOMPARE(c.args[1].value.number, -0.9);
    QCOMPARE(slice(text, c.args[1].value.span), QStringLiteral("-0.9"));
    QCOMPARE(c.args[2].value.number, 2.0);
    QCOMPARE(slice(text, c.span), QStringLiteral("yuki.setStateParameter(\"arousal\", -0.9, 2e0)"));
}

void TestScript::commandNamedArguments()
{
    const QString text = QStringLiteral("yuki.gesture('beat', speed=0.8, repeat=true, target=ken)");
    const auto p = parseCommand(text);
    QVERIFY(p.value);
    const Command &c = *p.value;
    QCOMPARE(c.args.size(), 4);
    QCOMPARE(c.args[0].name, QString());
    QCOMPARE(c.args[0].value.text, QStringLiteral("beat"));
    QCOMPARE(c.args[1].name, QStringLiteral("speed"));
    QCOMPARE(slice(text, c.args[1].nameSpan), QStringLiteral("speed"));
    QCOMPARE(c.args[2].value.kind, Value::Kind::Bool);
    QVERIFY(c.args[2].value.boolean);
    QCOMPARE(c.args[3].value.kind, Value::Kind::Identifier);
    QCOMPARE(c.args[3].value.text, QStringLiteral("ken"));
}

void TestScript::commandErrors_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("code");
    QTest::addColumn<int>("at"); // index of the first problem
    QTest::newRow("empty") << QStringLiteral("   ") << QStringLiteral("empty-action") << 0;
    QTest::newRow("no dot") << QStringLiteral("yuki speak(\"x\")") << QStringLiteral("syntax") << 5;
    QTest::newRow("no paren") << QStringLiteral("yuki.speak \"x\"") << QStringLiteral("syntax")
                              << 11;
    QTest::newRow("unterminated") << QStringLiteral("yuki.speak(\"hello)")
                                  << QStringLiteral("unterminated-string") << 11;
    QTest::newRow("missing close")
        << QStringLiteral("yuki.speak(\"x\"") << QStringLiteral("syntax") << 14;
    QTest::newRow("two commands") << QStringLiteral("yuki.speak(\"a\") ken.speak(\"b\")")
                                  << QStringLiteral("syntax") << 16;
    QTest::newRow("positional after named")
        << QStringLiteral("yuki.gesture(speed=1, \"beat\")") << QStringLiteral("syntax") << 22;
    QTest::newRow("typographic") << QStringLiteral("yuki.speak(“x”)")
                                 << QStringLiteral("typographic-quote") << 11;
    QTest::newRow("bad number") << QStringLiteral("yuki.wait(2s)") << QStringLiteral("syntax")
                                << 10;
    QTest::newRow("stray char") << QStringLiteral("yuki.wait(#)") << QStringLiteral("syntax") << 10;
}

void TestScript::commandErrors()
{
    QFETCH(QString, text);
    QFETCH(QString, code);
    QFETCH(int, at);
    const auto p = parseCommand(text);
    QVERIFY(!p.problems.isEmpty());
    QCOMPARE(p.problems.first().code, code);
    QCOMPARE(p.problems.first().span.begin, qsizetype(at));
}

void TestScript::trigger()
{
    const auto e = parseTrigger(QStringLiteral(" onEvent(yuki, \"saysWord\", \"tomorrow\") "));
    QVERIFY(e.value);
    QCOMPARE(e.value->kind, Trigger::Kind::OnEvent);
    QCOMPARE(e.value->entity.text, QStringLiteral("yuki"));
    QCOMPARE(e.value->state.text, QStringLiteral("saysWord"));
    QCOMPARE(e.value->value.text, QStringLiteral("tomorrow"));
    const auto c = parseTrigger(QStringLiteral("onChange(user, \"attention\")"));
    QVERIFY(c.value);
    QCOMPARE(c.value->kind, Trigger::Kind::OnChange);
    const auto none = parseTrigger(QStringLiteral("  \n "));
    QVERIFY(!none.value);
    QVERIFY(none.problems.isEmpty());
}

void TestScript::triggerErrors()
{
    const auto a = parseTrigger(QStringLiteral("onEvent(yuki, \"saysWord\")"));
    QVERIFY(!a.value);
    QCOMPARE(a.problems.first().code, QStringLiteral("wrong-arguments"));
    const auto b = parseTrigger(QStringLiteral("onevent(yuki, \"saysWord\", \"x\")"));
    QCOMPARE(b.problems.first().code, QStringLiteral("unknown-trigger"));
}

void TestScript::conditionPrecedence_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("tree");
    QTest::newRow("and over or") << QStringLiteral("a.x > 1 || b.y < 2 && c.z == 3")
                                 << QStringLiteral("((a.x > 1) || ((b.y < 2) && (c.z == 3)))");
    QTest::newRow("words") << QStringLiteral("not yuki.bored and user.attention >= 0.5 or false")
                           << QStringLiteral("((!yuki.bored && (user.attention >= 0.5)) || false)");
    QTest::newRow("arithmetic") << QStringLiteral("1 + 2 * -a.b - 4 / 2 % 3 != 0")
                                << QStringLiteral("(((1 + (2 * -a.b)) - ((4 / 2) % 3)) != 0)");
    QTest::newRow("parens") << QStringLiteral("(a.x + 1) * 2 == 'two'")
                            << QStringLiteral("(((a.x + 1) * 2) == \"two\")");
}

void TestScript::conditionPrecedence()
{
    QFETCH(QString, text);
    QFETCH(QString, tree);
    const auto p = parseCondition(text);
    QVERIFY2(p.value, p.problems.isEmpty() ? "" : qPrintable(p.problems.first().message));
    QCOMPARE(render(*p.value, p.value->root), tree);
}

void TestScript::conditionErrorPosition()
{
    const QString text = QStringLiteral("user.attention < 0.3 && (yuki.mood = 'x')");
    const auto p = parseCondition(text);
    QVERIFY(!p.value);
    QCOMPARE(p.problems.size(), 1);
    QCOMPARE(p.problems.first().span.begin, text.indexOf(u'='));
    const auto q = parseCondition(QStringLiteral("user.attention <"));
    QCOMPARE(q.problems.first().span.begin, qsizetype(16));
}

void TestScript::eventRefs()
{
    const QString text = QStringLiteral("q[4].begin, g[stroke].end , intro.end,perception");
    const auto p = parseEventRefs(text);
    QVERIFY(p.value);
    const EventRefs &r = *p.value;
    QCOMPARE(r.size(), size_t(4));
    QCOMPARE(r[0].name, QStringLiteral("q"));
    QVERIFY(r[0].isNumericIndex());
    QCOMPARE(r[0].numericIndex(), 4);
    QCOMPARE(r[0].point, EventRef::Point::Begin);
    QCOMPARE(slice(text, r[0].span), QStringLiteral("q[4].begin"));
    QCOMPARE(r[1].index, QStringLiteral("stroke"));
    QVERIFY(!r[1].isNumericIndex());
    QCOMPARE(r[1].point, EventRef::Point::End);
    QCOMPARE(slice(text, r[1].indexSpan), QStringLiteral("stroke"));
    QVERIFY(!r[2].hasIndex());
    QCOMPARE(r[3].point, EventRef::Point::None);
}

void TestScript::eventRefErrors_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("message");
    QTest::newRow("start") << QStringLiteral("q.start") << QStringLiteral("did you mean 'begin'");
    QTest::newRow("no point") << QStringLiteral("q[2]") << QStringLiteral("q[2].begin");
    QTest::newRow("empty") << QStringLiteral("") << QStringLiteral("no event");
    QTest::newRow("trailing comma") << QStringLiteral("a.end,") << QStringLiteral("after ','");
}

void TestScript::eventRefErrors()
{
    QFETCH(QString, text);
    QFETCH(QString, message);
    const auto p = parseEventRefs(text);
    QVERIFY(!p.value);
    QVERIFY2(p.problems.first().message.contains(message), qPrintable(p.problems.first().message));
}

void TestScript::utteranceWords()
{
    const QString text = QStringLiteral("Now what do you think, ken?");
    const auto words = speech::utteranceWords(text);
    QCOMPARE(words.size(), 6);
    QCOMPARE(text.mid(words[3].first, words[3].second - words[3].first), QStringLiteral("you"));
    QCOMPARE(speech::utteranceWords(QStringLiteral(" - ... ")).size(), 0);
    QCOMPARE(speech::utteranceWords(QStringLiteral("Let's go - now!")).size(), 3);
}

void TestScript::typographicQuotesInsideStringsAreText()
{
    const auto p = parseCommand(QStringLiteral("yuki.speak(\"Let’s say “hi”\")"));
    QVERIFY(p.value);
    QVERIFY(p.problems.isEmpty());
    QCOMPARE(p.value->args[0].value.text, QStringLiteral("Let’s say “hi”"));
}

void TestScript::numbersOutOfRangeAreErrors_data()
{
    QTest::addColumn<QString>("number");
    QTest::newRow("1e999") << QStringLiteral("1e999");
    QTest::newRow("1E400") << QStringLiteral("1E400");
    QTest::newRow("1e+309") << QStringLiteral("1e+309");
    QTest::newRow("2e308") << QStringLiteral("2e308");
    QTest::newRow("1e-999") << QStringLiteral("1e-999");
    QTest::newRow("400 digits") << QStringLiteral("1") + QString(400, u'0');
    QTest::newRow("fraction e999") << QStringLiteral(".5e999");
}

void TestScript::numbersOutOfRangeAreErrors()
{
    // In a command, a condition and an input line alike: an error at the number, never 0.
    QFETCH(QString, number);
    const QString command = QStringLiteral("yuki.wait(") + number + u')';
    const auto c = parseCommand(command);
    QVERIFY(!c.value);
    QCOMPARE(c.problems.size(), 1);
    QCOMPARE(c.problems[0].code, QStringLiteral("number-range"));
    QCOMPARE(slice(command, c.problems[0].span), number);
    QVERIFY2(c.problems[0].message.contains(QStringLiteral("out of range")),
             qPrintable(c.problems[0].message));
    const QString condition = QStringLiteral("user.attention < -") + number;
    const auto e = parseCondition(condition);
    QVERIFY(!e.problems.isEmpty());
    QCOMPARE(e.problems[0].code, QStringLiteral("number-range"));
    QCOMPARE(slice(condition, e.problems[0].span), number);
    const QString line = number + QStringLiteral(" user.attention 0.5");
    const auto l = parseInputLine(line);
    QVERIFY(!l.value);
    QCOMPARE(l.problems[0].code, QStringLiteral("number-range"));
    QCOMPARE(l.problems[0].span.begin, 0);
    // The largest and the smallest doubles still read.
    QCOMPARE(parseCommand(u"yuki.wait(1.7976931348623157e308)").value->args[0].value.number,
             1.7976931348623157e308);
    QCOMPARE(parseCommand(u"yuki.wait(4.9e-324)").value->args[0].value.number, 4.9e-324);
}

void TestScript::digitsOfOtherScriptsAreErrors_data()
{
    QTest::addColumn<QString>("number");
    QTest::addColumn<QString>("ascii");
    QTest::newRow("Arabic-Indic") << QStringLiteral("\u0663") << QStringLiteral("3");
    QTest::newRow("Arabic-Indic fraction")
        << QStringLiteral("\u0661.\u0665") << QStringLiteral("1.5");
    QTest::newRow("Extended Arabic-Indic") << QStringLiteral("\u06F7") << QStringLiteral("7");
    QTest::newRow("Devanagari") << QStringLiteral("\u0968") << QStringLiteral("2");
    QTest::newRow("fullwidth") << QStringLiteral("\uFF13\uFF10") << QStringLiteral("30");
    QTest::newRow("mixed") << QStringLiteral("1\uFF10") << QStringLiteral("10");
    QTest::newRow("exponent") << QStringLiteral("1e\u0662") << QStringLiteral("1e2");
}

void TestScript::digitsOfOtherScriptsAreErrors()
{
    QFETCH(QString, number);
    QFETCH(QString, ascii);
    for (const QString &text : {QStringLiteral("yuki.wait(") + number + u')',
                                QStringLiteral("user.attention < ") + number,
                                number + QStringLiteral(" user.attention 0.5")}) {
        QList<Problem> problems = text.startsWith(u"yuki")   ? parseCommand(text).problems
                                  : text.startsWith(u"user") ? parseCondition(text).problems
                                                             : parseInputLine(text).problems;
        QVERIFY2(!problems.isEmpty(), qPrintable(text));
        QCOMPARE(problems[0].code, QStringLiteral("number-digits"));
        QCOMPARE(slice(text, problems[0].span), number);
        QCOMPARE(problems[0].replacement, std::optional<QString>(ascii));
        QVERIFY2(problems[0].message.contains(QStringLiteral("0-9")),
                 qPrintable(problems[0].message));
    }
}

void TestScript::longNumbersReadExactly()
{
    // More digits than a fast path's buffer: still the exact value.
    const QString tiny = QStringLiteral("0.") + QString(79, u'0') + u'1';
    QCOMPARE(parseCommand(QStringLiteral("yuki.wait(") + tiny + u')').value->args[0].value.number,
             1e-80);
    const QString big = QStringLiteral("1") + QString(80, u'0');
    QCOMPARE(parseCommand(QStringLiteral("yuki.wait(") + big + u')').value->args[0].value.number,
             1e80);
}

QTEST_GUILESS_MAIN(TestScript)
#include "tst_script.moc"
