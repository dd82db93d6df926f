#include "character.h"

namespace mpml3d::anim {

std::shared_ptr<const Character> Character::build(Skeleton skeleton,
                                                  std::shared_ptr<const GestureCatalog> catalog,
                                                  std::string *error)
{
    auto fail = [error](std::string message) -> std::shared_ptr<const Character> {
        if (error) *error = std::move(message);
        return nullptr;
    };
    if (std::string e = skeleton.validate(); !e.empty()) return fail(e);
    // The clips are bound to this skeleton: a private copy of the catalog keeps the
    // caller's untouched.
    auto bound = std::make_shared<GestureCatalog>(*catalog);
    for (Clip &clip : bound->clips) {
        const std::vector<std::string> missing = clip.bind(skeleton);
        if (!missing.empty())
            return fail("animation '" + clip.name + "' animates joint '" + missing.front() +
                        "', which the skeleton does not have");
    }
    if (std::string e = bound->validate(); !e.empty()) return fail(e);
    auto c = std::make_shared<Character>();
    c->m_skeleton = std::move(skeleton);
    c->m_catalog = bound;
    for (int g = 0; g < int(bound->gestures.size()); ++g) {
        std::string e;
        auto verb = Verb::build(*bound, g, &e);
        if (!verb) return fail(e);
        c->m_verbs.push_back(std::move(verb));
    }
    if (bound->secondaryClip >= 0) c->m_secondary = &bound->clips[size_t(bound->secondaryClip)];
    c->m_rest = Pose::rest(c->m_skeleton);
    c->m_limits = JointLimits::natural(c->m_skeleton);
    c->m_inverseBind = inverseBindMatrices(c->m_skeleton);
    return c;
}

int Character::findGesture(std::string_view name) const
{
    for (size_t i = 0; i < m_verbs.size(); ++i)
        if (sameGestureName(m_verbs[i]->name(), name)) return int(i);
    return -1;
}

} // namespace mpml3d::anim
