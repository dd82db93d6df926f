#pragma once

#include "limits.h"
#include "skeleton.h"

#include <optional>

namespace mpml3d::anim {

/// Gaze on top of whatever the body does (issue: the viewport's gaze): turns the body,
/// the neck and head and the eyes toward a point, smoothly and within natural limits,
/// like a look-at with body weights. The look is measured in the frame of the joint below
/// the spine (the pelvis), so that a gesture that bends the torso keeps its look. The
/// character faces +z, y up.
///
/// Distribution: a look up to a comfortable head turn (30 degrees to the side, 20 up or
/// down) is made by neck and head alone. Beyond it the torso takes part: spine and chest
/// turn by half of what exceeds the comfortable turn (the spine 40 %, the chest 60 % of
/// it), smoothly rising from nothing, up to 45 degrees to the side and 20 up or down; the
/// head turns the rest. The eyes lead: they turn at once by what head and body have not
/// turned yet.
///
/// Limits: the head (neck and head together) turns at most 70 degrees to either side and
/// 35 up or down relative to the chest; the eyes add up to 25 degrees. Body and head
/// follow a change of target as critically damped springs (smooth times 0.6 s and 0.3 s:
/// they start and stop softly, their velocity never jumps), the eyes as a first-order lag
/// of 0.06 s (a saccade). The head takes what the body has not turned yet, so it turns
/// first and unwinds as the body comes round. Clearing the target relaxes the same way:
/// the eyes first, the head, the body last.
class GazeController
{
public:
    GazeController() = default;
    /// Finds the joints by name (`spine`, `chest`, `neck`, `head`, `eye_L`, `eye_R`);
    /// joints that are missing are left out (no `chest`: the neck's parent is the chest
    /// and the torso does not take part; no `spine` as the chest's parent: the chest
    /// takes the torso's whole turn).
    explicit GazeController(const Skeleton &skeleton);

    /// The point (world space) to look at; nullopt looks straight ahead again.
    void setTarget(std::optional<glm::vec3> target) { m_target = target; }
    const std::optional<glm::vec3> &target() const { return m_target; }

    /// Advances the smoothing by dt and turns the joints of `pose` (local transforms of the
    /// skeleton, the entity placed by `model`) toward the target. With `limits`, the
    /// joints it turns are kept inside their natural limits (softly, see JointLimits), on
    /// top of what the pose already did with them.
    void update(float dt, const Skeleton &skeleton, const glm::mat4 &model, Pose &pose,
                const JointLimits *limits = nullptr);

    /// The current turns: yaw (left positive) and pitch (up positive), radians. The body
    /// (spine and chest together) relative to the pelvis, the head (neck and head) relative
    /// to the chest, the eyes relative to the head.
    glm::vec2 bodyTurn() const { return m_body; }
    glm::vec2 headTurn() const { return m_head; }
    glm::vec2 eyeTurn() const { return m_eyes; }

    /// The documented limits (radians): yaw and pitch.
    static constexpr glm::vec2 kBodyLimit{0.7854f, 0.3491f}; ///< 45, 20 degrees
    static constexpr glm::vec2 kHeadLimit{1.2217f, 0.6109f}; ///< 70, 35 degrees
    static constexpr float kEyeLimit = 0.4363f;              ///< 25 degrees
    static constexpr glm::vec2 kComfort{0.5236f, 0.3491f};   ///< 30, 20 degrees

private:
    int m_pelvis = -1, m_spine = -1, m_chest = -1, m_neck = -1, m_headJoint = -1, m_eyeL = -1,
        m_eyeR = -1;
    std::optional<glm::vec3> m_target;
    glm::vec2 m_body{0.0f}, m_head{0.0f}, m_eyes{0.0f};
    glm::vec2 m_bodyVelocity{0.0f}, m_headVelocity{0.0f};
    std::vector<glm::mat4> m_world;
};

} // namespace mpml3d::anim
