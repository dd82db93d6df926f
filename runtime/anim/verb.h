#pragma once

#include "catalog.h"

#include <memory>
#include <span>
#include <string>
#include <vector>

namespace mpml3d::anim {

/// Shepard's inverse distance weights (thesis eq. 5.3) with the directional stage of
/// Shepard's method (1968): for the point p and sample positions D_i at distances d_i,
///   s_i = 1 / d_i,   t_i = sum_{j != i} s_j (1 - cos angle(D_i, p, D_j)) / sum_{j != i} s_j,
///   w_i = s_i^2 (1 + t_i),  normalized to sum 1.
/// A sample that p sits on (d_i < 1e-6) gets weight 1 and all others 0; otherwise the
/// weights are positive and vary continuously with p. `positions` holds `dims` floats per
/// sample, any number of samples; `weights` is resized to the number of samples.
void shepardWeights(std::span<const float> positions, int dims, std::span<const float> p,
                    std::vector<float> &weights);

/// `value` (in the adverb's units) as the engine places it: the fraction of the adverb's
/// range, 0 at min and 1 at max (not clamped). Distances in the adverb space are taken
/// between such values, so that every axis counts alike whatever its units.
float normalizedAdverb(const AdverbDimension &adverb, float value);

/// The point the engine weights for adverb values `values` (the adverbs' own units):
/// each value clamped to its adverb's range, a missing or non-finite one replaced by the
/// adverb's default, then normalized (normalizedAdverb). `out` has one entry per adverb.
void normalizeAdverbs(std::span<const AdverbDimension> adverbs, std::span<const float> values,
                      std::span<float> out);

/// A gesture ready to play (a "verb"): its samples' clips, positions normalized to [0, 1]
/// per adverb range, and the phase table shared by all samples. Immutable once built;
/// the clips belong to the catalog, which must outlive the verb.
class Verb
{
public:
    /// `error` receives why the definition cannot be played (see GestureCatalog::validate).
    static std::shared_ptr<const Verb> build(const GestureCatalog &catalog, int gesture,
                                             std::string *error);

    const GestureDefinition &definition() const { return *m_definition; }
    const std::string &name() const { return m_definition->name; }
    int sampleCount() const { return int(m_clips.size()); }
    const Clip &sample(int i) const { return *m_clips[size_t(i)]; }
    int dimensions() const { return int(m_definition->adverbs.size()); }
    /// The phases (names and flags) of the first sample; all samples share them.
    const std::vector<Phase> &phases() const { return m_clips.front()->phases; }
    /// Number of keytimes per sample (phase boundaries, 0 and the duration).
    int keytimeCount() const { return m_keyCount; }
    /// Keytime k of sample s, seconds.
    float keytime(int s, int k) const { return m_keytimes[size_t(s * m_keyCount + k)]; }
    /// The phase covering keytime segment m (between keytime m and m + 1), -1 for a gap.
    int phaseOfSegment(int m) const { return m_segmentPhase[size_t(m)]; }
    /// Segment index of a phase's begin and end keytime: the phase covers segments
    /// [phaseBeginKey, phaseEndKey).
    int phaseBeginKey(int phase) const { return m_phaseKeys[size_t(phase)].first; }
    int phaseEndKey(int phase) const { return m_phaseKeys[size_t(phase)].second; }
    /// Keytime indices of the performing phase's begin and end.
    int performBeginKey() const { return m_performKeys.first; }
    int performEndKey() const { return m_performKeys.second; }

    /// Weights of the samples for adverb values given in the adverbs' own units (clamped
    /// to their ranges; missing values take the defaults).
    void weights(std::span<const float> adverbs, std::vector<float> &out) const;

private:
    const GestureDefinition *m_definition = nullptr;
    std::vector<const Clip *> m_clips;
    std::vector<float> m_positions; ///< normalized, dims per sample
    std::vector<float> m_keytimes;  ///< m_keyCount per sample
    int m_keyCount = 0;
    std::vector<int> m_segmentPhase;
    std::vector<std::pair<int, int>> m_phaseKeys;
    std::pair<int, int> m_performKeys;
};

/// One performance of a verb: adverbs, the sample weights they give, the blended phase
/// profile and the progress through it. Time advances in "generic time" (thesis eq. 5.2):
/// a keytime segment and the fraction of it, so that the samples stay in phase and a
/// change of adverbs while the gesture plays changes its speed and shape continuously,
/// never making it jump.
class GestureState
{
public:
    GestureState() = default;
    GestureState(std::shared_ptr<const Verb> verb, const Pose &rest);

    const Verb &verb() const { return *m_verb; }
    const std::shared_ptr<const Verb> &verbPtr() const { return m_verb; }
    bool valid() const { return bool(m_verb); }

    /// Adverb values in the adverbs' units; recomputes weights and the blended keytimes.
    void setAdverbs(std::span<const float> adverbs);
    const std::vector<float> &adverbs() const { return m_adverbs; }
    const std::vector<float> &weights() const { return m_weights; }
    /// Blended keytime k (seconds).
    float keytime(int k) const { return m_blendedKeys[size_t(k)]; }
    /// Blended duration.
    float duration() const { return m_blendedKeys.back(); }

    /// The current time on the blended profile, seconds from the gesture's start.
    float time() const;
    /// Segment and fraction of the current time.
    int segment() const { return m_segment; }
    float fraction() const { return m_fraction; }
    /// The phase the gesture is in, -1 in a gap between phases.
    int phase() const { return m_verb->phaseOfSegment(m_segment); }
    /// Moves to keytime k.
    void seekKey(int k);
    /// Moves to time `t` on the blended profile (clamped to [0, duration]).
    void seek(float t);
    /// Advances by `dt` seconds but not past keytime `stopKey`; returns the time not used
    /// (> 0 when it stopped at stopKey).
    float advance(float dt, int stopKey);
    bool atEnd() const { return m_segment >= m_verb->keytimeCount() - 2 && m_fraction >= 1.0f; }

    /// The blended pose at the current time. `out` must have one entry per joint.
    void evaluate(Pose &out);
    /// The blended pose at blended time `t` (for derivatives; does not move the gesture).
    void evaluateAt(float t, Pose &out);
    /// Pose and velocity at the current time: the velocity (body frame of the current
    /// pose) is a second-order one-sided difference over 1e-4 s, backwards (`arriving`, as
    /// a motion arrives at an interruption) or forwards (as it leaves a junction).
    Configuration configuration(bool arriving);

private:
    void blendAt(int segment, float fraction, Pose &out);

    std::shared_ptr<const Verb> m_verb;
    std::vector<float> m_adverbs;
    std::vector<float> m_weights;
    std::vector<float> m_blendedKeys;
    int m_segment = 0;
    float m_fraction = 0;
    std::vector<Pose> m_scratch;       ///< one per sample
    std::vector<ClipCursor> m_cursors; ///< one per sample
    Pose m_rest;
};

} // namespace mpml3d::anim
