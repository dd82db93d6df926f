#include "scenerenderer.h"

#include "anim/skeleton.h"

#include <QFile>
#include <QImage>
#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFramebufferObject>
#include <QOpenGLFunctions>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <unordered_map>

static void initShaderResources()
{
    Q_INIT_RESOURCE(shaders);
}

namespace mpml3d::viewport {

glm::mat4 Camera::view() const
{
    return glm::lookAt(eye, target, glm::vec3(0, 1, 0));
}

glm::mat4 Camera::projection(float aspect) const
{
    const float distance = glm::length(eye - target);
    return glm::perspective(glm::radians(fovY), aspect, std::max(0.01f, distance * 0.02f),
                            distance * 20 + 10);
}

Camera Camera::framing(const glm::vec3 &min, const glm::vec3 &max, float aspect)
{
    Camera c;
    const glm::vec3 centre = (min + max) * 0.5f, extent = max - min;
    const float halfHeight = std::max(extent.y, extent.x / std::max(aspect, 0.1f)) * 0.5f * 1.12f;
    const float distance = halfHeight / std::tan(glm::radians(c.fovY) * 0.5f) + extent.z * 0.5f;
    c.target = centre;
    c.eye = centre + glm::vec3(0, extent.y * 0.08f, distance);
    return c;
}

namespace {

QByteArray shaderSource(const char *name)
{
    QFile f(QStringLiteral(":/shaders/%1").arg(QLatin1String(name)));
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

bool build(QOpenGLShaderProgram &p, const char *vertex, const char *fragment, QString *error)
{
    if (!p.addShaderFromSourceCode(QOpenGLShader::Vertex, shaderSource(vertex)) ||
        !p.addShaderFromSourceCode(QOpenGLShader::Fragment, shaderSource(fragment)) || !p.link()) {
        if (error)
            *error = QStringLiteral("%1/%2: %3")
                         .arg(QLatin1String(vertex), QLatin1String(fragment), p.log());
        return false;
    }
    return true;
}

/// Whether a sphere lies wholly outside the view volume of `m` (clip = m * world): tested
/// against its six planes (Gribb and Hartmann).
bool outside(const glm::mat4 &m, const glm::vec3 &centre, float radius)
{
    const glm::vec4 r0(m[0][0], m[1][0], m[2][0], m[3][0]), r1(m[0][1], m[1][1], m[2][1], m[3][1]),
        r2(m[0][2], m[1][2], m[2][2], m[3][2]), r3(m[0][3], m[1][3], m[2][3], m[3][3]);
    for (const glm::vec4 &plane : {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r3 + r2, r3 - r2}) {
        const float length = glm::length(glm::vec3(plane));
        if (glm::dot(glm::vec3(plane), centre) + plane.w < -radius * length) return true;
    }
    return false;
}

/// A coarser version of a mesh's triangles: its vertices clustered on a grid of `cell`
/// metres (by position and by the main direction of their normal, so that the two sides of
/// a thin shell stay apart), each cluster drawn by its vertex nearest to the cluster's
/// centre, which keeps that vertex's skin and morph targets. Triangles that collapse are
/// left out.
std::vector<std::uint32_t> clustered(const anim::Mesh &mesh, float cell)
{
    const size_t n = mesh.positions.size();
    std::unordered_map<std::uint64_t, std::uint32_t> clusterOf;
    std::vector<std::uint32_t> cluster(n);
    std::vector<glm::vec3> sum;
    std::vector<int> count;
    for (size_t v = 0; v < n; ++v) {
        const glm::vec3 &p = mesh.positions[v], &nr = mesh.normals[v];
        const glm::vec3 a = glm::abs(nr);
        const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
        const std::uint64_t direction = std::uint64_t(axis * 2 + (nr[axis] < 0));
        auto q = [cell](float x) {
            return std::uint64_t(std::int64_t(std::floor(x / cell)) & 0xfffff);
        };
        const std::uint64_t key = (q(p.x) << 43) | (q(p.y) << 23) | (q(p.z) << 3) | direction;
        const auto [it, added] = clusterOf.emplace(key, std::uint32_t(sum.size()));
        if (added) {
            sum.emplace_back(0.0f);
            count.push_back(0);
        }
        cluster[v] = it->second;
        sum[it->second] += p;
        ++count[it->second];
    }
    std::vector<std::uint32_t> representative(sum.size(), std::uint32_t(-1));
    std::vector<float> best(sum.size(), 0.0f);
    for (size_t v = 0; v < n; ++v) {
        const std::uint32_t c = cluster[v];
        const glm::vec3 d = mesh.positions[v] - sum[c] / float(count[c]);
        const float e = glm::dot(d, d);
        if (representative[c] == std::uint32_t(-1) || e < best[c]) {
            representative[c] = std::uint32_t(v);
            best[c] = e;
        }
    }
    std::vector<std::uint32_t> out;
    for (size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const std::uint32_t a = cluster[mesh.indices[t]], b = cluster[mesh.indices[t + 1]],
                            c = cluster[mesh.indices[t + 2]];
        if (a == b || b == c || a == c) continue;
        out.insert(out.end(), {representative[a], representative[b], representative[c]});
    }
    return out;
}

float shininessOf(const std::string &material)
{
    if (material == "eyes" || material == "iris" || material == "pupil") return 60;
    if (material == "skin") return 14;
    if (material == "hair") return 6;
    if (material == "shoes") return 24;
    return 0;
}

} // namespace

SceneRenderer::~SceneRenderer() = default;

bool SceneRenderer::initialize(QString *error)
{
    initShaderResources();
    if (!initializeOpenGLFunctions()) {
        if (error) *error = QStringLiteral("OpenGL 3.3 core functions are not available");
        return false;
    }
    if (!build(m_characterProgram, "character.vert", "character.frag", error) ||
        !build(m_floorProgram, "floor.vert", "floor.frag", error))
        return false;
    const float corners[] = {-1, -1, 1, -1, 1, 1, -1, -1, 1, 1, -1, 1};
    glGenVertexArrays(1, &m_floorVao);
    glBindVertexArray(m_floorVao);
    glGenBuffers(1, &m_floorVbo);
    glBindBuffer(GL_ARRAY_BUFFER, m_floorVbo);
    glBufferData(GL_ARRAY_BUFFER, sizeof corners, corners, GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    glBindVertexArray(0);
    // The unit cube objects are drawn as: 24 vertices (flat faces), bound to joint 0.
    std::vector<Vertex> cube;
    std::vector<std::uint32_t> cubeIndices;
    for (int axis = 0; axis < 3; ++axis)
        for (float side : {-1.0f, 1.0f}) {
            const auto base = std::uint32_t(cube.size());
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            for (int k = 0; k < 4; ++k) {
                Vertex x{};
                x.p[axis] = 0.5f * side;
                x.p[u] = (k == 1 || k == 2) ? 0.5f : -0.5f;
                x.p[v] = (k >= 2 ? 0.5f : -0.5f) * side;
                x.n[axis] = side;
                x.w[0] = 1;
                cube.push_back(x);
            }
            for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u})
                cubeIndices.push_back(base + i);
        }
    m_cube = makeMesh(cube, cubeIndices);
    m_ready = true;
    return true;
}

void SceneRenderer::release()
{
    if (!m_ready) return;
    for (auto &[character, uploaded] : m_meshes)
        for (GpuMesh &m : uploaded.meshes)
            deleteMesh(m);
    m_meshes.clear();
    deleteMesh(m_cube);
    glDeleteVertexArrays(1, &m_floorVao);
    glDeleteBuffers(1, &m_floorVbo);
    m_ready = false;
}

SceneRenderer::GpuMesh SceneRenderer::makeMesh(const std::vector<Vertex> &vertices,
                                               const std::vector<std::uint32_t> &indices)
{
    GpuMesh g;
    g.indices = GLsizei(indices.size());
    glGenVertexArrays(1, &g.vao);
    glBindVertexArray(g.vao);
    glGenBuffers(1, &g.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, g.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(Vertex)), vertices.data(),
                 GL_STATIC_DRAW);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void *>(offsetof(Vertex, p)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void *>(offsetof(Vertex, n)));
    glEnableVertexAttribArray(2);
    glVertexAttribIPointer(2, 4, GL_UNSIGNED_INT, sizeof(Vertex),
                           reinterpret_cast<void *>(offsetof(Vertex, j)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 4, GL_FLOAT, GL_FALSE, sizeof(Vertex),
                          reinterpret_cast<void *>(offsetof(Vertex, w)));
    glEnableVertexAttribArray(4);
    glVertexAttribIPointer(4, 2, GL_UNSIGNED_INT, sizeof(Vertex),
                           reinterpret_cast<void *>(offsetof(Vertex, morphs)));
    glGenBuffers(1, &g.ibo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, g.ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(std::uint32_t)),
                 indices.data(), GL_STATIC_DRAW);
    glBindVertexArray(0);
    return g;
}

