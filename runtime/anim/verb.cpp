#include "verb.h"

#include "quat.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

void shepardWeights(std::span<const float> positions, int dims, std::span<const float> p,
                    std::vector<float> &weights)
{
    const int n = dims > 0 ? int(positions.size()) / dims : 1;
    weights.assign(size_t(n), 0.0f);
    if (n == 1 || dims == 0) {
        weights[0] = 1;
        return;
    }
    // Distances from p to every sample; any number of samples (on the stack up to 64).
    constexpr int kLocalSamples = 64;
    float local[kLocalSamples];
    std::vector<float> heap;
    if (n > kLocalSamples) heap.resize(size_t(n));
    float *dist = n > kLocalSamples ? heap.data() : local;
    const int count = n;
    for (int i = 0; i < count; ++i) {
        double d2 = 0;
        for (int k = 0; k < dims; ++k) {
            const double d = double(p[size_t(k)]) - positions[size_t(i * dims + k)];
            d2 += d * d;
        }
        dist[i] = float(std::sqrt(d2));
        if (dist[i] < 1e-6f) { // p sits on a sample: reproduce it exactly
            weights[size_t(i)] = 1;
            return;
        }
    }
    double sum = 0;
    for (int i = 0; i < count; ++i) {
        // Directional term: samples seen in the same direction from p shadow each other.
        double num = 0, den = 0;
        for (int j = 0; j < count; ++j) {
            if (j == i) continue;
            double c = 0;
            for (int k = 0; k < dims; ++k)
                c += (double(positions[size_t(i * dims + k)]) - p[size_t(k)]) *
                     (double(positions[size_t(j * dims + k)]) - p[size_t(k)]);
            c /= double(dist[i]) * dist[j];
            const double sj = 1.0 / dist[j];
            num += sj * (1.0 - c);
            den += sj;
        }
        const double t = den > 0 ? num / den : 0;
        const double si = 1.0 / dist[i];
        const double w = si * si * (1.0 + t);
        weights[size_t(i)] = float(w);
        sum += w;
    }
    for (int i = 0; i < count; ++i)
        weights[size_t(i)] = float(weights[size_t(i)] / sum);
}

float normalizedAdverb(const AdverbDimension &adverb, float value)
{
    return (value - adverb.min) / (adverb.max - adverb.min);
}

void normalizeAdverbs(std::span<const AdverbDimension> adverbs, std::span<const float> values,
                      std::span<float> out)
{
    for (size_t d = 0; d < adverbs.size() && d < out.size(); ++d) {
        const AdverbDimension &a = adverbs[d];
        const float v = d < values.size() && std::isfinite(values[d]) ? values[d] : a.defaultValue;
        out[d] = normalizedAdverb(a, std::clamp(v, a.min, a.max));
    }
}

std::shared_ptr<const Verb> Verb::build(const GestureCatalog &catalog, int gesture,
                                        std::string *error)
{
    auto fail = [error](std::string message) -> std::shared_ptr<const Verb> {
        if (error) *error = std::move(message);
        return nullptr;
    };
    if (gesture < 0 || gesture >= int(catalog.gestures.size())) return fail("no such gesture");
    const GestureDefinition &def = catalog.gestures[size_t(gesture)];
    if (def.samples.empty()) return fail("gesture '" + def.name + "' has no samples");
    auto verb = std::make_shared<Verb>();
    verb->m_definition = &def;
    const int dims = int(def.adverbs.size());
    for (const GestureSample &s : def.samples) {
        if (s.clip < 0 || s.clip >= int(catalog.clips.size()))
            return fail("gesture '" + def.name + "': animation '" + s.animation +
                        "' is not loaded");
        if (int(s.position.size()) != dims)
            return fail("gesture '" + def.name + "': sample '" + s.animation +
                        "' has a position of the wrong size");
        const Clip &clip = catalog.clips[size_t(s.clip)];
        verb->m_clips.push_back(&clip);
        for (int d = 0; d < dims; ++d) {
            verb->m_positions.push_back(
                normalizedAdverb(def.adverbs[size_t(d)], s.position[size_t(d)]));
        }
        const std::vector<float> keys = clip.keytimes();
        if (verb->m_keyCount == 0) verb->m_keyCount = int(keys.size());
        if (int(keys.size()) != verb->m_keyCount)
            return fail("gesture '" + def.name + "': the phase boundaries of sample '" +
                        s.animation + "' do not match the first sample's");
        verb->m_keytimes.insert(verb->m_keytimes.end(), keys.begin(), keys.end());
    }
    // Phase table from the first sample: which keytime segment belongs to which phase.
    const Clip &first = *verb->m_clips.front();
    const std::vector<float> keys = first.keytimes();
    auto keyIndex = [&keys](float t) {
        int best = 0;
        for (int k = 1; k < int(keys.size()); ++k)
            if (std::abs(keys[size_t(k)] - t) < std::abs(keys[size_t(best)] - t)) best = k;
        return best;
    };
    verb->m_segmentPhase.assign(keys.size() > 1 ? keys.size() - 1 : 1, -1);
    for (size_t p = 0; p < first.phases.size(); ++p) {
        const int b = keyIndex(first.phases[p].begin), e = keyIndex(first.phases[p].end);
        verb->m_phaseKeys.emplace_back(b, e);
        for (int m = b; m < e; ++m)
            verb->m_segmentPhase[size_t(m)] = int(p);
    }
    verb->m_performKeys = {keyIndex(first.performBegin()), keyIndex(first.performEnd())};
    return verb;
}

