// The resolved plot the validator builds: its activities, links, managers, perceptions and
// references, against what the scripts say (read here independently of the validator),
// also for documents with errors; and the commands' behaviour in the registry, which
// reaches the player through the plot.
#include "mpml/behaviour.h"
#include "mpml/parser.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"
#include "plot/plot.h"

#include <QDir>
#include <QJsonDocument>
#include <QJsonObject>
#include <QtTest>

#include <set>
#include <tuple>

using namespace mpml3d;
using plot::Link;
using plot::Target;
using plot::Use;

namespace {

QStringList exampleFiles()
{
    QDir dir(QStringLiteral(MPML3D_SOURCE_DIR "/examples"));
    QStringList out;
    for (const QString &f : dir.entryList({QStringLiteral("*.mpml3d")}, QDir::Files, QDir::Name))
        out << dir.filePath(f);
    return out;
}

bool inBody(const Document &doc, int i)
{
    for (int p = doc.element(i).parent; p >= 0; p = doc.element(p).parent)
        if (doc.element(p).is(lang::ElementKind::Body)) return true;
    return false;
}

/// The element whose name attribute is `name` among the activities and perceptions of
/// the body: the oracle's own lookup.
int namedElement(const Document &doc, QStringView name)
{
    for (size_t i = 0; i < doc.elements.size(); ++i) {
        const Element &e = doc.elements[i];
        if (e.spec && e.spec->activity && inBody(doc, int(i)) &&
            e.attributeValue(QStringLiteral("name")) == name)
            return int(i);
    }
    return -1;
}

QString text(const Document &doc, script::Span s)
{
    return doc.text.mid(s.begin, s.end - s.begin);
}

/// (kind, target, source, point, subaction) of a link.
using LinkKey = std::tuple<int, int, int, int, int>;

LinkKey key(const Link &l)
{
    return {int(l.kind), l.target, l.source, int(l.point), l.subaction};
}

CheckResult checkOrFail(const QString &text)
{
    return checkText(text, QStringLiteral("plot.mpml3d"));
}

} // namespace

class TestPlot : public QObject
{
    Q_OBJECT

private slots:
    void examples_data()
    {
        QTest::addColumn<QString>("file");
        for (const QString &f : exampleFiles())
            QTest::newRow(qPrintable(QFileInfo(f).fileName())) << f;
        QVERIFY(!exampleFiles().isEmpty());
    }

    /// Every example: the plot has the activities (by element index), the links by kind and
    /// endpoints, the managers and the priorities the script says.
    void examples()
    {
        QFETCH(QString, file);
        const CheckResult r = checkFile(file);
        QVERIFY(!hasErrors(r.diagnostics));
        QVERIFY(r.plot);
        const plot::Plot &plot = *r.plot;
        const Document &doc = *r.document;
        QCOMPARE(plot.document().get(), &doc);

        std::vector<int> activities, tasks;
        std::set<LinkKey> links;
        for (size_t i = 0; i < doc.elements.size(); ++i) {
            const Element &e = doc.elements[i];
            if (e.is(lang::ElementKind::Body))
                if (const Attribute *s = e.attribute(u"startImmediately"); s && s->names)
                    for (const auto &[name, span] : *s->names)
                        links.insert({int(Link::Kind::StartImmediately), namedElement(doc, name),
                                      int(i), int(Link::Point::Begin), -1});
            if (!e.spec || !e.spec->activity || !inBody(doc, int(i))) continue;
            if (e.is(lang::ElementKind::Perception)) continue;
            activities.push_back(int(i));
            if (e.is(lang::ElementKind::Task)) tasks.push_back(int(i));
            for (const char16_t *attr : {u"startOn", u"stopOn"}) {
                const Attribute *a = e.attribute(QStringView(attr));
                if (!a || !a->eventRefs) continue;
                for (const script::EventRef &ref : *a->eventRefs) {
                    const int source = namedElement(doc, ref.name);
                    QVERIFY(source >= 0);
                    const bool perception = doc.element(source).is(lang::ElementKind::Perception);
                    links.insert(
                        {int(attr[2] == u'o' && attr[3] == u'p' ? Link::Kind::StopOn
                                                                : Link::Kind::StartOn),
                         int(i), source,
                         int(perception                                  ? Link::Point::Fires
                             : ref.point == script::EventRef::Point::End ? Link::Point::End
                                                                         : Link::Point::Begin),
                         ref.isNumericIndex() ? ref.numericIndex() - 1 : -1});
                }
            }
        }
        std::vector<int> ids;
        for (const plot::Activity &a : plot.activities())
            ids.push_back(a.id);
        QCOMPARE(ids, activities);
        QCOMPARE(plot.tasks(), tasks);
        std::set<LinkKey> found;
        for (const Link &l : plot.links())
            found.insert(key(l));
        QCOMPARE(found.size(), plot.links().size()); // no link twice
        QVERIFY(found == links);

        // The managers: the scene's, then one per entity; each task with the one it names,
        // by priority.
        QStringList managers{QStringLiteral("scene")};
        for (int i : doc.elementsNamed(QStringLiteral("Entity")))
            managers << doc.element(i).attributeValue(QStringLiteral("name"));
        QStringList names;
        for (const plot::Manager &m : plot.managers())
            names << m.name.toString();
        QCOMPARE(names, managers);
        qsizetype managed = 0;
        for (const plot::Manager &m : plot.managers()) {
            int last = std::numeric_limits<int>::max();
            for (int t : m.tasks) {
                const Element &e = doc.element(t);
                QCOMPARE(e.attributeValue(QStringLiteral("manager"), QStringLiteral("scene")),
                         m.name.toString());
                const int priority =
                    e.attributeValue(QStringLiteral("priority"), QStringLiteral("0")).toInt();
                QCOMPARE(plot.activity(t)->priority, priority);
                QVERIFY(priority <= last);
                last = priority;
                ++managed;
            }
        }
        QCOMPARE(managed, qsizetype(tasks.size()));
    }

