#include "transitionmetrics.h"

#include "inspect.h"
#include "quat.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

float distanceFromArc(const glm::quat &q, const glm::quat &a, const glm::quat &b)
{
    // In a's frame the arc is p(s) = (cos s, n sin s) for s in [0, theta / 2], and
    // dot(p(s), r) = R cos(s - phi): the nearest point is at s = phi (mod pi) or an end.
    // The angle comes from the part of r off the nearest point p, not from acos of their
    // dot product, which rounds to a few hundredths of a degree near zero.
    const glm::quat r = glm::conjugate(a) * q;
    const glm::vec3 omega = rotationVectorOf(glm::conjugate(a) * alignTo(a, b));
    const double theta = glm::length(omega);
    const glm::dvec3 n = theta > 1e-9 ? glm::dvec3(omega) / theta : glm::dvec3(0.0);
    const glm::dvec3 rv(r.x, r.y, r.z);
    const double rw = r.w, k = glm::dot(n, rv);
    const double half = theta / 2;
    auto dotAt = [&](double s) { return std::abs(rw * std::cos(s) + k * std::sin(s)); };
    double best = 0, at = 0;
    auto consider = [&](double s) {
        if (const double x = dotAt(s); x > best) {
            best = x;
            at = s;
        }
    };
    consider(0);
    consider(half);
    const double phi = std::atan2(k, rw);
    for (int m = -2; m <= 2; ++m) {
        const double s = phi + m * M_PI;
        if (s > 0 && s < half) consider(s);
    }
    const double pw = std::cos(at), dot = rw * pw + k * std::sin(at);
    const glm::dvec3 pv = n * std::sin(at);
    const double ow = rw - dot * pw;
    const glm::dvec3 ov = rv - dot * pv;
    return float(2 * std::atan2(std::sqrt(ow * ow + glm::dot(ov, ov)), std::abs(dot)));
}

float distanceFromSegment(const glm::vec3 &p, const glm::vec3 &a, const glm::vec3 &b)
{
    const glm::vec3 ab = b - a;
    const float len2 = glm::dot(ab, ab);
    const float u = len2 > 0 ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
    return glm::length(p - (a + ab * u));
}

