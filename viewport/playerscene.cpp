#include "playerscene.h"

#include "player/player.h"

#include <glm/gtc/matrix_transform.hpp>

#include <QStringList>

namespace mpml3d::viewport {

PlayerScene PlayerScene::of(const player::Player &player)
{
    PlayerScene scene;
    bool first = true;
    for (const QString &entity : player.bodies()) {
        const anim::Pose *pose = player.bodyPose(entity);
        auto loaded = player.character(entity);
        if (!pose || !loaded) continue;
        CharacterDraw d;
        d.character = loaded;
        d.model = glm::translate(glm::mat4(1.0f), player.entityPosition(entity));
        std::vector<glm::mat4> joints;
        anim::localToModel(loaded->character->skeleton(), *pose, joints);
        anim::skinningMatrices(joints, loaded->character->inverseBind(), d.skinning);
        for (const glm::mat4 &j : joints) {
            const glm::vec3 p = glm::vec3(d.model * j[3]);
            scene.min = first ? p : glm::min(scene.min, p);
            scene.max = first ? p : glm::max(scene.max, p);
            first = false;
        }
        d.morphs = player.bodyMorphs(entity);
        scene.characters.push_back(std::move(d));
    }
    scene.min -= glm::vec3(0.15f, 0.05f, 0.15f);
    scene.max += glm::vec3(0.15f, 0.15f, 0.15f);
    return scene;
}

} // namespace mpml3d::viewport
