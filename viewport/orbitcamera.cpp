#include "orbitcamera.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::viewport {

void OrbitCamera::frame(const glm::vec3 &min, const glm::vec3 &max, float aspect)
{
    setHome(Camera::framing(min, max, aspect));
}

void OrbitCamera::focus(const glm::vec3 &min, const glm::vec3 &max, float aspect)
{
    const Camera c = Camera::framing(min, max, aspect);
    m_centre = c.target;
    m_distance = std::clamp(glm::length(c.eye - c.target), 0.2f, 100.0f);
}

void OrbitCamera::setHome(const Camera &c)
{
    const glm::vec3 d = c.eye - c.target;
    m_centre = c.target;
    m_distance = glm::length(d);
    m_yaw = std::atan2(d.x, d.z);
    m_pitch = std::asin(std::clamp(d.y / std::max(m_distance, 1e-6f), -1.0f, 1.0f));
    m_fovY = c.fovY;
    m_homeCentre = m_centre;
    m_homeYaw = m_yaw;
    m_homePitch = m_pitch;
    m_homeDistance = m_distance;
}

void OrbitCamera::reset()
{
    m_centre = m_homeCentre;
    m_yaw = m_homeYaw;
    m_pitch = m_homePitch;
    m_distance = m_homeDistance;
}

void OrbitCamera::orbit(float dx, float dy, float height)
{
    const float perPixel = float(M_PI) / std::max(height, 1.0f);
    m_yaw -= dx * perPixel;
    m_pitch = std::clamp(m_pitch + dy * perPixel, -1.4835f, 1.4835f); // 85 degrees
}

void OrbitCamera::pan(float dx, float dy, float height)
{
    const Camera c = camera();
    const glm::vec3 forward = glm::normalize(c.target - c.eye);
    const glm::vec3 right = glm::normalize(glm::cross(forward, glm::vec3(0, 1, 0)));
    const glm::vec3 up = glm::cross(right, forward);
    // Metres per pixel at the centre's distance.
    const float scale =
        2 * m_distance * std::tan(glm::radians(m_fovY) / 2) / std::max(height, 1.0f);
    m_centre += (-dx * right + dy * up) * scale;
}

void OrbitCamera::zoom(float wheelDelta)
{
    m_distance = std::clamp(m_distance * std::pow(0.85f, wheelDelta / 120.0f), 0.2f, 100.0f);
}

Camera OrbitCamera::camera() const
{
    Camera c;
    c.fovY = m_fovY;
    c.target = m_centre;
    c.eye =
        m_centre + m_distance * glm::vec3(std::cos(m_pitch) * std::sin(m_yaw), std::sin(m_pitch),
                                          std::cos(m_pitch) * std::cos(m_yaw));
    return c;
}

} // namespace mpml3d::viewport
