#include "posing.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/norm.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mpml3d::generator {

using glm::quat;
using glm::vec3;

glm::quat rotationDeg(float degrees, glm::vec3 axis)
{
    return glm::angleAxis(glm::radians(degrees), glm::normalize(axis));
}

namespace {

constexpr float kPi = 3.14159265358979f;

/// The rotation that maps direction a0 to a1 and turns b0 (orthogonalized against a0) as
/// close to b1 as possible.
quat frameRotation(vec3 a0, vec3 b0, vec3 a1, vec3 b1)
{
    auto frame = [](vec3 a, vec3 b) {
        a = glm::normalize(a);
        b = glm::normalize(b - glm::dot(a, b) * a);
        return glm::mat3(a, b, glm::cross(a, b));
    };
    return glm::normalize(glm::quat_cast(frame(a1, b1) * glm::transpose(frame(a0, b0))));
}

quat euler(glm::vec3 pitchYawRoll)
{
    return rotationDeg(pitchYawRoll.y, {0, 1, 0}) * rotationDeg(pitchYawRoll.x, {1, 0, 0}) *
           rotationDeg(pitchYawRoll.z, {0, 0, 1});
}

quat rotationOf(const glm::mat4 &m)
{
    return glm::normalize(glm::quat_cast(glm::mat3(m)));
}
vec3 positionOf(const glm::mat4 &m)
{
    return vec3(m[3]);
}

/// Direction of `v` with its component along `axis` removed; `fallback` when degenerate.
vec3 perpendicular(vec3 v, vec3 axis, vec3 fallback)
{
    vec3 p = v - glm::dot(v, axis) * axis;
    if (glm::length2(p) < 1e-10f) p = fallback - glm::dot(fallback, axis) * axis;
    return glm::normalize(p);
}

/// A two-bone chain (upper arm and forearm, or thigh and shin) with its rest geometry.
struct TwoBone
{
    int upper, lower, end;
    vec3 u0, f0; ///< rest directions of the two bones
    vec3 h0;     ///< rest hinge axis
    float a, b;  ///< bone lengths

    TwoBone(const anim::Skeleton &s, const std::vector<vec3> &rest, int up, int low, int e)
        : upper(up), lower(low), end(e)
    {
        const vec3 S = rest[size_t(up)], E = rest[size_t(low)], T = rest[size_t(e)];
        u0 = glm::normalize(E - S);
        f0 = glm::normalize(T - E);
        a = glm::length(E - S);
        b = glm::length(T - E);
        const vec3 dir = glm::normalize(T - S);
        h0 = glm::normalize(glm::cross(perpendicular(E - S, dir, {0, 0, -1}), dir));
        (void)s;
    }

    /// The rest direction the middle joint bends away from the root-target line.
    vec3 restPole(const std::vector<vec3> &rest) const
    {
        const vec3 S = rest[size_t(upper)], T = rest[size_t(end)];
        return perpendicular(rest[size_t(lower)] - S, glm::normalize(T - S), {0, 0, -1});
    }

    /// World rotations of the two bones that put the end joint at `target` with the middle
    /// joint toward `pole`.
    void solve(vec3 S, vec3 target, vec3 pole, quat &upperWorld, quat &lowerWorld) const
    {
        vec3 toT = target - S;
        float D = glm::length(toT);
        const vec3 e = D > 1e-6f ? toT / D : -u0;
        D = std::clamp(D, std::abs(a - b) + 1e-4f, a + b - 1e-4f);
        const vec3 p = perpendicular(pole, e, h0);
        const float cosAlpha = std::clamp((a * a + D * D - b * b) / (2 * a * D), -1.0f, 1.0f);
        const float alpha = std::acos(cosAlpha);
        const vec3 E = S + a * (std::cos(alpha) * e + std::sin(alpha) * p);
        const vec3 T = S + D * e;
        const vec3 u = glm::normalize(E - S), f = glm::normalize(T - E);
        const vec3 h = glm::normalize(glm::cross(p, e));
        upperWorld = frameRotation(u0, h0, u, h);
        lowerWorld = frameRotation(f0, h0, f, h);
    }
};

} // namespace

