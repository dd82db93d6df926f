// What the timeline's rewind costs (issue 18): Playback::seek back to a time plays the run
// again from its start without pacing (a fresh player of the same plot, its character from
// the shared cache as in the IDE, the input and the inputs from outside replayed). Measured
// for the example regain-attention (two tasks preempting, speech, gestures on the
// mannequin) rewound to 1, 5, 10 and 20 s; the figure to compare with is a drag's frame
// (about 60 ms between seeks) and the keep-snapshots alternative.
#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/inputscript.h"
#include "player/playback.h"

#include <QCoreApplication>
#include <QFile>

#include <benchmark/benchmark.h>

using namespace mpml3d;

namespace {

const QString kScript = QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d");

void BM_Rewind(benchmark::State &state)
{
    const double to = double(state.range(0));
    const ResourceLocator resources;
    formats::ResourceCache cache;
    cache.setWatching(false);
    QFile f(kScript);
    if (!f.open(QIODevice::ReadOnly)) qFatal("no example");
    const CheckResult r = checkText(QString::fromUtf8(f.readAll()), kScript, &resources, &cache);
    if (hasErrors(r.diagnostics)) qFatal("example invalid");
    const player::InputScript input = player::InputScript::parse(
        QStringLiteral("2.0 user.attention 0.2\n15.0 user.saysWord \"stop\"\n"),
        QStringLiteral("input.txt"));
    player::Playback playback;
    playback.setResourceCache(&cache);
    player::Player::Options options;
    options.resources = &resources;
    options.cache = &cache;
    auto p = std::make_unique<player::Player>(r.plot, options);
    p->setInput(input);
    playback.load(std::move(p), false);
    const auto end = quint64(30 * 60); // the run went on to 30 s
    const auto target = quint64(std::llround(to * 60));
    for (auto _ : state) {
        state.PauseTiming();
        playback.seek(end);
        state.ResumeTiming();
        playback.seek(target); // back: played again from the start
        benchmark::DoNotOptimize(playback.player()->time());
    }
    state.counters["steps"] = double(target);
}

} // namespace

BENCHMARK(BM_Rewind)->ArgName("to_s")->Arg(1)->Arg(5)->Arg(10)->Arg(20)->Unit(
    benchmark::kMillisecond);

int main(int argc, char **argv)
{
    QCoreApplication app(argc, argv); // the cache's timer
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
