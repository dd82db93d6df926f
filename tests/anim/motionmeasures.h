#pragma once

// Independent measures of a transition for the tests: velocity jumps at the junctions by
// second-order finite differences of the sampled motion, and overshoot beyond the
// junction interval (the arc between the junction orientations).

#include "anim/channel.h"
#include "anim/limits.h"
#include "anim/quat.h"
#include "anim/transition.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace motionmeasures {

using namespace mpml3d::anim;

/// Body-frame angular velocity at q0 from the samples q(0), q(h), q(2h) (or, with h < 0,
/// q(0), q(-|h|), q(-2|h|)): (4 r(h) - r(2h)) / 2h with r the rotation vector from q0,
/// exact for any motion whose rotation vector is quadratic in time.
inline glm::vec3 velocityAt(const glm::quat &q0, const glm::quat &q1, const glm::quat &q2, float h)
{
    const glm::vec3 r1 = rotationVectorOf(glm::conjugate(q0) * q1),
                    r2 = rotationVectorOf(glm::conjugate(q0) * q2);
    return (4.0f * r1 - r2) / (2 * h);
}

/// Rotation angle from p to the nearest point of the shortest arc between a and b.
inline float distanceToArc(const glm::quat &a, glm::quat b, const glm::quat &p)
{
    b = alignTo(a, b);
    float best = std::min(angleBetween(p, a), angleBetween(p, b));
    const float c = dot4(a, b);
    glm::quat e = b - a * c;
    const float n = std::sqrt(dot4(e, e));
    if (n < 1e-6f) return best;
    e = e * (1 / n);
    const float theta = std::atan2(n, c);
    for (float sign : {1.0f, -1.0f}) {
        const glm::quat ps = p * sign;
        const float x = dot4(ps, a), y = dot4(ps, e), phi = std::atan2(y, x);
        if (phi >= 0 && phi <= theta)
            best = std::min(best, 2 * std::acos(std::min(1.0f, std::sqrt(x * x + y * y))));
    }
    return best;
}

/// What one cut measures.
struct CutMeasure
{
    float worstJump = 0;      ///< largest velocity jump at a junction, rad/s
    float worstJumpSpeed = 0; ///< the junction speed there
    int worstJumpJoint = -1;
    bool broken = false;    ///< a jump beyond 2 % of the junction speed + 0.05 rad/s
    float overshoot = 0;    ///< largest overshoot beyond the junction arc, radians
    float overshootGap = 0; ///< that joint's gap
    int overshootJoint = -1;
    bool overshootWithin = true; ///< every joint within max(5 % of its gap, 3 degrees)
    bool outside = false;        ///< a joint outside its natural limits
};

/// The source velocity at its junction measured on the source motion itself (not the
/// configuration's estimate), the target's on the target motion.
struct Junctions
{
    Configuration start, end;
    std::vector<glm::vec3> sourceVelocity, targetVelocity;
};

/// Junctions of a cut from `from` at its blended time `at` into `to`'s performing phase,
/// or into the rest pose (still) when `to` is null.
inline Junctions junctions(const Character &ch, GestureState from, GestureState *to, float at)
{
    constexpr float h = 5e-5f;
    Junctions j;
    from.seek(at);
    j.start = from.configuration(true);
    const int n = ch.skeleton().size();
    j.sourceVelocity.assign(size_t(n), glm::vec3(0.0f));
    j.targetVelocity.assign(size_t(n), glm::vec3(0.0f));
    const float t = from.time();
    if (t >= 2 * h) {
        Pose p1 = ch.restPose(), p2 = ch.restPose();
        from.evaluateAt(t - h, p1);
        from.evaluateAt(t - 2 * h, p2);
        for (int i = 0; i < n; ++i)
            j.sourceVelocity[size_t(i)] =
                velocityAt(j.start.pose.rotations[size_t(i)], p1.rotations[size_t(i)],
                           p2.rotations[size_t(i)], -h);
    }
    if (to) {
        to->seekKey(to->verb().performBeginKey());
        j.end = to->configuration(false);
        const float te = to->time();
        Pose p1 = ch.restPose(), p2 = ch.restPose();
        to->evaluateAt(te + h, p1);
        to->evaluateAt(te + 2 * h, p2);
        for (int i = 0; i < n; ++i)
            j.targetVelocity[size_t(i)] =
                velocityAt(j.end.pose.rotations[size_t(i)], p1.rotations[size_t(i)],
                           p2.rotations[size_t(i)], h);
    } else {
        j.end = {ch.restPose(), PoseVelocity::zero(n)};
    }
    return j;
}

/// Measures a Bezier-variant transition between the junctions `j`; with `limits`, also
/// whether a joint leaves its natural limits, and with `applyLimits` the curve as the
/// limits make it (every sampled pose limited).
inline CutMeasure measure(const Skeleton &s, const Transition &tr, const Junctions &j,
                          const JointLimits *limits = nullptr, bool applyLimits = false)
{
    CutMeasure m;
    const float D = tr.duration(), h = std::min(5e-4f, D / 8);
    const int n = s.size();
    Pose a0 = j.start.pose, a1 = a0, a2 = a0, b0 = a0, b1 = a0, b2 = a0;
    tr.evaluate(0, a0);
    tr.evaluate(h, a1);
    tr.evaluate(2 * h, a2);
    tr.evaluate(D, b0);
    tr.evaluate(D - h, b1);
    tr.evaluate(D - 2 * h, b2);
    if (limits && applyLimits)
        for (Pose *p : {&a0, &a1, &a2, &b0, &b1, &b2})
            limits->apply(s, *p);
    auto check = [&](const glm::vec3 &curve, const glm::vec3 &motion, int joint) {
        const float jump = glm::length(curve - motion), speed = glm::length(motion);
        if (jump > 0.05f + 0.02f * speed) m.broken = true;
        if (jump > m.worstJump) {
            m.worstJump = jump;
            m.worstJumpSpeed = speed;
            m.worstJumpJoint = joint;
        }
    };
    for (int i = 0; i < n; ++i) {
        const size_t k = size_t(i);
        check(velocityAt(a0.rotations[k], a1.rotations[k], a2.rotations[k], h), j.sourceVelocity[k],
              i);
        check(velocityAt(b0.rotations[k], b1.rotations[k], b2.rotations[k], -h),
              j.targetVelocity[k], i);
    }
    constexpr int kSamples = 64;
    Pose p = a0;
    for (int f = 1; f < kSamples; ++f) {
        tr.evaluate(D * float(f) / kSamples, p);
        if (limits) {
            if (applyLimits) limits->apply(s, p);
            for (int i = 0; i < n; ++i)
                if (limits->usage(s, i, p.rotations[size_t(i)]) > 1.0f + 1e-5f) m.outside = true;
        }
        for (int i = 0; i < n; ++i) {
            const size_t k = size_t(i);
            const glm::quat &qs = j.start.pose.rotations[k], &qe = j.end.pose.rotations[k];
            const float over = distanceToArc(qs, qe, p.rotations[k]);
            const float gap = angleBetween(qs, qe);
            if (over > std::max(0.05f * gap, glm::radians(3.0f))) m.overshootWithin = false;
            if (over > m.overshoot) {
                m.overshoot = over;
                m.overshootGap = gap;
                m.overshootJoint = i;
            }
        }
    }
    return m;
}

} // namespace motionmeasures
