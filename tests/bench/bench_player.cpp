// The plot's costs: a step in which nothing changes must not grow with the number of
// perceptions; a state change costs in proportion to the perceptions that read that state.
#include "entities/statestore.h"
#include "mpml/validator.h"
#include "player/player.h"
#include "plot/perceptions.h"

#include <benchmark/benchmark.h>

using namespace mpml3d;

namespace {

/// `perceptions` perceptions (1% read user.attention, the rest user.saysWord) and 1,000
/// tasks waiting for them.
std::shared_ptr<const Document> plot(int perceptions)
{
    QString body;
    for (int i = 0; i < perceptions; ++i) {
        if (i % 100 == 0)
            body += QStringLiteral(
                        "<Perception name=\"p%1\" condition=\"user.attention &lt; 0.%2\"/>\n")
                        .arg(i)
                        .arg(i % 9 + 1);
        else
            body += QStringLiteral("<Perception name=\"p%1\"> onEvent(user, \"saysWord\", \"w%1\") "
                                   "</Perception>\n")
                        .arg(i);
    }
    for (int t = 0; t < 1000; ++t)
        body += QStringLiteral(
                    "<Task name=\"t%1\" startOn=\"p%2\"><Action>scene.wait(1)</Action></Task>\n")
                    .arg(t)
                    .arg(t * perceptions / 1000);
    const QString text =
        QStringLiteral("<MPML3D><Head><Entities><Entity type=\"user\" name=\"user\"/>"
                       "</Entities></Head><Body>%1</Body></MPML3D>")
            .arg(body);
    const CheckResult r = checkText(text, QStringLiteral("bench.mpml3d"));
    if (hasErrors(r.diagnostics)) qFatal("benchmark script invalid");
    return r.document;
}

const std::shared_ptr<const Document> &cached(int perceptions)
{
    static std::map<int, std::shared_ptr<const Document>> docs;
    auto &d = docs[perceptions];
    if (!d) d = plot(perceptions);
    return d;
}

void BM_StepWithoutChanges(benchmark::State &state)
{
    player::Player p(cached(int(state.range(0))), player::Player::Options{});
    p.start();
    for (auto _ : state)
        p.step();
}

void BM_StateChange(benchmark::State &state)
{
    const auto &doc = cached(10000);
    StateStore states(*doc);
    plot::Perceptions perceptions(*doc, states);
    const int slot = states.slot(u"user", state.range(0) == 0 ? u"attention" : u"saysWord");
    std::vector<int> fired;
    double v = 0;
    for (auto _ : state) {
        const StateValue old = states.value(slot);
        states.set(slot,
                   state.range(0) == 0 ? StateValue::fromNumber(v = 1 - v)
                                       : StateValue::fromText(v > 0.5 ? QStringLiteral("w1")
                                                                      : QStringLiteral("w2")),
                   true);
        v = 1 - v;
        fired.clear();
        perceptions.stateChanged(slot, old, states, fired);
        benchmark::DoNotOptimize(fired);
    }
    state.counters["readers"] = perceptions.readerCount(slot);
}

} // namespace

BENCHMARK(BM_StepWithoutChanges)->ArgName("perceptions")->Arg(100)->Arg(1000)->Arg(10000);
BENCHMARK(BM_StateChange)->ArgName("saysWord")->Arg(0)->Arg(1);

BENCHMARK_MAIN();
