#pragma once

#include "anim/skeleton.h"
#include "viewport/playerscene.h"

namespace mpml3d::curves {

/// `scene` with the agent `entity` in `pose` (its skinning and its overlay's joints), where
/// it stands; unchanged if the scene has no such agent or the pose does not fit its skeleton.
viewport::PlayerScene posedScene(viewport::PlayerScene scene, const QString &entity,
                                 const anim::Pose &pose);

} // namespace mpml3d::curves