void Verb::weights(std::span<const float> adverbs, std::vector<float> &out) const
{
    const int dims = dimensions();
    float p[16];
    normalizeAdverbs(m_definition->adverbs, adverbs,
                     std::span<float>(p, size_t(std::min(dims, 16))));
    shepardWeights(m_positions, dims, std::span<const float>(p, size_t(std::min(dims, 16))), out);
}

GestureState::GestureState(std::shared_ptr<const Verb> verb, const Pose &rest)
    : m_verb(std::move(verb)), m_rest(rest)
{
    m_scratch.assign(size_t(m_verb->sampleCount()), rest);
    m_cursors.resize(size_t(m_verb->sampleCount()));
    std::vector<float> defaults;
    for (const AdverbDimension &a : m_verb->definition().adverbs)
        defaults.push_back(a.defaultValue);
    setAdverbs(defaults);
}

void GestureState::setAdverbs(std::span<const float> adverbs)
{
    m_adverbs.assign(adverbs.begin(), adverbs.end());
    m_adverbs.resize(size_t(m_verb->dimensions()), 0.0f);
    for (int d = 0; d < m_verb->dimensions(); ++d) {
        const AdverbDimension &a = m_verb->definition().adverbs[size_t(d)];
        if (d >= int(adverbs.size()) || !std::isfinite(adverbs[size_t(d)]))
            m_adverbs[size_t(d)] = a.defaultValue;
        m_adverbs[size_t(d)] = std::clamp(m_adverbs[size_t(d)], a.min, a.max);
    }
    m_verb->weights(m_adverbs, m_weights);
    const int keys = m_verb->keytimeCount();
    m_blendedKeys.assign(size_t(keys), 0.0f);
    for (int s = 0; s < m_verb->sampleCount(); ++s) {
        const float w = m_weights[size_t(s)];
        if (w == 0) continue;
        for (int k = 0; k < keys; ++k)
            m_blendedKeys[size_t(k)] += w * m_verb->keytime(s, k);
    }
}

float GestureState::time() const
{
    const float k0 = m_blendedKeys[size_t(m_segment)], k1 = m_blendedKeys[size_t(m_segment + 1)];
    return k0 + m_fraction * (k1 - k0);
}

void GestureState::seekKey(int k)
{
    const int last = m_verb->keytimeCount() - 2;
    if (k > last) {
        m_segment = last;
        m_fraction = 1;
    } else {
        m_segment = std::max(k, 0);
        m_fraction = 0;
    }
}

void GestureState::seek(float t)
{
    const int last = m_verb->keytimeCount() - 2;
    t = std::clamp(t, 0.0f, duration());
    int m = 0;
    while (m < last && t >= m_blendedKeys[size_t(m + 1)])
        ++m;
    const float k0 = m_blendedKeys[size_t(m)], k1 = m_blendedKeys[size_t(m + 1)];
    m_segment = m;
    m_fraction = k1 > k0 ? std::clamp((t - k0) / (k1 - k0), 0.0f, 1.0f) : 1.0f;
}

float GestureState::advance(float dt, int stopKey)
{
    const int last = m_verb->keytimeCount() - 2;
    stopKey = std::clamp(stopKey, 0, last + 1);
    while (dt > 0) {
        if (float(m_segment) + m_fraction >= float(stopKey)) return dt;
        if (m_fraction >= 1) { // at the end of a segment: step into the next one
            if (m_segment >= last) return dt;
            ++m_segment;
            m_fraction = 0;
            continue;
        }
        const float length =
            m_blendedKeys[size_t(m_segment + 1)] - m_blendedKeys[size_t(m_segment)];
        if (length <= 1e-6f) {
            m_fraction = 1;
            continue;
        }
        const float left = (1 - m_fraction) * length;
        if (dt < left) {
            m_fraction += dt / length;
            return 0;
        }
        dt -= left;
        m_fraction = 1;
    }
    return 0;
}