    void stableIdIsTheElementIndex_data() { examples_data(); }
    /// An activity's id (and a perception's) is its element's index in the document.
    void stableIdIsTheElementIndex()
    {
        QFETCH(QString, file);
        const CheckResult r = checkFile(file);
        const Document &doc = *r.document;
        QVERIFY(!r.plot->activities().empty());
        for (const plot::Activity &a : r.plot->activities()) {
            const Element &e = doc.element(a.id);
            QCOMPARE(int(a.kind), int(e.spec->kind));
            QCOMPARE(a.name.toString(), e.attributeValue(QStringLiteral("name")));
            QCOMPARE(a.command, e.command);
            QCOMPARE(a.span, e.span);
            QCOMPARE(r.plot->activity(a.id), &a);
            for (int c : a.children)
                QCOMPARE(doc.element(c).parent, a.id);
            if (a.command) {
                QVERIFY(a.spec);
                QCOMPARE(a.spec->name, a.command->name.toString());
                QCOMPARE(r.plot->entities()[size_t(a.entity)].name, a.command->entity);
            }
        }
        for (const plot::Perception &p : r.plot->perceptions()) {
            QVERIFY(doc.element(p.id).is(lang::ElementKind::Perception));
            QCOMPARE(p.name.toString(), doc.element(p.id).attributeValue(QStringLiteral("name")));
            QCOMPARE(p.trigger, doc.element(p.id).trigger);
        }
        QCOMPARE(r.plot->activity(0), nullptr); // the root is no activity
    }

    void referencesResolveToTheirDefinition_data() { examples_data(); }
    /// Each reference names its target (the text at its span is the target's name), and
    /// one with a definition leads to a definition of the same name.
    void referencesResolveToTheirDefinition()
    {
        QFETCH(QString, file);
        const CheckResult r = checkFile(file);
        const plot::Plot &plot = *r.plot;
        const Document &doc = *r.document;
        QVERIFY(!plot.references().empty());
        qsizetype previous = -1;
        for (const plot::Reference &ref : plot.references()) {
            QVERIFY(ref.span.begin >= previous);
            previous = ref.span.begin;
            const QString written = text(doc, ref.span);
            QCOMPARE(written, plot.targetName(ref).section(u'.', -1));
            QCOMPARE(plot.referenceAt(ref.span.begin), &ref);
            const plot::Reference *def = plot.definitionOf(ref);
            if (ref.isDefinition()) QCOMPARE(def, &ref);
            if (def) QCOMPARE(text(doc, def->span), written);
            // Only the scene and built-in states have no definition.
            if (!def)
                QVERIFY((ref.target != Target::State && ref.index == 0) ||
                        (ref.target == Target::State &&
                         plot.entities()[size_t(ref.index)].states[size_t(ref.state)].element < 0));
        }
    }

