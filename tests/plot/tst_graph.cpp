// The plot graph (issue 18) built from documents: its nodes and edges per kind against what
// each script says, read here from the Document's elements and attribute texts (not from
// the plot); keys that survive edits; broken edges for references that make no link; the
// DOT and JSON forms.
#include "mpml/validator.h"
#include "plot/graph.h"

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QStandardPaths>
#include <QtTest>

#include <algorithm>
#include <map>
#include <set>
#include <tuple>

using namespace mpml3d;
using plot::GraphEdge;
using plot::GraphNode;

namespace {

/// Every script the graph is tested on: the golden diagnostics and trace cases, the
/// examples.
QStringList allScripts()
{
    QStringList out;
    for (const char *folder : {"/tests/mpml/cases", "/tests/runtime/traces"}) {
        const QDir cases(QStringLiteral(MPML3D_SOURCE_DIR) + QLatin1String(folder));
        for (const QString &n : cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name))
            if (QFile::exists(cases.filePath(n + QStringLiteral("/script.mpml3d"))))
                out << cases.filePath(n + QStringLiteral("/script.mpml3d"));
    }
    const QDir examples(QStringLiteral(MPML3D_SOURCE_DIR "/examples"));
    for (const QString &f : examples.entryList({QStringLiteral("*.mpml3d")}, QDir::Files))
        out << examples.filePath(f);
    return out;
}

bool inBody(const Document &doc, int i)
{
    for (int p = doc.element(i).parent; p >= 0; p = doc.element(p).parent)
        if (doc.element(p).is(lang::ElementKind::Body)) return true;
    return false;
}

bool isActivityElement(const Element &e)
{
    using K = lang::ElementKind;
    return e.is(K::Task) || e.is(K::Action) || e.is(K::Parallel) || e.is(K::Sequential) ||
           e.is(K::Selected);
}

/// The oracle's own lookup: the body element (activity or perception) whose name is `name`.
int namedElement(const Document &doc, const QString &name)
{
    for (size_t i = 0; i < doc.elements.size(); ++i) {
        const Element &e = doc.elements[i];
        if ((isActivityElement(e) || e.is(lang::ElementKind::Perception)) && inBody(doc, int(i)) &&
            e.attributeValue(QStringLiteral("name")) == name)
            return int(i);
    }
    return -1;
}

/// (kind, point, from element, to element, broken) of an edge; -1 for a missing end.
using EdgeKey = std::tuple<int, int, int, int, bool>;

EdgeKey keyOf(const plot::Graph &g, const GraphEdge &e)
{
    auto element = [&](int node) { return node < 0 ? -1 : g.nodes[size_t(node)].id; };
    return {int(e.kind), int(e.point), element(e.from), element(e.to), e.broken};
}

/// Whether the check reports one of the reference errors inside [begin, end).
bool referenceError(const CheckResult &check, qsizetype begin, qsizetype end)
{
    const SourceMap &map = check.document->sourceMap();
    for (const Diagnostic &d : check.diagnostics) {
        if (d.severity != Severity::Error) continue;
        if (d.code != u"unresolved-reference" && d.code != u"wrong-reference" &&
            d.code != u"invalid-subaction")
            continue;
        const qsizetype at = map.indexOf(d.range.start.line, d.range.start.column);
        if (at >= begin && at < end) return true;
    }
    return false;
}

