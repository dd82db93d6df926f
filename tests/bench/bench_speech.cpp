// The longest stall of the thread that steps a presentation (the GUI thread in the IDE)
// while a script of 20 utterances plays, frame by frame (1/60 s of presentation a frame, as
// fast as the frames can go). Arg 0: each speech act synthesizes its text when it starts;
// 1: the texts are synthesized ahead on a worker (Player::Options::synthesizeAhead, what the
// IDE's playback does), and the playback waits for them rather than stall a frame. Every run
// speaks new texts (the synthesizer keeps what it said). The reported time is the longest
// frame of a run (manual time); the counter start_s is how long the presentation waited for
// its speech before it started. Run with --benchmark_repetitions for medians.
#include "mpml/validator.h"
#include "player/playback.h"

#include <QCoreApplication>
#include <QElapsedTimer>

#include <benchmark/benchmark.h>

#include <algorithm>

using namespace mpml3d;

namespace {

/// A polled clock that the benchmark moves itself.
class FrameClock : public player::Clock
{
public:
    double now() const override { return 0; }
    bool needsPolling() const override { return true; }
};

QString script(int run)
{
    QString body;
    for (int k = 1; k <= 20; ++k)
        body +=
            QStringLiteral(
                "<Action>yuki.speak(\"Sentence %1 of run %2 is here, and it goes on for a while, "
                "so that the synthesizer has a whole sentence to say about it.\")</Action>")
                .arg(k)
                .arg(run);
    return QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/>"
                          "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">"
                          "<Sequential>%1</Sequential></Task></Body></MPML3D>")
        .arg(body);
}

void BM_SpeechStall(benchmark::State &state)
{
    const bool ahead = state.range(0) != 0;
    static int run = 0;
    double waited = 0;
    for (auto _ : state) {
        const CheckResult r = checkText(script(++run), QStringLiteral("bench.mpml3d"));
        player::Player::Options options;
        options.synthesizeAhead = ahead;
        FrameClock clock;
        player::Playback playback;
        playback.setClock(&clock);
        // Building the player (its character) is not the speech's: it comes first.
        auto built = std::make_unique<player::Player>(r.plot, options);
        QElapsedTimer sinceLoad;
        sinceLoad.start();
        playback.load(std::move(built), true);
        double longest = double(sinceLoad.nsecsElapsed()) / 1e9; // load() is a frame too
        bool started = false;
        while (playback.loaded() && !playback.player()->finished() && playback.time() < 200) {
            QElapsedTimer frame;
            frame.start();
            playback.advance(1.0 / 60);
            longest = std::max(longest, double(frame.nsecsElapsed()) / 1e9);
            if (!started && playback.time() > 0) {
                started = true;
                waited += double(sinceLoad.nsecsElapsed()) / 1e9;
            }
        }
        state.SetIterationTime(longest);
    }
    state.counters["start_s"] = benchmark::Counter(waited / double(state.iterations()));
}

BENCHMARK(BM_SpeechStall)
    ->Arg(0)
    ->Arg(1)
    ->UseManualTime()
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

} // namespace

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
