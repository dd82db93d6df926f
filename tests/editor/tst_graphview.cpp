// The plot graph view (issue 18): the layout by Graphviz dot (a node per plot element, no
// overlapping nodes, the same places after a small edit), the view linked with the editor
// through the workspace both ways, the live states of a played golden trace, the why of a
// queued task, export, and screenshots of a small and a 200-task plot. Under Xvfb.
#include "editor/graph/graphview.h"
#include "editor/graph/sourcelink.h"
#include "editor/scripteditor.h"
#include "graphscripts.h"
#include "player/playback.h"
#include "runtime/goldentraces.h"
#include "waits.h"
#include "workspace/workspace.h"

#include <QApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLineEdit>
#include <QListWidget>
#include <QPainter>
#include <QPicture>
#include <QSignalSpy>
#include <QStyleOptionGraphicsItem>
#include <QTemporaryDir>
#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::editor;
using namespace mpml3d::editor::graph;
using mpml3d::test::kEventTimeoutMs;
using plot::GraphEdge;
using plot::GraphNode;

namespace {

const QString kOutput = QStringLiteral(MPML3D_BUILD_DIR "/graphview-output");

/// Every pair of node rectangles apart; the first overlap in `why`.
bool noOverlaps(const QList<QRectF> &rects, QString *why)
{
    for (qsizetype i = 0; i < rects.size(); ++i)
        for (qsizetype j = i + 1; j < rects.size(); ++j)
            if (rects[i].intersects(rects[j])) {
                *why = QStringLiteral("nodes %1 and %2 overlap").arg(i).arg(j);
                return false;
            }
    return true;
}

/// A hand-made graph: the Body, a perception, two tasks in two lanes, one with a
/// Sequential of two actions; links of several kinds and a broken one.
plot::Graph handMade()
{
    plot::Graph g;
    auto node = [&](GraphNode::Kind k, const QString &label, int parent, int manager) {
        GraphNode n;
        n.kind = k;
        n.id = int(g.nodes.size()) + 10;
        n.parent = parent;
        n.manager = manager;
        n.label = label;
        n.key = QStringLiteral("%1:%2").arg(int(k)).arg(label);
        g.nodes.push_back(n);
        return int(g.nodes.size()) - 1;
    };
    auto edge = [&](GraphEdge::Kind k, GraphEdge::Point p, int from, int to) {
        GraphEdge e;
        e.kind = k;
        e.point = p;
        e.from = from;
        e.to = to;
        g.edges.push_back(e);
    };
    const int body = node(GraphNode::Kind::Start, QStringLiteral("Body"), -1, -1);
    const int drift = node(GraphNode::Kind::Perception, QStringLiteral("drift"), -1, -1);
    const int talk = node(GraphNode::Kind::Task, QStringLiteral("talk"), -1, 0);
    const int seq = node(GraphNode::Kind::Container, QStringLiteral("Sequential"), talk, 0);
    const int a1 = node(GraphNode::Kind::Action, QStringLiteral("yuki.speak"), seq, 0);
    const int a2 = node(GraphNode::Kind::Action, QStringLiteral("yuki.wait"), seq, 0);
    const int regain = node(GraphNode::Kind::Task, QStringLiteral("regain"), -1, 1);
    const int a3 = node(GraphNode::Kind::Action, QStringLiteral("ken.gaze"), regain, 1);
    edge(GraphEdge::Kind::StartImmediately, GraphEdge::Point::None, body, talk);
    edge(GraphEdge::Kind::Contains, GraphEdge::Point::None, talk, seq);
    edge(GraphEdge::Kind::Contains, GraphEdge::Point::None, seq, a1);
    edge(GraphEdge::Kind::Contains, GraphEdge::Point::None, seq, a2);
    edge(GraphEdge::Kind::Contains, GraphEdge::Point::None, regain, a3);
    edge(GraphEdge::Kind::StartOn, GraphEdge::Point::Fires, drift, regain);
    edge(GraphEdge::Kind::StopOn, GraphEdge::Point::Begin, regain, talk);
    edge(GraphEdge::Kind::StartOn, GraphEdge::Point::Word, a1, a3);
    GraphEdge broken;
    broken.kind = GraphEdge::Kind::StartOn;
    broken.from = -1;
    broken.to = a2;
    broken.broken = true;
    broken.unresolved = QStringLiteral("nosuch");
    g.edges.push_back(broken);
    return g;
}

/// A plot with two managers, for layoutDot's lane names.
std::shared_ptr<const plot::Plot> twoManagers()
{
    static const CheckResult c = checkText(
        QStringLiteral(
            "<MPML3D version=\"1.0\"><Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
            "</Entities></Head><Body/></MPML3D>"),
        QStringLiteral("two.mpml3d"));
    return c.plot;
}

std::optional<Layout> layOut(const plot::Graph &g, const plot::Plot &plot, QString *error = nullptr)
{
    Layouter layouter;
    std::optional<Layout> result;
    QObject::connect(&layouter, &Layouter::laidOut, [&](const Layout &l) { result = l; });
    QObject::connect(&layouter, &Layouter::failed, [&](const QString &m) {
        if (error) *error = m;
    });
    layouter.start(g, layoutDot(g, plot));
    if (!QTest::qWaitFor([&] { return !layouter.busy(); }, kEventTimeoutMs)) return std::nullopt;
    return result;
}

/// The examples and the golden trace cases: every script the graph must draw.
void addScriptRows()
{
    QTest::addColumn<QString>("path");
    const QDir examples(QStringLiteral(MPML3D_SOURCE_DIR "/examples"));
    for (const QString &f : examples.entryList({QStringLiteral("*.mpml3d")}, QDir::Files))
        QTest::newRow(qPrintable(f)) << examples.absoluteFilePath(f);
    const QDir traces(QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces"));
    for (const QString &d : traces.entryList(QDir::Dirs | QDir::NoDotAndDotDot))
        QTest::newRow(qPrintable(d))
            << traces.absoluteFilePath(d + QStringLiteral("/script.mpml3d"));
}

/// A workspace with one script open and in front, a graph view of it shown, an editor of it
/// linked to the workspace.
struct Studio
{
    explicit Studio(const QString &path, QSize size = {1024, 768})
        : workspace(dir.filePath(QStringLiteral("recovery")))
    {
        QString error;
        document = workspace.open(path, &error);
        if (!document) qWarning() << error;
        workspace.setFront(document);
        editor = new ScriptEditor(document);
        new SourceLink(editor, &workspace);
        editor->resize(600, 400);
        editor->show(); // QScintilla reports caret moves when it updates its view
        view = new GraphView(&workspace);
        view->resize(size);
        view->show();
    }
    ~Studio()
    {
        delete view;
        delete editor;
    }
    bool waitShown()
    {
        return QTest::qWaitFor([&] { return document->validationCurrent() && view->current(); },
                               kEventTimeoutMs);
    }
    QTemporaryDir dir;
    studio::Workspace workspace;
    studio::ScriptDocument *document = nullptr;
    ScriptEditor *editor = nullptr;
    GraphView *view = nullptr;
};

QHash<QString, QPointF> positions(const GraphScene *scene)
{
    QHash<QString, QPointF> out;
    for (const NodeItem *n : scene->nodes())
        out.insert(n->node().key, n->rect().center());
    return out;
}

QList<QRectF> nodeRects(const GraphScene *scene)
{
    QList<QRectF> rects;
    for (const NodeItem *n : scene->nodes())
        rects << n->rect();
    return rects;
}

NodeItem *nodeLabelled(const GraphScene *scene, const QString &label)
{
    for (NodeItem *n : scene->nodes())
        if (n->node().label == label) return n;
    return nullptr;
}

/// What the trace says of a task, as the graph shows it: "name state".
QStringList traceTaskStates(const QString &dir)
{
    QStringList out;
    const QList<QByteArray> lines =
        test::readAll(dir + QStringLiteral("/expected.jsonl")).split('\n');
    for (const QByteArray &line : lines) {
        const QJsonObject o = QJsonDocument::fromJson(line).object();
        const QString ev = o.value(u"ev").toString();
        if (!ev.startsWith(u"task.")) continue;
        const QString s = ev == u"task.preempt" ? QStringLiteral("preempted")
                          : ev == u"task.end"   ? QStringLiteral("finished")
                          : ev == u"task.stop"  ? QStringLiteral("stopped")
                                                : QStringLiteral("running");
        out << o.value(u"name").toString() + u' ' + s;
    }
    return out;
}

/// Hands each task and action event to a live model and takes it at once: the state the
/// graph shows after every event.
class Recorder : public player::PlayerObserver
{
public:
    explicit Recorder(LiveModel &live) : m_live(live) {}
    void taskChanged(const player::TaskEvent &e) override
    {
        m_live.taskChanged(e);
        m_live.take();
        if (e.state == player::TaskState::Queued) return; // the trace has no line for it
        const int n = m_live.graph().nodeOf(e.task);
        seen << e.name + u' ' + liveStateName(m_live.state(m_live.graph().nodes[size_t(n)].key));
    }
    void actionChanged(const player::ActionEvent &e) override
    {
        m_live.actionChanged(e);
        m_live.take();
    }
    QStringList seen;

private:
    LiveModel &m_live;
};

} // namespace

class TestGraphView : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QDir().mkpath(kOutput);
    }

    void layoutPlacesEveryNodeApart()
    {
        const plot::Graph g = handMade();
        QString error;
        const std::optional<Layout> l = layOut(g, *twoManagers(), &error);
        QVERIFY2(l, qPrintable(error));
        QCOMPARE(l->nodes.size(), qsizetype(g.nodes.size()));
        QList<QRectF> rects;
        for (const GraphNode &n : g.nodes) {
            QVERIFY2(l->nodes.contains(n.key), qPrintable(n.key));
            rects << l->nodes.value(n.key);
        }
        QString why;
        QVERIFY2(noOverlaps(rects, &why), qPrintable(why));
        // The tasks' and the container's clusters frame them; each lane its tasks.
        QVERIFY(l->frames.contains(g.nodes[2].key));
        QVERIFY(l->frames.contains(g.nodes[3].key));
        QVERIFY(l->frames.contains(QStringLiteral("lane:0")));
        QVERIFY(l->frames.contains(QStringLiteral("lane:1")));
        QVERIFY(!l->frames.value(QStringLiteral("lane:0"))
                     .intersects(l->frames.value(QStringLiteral("lane:1"))));
        QVERIFY(l->frames.value(g.nodes[2].key).contains(rects[4]));
        // Every link has a route, the broken one to the node that names what is missing.
        const QStringList keys = edgeKeys(g);
        for (size_t k = 0; k < g.edges.size(); ++k)
            if (g.edges[k].kind != GraphEdge::Kind::Contains)
                QVERIFY2(l->edges.contains(keys[qsizetype(k)]), qPrintable(keys[qsizetype(k)]));
    }

    void sceneDrawsEveryKindAndTheBrokenEdge()
    {
        const plot::Graph g = handMade();
        const std::optional<Layout> l = layOut(g, *twoManagers());
        QVERIFY(l);
        GraphScene scene;
        scene.setGraph(g, g, *l, {QStringLiteral("scene"), QStringLiteral("yuki")});
        QCOMPARE(scene.nodes().size(), qsizetype(g.nodes.size()));
        // Every link is drawn; the structure is the frames (toDot lays out no Contains edge).
        qsizetype links = 0;
        for (const GraphEdge &e : g.edges)
            links += e.kind != GraphEdge::Kind::Contains;
        qsizetype drawn = 0;
        for (const EdgeItem *e : scene.edges())
            drawn += e->edge().kind != GraphEdge::Kind::Contains;
        QCOMPARE(drawn, links);
        QVERIFY(scene.edges().last()->edge().broken);
        QSignalSpy broken(&scene, &GraphScene::brokenEdgeClicked);
        QCOMPARE(scene.nodeOfElement(14)->node().label, QStringLiteral("yuki.speak"));
        QCOMPARE(scene.find(QStringLiteral("YUKI")).size(), 2);
    }

    void collapsingHidesTheInsidesAndKeepsTheLinks()
    {
        const plot::Graph g = handMade();
        QHash<QString, int> hidden;
        const plot::Graph c = collapseGraph(g, {g.nodes[2].key}, &hidden);
        QCOMPARE(c.nodes.size(), g.nodes.size() - 3);
        QCOMPARE(hidden.value(g.nodes[2].key), 3);
        // The word link from the hidden action now leaves the collapsed task.
        bool found = false;
        for (const GraphEdge &e : c.edges)
            found =
                found || (e.kind == GraphEdge::Kind::StartOn && e.point == GraphEdge::Point::Word &&
                          c.nodes[size_t(e.from)].key == g.nodes[2].key);
        QVERIFY(found);
        for (const GraphEdge &e : c.edges)
            QVERIFY(e.broken || e.from != e.to);
    }

    void aMissingDotSaysSo()
    {
        const plot::Graph g = handMade();
        Layouter layouter;
        layouter.setProgram(QStringLiteral("/nonexistent/dot"));
        QSignalSpy failed(&layouter, &Layouter::failed);
        layouter.start(g, layoutDot(g, *twoManagers()));
        QVERIFY(failed.wait(kEventTimeoutMs));
        QVERIFY2(failed.at(0).at(0).toString().contains(QStringLiteral("Graphviz")),
                 qPrintable(failed.at(0).at(0).toString()));
    }

    void anchoringKeepsSharedNodesInPlace()
    {
        Layout a, b;
        a.nodes.insert(QStringLiteral("x"), QRectF(100, 100, 10, 10));
        a.nodes.insert(QStringLiteral("y"), QRectF(200, 100, 10, 10));
        b.nodes.insert(QStringLiteral("x"), QRectF(0, 0, 10, 10));
        b.nodes.insert(QStringLiteral("y"), QRectF(100, 0, 10, 10));
        b.nodes.insert(QStringLiteral("z"), QRectF(50, 50, 10, 10));
        anchorTo(b, a);
        QCOMPARE(b.nodes.value(QStringLiteral("x")), a.nodes.value(QStringLiteral("x")));
        QCOMPARE(b.nodes.value(QStringLiteral("z")), QRectF(150, 150, 10, 10));
    }

    void everyPlotElementHasANodeApart_data() { addScriptRows(); }
    void everyPlotElementHasANodeApart()
    {
        QFETCH(QString, path);
        Studio studio(path);
        QVERIFY(studio.document);
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        const plot::Plot &plot = *studio.view->shownCheck()->result.plot;
        GraphScene *scene = studio.view->scene();
        QCOMPARE(scene->nodes().size(), qsizetype(plot::buildGraph(plot).nodes.size()));
        for (const plot::Activity &a : plot.activities()) {
            NodeItem *n = scene->nodeOfElement(a.id);
            QVERIFY2(n && n->node().id == a.id, qPrintable(QString::number(a.id)));
        }
        for (const plot::Perception &p : plot.perceptions()) {
            NodeItem *n = scene->nodeOfElement(p.id);
            QVERIFY2(n && n->node().id == p.id, qPrintable(p.name.toString()));
        }
        QString why;
        QVERIFY2(noOverlaps(nodeRects(scene), &why), qPrintable(why));
    }

    void aOneAttributeEditKeepsEveryPlace()
    {
        Studio studio(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        const QHash<QString, QPointF> before = positions(studio.view->scene());
        const int layouts = studio.view->layoutCount();
        const auto oldCheck = studio.view->shownCheck();
        // A weight of a Selected's child, then a task's priority: values, not structure.
        for (const auto &[from, to] :
             {std::pair(QStringLiteral("weight=\"2\""), QStringLiteral("weight=\"3\"")),
              std::pair(QStringLiteral("priority=\"2\""), QStringLiteral("priority=\"4\""))}) {
            const qsizetype at = studio.document->text().indexOf(from);
            QVERIFY(at > 0);
            studio.document->replace(at, from.size(), to);
            QVERIFY(studio.waitShown());
        }
        QVERIFY(studio.view->shownCheck() != oldCheck);
        QCOMPARE(studio.view->layoutCount(), layouts);
        QCOMPARE(positions(studio.view->scene()), before);
        NodeItem *reply = nodeLabelled(studio.view->scene(), QStringLiteral("reply"));
        QVERIFY(reply);
        QCOMPARE(reply->node().priority, 4);
    }

    void addingATaskKeepsTheOthersNearTheirPlaces()
    {
        Studio studio(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        const int layouts = studio.view->layoutCount();
        const qsizetype at = studio.document->text().indexOf(QStringLiteral("  </Body>"));
        studio.document->replace(
            at, 0,
            QStringLiteral("    <Task name=\"extra\" startOn=\"farewell.end\"><Action> ken.wait(1) "
                           "</Action></Task>\n"));
        QTRY_VERIFY_WITH_TIMEOUT(studio.view->layoutCount() > layouts && studio.view->current(),
                                 kEventTimeoutMs);
        QVERIFY(nodeLabelled(studio.view->scene(), QStringLiteral("extra")));
        QString why;
        QVERIFY2(noOverlaps(nodeRects(studio.view->scene()), &why), qPrintable(why));
    }

    void selectingANodeSelectsItsSourceAndTheCaretItsNode()
    {
        Studio studio(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        QVERIFY(QTest::qWaitForWindowExposed(studio.view));
        const auto check = studio.view->shownCheck();
        // Node -> text: a click on an action selects its element in the editor.
        NodeItem *beat = nodeLabelled(studio.view->scene(), QStringLiteral("yukiBeat"));
        QVERIFY(beat);
        ZoomView *v = studio.view->view();
        v->centerOn(beat);
        QTest::mouseClick(v->viewport(), Qt::LeftButton, {},
                          v->mapFromScene(beat->rect().center()));
        QCOMPARE(studio.workspace.selection().activity, beat->node().id);
        const script::Span span = check->result.plot->activity(beat->node().id)->span;
        QCOMPARE(qsizetype(studio.editor->SendScintilla(QsciScintilla::SCI_GETSELECTIONSTART)),
                 check->byteOffset(span.begin));
        QCOMPARE(qsizetype(studio.editor->SendScintilla(QsciScintilla::SCI_GETSELECTIONEND)),
                 check->byteOffset(span.end));
        QVERIFY(beat->selectedNode());
        // Text -> node: the caret inside the task "reply" (not in one of its actions).
        const plot::Activity *reply = check->result.plot->activityNamed(u"reply");
        QVERIFY(reply);
        studio.editor->SendScintilla(
            QsciScintilla::SCI_GOTOPOS,
            static_cast<unsigned long>(check->byteOffset(reply->span.begin + 5)));
        // (QScintilla reports the caret's move when it updates its view, after the call.)
        QTRY_COMPARE_WITH_TIMEOUT(studio.workspace.selection().activity, reply->id,
                                  kEventTimeoutMs);
        QVERIFY(studio.view->scene()->nodeOfElement(reply->id)->selectedNode());
        QVERIFY(!beat->selectedNode());
        // Outside every activity: nothing selected.
        studio.editor->SendScintilla(QsciScintilla::SCI_GOTOPOS, 0UL);
        QTRY_COMPARE_WITH_TIMEOUT(studio.workspace.selection().activity, -1, kEventTimeoutMs);
    }

    void diagnosticsAreBadgesAndBrokenLinksLeadToTheProblem()
    {
        Studio studio(QStringLiteral(MPML3D_SOURCE_DIR
                                     "/tests/mpml/cases/unresolved-references/script.mpml3d"));
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        GraphScene *scene = studio.view->scene();
        int badges = 0;
        for (const NodeItem *n : scene->nodes())
            badges += n->errors();
        QVERIFY(badges > 0);
        EdgeItem *broken = nullptr;
        for (EdgeItem *e : scene->edges())
            if (e->edge().broken) broken = e;
        QVERIFY(broken);
        QSignalSpy reveal(&studio.workspace, &studio::Workspace::revealRequested);
        ZoomView *v = studio.view->view();
        const QPointF on = broken->path().pointAtPercent(0.5);
        v->centerOn(on);
        QTest::mouseClick(v->viewport(), Qt::LeftButton, {}, v->mapFromScene(on));
        QCOMPARE(reveal.size(), 1);
        QCOMPARE(reveal.at(0).at(1).toLongLong(),
                 studio.view->shownCheck()->byteOffset(broken->edge().span.begin));
    }

    void liveStatesFollowTheTrace_data() { test::addGoldenTraceRows(); }
    void liveStatesFollowTheTrace()
    {
        QFETCH(QString, dir);
        test::GoldenCase c = test::loadGoldenCase(dir);
        QVERIFY(!hasErrors(c.check.diagnostics));
        LiveModel live;
        live.setPlot(c.check.plot);
        Recorder recorder(live);
        player::Player p(c.check.plot, c.options);
        if (c.input) p.setInput(*c.input);
        p.addObserver(&recorder);
        p.start();
        for (int i = 0; i < 60 * 120 && !p.finished(); ++i)
            p.step();
        QCOMPARE(recorder.seen, traceTaskStates(dir));
    }

    void thePlayedGraphShowsTheFinalStates()
    {
        const QString dir =
            QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces/preempt-continue");
        Studio studio(dir + QStringLiteral("/script.mpml3d"));
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        const auto played =
            studio.workspace.play(studio.document, dir + QStringLiteral("/input.txt"));
        QVERIFY2(played.started, qPrintable(played.message));
        player::Playback *playback = studio.workspace.playback();
        playback->pause();
        playback->advance(1.6); // regain runs, talk is preempted
        GraphScene *scene = studio.view->scene();
        QCOMPARE(nodeLabelled(scene, QStringLiteral("talk"))->state(), LiveState::Preempted);
        QCOMPARE(nodeLabelled(scene, QStringLiteral("regain"))->state(), LiveState::Running);
        QVERIFY(studio.view->runningNow().contains(
            nodeLabelled(scene, QStringLiteral("regain"))->node().key));
        QVERIFY2(studio.view->toolTipOf(nodeLabelled(scene, QStringLiteral("talk"))->node().key)
                     .contains(QStringLiteral("Preempted by regain (priority 5)")),
                 qPrintable(studio.view->toolTipOf(
                     nodeLabelled(scene, QStringLiteral("talk"))->node().key)));
        // drift fired at 1.5 s and its link carried it: both still lit.
        NodeItem *drift = nodeLabelled(scene, QStringLiteral("drift"));
        QVERIFY(drift->flash() > 0);
        bool lit = false;
        for (const EdgeItem *e : scene->edges())
            lit = lit || (e->lit() > 0 && e->edge().from == drift->index());
        QVERIFY(lit);
        // The running list jumps to its node.
        auto *running = studio.view->findChild<QListWidget *>(QStringLiteral("runningNow"));
        QVERIFY(running && running->count() >= 1);
        QTest::mouseClick(running->viewport(), Qt::LeftButton, {},
                          running->visualItemRect(running->item(0)).center());
        QCOMPARE(studio.workspace.selection().activity,
                 nodeLabelled(scene, QStringLiteral("regain"))->node().id);
        QImage shot = studio.view->grab().toImage();
        QVERIFY(shot.save(kOutput + QStringLiteral("/live-preempt-1024x768.png")));
        playback->advance(5);
        QCOMPARE(nodeLabelled(scene, QStringLiteral("talk"))->state(), LiveState::Finished);
        QCOMPARE(nodeLabelled(scene, QStringLiteral("regain"))->state(), LiveState::Finished);
        QVERIFY(studio.view->runningNow().isEmpty());
    }

    void aQueuedTaskSaysWhatItWaitsBehind()
    {
        test::GoldenCase c = test::loadGoldenCase(
            QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces/equal-priority-queues"));
        LiveModel live;
        live.setPlot(c.check.plot);
        player::Player p(c.check.plot, c.options);
        p.addObserver(&live);
        p.start();
        live.take();
        const plot::Graph &g = live.graph();
        const int b = g.nodeOf(c.check.plot->activityNamed(u"b")->id);
        QCOMPARE(live.state(g.nodes[size_t(b)].key), LiveState::Queued);
        const player::Player::Snapshot snapshot = p.snapshot();
        const QString why = whyText(*c.check.plot, g, b, LiveState::Queued, &snapshot);
        QVERIFY2(why.contains(QStringLiteral("Queued behind c (priority 2)")), qPrintable(why));
        // A task nothing has started yet waits for its link; a silent perception says why.
        test::GoldenCase pc = test::loadGoldenCase(
            QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces/preempt-continue"));
        LiveModel live2;
        live2.setPlot(pc.check.plot);
        player::Player p2(pc.check.plot, pc.options);
        p2.start();
        const player::Player::Snapshot s2 = p2.snapshot();
        const plot::Graph &g2 = live2.graph();
        const QString waits =
            whyText(*pc.check.plot, g2, g2.nodeOf(pc.check.plot->activityNamed(u"regain")->id),
                    LiveState::Idle, &s2);
        QVERIFY2(waits.contains(QStringLiteral("startOn waiting for drift")), qPrintable(waits));
        const QString silent =
            whyText(*pc.check.plot, g2, g2.nodeOf(pc.check.plot->perceptionNamed(u"drift")->id),
                    LiveState::Idle, &s2);
        QVERIFY2(silent.contains(QStringLiteral("user.attention < 0.3")) &&
                     silent.contains(QStringLiteral("user.attention = ")),
                 qPrintable(silent));
    }

    // Every kind of edge, lit or not, long and straight, long and winding, or a line.
    static QList<std::tuple<QString, plot::GraphEdge, QPainterPath, qreal>> longEdges(qreal length)
    {
        using K = plot::GraphEdge::Kind;
        using P = plot::GraphEdge::Point;
        const QList<std::pair<K, P>> kinds = {
            {K::Contains, P::None}, {K::StartImmediately, P::None},
            {K::StartOn, P::Begin}, {K::StartOn, P::End},
            {K::StartOn, P::Word},  {K::StartOn, P::Phase},
            {K::StartOn, P::Fires}, {K::StopOn, P::End},
            {K::StopOn, P::Word},   {K::StartTask, P::None},
            {K::StopTask, P::None}};
        QPainterPath straight(QPointF(50, 10));
        straight.cubicTo(QPointF(52, length / 3), QPointF(48, 2 * length / 3), QPointF(50, length));
        QPainterPath winding(QPointF(50, 10));
        for (int i = 0; i < 8; ++i) {
            const qreal y = 10 + (length - 10) * i / 8, dy = (length - 10) / 8;
            winding.cubicTo(QPointF(i % 2 ? 10 : 90, y + dy / 3),
                            QPointF(i % 2 ? 90 : 10, y + 2 * dy / 3), QPointF(50, y + dy));
        }
        QPainterPath line(QPointF(20, 10));
        line.lineTo(QPointF(80, length));
        QList<std::tuple<QString, plot::GraphEdge, QPainterPath, qreal>> edges;
        for (const auto &[kind, point] : kinds)
            for (const auto &[name, path] :
                 {std::pair{"straight", straight}, std::pair{"winding", winding},
                  std::pair{"line", line}})
                for (const qreal lit : {0.0, 1.0}) {
                    plot::GraphEdge e;
                    e.kind = kind;
                    e.point = point;
                    e.from = 0;
                    e.to = 1;
                    edges.append({QStringLiteral("%1 %2 %3 lit %4")
                                      .arg(int(kind))
                                      .arg(int(point))
                                      .arg(QLatin1String(name))
                                      .arg(lit),
                                  e, path, lit});
                }
        return edges;
    }

    void aLongEdgeRepaintsOnlyNearTheExposedArea()
    {
        // A repaint of a little of a long edge (a node's state changed beside it) draws
        // what lies near that area, not the whole line (filling it whole took milliseconds
        // per edge on a large plot).
        constexpr qreal kLength = 10000;
        for (const auto &[name, e, path, lit] : longEdges(kLength)) {
            EdgeItem item(e, 0, path, path.pointAtPercent(1), path.pointAtPercent(0.99));
            item.setLit(lit);
            const QPointF mid = path.pointAtPercent(0.5);
            QStyleOptionGraphicsItem option;
            option.exposedRect = QRectF(mid - QPointF(50, 50), QSizeF(100, 100));
            QPicture picture;
            QPainter p(&picture);
            item.paint(&p, &option, nullptr);
            p.end();
            const QRect drawn = picture.boundingRect();
            QVERIFY2(!drawn.isEmpty(), qPrintable(name));
            QVERIFY2(drawn.intersects(option.exposedRect.toAlignedRect()), qPrintable(name));
            QVERIFY2(drawn.height() < 600 && drawn.width() < 600,
                     qPrintable(QStringLiteral("%1: drew %2x%3 at %4,%5")
                                    .arg(name)
                                    .arg(drawn.width())
                                    .arg(drawn.height())
                                    .arg(drawn.x())
                                    .arg(drawn.y())));
        }
    }

    void anEdgeLooksAsItsPenDrawsIt()
    {
        // Drawn in pieces, an edge has the pixels its pen draws along the whole path.
        for (const auto &[name, e, path, lit] : longEdges(1500)) {
            EdgeItem item(e, 0, path, std::nullopt, {});
            item.setLit(lit);
            QImage ours(100, 1520, QImage::Format_ARGB32_Premultiplied);
            QImage pen = ours;
            ours.fill(Qt::white);
            pen.fill(Qt::white);
            QStyleOptionGraphicsItem option;
            option.exposedRect = item.boundingRect();
            {
                QPainter p(&ours);
                p.setRenderHint(QPainter::Antialiasing);
                item.paint(&p, &option, nullptr);
            }
            const EdgeStyle style = qtEdgeStyle(e.kind, e.point, false);
            QColor colour = style.colour;
            if (lit > 0)
                colour = QColor::fromRgbF(colour.redF() + (1 - colour.redF()) * 0.3, 0.8, 0);
            {
                QPainter p(&pen);
                p.setRenderHint(QPainter::Antialiasing);
                p.setPen(QPen(colour, style.width + 3 * lit, style.dash, Qt::RoundCap));
                p.drawPath(path);
            }
            int inked = 0, differ = 0;
            for (int y = 0; y < ours.height(); ++y)
                for (int x = 0; x < ours.width(); ++x) {
                    const QRgb a = ours.pixel(x, y), b = pen.pixel(x, y);
                    if (b != qRgb(255, 255, 255)) ++inked;
                    if (std::abs(qRed(a) - qRed(b)) > 64 || std::abs(qGreen(a) - qGreen(b)) > 64 ||
                        std::abs(qBlue(a) - qBlue(b)) > 64)
                        ++differ;
                }
            QVERIFY2(inked > 1000, qPrintable(name));
            QVERIFY2(
                differ * 100 < inked,
                qPrintable(
                    QStringLiteral("%1: %2 of %3 pixels differ").arg(name).arg(differ).arg(inked)));
        }
    }

    void searchZoomFitAndExport()
    {
        Studio studio(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        QCOMPARE(studio.view->search(QStringLiteral("LOOKAT")), 1); // yukiLookAtKen
        QVERIFY(nodeLabelled(studio.view->scene(), QStringLiteral("yukiLookAtKen"))->found());
        ZoomView *v = studio.view->view();
        const qreal z = v->zoom();
        v->setFocus();
        QTest::keyClick(v, Qt::Key_Plus, Qt::ControlModifier);
        QVERIFY(v->zoom() > z);
        QTest::keyClick(v, Qt::Key_F);
        QVERIFY(qAbs(v->zoom() - z) < 1e-6);
        studio.view->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(studio.view));
        v->setFocus();
        QTest::keyClick(v, Qt::Key_F, Qt::ControlModifier);
        QTRY_VERIFY_WITH_TIMEOUT(studio.view->findChild<QLineEdit *>()->hasFocus(),
                                 kEventTimeoutMs);
        const QString svg = kOutput + QStringLiteral("/yuki-and-ken.svg");
        const QString png = kOutput + QStringLiteral("/yuki-and-ken.png");
        QVERIFY(studio.view->exportSvg(svg));
        QVERIFY(studio.view->exportPng(png));
        QVERIFY(test::readAll(svg).contains("<svg"));
        QVERIFY(!QImage(png).isNull());
    }

    void collapsingATaskHidesItsActions()
    {
        Studio studio(QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d"));
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        NodeItem *intro = nodeLabelled(studio.view->scene(), QStringLiteral("intro"));
        const QString key = intro->node().key;
        const qsizetype all = studio.view->scene()->nodes().size();
        studio.view->setCollapsed(key, true);
        QTRY_VERIFY_WITH_TIMEOUT(studio.view->scene()->nodes().size() < all, kEventTimeoutMs);
        QVERIFY(studio.view->scene()->nodeByKey(key)->hiddenCount() > 0);
        QVERIFY(!nodeLabelled(studio.view->scene(), QStringLiteral("yukiBeat")));
        const plot::Plot &plot = *studio.view->shownCheck()->result.plot;
        QCOMPARE(
            studio.view->scene()->nodeOfElement(plot.activityNamed(u"yukiBeat")->id)->node().key,
            key);
    }

    void screenshots_data()
    {
        QTest::addColumn<QString>("name");
        QTest::addColumn<QSize>("size");
        QTest::newRow("yuki-and-ken 1024x768")
            << QStringLiteral("yuki-and-ken") << QSize(1024, 768);
        QTest::newRow("200 tasks 1024x768") << QStringLiteral("200tasks") << QSize(1024, 768);
        QTest::newRow("200 tasks 1600x1000") << QStringLiteral("200tasks") << QSize(1600, 1000);
    }
    void screenshots()
    {
        QFETCH(QString, name);
        QFETCH(QSize, size);
        QString path = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");
        QTemporaryDir dir;
        if (name == u"200tasks") {
            path = dir.filePath(QStringLiteral("large.mpml3d"));
            QFile f(path);
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(test::largePlot(200).toUtf8());
        }
        Studio studio(path, size);
        QVERIFY2(studio.waitShown(), qPrintable(studio.view->status()));
        QVERIFY(!hasErrors(studio.view->shownCheck()->result.diagnostics));
        QString why;
        QVERIFY2(noOverlaps(nodeRects(studio.view->scene()), &why), qPrintable(why));
        QVERIFY(QTest::qWaitForWindowExposed(studio.view));
        const QString file =
            kOutput +
            QStringLiteral("/%1-%2x%3.png").arg(name).arg(size.width()).arg(size.height());
        QVERIFY(studio.view->grab().toImage().save(file));
        qInfo() << "screenshot" << file;
    }
};

QTEST_MAIN(TestGraphView)
#include "tst_graphview.moc"
