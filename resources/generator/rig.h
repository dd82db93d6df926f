#pragma once

// The mannequin's joint hierarchy. Every rest rotation is the identity, so a joint's local
// frame in the rest pose is parallel to the model frame (Y up, +Z forward, the character's
// left is +X) and an animation key is directly the rotation relative to the rest pose.

#include "anim/skeleton.h"

#include <string>

namespace mpml3d::generator {

enum class Side { Left, Right };

/// +1 for the left side (+X), -1 for the right side.
inline float sideSign(Side s)
{
    return s == Side::Left ? 1.0f : -1.0f;
}
/// "_L" or "_R".
inline std::string sideSuffix(Side s)
{
    return s == Side::Left ? "_L" : "_R";
}
/// `base` + "_L" or "_R".
inline std::string sided(const std::string &base, Side s)
{
    return base + sideSuffix(s);
}

/// The five fingers in the order thumb, index, middle, ring, pinky.
inline const char *const kFingers[5] = {"thumb", "index", "middle", "ring", "pinky"};

/// The 53 joints of the mannequin, rest pose = bind pose = relaxed standing.
anim::Skeleton makeSkeleton();

/// Model-space rest position of joint `name` (the skeleton must contain it).
glm::vec3 restPosition(const anim::Skeleton &skeleton, const std::string &name);

} // namespace mpml3d::generator
