#pragma once

#include <glm/gtc/quaternion.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <string_view>
#include <vector>

namespace mpml3d::anim {

/// One joint of a hierarchy. Its local transform is translate(offset) * rotate(rotation)
/// relative to its parent; the rest pose is the one stored here.
struct Joint
{
    std::string name;
    int parent = -1;                ///< index of the parent, -1 for a root; always < own index
    glm::vec3 offset{0.0f};         ///< rest translation relative to the parent (metres)
    glm::quat rotation{1, 0, 0, 0}; ///< rest rotation relative to the parent
    float length = 0.0f;            ///< bone length (metres), l_i of thesis eq. 5.5
};

/// A joint hierarchy in which every parent comes before its children.
class Skeleton
{
public:
    Skeleton() = default;
    explicit Skeleton(std::vector<Joint> joints) : m_joints(std::move(joints)) {}

    const std::vector<Joint> &joints() const { return m_joints; }
    std::vector<Joint> &joints() { return m_joints; }
    int size() const { return int(m_joints.size()); }
    const Joint &operator[](int i) const { return m_joints[size_t(i)]; }

    /// Index of the joint called `name`, -1 if there is none.
    int find(std::string_view name) const;

    /// Empty when the hierarchy is usable, otherwise what is wrong with it: empty or
    /// duplicate names, a parent that does not come before its child, a rotation that is
    /// not a unit quaternion, a negative or non-finite length.
    std::string validate() const;

    /// Sets each joint's length to the distance to its farthest child; a leaf joint gets
    /// half the length of its own offset. Used where a format stores no lengths.
    void computeLengths();

private:
    std::vector<Joint> m_joints;
};

/// Local joint transforms: rotation and translation per joint.
struct Pose
{
    std::vector<glm::quat> rotations;
    std::vector<glm::vec3> translations;

    static Pose rest(const Skeleton &skeleton);
    int size() const { return int(rotations.size()); }
};

/// First derivative of a pose: angular velocity in the joint's local (body) frame, so that
/// q(t + h) ~ q(t) * exp(h * omega / 2), in rad/s; translation velocity in m/s.
struct PoseVelocity
{
    std::vector<glm::vec3> angular;
    std::vector<glm::vec3> linear;

    static PoseVelocity zero(int joints);
};

/// A skeleton configuration with velocity information, "C^0" and "C^1" of thesis 5.2.3.1:
/// what a transition starts from or arrives at.
struct Configuration
{
    Pose pose;
    PoseVelocity velocity;
};

/// Model-space transform of every joint (forward kinematics). `out` is resized.
void localToModel(const Skeleton &skeleton, const Pose &pose, std::vector<glm::mat4> &out);

/// Skinning matrices: model transform times the inverse bind (rest-pose) transform.
void skinningMatrices(const std::vector<glm::mat4> &model,
                      const std::vector<glm::mat4> &inverseBind, std::vector<glm::mat4> &out);

/// Inverse model-space rest transforms, for skinningMatrices().
std::vector<glm::mat4> inverseBindMatrices(const Skeleton &skeleton);

} // namespace mpml3d::anim
