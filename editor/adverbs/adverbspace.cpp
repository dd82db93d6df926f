#include "editor/adverbs/adverbspace.h"

#include "anim/verb.h"

#include <algorithm>
#include <array>

namespace mpml3d::editor {

AdverbSpace::AdverbSpace(const anim::GestureDefinition &gesture)
    : m_adverbs(gesture.adverbs), m_samples(int(gesture.samples.size()))
{
    m_positions.reserve(size_t(m_samples) * m_adverbs.size());
    for (const anim::GestureSample &s : gesture.samples)
        for (size_t d = 0; d < m_adverbs.size(); ++d)
            m_positions.push_back(
                d < s.position.size() ? anim::normalizedAdverb(m_adverbs[d], s.position[d]) : 0.0f);
}

std::span<const float> AdverbSpace::normalizedPosition(int s) const
{
    return std::span<const float>(m_positions)
        .subspan(size_t(s) * m_adverbs.size(), m_adverbs.size());
}

void AdverbSpace::weights(std::span<const float> probe, std::vector<float> &out) const
{
    std::vector<float> point(m_adverbs.size());
    anim::normalizeAdverbs(m_adverbs, probe, point);
    weightsAt(point, out);
}

void AdverbSpace::weightsAt(std::span<const float> point, std::vector<float> &out) const
{
    if (m_samples == 0) {
        out.clear();
        return;
    }
    anim::shepardWeights(m_positions, dimensions(), point, out);
}

void AdverbSpace::leaveOneOut(int s, std::vector<float> &out) const
{
    out.clear();
    if (m_samples < 2 || s < 0 || s >= m_samples) return;
    const size_t dims = m_adverbs.size();
    std::vector<float> others;
    others.reserve((size_t(m_samples) - 1) * dims);
    for (int i = 0; i < m_samples; ++i)
        if (i != s)
            others.insert(others.end(), m_positions.begin() + std::ptrdiff_t(size_t(i) * dims),
                          m_positions.begin() + std::ptrdiff_t(size_t(i + 1) * dims));
    std::vector<float> w;
    anim::shepardWeights(others, dimensions(), normalizedPosition(s), w);
    out.assign(size_t(m_samples), 0.0f);
    for (int i = 0, k = 0; i < m_samples; ++i)
        if (i != s) out[size_t(i)] = w[size_t(k++)];
}

QImage regionField(const AdverbSpace &space, const FieldSlice &slice, QSize size,
                   std::span<const QRgb> colours, int step)
{
    const int dims = space.dimensions(), n = space.sampleCount();
    if (n == 0 || dims == 0 || size.isEmpty() || colours.empty() || slice.xAxis < 0 ||
        slice.xAxis >= dims || slice.yAxis >= dims)
        return {};
    step = std::max(step, 1);
    QImage image(size, QImage::Format_RGB32);
    anim::ShepardWeigher weigher = space.weigher();
    std::vector<float> point(size_t(dims), 0.0f), weights(static_cast<size_t>(n));
    std::copy_n(slice.point.begin(), std::min(slice.point.size(), point.size()), point.begin());
    const bool line = slice.yAxis < 0;
    const int w = size.width(), h = size.height();
    const float floor = 1.0f / float(n), span = n > 1 ? 1.0f - floor : 1.0f;
    auto shade = [&](float weight, QRgb c) {
        // From a pale tint where every sample weighs alike to the full colour on a sample.
        const float t = std::clamp((weight - (n > 1 ? floor : 0.0f)) / span, 0.0f, 1.0f);
        const float a = 0.12f + 0.68f * t;
        auto mix = [a](int channel) { return int(255.0f + a * float(channel - 255) + 0.5f); };
        return qRgb(mix(qRed(c)), mix(qGreen(c)), mix(qBlue(c)));
    };
    std::vector<QRgb> row(static_cast<size_t>(w));
    std::vector<float> next = point, nextWeights = weights; // the second pixel of a pair
    auto colourOf = [&](const std::vector<float> &ws) {
        const auto best = std::max_element(ws.begin(), ws.end());
        return shade(*best, colours[size_t(best - ws.begin()) % colours.size()]);
    };
    for (int y = 0; y < h; y += step) {
        if (!line || y == 0) {
            if (!line)
                point[size_t(slice.yAxis)] = next[size_t(slice.yAxis)] =
                    1.0f - (float(y) + 0.5f * float(step)) / float(h);
            // Two pixels at a time (the weigher's two lanes), the last alone if it is odd.
            for (int x = 0; x < w; x += 2 * step) {
                point[size_t(slice.xAxis)] = (float(x) + 0.5f * float(step)) / float(w);
                const int x2 = x + step;
                if (x2 < w) {
                    next[size_t(slice.xAxis)] = (float(x2) + 0.5f * float(step)) / float(w);
                    weigher.weights(point, next, weights, nextWeights);
                    std::fill_n(row.begin() + x2, std::min(step, w - x2), colourOf(nextWeights));
                } else {
                    weigher.weights(point, weights);
                }
                std::fill_n(row.begin() + x, std::min(step, w - x), colourOf(weights));
            }
        }
        for (int r = y; r < std::min(h, y + step); ++r)
            std::copy(row.begin(), row.end(), reinterpret_cast<QRgb *>(image.scanLine(r)));
    }
    return image;
}

std::span<const QRgb> sampleColours()
{
    static constexpr std::array<QRgb, 10> colours{0xff1f77b4, 0xffff7f0e, 0xff2ca02c, 0xffd62728,
                                                  0xff9467bd, 0xff8c564b, 0xffe377c2, 0xff7f7f7f,
                                                  0xffbcbd22, 0xff17becf};
    return colours;
}

} // namespace mpml3d::editor
