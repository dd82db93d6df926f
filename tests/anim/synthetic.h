#pragma once

// A small synthetic character for the engine's tests and benchmarks: an arm on a spine,
// and gestures made of analytic keyframes, so expected values can be worked out by hand.

#include "anim/character.h"
#include "anim/quat.h"

#include <cmath>
#include <functional>
#include <memory>

namespace synthetic {

using namespace mpml3d::anim;

inline Skeleton skeleton()
{
    std::vector<Joint> j = {
        {"hips", -1, {0, 1.0f, 0}, {1, 0, 0, 0}, 0.10f},
        {"spine", 0, {0, 0.10f, 0}, {1, 0, 0, 0}, 0.20f},
        {"chest", 1, {0, 0.20f, 0}, {1, 0, 0, 0}, 0.20f},
        {"upperArm", 2, {0.20f, 0.10f, 0}, {1, 0, 0, 0}, 0.30f},
        {"forearm", 3, {0.30f, 0, 0}, {1, 0, 0, 0}, 0.25f},
        {"hand", 4, {0.25f, 0, 0}, {1, 0, 0, 0}, 0.08f},
        {"finger", 5, {0.08f, 0, 0}, {1, 0, 0, 0}, 0.03f},
    };
    return Skeleton(j);
}

inline float smooth(float x)
{
    x = std::clamp(x, 0.0f, 1.0f);
    return x * x * (3 - 2 * x);
}

/// Rotation keys at 30 per second of `angle(t)` about `axis`.
inline RotationTrack track(const std::string &joint, float duration, glm::vec3 axis,
                           const std::function<float(float)> &angle)
{
    RotationTrack r;
    r.joint = joint;
    const int n = int(std::ceil(duration * 30));
    for (int k = 0; k <= n; ++k) {
        const float t = std::min(duration, float(k) / 30);
        r.times.push_back(t);
        r.values.push_back(glm::angleAxis(angle(t), glm::normalize(axis)));
    }
    return r;
}

/// A "lift": the arm rises by `amplitude` radians during preparation, beats in the stroke
/// and returns. Phase lengths scale with 1 / (1 + speed).
inline Clip lift(const std::string &name, float amplitude, float speed)
{
    const float k = 1.0f / (1.0f + speed);
    const float p = 0.4f * k, s = 0.8f * k, e = 1.2f * k;
    Clip c;
    c.name = name;
    c.duration = e;
    c.phases = {{"preparation", 0, p}, {"stroke", p, s, true}, {"retraction", s, e}};
    auto arm = [=](float t) {
        if (t < p) return amplitude * smooth(t / p);
        if (t < s) return amplitude * (1 + 0.3f * std::sin(float(M_PI) * (t - p) / (s - p)));
        return amplitude * (1 - smooth((t - s) / (e - s)));
    };
    c.rotations.push_back(track("upperArm", e, {0, 0, 1}, arm));
    c.rotations.push_back(track("forearm", e, {0, 1, 0}, [=](float t) { return -0.8f * arm(t); }));
    c.rotations.push_back(track("finger", e, {0, 0, 1}, [=](float t) { return 0.5f * arm(t); }));
    TranslationTrack h;
    h.joint = "hips";
    for (int i = 0; i <= 6; ++i) {
        const float t = e * float(i) / 6;
        h.times.push_back(t);
        h.values.push_back({0.02f * arm(t), 1.0f, 0});
    }
    c.translations.push_back(h);
    return c;
}

/// A posture with vital phases: preparation, fold (vital), hold (vital or vital hold,
/// performing), unfold (vital), retraction.
inline Clip fold(const std::string &name, bool vitalHold)
{
    Clip c;
    c.name = name;
    c.duration = 1.8f;
    c.phases = {{"preparation", 0, 0.3f},
                {"fold", 0.3f, 0.6f, false, true},
                {"hold", 0.6f, 1.2f, true, true, vitalHold},
                {"unfold", 1.2f, 1.5f, false, true},
                {"retraction", 1.5f, 1.8f}};
    auto arm = [](float t) {
        if (t < 0.6f) return -1.2f * smooth(t / 0.6f);
        if (t < 1.2f) return -1.2f;
        return -1.2f * (1 - smooth((t - 1.2f) / 0.6f));
    };
    c.rotations.push_back(track("upperArm", c.duration, {0, 1, 0}, arm));
    c.rotations.push_back(
        track("forearm", c.duration, {0, 1, 0}, [=](float t) { return 1.5f * arm(t); }));
    return c;
}

inline Clip sway()
{
    Clip c;
    c.name = "sway";
    c.duration = 4;
    c.rotations.push_back(track("spine", 4, {0, 0, 1},
                                [](float t) { return 0.02f * std::sin(float(M_PI) * t / 2); }));
    return c;
}

inline std::shared_ptr<GestureCatalog> catalog()
{
    auto cat = std::make_shared<GestureCatalog>();
    cat->clips = {lift("lift-slow-low", 0.6f, 0),
                  lift("lift-slow-high", 1.4f, 0),
                  lift("lift-fast-low", 0.6f, 1),
                  lift("lift-fast-high", 1.4f, 1),
                  fold("fold", false),
                  fold("hide", true),
                  sway()};
    GestureDefinition lift;
    lift.name = "lift";
    lift.adverbs = {{"speed", 0, 1, 0}, {"amplitude", 0, 1, 0.5f}};
    lift.samples = {{"lift-slow-low", {0, 0}, 0},
                    {"lift-slow-high", {0, 1}, 1},
                    {"lift-fast-low", {1, 0}, 2},
                    {"lift-fast-high", {1, 1}, 3}};
    GestureDefinition foldDef;
    foldDef.name = "fold";
    foldDef.type = MotionType::Posture;
    foldDef.samples = {{"fold", {}, 4}};
    GestureDefinition hide = foldDef;
    hide.name = "hide";
    hide.samples = {{"hide", {}, 5}};
    cat->gestures = {lift, foldDef, hide};
    cat->secondary = "sway";
    cat->secondaryClip = 6;
    return cat;
}

inline std::shared_ptr<const Character> character()
{
    std::string error;
    auto c = Character::build(skeleton(), catalog(), &error);
    if (!c) std::abort();
    return c;
}

} // namespace synthetic