/// The edges a script's text makes, read from its elements and attribute values: the
/// Body's startImmediately names, each startOn/stopOn reference (split at commas), each
/// scene.startTask/stopTask argument, and the structure. `certain` is cleared when an
/// attribute did not parse (the oracle's split then says nothing).
std::multiset<EdgeKey> expectedEdges(const CheckResult &check, bool &certain)
{
    const Document &doc = *check.document;
    std::multiset<EdgeKey> out;
    certain = true;
    using K = GraphEdge::Kind;
    using P = GraphEdge::Point;
    static const QRegularExpression ref(
        QStringLiteral("^\\s*([A-Za-z_][\\w.-]*?)(\\[([^\\]]*)\\])?(\\.(begin|end))?\\s*$"));
    static const QRegularExpression taskCommand(
        QStringLiteral("^\\s*scene\\s*\\.\\s*(start|stop)Task\\s*\\(\\s*[\"']?([^\"')\\s]*)"));
    int body = -1;
    for (size_t i = 0; i < doc.elements.size() && body < 0; ++i)
        if (doc.elements[i].is(lang::ElementKind::Body)) body = int(i);
    for (size_t i = 0; i < doc.elements.size(); ++i) {
        const Element &e = doc.elements[i];
        const int self = int(i);
        if (e.is(lang::ElementKind::Body) && self == body) {
            if (const Attribute *a = e.attribute(QStringLiteral("startImmediately"))) {
                if (!a->names) certain = false;
                for (const QString &name : a->value.toString().split(u',', Qt::SkipEmptyParts)) {
                    const int t = namedElement(doc, name.trimmed());
                    if (t >= 0 && doc.element(t).is(lang::ElementKind::Task))
                        out.insert({int(K::StartImmediately), int(P::None), body, t, false});
                    else
                        out.insert({int(K::StartImmediately), int(P::None), body, -1, true});
                }
            }
        }
        if (!isActivityElement(e) || !inBody(doc, self)) continue;
        if (e.parent >= 0 && isActivityElement(doc.element(e.parent)))
            out.insert({int(K::Contains), int(P::None), e.parent, self, false});
        for (const Attribute &a : e.attributes) {
            const bool startOn = a.name == u"startOn";
            if (!startOn && a.name != u"stopOn") continue;
            const int kind = int(startOn ? K::StartOn : K::StopOn);
            if (!a.eventRefs) certain = false;
            qsizetype at = 0;
            for (const QString &part : a.value.toString().split(u',')) {
                const qsizetype begin = doc.valueToSource(a, at);
                const qsizetype end = doc.valueToSource(a, at + part.size());
                at += part.size() + 1;
                const QRegularExpressionMatch m = ref.match(part);
                const int source = m.hasMatch() ? namedElement(doc, m.captured(1)) : -1;
                if (source < 0 || referenceError(check, begin, end)) {
                    out.insert({kind, int(P::None), -1, self, true});
                    continue;
                }
                const Element &s = doc.element(source);
                P point = m.captured(5) == u"end" ? P::End : P::Begin;
                if (s.is(lang::ElementKind::Perception))
                    point = P::Fires;
                else if (m.capturedLength(2) > 0)
                    point = s.text.contains(QStringLiteral(".speak")) ? P::Word : P::Phase;
                out.insert({kind, int(point), source, self, false});
            }
        }
        if (e.is(lang::ElementKind::Action)) {
            const QRegularExpressionMatch m = taskCommand.match(e.text);
            if (!m.hasMatch()) continue;
            const int kind = int(m.captured(1) == u"start" ? K::StartTask : K::StopTask);
            const int t = namedElement(doc, m.captured(2));
            if (t >= 0 && doc.element(t).is(lang::ElementKind::Task))
                out.insert({kind, int(P::None), self, t, false});
            else
                out.insert({kind, int(P::None), self, -1, true});
        }
    }
    return out;
}

std::multiset<EdgeKey> actualEdges(const plot::Graph &g)
{
    std::multiset<EdgeKey> out;
    for (const GraphEdge &e : g.edges)
        out.insert(keyOf(g, e));
    return out;
}

QString describe(const std::multiset<EdgeKey> &edges)
{
    QStringList out;
    for (const auto &[kind, point, from, to, broken] : edges)
        out << QStringLiteral("(%1 %2 %3->%4%5)")
                   .arg(kind)
                   .arg(point)
                   .arg(from)
                   .arg(to)
                   .arg(broken ? " broken" : "");
    return out.join(u' ');
}

QStringList keys(const plot::Graph &g)
{
    QStringList out;
    for (const GraphNode &n : g.nodes)
        out << n.key;
    return out;
}

plot::Graph graphOf(const QString &text, CheckResult *keep = nullptr)
{
    CheckResult c = checkText(text, QStringLiteral("graph.mpml3d"));
    plot::Graph g = c.plot ? plot::buildGraph(*c.plot) : plot::Graph{};
    if (keep) *keep = std::move(c);
    return g;
}

QString readText(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

} // namespace

class TestGraph : public QObject
{
    Q_OBJECT

private slots:
    void everyScript_data()
    {
        QTest::addColumn<QString>("path");
        const QStringList scripts = allScripts();
        QVERIFY(scripts.size() >= 40);
        for (const QString &s : scripts)
            QTest::newRow(qPrintable(QDir(QStringLiteral(MPML3D_SOURCE_DIR)).relativeFilePath(s)))
                << s;
    }

