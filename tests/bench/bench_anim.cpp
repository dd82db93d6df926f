// The animation engine's costs, on a 31-joint CMU motion-capture skeleton (Debian's
// assimp-testmodels, 01_01.bvh) and on the default character (resources/characters/
// mannequin). Targets (issue 4): whole frame for 31 joints <= 3 us, transition generation
// <= 5 us, transition evaluation <= 2 us per frame.

#include "anim/channel.h"
#include "anim/inspect.h"
#include "anim/quat.h"
#include "formats/characterloader.h"
#include "formats/importer.h"
#include "formats/nativeformats.h"

#include <benchmark/benchmark.h>

#include <QFileInfo>

#include <cmath>
#include <map>

using namespace mpml3d;
using namespace mpml3d::anim;

namespace {

/// A copy of `clip` from `from` to `from + length`, shifted to start at 0, with the phases
/// preparation, stroke (performing) and retraction.
Clip slice(const Clip &clip, float from, float length, const std::string &name)
{
    Clip c;
    c.name = name;
    c.duration = length;
    c.phases = {{"preparation", 0, 0.3f * length},
                {"stroke", 0.3f * length, 0.6f * length, true},
                {"retraction", 0.6f * length, length}};
    auto cut = [&](const auto &track, auto &out) {
        out.joint = track.joint;
        out.jointIndex = track.jointIndex;
        for (size_t k = 0; k < track.times.size(); ++k)
            if (track.times[k] >= from && track.times[k] <= from + length) {
                out.times.push_back(track.times[k] - from);
                out.values.push_back(track.values[k]);
            }
        if (out.times.empty()) {
            out.times.push_back(0);
            out.values.push_back(track.values.front());
        }
    };
    for (const RotationTrack &r : clip.rotations)
        cut(r, c.rotations.emplace_back());
    for (const TranslationTrack &t : clip.translations)
        cut(t, c.translations.emplace_back());
    return c;
}

/// Adds gestures "blend1", "blend3" and "blend8" made of `clips` (indices into the
/// catalog), placed in a two-dimensional adverb space.
void addBenchGestures(GestureCatalog &cat, const std::vector<int> &clips)
{
    const float pos[8][2] = {{0, 0},    {1, 0},    {0, 1},    {1, 1},
                             {0.5f, 0}, {0, 0.5f}, {1, 0.5f}, {0.5f, 1}};
    for (int n : {1, 3, 8}) {
        GestureDefinition g;
        g.name = "blend" + std::to_string(n);
        g.adverbs = {{"a", 0, 1, 0.4f}, {"b", 0, 1, 0.3f}};
        for (int i = 0; i < n; ++i)
            g.samples.push_back({cat.clips[size_t(clips[size_t(i) % clips.size()])].name,
                                 {pos[i][0], pos[i][1]},
                                 clips[size_t(i) % clips.size()]});
        cat.gestures.push_back(g);
    }
}

struct Rig
{
    std::shared_ptr<const Character> character;
    std::string error;
};

Rig cmu()
{
    Rig rig;
    formats::ImportResult imported;
    formats::FormatErrors errors;
    const QString path = QStringLiteral("/usr/share/assimp/models/BVH/01_01.bvh");
    if (!formats::importScene(path, imported, errors) || imported.clips.empty()) {
        rig.error = "cannot import " + path.toStdString();
        return rig;
    }
    auto cat = std::make_shared<GestureCatalog>();
    std::vector<int> clips;
    for (int i = 0; i < 8; ++i) {
        cat->clips.push_back(
            slice(imported.clips.front(), 0.5f + float(i), 1.0f, "slice" + std::to_string(i)));
        clips.push_back(i);
    }
    // A subtle sway as secondary motion: the first slice's spine, damped.
    Clip sway = slice(imported.clips.front(), 0.2f, 2.0f, "sway");
    sway.phases.clear();
    cat->clips.push_back(sway);
    cat->secondary = "sway";
    cat->secondaryClip = int(cat->clips.size()) - 1;
    addBenchGestures(*cat, clips);
    rig.character = Character::build(imported.model.skeleton, cat, &rig.error);
    return rig;
}

Rig mannequin()
{
    Rig rig;
    const QString dir = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin/");
    anim::Model model;
    formats::FormatErrors errors;
    auto cat = std::make_shared<GestureCatalog>();
    if (!formats::readModel(dir + "mannequin.model.xml", model, errors) ||
        !formats::readCatalog(dir + "gestures.xml", *cat, errors, &model.skeleton)) {
        rig.error = errors.isEmpty() ? "cannot load the mannequin"
                                     : errors.first().toString().toStdString();
        return rig;
    }
    std::vector<int> clips;
    const int beat = cat->find("beat");
    if (beat < 0) {
        rig.error = "the mannequin has no beat";
        return rig;
    }
    for (const GestureSample &s : cat->gestures[size_t(beat)].samples)
        clips.push_back(s.clip);
    addBenchGestures(*cat, clips);
    rig.character = Character::build(model.skeleton, cat, &rig.error);
    return rig;
}

const Rig &rig(int which)
{
    static std::map<int, Rig> rigs;
    auto it = rigs.find(which);
    if (it == rigs.end()) it = rigs.emplace(which, which == 0 ? cmu() : mannequin()).first;
    return it->second;
}

#define NEED_RIG(state)                                                                            \
    const Rig &r = rig(int(state.range(0)));                                                       \
    if (!r.character) {                                                                            \
        state.SkipWithError(r.error.c_str());                                                      \
        return;                                                                                    \
    }                                                                                              \
    const Character &ch = *r.character;                                                            \
    state.SetLabel(std::to_string(ch.skeleton().size()) + " joints");

template<bool Exact> void BM_Slerp(benchmark::State &state)
{
    // Two orientations state.range(0) milliradians apart, interpolated at varying t.
    const glm::quat a = glm::angleAxis(0.3f, glm::normalize(glm::vec3(1, 2, 3)));
    const glm::quat b =
        a * glm::angleAxis(float(state.range(0)) / 1000, glm::normalize(glm::vec3(-2, 1, 0.5f)));
    float t = 0;
    glm::quat acc(0, 0, 0, 0);
    for (auto _ : state) {
        acc += Exact ? slerpExact(a, b, t) : slerpFast(a, b, t);
        t += 0.001f;
        if (t > 1) t = 0;
    }
    benchmark::DoNotOptimize(acc);
}

void BM_SampleClip(benchmark::State &state)
{
    NEED_RIG(state)
    const Clip &clip = ch.catalog().clips.front();
    Pose pose = ch.restPose();
    ClipCursor cursor;
    float t = 0;
    for (auto _ : state) {
        sampleClip(clip, t, cursor, pose);
        benchmark::DoNotOptimize(pose.rotations.data());
        t += 1.0f / 60;
        if (t > clip.duration) t = 0;
    }
}

void BM_Blend(benchmark::State &state)
{
    NEED_RIG(state)
    GestureState g(ch.verb(ch.findGesture("blend" + std::to_string(state.range(1)))),
                   ch.restPose());
    Pose pose = ch.restPose();
    for (auto _ : state) {
        if (g.advance(1.0f / 60, 99) > 0) g.seekKey(0);
        g.evaluate(pose);
        benchmark::DoNotOptimize(pose.rotations.data());
    }
}

/// A transition from the middle of one 3-sample gesture into another's performing phase.
std::pair<Configuration, Configuration> junctions(const Character &ch)
{
    GestureState a(ch.verb(ch.findGesture("blend3")), ch.restPose());
    a.seek(0.45f * a.duration());
    GestureState b(ch.verb(ch.findGesture("blend8")), ch.restPose());
    b.seekKey(b.verb().performBeginKey());
    return {a.configuration(true), b.configuration(false)};
}

void BM_TransitionGenerate(benchmark::State &state)
{
    NEED_RIG(state)
    const auto [start, end] = junctions(ch);
    TransitionSettings s;
    s.variant = TransitionVariant(state.range(1));
    state.SetLabel(std::to_string(ch.skeleton().size()) + " joints, " +
                   std::string(variantName(s.variant)));
    for (auto _ : state) {
        Transition t = Transition::generate(ch.skeleton(), start, end, s);
        benchmark::DoNotOptimize(t.duration());
    }
}

void BM_TransitionEvaluate(benchmark::State &state)
{
    NEED_RIG(state)
    const auto [start, end] = junctions(ch);
    TransitionSettings s;
    s.variant = TransitionVariant(state.range(1));
    state.SetLabel(std::to_string(ch.skeleton().size()) + " joints, " +
                   std::string(variantName(s.variant)));
    const Transition tr = Transition::generate(ch.skeleton(), start, end, s);
    Pose pose = ch.restPose();
    float t = 0;
    for (auto _ : state) {
        tr.evaluate(t, pose);
        benchmark::DoNotOptimize(pose.rotations.data());
        t += 1.0f / 60;
        if (t > tr.duration()) t = 0;
    }
}

void BM_ForwardKinematicsAndSkinning(benchmark::State &state)
{
    NEED_RIG(state)
    const Pose pose = junctions(ch).first.pose;
    std::vector<glm::mat4> model, skin;
    for (auto _ : state) {
        localToModel(ch.skeleton(), pose, model);
        skinningMatrices(model, ch.inverseBind(), skin);
        benchmark::DoNotOptimize(skin.data());
    }
}

/// A whole character frame: the channel runs a transition (C1AL) into a 3-sample gesture,
/// adds the secondary motion, then forward kinematics and skinning matrices. The frame step
/// is 1 / state.range(2) s: at 60 Hz most frames decode new keys of 120 Hz motion capture,
/// at 6000 Hz almost none do.
void BM_Frame(benchmark::State &state)
{
    NEED_RIG(state)
    const bool inTransition = state.range(1) != 0;
    const float dt = 1.0f / float(state.range(2));
    state.SetLabel(
        std::to_string(ch.skeleton().size()) + " joints, " +
        (inTransition ? "transition into a 3-sample gesture" : "3-sample gesture playing") +
        ", step 1/" + std::to_string(state.range(2)) + " s");
    std::shared_ptr<const Character> shared = r.character;
    auto fresh = [&]() {
        auto c = std::make_unique<GestureChannel>(shared);
        TransitionSettings s;
        s.durationScale = inTransition ? 200.0f : 1.0f; // stays in the transition for minutes
        c->setSettings(s);
        GestureRequest first;
        first.gesture = ch.findGesture("blend3");
        c->play(first);
        // Into the gesture (a clip that does not start at rest is joined by a transition).
        for (int f = 0; f < 600 && (f < 30 || c->state() != GestureChannel::State::Gesture); ++f)
            c->update(1.0f / 60);
        if (inTransition) {
            GestureRequest next = first;
            next.interrupt = true;
            c->play(next);
            c->update(1.0f / 60);
        }
        return c;
    };
    auto channel = fresh();
    std::vector<glm::mat4> model, skin;
    for (auto _ : state) {
        channel->update(dt);
        localToModel(ch.skeleton(), channel->pose(), model);
        skinningMatrices(model, ch.inverseBind(), skin);
        benchmark::DoNotOptimize(skin.data());
        const auto wanted =
            inTransition ? GestureChannel::State::Transition : GestureChannel::State::Gesture;
        if (channel->state() != wanted) {
            state.PauseTiming();
            channel = fresh();
            state.ResumeTiming();
        }
    }
}

/// Loading the default character from its folder as the engine needs it (skeleton, catalog,
/// every animation), and with its meshes too (range 1), as the viewport needs them.
void BM_LoadCharacter(benchmark::State &state)
{
    const QString folder = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");
    const bool meshes = state.range(0) != 0;
    state.SetLabel(meshes ? "mannequin with meshes" : "mannequin for the engine");
    for (auto _ : state) {
        formats::LoadedCharacter loaded;
        formats::FormatErrors errors;
        if (!formats::loadCharacter(folder, loaded, errors)) {
            state.SkipWithError("cannot load the mannequin");
            return;
        }
        if (meshes && !loaded.modelWithMeshes()) {
            state.SkipWithError("cannot read the mannequin's meshes");
            return;
        }
        benchmark::DoNotOptimize(loaded.model->meshes.size());
    }
}

constexpr int kCmu = 0, kMannequin = 1;
const int kC1AL = int(TransitionVariant::C1AL), kC1ALS = int(TransitionVariant::C1ALS);

} // namespace

