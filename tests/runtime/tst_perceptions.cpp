// Entity states and perceptions: what fires when simulated user input changes a state.
#include "entities/statestore.h"
#include "mpml/parser.h"
#include "mpml/validator.h"
#include "player/inputscript.h"
#include "plot/perceptions.h"

#include <QtTest>

using namespace mpml3d;

namespace {

const QString kScript = QStringLiteral(R"XML(<MPML3D>
  <Head><Entities>
    <Entity type="human" name="yuki">
      <StateParameter name="extraversion" type="float" value="0.8"/>
      <StateParameter name="patience" type="int" value="2"/>
      <StateParameter name="mood" type="string" value="calm"/>
    </Entity>
    <Entity type="user" name="user"/>
  </Entities></Head>
  <Body>
    <Perception name="saysTomorrow"> onEvent(user, "saysWord", "tomorrow") </Perception>
    <Perception name="saysYesWhenExtravert" condition="yuki.extraversion > 0.5"> onEvent(user, "saysWord", "yes") </Perception>
    <Perception name="emotionChanged"> onChange(user, "emotion") </Perception>
    <Perception name="drifts" condition="user.attention &lt; 0.3 and yuki.patience > 0"/>
    <Perception name="moody" condition="yuki.mood == 'grumpy' or not (yuki.patience >= 1)"/>
  </Body>
</MPML3D>)XML");

struct World
{
    std::shared_ptr<const Document> doc;
    std::unique_ptr<StateStore> states;
    std::unique_ptr<plot::Perceptions> perceptions;
    QStringList fired;

    explicit World(const QString &text = kScript)
    {
        const CheckResult r = checkText(text, QStringLiteral("p.mpml3d"));
        if (hasErrors(r.diagnostics))
            qFatal("%s",
                   qPrintable(formatDiagnosticsText(QStringLiteral("p.mpml3d"), r.diagnostics)));
        doc = r.document;
        states = std::make_unique<StateStore>(*doc);
        perceptions = std::make_unique<plot::Perceptions>(*doc, *states);
        states->setChangeCallback([this](int slot, const StateValue &old) {
            std::vector<int> f;
            perceptions->stateChanged(slot, old, *states, f);
            for (int p : f)
                fired << perceptions->name(p);
        });
    }
    void set(const char *entity, const char *state, StateValue v, bool event = false)
    {
        const int slot = states->slot(QString::fromUtf8(entity), QString::fromUtf8(state));
        QVERIFY2(slot >= 0, state);
        states->set(slot, std::move(v), event);
    }
    QStringList take()
    {
        QStringList f = fired;
        fired.clear();
        return f;
    }
};

} // namespace

class TestPerceptions : public QObject
{
    Q_OBJECT

private slots:
    void statesStartFromTheScript();
    void onEventFiresOnTheValue();
    void onEventGatedByCondition();
    void onChangeFiresOnAnyChange();
    void conditionFiresOnEdgesOnly();
    void conditionsEvaluate_data();
    void conditionsEvaluate();
    void changesCostOnlyTheirReaders();
    void inputFileDrivesPerceptions();
};

void TestPerceptions::statesStartFromTheScript()
{
    World w;
    const StateStore &s = *w.states;
    QCOMPARE(s.value(s.slot(u"yuki", u"extraversion")).number, 0.8);
    QCOMPARE(s.value(s.slot(u"yuki", u"patience")).type, lang::StateType::Int);
    QCOMPARE(s.value(s.slot(u"yuki", u"mood")).text, QStringLiteral("calm"));
    QCOMPARE(s.value(s.slot(u"user", u"attention")).number, 1.0);
    QCOMPARE(s.value(s.slot(u"yuki", u"speaking")).type, lang::StateType::Bool);
    QCOMPARE(s.slot(u"yuki", u"nonsense"), -1);
    // Int slots hold whole numbers; setting the same value is no change.
    const int patience = s.slot(u"yuki", u"patience");
    QVERIFY(w.states->set(patience, StateValue::fromNumber(3.7)));
    QCOMPARE(s.value(patience).number, 3.0);
    QVERIFY(!w.states->set(patience, StateValue::fromNumber(3.2)));
}

void TestPerceptions::onEventFiresOnTheValue()
{
    World w;
    w.set("user", "saysWord", StateValue::fromText(QStringLiteral("maybe")));
    QCOMPARE(w.take(), QStringList());
    w.set("user", "saysWord", StateValue::fromText(QStringLiteral("tomorrow")));
    QCOMPARE(w.take(), QStringList{QStringLiteral("saysTomorrow")});
    // The same word said again is a new event.
    w.set("user", "saysWord", StateValue::fromText(QStringLiteral("tomorrow")), true);
    QCOMPARE(w.take(), QStringList{QStringLiteral("saysTomorrow")});
}

void TestPerceptions::onEventGatedByCondition()
{
    World w;
    w.set("user", "saysWord", StateValue::fromText(QStringLiteral("yes")));
    QCOMPARE(w.take(), QStringList{QStringLiteral("saysYesWhenExtravert")});
    w.set("yuki", "extraversion", StateValue::fromNumber(0.2));
    QCOMPARE(w.take(), QStringList()); // the condition alone is not the trigger
    w.set("user", "saysWord", StateValue::fromText(QStringLiteral("no")));
    w.set("user", "saysWord", StateValue::fromText(QStringLiteral("yes")));
    QCOMPARE(w.take(), QStringList());
}

