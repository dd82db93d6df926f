#pragma once

#include "limits.h"
#include "verb.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mpml3d::anim {

/// What the engine needs of a character, built once and shared by every channel that
/// animates it: the skeleton, the verbs of its gesture catalog and the secondary motion.
/// Immutable; holds the catalog it was built from.
class Character
{
public:
    /// Binds the catalog's clips to the skeleton and builds every gesture. `error` gets the
    /// first problem (an unknown joint, gestures that cannot be aligned).
    static std::shared_ptr<const Character>
    build(Skeleton skeleton, std::shared_ptr<const GestureCatalog> catalog, std::string *error);

    const Skeleton &skeleton() const { return m_skeleton; }
    const GestureCatalog &catalog() const { return *m_catalog; }
    const Pose &restPose() const { return m_rest; }
    /// The natural limits of the skeleton's joints (JointLimits::natural). The gaze keeps
    /// the joints it turns inside them; the gesture channel does not apply them yet (a
    /// pose map cannot be continuous across half a turn, where raw transitions of fast
    /// joints reach: the curves themselves must learn the limits).
    const JointLimits &limits() const { return m_limits; }
    const std::vector<glm::mat4> &inverseBind() const { return m_inverseBind; }
    int gestureCount() const { return int(m_verbs.size()); }
    /// Index of the gesture (verb) named `name` ignoring the case of ASCII letters (as
    /// GestureCatalog::find), -1 if none.
    int findGesture(std::string_view name) const;
    const std::shared_ptr<const Verb> &verb(int gesture) const { return m_verbs[size_t(gesture)]; }
    /// The secondary motion (thesis 5.3.3), nullptr when the catalog has none.
    const Clip *secondary() const { return m_secondary; }

private:
    Skeleton m_skeleton;
    std::shared_ptr<const GestureCatalog> m_catalog;
    std::vector<std::shared_ptr<const Verb>> m_verbs;
    const Clip *m_secondary = nullptr;
    Pose m_rest;
    JointLimits m_limits;
    std::vector<glm::mat4> m_inverseBind;
};

} // namespace mpml3d::anim
