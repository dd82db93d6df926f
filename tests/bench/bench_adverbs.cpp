// The adverb-space view's field of sample regions (issue 19): recomputed while a sample is
// dragged, so a 2D field of 8 samples at the view's resolution has to take at most 16 ms.
#include "editor/adverbs/adverbspace.h"

#include <benchmark/benchmark.h>

namespace {

using mpml3d::editor::AdverbSpace;

/// A gesture with two adverbs and `samples` samples spread over the space (a 3 x 3 grid
/// without its centre for 8, as authors place them).
AdverbSpace space(int samples)
{
    mpml3d::anim::GestureDefinition g;
    g.name = "bench";
    g.adverbs = {{"speed", 0, 1, 0.5f}, {"amplitude", 0, 2, 1}};
    for (int i = 0, cell = 0; i < samples; ++cell) {
        if (cell == 4 && samples <= 8) continue;
        const float x = float(cell % 3) / 2, y = float(cell / 3 % 3),
                    jitter = float(cell / 9) * 0.1f;
        g.samples.push_back({"s.anim.xml", {x + jitter, y}, -1});
        ++i;
    }
    return AdverbSpace(g);
}

void field(benchmark::State &state)
{
    const AdverbSpace s = space(int(state.range(0)));
    const int side = int(state.range(1)), step = int(state.range(2));
    mpml3d::editor::FieldSlice slice{0, 1, {0.5f, 0.5f}};
    for (auto _ : state) {
        QImage image = mpml3d::editor::regionField(s, slice, QSize(side, side),
                                                   mpml3d::editor::sampleColours(), step);
        benchmark::DoNotOptimize(image.constBits());
    }
    state.counters["pixels"] = double(side) * side;
}
// 8 samples at 400 x 400 (the plot in a docked pane) and 600 x 600 (a large one), each in
// full and as the coarse field a drag draws (step 2); 16 samples for scale.
BENCHMARK(field)
    ->Args({8, 400, 1})
    ->Args({8, 400, 2})
    ->Args({8, 600, 1})
    ->Args({8, 600, 2})
    ->Args({16, 400, 1})
    ->Unit(benchmark::kMillisecond);

} // namespace

BENCHMARK_MAIN();
