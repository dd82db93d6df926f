#include "transition.h"

#include "quat.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

std::string_view variantName(TransitionVariant variant)
{
    switch (variant) {
    case TransitionVariant::C0:
        return "C0";
    case TransitionVariant::C1:
        return "C1";
    case TransitionVariant::C1A:
        return "C1A";
    case TransitionVariant::C1AL:
        return "C1AL";
    case TransitionVariant::C1ALS:
        return "C1ALS";
    case TransitionVariant::LinearFade:
        return "fade";
    case TransitionVariant::Inertialization:
        return "inertialization";
    }
    return "C1AL";
}

std::optional<TransitionVariant> parseVariant(std::string_view name)
{
    for (TransitionVariant v : kAllVariants)
        if (variantName(v) == name) return v;
    return std::nullopt;
}

glm::quat bezier(const glm::quat b[4], float u)
{
    const glm::quat p01 = slerpDirected(b[0], b[1], u), p12 = slerpDirected(b[1], b[2], u),
                    p23 = slerpDirected(b[2], b[3], u);
    return slerpDirected(slerpDirected(p01, p12, u), slerpDirected(p12, p23, u), u);
}

glm::vec3 bezier(const glm::vec3 b[4], float u)
{
    const float v = 1 - u;
    return (v * v * v) * b[0] + (3 * v * v * u) * b[1] + (3 * v * u * u) * b[2] +
           (u * u * u) * b[3];
}

float rotationChannelDuration(const glm::quat &from, const glm::vec3 &fromVelocity,
                              const glm::quat &to, const glm::vec3 &toVelocity, float rate)
{
    // Control points for a unit duration: b1 = b0 turned by a third of the velocity, b2 = b3
    // turned back by a third of its velocity (5.6, 5.7 with d_max = 1).
    // The first and last legs of the control polygon are the turns by a third of each
    // velocity: their angles are the velocities' lengths over 3 (as arcs, at most pi).
    auto arc = [](float angle) {
        if (angle > 2 * float(M_PI)) angle = std::fmod(angle, 2 * float(M_PI));
        return std::min(angle, 2 * float(M_PI) - angle);
    };
    const glm::quat b0 = from, b3 = alignTo(from, to);
    const glm::quat b1 = b0 * rotationVector(fromVelocity / 3.0f);
    const glm::quat b2 = b3 * rotationVector(-toVelocity / 3.0f);
    const float polygon = arc(glm::length(fromVelocity) / 3) + angleBetweenFast(b1, b2) +
                          arc(glm::length(toVelocity) / 3);
    const float chord = angleBetweenFast(b0, b3);
    return (polygon + chord) / 2 * rate;
}

float translationChannelDuration(const glm::vec3 &from, const glm::vec3 &fromVelocity,
                                 const glm::vec3 &to, const glm::vec3 &toVelocity, float rate)
{
    const glm::vec3 b1 = from + fromVelocity / 3.0f, b2 = to - toVelocity / 3.0f;
    const float polygon = glm::length(b1 - from) + glm::length(b2 - b1) + glm::length(to - b2);
    return (polygon + glm::length(to - from)) / 2 * rate;
}

namespace {

bool constantVariant(TransitionVariant v)
{
    return v == TransitionVariant::C0 || v == TransitionVariant::C1 ||
           v == TransitionVariant::LinearFade || v == TransitionVariant::Inertialization;
}

constexpr float kStill = 1e-5f; // below this a channel neither moves nor has velocity

/// Each control point in the hemisphere of the one before it: the de Casteljau slerps then
/// follow the short arcs between neighbours without ever flipping sign.
void alignChain(glm::quat b[4])
{
    for (int k = 1; k < 4; ++k)
        b[k] = alignTo(b[k - 1], b[k]);
}

/// Up to this turn of a control point away from its junction (axis times angle) the
/// quaternion de Casteljau curve of 5.8 leaves with the junction's velocity. Beyond about
/// half a turn the slerps between control points take the short way round and reverse
/// it; a fast joint in a long transition gets there (a 20 rad/s forearm in a 0.5 s
/// transition turns its control point by 3.3 rad). Such a channel is built in the tangent
/// space of L(t) instead (see RotationCurve::tangent), which has no bound.
constexpr float kMaxControlTurn = 0.9f * float(M_PI);
/// The bound of such a channel's offset from L(t), radians.
constexpr float kMaxOffset = 1.5f;

/// Bollo's quintic offset decay, x(0) = x0, x'(0) = v0, x(t1) = x'(t1) = x''(t1) = 0.
float inertialOffset(float x0, float v0, float t1, float t)
{
    if (t >= t1) return 0;
    const float t12 = t1 * t1;
    const float a0 = (-8 * v0 * t1 - 20 * x0) / t12;
    const float A = -(a0 * t12 + 6 * v0 * t1 + 12 * x0) / (2 * t12 * t12 * t1);
    const float B = (3 * a0 * t12 + 16 * v0 * t1 + 30 * x0) / (2 * t12 * t12);
    const float C = -(3 * a0 * t12 + 12 * v0 * t1 + 20 * x0) / (2 * t12 * t1);
    return (((((A * t + B) * t + C) * t + a0 / 2) * t + v0) * t) + x0;
}

float inertialTime(float x0, float v0, float duration)
{
    float t1 = duration;
    if (v0 < 0 && x0 > 0) t1 = std::min(t1, -5 * x0 / v0); // no overshoot (Bollo)
    return std::max(t1, 1e-3f);
}

} // namespace

