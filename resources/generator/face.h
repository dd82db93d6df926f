#pragma once

// The head: a skinned face with morph targets for speech and expressions, eyes skinned to
// the eye joints, hair, brows, the inside of the mouth and the teeth.

#include "posing.h"

#include "anim/model.h"

#include <string>
#include <vector>

namespace mpml3d::generator {

/// The morph target names, in the order they are written.
const std::vector<std::string> &faceMorphNames();

/// Head (skin, with every morph target), eyes, irises, pupils, hair, brows, mouth and
/// teeth (the last three carry the morph targets that move them too).
std::vector<anim::Mesh> makeHeadMeshes(const Rig &rig);

} // namespace mpml3d::generator