void TestPerceptions::onChangeFiresOnAnyChange()
{
    World w;
    w.set("user", "emotion", StateValue::fromText(QStringLiteral("happy")));
    w.set("user", "emotion", StateValue::fromText(QStringLiteral("happy"))); // no change
    w.set("user", "emotion", StateValue::fromText(QStringLiteral("bored")));
    QCOMPARE(w.take(),
             (QStringList{QStringLiteral("emotionChanged"), QStringLiteral("emotionChanged")}));
}

void TestPerceptions::conditionFiresOnEdgesOnly()
{
    World w;
    for (double a : {0.5, 0.35, 0.25, 0.2, 0.1})
        w.set("user", "attention", StateValue::fromNumber(a));
    QCOMPARE(w.take(), QStringList{QStringLiteral("drifts")}); // once, at 0.25
    w.set("user", "attention", StateValue::fromNumber(0.6));
    w.set("user", "attention", StateValue::fromNumber(0.1));
    QCOMPARE(w.take(), QStringList{QStringLiteral("drifts")});
    // The other state it reads counts too: patience 0 makes it false, 1 true again.
    w.set("yuki", "patience", StateValue::fromNumber(0));
    QCOMPARE(w.take(), QStringList{QStringLiteral("moody")}); // not (patience >= 1)
    w.set("yuki", "patience", StateValue::fromNumber(1));
    QCOMPARE(w.take(), QStringList{QStringLiteral("drifts")});
}

void TestPerceptions::conditionsEvaluate_data()
{
    QTest::addColumn<QString>("condition");
    QTest::addColumn<bool>("expected");
    QTest::newRow("arithmetic") << QStringLiteral("yuki.patience * 2 + 1 == 5") << true;
    QTest::newRow("division") << QStringLiteral("yuki.extraversion / 2 < 0.5") << true;
    QTest::newRow("modulo") << QStringLiteral("7 % yuki.patience == 1") << true;
    QTest::newRow("strings") << QStringLiteral("yuki.mood != 'grumpy' and yuki.mood == \"calm\"")
                             << true;
    QTest::newRow("not") << QStringLiteral("not yuki.speaking") << true;
    QTest::newRow("precedence") << QStringLiteral("false and true or true") << true;
    QTest::newRow("false") << QStringLiteral("-yuki.patience > 0") << false;
}

void TestPerceptions::conditionsEvaluate()
{
    QFETCH(QString, condition);
    QFETCH(bool, expected);
    World w;
    const auto parsed = script::parseCondition(condition);
    QVERIFY(parsed.value);
    const plot::Condition c = plot::Condition::compile(*parsed.value, *w.states);
    QCOMPARE(c.holds(*w.states), expected);
}

void TestPerceptions::changesCostOnlyTheirReaders()
{
    QString body;
    for (int i = 0; i < 100; ++i)
        body +=
            QStringLiteral(
                "<Perception name=\"w%1\"> onEvent(user, \"saysWord\", \"w%1\") </Perception>\n")
                .arg(i);
    body += QStringLiteral("<Perception name=\"a\" condition=\"user.attention &lt; 0.3 and "
                           "user.emotion == 'sad'\"/>\n");
    World w(QStringLiteral(
                "<MPML3D><Head><Entities><Entity type=\"user\" name=\"user\"/></Entities></Head>"
                "<Body>%1</Body></MPML3D>")
                .arg(body));
    const StateStore &s = *w.states;
    QCOMPARE(w.perceptions->readerCount(s.slot(u"user", u"saysWord")), 100);
    QCOMPARE(w.perceptions->readerCount(s.slot(u"user", u"attention")), 1);
    QCOMPARE(w.perceptions->readerCount(s.slot(u"user", u"emotion")), 1);
    QCOMPARE(w.perceptions->readerCount(s.slot(u"user", u"gazeAt")), 0);
    w.set("user", "saysWord", StateValue::fromText(QStringLiteral("w42")));
    QCOMPARE(w.take(), QStringList{QStringLiteral("w42")});
}

void TestPerceptions::inputFileDrivesPerceptions()
{
    World w;
    const player::InputScript input =
        player::InputScript::parse(QStringLiteral("1.0 user.saysWord \"yes\"\n"
                                                  "2.0 user.saysWord tomorrow\n"
                                                  "2.5 user.saysWord tomorrow\n"
                                                  "3.0 user.attention 0.2\n"
                                                  "4.0 user.emotion sad\n"),
                                   QStringLiteral("in.txt"));
    QVERIFY(input.diagnostics.isEmpty());
    QVERIFY(input.check(*w.doc).isEmpty());
    QStringList timeline;
    for (const player::InputEvent &e : input.events) {
        const int slot = w.states->slot(e.entity, e.state);
        StateValue v = e.value.type == player::InputValue::Type::Number
                           ? StateValue::fromNumber(e.value.number)
                       : e.value.type == player::InputValue::Type::Bool
                           ? StateValue::fromBool(e.value.boolean)
                           : StateValue::fromText(e.value.text);
        w.states->set(slot, std::move(v), e.state == u"saysWord");
        for (const QString &f : w.take())
            timeline << QStringLiteral("%1 %2").arg(e.time).arg(f);
    }
    QCOMPARE(timeline,
             (QStringList{QStringLiteral("1 saysYesWhenExtravert"),
                          QStringLiteral("2 saysTomorrow"), QStringLiteral("2.5 saysTomorrow"),
                          QStringLiteral("3 drifts"), QStringLiteral("4 emotionChanged")}));
}

QTEST_GUILESS_MAIN(TestPerceptions)
#include "tst_perceptions.moc"
