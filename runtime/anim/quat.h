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

/// The engine's slerp: a normalized lerp whose parameter is corrected by a polynomial in
/// t and cos(A) so that it follows the arc (A. Kapoulkine, "Approximating slerp", 2015,
/// the "onlerp" fit). Shortest arc. No trigonometry, one square root. Rotation error
/// against slerpExact (checked in tst_anim): at most 8e-4 rad for any pair of
/// orientations, 4e-5 rad for rotations up to 60 degrees apart, which is what keyframes
/// and transition control points are.
/// The parts of slerpFast that depend on the two orientations only, for pairs that are
/// interpolated many times (a transition's control points).
struct SlerpCoefficients
{
    float ka = 0, kb = 0, sign = 1;
    static SlerpCoefficients of(const glm::quat &a, const glm::quat &b)
    {
        const float c = dot4(a, b), d = std::abs(c);
        return {1.0904f + d * (-3.2452f + d * (3.55645f - d * 1.43519f)),
                0.848013f + d * (-1.06021f + d * 0.215638f), c < 0 ? -1.0f : 1.0f};
    }
};

/// slerpFast(a, b, t) with the coefficients of (a, b) computed beforehand.
[[gnu::always_inline]] inline glm::quat slerpFast(const glm::quat &a, const glm::quat &b,
                                                  const SlerpCoefficients &k, float t)
{
    const float h = t - 0.5f;
    const float u = t + t * h * (t - 1) * (k.ka * h * h + k.kb);
    const float wa = 1 - u, wb = k.sign * u;
    const glm::quat r(a.w * wa + b.w * wb, a.x * wa + b.x * wb, a.y * wa + b.y * wb,
                      a.z * wa + b.z * wb);
    return r * (1.0f / std::sqrt(dot4(r, r)));
}

[[gnu::always_inline]] inline glm::quat slerpFast(const glm::quat &a, const glm::quat &b, float t)
{
    return slerpFast(a, b, SlerpCoefficients::of(a, b), t);
}

/// Slerp along the arc from `a` to `b` as given, the long one too when their dot product
/// is negative (slerpFast takes the short one). For blends whose inputs were aligned to a
/// common reference.
namespace detail {
/// The long-arc part of slerpDirected, out of line so that the common case inlines.
[[gnu::noinline]] inline glm::quat slerpLongArc(const glm::quat &a, const glm::quat &b, float c,
                                                float t)
{
    const float angle = std::acos(std::max(c, -1.0f));
    const float s = std::sin(angle);
    if (s < 1e-6f) return a; // opposite: no arc is preferred
    glm::quat r = a * (std::sin((1 - t) * angle) / s) + b * (std::sin(t * angle) / s);
    return r * (1.0f / std::sqrt(dot4(r, r)));
}
} // namespace detail

[[gnu::always_inline]] inline glm::quat slerpDirected(const glm::quat &a, const glm::quat &b,
                                                      float t)
{
    const float c = dot4(a, b);
    if (c >= 0) [[likely]]
        return slerpFast(a, b, t);
    return detail::slerpLongArc(a, b, c, t);
}

/// sin and cos of x for |x| <= pi/2 by Taylor polynomials (error below 6e-8), otherwise
/// by the standard library.
inline void sinCos(float x, float &s, float &c)
{
    if (std::abs(x) > 1.5707964f) {
        s = std::sin(x);
        c = std::cos(x);
        return;
    }
    const float x2 = x * x;
    s = x * (1 + x2 * (-1.0f / 6 +
                       x2 * (1.0f / 120 + x2 * (-1.0f / 5040 +
                                                x2 * (1.0f / 362880 + x2 * (-1.0f / 39916800))))));
    c = 1 + x2 * (-0.5f +
                  x2 * (1.0f / 24 +
                        x2 * (-1.0f / 720 + x2 * (1.0f / 40320 + x2 * (-1.0f / 3628800 +
                                                                       x2 * (1.0f / 479001600))))));
}

/// atan(x) for x in [0, 1] by a minimax polynomial (error below 2e-6 rad).
inline float atanUnit(float x)
{
    const float x2 = x * x;
    return x * (0.99997726f +
                x2 * (-0.33262347f +
                      x2 * (0.19354346f +
                            x2 * (-0.11643287f + x2 * (0.05265332f + x2 * -0.01172120f)))));
}

/// angleBetween with a polynomial arctangent: error below 4e-6 rad. For durations, where
/// that is far below what anyone sees.
inline float angleBetweenFast(const glm::quat &a, const glm::quat &b)
{
    const glm::quat r = glm::conjugate(a) * b;
    const float s = std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z), w = std::abs(r.w);
    const float half =
        s <= w ? (w > 0 ? atanUnit(s / w) : 0.0f) : float(M_PI) / 2 - atanUnit(w / s);
    return 2 * half;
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
[[gnu::always_inline]] inline glm::quat rotationVector(const glm::vec3 &v)
{
    const float angle = std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z);
    if (angle < 1e-8f) return glm::normalize(glm::quat(1, v.x * 0.5f, v.y * 0.5f, v.z * 0.5f));
    float sn, cs;
    sinCos(angle * 0.5f, sn, cs);
    const float s = sn / angle;
    return glm::quat(cs, v.x * s, v.y * s, v.z * s);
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

/// rotationVectorOf with the polynomial arctangent (angle error below 4e-6 rad).
inline glm::vec3 rotationVectorOfFast(glm::quat q)
{
    if (q.w < 0) q = -q;
    const float s = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z);
    if (s < 1e-8f) return glm::vec3(q.x, q.y, q.z) * 2.0f;
    const float half = s <= q.w ? atanUnit(s / q.w) : float(M_PI) / 2 - atanUnit(q.w / s);
    return glm::vec3(q.x, q.y, q.z) * (2 * half / s);
}

/// Angular velocity in the body frame of `from` that turns it into `to` in time `dt`.
inline glm::vec3 angularVelocity(const glm::quat &from, const glm::quat &to, float dt)
{
    return rotationVectorOf(glm::inverse(from) * to) / dt;
}

} // namespace mpml3d::anim
