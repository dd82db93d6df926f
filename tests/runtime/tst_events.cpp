// The player's typed events (events.h) against its JSON trace, for every golden case: the
// typed callbacks come in the order of the trace's lines, name the activities the lines
// name, and carry the values the lines write; the snapshot agrees with the events at every
// step.
#include "goldentraces.h"
#include "speech/synthesizer.h"

#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include <map>
#include <optional>

using namespace mpml3d;
using namespace Qt::Literals::StringLiterals;
using player::Player;

using test::readAll;

namespace {

/// One typed callback as it came, with what its trace line must say. `kind` is the
/// trace's event kind, empty for the events that have no line.
struct Record
{
    QString kind;
    double time = 0;
    QJsonObject expected; ///< fields the line must have, with these values
    QString what;         ///< for messages
};

/// Records every typed callback independently of the trace's formatting (toTrace), and
/// checks what can be checked of each one against the document as it comes.
class TypedRecorder : public player::PlayerObserver
{
public:
    explicit TypedRecorder(const Document &doc) : m_doc(doc) {}

    std::vector<Record> records;
    QStringList errors;
    /// Per activity id, what the events say it does now; per state slot, its value.
    struct Seen
    {
        Player::Snapshot::Phase phase;
        double since;
        bool preempted;
    };
    std::map<int, Seen> activities;
    std::map<int, StateValue> states;
    int links = 0;

