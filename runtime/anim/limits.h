#pragma once

// Natural joint limits (issue 21 item 2): per joint a swing range and a twist range,
// relative to the rest rotation, enforced softly so that motion stays C1.

#include "skeleton.h"

#include <glm/vec2.hpp>

#include <string>
#include <vector>

namespace mpml3d::anim {

/// The range of one joint. A local rotation q is taken relative to the rest rotation,
/// r = rest^-1 q, and split into a twist about the bone (`twistAxis`, in the rest frame)
/// and a swing after it, r = swing * twist. The swing's rotation vector, perpendicular to
/// the bone, has the components (along `swingAxes[0]`, `swingAxes[1]`) that must lie in
/// the quadrants of a rounded rectangle (a superellipse of exponent 4) spanned by
/// `swingMin` and `swingMax` (radians; min <= 0 <= max);
/// the twist angle in [twistMin, twistMax]. Rest (all zero) is always inside.
struct JointLimit
{
    bool limited = false; ///< false: the joint turns freely (a root, a joint without a bone)
    bool mirror = false;  ///< a right-side joint: the range is the left side's, applied to
                          ///< the rotation mirrored across x = 0 (axes are the left's)
    glm::vec3 twistAxis{0, 1, 0};
    glm::vec3 swingAxes[2] = {{1, 0, 0}, {0, 0, 1}};
    glm::vec2 swingMin{-3.0f}, swingMax{3.0f};
    float twistMin = -3.0f, twistMax = 3.0f;
};

/// The limits of a whole skeleton and their soft enforcement.
///
/// A joint's rotation is left exactly as it is up to a soft zone at the end of each side
/// of its range (nearly a fifth of a short side, less of a long one, under 12 degrees;
/// for the swing along its own direction in the rounded rectangle); in the zone, the excess is
/// compressed by an exponential approach that never reaches the limit. The map is continuously
/// differentiable, so a C1 motion stays C1 (a clamp would kink it), and the identity on motion that
/// stays out of the soft zones, which the catalog's footage does.
class JointLimits
{
public:
    JointLimits() = default;
    explicit JointLimits(std::vector<JointLimit> limits) : m_limits(std::move(limits)) {}

    /// Limits from human ranges of motion for the joints of the default characters (the
    /// mannequin's names: spine, chest, neck, head, shoulder_, upperArm_, forearm_, hand_,
    /// fingers, thigh_, shin_, foot_, toe_; the suffix says the side), generous ranges (a
    /// swing up to 170 degrees, twist up to 170 degrees either way) for any other joint
    /// with a bone, none for roots. The twist axis is the bone's direction in the rest
    /// frame (towards the farthest child, or along the joint's own offset for a leaf).
    static JointLimits natural(const Skeleton &skeleton);

    const std::vector<JointLimit> &joints() const { return m_limits; }
    bool empty() const { return m_limits.empty(); }

    /// Twist angle and swing components of `rotation` for joint j (see JointLimit).
    static void decompose(const JointLimit &limit, const glm::quat &relative, float &twist,
                          glm::vec2 &swing);
    /// How far into its range joint j is: 1 at the limit (the larger of the swing's
    /// rounded rectangle's measure and the twist's fraction of its side).
    float usage(const Skeleton &skeleton, int joint, const glm::quat &rotation) const;

    /// Applies the soft limits to every rotation of `pose` (local rotations of `skeleton`).
    void apply(const Skeleton &skeleton, Pose &pose) const;
    /// The soft limit of one rotation.
    glm::quat limit(const Skeleton &skeleton, int joint, const glm::quat &rotation) const;

private:
    std::vector<JointLimit> m_limits;
};

} // namespace mpml3d::anim