Rig::Rig(anim::Skeleton skeleton) : m_skeleton(std::move(skeleton))
{
    std::vector<glm::mat4> m;
    anim::localToModel(m_skeleton, anim::Pose::rest(m_skeleton), m);
    for (const glm::mat4 &x : m)
        m_rest.push_back(positionOf(x));
}

int Rig::joint(const std::string &name) const
{
    const int i = m_skeleton.find(name);
    if (i < 0) throw std::logic_error("unknown joint " + name);
    return i;
}

PoseParams Rig::restParams() const
{
    PoseParams p;
    for (Side side : {Side::Left, Side::Right}) {
        ArmParams &a = p.arm(side);
        const TwoBone chain(m_skeleton, m_rest, joint(sided("upperArm", side)),
                            joint(sided("forearm", side)), joint(sided("hand", side)));
        a.wrist = rest(sided("hand", side));
        a.pole = chain.restPole(m_rest);
        a.fingers = glm::normalize(rest(sided("middle1", side)) - a.wrist);
        a.palm = perpendicular(vec3(-sideSign(side), 0, 0), a.fingers, {0, 0, 1});
    }
    return p;
}

anim::Pose Rig::solve(const PoseParams &params, float *twistMemory) const
{
    anim::Pose pose = anim::Pose::rest(m_skeleton);
    auto setRot = [&](const std::string &name, quat q) { pose.rotations[size_t(joint(name))] = q; };

    // Trunk, head, eyes.
    const BodyParams &b = params.body;
    pose.translations[size_t(joint("hips"))] += b.hipsShift;
    setRot("hips", euler(b.pelvis));
    setRot("spine", euler(b.spine));
    setRot("chest", euler(b.chest));
    setRot("neck", euler(b.neck));
    setRot("head", euler(b.head));
    const quat eyes = rotationDeg(b.eyes.x, {0, 1, 0}) * rotationDeg(b.eyes.y, {-1, 0, 0});
    setRot("eye_L", eyes);
    setRot("eye_R", eyes);
    // Shoulders (clavicles).
    for (Side side : {Side::Left, Side::Right}) {
        const float s = sideSign(side);
        const ArmParams &a = params.arm(side);
        setRot(sided("shoulder", side),
               rotationDeg(a.clavicleUp, {0, 0, s}) * rotationDeg(a.clavicleForward, {0, -s, 0}));
    }

    std::vector<glm::mat4> world;
    anim::localToModel(m_skeleton, pose, world);

    // Legs: the feet stay where they are in the rest pose.
    for (Side side : {Side::Left, Side::Right}) {
        const TwoBone leg(m_skeleton, m_rest, joint(sided("thigh", side)),
                          joint(sided("shin", side)), joint(sided("foot", side)));
        const glm::mat4 &hips = world[size_t(joint("hips"))];
        const vec3 S = vec3(hips * glm::vec4(m_skeleton[leg.upper].offset, 1));
        quat upperW, lowerW;
        leg.solve(S, m_rest[size_t(leg.end)], leg.restPole(m_rest), upperW, lowerW);
        pose.rotations[size_t(leg.upper)] = glm::normalize(glm::inverse(rotationOf(hips)) * upperW);
        pose.rotations[size_t(leg.lower)] = glm::normalize(glm::inverse(upperW) * lowerW);
        pose.rotations[size_t(leg.end)] = glm::normalize(glm::inverse(lowerW));
    }

    // Arms: two-bone IK in the frame of the shoulder (the clavicle, which moves with the chest),
    // the forearm takes most of the hand's twist.
    for (Side side : {Side::Left, Side::Right}) {
        const int shoulder = joint(sided("shoulder", side));
        const glm::mat4 chestMove =
            world[size_t(shoulder)] * glm::translate(glm::mat4(1), -m_rest[size_t(shoulder)]);
        const quat chestRot = rotationOf(world[size_t(shoulder)]);
        const ArmParams &a = params.arm(side);
        const ArmParams restArm = restParams().arm(side);
        const TwoBone arm(m_skeleton, m_rest, joint(sided("upperArm", side)),
                          joint(sided("forearm", side)), joint(sided("hand", side)));
        const glm::mat4 &clavicle = world[size_t(joint(sided("shoulder", side)))];
        const vec3 S = vec3(clavicle * glm::vec4(m_skeleton[arm.upper].offset, 1));
        const vec3 target = vec3(chestMove * glm::vec4(a.wrist, 1));
        quat upperW, lowerW;
        arm.solve(S, target, chestRot * a.pole, upperW, lowerW);

        const quat handW =
            chestRot * frameRotation(restArm.fingers, restArm.palm, a.fingers, a.palm);
        const quat handLocal = glm::inverse(lowerW) * handW;
        float twist = 2 * std::atan2(glm::dot(vec3(handLocal.x, handLocal.y, handLocal.z), arm.f0),
                                     handLocal.w);
        if (twist > kPi) twist -= 2 * kPi;
        if (twist < -kPi) twist += 2 * kPi;
        if (twistMemory) {
            float &last = twistMemory[side == Side::Left ? 0 : 1];
            if (std::isfinite(last)) twist += 2 * kPi * std::round((last - twist) / (2 * kPi));
            last = twist;
        }
        lowerW = glm::normalize(lowerW * glm::angleAxis(0.65f * twist, arm.f0));

        pose.rotations[size_t(arm.upper)] =
            glm::normalize(glm::inverse(rotationOf(clavicle)) * upperW);
        pose.rotations[size_t(arm.lower)] = glm::normalize(glm::inverse(upperW) * lowerW);
        pose.rotations[size_t(arm.end)] = glm::normalize(glm::inverse(lowerW) * handW);

        // Fingers: curl toward the palm about each segment's own knuckle axis.
        const vec3 palm0 = restArm.palm;
        static const float spreadShare[5] = {0.3f, 1.0f, 0.2f, -0.5f, -1.0f};
        static const float curlShare[3] = {1.0f, 1.1f, 0.8f};
        for (int f = 0; f < 5; ++f) {
            for (int k = 0; k < 3; ++k) {
                const std::string base = std::string(kFingers[f]);
                const int j = joint(base + std::to_string(k + 1) + sideSuffix(side));
                const vec3 from = m_rest[size_t(j)];
                const vec3 to =
                    k < 2 ? m_rest[size_t(joint(base + std::to_string(k + 2) + sideSuffix(side)))]
                          : from + (from - m_rest[size_t(m_skeleton[j].parent)]);
                const vec3 dir = glm::normalize(to - from);
                const vec3 axis = glm::normalize(glm::cross(dir, palm0));
                float share = curlShare[k];
                if (f == 0 && k == 0) share = 0.4f;
                quat q = rotationDeg(a.hand.curl[size_t(f)] * share, axis);
                if (k == 0) q = rotationDeg(a.hand.spread * spreadShare[f], {-1, 0, 0}) * q;
                pose.rotations[size_t(j)] = q;
            }
        }
    }
    return pose;
}

