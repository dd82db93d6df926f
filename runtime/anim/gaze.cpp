#include "gaze.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

GazeController::GazeController(const Skeleton &skeleton)
    : m_spine(skeleton.find("spine")), m_chest(skeleton.find("chest")),
      m_neck(skeleton.find("neck")), m_headJoint(skeleton.find("head")),
      m_eyeL(skeleton.find("eye_L")), m_eyeR(skeleton.find("eye_R"))
{
    if (m_chest < 0 && m_neck >= 0) {
        m_chest = skeleton[m_neck].parent;
        m_spine = -1; // the torso is not known by name: it does not take part
    } else if (m_chest >= 0) {
        if (m_spine >= 0 && skeleton[m_chest].parent != m_spine) m_spine = -1;
        const int lowest = m_spine >= 0 ? m_spine : m_chest;
        m_pelvis = skeleton[lowest].parent;
    }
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

/// The part of |x| beyond `from`, smoothly: 0 up to from - w, a quadratic over
/// [from - w, from + w], then |x| - from; with the sign of x. Continuously differentiable.
float softExcess(float x, float from, float w)
{
    const float a = std::abs(x);
    float e = 0;
    if (a >= from + w)
        e = a - from;
    else if (a > from - w)
        e = (a - from + w) * (a - from + w) / (4 * w);
    return x < 0 ? -e : e;
}

/// x limited to [-limit, limit] smoothly: the identity up to 80 % of the limit, then an
/// exponential approach. Continuously differentiable, never reaches the limit.
float softLimit(float x, float limit)
{
    const float knee = 0.8f * limit, a = std::abs(x);
    if (a <= knee) return x;
    const float room = limit - knee;
    const float y = knee + room * (1 - std::exp(-(a - knee) / room));
    return x < 0 ? -y : y;
}

/// A critically damped spring toward `to` (Game Programming Gems 4, 1.10): position and
/// velocity stay continuous when the target jumps, so body and head start and stop
/// softly. `smoothTime` is about the time to get most of the way.
void smoothToward(glm::vec2 &x, glm::vec2 &v, glm::vec2 to, float smoothTime, float dt)
{
    const float omega = 2 / smoothTime, k = omega * dt;
    const float decay = 1 / (1 + k + 0.48f * k * k + 0.235f * k * k * k);
    const glm::vec2 change = x - to, temp = (v + omega * change) * dt;
    v = (v - omega * temp) * decay;
    x = to + (change + temp) * decay;
}

} // namespace

void GazeController::update(float dt, const Skeleton &skeleton, const glm::mat4 &model, Pose &pose,
                            const JointLimits *limits)
{
    if (m_headJoint < 0 || m_chest < 0) return;
    localToModel(skeleton, pose, m_world);
    const bool body = m_pelvis >= 0; // the torso takes part
    // The look is measured in the frame the body turns in: the pelvis where the body takes
    // part, the chest otherwise.
    const glm::quat baseRot = rotationOf(model * m_world[size_t(body ? m_pelvis : m_chest)]);
    glm::vec2 want(0.0f); // yaw, pitch of the whole look
    if (m_target) {
        const glm::vec3 eyes =
            glm::vec3(model * m_world[size_t(m_headJoint)] * glm::vec4(0, 0.08f, 0.08f, 1));
        glm::vec3 d = glm::inverse(baseRot) * (*m_target - eyes);
        if (glm::length(d) > 1e-4f) {
            d = glm::normalize(d);
            want = {std::atan2(d.x, d.z), std::asin(std::clamp(d.y, -1.0f, 1.0f))};
        }
    }
    // The body's share: half of what exceeds the comfortable head turn, softly limited.
    glm::vec2 wantBody(0.0f);
    if (body)
        for (int k = 0; k < 2; ++k)
            wantBody[k] = softLimit(0.5f * softExcess(want[k], kComfort[k], 0.15f), kBodyLimit[k]);
    const float t = std::max(dt, 0.0f);
    smoothToward(m_body, m_bodyVelocity, wantBody, 0.6f, t);
    m_body = glm::clamp(m_body, -kBodyLimit, kBodyLimit);
    // The head takes what the body has not turned yet, within its limits.
    const glm::vec2 wantHead = glm::clamp(want - m_body, -kHeadLimit, kHeadLimit);
    smoothToward(m_head, m_headVelocity, wantHead, 0.3f, t);
    m_head = glm::clamp(m_head, -kHeadLimit, kHeadLimit);
    // The eyes lead: they take what head and body have not turned yet, within their limit,
    // at once (a first-order lag of 0.06 s: a saccade).
    const glm::vec2 wantEyes =
        glm::clamp(want - m_body - m_head, glm::vec2(-kEyeLimit), glm::vec2(kEyeLimit));
    m_eyes += (wantEyes - m_eyes) * (1 - std::exp(-t / 0.06f));

    auto turn = [](const glm::quat &frame, glm::vec2 yawPitch) {
        // Yaw about the frame's up, then pitch about its right; positive pitch looks up,
        // which for a +z forward is a rotation about -x.
        return glm::angleAxis(yawPitch.x, frame * glm::vec3(0, 1, 0)) *
               glm::angleAxis(-yawPitch.y, frame * glm::vec3(1, 0, 0));
    };
    if (body) {
        // The spine takes 40 % of the body's turn, the chest the rest.
        if (m_spine >= 0) {
            turnJoint(skeleton, pose, m_world, model, m_spine, turn(baseRot, m_body * 0.4f));
            localToModel(skeleton, pose, m_world);
        }
        turnJoint(skeleton, pose, m_world, model, m_chest,
                  turn(baseRot, m_spine >= 0 ? m_body * 0.6f : m_body));
        localToModel(skeleton, pose, m_world);
    }
    const glm::quat chestRot = rotationOf(model * m_world[size_t(m_chest)]);
    // The neck takes 40 % of the head's turn, the head the rest.
    if (m_neck >= 0) {
        turnJoint(skeleton, pose, m_world, model, m_neck, turn(chestRot, m_head * 0.4f));
        localToModel(skeleton, pose, m_world);
    }
    turnJoint(skeleton, pose, m_world, model, m_headJoint,
              turn(chestRot, m_neck >= 0 ? m_head * 0.6f : m_head));
    localToModel(skeleton, pose, m_world);
    turnJoint(skeleton, pose, m_world, model, m_eyeL, turn(chestRot, m_eyes));
    turnJoint(skeleton, pose, m_world, model, m_eyeR, turn(chestRot, m_eyes));
    if (limits && int(limits->joints().size()) == skeleton.size())
        for (int j : {m_spine, m_chest, m_neck, m_headJoint, m_eyeL, m_eyeR})
            if (j >= 0)
                pose.rotations[size_t(j)] = limits->limit(skeleton, j, pose.rotations[size_t(j)]);
}

} // namespace mpml3d::anim
