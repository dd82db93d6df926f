#include "skeleton.h"

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <unordered_set>

namespace mpml3d::anim {

int Skeleton::find(std::string_view name) const
{
    for (size_t i = 0; i < m_joints.size(); ++i)
        if (m_joints[i].name == name) return int(i);
    return -1;
}

std::string Skeleton::validate() const
{
    if (m_joints.empty()) return "the skeleton has no joints";
    std::unordered_set<std::string> names;
    for (size_t i = 0; i < m_joints.size(); ++i) {
        const Joint &j = m_joints[i];
        if (j.name.empty()) return "joint " + std::to_string(i) + " has no name";
        if (!names.insert(j.name).second) return "joint name '" + j.name + "' is used twice";
        if (j.parent >= int(i) || j.parent < -1)
            return "joint '" + j.name + "' must come after its parent";
        const float n =
            glm::length(glm::vec4(j.rotation.x, j.rotation.y, j.rotation.z, j.rotation.w));
        if (!std::isfinite(n) || std::abs(n - 1.0f) > 1e-3f)
            return "joint '" + j.name + "' has a rest rotation that is not a unit quaternion";
        if (!std::isfinite(j.offset.x) || !std::isfinite(j.offset.y) || !std::isfinite(j.offset.z))
            return "joint '" + j.name + "' has a non-finite offset";
        if (!std::isfinite(j.length) || j.length < 0)
            return "joint '" + j.name + "' has a negative or non-finite length";
    }
    return {};
}

void Skeleton::computeLengths()
{
    std::vector<float> longest(m_joints.size(), -1.0f);
    for (const Joint &j : m_joints)
        if (j.parent >= 0)
            longest[size_t(j.parent)] = std::max(longest[size_t(j.parent)], glm::length(j.offset));
    for (size_t i = 0; i < m_joints.size(); ++i)
        m_joints[i].length = longest[i] >= 0 ? longest[i] : 0.5f * glm::length(m_joints[i].offset);
}

Pose Pose::rest(const Skeleton &skeleton)
{
    Pose p;
    p.rotations.reserve(size_t(skeleton.size()));
    p.translations.reserve(size_t(skeleton.size()));
    for (const Joint &j : skeleton.joints()) {
        p.rotations.push_back(j.rotation);
        p.translations.push_back(j.offset);
    }
    return p;
}

PoseVelocity PoseVelocity::zero(int joints)
{
    PoseVelocity v;
    v.angular.assign(size_t(joints), glm::vec3(0.0f));
    v.linear.assign(size_t(joints), glm::vec3(0.0f));
    return v;
}

namespace {

inline glm::mat4 rigid(const glm::quat &q, const glm::vec3 &t)
{
    const float xx = q.x * q.x, yy = q.y * q.y, zz = q.z * q.z;
    const float xy = q.x * q.y, xz = q.x * q.z, yz = q.y * q.z;
    const float wx = q.w * q.x, wy = q.w * q.y, wz = q.w * q.z;
    return glm::mat4(1 - 2 * (yy + zz), 2 * (xy + wz), 2 * (xz - wy), 0, //
                     2 * (xy - wz), 1 - 2 * (xx + zz), 2 * (yz + wx), 0, //
                     2 * (xz + wy), 2 * (yz - wx), 1 - 2 * (xx + yy), 0, //
                     t.x, t.y, t.z, 1);
}

} // namespace

void localToModel(const Skeleton &skeleton, const Pose &pose, std::vector<glm::mat4> &out)
{
    const int n = skeleton.size();
    out.resize(size_t(n));
    const std::vector<Joint> &joints = skeleton.joints();
    for (int i = 0; i < n; ++i) {
        const glm::mat4 local = rigid(pose.rotations[size_t(i)], pose.translations[size_t(i)]);
        const int parent = joints[size_t(i)].parent;
        out[size_t(i)] = parent < 0 ? local : out[size_t(parent)] * local;
    }
}

void skinningMatrices(const std::vector<glm::mat4> &model,
                      const std::vector<glm::mat4> &inverseBind, std::vector<glm::mat4> &out)
{
    out.resize(model.size());
    for (size_t i = 0; i < model.size(); ++i)
        out[i] = model[i] * inverseBind[i];
}

std::vector<glm::mat4> inverseBindMatrices(const Skeleton &skeleton)
{
    std::vector<glm::mat4> m;
    localToModel(skeleton, Pose::rest(skeleton), m);
    for (glm::mat4 &x : m)
        x = glm::inverse(x);
    return m;
}

} // namespace mpml3d::anim