    // Per script: a node per task, container, action and perception of the body (and one
    // Start), each where its element is; the edges per kind, point and ends as the text
    // says.
    void everyScript()
    {
        QFETCH(QString, path);
        const CheckResult check = checkFile(path);
        if (!check.plot) QSKIP("the file does not parse into a document");
        const Document &doc = *check.document;
        const plot::Graph g = plot::buildGraph(*check.plot);

        std::map<GraphNode::Kind, int> expectedNodes, nodes;
        bool body = false;
        for (size_t i = 0; i < doc.elements.size(); ++i) {
            const Element &e = doc.elements[i];
            if (e.is(lang::ElementKind::Body) && !body) {
                body = true;
                ++expectedNodes[GraphNode::Kind::Start];
            }
            if (!inBody(doc, int(i))) continue;
            if (e.is(lang::ElementKind::Task))
                ++expectedNodes[GraphNode::Kind::Task];
            else if (e.is(lang::ElementKind::Action))
                ++expectedNodes[GraphNode::Kind::Action];
            else if (e.is(lang::ElementKind::Perception))
                ++expectedNodes[GraphNode::Kind::Perception];
            else if (isActivityElement(e))
                ++expectedNodes[GraphNode::Kind::Container];
        }
        QSet<QString> seenKeys;
        for (const GraphNode &n : g.nodes) {
            ++nodes[n.kind];
            const Element &e = doc.element(n.id);
            QCOMPARE(n.line, doc.range(e.span).start.line);
            QCOMPARE(n.span.begin, e.span.begin);
            if (const Attribute *name = e.attribute(QStringLiteral("name")))
                QCOMPARE(n.label, name->value.toString());
            QVERIFY2(!seenKeys.contains(n.key), qPrintable(n.key));
            seenKeys.insert(n.key);
            QCOMPARE(g.nodeOf(n.id), int(&n - g.nodes.data()));
            if (n.kind == GraphNode::Kind::Task) {
                QCOMPARE(n.parent, -1);
                QVERIFY(n.manager >= 0);
                QCOMPARE(n.priority,
                         e.attributeValue(QStringLiteral("priority"), QStringLiteral("0"))
                             .trimmed()
                             .toInt());
            }
            if (n.parent >= 0) {
                QCOMPARE(g.nodes[size_t(n.parent)].id, e.parent);
                QCOMPARE(n.manager, g.nodes[size_t(n.parent)].manager);
            }
        }
        QCOMPARE(nodes, expectedNodes);

        bool certain = true;
        const std::multiset<EdgeKey> expected = expectedEdges(check, certain);
        const std::multiset<EdgeKey> actual = actualEdges(g);
        // Without errors every attribute parsed, and the oracle's reading is complete.
        QVERIFY(certain || check.count(Severity::Error) > 0);
        if (certain)
            QVERIFY2(actual == expected,
                     qPrintable(QStringLiteral("expected %1\n   actual %2")
                                    .arg(describe(expected), describe(actual))));
        // A script without errors has no broken edge.
        if (check.count(Severity::Error) == 0)
            for (const GraphEdge &e : g.edges)
                QVERIFY(!e.broken);
        for (const GraphEdge &e : g.edges) {
            QVERIFY(e.broken ? (e.from < 0) != (e.to < 0) : e.from >= 0 && e.to >= 0);
            if (e.broken)
                QCOMPARE(e.unresolved, doc.text.mid(e.span.begin, e.span.end - e.span.begin));
        }
    }

