// A character saved while a presentation plays: the longest time one player step holds the
// thread that steps it (the GUI thread in the IDE), from the save until the body plays the
// reloaded character and has given the old one back. Steps come at 60 Hz as the playback's timer
// gives them; the save is the cache's invalidation (what Document::saved does). Arg 0: the step
// that sees the change loads the character (as before); 1: it loads on a worker and a later step
// swaps it in (Player::Options::reloadInBackground, what the IDE's playback uses). The reported
// time is the longest step of each save (manual time), the mean of 5 saves; run with
// --benchmark_repetitions for medians.
#include "formats/characterloader.h"
#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"

#include <QCoreApplication>
#include <QDir>

#include <benchmark/benchmark.h>

#include <chrono>
#include <thread>

using namespace mpml3d;

namespace {

const QString kFolder = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");

void BM_SaveWhilePlaying(benchmark::State &state)
{
    const bool background = state.range(0) != 0;
    const ResourceLocator resources;
    formats::ResourceCache cache;
    cache.setWatching(false);
    const QString script = QStringLiteral(
        "<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/></Entities></Head>"
        "<Body startImmediately=\"t\"><Task name=\"t\"><Action>yuki.wait(100000)</Action>"
        "</Task></Body></MPML3D>");
    const CheckResult r =
        checkText(script, QStringLiteral(MPML3D_SOURCE_DIR "/bench.mpml3d"), &resources, &cache);
    if (hasErrors(r.diagnostics)) qFatal("benchmark script invalid");
    player::Player::Options options;
    options.resources = &resources;
    options.cache = &cache;
    options.reloadInBackground = background;
    player::Player p(r.plot, options);
    p.start();
    if (!p.character(QStringLiteral("yuki"))) qFatal("no character");
    using Clock = std::chrono::steady_clock;
    const auto frame = std::chrono::microseconds(16667);
    double steps = 0;
    for (auto _ : state) {
        // Only the player holds the old character: it is given back in a step after the swap
        // (when the body rests), which the three steps after the swap measure too.
        const void *before = p.character(QStringLiteral("yuki")).get();
        cache.invalidate(QDir::cleanPath(kFolder)); // the save
        double longest = 0;
        auto next = Clock::now();
        for (int after = 0; after < 3;) {
            const auto t0 = Clock::now();
            p.step();
            longest = std::max(longest, std::chrono::duration<double>(Clock::now() - t0).count());
            ++steps;
            if (p.character(QStringLiteral("yuki")).get() != before) ++after;
            next += frame;
            std::this_thread::sleep_until(next); // the GUI thread is free between ticks
        }
        state.SetIterationTime(longest);
    }
    state.counters["steps_per_save"] =
        benchmark::Counter(steps, benchmark::Counter::kAvgIterations);
}

} // namespace

BENCHMARK(BM_SaveWhilePlaying)
    ->ArgName("background")
    ->Arg(0)
    ->Arg(1)
    ->UseManualTime()
    ->Iterations(5) // each save takes a load's time whatever the steps take
    ->Unit(benchmark::kMillisecond);

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv); // the cache's timer
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