Transition Transition::generate(const Skeleton &skeleton, const Configuration &start,
                                const Configuration &end, const TransitionSettings &settings)
{
    Transition tr;
    tr.m_variant = settings.variant;
    tr.m_start = start;
    tr.m_end = end;
    const bool weighLength =
        settings.variant == TransitionVariant::C1AL || settings.variant == TransitionVariant::C1ALS;
    const int n = skeleton.size();
    tr.m_rotations.reserve(size_t(n));
    auto moving = [](const glm::vec3 &v) { return glm::dot(v, v) > kStill * kStill; };
    for (int j = 0; j < n; ++j) {
        const size_t i = size_t(j);
        const glm::quat &qs = start.pose.rotations[i], &qe = end.pose.rotations[i];
        const glm::vec3 &ws = start.velocity.angular[i], &we = end.velocity.angular[i];
        // sin(angle / 2) of the relative rotation, cheaper than the angle itself.
        const glm::quat rel = glm::conjugate(qs) * qe;
        if (rel.x * rel.x + rel.y * rel.y + rel.z * rel.z > 0.25f * kStill * kStill || moving(ws) ||
            moving(we)) {
            RotationCurve c;
            c.joint = j;
            c.d = rotationChannelDuration(qs, ws, qe, we, settings.rotationRate);
            if (weighLength) c.d = std::sqrt(c.d * skeleton[j].length) * settings.lengthRate;
            tr.m_rotations.push_back(c);
        }
        const glm::vec3 &ps = start.pose.translations[i], &pe = end.pose.translations[i];
        const glm::vec3 &vs = start.velocity.linear[i], &ve = end.velocity.linear[i];
        if (moving(pe - ps) || moving(vs) || moving(ve)) {
            TranslationCurve c;
            c.joint = j;
            c.d = translationChannelDuration(ps, vs, pe, ve, settings.translationRate);
            tr.m_translations.push_back(c);
        }
    }
    if (constantVariant(settings.variant)) {
        tr.m_duration = settings.constantDuration;
    } else {
        for (const RotationCurve &c : tr.m_rotations)
            tr.m_longest = std::max(tr.m_longest, c.d);
        for (const TranslationCurve &c : tr.m_translations)
            tr.m_longest = std::max(tr.m_longest, c.d);
        tr.m_duration = std::clamp(tr.m_longest, settings.minDuration,
                                   std::max(settings.minDuration, settings.maxDuration));
    }
    const float scale = std::max(settings.durationScale, 1e-3f);
    tr.m_duration = std::max(tr.m_duration * scale, 1e-3f);
    for (RotationCurve &c : tr.m_rotations) {
        c.d *= scale;
        c.f = std::clamp(c.d / tr.m_duration, 0.0f, 1.0f);
    }
    for (TranslationCurve &c : tr.m_translations) {
        c.d *= scale;
        c.f = std::clamp(c.d / tr.m_duration, 0.0f, 1.0f);
    }
    tr.fit();
    return tr;
}

void Transition::retarget(const Configuration &end)
{
    if (targetPlays()) return; // the baselines follow the live target anyway
    m_end = end;
    fit();
}

