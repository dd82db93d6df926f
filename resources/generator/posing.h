#pragma once

// Posing the mannequin from a few intuitive parameters (hand targets, elbow directions,
// trunk angles, finger curls) instead of raw joint rotations, and baking timelines of
// such parameters into keyframed clips. Every gesture in gestures.cpp is written with it.

#include "rig.h"

#include "anim/clip.h"

#include <array>
#include <functional>
#include <string>
#include <vector>

namespace mpml3d::generator {

/// Finger posture, added to the relaxed curl of the rest pose. Degrees per joint.
struct HandShape
{
    std::array<float, 5> curl{0, 0, 0, 0,
                              0}; ///< thumb, index, middle, ring, pinky; < 0 straightens
    float spread = 0;             ///< fans the fingers apart (> 0) or together
};

/// One arm. Positions and directions are in the shoulder frame: model coordinates of the rest
/// pose that move along when the trunk bends or the clavicle lifts.
struct ArmParams
{
    glm::vec3 wrist{0};                        ///< where the wrist (joint hand_S) goes
    glm::vec3 pole{0};                         ///< the direction the elbow points to
    glm::vec3 fingers{0};                      ///< direction from the wrist to the middle knuckle
    glm::vec3 palm{0};                         ///< palm normal (out of the palm)
    float clavicleUp = 0, clavicleForward = 0; ///< degrees, lifts/protracts the shoulder
    HandShape hand;
};

/// Trunk, head and eyes. Angles in degrees as (pitch, yaw, roll): pitch > 0 bends forward,
/// yaw > 0 turns to the character's left (+X), roll > 0 tilts to its right.
struct BodyParams
{
    glm::vec3 hipsShift{0}; ///< metres; the feet stay planted (leg IK)
    glm::vec3 pelvis{0}, spine{0}, chest{0}, neck{0}, head{0};
    glm::vec2 eyes{0}; ///< (yaw, pitch) degrees, pitch > 0 looks up
};

struct PoseParams
{
    BodyParams body;
    std::array<ArmParams, 2> arms; ///< [0] left, [1] right
    ArmParams &arm(Side s) { return arms[s == Side::Left ? 0 : 1]; }
    const ArmParams &arm(Side s) const { return arms[s == Side::Left ? 0 : 1]; }
};

/// The skeleton plus what posing needs from its rest pose.
class Rig
{
public:
    explicit Rig(anim::Skeleton skeleton);

    const anim::Skeleton &skeleton() const { return m_skeleton; }
    int joint(const std::string &name) const; ///< throws when missing
    glm::vec3 rest(const std::string &name) const { return m_rest[size_t(joint(name))]; }

    /// The parameters that reproduce the rest pose exactly.
    PoseParams restParams() const;
    /// Local joint rotations and translations for the parameters.
    /// `twist`, when given, carries each forearm's twist (left, right; NaN at first) from one
    /// solve to the next along a motion: the twist then takes the branch nearest the last
    /// one instead of wrapping at 180 degrees, so a baked motion never flips the forearm.
    anim::Pose solve(const PoseParams &params, float *twist = nullptr) const;

private:
    anim::Skeleton m_skeleton;
    std::vector<glm::vec3> m_rest; ///< model-space rest positions
};

/// A key of a parameter timeline. The pose stops at a key (zero velocity, ease in and out)
/// unless `passThrough` is set; then it moves through with a Catmull-Rom tangent.
struct Key
{
    float time = 0;
    PoseParams pose;
    bool passThrough = false;
};

/// Cubic Hermite interpolation of pose parameters between keys. The hand and fingers lag
/// behind the arm by `handLag` seconds (follow-through).
class Timeline
{
public:
    std::vector<Key> keys;
    float handLag = 0.05f;

    PoseParams at(float t) const;
};

/// A phase of a clip being authored; phases follow each other without gaps.
struct PhaseSpec
{
    std::string name;
    float end = 0;
    bool performing = false, vital = false, vitalHold = false;
};

/// Samples `pose(t)` at `fps` keys per second (plus every phase boundary), solves the joint
/// rotations and removes keys that slerp reproduces within `toleranceDeg`. Joints that never
/// leave the rest pose get no track unless they are in `alwaysTracked`.
anim::Clip bakeClip(const Rig &rig, const std::string &name,
                    const std::function<PoseParams(float)> &pose,
                    const std::vector<PhaseSpec> &phases,
                    const std::vector<std::string> &alwaysTracked = {}, float fps = 30.0f,
                    float toleranceDeg = 0.3f);

/// Rotation of `degrees` about `axis` (need not be normalized).
glm::quat rotationDeg(float degrees, glm::vec3 axis);
/// The largest angle (degrees) between corresponding joint rotations of two poses.
float maxAngleDifference(const anim::Pose &a, const anim::Pose &b);

} // namespace mpml3d::generator
