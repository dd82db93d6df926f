#include "shepard.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::anim {

ShepardWeigher::ShepardWeigher(std::span<const float> positions, int dims)
    : m_n(dims > 0 ? int(positions.size()) / dims : 1), m_dims(std::max(dims, 0))
{
    const size_t values = size_t(m_n) * size_t(m_dims);
    m_positions.assign(positions.begin(), positions.begin() + std::ptrdiff_t(values));
    m_toSample.resize(values);
    m_dist.resize(size_t(m_n));
    m_inverse.resize(size_t(m_n));
    m_alignment.resize(size_t(m_n) * size_t(m_n));
}

void ShepardWeigher::weights(std::span<const float> p, std::span<float> out)
{
    // Step by step as shepardWeights() does it (verb.cpp), so that every value is the same.
    const int n = m_n, dims = m_dims;
    if (n == 0) return;
    std::fill_n(out.begin(), n, 0.0f);
    if (n == 1 || dims == 0) {
        out[0] = 1;
        return;
    }
    for (int i = 0; i < n; ++i) {
        double d2 = 0;
        for (int k = 0; k < dims; ++k) {
            // (position - p) is exactly -(p - position): its square is the same.
            const double d = m_positions[size_t(i * dims + k)] - double(p[size_t(k)]);
            m_toSample[size_t(i * dims + k)] = d;
            d2 += d * d;
        }
        m_dist[size_t(i)] = float(std::sqrt(d2));
        if (m_dist[size_t(i)] < 1e-6f) { // p sits on a sample: reproduce it exactly
            out[size_t(i)] = 1;
            return;
        }
        m_inverse[size_t(i)] = 1.0 / m_dist[size_t(i)];
    }
    // The directional term of each pair once: the dot product and the product of the
    // distances are the same either way round.
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            double c = 0;
            for (int k = 0; k < dims; ++k)
                c += m_toSample[size_t(i * dims + k)] * m_toSample[size_t(j * dims + k)];
            c /= double(m_dist[size_t(i)]) * m_dist[size_t(j)];
            m_alignment[size_t(i * n + j)] = m_alignment[size_t(j * n + i)] = 1.0 - c;
        }
    double sum = 0;
    for (int i = 0; i < n; ++i) {
        double num = 0, den = 0;
        for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const double sj = m_inverse[size_t(j)];
            num += sj * m_alignment[size_t(i * n + j)];
            den += sj;
        }
        const double t = den > 0 ? num / den : 0;
        const double si = m_inverse[size_t(i)];
        const double w = si * si * (1.0 + t);
        out[size_t(i)] = float(w);
        sum += w;
    }
    for (int i = 0; i < n; ++i)
        out[size_t(i)] = float(out[size_t(i)] / sum);
}

} // namespace mpml3d::anim