    void keysSurviveEdits_data()
    {
        QTest::addColumn<QString>("path");
        const QDir examples(QStringLiteral(MPML3D_SOURCE_DIR "/examples"));
        for (const QString &f : examples.entryList({QStringLiteral("*.mpml3d")}, QDir::Files))
            QTest::newRow(qPrintable(f)) << examples.filePath(f);
        const QDir traces(QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces"));
        for (const QString &n : traces.entryList(QDir::Dirs | QDir::NoDotAndDotDot))
            QTest::newRow(qPrintable(n)) << traces.filePath(n + QStringLiteral("/script.mpml3d"));
    }

    // An edit of one attribute value, and an element added at the start of the body or of
    // a task, leave every other node's key as it was.
    void keysSurviveEdits()
    {
        QFETCH(QString, path);
        const QString text = readText(path);
        CheckResult check;
        const plot::Graph before = graphOf(text, &check);
        QVERIFY(before.nodes.size() > 2);
        const Document &doc = *check.document;

        // Each attribute of the body other than a name, edited on its own.
        int edits = 0;
        for (size_t i = 0; i < doc.elements.size(); ++i) {
            if (!inBody(doc, int(i)) && !doc.elements[i].is(lang::ElementKind::Body)) continue;
            for (const Attribute &a : doc.elements[i].attributes) {
                if (a.name == u"name") continue;
                QString edited = text;
                edited.insert(a.valueSpan.end,
                              a.name == u"priority" ? QStringLiteral("7") : QStringLiteral(" "));
                QCOMPARE(keys(graphOf(edited)), keys(before));
                ++edits;
            }
        }
        QVERIFY(edits > 0);

        // A task added first in the body.
        const Element &body = doc.element(check.plot->body());
        QString added = text;
        added.insert(body.startTag.end,
                     QStringLiteral("\n<Task name=\"zzAdded\"><Action>scene.wait(1)</Action>"
                                    "</Task>"));
        const plot::Graph after = graphOf(added);
        QCOMPARE(after.nodes.size(), before.nodes.size() + 2);
        QStringList afterKeys = keys(after);
        QVERIFY(afterKeys.removeOne(QStringLiteral("task:zzAdded")));
        QVERIFY(afterKeys.removeOne(QStringLiteral("task:zzAdded/Action0")));
        QCOMPARE(afterKeys, keys(before));

        // An action added first in the last task: the other tasks' nodes keep their keys.
        const int lastTask = check.plot->tasks().back();
        QString inTask = text;
        inTask.insert(doc.element(lastTask).startTag.end,
                      QStringLiteral("<Action>scene.wait(1)</Action>"));
        const plot::Graph changed = graphOf(inTask);
        const QString taskKey = before.nodes[size_t(before.nodeOf(lastTask))].key;
        QSet<QString> changedKeys;
        for (const GraphNode &n : changed.nodes)
            changedKeys.insert(n.key);
        // Only the unnamed nodes of that task, named by their place in it, may move.
        for (const GraphNode &n : before.nodes)
            if (!n.key.startsWith(taskKey + u'/'))
                QVERIFY2(changedKeys.contains(n.key), qPrintable(n.key));
    }

    // Names that resolve to nothing become broken edges at the reference, carrying the
    // name; so do references of the wrong kind and subactions that do not exist.
    void brokenEdges_data()
    {
        QTest::addColumn<QString>("body");
        QTest::addColumn<int>("kind");
        QTest::addColumn<QString>("unresolved");
        QTest::addColumn<bool>("missingSource");
        QTest::newRow("startImmediately")
            << "<Body startImmediately=\"a, nope\"><Task name=\"a\"><Action>scene.wait(1)"
               "</Action></Task></Body>"
            << int(GraphEdge::Kind::StartImmediately) << "nope" << false;
        QTest::newRow("startOn unknown")
            << "<Body startImmediately=\"a\"><Task name=\"a\" startOn=\"a.end, ghost.end\">"
               "<Action>scene.wait(1)</Action></Task></Body>"
            << int(GraphEdge::Kind::StartOn) << "ghost.end" << true;
        QTest::newRow("stopOn unknown perception")
            << "<Body startImmediately=\"a\"><Task name=\"a\" stopOn=\"noSuchPerception\">"
               "<Action>scene.wait(1)</Action></Task></Body>"
            << int(GraphEdge::Kind::StopOn) << "noSuchPerception" << true;
        QTest::newRow("startOn subaction of a task")
            << "<Body startImmediately=\"a\"><Task name=\"a\"><Action>"
               "scene.wait(1)</Action></Task><Task name=\"b\" startOn=\"a[3].begin\">"
               "<Action>scene.wait(1)</Action></Task></Body>"
            << int(GraphEdge::Kind::StartOn) << "a[3].begin" << true;
        QTest::newRow("startOn word beyond the utterance")
            << "<Body startImmediately=\"a\"><Task name=\"a\"><Action name=\"q\">"
               "yuki.speak(\"one two three\")</Action></Task><Task name=\"b\" "
               "startOn=\"q[4].begin\"><Action>scene.wait(1)</Action></Task></Body>"
            << int(GraphEdge::Kind::StartOn) << "q[4].begin" << true;
        QTest::newRow("startTask unknown")
            << "<Body startImmediately=\"a\"><Task name=\"a\"><Action>scene.startTask("
               "\"missing\")</Action></Task></Body>"
            << int(GraphEdge::Kind::StartTask) << "missing" << false;
        QTest::newRow("stopTask of an action")
            << "<Body startImmediately=\"a\"><Task name=\"a\"><Action name=\"w\">"
               "scene.wait(1)</Action><Action>scene.stopTask(\"w\")</Action></Task></Body>"
            << int(GraphEdge::Kind::StopTask) << "w" << false;
    }

    void brokenEdges()
    {
        QFETCH(QString, body);
        QFETCH(int, kind);
        QFETCH(QString, unresolved);
        QFETCH(bool, missingSource);
        CheckResult check;
        const plot::Graph g =
            graphOf(QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
                                   "</Entities></Head>%1</MPML3D>")
                        .arg(body),
                    &check);
        QVERIFY(check.count(Severity::Error) > 0);
        std::vector<const GraphEdge *> broken;
        for (const GraphEdge &e : g.edges)
            if (e.broken) broken.push_back(&e);
        QCOMPARE(broken.size(), size_t(1));
        const GraphEdge &e = *broken.front();
        QCOMPARE(int(e.kind), kind);
        QCOMPARE(e.unresolved, unresolved);
        QCOMPARE(check.document->text.mid(e.span.begin, e.span.end - e.span.begin), unresolved);
        QCOMPARE(e.from < 0, missingSource);
        QCOMPARE(e.to < 0, !missingSource);
        // The edge leads to an error the check reports there.
        const SourceMap &map = check.document->sourceMap();
        bool reported = false;
        for (const Diagnostic &d : check.diagnostics)
            reported =
                reported || (d.severity == Severity::Error &&
                             map.indexOf(d.range.start.line, d.range.start.column) <= e.span.end &&
                             map.indexOf(d.range.end.line, d.range.end.column) >= e.span.begin);
        QVERIFY(reported);
        // The resolved references of the same attribute still make their edges.
        if (kind == int(GraphEdge::Kind::StartImmediately))
            QVERIFY(std::any_of(g.edges.begin(), g.edges.end(), [](const GraphEdge &x) {
                return x.kind == GraphEdge::Kind::StartImmediately && !x.broken;
            }));
    }

