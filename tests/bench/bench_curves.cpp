// The transition curve plot's redraw while panning (issue 20: at most 16 ms with 53 joints x
// 4 channels x 7 variants at 1000 samples each), overlaid in one lane and stacked in a lane
// per joint and channel, drawn into an image the size of a large pane; beside it, for
// comparison, the overlay drawn with QPainter's antialiased polylines alone.
#include "editor/curves/curveplot.h"

#include <QApplication>
#include <QImage>
#include <QPainter>

#include <benchmark/benchmark.h>

#include <cmath>

namespace {

using mpml3d::curves::CurvePlot;
using mpml3d::curves::PlotContent;
using mpml3d::curves::PlotSeries;

/// Smooth curves like a transition's quaternion components, a different one per series.
PlotContent content(bool stacked, int joints, int channels, int variants, int samples)
{
    PlotContent c;
    std::vector<std::shared_ptr<const std::vector<float>>> times;
    for (int v = 0; v < variants; ++v) {
        auto t = std::make_shared<std::vector<float>>();
        for (int k = 0; k < samples; ++k)
            t->push_back(-0.5f + 2.0f * float(k) / float(samples - 1));
        times.push_back(t);
    }
    if (!stacked) c.lanes << QString();
    for (int j = 0; j < joints; ++j)
        for (int ch = 0; ch < channels; ++ch) {
            if (stacked) c.lanes << QStringLiteral("joint %1 q%2").arg(j).arg(ch);
            for (int v = 0; v < variants; ++v) {
                PlotSeries s;
                s.lane = stacked ? int(c.lanes.size()) - 1 : 0;
                s.color = QColor::fromHsv(v * 50, 200, 200);
                s.times = times[size_t(v)];
                const float f = 1.0f + float((j * 7 + ch * 3 + v) % 11) * 0.3f;
                for (float t : *s.times)
                    s.values.push_back(0.5f * std::sin(f * t + float(j)) +
                                       0.2f * std::cos(3 * f * t + float(v)));
                c.series.push_back(std::move(s));
            }
        }
    return c;
}

void redrawWhilePanning(benchmark::State &state)
{
    const bool stacked = state.range(0) != 0;
    CurvePlot plot;
    plot.resize(1280, 720);
    plot.setContent(content(stacked, 53, 4, 7, int(state.range(1))));
    if (state.range(2) == 0) plot.setHeavyPoints(SIZE_MAX); // QPainter polylines throughout
    plot.frameAll();
    QImage image(plot.size(), QImage::Format_ARGB32_Premultiplied);
    int step = 0;
    for (auto _ : state) {
        plot.pan((step++ / 50) % 2 ? -0.005 : 0.005, 0.001);
        QPainter p(&image);
        plot.render(p, plot.rect());
        p.end();
        benchmark::DoNotOptimize(image.constBits());
    }
    state.counters["series"] = double(plot.content().series.size());
}
BENCHMARK(redrawWhilePanning)
    ->ArgNames({"stacked", "samples", "columns"})
    ->Args({0, 1000, 1})
    ->Args({1, 1000, 1})
    ->Args({0, 1000, 0})
    ->Unit(benchmark::kMillisecond);

} // namespace

int main(int argc, char **argv)
{
    qputenv("QT_QPA_PLATFORM", "offscreen");
    QApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
