// Debugging in the plot graph view (issue 18): breakpoints set from a node's context menu and
// F9, marked on their nodes, written beside the script; a run that hits one pauses with the
// node framed and selected and its source selected in the editor; Disable All; Fire Now from
// the menu; the timeline's cursor dragged back shows the graph as a fresh run has it at that
// time. Screenshots go to graphview-output/. Under Xvfb.
#include "editor/eventlog.h"
#include "editor/graph/breakpointgutter.h"
#include "editor/graph/graphview.h"
#include "editor/graph/sourcelink.h"
#include "editor/inputpanel.h"
#include "editor/mainwindow.h"
#include "editor/scripteditor.h"
#include "editor/stateinspector.h"
#include "player/playback.h"
#include "waits.h"
#include "workspace/workspace.h"

#include <QAction>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QSettings>
#include <QSignalSpy>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTreeWidget>
#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::editor;
using namespace mpml3d::editor::graph;
using mpml3d::test::kEventTimeoutMs;
using studio::Breakpoint;
using namespace Qt::StringLiterals;

namespace {

const QString kOutput = QStringLiteral(MPML3D_BUILD_DIR "/graphview-output");
const QString kExample = QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d");
const QByteArray kInput = "2.0 user.attention 0.2\n9.0 user.saysWord \"stop\"\n";

/// A copy of the example (and an input file) open in a workspace, in front, with an editor
/// linked to the workspace and a graph view, played on a virtual clock.
struct Studio
{
    Studio() : workspace(dir.filePath(QStringLiteral("recovery")))
    {
        script = dir.filePath(QStringLiteral("regain.mpml3d"));
        input = dir.filePath(QStringLiteral("input.txt"));
        QFile::copy(kExample, script);
        QFile(script).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
        QFile in(input);
        if (in.open(QIODevice::WriteOnly)) in.write(kInput);
        in.close();
        workspace.playback()->setClock(&clock);
        QString error;
        document = workspace.open(script, &error);
        if (!document) qWarning() << error;
        workspace.setFront(document);
        editor = new ScriptEditor(document);
        new SourceLink(editor, &workspace);
        editor->resize(600, 400);
        editor->show();
        view = new GraphView(&workspace);
        view->resize(1024, 768);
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
    NodeItem *node(const QString &key) const { return view->scene()->nodeByKey(key); }
    /// Plays on in readings of `chunk` s until the playback pauses or `seconds` passed.
    void playUntilPaused(double seconds, double chunk = 0.5)
    {
        for (double t = 0; t < seconds && workspace.playback()->running(); t += chunk)
            clock.advance(chunk);
    }
    QAction *action(const QString &text) const
    {
        for (QAction *a : view->debugActions())
            if (a->text() == text) return a;
        return nullptr;
    }

    player::VirtualClock clock; // outlives the workspace
    QTemporaryDir dir;
    QString script, input;
    studio::Workspace workspace;
    studio::ScriptDocument *document = nullptr;
    ScriptEditor *editor = nullptr;
    GraphView *view = nullptr;
};

QAction *menuAction(QMenu *menu, const QString &text)
{
    for (QAction *a : menu->actions())
        if (a->text() == text) return a;
    return nullptr;
}

/// Every node's live state, by key.
QHash<QString, LiveState> nodeStates(const GraphScene *scene)
{
    QHash<QString, LiveState> out;
    for (const NodeItem *n : scene->nodes())
        out.insert(n->node().key, n->state());
    return out;
}

} // namespace

class TestDebugView : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
        QDir().mkpath(kOutput);
    }

    void breakpointsFromTheMenu()
    {
        Studio s;
        QVERIFY2(s.waitShown(), qPrintable(s.view->status()));
        const QString talk = QStringLiteral("task:talk");
        QVERIFY(s.node(talk));
        QCOMPARE(s.node(talk)->breakpointMark(), NodeItem::Mark::None);
        std::unique_ptr<QMenu> menu(s.view->nodeMenu(talk));
        QVERIFY(menu);
        QAction *starts = menuAction(menu.get(), QStringLiteral("Break when it starts"));
        QVERIFY(starts && starts->isCheckable() && !starts->isChecked());
        QVERIFY(menuAction(menu.get(), QStringLiteral("Break when it is preempted")));
        QVERIFY(!menuAction(menu.get(), QStringLiteral("Break when it fires")));
        starts->trigger();
        QCOMPARE(s.node(talk)->breakpointMark(), NodeItem::Mark::Active);
        QVERIFY(s.view->toolTipOf(talk).contains(QStringLiteral("Break when it starts")));
        QVERIFY(QFileInfo::exists(studio::BreakpointSet::sidecarPath(s.script)));
        // Again: checked, and it can be switched off and on.
        menu.reset(s.view->nodeMenu(talk));
        QVERIFY(menuAction(menu.get(), QStringLiteral("Break when it starts"))->isChecked());
        menuAction(menu.get(), QStringLiteral("    Disable this breakpoint"))->trigger();
        QCOMPARE(s.node(talk)->breakpointMark(), NodeItem::Mark::Off);
        menu.reset(s.view->nodeMenu(talk));
        menuAction(menu.get(), QStringLiteral("    Enable this breakpoint"))->trigger();
        QCOMPARE(s.node(talk)->breakpointMark(), NodeItem::Mark::Active);
        // A perception breaks when it fires; Fire Now needs a run.
        menu.reset(s.view->nodeMenu(QStringLiteral("perception:userDrifts")));
        QVERIFY(menu);
        QVERIFY(menuAction(menu.get(), QStringLiteral("Break when it fires")));
        QVERIFY(!menuAction(menu.get(), QStringLiteral("Break when it starts")));
        QVERIFY(!menuAction(menu.get(), QStringLiteral("Fire Now"))->isEnabled());
        // Actions have none.
        for (const NodeItem *n : s.view->scene()->nodes())
            if (n->node().kind == plot::GraphNode::Kind::Action)
                QVERIFY(!s.view->nodeMenu(n->node().key));
        // F9 on the selected node, Ctrl+F9 turns them all off and on.
        QAction *toggle = s.action(QStringLiteral("Toggle Breakpoint"));
        QAction *disableAll = s.action(QStringLiteral("Disable All Breakpoints"));
        QVERIFY(toggle && disableAll && s.action(QStringLiteral("Fire Now")));
        QCOMPARE(toggle->shortcut(), QKeySequence(Qt::Key_F9));
        QCOMPARE(disableAll->shortcut(), QKeySequence(Qt::CTRL | Qt::Key_F9));
        s.workspace.selectActivity(s.node(QStringLiteral("perception:userDrifts"))->node().id);
        QVERIFY(toggle->isEnabled());
        toggle->trigger();
        QCOMPARE(s.node(QStringLiteral("perception:userDrifts"))->breakpointMark(),
                 NodeItem::Mark::Active);
        disableAll->trigger();
        QVERIFY(s.view->breakpoints()->allDisabled());
        QCOMPARE(s.node(talk)->breakpointMark(), NodeItem::Mark::Off);
        QCOMPARE(s.node(QStringLiteral("perception:userDrifts"))->breakpointMark(),
                 NodeItem::Mark::Off);
        QVERIFY(s.view->grab().toImage().save(kOutput +
                                              QStringLiteral("/breakpoints-off-1024x768.png")));
        disableAll->trigger();
        QCOMPARE(s.node(talk)->breakpointMark(), NodeItem::Mark::Active);
        // An action selected: F9 has nothing to set.
        for (const NodeItem *n : s.view->scene()->nodes())
            if (n->node().kind == plot::GraphNode::Kind::Action) {
                s.workspace.selectActivity(n->node().id);
                break;
            }
        QVERIFY(!toggle->isEnabled());
    }

    void theEditorGutterSetsThem()
    {
        Studio s;
        QVERIFY2(s.waitShown(), qPrintable(s.view->status()));
        auto *gutter = new BreakpointGutter(s.editor, &s.workspace);
        const QStringList lines = s.document->text().split(u'\n');
        auto lineOf = [&](const QString &start) {
            for (int i = 0; i < lines.size(); ++i)
                if (lines[i].trimmed().startsWith(start)) return i + 1;
            return 0;
        };
        const int regain = lineOf(QStringLiteral("<Task name=\"regain\""));
        const int drifts = lineOf(QStringLiteral("<Perception name=\"userDrifts\""));
        QVERIFY(regain > 0 && drifts > 0);
        QCOMPARE(gutter->keyAtLine(regain), QStringLiteral("task:regain"));
        QCOMPARE(gutter->keyAtLine(regain + 1), QString()); // an action's line: none
        QVERIFY(!gutter->toggleAtLine(regain + 1));
        QVERIFY(gutter->toggleAtLine(regain));
        QVERIFY(gutter->toggleAtLine(drifts));
        QVERIFY(
            s.view->breakpoints()->stopsAt(QStringLiteral("task:regain"), Breakpoint::On::Start));
        QVERIFY(s.view->breakpoints()->stopsAt(QStringLiteral("perception:userDrifts"),
                                               Breakpoint::On::Fire));
        QCOMPARE(gutter->markedLines(), (QList<int>{drifts, regain}));
        QCOMPARE(s.node(QStringLiteral("task:regain"))->breakpointMark(), NodeItem::Mark::Active);
        // Set in the graph: marked in the gutter; removed: gone.
        s.view->breakpoints()->set(QStringLiteral("task:talk"), Breakpoint::On::Preempt, true);
        QVERIFY(gutter->markedLines().contains(lineOf(QStringLiteral("<Task name=\"talk\""))));
        QVERIFY(s.editor->grab().save(kOutput + QStringLiteral("/gutter.png")));
        QVERIFY(gutter->toggleAtLine(regain));
        QVERIFY(!gutter->markedLines().contains(regain));
    }

    void aHitShowsTheNodeAndItsSource()
    {
        Studio s;
        QVERIFY2(s.waitShown(), qPrintable(s.view->status()));
        const QString regain = QStringLiteral("task:regain");
        s.view->breakpoints()->set(regain, Breakpoint::On::Start, true);
        QVERIFY(s.workspace.play(s.document, s.input).started);
        s.playUntilPaused(20);
        QVERIFY(!s.workspace.playback()->running());
        QCOMPARE(s.view->hitNode(), regain);
        QVERIFY(s.node(regain)->hit());
        QCOMPARE(s.workspace.selection().activity, s.node(regain)->node().id);
        QVERIFY(s.node(regain)->selectedNode());
        QVERIFY2(s.editor->selectedText().startsWith(QStringLiteral("<Task name=\"regain\"")),
                 qPrintable(s.editor->selectedText()));
        QCOMPARE(s.node(regain)->state(), LiveState::Running);
        QCOMPARE(s.node(QStringLiteral("task:talk"))->state(), LiveState::Preempted);
        QVERIFY(s.view->grab().toImage().save(kOutput +
                                              QStringLiteral("/breakpoint-hit-1024x768.png")));
        // Continue: the frame goes, the run goes on.
        s.workspace.playback()->play();
        QVERIFY(s.view->hitNode().isEmpty());
        QVERIFY(!s.node(regain)->hit());
        s.clock.advance(0.5);
        QVERIFY(s.workspace.playback()->player()->time() > 2.4);
    }

    void fireNowFromTheMenu()
    {
        Studio s;
        QVERIFY2(s.waitShown(), qPrintable(s.view->status()));
        QVERIFY(s.workspace.play(s.document).started); // no input: nothing drifts
        s.workspace.playback()->pause();
        s.workspace.playback()->seek(30);
        std::unique_ptr<QMenu> menu(s.view->nodeMenu(QStringLiteral("perception:userDrifts")));
        QAction *fire = menuAction(menu.get(), QStringLiteral("Fire Now"));
        QVERIFY(fire && fire->isEnabled());
        fire->trigger();
        QCOMPARE(s.node(QStringLiteral("task:regain"))->state(), LiveState::Idle);
        s.workspace.playback()->stepOnce(); // it fires at the next step
        QCOMPARE(s.node(QStringLiteral("task:regain"))->state(), LiveState::Running);
        QVERIFY(s.node(QStringLiteral("perception:userDrifts"))->flash() > 0);
    }

    void theTimelineRewinds()
    {
        Studio s;
        QVERIFY2(s.waitShown(), qPrintable(s.view->status()));
        TimelineWidget *timeline = s.view->timeline();
        QVERIFY(timeline && timeline->isVisible());
        const double step = 1.0 / 60;
        const double at = 3.0; // regain runs, talk is preempted
        // A fresh run stepped to the time: the graph's states then.
        QVERIFY(s.workspace.play(s.document, s.input).started);
        s.workspace.playback()->pause();
        s.workspace.playback()->seek(quint64(std::llround(at / step)));
        const QHash<QString, LiveState> fresh = nodeStates(s.view->scene());
        QCOMPARE(fresh.value(QStringLiteral("task:regain")), LiveState::Running);
        // The run played on to 12 s; the timeline holds its events.
        QVERIFY(s.workspace.play(s.document, s.input).started);
        s.playUntilPaused(12);
        QVERIFY(timeline->model()->end() > 11.5);
        const size_t marks = timeline->model()->marks().size();
        QVERIFY(marks > 20);
        QStringList texts;
        for (const TimelineModel::Mark &m : timeline->model()->marks())
            texts << m.text;
        for (const QString &expected :
             {u"userDrifts fires"_s, u"userDrifts starts regain (startOn)"_s,
              u"talk preempted by regain"_s, u"userSaysStop stops talk (stopOn)"_s})
            QVERIFY2(texts.contains(expected), qPrintable(texts.join(u'\n')));
        QCOMPARE(nodeStates(s.view->scene()).value(QStringLiteral("task:regain")),
                 LiveState::Finished);
        // The cursor dragged back to 3 s: the run as it was.
        const QRect r = timeline->rect();
        const int y = r.center().y();
        QTest::mousePress(timeline, Qt::LeftButton, {}, QPoint(timeline->xOf(10.0), y));
        QTest::mouseMove(timeline, QPoint(timeline->xOf(6.0), y));
        QTest::mouseRelease(timeline, Qt::LeftButton, {}, QPoint(timeline->xOf(at), y));
        const double reached = s.workspace.playback()->player()->time();
        QVERIFY2(std::abs(reached - timeline->timeAt(timeline->xOf(at))) <= step + 1e-9,
                 qPrintable(QString::number(reached)));
        // Where the pixel put it exactly, a fresh run stepped there.
        s.workspace.seek(at);
        QVERIFY(!s.workspace.playback()->running());
        const QHash<QString, LiveState> rewound = nodeStates(s.view->scene());
        for (auto it = fresh.cbegin(); it != fresh.cend(); ++it)
            if (rewound.value(it.key()) != *it)
                qWarning() << it.key() << int(*it) << int(rewound.value(it.key()));
        QCOMPARE(rewound, fresh);
        QCOMPARE(timeline->model()->marks().size(), marks); // the future is kept
        for (const NodeItem *n : s.view->scene()->nodes())  // no flash of what it replayed
            QCOMPARE(n->flash(), 0.0);
        QVERIFY(s.view->grab().toImage().save(kOutput +
                                              QStringLiteral("/timeline-rewound-1024x768.png")));
        // Played on from there, the run repeats what it did: the timeline stays the same.
        s.workspace.playback()->play();
        s.playUntilPaused(12 - at);
        QCOMPARE(timeline->model()->marks().size(), marks);
    }

    void theWindowRewindsItsViews()
    {
        // The event log and the state inspector after a rewind: those of a fresh run at
        // that time. A breakpoint hit names itself in the status bar.
        QTemporaryDir dir;
        const QString script = dir.filePath(QStringLiteral("regain.mpml3d"));
        const QString input = dir.filePath(QStringLiteral("input.txt"));
        QVERIFY(QFile::copy(kExample, script));
        QFile in(input);
        QVERIFY(in.open(QIODevice::WriteOnly) && in.write(kInput) == kInput.size());
        in.close();
        player::VirtualClock clock;
        MainWindow w(dir.filePath(QStringLiteral("recovery")));
        w.playback()->setClock(&clock);
        w.show();
        QVERIFY(w.open(script));
        QTRY_VERIFY_WITH_TIMEOUT(w.currentEditor()->validationCurrent(), kEventTimeoutMs);
        // The debugger's actions are in the Run menu.
        QStringList runMenu;
        for (QAction *m : w.menuBar()->actions())
            if (m->menu() && m->text().remove(u'&') == u"Run")
                for (QAction *a : m->menu()->actions())
                    runMenu << a->text();
        QVERIFY2(runMenu.contains(QStringLiteral("Toggle Breakpoint")) &&
                     runMenu.contains(QStringLiteral("Disable All Breakpoints")) &&
                     runMenu.contains(QStringLiteral("Fire Now")),
                 qPrintable(runMenu.join(u", ")));
        auto logLines = [&w] {
            QStringList out;
            const EventModel *log = w.eventLog()->model();
            for (int i = 0; i < log->rowCount(); ++i)
                out << log->at(i).toJsonLine();
            return out;
        };
        auto states = [&w] {
            QStringList out;
            auto *tree = w.inspector()->findChild<QTreeWidget *>();
            for (int e = 0; tree && e < tree->topLevelItemCount(); ++e)
                for (int c = 0; c < tree->topLevelItem(e)->childCount(); ++c) {
                    const QTreeWidgetItem *i = tree->topLevelItem(e)->child(c);
                    out << tree->topLevelItem(e)->text(0) + u'.' + i->text(0) + u'=' + i->text(1);
                }
            return out;
        };
        const auto at = quint64(std::llround(3.0 * 60));
        QVERIFY(w.play(input));
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(), kEventTimeoutMs);
        w.playback()->seek(at);
        const QStringList freshLog = logLines(), freshStates = states();
        QVERIFY(freshLog.size() > 10);
        QVERIFY(freshStates.contains(QStringLiteral("yuki.patience=1")));
        QVERIFY(w.play(input));
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(), kEventTimeoutMs);
        w.playback()->seek(12 * 60);
        QVERIFY(logLines().size() > freshLog.size());
        player::InputValue interest;
        interest.type = player::InputValue::Type::Number;
        interest.number = 0.9;
        w.inputPanel()->set(QStringLiteral("user"), QStringLiteral("interest"), interest);
        const QString recorded = w.inputPanel()->recorded();
        QVERIFY2(recorded.contains(u"user.interest"), qPrintable(recorded));
        QVERIFY(w.workspace()->seek(3.0));
        QCOMPARE(w.inputPanel()->recorded(), recorded); // the rewind keeps the recording
        QCOMPARE(w.playback()->player()->steps(), at);
        QCOMPARE(logLines(), freshLog);
        QCOMPARE(states(), freshStates);

        // A breakpoint: the status bar says what was hit, the graph is raised.
        auto *graph = w.findChild<GraphView *>();
        QVERIFY(graph);
        graph->breakpoints()->set(QStringLiteral("task:goodbye"), Breakpoint::On::Start, true);
        w.playback()->play();
        for (int i = 0; i < 40 && w.playback()->running(); ++i)
            clock.advance(0.5);
        QVERIFY(!w.playback()->running());
        QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("goodbye")),
                 qPrintable(w.statusBar()->currentMessage()));
        QVERIFY(w.findChild<QDockWidget *>(QStringLiteral("graph"))->isVisible());
        QVERIFY(w.grab().toImage().save(kOutput + QStringLiteral("/window-hit.png")));
    }
};

QTEST_MAIN(TestDebugView)
#include "tst_debugview.moc"
