#include "face.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

namespace {
float smooth(float x)
{
    x = std::clamp(x, 0.0f, 1.0f);
    return x * x * (3 - 2 * x);
}
} // namespace

void visemeWeights(const std::vector<VisemeKey> &keys, float t, std::vector<float> &weights)
{
    std::fill(weights.begin(), weights.end(), 0.0f);
    constexpr float kLead = 0.06f;
    for (const VisemeKey &k : keys) {
        if (k.target < 0 || k.target >= int(weights.size())) continue;
        if (t < k.begin - kLead || t > k.end + kLead) continue;
        const float middle = 0.5f * (k.begin + k.end);
        const float w = t <= middle ? smooth((t - (k.begin - kLead)) / (middle - k.begin + kLead))
                                    : smooth(((k.end + kLead) - t) / (k.end + kLead - middle));
        weights[size_t(k.target)] = std::max(weights[size_t(k.target)], w * k.strength);
    }
}

float blinkWeight(double t, double period, double phase)
{
    if (period <= 0) return 0;
    const double local = std::fmod(t - phase + 100 * period, period);
    constexpr double kBlink = 0.16;
    if (local > kBlink) return 0;
    const double x = local / kBlink; // close fast, open a little slower
    return float(x < 0.4 ? smooth(float(x / 0.4)) : smooth(float((1 - x) / 0.6)));
}

std::string_view expressionMorph(std::string_view e)
{
    if (e == "smile" || e == "happy" || e == "joy") return "smile";
    if (e == "frown" || e == "sad" || e == "angry") return "frown";
    if (e == "surprise" || e == "surprised") return "surprise";
    return {};
}

} // namespace mpml3d::anim
