#pragma once

// Quaternion helpers of the engine. All functions take and return unit quaternions
// unless stated otherwise.

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <cmath>

namespace mpml3d::anim {

inline float dot4(const glm::quat &a, const glm::quat &b)
{
    return a.w * b.w + a.x * b.x + a.y * b.y + a.z * b.z;
}

/// `b` or `-b`, whichever lies in the hemisphere of `a` (same rotation, shortest arc).
inline glm::quat alignTo(const glm::quat &a, const glm::quat &b)
{
    return dot4(a, b) < 0 ? -b : b;
}

/// Exact spherical linear interpolation along the shortest arc.
inline glm::quat slerpExact(const glm::quat &a, glm::quat b, float t)
{
    float c = dot4(a, b);
    if (c < 0) {
        b = -b;
        c = -c;
    }
    if (c > 0.9999f) { // nearly equal: nlerp is exact to float precision
        glm::quat r = a * (1 - t) + b * t;
        return r / std::sqrt(dot4(r, r));
    }
    const float angle = std::acos(c);
    const float s = 1.0f / std::sin(angle);
    return a * (std::sin((1 - t) * angle) * s) + b * (std::sin(t * angle) * s);
}

/// Slerp without trigonometry: the series of sin(tA)/sin(A) in y = 1 - cos(A) (D. Eberly,
/// "A Fast and Accurate Algorithm for Computing SLERP", JGT 15(3), 2011) cut after eight
/// terms, the last one scaled by 1.86 (our own fit: it balances the error at A = 90 deg).
/// Largest coefficient error 2e-5 at a 90 degree half-angle, below 1e-6 under 30 degrees;
/// the result is renormalized. Shortest arc.
inline glm::quat slerpFast(const glm::quat &a, glm::quat b, float t)
{
    float c = dot4(a, b);
    if (c < 0) {
        b = -b;
        c = -c;
    }
    const float y = 1 - c;
    const float d = 1 - t;
    const float tt = t * t, dd = d * d;
    // Horner form of sum_{i=0..8} c_i(t) y^i with c_i = c_{i-1} (i^2 - t^2) / (i (2i + 1)).
    constexpr float kLast = 1.86f;
    float ft = 1, fd = 1;
    for (int i = 8; i >= 1; --i) {
        const float k = 1.0f / float(i * (2 * i + 1)) * (i == 8 ? kLast : 1.0f);
        ft = 1 + ft * (float(i * i) - tt) * k * y;
        fd = 1 + fd * (float(i * i) - dd) * k * y;
    }
    glm::quat r = a * (d * fd) + b * (t * ft);
    return r / std::sqrt(dot4(r, r));
}

/// Rotation angle (radians, [0, pi]) between two orientations.
inline float angleBetween(const glm::quat &a, const glm::quat &b)
{
    // atan2 of the relative rotation's parts: accurate for small angles too, unlike acos.
    const glm::quat r = glm::inverse(a) * b;
    const float s = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z);
    return 2.0f * std::atan2(s, std::abs(r.w));
}

/// The rotation by the vector `v` (axis times angle in radians): exp(v / 2).
inline glm::quat rotationVector(const glm::vec3 &v)
{
    const float angle = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if (angle < 1e-8f) return glm::normalize(glm::quat(1, v.x * 0.5f, v.y * 0.5f, v.z * 0.5f));
    const float s = std::sin(angle * 0.5f) / angle;
    return glm::quat(std::cos(angle * 0.5f), v.x * s, v.y * s, v.z * s);
}

/// The inverse of rotationVector along the shortest arc: axis times angle in [0, pi].
inline glm::vec3 rotationVectorOf(glm::quat q)
{
    if (q.w < 0) q = -q;
    const float s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    if (s < 1e-8f) return glm::vec3(q.x, q.y, q.z) * 2.0f;
    const float angle = 2.0f * std::atan2(s, q.w);
    return glm::vec3(q.x, q.y, q.z) * (angle / s);
}

/// Angular velocity in the body frame of `from` that turns it into `to` in time `dt`.
inline glm::vec3 angularVelocity(const glm::quat &from, const glm::quat &to, float dt)
{
    return rotationVectorOf(glm::inverse(from) * to) / dt;
}

} // namespace mpml3d::anim