    /// Each kind of reference in one script: entity, state, activity, perception, manager.
    void referenceKinds()
    {
        const CheckResult r =
            checkFile(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        const plot::Plot &plot = *r.plot;
        const Document &doc = *r.document;
        auto at = [&](const QString &needle, int offset = 0) {
            const qsizetype i = doc.text.indexOf(needle);
            return i < 0 ? nullptr : plot.referenceAt(i + offset);
        };
        auto definitionText = [&](const plot::Reference *ref) {
            const plot::Reference *d = ref ? plot.definitionOf(*ref) : nullptr;
            return d ? doc.text.mid(d->span.begin - 6, d->span.end - d->span.begin + 6) : QString();
        };
        // yuki.gaze(ken): the argument names the entity ken.
        const plot::Reference *ken = at(QStringLiteral("yuki.gaze(ken)"), 10);
        QVERIFY(ken);
        QCOMPARE(int(ken->target), int(Target::Entity));
        QCOMPARE(int(ken->use), int(Use::Argument));
        QCOMPARE(definitionText(ken), QStringLiteral("name=\"ken"));
        // setStateParameter("arousal", ...): the state yuki.arousal.
        const plot::Reference *arousal = at(QStringLiteral("\"arousal\", 0.9"), 1);
        QVERIFY(arousal);
        QCOMPARE(int(arousal->target), int(Target::State));
        QCOMPARE(plot.targetName(*arousal), QStringLiteral("yuki.arousal"));
        QCOMPARE(definitionText(arousal), QStringLiteral("name=\"arousal"));
        // The binding's parameter and the condition read states too.
        QCOMPARE(int(at(QStringLiteral("parameter=\"arousal"), 11)->use), int(Use::AdverbBinding));
        const plot::Reference *extraversion = at(QStringLiteral("yuki.extraversion >"), 5);
        QCOMPARE(int(extraversion->use), int(Use::Condition));
        QCOMPARE(plot.targetName(*extraversion), QStringLiteral("yuki.extraversion"));
        // startOn="yukiSaysTomorrow": the perception; startOn="intro.end": the task.
        const plot::Reference *perception = at(QStringLiteral("startOn=\"yukiSaysTomorrow"), 9);
        QCOMPARE(int(perception->target), int(Target::Perception));
        QCOMPARE(int(perception->use), int(Use::StartOn));
        QCOMPARE(definitionText(perception), QStringLiteral("name=\"yukiSaysTomorrow"));
        const plot::Reference *intro = at(QStringLiteral("startOn=\"intro.end"), 9);
        QCOMPARE(int(intro->target), int(Target::Activity));
        QCOMPARE(definitionText(intro), QStringLiteral("name=\"intro"));
        QCOMPARE(int(at(QStringLiteral("startImmediately=\"intro"), 18)->use),
                 int(Use::StartImmediately));
        // manager="ken": ken's manager, defined where ken is.
        const plot::Reference *manager = at(QStringLiteral("manager=\"ken"), 9);
        QCOMPARE(int(manager->target), int(Target::Manager));
        QCOMPARE(plot.managers()[size_t(manager->index)].name, u"ken");
        QCOMPARE(definitionText(manager), QStringLiteral("name=\"ken"));
        QVERIFY(plot::Plot::sameTarget(*manager, *ken));
        // A trigger reads a built-in state, which has no definition.
        const plot::Reference *saysWord = at(QStringLiteral("\"saysWord\""), 1);
        QCOMPARE(int(saysWord->use), int(Use::Trigger));
        QCOMPARE(plot.definitionOf(*saysWord), nullptr);
    }

    /// What yuki-and-ken says, link by link.
    void yukiAndKen()
    {
        const CheckResult r =
            checkFile(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        const plot::Plot &plot = *r.plot;
        const plot::Activity *intro = plot.activityNamed(u"intro");
        const plot::Activity *reply = plot.activityNamed(u"reply");
        const plot::Activity *farewell = plot.activityNamed(u"farewell");
        const plot::Activity *question = plot.activityNamed(u"yukisQuestion");
        const plot::Activity *look = plot.activityNamed(u"yukiLookAtKen");
        const plot::Perception *tomorrow = plot.perceptionNamed(u"yukiSaysTomorrow");
        QVERIFY(intro && reply && farewell && question && look && tomorrow);
        QCOMPARE(intro->priority, 1);
        QCOMPARE(reply->priority, 2);
        QCOMPARE(plot.managers()[size_t(reply->manager)].name, u"ken");
        QCOMPARE(plot.managers()[0].tasks, (std::vector<int>{intro->id, farewell->id}));
        QCOMPARE(plot.managers()[size_t(reply->manager)].tasks, std::vector<int>{reply->id});
        QVERIFY(farewell->waitsForStart && !intro->waitsForStart);

        const auto links = plot.links();
        QCOMPARE(int(links.front().kind), int(Link::Kind::StartImmediately));
        QCOMPARE(links.front().target, intro->id);
        QCOMPARE(links.front().source, plot.body());
        const std::vector<const Link *> toReply = plot.linksTo(reply->id);
        QCOMPARE(toReply.size(), size_t(1));
        QCOMPARE(toReply[0]->source, tomorrow->id);
        QCOMPARE(int(toReply[0]->point), int(Link::Point::Fires));
        const std::vector<const Link *> toLook = plot.linksTo(look->id);
        QCOMPARE(toLook.size(), size_t(1));
        QCOMPARE(toLook[0]->source, question->id);
        QCOMPARE(toLook[0]->subaction, 3); // the fourth word
        QCOMPARE(toLook[0]->label, u"4");
        QCOMPARE(int(plot.linksTo(farewell->id)[0]->point), int(Link::Point::End));
        QCOMPARE(plot.linksFrom(intro->id).size(), size_t(1));

        // The command and its entity.
        QCOMPARE(question->spec->name, QStringLiteral("speak"));
        QCOMPARE(plot.entities()[size_t(question->entity)].name, u"yuki");
        QCOMPARE(plot.activity(question->parent)->kind, lang::ElementKind::Parallel);
        // Selected's children: a condition, then weights.
        const plot::Activity *selected = plot.activity(reply->children[1]);
        QCOMPARE(selected->kind, lang::ElementKind::Selected);
        QVERIFY(plot.activity(selected->children[0])->condition);
        QCOMPARE(plot.activity(selected->children[1])->weight, 2.0);
        // The perception reads yuki.saysWord.
        const plot::Entity &yuki = plot.entities()[1];
        QCOMPARE(tomorrow->reads,
                 (std::vector<std::pair<int, int>>{{1, yuki.stateIndex(u"saysWord")}}));
        QCOMPARE(yuki.property(u"voice"), u"en+f3");
        QCOMPARE(yuki.states[size_t(yuki.stateIndex(u"arousal"))].type, lang::StateType::Float);
    }

    /// A document with errors still yields the part that resolves; what does not is absent.
    void errorsKeepTheResolvablePart()
    {
        const CheckResult r = checkOrFail(QStringLiteral(R"(<MPML3D>
  <Head><Entities><Entity type="human" name="yuki"/></Entities></Head>
  <Body startImmediately="intro, nosuch, seen">
    <Perception name="seen"> onChange(yuki, "gesture") </Perception>
    <Task name="intro" manager="nobody">
      <Action name="hi"> yuki.speak("Hello there") </Action>
      <Action startOn="hi[2].begin"> yuki.gaze(camera) </Action>
      <Action startOn="missing.end"> yuki.speak("No") </Action>
      <Action startOn="hi[9].begin"> yuki.speak("Nine") </Action>
      <Action> kenn.speak("Who?") </Action>
      <Action> yuki.dance() </Action>
    </Task>
    <Task name="later" priority="3" startOn="intro.end" stopOn="hi"/>
  </Body>
</MPML3D>)"));
        QVERIFY(hasErrors(r.diagnostics));
        QVERIFY(r.plot);
        const plot::Plot &plot = *r.plot;
        const plot::Activity *intro = plot.activityNamed(u"intro");
        const plot::Activity *hi = plot.activityNamed(u"hi");
        const plot::Activity *later = plot.activityNamed(u"later");
        QVERIFY(intro && hi && later);
        QCOMPARE(intro->children.size(), size_t(6));
        QCOMPARE(intro->manager, 0); // an unknown manager: the scene's stands
        QCOMPARE(later->priority, 3);
        // The links that resolve are there; those to missing names, to a word that is not
        // there or without an event are not.
        std::set<LinkKey> links;
        for (const Link &l : plot.links())
            links.insert(key(l));
        const int gaze = intro->children[1];
        const std::set<LinkKey> expected{
            {int(Link::Kind::StartImmediately), intro->id, plot.body(), 0, -1},
            {int(Link::Kind::StartOn), gaze, hi->id, int(Link::Point::Begin), 1},
            {int(Link::Kind::StartOn), later->id, intro->id, int(Link::Point::End), -1}};
        QVERIFY(links == expected);
        // The unknown entity and command: no entity, no spec; the known ones resolve.
        const plot::Activity *who = plot.activity(intro->children[4]);
        QCOMPARE(who->entity, -1);
        QCOMPARE(who->spec, nullptr);
        const plot::Activity *dance = plot.activity(intro->children[5]);
        QCOMPARE(dance->entity, 1);
        QCOMPARE(dance->spec, nullptr);
        QVERIFY(hi->spec);
        // No reference to a name that does not resolve; those that do name their target,
        // also where it is the wrong kind of thing (a perception to start as a task).
        for (const plot::Reference &ref : plot.references()) {
            const QString written =
                r.document->text.mid(ref.span.begin, ref.span.end - ref.span.begin);
            QVERIFY(written != QStringLiteral("kenn") && written != QStringLiteral("nosuch"));
            QCOMPARE(plot.targetName(ref).section(u'.', -1), written);
        }
        const plot::Reference *seen =
            plot.referenceAt(r.document->text.indexOf(QStringLiteral("seen\"")));
        QVERIFY(seen);
        QCOMPARE(int(seen->target), int(Target::Perception));
        QCOMPARE(int(seen->use), int(Use::StartImmediately));
    }

    /// Without the plot (what `mpml3d check` asks for) the diagnostics are the same.
    void diagnosticsWithoutThePlot()
    {
        const QString file = QStringLiteral(MPML3D_SOURCE_DIR "/tests/mpml/cases");
        QDir cases(file);
        const QStringList dirs = cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot);
        QVERIFY(!dirs.isEmpty());
        for (const QString &d : dirs) {
            const QString script = cases.filePath(d + QStringLiteral("/script.mpml3d"));
            if (!QFile::exists(script)) continue;
            ValidatorOptions without;
            without.plot = false;
            const CheckResult a = checkFile(script);
            const CheckResult b = Validator().check(Parser().parseFile(script), without);
            QVERIFY(a.plot);
            QVERIFY(!b.plot);
            QCOMPARE(formatDiagnosticsText(script, b.diagnostics),
                     formatDiagnosticsText(script, a.diagnostics));
        }
    }

    /// A document that is not even well-formed still has a plot (of what was read).
    void malformedDocumentHasAPlot()
    {
        const CheckResult r = checkOrFail(QStringLiteral("<MPML3D><Body><Task name=\"t\">"));
        QVERIFY(hasErrors(r.diagnostics));
        QVERIFY(r.plot);
        QCOMPARE(r.plot->managers().size(), size_t(1)); // the scene's
        const CheckResult empty = checkOrFail(QString());
        QVERIFY(empty.plot);
        QVERIFY(empty.plot->activities().empty());
        QCOMPARE(empty.plot->body(), -1);
    }

    /// A dialect with one more command, defined in one place (its spec with its channel, its
    /// subactions and its start hook): the validator checks it, sync references index its
    /// subactions, and the player performs it on its channel, with no other change.
    void aCommandIsDefinedInOnePlace()
    {
        lang::Registry dialect;
        for (const lang::ElementSpec &e : lang::Registry::builtin().elements())
            dialect.addElement(e);
        for (lang::EntityTypeSpec t : lang::Registry::builtin().entityTypes()) {
            if (t.name == u"human") {
                lang::CommandSpec hum{QStringLiteral("hum"),
                                      {{QStringLiteral("tune"),
                                        lang::ArgType::String,
                                        false,
                                        {},
                                        QStringLiteral("What to hum."),
                                        {}}},
                                      {},
                                      false,
                                      false,
                                      QStringLiteral("Hums a tune, word by word."),
                                      QStringLiteral("yuki.hum(\"la la\")"),
                                      {lang::Channel::Speech, true, lang::Subactions::Words,
                                       nullptr,
                                       [](lang::ActionHost &host, const script::Command &c) {
                                           host.speak(c.args.front().value.text);
                                       }}};
                t.commands.append(hum);
            }
            dialect.addEntityType(t);
        }
        const QString text = QStringLiteral(R"(<MPML3D>
  <Head><Entities>
    <Entity type="human" name="yuki"/><Entity type="human" name="ken"/>
  </Entities></Head>
  <Body startImmediately="t">
    <Task name="t"><Parallel>
      <Action name="h">yuki.hum("la di da")</Action>
      <Action name="said">yuki.speak("Hello")</Action>
      <Action name="look" startOn="h[2].begin">ken.gaze(yuki)</Action>
    </Parallel></Task>
  </Body>
</MPML3D>)");
        QVERIFY(hasErrors(checkText(text, QStringLiteral("t.mpml3d")).diagnostics)); // not builtin
        const CheckResult r =
            Validator(dialect).check(Parser().parseText(text, QStringLiteral("t")));
        QVERIFY2(!hasErrors(r.diagnostics),
                 qPrintable(formatDiagnosticsText(QStringLiteral("t"), r.diagnostics)));
        player::Player p(r.plot, player::Player::Options{});
        player::TraceRecorder rec;
        p.addObserver(&rec);
        p.start();
        while (!p.finished() && p.time() < 60)
            p.step();
        QVERIFY(p.finished());
        double secondWord = -1, lookBegins = -1, humEnds = -1, saidBegins = -1;
        for (const QString &l : rec.lines().split(u'\n', Qt::SkipEmptyParts)) {
            const QJsonObject o = QJsonDocument::fromJson(l.toUtf8()).object();
            const QString ev = o.value(u"ev").toString(), name = o.value(u"name").toString();
            const double t = o.value(u"t").toDouble();
            if (ev == u"speech.word" && o.value(u"word").toString() == u"di") secondWord = t;
            if (ev == u"action.begin" && name == u"look") lookBegins = t;
            if (ev == u"action.end" && name == u"h") humEnds = t;
            if (ev == u"action.begin" && name == u"said") saidBegins = t;
        }
        QVERIFY(secondWord > 0);
        QCOMPARE(lookBegins, secondWord); // its second word is a subaction links start on
        QVERIFY(humEnds > secondWord);
        QCOMPARE(saidBegins, humEnds); // it holds the speech channel: the speech waits for it
    }

    /// Commands are told apart by what their behaviour says, never by their name: a dialect
    /// that renames every command (gesture, posture, stopTask and the rest) checks and plays
    /// a script written with the new names exactly as the built-in dialect does the original
    /// one (a posture holds and keeps the entity's `gesture` state, a gesture's state clears at
    /// its end, stopping something that is no task says "stopped"), with a body and without.
    void commandsAreToldApartByTheirBehaviourNotTheirName_data()
    {
        QTest::addColumn<bool>("bodies");
        QTest::newRow("with bodies") << true;
        QTest::newRow("without bodies (fixed timings)") << false;
    }
    void commandsAreToldApartByTheirBehaviourNotTheirName()
    {
        QFETCH(bool, bodies);
        auto renamed = [](QString name) { return QStringLiteral("x") + name; };
        lang::Registry dialect;
        for (const lang::ElementSpec &e : lang::Registry::builtin().elements())
            dialect.addElement(e);
        for (lang::EntityTypeSpec t : lang::Registry::builtin().entityTypes()) {
            for (lang::CommandSpec &c : t.commands)
                c.name = renamed(c.name);
            dialect.addEntityType(t);
        }
        const QString builtin = QStringLiteral(R"(<MPML3D>
  <Head><Entities><Entity type="human" name="yuki"/></Entities></Head>
  <Body startImmediately="t">
    <Task name="t"><Sequential>
      <Action name="fold">yuki.posture("armsFolded")</Action>
      <Action>yuki.wait(1.5)</Action>
      <Action>yuki.gesture("beat")</Action>
      <Action>yuki.wait(0.5)</Action>
      <Action>scene.startTask("u")</Action>
      <Action>scene.stopTask("u")</Action>
      <Action>yuki.wait(3)</Action>
    </Sequential></Task>
    <Task name="u"><Action>yuki.speak("Never said.")</Action></Task>
  </Body>
</MPML3D>)");
        QString other = builtin;
        for (const lang::CommandSpec &c :
             lang::Registry::builtin().entityType(u"human")->commands +
                 lang::Registry::builtin().entityType(u"scene")->commands)
            other.replace(u'.' + c.name + u'(', u'.' + renamed(c.name) + u'(');
        QVERIFY(other.contains(QStringLiteral("yuki.xposture(")));
        const ResourceLocator none{QStringList{}};
        auto trace = [&](const lang::Registry &registry, const QString &text) {
            const CheckResult r =
                Validator(registry).check(Parser().parseText(text, QStringLiteral("t")));
            if (hasErrors(r.diagnostics))
                return formatDiagnosticsText(QStringLiteral("t"), r.diagnostics);
            player::Player::Options options;
            if (!bodies) options.resources = &none;
            player::Player p(r.plot, options);
            if (p.bodies().isEmpty() == bodies) return QStringLiteral("bodies: wrong setup");
            player::TraceRecorder rec;
            p.addObserver(&rec);
            p.start();
            while (!p.finished() && p.time() < 60)
                p.step();
            return rec.lines();
        };
        const QString expected = trace(lang::Registry::builtin(), builtin);
        QVERIFY2(expected.contains(QStringLiteral("\"value\":\"armsFolded\"")),
                 qPrintable(expected));
        QString played = trace(dialect, other);
        for (const lang::EntityTypeSpec &t : lang::Registry::builtin().entityTypes())
            for (const lang::CommandSpec &c : t.commands) // the trace names the command
                played.replace(QStringLiteral("\"command\":\"%1\"").arg(renamed(c.name)),
                               QStringLiteral("\"command\":\"%1\"").arg(c.name));
        QCOMPARE(played, expected);

        // The wording of a message that depends on what the command does to a task.
        const QString wrong = QStringLiteral(
            "<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/></Entities></Head>"
            "<Body><Task name=\"t\"><Action name=\"a\">scene.%1(\"a\")</Action></Task>"
            "</Body></MPML3D>");
        auto message = [&](const lang::Registry &registry, const QString &command) {
            const CheckResult r = Validator(registry).check(
                Parser().parseText(wrong.arg(command), QStringLiteral("t")));
            for (const Diagnostic &d : r.diagnostics)
                if (d.code == u"wrong-reference") return d.message;
            return QString();
        };
        for (const QString &c : {QStringLiteral("startTask"), QStringLiteral("stopTask")}) {
            const QString m = message(lang::Registry::builtin(), c);
            QVERIFY2(m.endsWith(c == u"stopTask" ? QStringLiteral("stopped here")
                                                 : QStringLiteral("started here")),
                     qPrintable(m));
            QCOMPARE(message(dialect, renamed(c)), m);
        }
    }

    /// Every command of the dialect says what it does: a start hook, and a channel that the
    /// commands which occupy one share with those that stop it.
    void everyCommandSaysWhatItDoes()
    {
        for (const lang::EntityTypeSpec &t : lang::Registry::builtin().entityTypes())
            for (const lang::CommandSpec &c : t.commands) {
                QVERIFY2(c.behaviour.start, qPrintable(c.name));
                const bool channel = c.behaviour.channel == lang::Channel::Speech ||
                                     c.behaviour.channel == lang::Channel::Gesture ||
                                     c.behaviour.channel == lang::Channel::Gaze ||
                                     c.behaviour.channel == lang::Channel::Text;
                if (c.behaviour.occupies) QVERIFY2(channel, qPrintable(c.name));
                // Subactions come from what an action occupies while it runs.
                if (c.behaviour.subactions != lang::Subactions::None)
                    QVERIFY2(c.behaviour.occupies, qPrintable(c.name));
                QVERIFY(!lang::channelName(c.behaviour.channel).isEmpty());
                // A command that names a task says what it does to it.
                const bool namesTask =
                    std::any_of(c.args.begin(), c.args.end(), [](const lang::ArgSpec &a) {
                        return a.type == lang::ArgType::TaskRef;
                    });
                QCOMPARE(namesTask, c.behaviour.task != lang::TaskChange::None);
                if (c.behaviour.holds) QCOMPARE(c.behaviour.channel, lang::Channel::Gesture);
            }
        const lang::EntityTypeSpec &human = *lang::Registry::builtin().entityType(u"human");
        QCOMPARE(human.command(u"speak")->behaviour.subactions, lang::Subactions::Words);
        QCOMPARE(human.command(u"gesture")->behaviour.subactions, lang::Subactions::Phases);
        QCOMPARE(human.command(u"stopGaze")->behaviour.channel, lang::Channel::Gaze);
        QVERIFY(!human.command(u"stopGaze")->behaviour.occupies);
    }
};

QTEST_GUILESS_MAIN(TestPlot)
#include "tst_plot.moc"