void GestureState::blendAt(int segment, float fraction, Pose &out)
{
    // Each sample is sampled into its own pose (joints it does not animate stay at rest),
    // then the results are summed by weight: rotations sign-aligned and normalized.
    const Verb &v = *m_verb;
    const int n = v.sampleCount();
    bool first = true;
    for (int s = 0; s < n; ++s) {
        const float w = m_weights[size_t(s)];
        if (w <= 0) continue;
        const float k0 = v.keytime(s, segment), k1 = v.keytime(s, segment + 1);
        Pose &pose = m_scratch[size_t(s)];
        sampleClip(v.sample(s), k0 + fraction * (k1 - k0), m_cursors[size_t(s)], pose);
        if (w >= 1) {
            out.rotations = pose.rotations;
            out.translations = pose.translations;
            return;
        }
        if (first) {
            first = false;
            for (int j = 0; j < out.size(); ++j) {
                out.rotations[size_t(j)] = pose.rotations[size_t(j)] * w;
                out.translations[size_t(j)] = pose.translations[size_t(j)] * w;
            }
            continue;
        }
        for (int j = 0; j < out.size(); ++j) {
            const glm::quat &q = pose.rotations[size_t(j)];
            out.rotations[size_t(j)] += (dot4(out.rotations[size_t(j)], q) < 0 ? -w : w) * q;
            out.translations[size_t(j)] += w * pose.translations[size_t(j)];
        }
    }
    for (int j = 0; j < out.size(); ++j) {
        glm::quat &q = out.rotations[size_t(j)];
        q = q / std::sqrt(dot4(q, q));
    }
}

void GestureState::evaluate(Pose &out)
{
    // Joints no sample animates keep the rest transform.
    if (out.size() != m_rest.size()) out = m_rest;
    blendAt(m_segment, m_fraction, out);
}

void GestureState::evaluateAt(float t, Pose &out)
{
    const int segment = m_segment;
    const float fraction = m_fraction;
    seek(t);
    evaluate(out);
    m_segment = segment;
    m_fraction = fraction;
}

Configuration GestureState::configuration(bool arriving)
{
    // Second-order one-sided differences over 1e-4 s: keys are slerped piecewise, so the
    // velocity jumps at every key of every sample, and the difference must see the
    // segment the motion is in. A short interval straddles a key rarely (a 1e-3 s one
    // gave the junction velocity of the previous segment in about 2 % of the catalog's
    // cuts), the second order keeps the curvature of the blend out of the estimate.
    constexpr float h = 5e-5f;
    Configuration c;
    c.pose = m_rest;
    evaluate(c.pose);
    const float t = time();
    c.velocity = PoseVelocity::zero(c.pose.size());
    const float sign = arriving ? -1.0f : 1.0f;
    const float t1 = std::clamp(t + sign * h, 0.0f, duration()),
                t2 = std::clamp(t + sign * 2 * h, 0.0f, duration());
    const float dt1 = (t1 - t) * sign, dt2 = (t2 - t) * sign;
    if (dt1 <= 0) return c;
    Pose p1 = m_rest, p2 = m_rest;
    evaluateAt(t1, p1);
    // The second order needs both samples at the intended spacing; near an end of the
    // gesture the first-order quotient over what is left.
    const bool second = std::abs(dt2 - 2 * dt1) < 1e-3f * dt1 && dt2 > 0;
    if (second) evaluateAt(t2, p2);
    for (int j = 0; j < c.pose.size(); ++j) {
        const size_t i = size_t(j);
        const glm::quat inv = glm::conjugate(c.pose.rotations[i]);
        const glm::vec3 r1 = rotationVectorOf(inv * p1.rotations[i]);
        const glm::vec3 x1 = p1.translations[i] - c.pose.translations[i];
        if (second) {
            const glm::vec3 r2 = rotationVectorOf(inv * p2.rotations[i]);
            const glm::vec3 x2 = p2.translations[i] - c.pose.translations[i];
            c.velocity.angular[i] = (4.0f * r1 - r2) * (sign / (2 * dt1));
            c.velocity.linear[i] = (4.0f * x1 - x2) * (sign / (2 * dt1));
        } else {
            c.velocity.angular[i] = r1 * (sign / dt1);
            c.velocity.linear[i] = x1 * (sign / dt1);
        }
    }
    return c;
}

} // namespace mpml3d::anim