void SceneRenderer::deleteMesh(GpuMesh &m)
{
    glDeleteVertexArrays(1, &m.vao);
    glDeleteBuffers(1, &m.vbo);
    glDeleteBuffers(1, &m.ibo);
    if (m.morphTexture) glDeleteTextures(1, &m.morphTexture);
    if (m.morphBuffer) glDeleteBuffers(1, &m.morphBuffer);
    m = GpuMesh{};
}

std::vector<SceneRenderer::GpuMesh> &
SceneRenderer::upload(const std::shared_ptr<const formats::LoadedCharacter> &shared)
{
    auto it = m_meshes.find(shared.get());
    if (it != m_meshes.end()) return it->second.meshes;
    for (auto old = m_meshes.begin(); old != m_meshes.end();) {
        if (old->second.character.use_count() > 1) {
            ++old;
            continue;
        }
        for (GpuMesh &m : old->second.meshes)
            deleteMesh(m);
        old = m_meshes.erase(old);
    }
    const formats::LoadedCharacter &character = *shared;
    std::vector<GpuMesh> out;
    formats::FormatErrors errors;
    const std::shared_ptr<const anim::Model> model = character.modelWithMeshes(&errors);
    for (const formats::FormatError &e : errors)
        qWarning("%s", qPrintable(e.toString()));
    // Per vertex: position, normal (6 floats), four joint indices, four weights, its morph
    // entries.
    static const std::vector<anim::Mesh> none;
    for (const anim::Mesh &mesh : model ? model->meshes : none) {
        std::vector<Vertex> vertices(mesh.positions.size());
        for (size_t v = 0; v < vertices.size(); ++v) {
            Vertex &x = vertices[v];
            for (int k = 0; k < 3; ++k) {
                x.p[k] = mesh.positions[v][k];
                x.n[k] = mesh.normals[v][k];
            }
            for (int k = 0; k < 4; ++k) {
                x.j[k] = std::min<std::uint32_t>(mesh.joints[v][size_t(k)], kMaxJoints - 1);
                x.w[k] = mesh.weights[v][k];
            }
            x.morphs[0] = x.morphs[1] = 0;
        }
        const size_t targets = std::min<size_t>(mesh.morphs.size(), kMaxMorphTargets);
        if (mesh.morphs.size() > targets)
            qWarning("mesh '%s' has %zu morph targets; the viewport applies the first %d",
                     mesh.name.c_str(), mesh.morphs.size(), kMaxMorphTargets);
        // The entries by vertex, in target order (the order the deltas add up in).
        std::vector<std::uint32_t> perVertex(vertices.size() + 1, 0);
        for (size_t t = 0; t < targets; ++t)
            for (std::uint32_t v : mesh.morphs[t].vertices)
                if (v < vertices.size()) ++perVertex[v + 1];
        for (size_t v = 0; v < vertices.size(); ++v) {
            perVertex[v + 1] += perVertex[v];
            vertices[v].morphs[0] = perVertex[v];
            vertices[v].morphs[1] = perVertex[v + 1] - perVertex[v];
        }
        // Every level's triangles in one index buffer, the full mesh first.
        std::vector<std::uint32_t> indices = mesh.indices;
        GLsizei lodFirst[kLods] = {0}, lodCount[kLods] = {GLsizei(mesh.indices.size())};
        for (int level = 1; level < kLods; ++level) {
            const std::vector<std::uint32_t> coarse = clustered(mesh, kLodCells[level]);
            lodFirst[level] = GLsizei(indices.size());
            lodCount[level] = GLsizei(coarse.size());
            indices.insert(indices.end(), coarse.begin(), coarse.end());
        }
        GpuMesh g = makeMesh(vertices, indices);
        g.indices = GLsizei(mesh.indices.size());
        std::copy(std::begin(lodFirst), std::end(lodFirst), g.lodFirst);
        std::copy(std::begin(lodCount), std::end(lodCount), g.lodCount);
        g.color = mesh.color;
        g.shininess = shininessOf(mesh.material);
        if (targets > 0) {
            std::vector<glm::vec4> texels(size_t(perVertex.back()) * 2, glm::vec4(0.0f));
            std::vector<std::uint32_t> next(perVertex.begin(), perVertex.end() - 1);
            for (size_t t = 0; t < targets; ++t) {
                const anim::MorphTarget &m = mesh.morphs[t];
                g.morphNames.push_back(m.name);
                for (size_t k = 0; k < m.vertices.size(); ++k) {
                    if (m.vertices[k] >= vertices.size()) continue;
                    const size_t e = next[m.vertices[k]]++;
                    texels[2 * e] = glm::vec4(m.positionDeltas[k], float(t));
                    if (k < m.normalDeltas.size())
                        texels[2 * e + 1] = glm::vec4(m.normalDeltas[k], 0.0f);
                }
            }
            glGenBuffers(1, &g.morphBuffer);
            glBindBuffer(GL_TEXTURE_BUFFER, g.morphBuffer);
            glBufferData(GL_TEXTURE_BUFFER, GLsizeiptr(texels.size() * sizeof(glm::vec4)),
                         texels.data(), GL_STATIC_DRAW);
            glGenTextures(1, &g.morphTexture);
            glBindTexture(GL_TEXTURE_BUFFER, g.morphTexture);
            glTexBuffer(GL_TEXTURE_BUFFER, GL_RGBA32F, g.morphBuffer);
            glBindTexture(GL_TEXTURE_BUFFER, 0);
            glBindBuffer(GL_TEXTURE_BUFFER, 0);
        }
        out.push_back(std::move(g));
    }
    return m_meshes.emplace(&character, Uploaded{shared, model, std::move(out)})
        .first->second.meshes;
}