namespace {

/// Calls `f(float&)` for every number of the parameters, in a fixed order.
template<class P, class F> void forEachNumber(P &p, F &&f)
{
    auto v3 = [&](auto &v) { f(v.x), f(v.y), f(v.z); };
    v3(p.body.hipsShift);
    v3(p.body.pelvis);
    v3(p.body.spine);
    v3(p.body.chest);
    v3(p.body.neck);
    v3(p.body.head);
    f(p.body.eyes.x), f(p.body.eyes.y);
    for (auto &a : p.arms) {
        v3(a.wrist), v3(a.pole), v3(a.fingers), v3(a.palm);
        f(a.clavicleUp), f(a.clavicleForward);
        for (auto &c : a.hand.curl)
            f(c);
        f(a.hand.spread);
    }
}

std::vector<float> flatten(PoseParams p)
{
    std::vector<float> v;
    forEachNumber(p, [&](float &x) { v.push_back(x); });
    return v;
}

PoseParams unflatten(const std::vector<float> &v)
{
    PoseParams p;
    size_t i = 0;
    forEachNumber(p, [&](float &x) { x = v[i++]; });
    return p;
}

PoseParams interpolate(const std::vector<Key> &keys, float t)
{
    if (keys.empty()) throw std::logic_error("a timeline without keys");
    if (t <= keys.front().time) return keys.front().pose;
    if (t >= keys.back().time) return keys.back().pose;
    size_t i = 0;
    while (i + 2 < keys.size() && keys[i + 1].time <= t)
        ++i;
    const Key &k0 = keys[i], &k1 = keys[i + 1];
    const std::vector<float> p0 = flatten(k0.pose), p1 = flatten(k1.pose);
    const float h = k1.time - k0.time;
    // Catmull-Rom tangents (per second) at pass-through keys, zero at stops.
    auto tangent = [&](size_t k) {
        std::vector<float> m(p0.size(), 0.0f);
        if (!keys[k].passThrough || k == 0 || k + 1 == keys.size()) return m;
        const std::vector<float> a = flatten(keys[k - 1].pose), c = flatten(keys[k + 1].pose);
        const float dt = keys[k + 1].time - keys[k - 1].time;
        for (size_t n = 0; n < m.size(); ++n)
            m[n] = (c[n] - a[n]) / dt;
        return m;
    };
    const std::vector<float> m0 = tangent(i), m1 = tangent(i + 1);
    const float s = (t - k0.time) / h, s2 = s * s, s3 = s2 * s;
    const float h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2,
                h11 = s3 - s2;
    std::vector<float> out(p0.size());
    for (size_t n = 0; n < out.size(); ++n)
        out[n] = h00 * p0[n] + h10 * h * m0[n] + h01 * p1[n] + h11 * h * m1[n];
    return unflatten(out);
}

} // namespace

