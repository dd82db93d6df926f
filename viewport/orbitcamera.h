#pragma once

#include "viewport/scenerenderer.h"

namespace mpml3d::viewport {

/// The viewport's camera control (thesis 6.3.1): orbit around a centre by dragging, zoom
/// with the wheel, pan; reset returns to the view it started from; frame() fits a box.
/// Plain math, no Qt: the widget feeds it mouse motion in pixels.
class OrbitCamera
{
public:
    /// Looks at the box from the front (+z), as Camera::framing does, and remembers that as
    /// the view reset() restores.
    void frame(const glm::vec3 &min, const glm::vec3 &max, float aspect);
    /// Takes the camera's view (its eye, target and field of view) and remembers it as the
    /// view reset() restores.
    void setHome(const Camera &camera);
    /// Centres on the box and comes as close as fits it, looking from where it looks now.
    void focus(const glm::vec3 &min, const glm::vec3 &max, float aspect);
    /// The view frame() or setHome() set last.
    void reset();

    /// Turns around the centre: dx, dy in pixels of a view `height` pixels high (a drag
    /// across the whole height turns half a turn). Pitch stays within +-85 degrees.
    void orbit(float dx, float dy, float height);
    /// Moves the centre in the view plane by dx, dy pixels (it follows the cursor).
    void pan(float dx, float dy, float height);
    /// Wheel steps (120 per notch): each notch brings the camera 15 % closer (negative:
    /// farther); the distance stays within [0.2, 100] m.
    void zoom(float wheelDelta);

    Camera camera() const;
    float yaw() const { return m_yaw; }
    float pitch() const { return m_pitch; }
    float distance() const { return m_distance; }
    glm::vec3 centre() const { return m_centre; }

private:
    glm::vec3 m_centre{0, 1, 0};
    float m_yaw = 0, m_pitch = 0.08f, m_distance = 4, m_fovY = 30;
    glm::vec3 m_homeCentre{0, 1, 0};
    float m_homeYaw = 0, m_homePitch = 0.08f, m_homeDistance = 4;
};

} // namespace mpml3d::viewport
