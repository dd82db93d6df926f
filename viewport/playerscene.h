#pragma once

#include "viewport/overlays.h"
#include "viewport/scenerenderer.h"

namespace mpml3d::player {
class Player;
}

namespace mpml3d::viewport {

/// What the viewport draws of a player now: every human with a body, placed as its
/// `position`, `rotation` and `scale` properties say, in the pose its body has (gestures
/// and gaze), and what the overlays show of each.
struct PlayerScene
{
    std::vector<CharacterDraw> characters;
    std::vector<AgentOverlay> agents;   ///< one per character, in the same order
    std::vector<PropDraw> props;        ///< the object entities
    std::vector<ObjectOverlay> objects; ///< one per prop
    glm::vec3 min{0.0f}, max{0.0f};     ///< bounds of every joint, widened by a head's size
    std::optional<Camera> scriptCamera; ///< the script's Camera, if it has one

    static PlayerScene of(const player::Player &player);
    /// One character at the origin in `pose` (one entry per joint of its skeleton), named
    /// `name` in the overlays: what the adverb-space pane's preview shows of a gesture.
    static PlayerScene ofPose(std::shared_ptr<const formats::LoadedCharacter> character,
                              const anim::Pose &pose, const QString &name);

    /// The view a player starts with: the script's camera, or one framing the scene.
    Camera initialCamera(float aspect) const;
    /// The bounds of one agent (the whole scene if it is not in it).
    std::pair<glm::vec3, glm::vec3> boundsOf(const QString &agent) const;

private:
    /// Adds a character drawn in `pose` and its overlay (the bounds widened by it); false
    /// (nothing added) for a skeleton without joints.
    static bool addCharacter(PlayerScene &scene,
                             std::shared_ptr<const formats::LoadedCharacter> loaded,
                             const anim::Pose &pose, const glm::mat4 &model, const QString &name,
                             bool &first);
};

} // namespace mpml3d::viewport