    // Every edge kind and point the graph makes has a legend entry, described from the
    // registry's documentation of the attribute or command that makes it.
    void legend()
    {
        const auto legend = plot::graphLegend();
        const lang::Registry &r = lang::Registry::builtin();
        auto has = [&](GraphEdge::Kind k, GraphEdge::Point p) {
            return std::any_of(legend.begin(), legend.end(), [&](const plot::GraphLegendEntry &e) {
                return e.kind == k && e.point == p && !e.broken && !e.description.isEmpty();
            });
        };
        using K = GraphEdge::Kind;
        using P = GraphEdge::Point;
        QVERIFY(has(K::Contains, P::None));
        QVERIFY(has(K::StartImmediately, P::None));
        QVERIFY(has(K::StartTask, P::None));
        QVERIFY(has(K::StopTask, P::None));
        for (K k : {K::StartOn, K::StopOn})
            for (P p : {P::Begin, P::End, P::Word, P::Phase, P::Fires})
                QVERIFY(has(k, p));
        QVERIFY(std::any_of(legend.begin(), legend.end(),
                            [](const plot::GraphLegendEntry &e) { return e.broken; }));
        auto description = [&](K k, P p) {
            for (const auto &e : legend)
                if (e.kind == k && e.point == p && !e.broken) return e.description;
            return QString();
        };
        QCOMPARE(description(K::StartImmediately, P::None),
                 r.element(u"Body")->attribute(u"startImmediately")->doc);
        QCOMPARE(description(K::StartOn, P::End), r.element(u"Action")->attribute(u"startOn")->doc);
        QCOMPARE(description(K::StopOn, P::Word), r.element(u"Action")->attribute(u"stopOn")->doc);
        QCOMPARE(description(K::StartTask, P::None),
                 r.entityType(u"scene")->command(u"startTask")->doc);
        QCOMPARE(description(K::StopTask, P::None),
                 r.entityType(u"scene")->command(u"stopTask")->doc);
        // Each kind and point its own look.
        std::set<std::tuple<QString, int, int>> styles;
        for (const auto &e : legend) {
            const plot::GraphEdgeStyle s = plot::edgeStyle(e.kind, e.point, e.broken);
            QVERIFY(QRegularExpression(QStringLiteral("^#[0-9a-f]{6}$")).match(s.color).hasMatch());
            styles.insert({s.color, int(s.line), int(s.head)});
        }
        QCOMPARE(styles.size(), legend.size());
    }

