#include "playerscene.h"

#include "player/player.h"

#include <QStringList>

#include <glm/gtc/matrix_transform.hpp>

namespace mpml3d::viewport {

namespace {

constexpr float kObjectSize = 0.3f;
// Around the joints: the body's width, and room above the head for a label.
const glm::vec3 kHeadMargin(0.15f, 0.05f, 0.15f), kHeadTop(0.15f, 0.3f, 0.15f);

} // namespace

PlayerScene PlayerScene::of(const player::Player &player)
{
    PlayerScene scene;
    if (player.camera().fromScript) {
        Camera c;
        c.eye = player.camera().position;
        c.target = player.camera().target;
        c.fovY = player.camera().fovY;
        scene.scriptCamera = c;
    }
    bool first = true;
    std::vector<glm::mat4> joints;
    for (const QString &entity : player.bodies()) {
        const anim::Pose *pose = player.bodyPose(entity);
        auto loaded = player.character(entity);
        if (!pose || !loaded) continue;
        const anim::Skeleton &skeleton = loaded->character->skeleton();
        CharacterDraw d;
        d.character = loaded;
        d.model = player.entityTransform(entity);
        anim::localToModel(skeleton, *pose, joints);
        anim::skinningMatrices(joints, loaded->character->inverseBind(), d.skinning);
        AgentOverlay o;
        o.name = entity;
        o.skeleton = &skeleton;
        o.joints.reserve(joints.size());
        for (const glm::mat4 &j : joints) {
            const glm::vec3 p = glm::vec3(d.model * j[3]);
            o.joints.push_back(p);
            o.min = o.joints.size() == 1 ? p : glm::min(o.min, p);
            o.max = o.joints.size() == 1 ? p : glm::max(o.max, p);
        }
        if (o.joints.empty()) continue;
        const float crown = o.max.y; // the highest joint: the top of the head at rest
        o.min -= kHeadMargin;
        o.max += kHeadTop;
        scene.min = first ? o.min : glm::min(scene.min, o.min);
        scene.max = first ? o.max : glm::max(scene.max, o.max);
        first = false;
        const int head = skeleton.find("head");
        const glm::vec3 headAt = head >= 0 ? o.joints[size_t(head)] : o.max;
        o.top = glm::vec3(headAt.x, crown + 0.06f, headAt.z);
        const int eyeL = skeleton.find("eye_L"), eyeR = skeleton.find("eye_R");
        o.eyes = eyeL >= 0 && eyeR >= 0 ? (o.joints[size_t(eyeL)] + o.joints[size_t(eyeR)]) * 0.5f
                                        : headAt;
        o.status = player.agentStatus(entity);
        d.centre = (o.min + o.max) * 0.5f;
        d.radius = glm::length(o.max - o.min) * 0.5f + 0.1f;
        d.morphs = player.bodyMorphs(entity);
        scene.characters.push_back(std::move(d));
        scene.agents.push_back(std::move(o));
    }
    // Objects: a box of 0.3 m (times their scale) centred where they are.
    for (const QString &object : player.objects()) {
        const glm::mat4 m = player.entityTransform(object);
        PropDraw prop;
        prop.model = glm::scale(m, glm::vec3(kObjectSize));
        const glm::vec3 centre(m[3]);
        const float half = 0.5f * kObjectSize * glm::length(glm::vec3(m[0]));
        scene.min = first ? centre - half : glm::min(scene.min, centre - half);
        scene.max = first ? centre + half : glm::max(scene.max, centre + half);
        first = false;
        scene.props.push_back(prop);
        scene.objects.push_back({object, centre + glm::vec3(0, half + 0.04f, 0)});
    }
    if (first) { // nobody: a person-sized space at the origin
        scene.min = glm::vec3(-0.5f, 0, -0.5f);
        scene.max = glm::vec3(0.5f, 1.8f, 0.5f);
    }
    return scene;
}

Camera PlayerScene::initialCamera(float aspect) const
{
    return scriptCamera ? *scriptCamera : Camera::framing(min, max, aspect);
}

std::pair<glm::vec3, glm::vec3> PlayerScene::boundsOf(const QString &agent) const
{
    for (const AgentOverlay &a : agents)
        if (a.name == agent) return {a.min, a.max};
    return {min, max};
}

} // namespace mpml3d::viewport
