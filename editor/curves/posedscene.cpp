#include "editor/curves/posedscene.h"

#include "anim/character.h"
#include "formats/characterloader.h"

namespace mpml3d::curves {

viewport::PlayerScene posedScene(viewport::PlayerScene scene, const QString &entity,
                                 const anim::Pose &pose)
{
    for (size_t i = 0; i < scene.agents.size() && i < scene.characters.size(); ++i) {
        viewport::AgentOverlay &o = scene.agents[i];
        viewport::CharacterDraw &d = scene.characters[i];
        if (o.name != entity || !d.character) continue;
        const anim::Character &c = *d.character->character;
        if (pose.size() != c.skeleton().size()) break;
        std::vector<glm::mat4> joints;
        anim::localToModel(c.skeleton(), pose, joints);
        anim::skinningMatrices(joints, c.inverseBind(), d.skinning);
        o.joints.clear();
        for (const glm::mat4 &j : joints)
            o.joints.push_back(glm::vec3(d.model * j[3]));
        break;
    }
    return scene;
}

} // namespace mpml3d::curves
