#include "clip.h"

#include "quat.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

float Clip::performBegin() const
{
    for (const Phase &p : phases)
        if (p.performing) return p.begin;
    return 0;
}

float Clip::performEnd() const
{
    for (auto it = phases.rbegin(); it != phases.rend(); ++it)
        if (it->performing) return it->end;
    return duration;
}

std::vector<float> Clip::keytimes() const
{
    std::vector<float> k{0.0f};
    auto add = [&k](float t) {
        if (t - k.back() > 1e-5f) k.push_back(t);
    };
    for (const Phase &p : phases) {
        add(p.begin);
        add(p.end);
    }
    add(duration);
    return k;
}

int Clip::phaseAt(float t) const
{
    for (size_t i = 0; i < phases.size(); ++i) {
        const Phase &p = phases[i];
        if (t >= p.begin && (t < p.end || (i + 1 == phases.size() && t <= p.end))) return int(i);
    }
    return -1;
}

std::vector<std::string> Clip::bind(const Skeleton &skeleton)
{
    std::vector<std::string> missing;
    for (RotationTrack &r : rotations)
        if ((r.jointIndex = skeleton.find(r.joint)) < 0) missing.push_back(r.joint);
    for (TranslationTrack &r : translations)
        if ((r.jointIndex = skeleton.find(r.joint)) < 0) missing.push_back(r.joint);
    return missing;
}

namespace {

template<class Track> std::string validateTrack(const Track &track, const char *kind)
{
    if (track.times.empty())
        return std::string(kind) + " track of '" + track.joint + "' has no keys";
    if (track.times.size() != track.values.size())
        return std::string(kind) + " track of '" + track.joint + "' has " +
               std::to_string(track.times.size()) + " keytimes but " +
               std::to_string(track.values.size()) + " values";
    for (size_t i = 0; i < track.times.size(); ++i) {
        if (!std::isfinite(track.times[i]))
            return std::string(kind) + " track of '" + track.joint + "' has a non-finite keytime";
        if (i > 0 && !(track.times[i] > track.times[i - 1]))
            return std::string(kind) + " track of '" + track.joint +
                   "': keytimes must ascend (key " + std::to_string(i) + ")";
    }
    return {};
}

} // namespace

std::string Clip::validate() const
{
    if (!std::isfinite(duration) || duration <= 0)
        return "the duration must be a positive number of seconds";
    float last = 0;
    for (const Phase &p : phases) {
        if (p.name.empty()) return "a phase has no name";
        if (!(p.begin >= last - 1e-6f) || !(p.end >= p.begin) || p.end > duration + 1e-5f)
            return "phase '" + p.name +
                   "' must lie within [0, duration], after the phase before it";
        last = p.end;
    }
    for (const RotationTrack &r : rotations) {
        if (std::string e = validateTrack(r, "rotation"); !e.empty()) return e;
        for (const glm::quat &q : r.values) {
            const float n = std::sqrt(dot4(q, q));
            if (!std::isfinite(n) || std::abs(n - 1) > 1e-3f)
                return "rotation track of '" + r.joint +
                       "' has a key that is not a unit quaternion";
        }
    }
    for (const TranslationTrack &t : translations)
        if (std::string e = validateTrack(t, "translation"); !e.empty()) return e;
    return {};
}

namespace {

/// Index k with times[k] <= t < times[k+1], starting at the cursor's last position.
inline int locate(const std::vector<float> &times, float t, int &cursor)
{
    const int n = int(times.size());
    int k = cursor;
    if (k < 0 || k >= n || times[size_t(k)] > t) {
        k = int(std::upper_bound(times.begin(), times.end(), t) - times.begin()) - 1;
    } else {
        while (k + 1 < n && times[size_t(k + 1)] <= t)
            ++k;
    }
    cursor = std::max(k, 0);
    return k;
}

template<class Track, class Lerp>
inline auto sampleTrack(const Track &track, float t, int &cursor, Lerp lerp)
{
    const int k = locate(track.times, t, cursor);
    if (k < 0) return track.values.front();
    if (k + 1 >= int(track.times.size())) return track.values.back();
    const float t0 = track.times[size_t(k)], t1 = track.times[size_t(k + 1)];
    return lerp(track.values[size_t(k)], track.values[size_t(k + 1)], (t - t0) / (t1 - t0));
}

} // namespace

void sampleClip(const Clip &clip, float t, ClipCursor &cursor, Pose &pose)
{
    t = std::clamp(t, 0.0f, clip.duration);
    if (cursor.rotation.size() != clip.rotations.size())
        cursor.rotation.resize(clip.rotations.size(), 0);
    if (cursor.translation.size() != clip.translations.size())
        cursor.translation.resize(clip.translations.size(), 0);
    for (size_t i = 0; i < clip.rotations.size(); ++i) {
        const RotationTrack &r = clip.rotations[i];
        if (r.jointIndex < 0) continue;
        pose.rotations[size_t(r.jointIndex)] = sampleTrack(
            r, t, cursor.rotation[i],
            [](const glm::quat &a, const glm::quat &b, float u) { return slerpFast(a, b, u); });
    }
    for (size_t i = 0; i < clip.translations.size(); ++i) {
        const TranslationTrack &r = clip.translations[i];
        if (r.jointIndex < 0) continue;
        pose.translations[size_t(r.jointIndex)] = sampleTrack(
            r, t, cursor.translation[i],
            [](const glm::vec3 &a, const glm::vec3 &b, float u) { return a + (b - a) * u; });
    }
}

void sampleClip(const Clip &clip, float t, Pose &pose)
{
    ClipCursor fresh;
    fresh.rotation.assign(clip.rotations.size(), -1);
    fresh.translation.assign(clip.translations.size(), -1);
    sampleClip(clip, t, fresh, pose);
}

} // namespace mpml3d::anim
