#pragma once

#include <QString>

namespace mpml3d::speech {

/// The mouth shape for an IPA phoneme as espeak-ng names it: one of the default
/// character's visemes ("viseme_A", "viseme_E", "viseme_I", "viseme_O", "viseme_U",
/// "viseme_MBP", "viseme_FV") with a strength, or "mouthOpen" lightly for the other
/// consonants.
struct Viseme
{
    QString target;
    float strength = 1;
};
Viseme visemeOf(const QString &ipa);

} // namespace mpml3d::speech
