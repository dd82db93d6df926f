#pragma once

// The mannequin's gesture catalog: every gesture's samples authored as parameter keyframes
// (posing.h) and baked into clips, plus the secondary motion.

#include "posing.h"

#include "anim/catalog.h"

#include <string>
#include <vector>

namespace mpml3d::generator {

/// One animation file of the catalog.
struct AnimationFile
{
    std::string path; ///< relative to the catalog, "animations/<name>.anim.xml"
    anim::Clip clip;
};

struct GestureSet
{
    anim::GestureCatalog catalog; ///< gestures and samples; clips are in `files`
    std::vector<AnimationFile> files;
};

/// All gestures and the sway. `modelFile` is the model file name the catalog names.
GestureSet makeGestures(const Rig &rig, const std::string &modelFile);

} // namespace mpml3d::generator