PoseParams Timeline::at(float t) const
{
    PoseParams p = interpolate(keys, t);
    if (handLag > 0 && !keys.empty()) {
        // The lag fades out before the last key, so the timeline still ends in its last pose.
        const float fade = std::clamp((keys.back().time - t) / (2 * handLag), 0.0f, 1.0f);
        const PoseParams lagged = interpolate(keys, t - handLag * fade);
        for (int s = 0; s < 2; ++s) {
            p.arms[size_t(s)].fingers = lagged.arms[size_t(s)].fingers;
            p.arms[size_t(s)].palm = lagged.arms[size_t(s)].palm;
            p.arms[size_t(s)].hand = lagged.arms[size_t(s)].hand;
        }
    }
    return p;
}

float maxAngleDifference(const anim::Pose &a, const anim::Pose &b)
{
    float worst = 0;
    for (size_t i = 0; i < a.rotations.size() && i < b.rotations.size(); ++i) {
        const float d = std::min(1.0f, std::abs(glm::dot(a.rotations[i], b.rotations[i])));
        worst = std::max(worst, glm::degrees(2 * std::acos(d)));
    }
    return worst;
}

namespace {

float angleDeg(const quat &a, const quat &b)
{
    const float d = std::min(1.0f, std::abs(glm::dot(a, b)));
    return glm::degrees(2 * std::acos(d));
}

quat slerpShortest(const quat &a, quat b, float t)
{
    if (glm::dot(a, b) < 0) b = -b;
    return glm::normalize(glm::slerp(a, b, t));
}

/// Marks the keys of [first, last] that linear interpolation between the kept neighbours
/// cannot drop (Douglas-Peucker). `error(i, j, k)` is the error at k of interpolating i..j.
template<class Error>
void simplify(size_t first, size_t last, std::vector<bool> &keep, const Error &error,
              float tolerance)
{
    if (last <= first + 1) return;
    float worst = 0;
    size_t at = first;
    for (size_t k = first + 1; k < last; ++k) {
        const float e = error(first, last, k);
        if (e > worst) worst = e, at = k;
    }
    if (worst <= tolerance) return;
    keep[at] = true;
    simplify(first, at, keep, error, tolerance);
    simplify(at, last, keep, error, tolerance);
}

template<class Error>
std::vector<bool> reduceKeys(const std::vector<bool> &forced, const Error &error, float tolerance)
{
    std::vector<bool> keep = forced;
    size_t start = 0;
    for (size_t k = 1; k < keep.size(); ++k) {
        if (!forced[k]) continue;
        simplify(start, k, keep, error, tolerance);
        start = k;
    }
    return keep;
}

} // namespace

