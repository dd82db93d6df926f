#pragma once

#include "formats/characterloader.h"

#include <QOpenGLFunctions_3_3_Core>
#include <QOpenGLShaderProgram>
#include <QSize>

#include <glm/mat4x4.hpp>

#include <map>
#include <memory>
#include <vector>

class QImage;
class QOffscreenSurface;
class QOpenGLContext;
class QOpenGLFramebufferObject;

namespace mpml3d::viewport {

/// A perspective camera looking from `eye` at `target`, y up.
struct Camera
{
    glm::vec3 eye{0, 1.5f, 4}, target{0, 1, 0};
    float fovY = 30; ///< degrees
    glm::mat4 view() const;
    glm::mat4 projection(float aspect) const;
    /// The camera in front of (+z) the box, framing it with a margin.
    static Camera framing(const glm::vec3 &min, const glm::vec3 &max, float aspect);
};

/// One character to draw: its meshes, where it stands and its skinning matrices (model
/// space, one per joint, see anim::skinningMatrices).
struct CharacterDraw
{
    std::shared_ptr<const formats::LoadedCharacter> character;
    glm::mat4 model{1.0f};
    std::vector<glm::mat4> skinning;
    std::vector<std::pair<std::string, float>> morphs; ///< morph targets by name, weights > 0
    /// A sphere (world space) that holds the character in any pose it has now; radius 0:
    /// never culled.
    glm::vec3 centre{0.0f};
    float radius = 0;
};

/// An object entity: drawn as a box (the unit cube placed by `model`).
struct PropDraw
{
    glm::mat4 model{1.0f};
    glm::vec4 color{0.74f, 0.46f, 0.3f, 1.0f};
};

/// Draws characters with GPU linear blend skinning, lit by a soft studio light, on a floor
/// with a grid. OpenGL 3.3 core; every call needs the context current that initialize()
/// ran in. It draws what it is given and computes nothing of its own.
class SceneRenderer : protected QOpenGLFunctions_3_3_Core
{
public:
    SceneRenderer() = default;
    ~SceneRenderer();
    SceneRenderer(const SceneRenderer &) = delete;
    SceneRenderer &operator=(const SceneRenderer &) = delete;

    /// Compiles the shaders; false with the compiler's message in `error`.
    bool initialize(QString *error);
    /// Renders into the bound framebuffer of `size` pixels.
    void render(const std::vector<CharacterDraw> &characters, const Camera &camera, QSize size,
                const std::vector<PropDraw> &props = {});
    /// Frees the GPU objects (the context must be current).
    void release();

    /// What the last render() did: characters drawn and those outside the view (culled).
    struct Stats
    {
        int drawn = 0, culled = 0;
    };
    Stats stats() const { return m_stats; }
    /// The level of detail the last render() drew each character at (0: the full mesh),
    /// in the order given; -1 for one not drawn.
    const std::vector<int> &levels() const { return m_levels; }

    static constexpr int kMaxJoints = 64;

    /// How meshes follow the joints: linear blend skinning (the default) or dual
    /// quaternion skinning, which keeps twisted forearms and bent elbows from thinning.
    enum class Skinning { LinearBlend, DualQuaternion };
    void setSkinning(Skinning s) { m_skinningMode = s; }
    Skinning skinning() const { return m_skinningMode; }

    /// Morph targets of one mesh that the vertex shader applies (the rest are left out,
    /// with a warning at upload).
    static constexpr int kMaxMorphTargets = 256;

private:
    struct Vertex
    {
        float p[3], n[3];
        std::uint32_t j[4];
        float w[4];
        std::uint32_t morphs[2]; ///< first entry in the mesh's morph deltas, and how many
    };
    /// A mesh on the GPU. Morph targets live in a buffer texture that the vertex shader
    /// reads: per vertex its entries, two texels each (position delta and target index,
    /// normal delta), in target order; a frame uploads only the weights.
    /// Levels of detail: the full mesh, then coarser ones whose vertices are clustered on a
    /// grid of this cell size (metres); a level is drawn when its cell spans at most
    /// kLodPixels pixels on screen.
    static constexpr float kLodCells[] = {0.0f, 0.012f, 0.025f, 0.05f};
    static constexpr int kLods = 4;
    static constexpr float kLodPixels = 2.0f;

