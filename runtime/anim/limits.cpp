#include "limits.h"

#include "quat.h"

#include <algorithm>
#include <cmath>
#include <string_view>

namespace mpml3d::anim {

namespace {

/// A human range of motion, degrees: swing about the two axes perpendicular to the bone
/// (see axesFor) and twist about it, for the left side.
struct HumanRange
{
    std::string_view name;
    float aMin, aMax, bMin, bMax, twistMin, twistMax;
};

// Ranges of motion of an adult (after the AAOS tables), for the mannequin's rest pose,
// widened where the catalog's gestures reach further than clinical measurements (the
// wrist and the forearm's twist; tst_motion checks that no gesture reaches into the soft
// zone of any range). Bones of the spine, neck, arms, fingers and legs point along y,
// feet and toes along +z, shoulders along +x. For a bone along y the first swing axis is
// x (a positive swing turns a hanging limb backwards), the second z (a positive swing
// turns a hanging left limb outwards: abduction of the arm, spreading the fingers; the
// fingers curl about it, negative). Twist is about the bone.
constexpr HumanRange kRanges[] = {
    {"spine", -35, 45, -30, 30, -30, 30},     {"chest", -30, 40, -30, 30, -40, 40},
    {"neck", -45, 60, -40, 40, -60, 60},      {"head", -40, 45, -35, 35, -60, 60},
    {"shoulder", -30, 30, -20, 35, -20, 20},  {"upperArm", -180, 60, -45, 180, -90, 90},
    {"forearm", -170, 10, -40, 20, -100, 90}, {"hand", -80, 90, -85, 85, -60, 45},
    {"thumb", -50, 50, -70, 50, -30, 30},     {"index", -30, 30, -115, 25, -15, 15},
    {"middle", -30, 30, -115, 25, -15, 15},   {"ring", -30, 30, -115, 25, -15, 15},
    {"pinky", -30, 30, -115, 25, -15, 15},    {"thigh", -125, 30, -30, 45, -45, 45},
    {"shin", -10, 150, -10, 10, -30, 30},     {"foot", -50, 30, -25, 25, -25, 25},
    {"toe", -40, 70, -10, 10, -10, 10},
};

/// The soft zone at the end of a side of length `range`: a fifth of a short range, less
/// of a long one (12 degrees at most), smoothly in the range: the harmonic combination
/// of the two.
float margin(float range)
{
    constexpr float kMost = 0.2094f;
    const float fifth = 0.2f * range;
    return fifth * kMost / (fifth + kMost);
}

glm::quat mirrored(const glm::quat &q)
{
    return {q.w, q.x, -q.y, -q.z}; // the rotation mirrored across the plane x = 0
}

glm::vec3 mirrored(const glm::vec3 &v)
{
    return {-v.x, v.y, v.z};
}

/// The two swing axes of a bone along `t`: the other model axes in the order x, y, z,
/// made perpendicular to t.
void axesFor(const glm::vec3 &t, glm::vec3 axes[2])
{
    const glm::vec3 a = glm::abs(t);
    const int dominant = a.x >= a.y && a.x >= a.z ? 0 : (a.y >= a.z ? 1 : 2);
    int k = 0;
    for (int i = 0; i < 3; ++i) {
        if (i == dominant) continue;
        glm::vec3 e(0.0f);
        e[i] = 1;
        for (int m = 0; m < k; ++m)
            e -= glm::dot(e, axes[m]) * axes[m];
        e -= glm::dot(e, t) * t;
        axes[k++] = glm::normalize(e);
    }
}

/// The name without a side suffix and without trailing digits ("index2_R" -> "index"),
/// and whether it is a right-side joint.
std::string_view baseName(std::string_view name, bool &right)
{
    right = false;
    if (name.size() > 2 && name[name.size() - 2] == '_') {
        right = name.back() == 'R';
        name.remove_suffix(2);
    }
    while (!name.empty() && name.back() >= '0' && name.back() <= '9')
        name.remove_suffix(1);
    return name;
}

/// x in (-inf, inf) on a side of length `range` > 0: the identity up to the soft zone,
/// then approaching range, continuously differentiable.
float soft(float x, float range)
{
    const float room = margin(range), knee = range - room;
    if (x <= knee) return x;
    return knee + room * (1 - std::exp(-(x - knee) / room));
}

} // namespace

JointLimits JointLimits::natural(const Skeleton &skeleton)
{
    std::vector<JointLimit> limits(size_t(skeleton.size()));
    for (int j = 0; j < skeleton.size(); ++j) {
        JointLimit &l = limits[size_t(j)];
        if (skeleton[j].parent < 0) continue; // the root moves the whole body
        // The bone: towards the farthest child, or along the joint's own offset.
        glm::vec3 bone(0.0f);
        for (int c = j + 1; c < skeleton.size(); ++c)
            if (skeleton[c].parent == j && glm::length(skeleton[c].offset) > glm::length(bone))
                bone = skeleton[c].offset;
        // The head's children are the eyes, off to the front: its bone goes on along the
        // neck.
        if (glm::length(bone) < 1e-6f || skeleton[j].name == "head") bone = skeleton[j].offset;
        if (glm::length(bone) < 1e-6f) continue;
        bool right = false;
        const std::string_view base = baseName(skeleton[j].name, right);
        const HumanRange *range = nullptr;
        for (const HumanRange &r : kRanges)
            if (r.name == base) range = &r;
        l.limited = true;
        l.mirror = right && range;
        l.twistAxis = glm::normalize(l.mirror ? mirrored(bone) : bone);
        axesFor(l.twistAxis, l.swingAxes);
        if (range) {
            l.swingMin = glm::radians(glm::vec2(range->aMin, range->bMin));
            l.swingMax = glm::radians(glm::vec2(range->aMax, range->bMax));
            l.twistMin = glm::radians(range->twistMin);
            l.twistMax = glm::radians(range->twistMax);
        } else {
            l.swingMin = glm::vec2(glm::radians(-170.0f));
            l.swingMax = glm::vec2(glm::radians(170.0f));
            l.twistMin = glm::radians(-170.0f);
            l.twistMax = glm::radians(170.0f);
        }
    }
    return JointLimits(std::move(limits));
}

void JointLimits::decompose(const JointLimit &limit, const glm::quat &relative, float &twist,
                            glm::vec2 &swing)
{
    glm::quat r = relative.w < 0 ? -relative : relative;
    const glm::vec3 v(r.x, r.y, r.z);
    const float along = glm::dot(v, limit.twistAxis);
    twist = 2 * std::atan2(along, r.w);
    glm::quat tw(r.w, limit.twistAxis * along);
    const float n = std::sqrt(dot4(tw, tw));
    tw = n > 1e-9f ? tw * (1 / n) : glm::quat(1, 0, 0, 0);
    const glm::vec3 s = rotationVectorOf(r * glm::conjugate(tw));
    swing = {glm::dot(s, limit.swingAxes[0]), glm::dot(s, limit.swingAxes[1])};
}

namespace {

/// The measure of a swing in its range, 1 on the limit: per quadrant a superellipse of
/// exponent 4 through the two sides' limits (a rounded rectangle: a joint can reach near
/// its full range about both axes at once, as a bent elbow still swings sideways).
float swingMeasure(const JointLimit &l, const glm::vec2 &s)
{
    const float a = s.x / (s.x >= 0 ? l.swingMax.x : -l.swingMin.x);
    const float b = s.y / (s.y >= 0 ? l.swingMax.y : -l.swingMin.y);
    return std::sqrt(std::sqrt(a * a * a * a + b * b * b * b));
}

} // namespace

float JointLimits::usage(const Skeleton &skeleton, int joint, const glm::quat &rotation) const
{
    const JointLimit &l = m_limits[size_t(joint)];
    if (!l.limited) return 0;
    glm::quat r = glm::conjugate(skeleton[joint].rotation) * rotation;
    if (l.mirror) r = mirrored(r);
    float twist;
    glm::vec2 swing;
    decompose(l, r, twist, swing);
    return std::max(swingMeasure(l, swing), twist >= 0 ? twist / l.twistMax : twist / l.twistMin);
}

glm::quat JointLimits::limit(const Skeleton &skeleton, int joint, const glm::quat &rotation) const
{
    const JointLimit &l = m_limits[size_t(joint)];
    if (!l.limited) return rotation;
    const glm::quat &rest = skeleton[joint].rotation;
    glm::quat r = glm::conjugate(rest) * rotation;
    // Inside the smallest knee of every side nothing changes: the common case, decided
    // from the rotation angle alone.
    float smallest = 10;
    for (float side :
         {l.swingMax.x, -l.swingMin.x, l.swingMax.y, -l.swingMin.y, l.twistMax, -l.twistMin})
        smallest = std::min(smallest, side - margin(side));
    const float s2 = r.x * r.x + r.y * r.y + r.z * r.z, half = std::sin(0.5f * smallest);
    if (s2 <= half * half) return rotation;
    if (l.mirror) r = mirrored(r);
    float twist;
    glm::vec2 swing;
    decompose(l, r, twist, swing);
    // Half a turn away from rest a twist (or swing) has two sides: a rotation that passes
    // there would jump from one end of the range to the other. Beyond the middle between
    // the range and half a turn the angle is folded back, continuously, to reach rest at
    // half a turn; only motion far outside any range gets there.
    bool changed = false;
    const float twistSide = std::max(l.twistMax, -l.twistMin);
    const float twistFold = std::min(0.5f * (float(M_PI) + twistSide), 0.97f * float(M_PI));
    if (std::abs(twist) > twistFold) {
        const float beyond = std::abs(twist) - twistFold, far = float(M_PI) - twistFold;
        twist = std::copysign(twistFold - beyond * (twistFold / far), twist);
        changed = true;
    }
    const float swingSide = std::max({l.swingMax.x, -l.swingMin.x, l.swingMax.y, -l.swingMin.y});
    const float swingFold = std::min(0.5f * (float(M_PI) + swingSide), 0.97f * float(M_PI));
    if (const float angle = glm::length(swing); angle > swingFold) {
        swing *= swingFold * (float(M_PI) - angle) / (float(M_PI) - swingFold) / angle;
        changed = true;
    }
    // The swing is scaled along its own direction, where the range's extent is
    // |swing| / m.
    const float m = swingMeasure(l, swing), length = glm::length(swing);
    if (m > 1e-6f) {
        const float extent = length / m, limited = soft(length, extent);
        if (limited < length) {
            swing *= limited / length;
            changed = true;
        }
    }
    if (twist > l.twistMax - margin(l.twistMax)) {
        twist = soft(twist, l.twistMax);
        changed = true;
    } else if (twist < l.twistMin + margin(-l.twistMin)) {
        twist = -soft(-twist, -l.twistMin);
        changed = true;
    }
    if (!changed) return rotation;
    glm::quat out = rotationVector(swing.x * l.swingAxes[0] + swing.y * l.swingAxes[1]) *
                    rotationVector(l.twistAxis * twist);
    if (l.mirror) out = mirrored(out);
    out = rest * out;
    return alignTo(rotation, out);
}

void JointLimits::apply(const Skeleton &skeleton, Pose &pose) const
{
    const int n = std::min(int(m_limits.size()), pose.size());
    for (int j = 0; j < n; ++j)
        pose.rotations[size_t(j)] = limit(skeleton, j, pose.rotations[size_t(j)]);
}

} // namespace mpml3d::anim
