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

bool PlayerScene::addCharacter(PlayerScene &scene,
                               std::shared_ptr<const formats::LoadedCharacter> loaded,
                               const anim::Pose &pose, const glm::mat4 &model, const QString &name,
                               bool &first)
{
    const anim::Skeleton &skeleton = loaded->character->skeleton();
    std::vector<glm::mat4> joints;
    CharacterDraw d;
    d.model = model;
    anim::localToModel(skeleton, pose, joints);
    anim::skinningMatrices(joints, loaded->character->inverseBind(), d.skinning);
    d.character = std::move(loaded);
    AgentOverlay o;
    o.name = name;
    o.skeleton = &skeleton;
    o.joints.reserve(joints.size());
    for (const glm::mat4 &j : joints) {
        const glm::vec3 p = glm::vec3(d.model * j[3]);
        o.joints.push_back(p);
        o.min = o.joints.size() == 1 ? p : glm::min(o.min, p);
        o.max = o.joints.size() == 1 ? p : glm::max(o.max, p);
    }
    if (o.joints.empty()) return false;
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
    o.eyes =
        eyeL >= 0 && eyeR >= 0 ? (o.joints[size_t(eyeL)] + o.joints[size_t(eyeR)]) * 0.5f : headAt;
    d.centre = (o.min + o.max) * 0.5f;
    d.radius = glm::length(o.max - o.min) * 0.5f + 0.1f;
    scene.characters.push_back(std::move(d));
    scene.agents.push_back(std::move(o));
    return true;
}

PlayerScene PlayerScene::ofPose(std::shared_ptr<const formats::LoadedCharacter> character,
                                const anim::Pose &pose, const QString &name)
{
    PlayerScene scene;
    bool first = true;
    if (!character ||
        !addCharacter(scene, std::move(character), pose, glm::mat4(1.0f), name, first)) {
        scene.min = glm::vec3(-0.5f, 0, -0.5f);
        scene.max = glm::vec3(0.5f, 1.8f, 0.5f);
    }
    return scene;
}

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
    for (const QString &entity : player.bodies()) {
        const anim::Pose *pose = player.bodyPose(entity);
        auto loaded = player.character(entity);
        if (!pose || !loaded ||
            !addCharacter(scene, loaded, *pose, player.entityTransform(entity), entity, first))
            continue;
        scene.agents.back().status = player.agentStatus(entity);
        scene.characters.back().morphs = player.bodyMorphs(entity);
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