void Transition::fit()
{
    const float D = m_duration;
    for (RotationCurve &c : m_rotations) {
        const size_t i = size_t(c.joint);
        const glm::quat qs = m_start.pose.rotations[i];
        const glm::quat qe = alignTo(qs, m_end.pose.rotations[i]);
        const glm::vec3 ws = m_start.velocity.angular[i], we = m_end.velocity.angular[i];
        c.b[0] = qs;
        c.b[3] = qe;
        if (m_variant == TransitionVariant::C0) {
            c.b[1] = qs;
            c.b[2] = qe;
        } else {
            c.b[1] = qs * rotationVector(ws * (D / 3));
            c.b[2] = qe * rotationVector(-we * (D / 3));
        }
        const float turn = std::max(glm::length(ws), glm::length(we)) * (D / 3);
        c.tangent = m_variant != TransitionVariant::C0 && m_variant != TransitionVariant::C1ALS &&
                    turn > kMaxControlTurn;
        if (c.tangent) {
            // The cubic Bezier of 5.6, 5.7 written as an offset from L in its tangent space:
            // for values in a vector space b(u) = L(u) + Bezier(0, (C_S^1 d - dL) / 3,
            // -(C_E^1 d - dL) / 3, 0)(u) exactly; for rotations T(u) = L(u) exp(delta(u)),
            // which has T'(0) = ws D, T'(1) = we D for any turn.
            c.omega = rotationVectorOf(glm::conjugate(qs) * qe);
            c.lead = (ws * D - c.omega) / 3.0f;
            c.trail = -(we * D - c.omega) / 3.0f;
        }
        if (m_variant == TransitionVariant::C1ALS) {
            // L(u) = slerp(qs, qe, u) = qs exp(u omega / 2): constant body-frame velocity
            // omega per unit of normalized time. The offsets' inner control points make
            // T'(0) = ws D and T'(1) = we D (5.9, 5.10 with F over the fraction f).
            c.omega = rotationVectorOfFast(glm::conjugate(qs) * qe);
            c.lead = (ws * D - c.omega) * (c.f / 3);
            c.trail = -(we * D - c.omega) * (c.f / 3);
        }
        alignChain(c.b);
        for (int k = 0; k < 3; ++k)
            c.legs[k] = SlerpCoefficients::of(c.b[k], c.b[k + 1]);
        if (m_variant == TransitionVariant::Inertialization) {
            // Offset of the source from the target, in the target's frame, and its rate of
            // change from both junction velocities (one-sided difference over h).
            constexpr float h = 1e-3f;
            const glm::vec3 offset = rotationVectorOf(glm::inverse(qe) * qs);
            const glm::quat before =
                glm::inverse(qe * rotationVector(-we * h)) * (qs * rotationVector(-ws * h));
            c.x0 = glm::length(offset);
            if (c.x0 > 1e-6f) {
                c.axis = offset / c.x0;
                c.v0 = (c.x0 - glm::dot(rotationVectorOf(before), c.axis)) / h;
            } else {
                const glm::vec3 dv = ws - we;
                c.v0 = glm::length(dv);
                c.axis = c.v0 > 1e-6f ? dv / c.v0 : glm::vec3(1, 0, 0);
                c.x0 = 0;
            }
            c.t1 = inertialTime(c.x0, c.v0, D);
        }
    }
    for (TranslationCurve &c : m_translations) {
        const size_t i = size_t(c.joint);
        const glm::vec3 ps = m_start.pose.translations[i], pe = m_end.pose.translations[i];
        const glm::vec3 vs = m_start.velocity.linear[i], ve = m_end.velocity.linear[i];
        c.b[0] = ps;
        c.b[3] = pe;
        c.b[1] = m_variant == TransitionVariant::C0 ? ps : ps + vs * (D / 3);
        c.b[2] = m_variant == TransitionVariant::C0 ? pe : pe - ve * (D / 3);
        if (m_variant == TransitionVariant::C1ALS) {
            const glm::vec3 slope = pe - ps; // L'(u)
            const float f = c.f, di = f * D;
            const glm::vec3 lf = ps + slope * f, l1f = ps + slope * (1 - f);
            c.tr0[0] = ps;
            c.tr0[1] = ps + vs * (di / 3);
            c.tr0[2] = lf - slope * (f / 3);
            c.tr0[3] = lf;
            c.tr1[0] = l1f;
            c.tr1[1] = l1f + slope * (f / 3);
            c.tr1[2] = pe - ve * (di / 3);
            c.tr1[3] = pe;
        }
        if (m_variant == TransitionVariant::Inertialization) {
            const glm::vec3 offset = ps - pe;
            c.x0 = glm::length(offset);
            if (c.x0 > 1e-7f) {
                c.axis = offset / c.x0;
                c.v0 = glm::dot(vs - ve, c.axis);
            } else {
                const glm::vec3 dv = vs - ve;
                c.v0 = glm::length(dv);
                c.axis = c.v0 > 1e-7f ? dv / c.v0 : glm::vec3(1, 0, 0);
            }
            c.t1 = inertialTime(c.x0, c.v0, D);
        }
    }
}

