#pragma once

// Face animation: morph target weights over time (mouth shapes while speaking, blinks).

#include <string_view>
#include <vector>

namespace mpml3d::anim {

/// One mouth shape of an utterance: morph target `target` (an index into the caller's list
/// of names) shaped for the phoneme from `begin` to `end` (seconds), at `strength` (0..1).
struct VisemeKey
{
    int target = -1;
    float begin = 0, end = 0;
    float strength = 1;
};

/// The weights of the targets at time `t` (seconds into the utterance). Each key eases in
/// from 60 ms before its phoneme to the phoneme's middle and out to 60 ms after it
/// (coarticulation: neighbouring shapes overlap); a target shared by several keys takes
/// the largest. `weights` must have one entry per target; they are overwritten.
void visemeWeights(const std::vector<VisemeKey> &keys, float t, std::vector<float> &weights);

/// How closed the eyelids are at time `t` (0 open, 1 closed) for a blink every `period`
/// seconds starting at `phase`, each lasting 0.16 s.
float blinkWeight(double t, double period, double phase);

/// The morph target that shows a facial expression: `smile` (also `happy`, `joy`), `frown`
/// (`sad`, `angry`), `surprise` (`surprised`); empty for `neutral`, the empty text and
/// anything else. The names are those of the default character's face.
std::string_view expressionMorph(std::string_view expression);

/// The expressions expressionMorph() knows, for documentation and completion.
inline constexpr std::string_view kExpressions[] = {
    "neutral", "smile", "happy", "joy", "frown", "sad", "angry", "surprise", "surprised"};

} // namespace mpml3d::anim
