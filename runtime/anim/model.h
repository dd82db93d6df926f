#pragma once

#include "skeleton.h"

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mpml3d::anim {

/// A sparse shape offset of a mesh (mouth shapes, expressions): vertex i moves by delta.
struct MorphTarget
{
    std::string name;
    std::vector<std::uint32_t> vertices;
    std::vector<glm::vec3> positionDeltas;
    std::vector<glm::vec3> normalDeltas; ///< empty, or one per vertex
};

/// A triangle mesh skinned to the model's skeleton with up to four joints per vertex.
struct Mesh
{
    std::string name;
    std::string material; ///< a name the viewport maps to a shading style
    glm::vec4 color{0.8f, 0.8f, 0.8f, 1.0f};
    std::vector<glm::vec3> positions;                 ///< model space, rest pose
    std::vector<glm::vec3> normals;                   ///< one per position
    std::vector<glm::vec2> uvs;                       ///< empty, or one per position
    std::vector<std::array<std::uint16_t, 4>> joints; ///< skin joints per vertex
    std::vector<glm::vec4> weights;                   ///< skin weights per vertex, summing to 1
    std::vector<std::uint32_t> indices;               ///< triangles, three per face
    std::vector<MorphTarget> morphs;

    /// Empty when usable, otherwise the first problem (sizes that do not match, an index
    /// or joint out of range, weights that do not sum to 1 within 1e-3).
    std::string validate(int jointCount) const;
};

/// A character: skeleton and skinned meshes (thesis 6.2.2 model file).
struct Model
{
    std::string name;
    Skeleton skeleton;
    std::vector<Mesh> meshes;
};

} // namespace mpml3d::anim
