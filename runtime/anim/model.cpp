#include "model.h"

#include <cmath>

namespace mpml3d::anim {

std::string Mesh::validate(int jointCount) const
{
    const size_t n = positions.size();
    const std::string where = "mesh '" + name + "'";
    if (normals.size() != n)
        return where + ": " + std::to_string(normals.size()) + " normals for " + std::to_string(n) +
               " positions";
    if (!uvs.empty() && uvs.size() != n)
        return where + ": " + std::to_string(uvs.size()) + " texture coordinates for " +
               std::to_string(n) + " positions";
    if (joints.size() != n || weights.size() != n)
        return where + ": every vertex needs skin joints and weights";
    if (indices.size() % 3 != 0)
        return where + ": the triangle list's length is not a multiple of 3";
    for (std::uint32_t i : indices)
        if (i >= n) return where + ": triangle index " + std::to_string(i) + " is out of range";
    for (size_t v = 0; v < n; ++v) {
        float sum = 0;
        for (int k = 0; k < 4; ++k) {
            if (weights[v][k] < 0 || !std::isfinite(weights[v][k]))
                return where + ": vertex " + std::to_string(v) + " has a negative weight";
            if (weights[v][k] > 0 && joints[v][size_t(k)] >= jointCount)
                return where + ": vertex " + std::to_string(v) + " is skinned to joint " +
                       std::to_string(joints[v][size_t(k)]) + ", which does not exist";
            sum += weights[v][k];
        }
        if (std::abs(sum - 1) > 1e-3f)
            return where + ": the skin weights of vertex " + std::to_string(v) + " sum to " +
                   std::to_string(sum) + ", not 1";
    }
    for (const MorphTarget &m : morphs) {
        if (m.vertices.size() != m.positionDeltas.size() ||
            (!m.normalDeltas.empty() && m.normalDeltas.size() != m.vertices.size()))
            return where + ": morph target '" + m.name + "' needs one delta per vertex it moves";
        for (std::uint32_t v : m.vertices)
            if (v >= n)
                return where + ": morph target '" + m.name + "' moves vertex " + std::to_string(v) +
                       ", which does not exist";
    }
    return {};
}

} // namespace mpml3d::anim
