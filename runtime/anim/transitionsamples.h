#pragma once

// Numeric samples of a transition for tools (the curve plots, `mpml3d anim transition
// --metrics`, tests): the predecessor's motion before the cut, the transition, the
// successor's motion after it, per joint and per variant, the baselines played as they play.

#include "transition.h"
#include "verb.h"

#include <memory>
#include <optional>
#include <span>
#include <vector>

namespace mpml3d::anim {

/// What a transition study shows: a predecessor cut at a time, then a successor (or rest).
struct TransitionCase
{
    std::shared_ptr<const Verb> from; ///< the predecessor; null: the rest pose
    std::vector<float> fromAdverbs;   ///< in the adverbs' units; missing values take defaults
    float cut = 0;                    ///< the predecessor's blended time at the cut (seconds)
    std::shared_ptr<const Verb> to;   ///< the successor; null: the rest pose
    std::vector<float> toAdverbs;
    int toKey = -1; ///< the successor's keytime the transition arrives at; -1: its performing
                    ///< phase's begin (as GestureChannel queues and interrupts)
    TransitionSettings settings; ///< every setting but the variant
    /// A transition as it played (captured from a player): the study's transition of its
    /// variant is this one, not one generated anew; the other variants are generated from
    /// its junction configurations.
    std::optional<Transition> played;
};

/// The motion of a TransitionCase under each variant, over time measured from the cut:
/// t < 0 the predecessor (at cut + t), [0, d] the transition (d = that variant's d_max),
/// t > d the successor. The Bezier variants wait at the successor's keytime during the
/// transition (the successor plays from there at t = d); the baselines play as
/// GestureChannel plays them: the successor from its keytime at t = 0 and, for LinearFade,
/// the predecessor on past the cut, faded out.
///
/// Not thread-safe (the gesture states it evaluates keep cursors).
class TransitionStudy
{
public:
    TransitionStudy(const Skeleton &skeleton, const Pose &rest, TransitionCase c);

    const Skeleton &skeleton() const { return m_skeleton; }
    const Pose &rest() const { return m_rest; }
    const TransitionCase &transitionCase() const { return m_case; }
    /// C_S (arriving velocity) and C_E (leaving velocity), as every variant starts from
    /// and arrives at.
    const Configuration &start() const { return m_start; }
    const Configuration &end() const { return m_end; }
    /// The transition of a variant (the played one for a captured case's variant).
    const Transition &transition(TransitionVariant variant) const;
    /// How far back the predecessor can be shown (its cut time; unbounded for rest).
    float predecessorSpan() const;

    /// The pose at time t (seconds from the cut) of the motion with `variant`. `out` is
    /// resized to the skeleton.
    void evaluate(TransitionVariant variant, float t, Pose &out) const;

    /// The predecessor at cut + t and the successor at time `t` after its keytime (rest
    /// pose for none); t is clamped to the gesture.
    void predecessor(float t, Pose &out) const;
    void successor(float t, Pose &out) const;

private:
    Skeleton m_skeleton;
    Pose m_rest;
    TransitionCase m_case;
    mutable GestureState m_from, m_to;
    float m_toTime = 0; ///< the successor's blended time at its keytime
    Configuration m_start, m_end;
    std::vector<Transition> m_transitions; ///< by variant, kAllVariants' order
    mutable Pose m_source, m_target;
};

/// The sample grid: `rate` samples per second, `before` seconds of the predecessor (at most
/// its span), `after` seconds of the successor after the transition.
struct SampleOptions
{
    double rate = 200;
    float before = 0.5f;
    float after = 0.5f;
};

/// One variant's samples. The times are ascending with the junctions sampled twice: the
/// predecessor's piece ends at t = 0, the transition's runs from 0 to d, the successor's
/// starts at d, so a velocity jump at a junction shows as a step between pieces.
/// Rotations are sign-continuous along time (each aligned to the sample before it).
struct VariantSamples
{
    TransitionVariant variant = TransitionVariant::C1AL;
    float duration = 0;       ///< d_max, seconds
    std::vector<float> times; ///< seconds from the cut
    int transitionBegin = 0;  ///< index of the transition's first sample (t = 0)
    int successorBegin = 0;   ///< index of the successor's first sample (t = d)
    int joints = 0;
    std::vector<glm::quat> rotations;    ///< joint-major: [joint * times.size() + k]
    std::vector<glm::vec3> translations; ///< joint-major

    int count() const { return int(times.size()); }
    const glm::quat &rotation(int joint, int k) const
    {
        return rotations[size_t(joint) * times.size() + size_t(k)];
    }
    const glm::vec3 &translation(int joint, int k) const
    {
        return translations[size_t(joint) * times.size() + size_t(k)];
    }
    /// The piece sample k belongs to: 0 predecessor, 1 transition, 2 successor.
    int piece(int k) const { return k < transitionBegin ? 0 : k < successorBegin ? 1 : 2; }
};

/// Samples each of `variants` of a study.
std::vector<VariantSamples> sampleTransition(const TransitionStudy &study,
                                             std::span<const TransitionVariant> variants,
                                             const SampleOptions &options = {});

/// What a curve shows of a joint.
enum class CurveQuantity {
    QuatW,
    QuatX,
    QuatY,
    QuatZ,
    EulerX, ///< degrees, XYZ order, filtered (see curveValues)
    EulerY,
    EulerZ,
    AngleFromRest, ///< degrees between the rotation and the joint's rest rotation
    AngularSpeed,  ///< degrees per second (body frame), differences within each piece
    TranslationX,  ///< metres
    TranslationY,
    TranslationZ,
    LinearSpeed, ///< metres per second, differences within each piece
};
inline constexpr int kCurveQuantityCount = 13;
std::string_view quantityName(CurveQuantity q);
bool isRotationQuantity(CurveQuantity q);

/// The values of `quantity` of one joint at every sample (out has count() entries).
/// Euler angles pass a discontinuity filter: of the two equivalent XYZ triples, the one
/// nearest to the sample before is taken, each angle moved by whole turns towards it, so
/// a curve never jumps by 360 degrees or flips at the gimbal's other solution.
/// Speeds use central differences inside each piece and one-sided ones at its ends.
void curveValues(const VariantSamples &samples, int joint, CurveQuantity quantity,
                 const glm::quat &restRotation, std::vector<float> &out);

} // namespace mpml3d::anim
