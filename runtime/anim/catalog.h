#pragma once

#include "clip.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace mpml3d::anim {

/// One dimension of a gesture's adverb space (thesis 5.1.2), e.g. "amplitude" in [0, 1].
struct AdverbDimension
{
    std::string name;
    float min = 0, max = 1;
    float defaultValue = 0;
};

/// A sample motion placed in the adverb space.
struct GestureSample
{
    std::string animation;       ///< the animation file, relative to the catalog
    std::vector<float> position; ///< one coordinate per adverb dimension
    int clip = -1;               ///< index into GestureCatalog::clips, set on load
};

/// What the motion is about (thesis 5.2.1.1); the editors show it, the engine does not
/// treat the kinds differently.
enum class MotionType { Posture, Culmination, Motion };

/// A verb: a gesture made of samples in an adverb space.
struct GestureDefinition
{
    std::string name;
    MotionType type = MotionType::Culmination;
    std::string doc;
    std::vector<AdverbDimension> adverbs;
    std::vector<GestureSample> samples;
};

/// The gestures file of a character (thesis 6.2.4): gestures, their adverb spaces and
/// samples, and the secondary motion. It is the one model the engine runs and the
/// editors edit; clips hold the loaded sample animations.
struct GestureCatalog
{
    std::string model;     ///< the character's model file, relative to the catalog
    std::string secondary; ///< animation of the secondary motion, empty for none
    std::vector<GestureDefinition> gestures;
    std::vector<Clip> clips; ///< loaded animations, referenced by GestureSample::clip
    int secondaryClip = -1;

    /// Index of the gesture named `gesture`, -1 if none. Names match ignoring the case of
    /// ASCII letters (`"Invite"` finds `invite`; validate() refuses names that differ only
    /// in case).
    int find(std::string_view gesture) const;
    /// Index of the clip loaded from `animation`, -1 if none.
    int findClip(std::string_view animation) const;
    /// Empty when every gesture can be played, otherwise the first problem: a gesture
    /// without samples, a sample position with the wrong number of coordinates or outside
    /// the dimension's range, two samples at the same position, samples whose phases do
    /// not match in number, names and flags (they must be alignable, thesis 5.2), two
    /// gestures whose names differ only in case.
    std::string validate() const;
};

std::string_view motionTypeName(MotionType type);

/// Whether two gesture names are the same ignoring the case of ASCII letters.
bool sameGestureName(std::string_view a, std::string_view b);

} // namespace mpml3d::anim
