#include "gaze.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

GazeController::GazeController(const Skeleton &skeleton)
    : m_chest(skeleton.find("chest")), m_neck(skeleton.find("neck")),
      m_headJoint(skeleton.find("head")), m_eyeL(skeleton.find("eye_L")),
      m_eyeR(skeleton.find("eye_R"))
{
    if (m_chest < 0 && m_neck >= 0) m_chest = skeleton[m_neck].parent;
}

namespace {

glm::quat rotationOf(const glm::mat4 &m)
{
    return glm::normalize(glm::quat_cast(glm::mat3(m)));
}

/// Turns joint `j` by `turn` (a rotation in world space) about its own position: its local
/// rotation becomes parent^-1 * turn * world.
void turnJoint(const Skeleton &skeleton, Pose &pose, const std::vector<glm::mat4> &world,
               const glm::mat4 &model, int j, const glm::quat &turn)
{
    if (j < 0) return;
    const int parent = skeleton[j].parent;
    const glm::quat parentWorld =
        parent >= 0 ? rotationOf(model * world[size_t(parent)]) : rotationOf(model);
    const glm::quat jointWorld = parentWorld * pose.rotations[size_t(j)];
    pose.rotations[size_t(j)] = glm::normalize(glm::inverse(parentWorld) * (turn * jointWorld));
}

} // namespace

void GazeController::update(float dt, const Skeleton &skeleton, const glm::mat4 &model, Pose &pose)
{
    if (m_headJoint < 0 || m_chest < 0) return;
    localToModel(skeleton, pose, m_world);
    const glm::mat4 chest = model * m_world[size_t(m_chest)];
    const glm::quat chestRot = rotationOf(chest);
    // Desired yaw and pitch of the look in the chest's frame (forward +z, up +y).
    glm::vec2 wantHead(0.0f), wantEyes(0.0f);
    if (m_target) {
        const glm::vec3 eyes =
            glm::vec3(model * m_world[size_t(m_headJoint)] * glm::vec4(0, 0.08f, 0.08f, 1));
        glm::vec3 d = glm::inverse(chestRot) * (*m_target - eyes);
        if (glm::length(d) > 1e-4f) {
            d = glm::normalize(d);
            const float yaw = std::atan2(d.x, d.z), pitch = std::asin(std::clamp(d.y, -1.0f, 1.0f));
            constexpr float kHeadYaw = 1.2217f, kHeadPitch = 0.6109f,
                            kEyes = 0.4363f; // 70, 35, 25 degrees
            wantHead = {std::clamp(yaw, -kHeadYaw, kHeadYaw),
                        std::clamp(pitch, -kHeadPitch, kHeadPitch)};
            wantEyes =
                glm::clamp(glm::vec2(yaw, pitch) - wantHead, glm::vec2(-kEyes), glm::vec2(kEyes));
        }
    }
    const float headRate = 1 - std::exp(-std::max(dt, 0.0f) / 0.18f);
    const float eyeRate = 1 - std::exp(-std::max(dt, 0.0f) / 0.06f);
    m_head += (wantHead - m_head) * headRate;
    // The eyes lead: they take what the head has not turned yet, within their own limit.
    const glm::vec2 lead = glm::clamp(wantHead - m_head, glm::vec2(-0.4363f), glm::vec2(0.4363f));
    m_eyes +=
        (glm::clamp(wantEyes + lead, glm::vec2(-0.4363f), glm::vec2(0.4363f)) - m_eyes) * eyeRate;

    const glm::vec3 up = chestRot * glm::vec3(0, 1, 0), right = chestRot * glm::vec3(1, 0, 0);
    auto turn = [&](glm::vec2 yawPitch) {
        // Yaw about the chest's up, then pitch about its right; positive pitch looks up,
        // which for a +z forward is a rotation about -x.
        return glm::angleAxis(yawPitch.x, up) * glm::angleAxis(-yawPitch.y, right);
    };
    // The neck takes 40 % of the head's turn, the head the rest.
    if (m_neck >= 0) {
        turnJoint(skeleton, pose, m_world, model, m_neck, turn(m_head * 0.4f));
        localToModel(skeleton, pose, m_world);
    }
    turnJoint(skeleton, pose, m_world, model, m_headJoint,
              turn(m_neck >= 0 ? m_head * 0.6f : m_head));
    localToModel(skeleton, pose, m_world);
    turnJoint(skeleton, pose, m_world, model, m_eyeL, turn(m_eyes));
    turnJoint(skeleton, pose, m_world, model, m_eyeR, turn(m_eyes));
}

} // namespace mpml3d::anim
