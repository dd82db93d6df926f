// The renderer's CPU cost per frame for 1, 4 and 16 characters, each in its own pose:
//  - BM_SubmitFrame: pose upload (forward kinematics, skinning matrices, uniforms),
//    culling and draw submission, up to the hand-over to the driver. With Mesa's llvmpipe
//    the driver runs the vertex shaders (the skinning) on the calling thread, so this
//    includes work a GPU would do; rasterization runs on Mesa's threads and is excluded.
//  - BM_RenderFrame: the whole frame, rasterized, resolved and read back.
// Run under Xvfb: xvfb-run -a bench_viewport.

#include "anim/channel.h"
#include "anim/skeleton.h"
#include "formats/characterloader.h"
#include "viewport/scenerenderer.h"

#include <benchmark/benchmark.h>

#include <QGuiApplication>
#include <QImage>

#include <glm/gtc/matrix_transform.hpp>

#include <chrono>
#include <sys/resource.h>

using namespace mpml3d;

namespace {

struct Crowd
{
    std::shared_ptr<const formats::LoadedCharacter> loaded;
    std::vector<std::unique_ptr<anim::GestureChannel>> channels;
    std::vector<viewport::CharacterDraw> draws;
    viewport::Camera camera;
    std::vector<glm::mat4> joints;

    bool make(int n)
    {
        formats::FormatErrors errors;
        auto read = std::make_shared<formats::LoadedCharacter>();
        if (!formats::loadCharacter(
                QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"), *read, errors))
            return false;
        loaded = std::move(read);
        const int side = int(std::ceil(std::sqrt(double(n))));
        const char *gestures[] = {"wave", "beat", "point", "shrug"};
        for (int i = 0; i < n; ++i) {
            channels.push_back(std::make_unique<anim::GestureChannel>(loaded->character));
            anim::GestureRequest r;
            r.gesture = loaded->character->findGesture(gestures[i % 4]);
            r.repeat = true;
            channels.back()->play(r);
            channels.back()->update(0.1f * float(i)); // out of step with each other
            viewport::CharacterDraw d;
            d.character = loaded;
            d.model = glm::translate(glm::mat4(1.0f),
                                     glm::vec3(float(i % side) * 0.9f, 0, -float(i / side) * 0.9f));
            d.centre = glm::vec3(d.model[3]) + glm::vec3(0, 0.9f, 0);
            d.radius = 1.1f;
            draws.push_back(std::move(d));
        }
        camera =
            viewport::Camera::framing(glm::vec3(-0.5f, 0, -0.9f * float(side)),
                                      glm::vec3(0.9f * float(side), 1.8f, 0.5f), 320.0f / 240.0f);
        return true;
    }

    /// This frame's poses: each character's channel advances, then FK and skinning.
    void pose()
    {
        for (size_t i = 0; i < draws.size(); ++i) {
            channels[i]->update(1.0f / 60);
            anim::localToModel(loaded->character->skeleton(), channels[i]->pose(), joints);
            anim::skinningMatrices(joints, loaded->character->inverseBind(), draws[i].skinning);
        }
    }
};

/// The crowd of state.range(0) characters and a 320x240 renderer; false (the benchmark
/// skipped) without a character or an OpenGL context.
bool setUp(benchmark::State &state, Crowd &crowd, viewport::OffscreenRenderer &renderer)
{
    QString error;
    if (!crowd.make(int(state.range(0))) || !renderer.create(QSize(320, 240), &error)) {
        state.SkipWithError("no character or no OpenGL context");
        return false;
    }
    // Not timed: the first frame reads the meshes and uploads them.
    crowd.pose();
    renderer.render(crowd.draws, crowd.camera);
    return true;
}

void BM_SubmitFrame(benchmark::State &state)
{
    Crowd crowd;
    viewport::OffscreenRenderer renderer;
    if (!setUp(state, crowd, renderer)) return;
    for (auto _ : state) {
        crowd.pose(); // not timed: the engine's share, measured by bench_anim
        const auto start = std::chrono::steady_clock::now();
        renderer.submit(crowd.draws, crowd.camera);
        const auto end = std::chrono::steady_clock::now();
        renderer.finish(); // the rasterizer's share, not the CPU's submission
        state.SetIterationTime(std::chrono::duration<double>(end - start).count());
    }
    state.SetLabel(std::to_string(state.range(0)) + " characters: uniforms, culling, draws");
}

/// User and system time of the whole process (Mesa's rasterizer threads too), in seconds.
double processCpuSeconds()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
           double(u.ru_utime.tv_usec + u.ru_stime.tv_usec) * 1e-6;
}

void BM_RenderFrame(benchmark::State &state)
{
    Crowd crowd;
    viewport::OffscreenRenderer renderer;
    if (!setUp(state, crowd, renderer)) return;
    const double cpuStart = processCpuSeconds();
    for (auto _ : state) {
        crowd.pose();
        benchmark::DoNotOptimize(renderer.render(crowd.draws, crowd.camera).constBits());
    }
    // The CPU time of every thread per frame: what the frame costs a machine that is not
    // busy with other work, where wall time waits for the rasterizer threads' turn.
    state.counters["all_threads_cpu_ms"] =
        benchmark::Counter((processCpuSeconds() - cpuStart) * 1e3 / double(state.iterations()));
    std::string levels;
    for (int l : renderer.levels())
        levels += std::to_string(l);
    state.SetLabel(std::to_string(state.range(0)) +
                   " characters, 320x240: poses, draws, rasterization, readback; levels " + levels);
}

} // namespace

BENCHMARK(BM_SubmitFrame)->Arg(1)->Arg(4)->Arg(16)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(4)->Arg(16)->Unit(benchmark::kMillisecond);

int main(int argc, char **argv)
{
    QGuiApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
