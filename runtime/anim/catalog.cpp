#include "catalog.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

bool sameGestureName(std::string_view a, std::string_view b)
{
    auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? char(c - 'A' + 'a') : c; };
    return a.size() == b.size() &&
           std::equal(a.begin(), a.end(), b.begin(),
                      [&lower](char x, char y) { return lower(x) == lower(y); });
}

int GestureCatalog::find(std::string_view gesture) const
{
    for (size_t i = 0; i < gestures.size(); ++i)
        if (sameGestureName(gestures[i].name, gesture)) return int(i);
    return -1;
}

int GestureCatalog::findClip(std::string_view animation) const
{
    for (size_t i = 0; i < clips.size(); ++i)
        if (clips[i].name == animation) return int(i);
    return -1;
}

std::string_view motionTypeName(MotionType type)
{
    switch (type) {
    case MotionType::Posture:
        return "posture";
    case MotionType::Culmination:
        return "culmination";
    case MotionType::Motion:
        return "motion";
    }
    return "culmination";
}

std::string GestureCatalog::validate() const
{
    for (size_t gi = 0; gi < gestures.size(); ++gi) {
        const GestureDefinition &g = gestures[gi];
        const std::string where = "gesture '" + g.name + "'";
        for (size_t o = 0; o < gi; ++o)
            if (sameGestureName(gestures[o].name, g.name))
                return where + ": gesture '" + gestures[o].name +
                       "' has the same name (gesture names are compared ignoring case); "
                       "rename one of them";
        if (g.samples.empty()) return where + " has no samples";
        for (const AdverbDimension &a : g.adverbs)
            if (!(a.max > a.min) || a.defaultValue < a.min || a.defaultValue > a.max)
                return where + ": adverb '" + a.name +
                       "' needs min < max and a default between them";
        const Clip *first = nullptr;
        for (size_t s = 0; s < g.samples.size(); ++s) {
            const GestureSample &sample = g.samples[s];
            const std::string at = where + ", sample '" + sample.animation + "'";
            if (sample.clip < 0 || sample.clip >= int(clips.size()))
                return at + ": the animation is not loaded";
            if (sample.position.size() != g.adverbs.size())
                return at + ": the position has " + std::to_string(sample.position.size()) +
                       " coordinates but the gesture has " + std::to_string(g.adverbs.size()) +
                       " adverbs";
            for (size_t d = 0; d < g.adverbs.size(); ++d)
                if (!std::isfinite(sample.position[d]) || sample.position[d] < g.adverbs[d].min ||
                    sample.position[d] > g.adverbs[d].max)
                    return at + ": coordinate '" + g.adverbs[d].name +
                           "' lies outside the adverb's range";
            for (size_t o = 0; o < s; ++o)
                if (g.samples[o].position == sample.position)
                    return at + ": sits at the same position as sample '" + g.samples[o].animation +
                           "'";
            const Clip &clip = clips[size_t(sample.clip)];
            if (!first) {
                first = &clip;
                continue;
            }
            if (clip.phases.size() != first->phases.size())
                return at + ": has " + std::to_string(clip.phases.size()) +
                       " phases, the first sample " + std::to_string(first->phases.size()) +
                       "; samples are aligned by their phases";
            for (size_t p = 0; p < clip.phases.size(); ++p) {
                const Phase &a = first->phases[p], &b = clip.phases[p];
                if (a.name != b.name || a.performing != b.performing || a.vital != b.vital ||
                    a.vitalHold != b.vitalHold)
                    return at + ": phase " + std::to_string(p + 1) + " ('" + b.name +
                           "') differs from the first sample's ('" + a.name + "') in name or flags";
            }
            if (clip.keytimes().size() != first->keytimes().size())
                return at + ": its phase boundaries do not match the first sample's";
        }
    }
    if (!secondary.empty() && (secondaryClip < 0 || secondaryClip >= int(clips.size())))
        return "the secondary motion '" + secondary + "' is not loaded";
    return {};
}

} // namespace mpml3d::anim
