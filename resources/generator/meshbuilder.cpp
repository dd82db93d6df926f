#include "meshbuilder.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace mpml3d::generator {

namespace {
constexpr float kPi = 3.14159265358979f;
}

void Influences::add(int joint, float weight)
{
    if (weight <= 0) return;
    for (auto &item : m_items)
        if (item.first == joint) {
            item.second += weight;
            return;
        }
    m_items.emplace_back(joint, weight);
}

Influences Influences::blend(const Influences &other, float t) const
{
    Influences r;
    for (const auto &[j, w] : m_items)
        r.add(j, w * (1 - t));
    for (const auto &[j, w] : other.m_items)
        r.add(j, w * t);
    return r;
}

void Influences::toVertex(std::array<std::uint16_t, 4> &joints, glm::vec4 &weights) const
{
    std::vector<std::pair<int, float>> items = m_items;
    // Largest first; ties by joint index so the result does not depend on insertion order.
    std::sort(items.begin(), items.end(), [](const auto &a, const auto &b) {
        return a.second != b.second ? a.second > b.second : a.first < b.first;
    });
    if (items.size() > 4) items.resize(4);
    float sum = 0;
    for (const auto &item : items)
        sum += item.second;
    joints = {0, 0, 0, 0};
    weights = glm::vec4(0);
    for (size_t k = 0; k < items.size(); ++k) {
        joints[k] = std::uint16_t(items[k].first);
        weights[int(k)] = items[k].second / sum;
    }
    // Quantize a little so the files stay short; the first weight takes up the rest.
    float rest = 1;
    for (int k = 1; k < 4; ++k) {
        weights[k] = std::round(weights[k] * 1e4f) / 1e4f;
        rest -= weights[k];
    }
    weights[0] = rest;
}

float smoothstep(float edge0, float edge1, float x)
{
    const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
}

WeightChain::WeightChain(std::vector<int> joints, std::vector<float> boundaries,
                         std::vector<float> widths)
    : m_joints(std::move(joints)), m_boundaries(std::move(boundaries)), m_widths(std::move(widths))
{
}

Influences WeightChain::at(float s) const
{
    size_t k = 0;
    while (k < m_boundaries.size() && s > m_boundaries[k] + m_widths[k])
        ++k;
    if (k == m_boundaries.size() || s < m_boundaries[k] - m_widths[k])
        return Influences(m_joints[k]);
    const float t = smoothstep(m_boundaries[k] - m_widths[k], m_boundaries[k] + m_widths[k], s);
    return Influences(m_joints[k]).blend(Influences(m_joints[k + 1]), t);
}

MeshBuilder::MeshBuilder(std::string name, std::string material, glm::vec4 color)
{
    m_mesh.name = std::move(name);
    m_mesh.material = std::move(material);
    m_mesh.color = color;
}

std::uint32_t MeshBuilder::addVertex(glm::vec3 p, const Influences &influences)
{
    m_mesh.positions.push_back(p);
    m_influences.push_back(influences);
    return std::uint32_t(m_mesh.positions.size() - 1);
}

void MeshBuilder::addTriangle(std::uint32_t a, std::uint32_t b, std::uint32_t c)
{
    m_mesh.indices.insert(m_mesh.indices.end(), {a, b, c});
}

namespace {

glm::vec3 ringPoint(const Ring &r, float theta, float scale)
{
    const float c = std::cos(theta), s = std::sin(theta);
    auto power = [&](float v) {
        return std::copysign(std::pow(std::abs(v), 2.0f / r.exponent), v);
    };
    const float x = r.rx * power(c);
    const float y = (s >= 0 ? r.ryPos : r.ryNeg) * power(s);
    return r.center + scale * (r.axisX * x + r.axisY * y);
}

} // namespace

void MeshBuilder::loft(const std::vector<Ring> &rings, int segments, float startCap, float endCap,
                       const std::function<Influences(glm::vec3, const Ring &)> &weight,
                       int capRings)
{
    const glm::vec3 t0 = glm::normalize(rings[1].center - rings[0].center);
    const glm::vec3 t1 = glm::normalize(rings.back().center - rings[rings.size() - 2].center);
    // Triangles (a, next ring, next segment) face outward when t x axisY points along axisX.
    const bool flip = glm::dot(glm::cross(t0, rings[0].axisY), rings[0].axisX) < 0;
    auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        if (flip)
            addTriangle(a, c, b);
        else
            addTriangle(a, b, c);
    };

    // All rings including the cap rings, in order along the loft.
    struct Row
    {
        const Ring *ring;
        glm::vec3 shift;
        float scale;
    };
    std::vector<Row> rows;
    if (startCap > 0)
        for (int i = capRings; i >= 1; --i) {
            const float phi = 0.5f * kPi * float(i) / float(capRings + 1);
            rows.push_back({&rings.front(), -t0 * startCap * std::sin(phi), std::cos(phi)});
        }
    for (const Ring &r : rings)
        rows.push_back({&r, glm::vec3(0), 1.0f});
    if (endCap > 0)
        for (int i = 1; i <= capRings; ++i) {
            const float phi = 0.5f * kPi * float(i) / float(capRings + 1);
            rows.push_back({&rings.back(), t1 * endCap * std::sin(phi), std::cos(phi)});
        }

    const std::uint32_t first = vertexCount();
    for (const Row &row : rows)
        for (int k = 0; k < segments; ++k) {
            const glm::vec3 p =
                ringPoint(*row.ring, 2 * kPi * float(k) / float(segments), row.scale) + row.shift;
            addVertex(p, weight(p, *row.ring));
        }
    auto at = [&](size_t row, int k) {
        return first + std::uint32_t(row * size_t(segments) + size_t(k % segments));
    };
    for (size_t r = 0; r + 1 < rows.size(); ++r)
        for (int k = 0; k < segments; ++k) {
            tri(at(r, k), at(r + 1, k), at(r, k + 1));
            tri(at(r, k + 1), at(r + 1, k), at(r + 1, k + 1));
        }
    if (startCap > 0) {
        const glm::vec3 p = rings.front().center - t0 * startCap;
        const std::uint32_t pole = addVertex(p, weight(p, rings.front()));
        for (int k = 0; k < segments; ++k)
            tri(pole, at(0, k), at(0, k + 1));
    }
    if (endCap > 0) {
        const glm::vec3 p = rings.back().center + t1 * endCap;
        const std::uint32_t pole = addVertex(p, weight(p, rings.back()));
        const size_t last = rows.size() - 1;
        for (int k = 0; k < segments; ++k)
            tri(at(last, k), pole, at(last, k + 1));
    }
}

