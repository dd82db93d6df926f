#include "rig.h"

#include <stdexcept>
#include <vector>

namespace mpml3d::generator {

namespace {

struct JointSpec
{
    std::string name;
    std::string parent;
    glm::vec3 position; ///< model space, rest pose
    float length = 0;   ///< bone length; 0: distance to the farthest child
};

/// Finger joint positions: a chain starting at `base` that bends a little toward the palm at
/// every joint (the relaxed curl of the rest pose).
void addFinger(std::vector<JointSpec> &specs, Side side, const std::string &finger, glm::vec3 base,
               glm::vec3 direction, const float (&lengths)[3], float curlPerJoint)
{
    const float s = sideSign(side);
    const glm::vec3 palmNormal(-s, 0, 0); // the palms face the thighs
    glm::vec3 p = base;
    glm::vec3 d = glm::normalize(direction);
    for (int k = 0; k < 3; ++k) {
        const std::string name = finger + std::to_string(k + 1) + sideSuffix(side);
        const std::string parent =
            k == 0 ? sided("hand", side) : finger + std::to_string(k) + sideSuffix(side);
        specs.push_back({name, parent, p, lengths[k]});
        p += d * lengths[k];
        d = glm::normalize(d * std::cos(curlPerJoint) + palmNormal * std::sin(curlPerJoint));
    }
}

std::vector<JointSpec> jointSpecs()
{
    std::vector<JointSpec> j;
    // Trunk: the pelvis at 0.96 m, a slight S-curve of the spine.
    j.push_back({"hips", "", {0, 0.960f, 0.000f}, 0.10f});
    j.push_back({"spine", "hips", {0, 1.060f, -0.012f}, 0});
    j.push_back({"chest", "spine", {0, 1.240f, -0.005f}, 0});
    j.push_back({"neck", "chest", {0, 1.450f, -0.020f}, 0});
    j.push_back({"head", "neck", {0, 1.545f, -0.005f}, 0.16f});
    j.push_back({"eye_L", "head", {0.031f, 1.594f, 0.080f}, 0.012f});
    j.push_back({"eye_R", "head", {-0.031f, 1.594f, 0.080f}, 0.012f});

    for (Side side : {Side::Left, Side::Right}) {
        const float s = sideSign(side);
        // Arm: clavicle from the sternum to the shoulder joint, elbow slightly bent and
        // pointing back, palm facing the thigh.
        j.push_back({sided("shoulder", side), "chest", {s * 0.022f, 1.392f, 0.030f}, 0});
        j.push_back(
            {sided("upperArm", side), sided("shoulder", side), {s * 0.182f, 1.385f, -0.013f}, 0});
        j.push_back(
            {sided("forearm", side), sided("upperArm", side), {s * 0.203f, 1.080f, -0.038f}, 0});
        const glm::vec3 wrist(s * 0.213f, 0.832f, -0.003f);
        j.push_back({sided("hand", side), sided("forearm", side), wrist, 0.095f});
        // Fingers: knuckles in a row from front (index) to back (pinky); the thumb in front.
        const float y = wrist.y - 0.094f, x = wrist.x + s * 0.003f;
        addFinger(j, side, "thumb", wrist + glm::vec3(-s * 0.008f, -0.018f, 0.026f),
                  {-s * 0.25f, -0.85f, 0.45f}, {0.040f, 0.032f, 0.027f}, 0.16f);
        addFinger(j, side, "index", {x, y + 0.004f, 0.027f}, {-s * 0.05f, -1.0f, 0.10f},
                  {0.042f, 0.025f, 0.021f}, 0.20f);
        addFinger(j, side, "middle", {x, y, 0.006f}, {-s * 0.05f, -1.0f, 0.0f},
                  {0.046f, 0.028f, 0.023f}, 0.22f);
        addFinger(j, side, "ring", {x - s * 0.001f, y + 0.003f, -0.013f},
                  {-s * 0.05f, -1.0f, -0.08f}, {0.043f, 0.026f, 0.021f}, 0.24f);
        addFinger(j, side, "pinky", {x - s * 0.003f, y + 0.010f, -0.030f},
                  {-s * 0.05f, -1.0f, -0.18f}, {0.034f, 0.020f, 0.018f}, 0.26f);
        // Leg: hip joint, knee slightly forward, ankle, ball of the foot.
        j.push_back({sided("thigh", side), "hips", {s * 0.090f, 0.900f, 0.000f}, 0});
        j.push_back({sided("shin", side), sided("thigh", side), {s * 0.095f, 0.490f, 0.012f}, 0});
        j.push_back({sided("foot", side), sided("shin", side), {s * 0.100f, 0.085f, -0.020f}, 0});
        j.push_back(
            {sided("toe", side), sided("foot", side), {s * 0.108f, 0.022f, 0.120f}, 0.065f});
    }
    return j;
}

} // namespace

anim::Skeleton makeSkeleton()
{
    const std::vector<JointSpec> specs = jointSpecs();
    std::vector<anim::Joint> joints;
    joints.reserve(specs.size());
    auto indexOf = [&](const std::string &name) {
        for (size_t i = 0; i < specs.size(); ++i)
            if (specs[i].name == name) return int(i);
        throw std::logic_error("unknown joint " + name);
    };
    for (const JointSpec &spec : specs) {
        anim::Joint joint;
        joint.name = spec.name;
        joint.parent = spec.parent.empty() ? -1 : indexOf(spec.parent);
        joint.offset =
            joint.parent < 0 ? spec.position : spec.position - specs[size_t(joint.parent)].position;
        joint.length = spec.length;
        joints.push_back(joint);
    }
    for (size_t i = 0; i < specs.size(); ++i) {
        if (specs[i].length > 0) continue;
        float longest = 0;
        for (size_t c = 0; c < specs.size(); ++c)
            if (joints[c].parent == int(i))
                longest = std::max(longest, glm::length(joints[c].offset));
        joints[i].length = longest;
    }
    return anim::Skeleton(std::move(joints));
}

glm::vec3 restPosition(const anim::Skeleton &skeleton, const std::string &name)
{
    int i = skeleton.find(name);
    if (i < 0) throw std::logic_error("unknown joint " + name);
    glm::vec3 p(0.0f);
    for (; i >= 0; i = skeleton[i].parent)
        p += skeleton[i].offset;
    return p;
}

} // namespace mpml3d::generator