std::vector<ChannelMetrics> transitionMetrics(const TransitionStudy &study,
                                              std::span<const TransitionVariant> variants,
                                              const MetricsOptions &options)
{
    const int joints = study.skeleton().size();
    // The channels to report: those with a curve in some variant.
    std::vector<char> rotates(size_t(joints), 0), translates(size_t(joints), 0);
    for (TransitionVariant v : kAllVariants) {
        for (const RotationCurve &c : study.transition(v).rotationCurves())
            rotates[size_t(c.joint)] = 1;
        for (const TranslationCurve &c : study.transition(v).translationCurves())
            translates[size_t(c.joint)] = 1;
    }
    constexpr float h = 1e-4f;
    const int steps = std::max(options.steps, 2);
    Pose p0 = study.rest(), p1 = study.rest(), pe = study.rest(), pa = study.rest(),
         pb = study.rest(), pose = study.rest();
    std::vector<ChannelMetrics> out;
    for (TransitionVariant v : variants) {
        const Transition &tr = study.transition(v);
        const float d = tr.duration();
        // J_S: the predecessor arriving, the variant leaving.
        study.predecessor(-h, pa);
        study.predecessor(0, pb);
        study.evaluate(v, 0, p0);
        study.evaluate(v, h, p1);
        // J_E: the variant arriving, the successor leaving (the baselines' successor has
        // been playing since the cut).
        const float after = tr.targetPlays() ? d : 0;
        Pose q0 = study.rest(), q1 = study.rest(), s0 = study.rest(), s1 = study.rest();
        study.evaluate(v, d - h, q0);
        study.evaluate(v, d, q1);
        study.successor(after, s0);
        study.successor(after + h, s1);
        pe = s0; // the value at J_E: the band's far end
        std::vector<ChannelMetrics> rows;
        auto base = [&](int j, bool translation) {
            ChannelMetrics m;
            m.joint = j;
            m.translation = translation;
            m.variant = v;
            m.duration = d;
            return m;
        };
        for (int j = 0; j < joints; ++j) {
            const size_t i = size_t(j);
            if (rotates[i]) {
                ChannelMetrics m = base(j, false);
                for (const RotationCurve &c : tr.rotationCurves())
                    if (c.joint == j) m.channelDuration = c.d;
                m.gap = angleBetween(pb.rotations[i], pe.rotations[i]);
                const glm::vec3 before = angularVelocity(pa.rotations[i], pb.rotations[i], h);
                const glm::vec3 leave = angularVelocity(p0.rotations[i], p1.rotations[i], h);
                m.jumpStart = glm::length(leave - before);
                const glm::vec3 arrive = angularVelocity(q0.rotations[i], q1.rotations[i], h);
                const glm::vec3 next = angularVelocity(s0.rotations[i], s1.rotations[i], h);
                m.jumpEnd = glm::length(next - arrive);
                rows.push_back(m);
            }
        }
        for (int j = 0; j < joints; ++j) {
            const size_t i = size_t(j);
            if (translates[i]) {
                ChannelMetrics m = base(j, true);
                for (const TranslationCurve &c : tr.translationCurves())
                    if (c.joint == j) m.channelDuration = c.d;
                m.gap = glm::length(pe.translations[i] - pb.translations[i]);
                const glm::vec3 before = (pb.translations[i] - pa.translations[i]) / h;
                const glm::vec3 leave = (p1.translations[i] - p0.translations[i]) / h;
                m.jumpStart = glm::length(leave - before);
                const glm::vec3 arrive = (q1.translations[i] - q0.translations[i]) / h;
                const glm::vec3 next = (s1.translations[i] - s0.translations[i]) / h;
                m.jumpEnd = glm::length(next - arrive);
                rows.push_back(m);
            }
        }
        for (int k = 0; k <= steps; ++k) {
            const float t = d * float(k) / float(steps);
            study.evaluate(v, t, pose);
            for (ChannelMetrics &m : rows) {
                const size_t i = size_t(m.joint);
                const float x =
                    m.translation
                        ? distanceFromSegment(pose.translations[i], pb.translations[i],
                                              pe.translations[i])
                        : distanceFromArc(pose.rotations[i], pb.rotations[i], pe.rotations[i]);
                if (x > m.overshoot) {
                    m.overshoot = x;
                    m.overshootTime = t;
                }
            }
        }
        for (ChannelMetrics &m : rows) {
            m.overshootPercent = m.gap >= 1e-4f ? m.overshoot / m.gap * 100 : -1;
            out.push_back(m);
        }
    }
    return out;
}

std::string metricsTable(const Skeleton &skeleton, const std::vector<ChannelMetrics> &metrics)
{
    std::string s = "joint\tchannel\tvariant\td_i(s)\td_max(s)\tgap(deg|mm)\tovershoot(deg|mm)"
                    "\tovershoot(%gap)\tjump_JS(rad/s|m/s)\tjump_JE(rad/s|m/s)\n";
    for (const ChannelMetrics &m : metrics) {
        const double unit = m.translation ? 1000.0 : 180.0 / M_PI;
        s += skeleton[m.joint].name + "\t" + (m.translation ? "translation" : "rotation") + "\t" +
             std::string(variantName(m.variant)) + "\t" + formatNumber(m.channelDuration) + "\t" +
             formatNumber(m.duration) + "\t" + formatNumber(m.gap * unit) + "\t" +
             formatNumber(m.overshoot * unit) + "\t" +
             (m.overshootPercent < 0 ? std::string("-") : formatNumber(m.overshootPercent)) + "\t" +
             formatNumber(m.jumpStart) + "\t" + formatNumber(m.jumpEnd) + "\n";
    }
    return s;
}

} // namespace mpml3d::anim