MeshBuilder::Grid MeshBuilder::sphereGrid(int rows, int columns,
                                          const std::function<glm::vec3(int, int)> &position,
                                          const std::function<Influences(glm::vec3)> &weight,
                                          const std::function<bool(int, int)> &skipQuad)
{
    Grid g;
    g.rows = rows;
    g.columns = columns;
    auto add = [&](int r, int c) {
        const glm::vec3 p = position(r, c);
        return addVertex(p, weight(p));
    };
    g.bottomPole = add(0, 0);
    g.first = vertexCount();
    for (int r = 1; r < rows - 1; ++r)
        for (int c = 0; c < columns; ++c)
            add(r, c);
    g.topPole = add(rows - 1, 0);
    for (int c = 0; c < columns; ++c) {
        addTriangle(g.bottomPole, g.at(1, c + 1), g.at(1, c));
        addTriangle(g.topPole, g.at(rows - 2, c), g.at(rows - 2, c + 1));
    }
    for (int r = 1; r + 2 < rows; ++r)
        for (int c = 0; c < columns; ++c) {
            if (skipQuad && skipQuad(r, c)) continue;
            addTriangle(g.at(r, c), g.at(r, c + 1), g.at(r + 1, c));
            addTriangle(g.at(r, c + 1), g.at(r + 1, c + 1), g.at(r + 1, c));
        }
    return g;
}

std::vector<glm::vec3> vertexNormals(const std::vector<glm::vec3> &positions,
                                     const std::vector<std::uint32_t> &indices)
{
    std::vector<glm::vec3> n(positions.size(), glm::vec3(0));
    for (size_t i = 0; i + 2 < indices.size(); i += 3) {
        const glm::vec3 &a = positions[indices[i]], &b = positions[indices[i + 1]],
                        &c = positions[indices[i + 2]];
        const glm::vec3 f = glm::cross(b - a, c - a); // length = twice the area
        n[indices[i]] += f;
        n[indices[i + 1]] += f;
        n[indices[i + 2]] += f;
    }
    for (glm::vec3 &v : n) {
        const float l = glm::length(v);
        v = l > 1e-12f ? v / l : glm::vec3(0, 1, 0);
    }
    return n;
}

void MeshBuilder::computeNormals()
{
    m_mesh.normals = vertexNormals(m_mesh.positions, m_mesh.indices);
}

anim::Mesh MeshBuilder::take()
{
    computeNormals();
    m_mesh.joints.resize(m_influences.size());
    m_mesh.weights.resize(m_influences.size());
    for (size_t v = 0; v < m_influences.size(); ++v)
        m_influences[v].toVertex(m_mesh.joints[v], m_mesh.weights[v]);
    return std::move(m_mesh);
}

std::vector<Ring> ringsAlong(const std::vector<glm::vec3> &points, float s0, float s1, int count,
                             glm::vec3 up, const std::function<void(Ring &, float s)> &shape)
{
    std::vector<float> acc{0};
    for (size_t i = 1; i < points.size(); ++i)
        acc.push_back(acc.back() + glm::length(points[i] - points[i - 1]));
    auto pointAt = [&](float s) {
        size_t i = 0;
        while (i + 2 < points.size() && s > acc[i + 1])
            ++i;
        const float t = (s - acc[i]) / (acc[i + 1] - acc[i]); // extrapolates past the ends
        return glm::mix(points[i], points[i + 1], t);
    };
    std::vector<Ring> rings;
    for (int k = 0; k < count; ++k) {
        const float s = s0 + (s1 - s0) * float(k) / float(count - 1);
        Ring r;
        r.s = s;
        r.center = pointAt(s);
        const glm::vec3 t = glm::normalize(pointAt(s + 0.02f) - pointAt(s - 0.02f));
        r.axisY = glm::normalize(up - glm::dot(up, t) * t);
        r.axisX = glm::cross(r.axisY, t);
        shape(r, s);
        rings.push_back(r);
    }
    return rings;
}

} // namespace mpml3d::generator
