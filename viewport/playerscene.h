#pragma once

#include "viewport/scenerenderer.h"

namespace mpml3d::player {
class Player;
}

namespace mpml3d::viewport {

/// What the viewport draws of a player now: every human with a body, at the position its
/// `position` property gives, in the pose its body has (gestures and gaze).
struct PlayerScene
{
    std::vector<CharacterDraw> characters;
    glm::vec3 min{0.0f}, max{0.0f}; ///< bounds of every joint, widened by a head's size

    static PlayerScene of(const player::Player &player);
};

} // namespace mpml3d::viewport
