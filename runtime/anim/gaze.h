#pragma once

#include "skeleton.h"

#include <optional>

namespace mpml3d::anim {

/// Gaze on top of whatever the body does (issue: the viewport's gaze): turns neck, head and
/// eyes toward a point, smoothly and within natural limits, measured in the chest's frame
/// so that a gesture that bends the torso keeps its look. The character faces +z, y up.
///
/// Limits: the head (neck and head together) turns at most 70 degrees to either side and
/// 35 up or down; the eyes add up to 25 degrees. The head follows a change of target with
/// a time constant of 0.18 s, the eyes with 0.06 s; clearing the target returns both.
class GazeController
{
public:
    GazeController() = default;
    /// Finds neck, head and eyes by name (`neck`, `head`, `eye_L`, `eye_R`); joints that
    /// are missing are left out.
    explicit GazeController(const Skeleton &skeleton);

    /// The point (world space) to look at; nullopt looks straight ahead again.
    void setTarget(std::optional<glm::vec3> target) { m_target = target; }
    const std::optional<glm::vec3> &target() const { return m_target; }

    /// Advances the smoothing by dt and turns the joints of `pose` (local transforms of the
    /// skeleton, the entity placed by `model`) toward the target.
    void update(float dt, const Skeleton &skeleton, const glm::mat4 &model, Pose &pose);

    /// The current turn of the head and of the eyes: yaw (left positive) and pitch (up
    /// positive), radians, in the chest's frame.
    glm::vec2 headTurn() const { return m_head; }
    glm::vec2 eyeTurn() const { return m_eyes; }

private:
    int m_chest = -1, m_neck = -1, m_headJoint = -1, m_eyeL = -1, m_eyeR = -1;
    std::optional<glm::vec3> m_target;
    glm::vec2 m_head{0.0f}, m_eyes{0.0f};
    std::vector<glm::mat4> m_world;
};

} // namespace mpml3d::anim
