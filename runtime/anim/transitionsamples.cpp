#include "transitionsamples.h"

#include "quat.h"

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

namespace {

int variantIndex(TransitionVariant v)
{
    for (size_t i = 0; i < std::size(kAllVariants); ++i)
        if (kAllVariants[i] == v) return int(i);
    return 0;
}

Configuration restConfiguration(const Pose &rest)
{
    return {rest, PoseVelocity::zero(rest.size())};
}

} // namespace

TransitionStudy::TransitionStudy(const Skeleton &skeleton, const Pose &rest, TransitionCase c)
    : m_skeleton(skeleton), m_rest(rest), m_case(std::move(c))
{
    if (m_case.from) {
        m_from = GestureState(m_case.from, m_rest);
        if (!m_case.fromAdverbs.empty()) m_from.setAdverbs(m_case.fromAdverbs);
        m_from.seek(m_case.cut);
        m_case.cut = m_from.time();
        m_start = m_from.configuration(true);
    } else {
        m_start = restConfiguration(m_rest);
    }
    if (m_case.to) {
        m_to = GestureState(m_case.to, m_rest);
        if (!m_case.toAdverbs.empty()) m_to.setAdverbs(m_case.toAdverbs);
        const int keys = m_case.to->keytimeCount();
        const int key =
            m_case.toKey >= 0 && m_case.toKey < keys ? m_case.toKey : m_case.to->performBeginKey();
        m_to.seekKey(key);
        m_toTime = m_to.time();
        m_end = m_to.configuration(false);
    } else {
        m_end = restConfiguration(m_rest);
    }
    if (m_case.played) {
        m_start = m_case.played->start();
        m_end = m_case.played->end();
    }
    for (TransitionVariant v : kAllVariants) {
        if (m_case.played && m_case.played->variant() == v) {
            m_transitions.push_back(*m_case.played);
            continue;
        }
        TransitionSettings s = m_case.settings;
        s.variant = v;
        m_transitions.push_back(Transition::generate(m_skeleton, m_start, m_end, s));
    }
    m_source = m_target = m_rest;
}

const Transition &TransitionStudy::transition(TransitionVariant variant) const
{
    return m_transitions[size_t(variantIndex(variant))];
}

float TransitionStudy::predecessorSpan() const
{
    return m_case.from ? m_case.cut : 1e6f;
}

void TransitionStudy::predecessor(float t, Pose &out) const
{
    if (!m_case.from) {
        out = m_rest;
        return;
    }
    if (out.size() != m_rest.size()) out = m_rest;
    m_from.evaluateAt(std::clamp(m_case.cut + t, 0.0f, m_from.duration()), out);
}

void TransitionStudy::successor(float t, Pose &out) const
{
    if (!m_case.to) {
        out = m_rest;
        return;
    }
    if (out.size() != m_rest.size()) out = m_rest;
    m_to.evaluateAt(std::clamp(m_toTime + t, 0.0f, m_to.duration()), out);
}

void TransitionStudy::evaluate(TransitionVariant variant, float t, Pose &out) const
{
    const Transition &tr = transition(variant);
    const float d = tr.duration();
    if (t < 0) {
        predecessor(t, out);
        return;
    }
    if (!tr.targetPlays()) {
        if (t <= d)
            tr.evaluate(t, out);
        else
            successor(t - d, out);
        return;
    }
    // The baselines: the successor plays from the cut on; LinearFade fades the predecessor,
    // which plays on, out.
    if (t > d) {
        successor(t, out);
        return;
    }
    successor(t, m_target);
    const Pose *source = nullptr;
    if (tr.sourcePlays() && m_case.from) {
        predecessor(t, m_source);
        source = &m_source;
    }
    if (out.size() != m_rest.size()) out = m_rest;
    tr.evaluate(t, source, m_target, out);
}

std::vector<VariantSamples> sampleTransition(const TransitionStudy &study,
                                             std::span<const TransitionVariant> variants,
                                             const SampleOptions &options)
{
    std::vector<VariantSamples> result;
    const double rate = std::max(options.rate, 1.0);
    const float before = std::clamp(options.before, 0.0f, study.predecessorSpan());
    const float after = std::max(options.after, 0.0f);
    const int joints = study.skeleton().size();
    Pose pose = study.rest();
    for (TransitionVariant v : variants) {
        VariantSamples s;
        s.variant = v;
        s.duration = study.transition(v).duration();
        s.joints = joints;
        // Each piece on its own uniform grid that hits both of its ends.
        auto piece = [&](float t0, float t1) {
            const int n = std::max(1, int(std::ceil(double(t1 - t0) * rate - 1e-6)));
            for (int k = 0; k <= n; ++k)
                s.times.push_back(k == n ? t1 : t0 + (t1 - t0) * float(k) / float(n));
        };
        if (before > 0) piece(-before, 0);
        s.transitionBegin = s.count();
        piece(0, s.duration);
        s.successorBegin = s.count();
        if (after > 0) piece(s.duration, s.duration + after);
        const size_t n = s.times.size();
        s.rotations.resize(size_t(joints) * n);
        s.translations.resize(size_t(joints) * n);
        for (size_t k = 0; k < n; ++k) {
            const float t = s.times[k];
            const int p = s.piece(int(k));
            // Junction samples come from their own piece: the predecessor's last one is
            // the cut, the successor's first one the successor at d.
            if (p == 0)
                study.predecessor(t, pose);
            else if (p == 2)
                study.successor(study.transition(v).targetPlays() ? t : t - s.duration, pose);
            else
                study.evaluate(v, t, pose);
            for (int j = 0; j < joints; ++j) {
                const size_t i = size_t(j) * n + k;
                glm::quat q = pose.rotations[size_t(j)];
                if (k > 0) q = alignTo(s.rotations[i - 1], q);
                s.rotations[i] = q;
                s.translations[i] = pose.translations[size_t(j)];
            }
        }
        result.push_back(std::move(s));
    }
    return result;
}

