#pragma once

// Software preview of the character: linear blend skinning from anim::skinningMatrices,
// flat-shaded triangles sorted back to front, drawn with QPainter. Only for looking at the
// generated data; the viewport renders the real thing.

#include "anim/model.h"

#include <QImage>
#include <QString>

#include <map>
#include <string>

namespace mpml3d::generator {

struct Camera
{
    float yawDeg = 0; ///< 0: looking at the character's front; 90: from its left side
    glm::vec3 center{0, 0.87f, 0};
    float pixelsPerMetre = 520;
    int width = 620, height = 1000;
};

/// Renders `model` in `pose` with morph target weights by name.
QImage renderPreview(const anim::Model &model, const anim::Pose &pose,
                     const std::map<std::string, float> &morphs, const Camera &camera);

} // namespace mpml3d::generator
