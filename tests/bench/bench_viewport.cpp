// The renderer's CPU cost per frame (pose upload, draw submission; Mesa's software
// rasterizer finishes the frame before the timer stops, so the figures include it) for
// 1, 4 and 16 characters. Run under Xvfb: xvfb-run -a bench_viewport.

#include "player/player.h"
#include "viewport/scenerenderer.h"

#include "formats/characterloader.h"

#include <benchmark/benchmark.h>

#include <QGuiApplication>
#include <QImage>

#include <glm/gtc/matrix_transform.hpp>

using namespace mpml3d;

namespace {

void BM_RenderCharacters(benchmark::State &state)
{
    formats::FormatErrors errors;
    auto loaded = formats::sharedCharacter(
        QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"), errors);
    if (!loaded) {
        state.SkipWithError("cannot load the mannequin");
        return;
    }
    viewport::OffscreenRenderer renderer;
    QString error;
    if (!renderer.create(QSize(320, 240), &error)) {
        state.SkipWithError(qPrintable(error));
        return;
    }
    const int n = int(state.range(0));
    anim::GestureChannel channel(loaded->character);
    anim::GestureRequest wave;
    wave.gesture = loaded->character->findGesture("wave");
    wave.repeat = true;
    channel.play(wave);
    std::vector<viewport::CharacterDraw> draws(static_cast<size_t>(n));
    const int side = int(std::ceil(std::sqrt(double(n))));
    for (int i = 0; i < n; ++i) {
        draws[size_t(i)].character = loaded;
        draws[size_t(i)].model = glm::translate(
            glm::mat4(1.0f), glm::vec3(float(i % side) * 0.9f, 0, -float(i / side) * 0.9f));
    }
    const viewport::Camera camera =
        viewport::Camera::framing(glm::vec3(-0.5f, 0, -0.9f * float(side)),
                                  glm::vec3(0.9f * float(side), 1.8f, 0.5f), 320.0f / 240.0f);
    std::vector<glm::mat4> joints;
    for (auto _ : state) {
        // Each character's pose of this frame: FK and skinning matrices, then the draw.
        channel.update(1.0f / 60);
        anim::localToModel(loaded->character->skeleton(), channel.pose(), joints);
        for (viewport::CharacterDraw &d : draws)
            anim::skinningMatrices(joints, loaded->character->inverseBind(), d.skinning);
        benchmark::DoNotOptimize(renderer.render(draws, camera).constBits());
    }
    state.SetLabel(std::to_string(n) + " characters, 320x240, readback included");
}

} // namespace

BENCHMARK(BM_RenderCharacters)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

int main(int argc, char **argv)
{
    QGuiApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
