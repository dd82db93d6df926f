#include "preview.h"

#include <glm/gtc/matrix_transform.hpp>

#include <QLinearGradient>
#include <QPainter>
#include <QPolygonF>

#include <algorithm>
#include <cmath>

namespace mpml3d::generator {

namespace {

struct Face
{
    float depth;
    QPolygonF polygon;
    QColor color;
};

} // namespace

QImage renderPreview(const anim::Model &model, const anim::Pose &pose,
                     const std::map<std::string, float> &morphs, const Camera &camera)
{
    std::vector<glm::mat4> world, skin;
    anim::localToModel(model.skeleton, pose, world);
    anim::skinningMatrices(world, anim::inverseBindMatrices(model.skeleton), skin);

    const float yaw = glm::radians(camera.yawDeg);
    // World to camera: turn the character by -yaw about Y; the camera looks along -Z.
    const glm::mat3 view = glm::mat3(glm::rotate(glm::mat4(1), -yaw, glm::vec3(0, 1, 0)));
    const glm::vec3 light = glm::normalize(glm::vec3(-0.45f, 0.6f, 0.75f));

    std::vector<Face> faces;
    for (const anim::Mesh &mesh : model.meshes) {
        const bool twoSided = mesh.material == "hair" || mesh.material == "mouth";
        std::vector<glm::vec3> p = mesh.positions;
        for (const anim::MorphTarget &m : mesh.morphs) {
            auto it = morphs.find(m.name);
            if (it == morphs.end() || it->second == 0) continue;
            for (size_t k = 0; k < m.vertices.size(); ++k)
                p[m.vertices[k]] += it->second * m.positionDeltas[k];
        }
        for (size_t v = 0; v < p.size(); ++v) {
            glm::vec4 acc(0);
            for (int k = 0; k < 4; ++k)
                if (mesh.weights[v][k] > 0)
                    acc +=
                        mesh.weights[v][k] * (skin[mesh.joints[v][size_t(k)]] * glm::vec4(p[v], 1));
            p[v] = view * (glm::vec3(acc) - camera.center);
        }
        for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
            const glm::vec3 &a = p[mesh.indices[i]], &b = p[mesh.indices[i + 1]],
                            &c = p[mesh.indices[i + 2]];
            glm::vec3 n = glm::cross(b - a, c - a);
            const float len = glm::length(n);
            if (len < 1e-14f) continue;
            n /= len;
            if (n.z < 0) {
                if (!twoSided) continue;
                n = -n;
            }
            const float diffuse = std::max(0.0f, glm::dot(n, light));
            const float shade = 0.38f + 0.62f * diffuse;
            const glm::vec3 rgb = glm::clamp(
                glm::vec3(mesh.color) * shade + 0.08f * std::pow(diffuse, 24.0f), 0.0f, 1.0f);
            QPolygonF poly;
            for (const glm::vec3 *q : {&a, &b, &c})
                poly << QPointF(camera.width * 0.5 + q->x * camera.pixelsPerMetre,
                                camera.height * 0.5 - q->y * camera.pixelsPerMetre);
            faces.push_back({(a.z + b.z + c.z) / 3, poly, QColor::fromRgbF(rgb.r, rgb.g, rgb.b)});
        }
    }
    std::stable_sort(faces.begin(), faces.end(),
                     [](const Face &x, const Face &y) { return x.depth < y.depth; });

    QImage image(camera.width, camera.height, QImage::Format_RGB32);
    QPainter painter(&image);
    QLinearGradient background(0, 0, 0, camera.height);
    background.setColorAt(0, QColor(236, 238, 242));
    background.setColorAt(1, QColor(196, 200, 208));
    painter.fillRect(image.rect(), background);
    painter.setRenderHint(QPainter::Antialiasing, true);
    for (const Face &f : faces) {
        painter.setBrush(f.color);
        painter.setPen(QPen(f.color, 0.6));
        painter.drawPolygon(f.polygon);
    }
    return image;
}

} // namespace mpml3d::generator