std::string_view quantityName(CurveQuantity q)
{
    static constexpr std::string_view names[] = {
        "qw",           "qx",      "qy", "qz", "euler x", "euler y", "euler z",
        "angle (rest)", "|omega|", "x",  "y",  "z",       "|v|"};
    return names[size_t(q)];
}

bool isRotationQuantity(CurveQuantity q)
{
    return q <= CurveQuantity::AngularSpeed;
}

namespace {

/// XYZ Euler angles (radians) of q: R = Rx(x) Ry(y) Rz(z).
glm::vec3 eulerXYZ(const glm::quat &q)
{
    const glm::mat3 m = glm::mat3_cast(q);
    // Column-major: m[c][r]. For R = Rx Ry Rz: R[0][2] = sin(y) (row 0, column 2).
    const float sy = std::clamp(m[2][0], -1.0f, 1.0f);
    const float y = std::asin(sy);
    float x, z;
    if (std::abs(sy) < 0.99999f) {
        x = std::atan2(-m[2][1], m[2][2]);
        z = std::atan2(-m[1][0], m[0][0]);
    } else { // gimbal lock: x and z turn about the same axis
        x = std::atan2(m[1][2], m[1][1]);
        z = 0;
    }
    return {x, y, z};
}

float wrapNear(float a, float reference)
{
    constexpr float turn = 2 * float(M_PI);
    return a + turn * std::round((reference - a) / turn);
}

glm::vec3 nearest(const glm::vec3 &e, const glm::vec3 &previous)
{
    return {wrapNear(e.x, previous.x), wrapNear(e.y, previous.y), wrapNear(e.z, previous.z)};
}

} // namespace

void curveValues(const VariantSamples &s, int joint, CurveQuantity quantity,
                 const glm::quat &restRotation, std::vector<float> &out)
{
    const int n = s.count();
    out.resize(size_t(n));
    auto speed = [&](bool angular) {
        for (int k = 0; k < n; ++k) {
            const int p = s.piece(k);
            const int lo = p == 0 ? 0 : p == 1 ? s.transitionBegin : s.successorBegin;
            const int hi = (p == 0 ? s.transitionBegin : p == 1 ? s.successorBegin : n) - 1;
            const int a = std::max(lo, k - 1), b = std::min(hi, k + 1);
            const float dt = s.times[size_t(b)] - s.times[size_t(a)];
            if (b == a || dt <= 0) {
                out[size_t(k)] = 0;
                continue;
            }
            out[size_t(k)] =
                angular ? glm::degrees(glm::length(
                              angularVelocity(s.rotation(joint, a), s.rotation(joint, b), dt)))
                        : glm::length(s.translation(joint, b) - s.translation(joint, a)) / dt;
        }
    };
    switch (quantity) {
    case CurveQuantity::QuatW:
    case CurveQuantity::QuatX:
    case CurveQuantity::QuatY:
    case CurveQuantity::QuatZ: {
        const int c = int(quantity) - int(CurveQuantity::QuatW);
        for (int k = 0; k < n; ++k) {
            const glm::quat &q = s.rotation(joint, k);
            out[size_t(k)] = c == 0 ? q.w : c == 1 ? q.x : c == 2 ? q.y : q.z;
        }
        return;
    }
    case CurveQuantity::EulerX:
    case CurveQuantity::EulerY:
    case CurveQuantity::EulerZ: {
        const int c = int(quantity) - int(CurveQuantity::EulerX);
        glm::vec3 previous(0.0f);
        for (int k = 0; k < n; ++k) {
            const glm::vec3 e = eulerXYZ(s.rotation(joint, k));
            glm::vec3 pick = e;
            if (k > 0) {
                // The other triple of the same rotation: (x + pi, pi - y, z + pi).
                const glm::vec3 a = nearest(e, previous);
                const glm::vec3 b =
                    nearest({e.x + float(M_PI), float(M_PI) - e.y, e.z + float(M_PI)}, previous);
                pick = glm::length(a - previous) <= glm::length(b - previous) ? a : b;
            }
            previous = pick;
            out[size_t(k)] = glm::degrees(pick[c]);
        }
        return;
    }
    case CurveQuantity::AngleFromRest:
        for (int k = 0; k < n; ++k)
            out[size_t(k)] = glm::degrees(angleBetween(s.rotation(joint, k), restRotation));
        return;
    case CurveQuantity::AngularSpeed:
        speed(true);
        return;
    case CurveQuantity::TranslationX:
    case CurveQuantity::TranslationY:
    case CurveQuantity::TranslationZ: {
        const int c = int(quantity) - int(CurveQuantity::TranslationX);
        for (int k = 0; k < n; ++k)
            out[size_t(k)] = s.translation(joint, k)[c];
        return;
    }
    case CurveQuantity::LinearSpeed:
        speed(false);
        return;
    }
}

} // namespace mpml3d::anim
