// The plot graph's live colouring (issue 18: recolouring per step at most 1 ms of GUI time on
// a 200-task script). The view of a 200-task script (tests/editor/graphscripts.h), laid out
// by dot once; then each iteration is one player step's worth of events, handed to the live
// model as the player would (10 task changes, 30 action changes, 10 links, 2 perceptions):
//  - BM_RecolourStep: what the GUI thread does for the step (GraphView::applyLive: states
//    to nodes, flashes, lit links, the running list).
//  - BM_RecolourAndPaint: the same and a repaint of the whole 1600x1000 view (what a pan or a
//    scroll costs too: QWidget::repaint() paints all of the viewport, not just what changed).
// Arguments: 0 the tasks collapsed (the view's default at this size), 1 expanded (every
// container and action a node: about 1,000).
// Run under Xvfb: xvfb-run -a bench_graphview.

#include "editor/graph/graphview.h"
#include "graphscripts.h"
#include "player/playback.h"
#include "workspace/workspace.h"

#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QTemporaryDir>
#include <QTest>

using namespace mpml3d;
using namespace mpml3d::editor::graph;

namespace {

struct Fixture
{
    QTemporaryDir dir;
    std::unique_ptr<studio::Workspace> workspace;
    std::unique_ptr<GraphView> view;
    std::vector<int> tasks, actions;
    std::vector<std::pair<int, int>> links; ///< (from, to) of startOn end links
    std::vector<int> perceptions;

    explicit Fixture(bool expanded)
    {
        const QString path = dir.filePath(QStringLiteral("large.mpml3d"));
        QFile f(path);
        if (!f.open(QIODevice::WriteOnly)) qFatal("cannot write the script");
        f.write(test::largePlot(200).toUtf8());
        f.close();
        workspace = std::make_unique<studio::Workspace>(dir.filePath(QStringLiteral("recovery")));
        QString error;
        studio::ScriptDocument *doc = workspace->open(path, &error);
        workspace->setFront(doc);
        view = std::make_unique<GraphView>(workspace.get());
        view->resize(1600, 1000);
        view->show();
        if (!QTest::qWaitFor([&] { return view->current(); }, 120000))
            qFatal("no layout: %s", qPrintable(view->status()));
        if (expanded) {
            view->collapseAll(false);
            if (!QTest::qWaitFor([&] { return view->current() && !view->layouter()->busy(); },
                                 120000))
                qFatal("no layout: %s", qPrintable(view->status()));
        }
        const auto plot = view->shownCheck()->result.plot;
        view->live()->setPlot(plot);
        for (const plot::Activity &a : plot->activities())
            (a.kind == lang::ElementKind::Task ? tasks : actions).push_back(a.id);
        for (const plot::Link &l : plot->links())
            if (l.kind == plot::Link::Kind::StartOn && l.point == plot::Link::Point::End)
                links.emplace_back(l.source, l.target);
        for (const plot::Perception &p : plot->perceptions())
            perceptions.push_back(p.id);
    }

    /// One step's events, different each step `n` (tasks start and end in turn).
    void feed(int n)
    {
        LiveModel *live = view->live();
        for (int i = 0; i < 10; ++i) {
            player::TaskEvent e;
            e.task = tasks[size_t(n * 10 + i) % tasks.size()];
            e.state = (n + i) % 2 ? player::TaskState::Running : player::TaskState::Ended;
            live->taskChanged(e);
        }
        for (int i = 0; i < 30; ++i) {
            player::ActionEvent e;
            e.action.id = actions[size_t(n * 30 + i) % actions.size()];
            e.state = (n + i) % 2 ? player::ActionState::Began : player::ActionState::Ended;
            live->actionChanged(e);
        }
        for (int i = 0; i < 10; ++i) {
            player::LinkEvent e;
            const auto &[from, to] = links[size_t(n * 10 + i) % links.size()];
            e.from = from;
            e.to = to;
            e.point = player::LinkEvent::Point::End;
            live->linkFired(e);
        }
        for (int i = 0; i < 2; ++i) {
            player::PerceptionEvent e;
            e.perception = perceptions[size_t(n * 2 + i) % perceptions.size()];
            live->perceptionFired(e);
        }
    }
};

std::unique_ptr<Fixture> g_fixtures[2]; ///< made on first use, gone before the application

Fixture &fixture(bool expanded)
{
    if (!g_fixtures[expanded]) g_fixtures[expanded] = std::make_unique<Fixture>(expanded);
    return *g_fixtures[expanded];
}

void BM_RecolourStep(benchmark::State &state)
{
    Fixture &f = fixture(state.range(0) != 0);
    int n = 0;
    for (auto _ : state) {
        state.PauseTiming();
        f.feed(n++);
        state.ResumeTiming();
        f.view->applyLive();
    }
    state.counters["nodes"] = double(f.view->scene()->nodes().size());
}
BENCHMARK(BM_RecolourStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

void BM_RecolourAndPaint(benchmark::State &state)
{
    Fixture &f = fixture(state.range(0) != 0);
    int n = 0;
    for (auto _ : state) {
        state.PauseTiming();
        f.feed(n++);
        state.ResumeTiming();
        f.view->applyLive();
        f.view->view()->viewport()->repaint(); // paints the whole viewport now
    }
    state.counters["nodes"] = double(f.view->scene()->nodes().size());
}
BENCHMARK(BM_RecolourAndPaint)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond)->UseRealTime();

} // namespace

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    g_fixtures[0].reset();
    g_fixtures[1].reset();
    return 0;
}
