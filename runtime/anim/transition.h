#pragma once

#include "quat.h"
#include "skeleton.h"

#include <optional>
#include <string_view>
#include <vector>

namespace mpml3d::anim {

/// How a transition curve is made (thesis 5.2.3.4), plus two baselines to compare with.
enum class TransitionVariant {
    C0,              ///< constant duration, flat ends (b1 = b0, b2 = b3): C0 only
    C1,              ///< constant duration, ends fitted to the junction velocities (5.6, 5.7)
    C1A,             ///< as C1, duration d_max = max_i d_i by 5.4
    C1AL,            ///< as C1A, durations weighted by bone length (5.5)
    C1ALS,           ///< durations as C1AL, curves shaped by each joint's own d_i (5.9-5.12)
    LinearFade,      ///< Verbs and Adverbs: both motions play, output faded linearly (5.2.2)
    Inertialization, ///< Bollo (GDC 2018): target plays, the offset decays by a quintic
};

std::string_view variantName(TransitionVariant variant);
std::optional<TransitionVariant> parseVariant(std::string_view name);
inline constexpr TransitionVariant kAllVariants[] = {TransitionVariant::C0,
                                                     TransitionVariant::C1,
                                                     TransitionVariant::C1A,
                                                     TransitionVariant::C1AL,
                                                     TransitionVariant::C1ALS,
                                                     TransitionVariant::LinearFade,
                                                     TransitionVariant::Inertialization};

/// The constants of transition timing. Defaults make an arm swing of about one radian at
/// rest-to-rest speed take roughly half a second.
struct TransitionSettings
{
    TransitionVariant variant = TransitionVariant::C1AL;
    float durationScale = 1.0f;    ///< global scale of every transition's duration
    float constantDuration = 0.4f; ///< C0, C1, LinearFade, Inertialization (seconds)
    float rotationRate = 0.5f;     ///< s_d of eq. 5.4 for rotations, seconds per radian
    float translationRate = 1.5f;  ///< s_d of eq. 5.4 for translations, seconds per metre
    float lengthRate = 1.6f;       ///< s_d^- of eq. 5.5, seconds^(1/2) per metre^(1/2)
    float minDuration = 0.08f;     ///< lower bound of d_max (seconds), before the scale
    float maxDuration = 2.0f;      ///< upper bound of d_max (seconds), before the scale: a
                                   ///< far jump (a root moved metres) does not crawl
};

/// The cubic curve of one joint's rotation or translation between the junctions.
template<class T> struct ChannelCurve
{
    int joint = -1;
    T b[4];      ///< control points b0..b3 (5.6, 5.7, with d_max)
    float d = 0; ///< this channel's own duration d_i (5.4 or 5.5, scaled), seconds
    float f = 1; ///< d_i / d_max (C1ALS)
    // Inertialization: offset axis (or direction), initial offset, velocity and blend time.
    glm::vec3 axis{0.0f};
    float x0 = 0, v0 = 0, t1 = 0;
};

struct RotationCurve : ChannelCurve<glm::quat>
{
    /// Slerp coefficients of the control point pairs (b0 b1, b1 b2, b2 b3).
    SlerpCoefficients legs[3];
    // C1ALS: tr_0 and tr_1 as offsets from L(t) in its tangent space (see Transition):
    // L's body-frame velocity per unit of normalized time, and the inner control points of
    // the two offset curves.
    glm::vec3 omega{0.0f}, lead{0.0f}, trail{0.0f};
    /// C1, C1A, C1AL: the curve is the Bezier of 5.6, 5.7 made in the tangent space of L,
    /// T(u) = L(u) exp(delta(u)) with delta the Bezier (0, lead, trail, 0) (omega, lead and
    /// trail as above, for f = 1), because a control point turns by more than the
    /// quaternion de Casteljau curve (5.8) can follow (see Transition).
    bool tangent = false;
};

struct TranslationCurve : ChannelCurve<glm::vec3>
{
    glm::vec3 tr0[4], tr1[4]; ///< C1ALS: the Bezier parts of tr_0 and tr_1 (5.9, 5.10)
};

/// A transition from one skeleton configuration to another, generated at once for the
/// whole skeleton (one duration d_max for every channel, thesis 5.2.3.2). Rotations are
/// quaternion Bezier curves evaluated by slerp de Casteljau (5.8), translations ordinary
/// cubic Bezier curves. Joints that neither move nor have velocity at either junction get
/// no curve and hold their value.
///
/// C1ALS rotations: the thesis states 5.9-5.12 per degree of freedom. For a rotation the
/// same construction is made in the tangent space of L(t) = slerp(C_S, C_E, t): tr_0 and
/// tr_1 are offsets delta_0, delta_1 from L (cubic Bezier curves in R^3 that leave the
/// junction with its velocity and join L with value and slope over the fraction f_i), and
/// T(t) = L(t) exp((1 - t) delta_0(t) + t delta_1(t)). This is C1 at both junctions and,
/// unlike a blend of two quaternion curves, never flips however far they stray from L.
///
/// C1, C1A, C1AL rotations follow 5.6-5.8 as the thesis states them while every control
/// point turns less than 0.9 pi away from its junction. Beyond that the slerps of 5.8 take
/// the short way between control points and the curve leaves its junction slower than
/// it arrived, or backwards (the thesis does not meet it: its velocities times d_max stay
/// small). Such a channel is made as the same cubic in the tangent space of L(t), where
/// turns have no bound: T(u) = L(u) exp(delta(u)), delta(u) = Bezier(0, (ws d - w) / 3,
/// -(we d - w) / 3, 0), with w the rotation vector from C_S to C_E. For a rotation about
/// one axis, and for translations, that is exactly the curve of 5.6-5.8. Unlike there,
/// the offset is bounded softly (1.5 tanh(|delta| / 1.5) along delta), which keeps C1 at
/// the junctions (where delta is 0) and keeps a fast joint from spinning round.
class Transition
{
public:
    Transition() = default;
    /// `start` is where the motion is now (with its arriving velocity), `end` the first
    /// configuration of what follows (with its leaving velocity).
    static Transition generate(const Skeleton &skeleton, const Configuration &start,
                               const Configuration &end, const TransitionSettings &settings);

