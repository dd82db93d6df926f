#pragma once

// Building blocks of the procedural body: a mesh under construction with skin weights,
// lofted tubes (rings of superellipse cross-sections along a path) and 1-D weight chains.

#include "anim/model.h"
#include "anim/skeleton.h"

#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace mpml3d::generator {

/// Skin influences of one vertex before they are reduced to the four largest.
class Influences
{
public:
    Influences() = default;
    Influences(int joint) { add(joint, 1); }
    void add(int joint, float weight);
    /// This * (1 - t) + other * t.
    Influences blend(const Influences &other, float t) const;
    /// The four largest, normalized to sum 1.
    void toVertex(std::array<std::uint16_t, 4> &joints, glm::vec4 &weights) const;

private:
    std::vector<std::pair<int, float>> m_items;
};

float smoothstep(float edge0, float edge1, float x);

/// Weights along a chain of joints by arc length s: joint k owns [s_k, s_k+1); across each
/// boundary the weight blends smoothly over +-width.
class WeightChain
{
public:
    /// `joints[0]` owns everything before `boundaries[0]`; joints[k+1] owns from boundaries[k].
    WeightChain(std::vector<int> joints, std::vector<float> boundaries, std::vector<float> widths);
    Influences at(float s) const;

private:
    std::vector<int> m_joints;
    std::vector<float> m_boundaries, m_widths;
};

/// A cross-section of a loft: a superellipse in the plane (axisX, axisY) around `center`,
/// with different extents on the +axisY and -axisY sides.
struct Ring
{
    glm::vec3 center{0};
    glm::vec3 axisX{1, 0, 0}, axisY{0, 0, 1};
    float rx = 0.05f;
    float ryPos = 0.05f, ryNeg = 0.05f;
    float exponent = 2; ///< 2: ellipse, larger: boxier
    float s = 0;        ///< arc length along the loft, for weights
};

class MeshBuilder
{
public:
    MeshBuilder(std::string name, std::string material, glm::vec4 color);

    std::uint32_t addVertex(glm::vec3 p, const Influences &influences);
    void addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c);
    std::uint32_t vertexCount() const { return std::uint32_t(m_mesh.positions.size()); }
    glm::vec3 position(std::uint32_t v) const { return m_mesh.positions[v]; }
    void setPosition(std::uint32_t v, glm::vec3 p) { m_mesh.positions[v] = p; }

    /// A tube through `rings` with `segments` vertices per ring. Caps close the ends with
    /// `capRings` shrinking rings that bulge out by `capLength`. The vertex weights come
    /// from `weight(position, ring)`. Triangles face outward.
    void loft(const std::vector<Ring> &rings, int segments, float startCap, float endCap,
              const std::function<Influences(glm::vec3, const Ring &)> &weight, int capRings = 3);

    /// A UV sphere-like grid: vertices from position(row, column), rows from the bottom pole
    /// (row 0, one vertex) to the top pole (row rows - 1, one vertex), `columns` vertices per
    /// row in between. Quads for which skipQuad(row, column) holds are left open.
    struct Grid
    {
        std::uint32_t first = 0, bottomPole = 0, topPole = 0;
        int rows = 0, columns = 0;
        std::uint32_t at(int row, int column) const
        {
            return first +
                   std::uint32_t((row - 1) * columns + ((column % columns) + columns) % columns);
        }
    };
    Grid sphereGrid(int rows, int columns,
                    const std::function<glm::vec3(int row, int column)> &position,
                    const std::function<Influences(glm::vec3)> &weight,
                    const std::function<bool(int row, int column)> &skipQuad = {});

    /// Smooth area-weighted vertex normals.
    void computeNormals();
    anim::Mesh take();
    const anim::Mesh &mesh() const { return m_mesh; }

private:
    anim::Mesh m_mesh;
    std::vector<Influences> m_influences;
};

/// Vertex normals of `positions` with the triangles of `indices` (area weighted).
std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3> &positions,
                                     const std::vector<std::uint32_t> &indices);

/// Rings along a polyline: `count` rings evenly by arc length from s0 to s1 (s measured from
/// points[0], may extend past the ends), frames from the smoothed tangent and `up`.
std::vector<Ring> ringsAlong(const std::vector<glm::vec3> &points, float s0, float s1, int count,
                             glm::vec3 up, const std::function<void(Ring &, float s)> &shape);

} // namespace mpml3d::generator