    // The JSON has a node per graph node and an edge per edge, with the fields
    // `mpml3d graph` documents.
    void json()
    {
        const QString path = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");
        const CheckResult check = checkFile(path);
        QVERIFY(check.plot);
        const plot::Graph g = plot::buildGraph(*check.plot);
        QJsonParseError error;
        const QJsonDocument json = QJsonDocument::fromJson(plot::toJson(g, *check.plot), &error);
        QCOMPARE(error.error, QJsonParseError::NoError);
        const QJsonArray nodes = json[QStringLiteral("nodes")].toArray();
        const QJsonArray edges = json[QStringLiteral("edges")].toArray();
        QCOMPARE(size_t(nodes.size()), g.nodes.size());
        QCOMPARE(size_t(edges.size()), g.edges.size());
        const QJsonObject reply =
            nodes[g.nodeOf(check.plot->activityNamed(u"reply")->id)].toObject();
        QCOMPARE(reply[QStringLiteral("kind")].toString(), QStringLiteral("task"));
        QCOMPARE(reply[QStringLiteral("name")].toString(), QStringLiteral("reply"));
        QCOMPARE(reply[QStringLiteral("manager")].toString(), QStringLiteral("ken"));
        QCOMPARE(reply[QStringLiteral("priority")].toInt(), 2);
        QCOMPARE(reply[QStringLiteral("line")].toInt(), 45);
        int fires = 0;
        for (const QJsonValue &v : edges) {
            const QJsonObject e = v.toObject();
            if (e[QStringLiteral("point")].toString() != u"fires") continue;
            ++fires;
            QCOMPARE(e[QStringLiteral("kind")].toString(), QStringLiteral("startOn"));
            QCOMPARE(nodes[e[QStringLiteral("from")].toInt()][QStringLiteral("kind")].toString(),
                     QStringLiteral("perception"));
            QCOMPARE(e[QStringLiteral("to")].toInt(), reply[QStringLiteral("id")].toInt());
        }
        QCOMPARE(fires, 1);
    }

    // The DOT text names every node once and draws every edge, a broken one to a node of
    // its own; it is accepted by Graphviz when that is installed.
    void dot()
    {
        CheckResult check;
        const plot::Graph g = graphOf(
            QStringLiteral("<MPML3D><Head/><Body startImmediately=\"a, nobody\"><Task name=\"a\" "
                           "priority=\"3\"><Sequential><Action name=\"say\">scene.wait(1)"
                           "</Action></Sequential></Task><Task name=\"b\" startOn=\"say.end, "
                           "ghost.end\"><Action>scene.stopTask(a)</Action></Task></Body>"
                           "</MPML3D>"),
            &check);
        const QString dot = plot::toDot(g, *check.plot);
        for (size_t i = 0; i < g.nodes.size(); ++i)
            QCOMPARE(dot.count(QRegularExpression(QStringLiteral("\\bn%1 \\[label=").arg(i))), 1);
        // Every edge but the structure, which the nested clusters show.
        const auto links = std::count_if(g.edges.begin(), g.edges.end(), [](const GraphEdge &e) {
            return e.kind != GraphEdge::Kind::Contains;
        });
        QCOMPARE(dot.count(QStringLiteral(" -> ")), qsizetype(links));
        QVERIFY(dot.contains(QStringLiteral("subgraph cluster_n")));
        QVERIFY(dot.contains(QStringLiteral("priority 3")));
        QVERIFY(dot.contains(QStringLiteral("subgraph cluster_manager0")));
        const QString dotProgram = QStandardPaths::findExecutable(QStringLiteral("dot"));
        if (dotProgram.isEmpty()) QSKIP("Graphviz dot is not installed");
        QProcess p;
        p.start(dotProgram, {QStringLiteral("-Tplain")});
        QVERIFY(p.waitForStarted(30000));
        p.write(dot.toUtf8());
        p.closeWriteChannel();
        QVERIFY(p.waitForFinished(30000));
        QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
        QVERIFY(p.readAllStandardOutput().startsWith("graph "));
    }
};

QTEST_GUILESS_MAIN(TestGraph)
#include "tst_graph.moc"