namespace {

/// C1, C1A, C1AL beyond kMaxControlTurn: T(u) = L(u) exp(delta(u)), delta the Bezier
/// (0, lead, trail, 0).
glm::quat tangentCurve(const RotationCurve &c, float u)
{
    const float v = 1 - u;
    glm::vec3 offset = (3 * v * u) * (v * c.lead + u * c.trail);
    // The offset is bounded smoothly by kMaxOffset (radially, R tanh(|x| / R)): it is
    // the identity to second order at zero, where the junctions are, so the curve still
    // leaves and arrives with the junction velocities, but a fast joint in a long
    // transition no longer spins round and round between them.
    const float n = glm::length(offset);
    if (n > 1e-6f) offset *= kMaxOffset * std::tanh(n / kMaxOffset) / n;
    return c.b[0] * rotationVector(c.omega * u) * rotationVector(offset);
}

/// C1ALS: T(u) = L(u) exp((1 - u) delta_0(u) + u delta_1(u)) for one rotation channel.
glm::quat compound(const RotationCurve &c, float u)
{
    const glm::quat l = c.b[0] * rotationVector(c.omega * u);
    if (c.f < 1e-4f) return l;
    glm::vec3 offset(0.0f);
    if (u < c.f) { // delta_0: Bezier (0, lead, 0, 0) over [0, f]
        const float s = u / c.f;
        offset += (1 - u) * (3 * (1 - s) * (1 - s) * s) * c.lead;
    }
    if (u > 1 - c.f) { // delta_1: Bezier (0, 0, trail, 0) over [1 - f, 1]
        const float s = (u - 1 + c.f) / c.f;
        offset += u * (3 * (1 - s) * s * s) * c.trail;
    }
    return l * rotationVector(offset);
}

glm::vec3 compound(const TranslationCurve &c, float u)
{
    const glm::vec3 l = c.b[0] + (c.b[3] - c.b[0]) * u;
    if (c.f < 1e-4f) return l;
    const glm::vec3 a = u < c.f ? bezier(c.tr0, u / c.f) : l;
    const glm::vec3 b = u < 1 - c.f ? l : bezier(c.tr1, (u - 1 + c.f) / c.f);
    return (1 - u) * a + u * b;
}

} // namespace

void Transition::evaluate(float t, Pose &out) const
{
    out.rotations = m_end.pose.rotations;
    out.translations = m_end.pose.translations;
    const float u = std::clamp(t / m_duration, 0.0f, 1.0f);
    if (m_variant == TransitionVariant::C1ALS) {
        for (const RotationCurve &c : m_rotations)
            out.rotations[size_t(c.joint)] = compound(c, u);
        for (const TranslationCurve &c : m_translations)
            out.translations[size_t(c.joint)] = compound(c, u);
        return;
    }
    for (const RotationCurve &c : m_rotations) {
        if (c.tangent) [[unlikely]] {
            out.rotations[size_t(c.joint)] = tangentCurve(c, u);
            continue;
        }
        // De Casteljau (5.8) with the first level's coefficients computed at fit time.
        const glm::quat p01 = slerpFast(c.b[0], c.b[1], c.legs[0], u),
                        p12 = slerpFast(c.b[1], c.b[2], c.legs[1], u),
                        p23 = slerpFast(c.b[2], c.b[3], c.legs[2], u);
        out.rotations[size_t(c.joint)] =
            slerpDirected(slerpDirected(p01, p12, u), slerpDirected(p12, p23, u), u);
    }
    for (const TranslationCurve &c : m_translations)
        out.translations[size_t(c.joint)] = bezier(c.b, u);
}

void Transition::evaluate(float t, const Pose *source, const Pose &target, Pose &out) const
{
    if (!targetPlays()) {
        evaluate(t, out);
        return;
    }
    out.rotations = target.rotations;
    out.translations = target.translations;
    if (m_variant == TransitionVariant::LinearFade) {
        const float u = std::clamp(t / m_duration, 0.0f, 1.0f);
        const Pose &s = source ? *source : m_start.pose;
        for (int j = 0; j < out.size(); ++j) {
            const size_t i = size_t(j);
            out.rotations[i] = slerpFast(s.rotations[i], target.rotations[i], u);
            out.translations[i] =
                s.translations[i] + (target.translations[i] - s.translations[i]) * u;
        }
        return;
    }
    for (const RotationCurve &c : m_rotations) {
        const float x = inertialOffset(c.x0, c.v0, c.t1, t);
        out.rotations[size_t(c.joint)] =
            target.rotations[size_t(c.joint)] * rotationVector(c.axis * x);
    }
    for (const TranslationCurve &c : m_translations)
        out.translations[size_t(c.joint)] += c.axis * inertialOffset(c.x0, c.v0, c.t1, t);
}

} // namespace mpml3d::anim
