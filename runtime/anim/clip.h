#pragma once

#include "skeleton.h"

#include <string>
#include <vector>

namespace mpml3d::anim {

/// A named time interval of a clip (thesis 5.2.5, 6.2.2). Phases are what samples are
/// aligned by (5.2), what an MPML3D script synchronizes to (`g[stroke].begin`) and what
/// decides when a gesture may be interrupted.
struct Phase
{
    std::string name;
    float begin = 0, end = 0; ///< seconds, begin <= end
    bool performing = false;  ///< part of the performing phase (what a transition joins)
    bool vital = false;       ///< a transition waits until the next non-vital phase
    bool vitalHold = false;   ///< a vital hold (vital too), skipped once the gesture is interrupted
};

/// Keyframes of one joint's rotation. Values between keys are interpolated by slerp
/// (shortest arc); before the first and after the last key the end values hold.
struct RotationTrack
{
    std::string joint;   ///< joint name as in the file
    int jointIndex = -1; ///< set by Clip::bind()
    std::vector<float> times;
    std::vector<glm::quat> values;
};

/// Keyframes of one joint's translation, interpolated linearly.
struct TranslationTrack
{
    std::string joint;
    int jointIndex = -1;
    std::vector<float> times;
    std::vector<glm::vec3> values;
};

/// An animation: duration, phases and keyframe tracks. Joints without a track keep their
/// rest transform.
struct Clip
{
    std::string name;
    float duration = 0;
    std::vector<Phase> phases; ///< in time order, not overlapping
    std::vector<RotationTrack> rotations;
    std::vector<TranslationTrack> translations;

    /// The performing phase: from the first performing phase's begin to the last one's end;
    /// the whole clip when no phase is marked performing.
    float performBegin() const;
    float performEnd() const;
    /// The keytimes samples are aligned by: 0, every phase boundary and the duration,
    /// ascending, without duplicates (closer than 1e-5 s counts as equal).
    std::vector<float> keytimes() const;
    /// Index of the phase that contains `t` (begin <= t < end, the last phase also at its
    /// end), -1 outside every phase.
    int phaseAt(float t) const;

    /// Resolves the tracks' joint names. Returns the names not found in `skeleton`.
    std::vector<std::string> bind(const Skeleton &skeleton);
    /// Empty when usable, otherwise the first problem: non-positive or non-finite duration,
    /// phases out of order or outside [0, duration], keys not ascending, a track without
    /// keys, a non-unit rotation key.
    std::string validate() const;
};

/// Where forward playback left each track, so sampling the next frame does not search:
/// advancing time costs O(1) per track; going backwards falls back to a binary search.
struct ClipCursor
{
    std::vector<int> rotation;
    std::vector<int> translation;
};

/// Writes the clip's transforms at time `t` (clamped to [0, duration]) into `pose`, which
/// must have one entry per skeleton joint; joints without a track are left as they are.
void sampleClip(const Clip &clip, float t, ClipCursor &cursor, Pose &pose);
/// The same without a cursor (binary search per track).
void sampleClip(const Clip &clip, float t, Pose &pose);

} // namespace mpml3d::anim