anim::Clip bakeClip(const Rig &rig, const std::string &name,
                    const std::function<PoseParams(float)> &poseAt,
                    const std::vector<PhaseSpec> &phases,
                    const std::vector<std::string> &alwaysTracked, float fps, float toleranceDeg)
{
    anim::Clip clip;
    clip.name = name;
    clip.duration = phases.back().end;
    float begin = 0;
    for (const PhaseSpec &p : phases) {
        clip.phases.push_back({p.name, begin, p.end, p.performing, p.vital, p.vitalHold});
        begin = p.end;
    }

    // Sample times: every phase boundary (always kept as keys) and a regular grid between them,
    // on whole milliseconds so the files stay short.
    for (anim::Phase &p : clip.phases) {
        p.begin = std::round(p.begin * 1000.0f) / 1000.0f;
        p.end = std::round(p.end * 1000.0f) / 1000.0f;
    }
    clip.duration = clip.phases.back().end;
    std::vector<float> boundaries{0};
    for (const anim::Phase &p : clip.phases)
        boundaries.push_back(p.end);
    std::vector<float> times;
    std::vector<bool> forced;
    for (size_t b = 0; b + 1 < boundaries.size(); ++b) {
        const float t0 = boundaries[b], t1 = boundaries[b + 1];
        const int steps = std::max(1, int(std::round((t1 - t0) * fps)));
        for (int k = 0; k < steps; ++k) {
            times.push_back(std::round((t0 + (t1 - t0) * float(k) / float(steps)) * 1000.0f) /
                            1000.0f);
            forced.push_back(k == 0);
        }
    }
    times.push_back(clip.duration);
    forced.push_back(true);

    std::vector<anim::Pose> poses;
    float twist[2] = {NAN, NAN};
    for (float t : times)
        poses.push_back(rig.solve(poseAt(t), twist));

    const anim::Skeleton &sk = rig.skeleton();
    for (int j = 0; j < sk.size(); ++j) {
        const std::string &joint = sk[j].name;
        float moved = 0;
        for (const anim::Pose &p : poses)
            moved = std::max(moved, angleDeg(p.rotations[size_t(j)], sk[j].rotation));
        const bool always =
            std::find(alwaysTracked.begin(), alwaysTracked.end(), joint) != alwaysTracked.end();
        if (moved < 0.02f && !always) continue;
        // Keep the quaternions in one hemisphere so neighbouring keys interpolate the short way.
        std::vector<quat> q;
        for (const anim::Pose &p : poses) {
            quat r = p.rotations[size_t(j)];
            if (!q.empty() && glm::dot(q.back(), r) < 0) r = -r;
            if (q.empty() && r.w < 0) r = -r;
            q.push_back(r);
        }
        auto error = [&](size_t i0, size_t i1, size_t k) {
            const float s = (times[k] - times[i0]) / (times[i1] - times[i0]);
            return angleDeg(slerpShortest(q[i0], q[i1], s), q[k]);
        };
        // Fingers and eyes are small: a coarser tolerance keeps their tracks short.
        bool small = joint.rfind("eye", 0) == 0;
        for (const char *finger : kFingers)
            small = small || joint.rfind(finger, 0) == 0;
        const std::vector<bool> keep =
            reduceKeys(forced, error, small ? 2.5f * toleranceDeg : toleranceDeg);
        anim::RotationTrack track;
        track.joint = joint;
        for (size_t k = 0; k < times.size(); ++k)
            if (keep[k]) {
                track.times.push_back(times[k]);
                track.values.push_back(q[k]);
            }
        clip.rotations.push_back(std::move(track));
    }

    // The only translation: the hips (weight shift).
    const int hips = rig.joint("hips");
    float shifted = 0;
    for (const anim::Pose &p : poses)
        shifted = std::max(shifted, glm::length(p.translations[size_t(hips)] - sk[hips].offset));
    if (shifted > 1e-4f) {
        auto error = [&](size_t i0, size_t i1, size_t k) {
            const float s = (times[k] - times[i0]) / (times[i1] - times[i0]);
            const vec3 v = glm::mix(poses[i0].translations[size_t(hips)],
                                    poses[i1].translations[size_t(hips)], s);
            return glm::length(v - poses[k].translations[size_t(hips)]);
        };
        const std::vector<bool> keep = reduceKeys(forced, error, 2e-4f);
        anim::TranslationTrack track;
        track.joint = "hips";
        for (size_t k = 0; k < times.size(); ++k)
            if (keep[k]) {
                track.times.push_back(times[k]);
                track.values.push_back(poses[k].translations[size_t(hips)]);
            }
        clip.translations.push_back(std::move(track));
    }
    return clip;
}

} // namespace mpml3d::generator