    struct GpuMesh
    {
        GLuint vao = 0, vbo = 0, ibo = 0;
        GLuint morphBuffer = 0, morphTexture = 0; ///< 0 without morph targets
        GLsizei indices = 0;
        /// Each level's triangles in the index buffer (level 0: all of `indices`).
        GLsizei lodFirst[kLods] = {}, lodCount[kLods] = {};
        glm::vec4 color{1.0f};
        float shininess = 0;
        std::vector<std::string> morphNames; ///< the targets on the GPU, by index
    };
    /// This draw's weight per morph target of `mesh` (kMaxMorphTargets entries); false
    /// when none is above 0.
    bool morphWeights(const GpuMesh &mesh, const CharacterDraw &draw);
    std::vector<float> m_morphWeights;
    GpuMesh makeMesh(const std::vector<Vertex> &vertices,
                     const std::vector<std::uint32_t> &indices);
    void deleteMesh(GpuMesh &mesh);
    GpuMesh m_cube;
    /// The character's meshes on the GPU, uploaded at its first draw. The renderer holds the
    /// character while they live (a cache may give it back and load it again elsewhere);
    /// those of characters nobody else holds any more are freed when another is uploaded.
    std::vector<GpuMesh> &upload(const std::shared_ptr<const formats::LoadedCharacter> &character);

    bool m_ready = false;
    Stats m_stats;
    std::vector<int> m_levels;
    Skinning m_skinningMode = Skinning::LinearBlend;
    std::vector<glm::vec4> m_dualQuaternions;
    QOpenGLShaderProgram m_characterProgram, m_floorProgram;
    GLuint m_floorVao = 0, m_floorVbo = 0;
    struct Uploaded
    {
        std::shared_ptr<const formats::LoadedCharacter> character;
        std::shared_ptr<const anim::Model> model; ///< with the meshes in full
        std::vector<GpuMesh> meshes;
    };
    std::map<const formats::LoadedCharacter *, Uploaded> m_meshes;
};

/// Renders frames without a window: its own context, an offscreen surface and a
/// multisampled framebuffer. Needs a QGuiApplication and an OpenGL 3.3 implementation
/// (Mesa's llvmpipe under Xvfb will do).
class OffscreenRenderer
{
public:
    OffscreenRenderer();
    ~OffscreenRenderer();
    bool create(QSize size, QString *error);
    QImage render(const std::vector<CharacterDraw> &characters, const Camera &camera,
                  const std::vector<PropDraw> &props = {});
    QSize size() const { return m_size; }
    void setSkinning(SceneRenderer::Skinning s)
    {
        if (m_renderer) m_renderer->setSkinning(s);
    }
    /// Draws into the framebuffer without waiting for the result: what a frame costs the
    /// CPU up to the hand-over to the driver (render() also resolves and reads back).
    void submit(const std::vector<CharacterDraw> &characters, const Camera &camera,
                const std::vector<PropDraw> &props = {});
    /// Waits until the GPU (or Mesa's rasterizer threads) finished what was submitted.
    void finish();
    /// What the last frame drew (see SceneRenderer::stats).
    SceneRenderer::Stats stats() const
    {
        return m_renderer ? m_renderer->stats() : SceneRenderer::Stats{};
    }
    /// The level of detail of each character in the last frame (SceneRenderer::levels).
    std::vector<int> levels() const
    {
        return m_renderer ? m_renderer->levels() : std::vector<int>();
    }

private:
    QSize m_size;
    std::unique_ptr<QOpenGLContext> m_context;
    std::unique_ptr<QOffscreenSurface> m_surface;
    std::unique_ptr<QOpenGLFramebufferObject> m_multisampled, m_resolved;
    std::unique_ptr<SceneRenderer> m_renderer;
};

} // namespace mpml3d::viewport
