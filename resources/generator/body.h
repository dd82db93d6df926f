#pragma once

// The mannequin's body meshes (everything below the head): shirt, trousers, shoes and the
// visible skin of neck and hands, lofted along the rest skeleton and skinned with weights
// that blend smoothly across every joint.

#include "posing.h"

#include "anim/model.h"

#include <vector>

namespace mpml3d::generator {

/// Colours of the materials, shared with the head.
namespace palette {
inline const glm::vec4 skin{0.91f, 0.74f, 0.62f, 1};
inline const glm::vec4 shirt{0.28f, 0.43f, 0.66f, 1};
inline const glm::vec4 trousers{0.21f, 0.22f, 0.26f, 1};
inline const glm::vec4 shoes{0.30f, 0.19f, 0.12f, 1};
inline const glm::vec4 hair{0.24f, 0.15f, 0.09f, 1};
inline const glm::vec4 eyes{0.96f, 0.95f, 0.93f, 1};
inline const glm::vec4 iris{0.33f, 0.22f, 0.12f, 1};
inline const glm::vec4 pupil{0.04f, 0.03f, 0.03f, 1};
inline const glm::vec4 mouth{0.42f, 0.13f, 0.13f, 1};
inline const glm::vec4 teeth{0.95f, 0.93f, 0.87f, 1};
} // namespace palette

/// Shirt (torso and sleeves), trousers, shoes and skin (neck, hands).
std::vector<anim::Mesh> makeBodyMeshes(const Rig &rig);

/// A profile through control points (x, value), interpolated by Catmull-Rom and held
/// constant outside the first and last point.
class Profile
{
public:
    Profile(std::initializer_list<std::pair<float, float>> points);
    float operator()(float x) const;

private:
    std::vector<std::pair<float, float>> m_points;
};

} // namespace mpml3d::generator