void SceneRenderer::render(const std::vector<CharacterDraw> &characters, const Camera &camera,
                           QSize size, const std::vector<PropDraw> &props)
{
    if (!m_ready) return;
    glViewport(0, 0, size.width(), size.height());
    glClearColor(0.86f, 0.87f, 0.89f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    const float aspect = float(size.width()) / float(std::max(1, size.height()));
    const glm::mat4 viewProjection = camera.projection(aspect) * camera.view();

    m_floorProgram.bind();
    glUniformMatrix4fv(m_floorProgram.uniformLocation("viewProjection"), 1, GL_FALSE,
                       glm::value_ptr(viewProjection));
    glUniform1f(m_floorProgram.uniformLocation("extent"), 8.0f);
    glBindVertexArray(m_floorVao);
    glDrawArrays(GL_TRIANGLES, 0, 6);

    m_characterProgram.bind();
    glUniformMatrix4fv(m_characterProgram.uniformLocation("viewProjection"), 1, GL_FALSE,
                       glm::value_ptr(viewProjection));
    glUniform3fv(m_characterProgram.uniformLocation("eye"), 1, glm::value_ptr(camera.eye));
    const int skinning = m_characterProgram.uniformLocation("skinning");
    const int dualQuaternions = m_characterProgram.uniformLocation("dualQuaternions");
    const bool dq = m_skinningMode == Skinning::DualQuaternion;
    glUniform1i(m_characterProgram.uniformLocation("dualQuaternion"), dq ? 1 : 0);
    const int model = m_characterProgram.uniformLocation("model");
    const int color = m_characterProgram.uniformLocation("color");
    const int shininess = m_characterProgram.uniformLocation("shininess");
    const int morphing = m_characterProgram.uniformLocation("morphing");
    const int morphWeightsAt = m_characterProgram.uniformLocation("morphWeights");
    glUniform1i(m_characterProgram.uniformLocation("morphDeltas"), 0);
    glActiveTexture(GL_TEXTURE0);
    m_stats = {};
    m_levels.assign(characters.size(), -1);
    // Pixels per metre at unit distance, for the level of detail.
    const float pixelsAtUnit =
        float(size.height()) / (2.0f * std::tan(glm::radians(camera.fovY) * 0.5f));
    for (size_t ci = 0; ci < characters.size(); ++ci) {
        const CharacterDraw &c = characters[ci];
        if (!c.character || c.skinning.empty()) continue;
        if (c.radius > 0 && outside(viewProjection, c.centre, c.radius)) {
            ++m_stats.culled;
            continue;
        }
        ++m_stats.drawn;
        // The coarsest level whose cells span at most kLodPixels at the character's nearest
        // point (a character without a sphere is drawn in full).
        int level = 0;
        if (c.radius > 0) {
            const float distance = glm::length(c.centre - camera.eye) - c.radius;
            const float pixelsPerMetre = distance > 1e-3f ? pixelsAtUnit / distance : 1e9f;
            while (level + 1 < kLods && kLodCells[level + 1] * pixelsPerMetre <= kLodPixels)
                ++level;
        }
        m_levels[ci] = level;
        glUniformMatrix4fv(model, 1, GL_FALSE, glm::value_ptr(c.model));
        const auto joints = GLsizei(std::min<size_t>(c.skinning.size(), kMaxJoints));
        if (dq) {
            // Each skinning matrix is a rigid motion: rotation q, translation t; as a unit
            // dual quaternion q + e (t q) / 2.
            m_dualQuaternions.resize(size_t(joints) * 2);
            for (GLsizei j = 0; j < joints; ++j) {
                const glm::mat4 &m = c.skinning[size_t(j)];
                const glm::quat q = glm::normalize(glm::quat_cast(glm::mat3(m)));
                const glm::vec3 t(m[3]);
                const glm::quat d = 0.5f * (glm::quat(0.0f, t.x, t.y, t.z) * q);
                m_dualQuaternions[size_t(j) * 2] = glm::vec4(q.x, q.y, q.z, q.w);
                m_dualQuaternions[size_t(j) * 2 + 1] = glm::vec4(d.x, d.y, d.z, d.w);
            }
            glUniform4fv(dualQuaternions, joints * 2, glm::value_ptr(m_dualQuaternions.front()));
        } else {
            glUniformMatrix4fv(skinning, joints, GL_FALSE, glm::value_ptr(c.skinning.front()));
        }
        for (GpuMesh &m : upload(c.character)) {
            const bool morphed = m.morphTexture && morphWeights(m, c);
            glUniform1i(morphing, morphed ? 1 : 0);
            if (morphed) {
                glBindTexture(GL_TEXTURE_BUFFER, m.morphTexture);
                glUniform4fv(morphWeightsAt, GLsizei((m.morphNames.size() + 3) / 4),
                             m_morphWeights.data());
            }
            glUniform4fv(color, 1, glm::value_ptr(m.color));
            glUniform1f(shininess, m.shininess);
            glBindVertexArray(m.vao);
            glDrawElements(
                GL_TRIANGLES, m.lodCount[level], GL_UNSIGNED_INT,
                reinterpret_cast<void *>(size_t(m.lodFirst[level]) * sizeof(std::uint32_t)));
        }
    }
    const glm::mat4 identity(1.0f);
    const glm::vec4 rest[2] = {glm::vec4(0, 0, 0, 1), glm::vec4(0.0f)};
    glUniformMatrix4fv(skinning, 1, GL_FALSE, glm::value_ptr(identity));
    glUniform4fv(dualQuaternions, 2, glm::value_ptr(rest[0]));
    glUniform1f(shininess, 10);
    glUniform1i(morphing, 0);
    glBindTexture(GL_TEXTURE_BUFFER, 0);
    glBindVertexArray(m_cube.vao);
    for (const PropDraw &prop : props) {
        glUniformMatrix4fv(model, 1, GL_FALSE, glm::value_ptr(prop.model));
        glUniform4fv(color, 1, glm::value_ptr(prop.color));
        glDrawElements(GL_TRIANGLES, m_cube.indices, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
}

bool SceneRenderer::morphWeights(const GpuMesh &mesh, const CharacterDraw &draw)
{
    m_morphWeights.assign(kMaxMorphTargets, 0.0f);
    bool any = false;
    for (const auto &[name, weight] : draw.morphs) {
        if (!(weight > 0)) continue;
        // The last weight given for a name counts, as a lookup of each target's name would.
        for (size_t t = 0; t < mesh.morphNames.size(); ++t)
            if (mesh.morphNames[t] == name) {
                m_morphWeights[t] = weight;
                any = true;
            }
    }
    return any;
}

OffscreenRenderer::OffscreenRenderer() = default;

OffscreenRenderer::~OffscreenRenderer()
{
    if (m_context && m_surface && m_context->makeCurrent(m_surface.get())) {
        if (m_renderer) m_renderer->release();
        m_renderer.reset();
        m_multisampled.reset();
        m_resolved.reset();
        m_context->doneCurrent();
    }
}

bool OffscreenRenderer::create(QSize size, QString *error)
{
    QSurfaceFormat format;
    format.setVersion(3, 3);
    format.setProfile(QSurfaceFormat::CoreProfile);
    format.setDepthBufferSize(24);
    m_context = std::make_unique<QOpenGLContext>();
    m_context->setFormat(format);
    m_surface = std::make_unique<QOffscreenSurface>();
    m_surface->setFormat(format);
    m_surface->create();
    if (!m_context->create() || !m_context->makeCurrent(m_surface.get())) {
        if (error)
            *error = QStringLiteral("no OpenGL 3.3 context (headless: run under Xvfb, e.g. "
                                    "xvfb-run -a mpml3d render ...)");
        return false;
    }
    m_size = size;
    QOpenGLFramebufferObjectFormat ms;
    ms.setAttachment(QOpenGLFramebufferObject::CombinedDepthStencil);
    ms.setSamples(4);
    m_multisampled = std::make_unique<QOpenGLFramebufferObject>(size, ms);
    m_resolved = std::make_unique<QOpenGLFramebufferObject>(size);
    m_renderer = std::make_unique<SceneRenderer>();
    return m_renderer->initialize(error);
}

void OffscreenRenderer::submit(const std::vector<CharacterDraw> &characters, const Camera &camera,
                               const std::vector<PropDraw> &props)
{
    if (!m_renderer || !m_context->makeCurrent(m_surface.get())) return;
    m_multisampled->bind();
    m_renderer->render(characters, camera, m_size, props);
    m_context->functions()->glFlush();
}

void OffscreenRenderer::finish()
{
    if (m_context && m_context->makeCurrent(m_surface.get())) m_context->functions()->glFinish();
}

QImage OffscreenRenderer::render(const std::vector<CharacterDraw> &characters, const Camera &camera,
                                 const std::vector<PropDraw> &props)
{
    if (!m_renderer || !m_context->makeCurrent(m_surface.get())) return {};
    m_multisampled->bind();
    m_renderer->render(characters, camera, m_size, props);
    m_multisampled->release();
    QOpenGLFramebufferObject::blitFramebuffer(m_resolved.get(), m_multisampled.get());
    return m_resolved->toImage(); // flipped: OpenGL rows run bottom-up
}

} // namespace mpml3d::viewport