BENCHMARK(BM_Slerp<false>)->Arg(10)->Arg(300)->Arg(1500);
BENCHMARK(BM_Slerp<true>)->Arg(10)->Arg(300)->Arg(1500);
BENCHMARK(BM_SampleClip)->Arg(kCmu)->Arg(kMannequin);
BENCHMARK(BM_Blend)->Args({kCmu, 3})->Args({kCmu, 8})->Args({kMannequin, 3})->Args({kMannequin, 8});
BENCHMARK(BM_TransitionGenerate)
    ->Args({kCmu, kC1AL})
    ->Args({kCmu, kC1ALS})
    ->Args({kMannequin, kC1AL})
    ->Args({kMannequin, kC1ALS});
BENCHMARK(BM_TransitionEvaluate)
    ->Args({kCmu, kC1AL})
    ->Args({kCmu, kC1ALS})
    ->Args({kMannequin, kC1AL})
    ->Args({kMannequin, kC1ALS});
BENCHMARK(BM_ForwardKinematicsAndSkinning)->Arg(kCmu)->Arg(kMannequin);
BENCHMARK(BM_Frame)
    ->Args({kCmu, 1, 60})
    ->Args({kCmu, 1, 6000})
    ->Args({kCmu, 0, 60})
    ->Args({kCmu, 0, 6000})
    ->Args({kMannequin, 1, 60})
    ->Args({kMannequin, 0, 60});

BENCHMARK(BM_LoadCharacter)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