    /// Moves the far junction (the target's adverbs changed while the transition runs):
    /// the curves are fitted anew, keeping every duration, so the motion stays continuous.
    void retarget(const Configuration &end);

    TransitionVariant variant() const { return m_variant; }
    /// d_max, seconds (> 0).
    float duration() const { return m_duration; }
    /// The longest d_i before the lower bound and the scale were applied, 0 for the
    /// constant-duration variants.
    float longestChannelDuration() const { return m_longest; }
    /// Whether the target motion plays during the transition (LinearFade,
    /// Inertialization) rather than waiting at the far junction (the Bezier variants).
    bool targetPlays() const
    {
        return m_variant == TransitionVariant::LinearFade ||
               m_variant == TransitionVariant::Inertialization;
    }
    /// Whether the source motion must keep playing (LinearFade).
    bool sourcePlays() const { return m_variant == TransitionVariant::LinearFade; }

    /// The pose at time t in [0, duration()] (clamped) of a Bezier variant.
    void evaluate(float t, Pose &out) const;
    /// The pose at time t for any variant: `source` is the source motion's pose now (used
    /// by LinearFade only), `target` the target motion's pose now (used by the baselines).
    void evaluate(float t, const Pose *source, const Pose &target, Pose &out) const;

    const Configuration &start() const { return m_start; }
    const Configuration &end() const { return m_end; }
    const std::vector<RotationCurve> &rotationCurves() const { return m_rotations; }
    const std::vector<TranslationCurve> &translationCurves() const { return m_translations; }

private:
    void fit();

    TransitionVariant m_variant = TransitionVariant::C1AL;
    float m_duration = 0;
    float m_longest = 0;
    Configuration m_start, m_end;
    std::vector<RotationCurve> m_rotations;
    std::vector<TranslationCurve> m_translations;
};

/// Duration d_i of one rotation channel by eq. 5.4 (before 5.5): the mean of the control
/// polygon's length and its chord, for control points placed for a unit duration, times
/// `rate`. Angles in radians, velocities in rad/s (body frame).
float rotationChannelDuration(const glm::quat &from, const glm::vec3 &fromVelocity,
                              const glm::quat &to, const glm::vec3 &toVelocity, float rate);
float translationChannelDuration(const glm::vec3 &from, const glm::vec3 &fromVelocity,
                                 const glm::vec3 &to, const glm::vec3 &toVelocity, float rate);

/// Quaternion cubic Bezier by slerp de Casteljau (eq. 5.8), u in [0, 1]. The control
/// points are taken with their signs as given (the transition aligns each to the one
/// before it), so the result is a continuous path of quaternions, not only of rotations.
glm::quat bezier(const glm::quat b[4], float u);
glm::vec3 bezier(const glm::vec3 b[4], float u);

} // namespace mpml3d::anim