    void taskChanged(const player::TaskEvent &e) override
    {
        using S = player::TaskState;
        static const char *const kinds[] = {
            "",         "task.start", "task.preempt", "task.resume", "task.restart",
            "task.end", "task.stop"};
        checkTime(e.time);
        const Element &el = element(e.task, "task");
        if (!el.is(lang::ElementKind::Task) || el.attributeValue(u"name") != e.name)
            errors << QStringLiteral("task event for %1 names element %2").arg(e.name).arg(e.task);
        QJsonObject x{{u"name"_s, e.name}, {u"manager"_s, e.manager}};
        switch (e.state) {
        case S::Running:
        case S::Resumed:
        case S::Restarted:
            x.insert(u"priority"_s, e.priority);
            break;
        case S::Preempted:
            x.insert(u"by"_s, e.byName);
            if (element(e.by, "preempting task").attributeValue(u"name") != e.byName)
                errors << QStringLiteral("preempted by %1: wrong id %2").arg(e.byName).arg(e.by);
            break;
        default:
            break;
        }
        record(kinds[int(e.state)], e.time, x, e.name);
        const auto phase =
            e.state == S::Queued || e.state == S::Preempted ? Player::Snapshot::Phase::Queued
            : e.state == S::Ended || e.state == S::Stopped  ? Player::Snapshot::Phase::Done
                                                            : Player::Snapshot::Phase::Running;
        activities[e.task] = {phase, e.time, e.state == S::Preempted};
    }
    void actionChanged(const player::ActionEvent &e) override
    {
        checkTime(e.time);
        QJsonObject x = action(e.action);
        if (e.state == player::ActionState::Stopped) x.insert(u"stopped"_s, true);
        record(e.state == player::ActionState::Began ? "action.begin" : "action.end", e.time, x,
               e.action.name);
        activities[e.action.id] = {e.state == player::ActionState::Began
                                       ? Player::Snapshot::Phase::Running
                                       : Player::Snapshot::Phase::Done,
                                   e.time, false};
    }
    void subaction(const player::SubactionEvent &e) override
    {
        checkTime(e.time);
        QJsonObject x = action(e.action);
        x.insert(u"index"_s, e.index + 1);
        x.insert(e.word ? u"word"_s : u"phase"_s, e.label);
        if (e.stopped) x.insert(u"stopped"_s, true);
        record(e.begin ? "subaction.begin" : "subaction.end", e.time, x, e.label);
    }
    void linkFired(const player::LinkEvent &e) override
    {
        checkTime(e.time);
        const Element &to = element(e.to, "link target");
        if (!to.spec || !to.spec->activity) errors << QStringLiteral("link to a non-activity");
        const Element &from = element(e.from, "link source");
        if (from.is(lang::ElementKind::Perception) != (e.point == player::LinkEvent::Point::Fires))
            errors << QStringLiteral("link from %1: point does not fit").arg(e.from);
        record("", e.time, {}, QStringLiteral("link"));
        ++links;
    }
    void perceptionFired(const player::PerceptionEvent &e) override
    {
        checkTime(e.time);
        const Element &p = element(e.perception, "perception");
        if (!p.is(lang::ElementKind::Perception) || p.attributeValue(u"name") != e.name)
            errors << QStringLiteral("perception %1: wrong id %2").arg(e.name).arg(e.perception);
        record("perception.fire", e.time, {{u"name"_s, e.name}}, e.name);
    }
    void stateChanged(const player::StateChangeEvent &e) override
    {
        checkTime(e.time);
        if (const auto it = states.find(e.slot); it != states.end() && !(it->second == e.old))
            errors << QStringLiteral("%1.%2: old value %3, but it was %4")
                          .arg(e.entity, e.state, e.old.toJson(), it->second.toJson());
        states[e.slot] = e.value;
        QJsonValue v = e.value.isNumber()                      ? QJsonValue(e.value.number)
                       : e.value.type == lang::StateType::Bool ? QJsonValue(e.value.boolean)
                                                               : QJsonValue(e.value.text);
        record("state.change", e.time,
               {{u"entity"_s, e.entity}, {u"state"_s, e.state}, {u"value"_s, v}}, e.state);
    }
    void speechStarted(const player::SpeechEvent &e) override
    {
        checkTime(e.time);
        if (!e.utterance || e.action.command != u"speak" || e.utterance->words.isEmpty())
            errors << QStringLiteral("speech started without its utterance");
        else
            m_words[e.action.id] = e.utterance->words.size();
        record("", e.time, {}, QStringLiteral("speech"));
    }
    void speechWord(const player::WordEvent &e) override
    {
        checkTime(e.time);
        if (e.index < 0 || e.index >= m_words[e.action])
            errors << QStringLiteral("word %1 outside its utterance").arg(e.word);
        record("speech.word", e.time,
               {{u"entity"_s, e.entity}, {u"index"_s, e.index + 1}, {u"word"_s, e.word}}, e.word);
    }
    void gesture(const player::GestureEvent &e) override
    {
        checkTime(e.time);
        QJsonObject x{{u"entity"_s, e.entity}, {u"gesture"_s, e.gesture}};
        for (const auto &a : e.adverbs) {
            x.insert(a.name, a.value);
            for (const QString &p : a.boundTo)
                x.insert(a.name + u"BoundTo"_s, p);
        }
        if (!e.begin && e.interrupted) x.insert(u"interrupted"_s, true);
        if (e.action >= 0 && !element(e.action, "gesture action").is(lang::ElementKind::Action))
            errors << QStringLiteral("gesture %1 names a non-action").arg(e.gesture);
        record(e.begin ? "gesture.begin" : "gesture.end", e.time, x, e.gesture);
    }
    void transition(const player::TransitionEvent &e) override
    {
        checkTime(e.time);
        if (e.transition && std::abs(e.transition->duration() - e.duration) > 1e-6)
            errors << QStringLiteral("transition's duration differs from the engine's");
        const std::string_view v = anim::variantName(e.variant);
        record("gesture.transition", e.time,
               {{u"entity"_s, e.entity},
                {u"from"_s, e.from},
                {u"to"_s, e.to},
                {u"variant"_s, QString::fromLatin1(v.data(), qsizetype(v.size()))},
                {u"duration"_s, e.duration}},
               e.to);
    }
    void deferred(const player::DeferredEvent &e) override
    {
        checkTime(e.time);
        record("gesture.deferred", e.time,
               {{u"entity"_s, e.entity}, {u"gesture"_s, e.gesture}, {u"phase"_s, e.phase}},
               e.gesture);
    }
    void diagnostic(const player::DiagnosticEvent &e) override
    {
        checkTime(e.time);
        QJsonObject x{{u"message"_s, e.message}};
        if (e.line > 0) x.insert(u"line"_s, e.line);
        record("diag", e.time, x, e.message);
    }

private:
    const Element &element(int id, const char *what)
    {
        static const Element none;
        if (id < 0 || size_t(id) >= m_doc.elements.size()) {
            errors << QStringLiteral("%1: no element %2").arg(QLatin1String(what)).arg(id);
            return none;
        }
        return m_doc.element(id);
    }
    QJsonObject action(const player::ActivityRef &a)
    {
        const Element &el = element(a.id, "action");
        const int line = int(m_doc.range(el.startTag).start.line);
        if (line != a.line || el.attributeValue(u"name") != a.name)
            errors << QStringLiteral("action %1 (line %2) is element %3")
                          .arg(a.name)
                          .arg(a.line)
                          .arg(a.id);
        QJsonObject x{{u"line"_s, line}};
        if (!a.name.isEmpty()) x.insert(u"name"_s, a.name);
        if (el.command) {
            x.insert(u"entity"_s, el.command->entity.toString());
            x.insert(u"command"_s, el.command->name.toString());
        }
        return x;
    }
    void checkTime(double t)
    {
        if (t < m_last) errors << QStringLiteral("time went back from %1 to %2").arg(m_last).arg(t);
        m_last = t;
    }
    void record(const char *kind, double time, QJsonObject expected, const QString &what)
    {
        records.push_back({QString::fromLatin1(kind), time, std::move(expected), what});
    }

    const Document &m_doc;
    double m_last = 0;
    std::map<int, qsizetype> m_words; ///< speech action -> words of its utterance
};

} // namespace

class TestEvents : public QObject
{
    Q_OBJECT

private slots:
    void againstTrace_data();
    void againstTrace();
};

void TestEvents::againstTrace_data()
{
    test::addGoldenTraceRows();
}

void TestEvents::againstTrace()
{
    QFETCH(QString, dir);
    const test::GoldenCase c = test::loadGoldenCase(dir);
    const CheckResult &r = c.check;
    QVERIFY(!hasErrors(r.diagnostics));
    Player p(r.plot, c.options); // the plot of the check: not validated a second time
    if (c.input) p.setInput(*c.input);
    TypedRecorder typed(*r.document);
    player::TraceRecorder trace;
    p.addObserver(&typed);
    p.addObserver(&trace);
    for (int s = 0; s < p.states().slotCount(); ++s)
        typed.states[s] = p.states().value(s);

    // The snapshot, after start() and each step, against what the events said.
    int compared = 0;
    auto compare = [&] {
        const Player::Snapshot snap = p.snapshot();
        QCOMPARE(snap.time, p.time());
        for (const auto &[id, seen] : typed.activities) {
            const Player::Snapshot::Activity *a = snap.activity(id);
            QVERIFY2(a, qPrintable(QStringLiteral("activity %1 missing").arg(id)));
            if (seen.phase == Player::Snapshot::Phase::Done) {
                // Done, or reset since by its container without an event of its own.
                QVERIFY2(a->phase != Player::Snapshot::Phase::Running,
                         qPrintable(QStringLiteral("%1 runs at %2 after it ended")
                                        .arg(a->name)
                                        .arg(snap.time)));
                continue;
            }
            QVERIFY2(a->phase == seen.phase,
                     qPrintable(QStringLiteral("%1 at %2: phase %3, the events say %4")
                                    .arg(a->name)
                                    .arg(snap.time)
                                    .arg(int(a->phase))
                                    .arg(int(seen.phase))));
            QCOMPARE(a->since, seen.since);
            QCOMPARE(a->preempted, seen.preempted);
            ++compared;
        }
        for (const Player::Snapshot::Activity &a : snap.activities) {
            const bool reported =
                a.kind == lang::ElementKind::Task || (a.kind == lang::ElementKind::Action &&
                                                      a.phase == Player::Snapshot::Phase::Running);
            if (a.phase == Player::Snapshot::Phase::Running && reported) {
                const auto it = typed.activities.find(a.id);
                QVERIFY2(it != typed.activities.end() &&
                             it->second.phase == Player::Snapshot::Phase::Running,
                         qPrintable(QStringLiteral("%1 runs without an event").arg(a.name)));
            }
            if (a.channel >= 0 && a.phase == Player::Snapshot::Phase::Running) {
                const auto &running = snap.channels[size_t(a.channel)].running;
                QVERIFY(std::find(running.begin(), running.end(), a.id) != running.end());
            }
        }
        for (const Player::Snapshot::Manager &m : snap.managers)
            if (m.running >= 0) {
                QVERIFY(snap.activity(m.running));
                QCOMPARE(snap.activity(m.running)->phase, Player::Snapshot::Phase::Running);
            }
        QCOMPARE(snap.states.size(), size_t(p.states().slotCount()));
        for (const auto &[slot, value] : typed.states)
            QVERIFY2(snap.states[size_t(slot)].value == value,
                     qPrintable(snap.states[size_t(slot)].state));
    };
    p.start();
    compare();
    if (QTest::currentTestFailed()) return;
    while (!p.finished() && p.time() < 60) {
        p.step();
        compare();
        if (QTest::currentTestFailed()) return;
    }
    QVERIFY(p.finished());
    QVERIFY2(typed.errors.isEmpty(), qPrintable(typed.errors.join(u'\n')));
    QVERIFY(compared > 0);

    // In order, one typed event per line, each with the line's kind, time and values.
    const QStringList lines = trace.lines().split(u'\n', Qt::SkipEmptyParts);
    QCOMPARE(trace.lines().toUtf8(), readAll(dir + QStringLiteral("/expected.jsonl")));
    qsizetype next = 0;
    int typedOnly = 0;
    for (const Record &rec : typed.records) {
        if (rec.kind.isEmpty()) {
            ++typedOnly;
            continue;
        }
        QVERIFY2(next < lines.size(), qPrintable(u"an event after the last line: "_s + rec.what));
        const QString &line = lines[next++];
        const QJsonObject o = QJsonDocument::fromJson(line.toUtf8()).object();
        QVERIFY2(o.value(u"ev"_s).toString() == rec.kind,
                 qPrintable(QStringLiteral("line %1: %2, the typed event is %3 (%4)")
                                .arg(next)
                                .arg(line, rec.kind, rec.what)));
        QVERIFY2(std::abs(o.value(u"t"_s).toDouble() - rec.time) <= 0.0005 + 1e-9,
                 qPrintable(QStringLiteral("line %1: at %2").arg(next).arg(rec.time)));
        for (auto it = rec.expected.begin(); it != rec.expected.end(); ++it) {
            const QJsonValue got = o.value(it.key());
            // The trace writes a transition's duration to 1e-4 s.
            const double tolerance = it.key() == u"duration" ? 5e-5 + 1e-9 : 1e-9;
            const bool same = it.value().isDouble()
                                  ? got.isDouble() && std::abs(got.toDouble() -
                                                               it.value().toDouble()) <= tolerance
                                  : got == it.value();
            QVERIFY2(same,
                     qPrintable(
                         QStringLiteral("line %1: %2 is %3, the typed event says %4")
                             .arg(next)
                             .arg(it.key(),
                                  QString::fromUtf8(QJsonDocument(QJsonObject{{u"v"_s, got}})
                                                        .toJson(QJsonDocument::Compact)),
                                  QString::fromUtf8(QJsonDocument(QJsonObject{{u"v"_s, it.value()}})
                                                        .toJson(QJsonDocument::Compact)))));
        }
        // Nothing in the line that the typed event does not carry.
        for (auto it = o.begin(); it != o.end(); ++it)
            QVERIFY2(it.key() == u"t" || it.key() == u"ev" || rec.expected.contains(it.key()),
                     qPrintable(QStringLiteral("line %1: %2 is not in the typed event")
                                    .arg(next)
                                    .arg(it.key())));
    }
    QCOMPARE(next, lines.size());
    // The links of a script with links fire (each golden case's links have their events).
    const bool links =
        r.document->text.contains(u"startOn=") || r.document->text.contains(u"stopOn=");
    QCOMPARE(typed.links > 0, links);
    QVERIFY(typedOnly >= typed.links);
}

QTEST_GUILESS_MAIN(TestEvents)
#include "tst_events.moc"
