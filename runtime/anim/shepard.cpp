#include "shepard.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mpml3d::anim {

namespace {

/// Two doubles, one per point, operated on together.
#if defined(__SSE2__)
using Pair = __m128d;
#else
using Pair = double __attribute__((vector_size(16)));
#endif

Pair load(const std::vector<double> &v, size_t at)
{
    Pair x;
    std::memcpy(&x, v.data() + 2 * at, sizeof x);
    return x;
}

void store(std::vector<double> &v, size_t at, Pair x)
{
    std::memcpy(v.data() + 2 * at, &x, sizeof x);
}

} // namespace

ShepardWeigher::ShepardWeigher(std::span<const float> positions, int dims)
    : m_n(dims > 0 ? int(positions.size()) / dims : 1), m_dims(std::max(dims, 0))
{
    const size_t values = size_t(m_n) * size_t(m_dims);
    m_positions.assign(positions.begin(), positions.begin() + std::ptrdiff_t(values));
    m_toSample.resize(values);
    m_dist.resize(size_t(m_n));
    m_inverse.resize(size_t(m_n));
    m_alignment.resize(size_t(m_n) * size_t(m_n));
    m_toSample2.resize(2 * values);
    m_dist2.resize(2 * size_t(m_n));
    m_inverse2.resize(2 * size_t(m_n));
    m_alignment2.resize(2 * size_t(m_n) * size_t(m_n));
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

void ShepardWeigher::weights(std::span<const float> p0, std::span<const float> p1,
                             std::span<float> out0, std::span<float> out1)
{
    // weights() for each lane: every operation of the one point is done on the other beside
    // it, in the same order, and IEEE arithmetic gives each lane what it gives alone.
    const int n = m_n, dims = m_dims;
    auto alone = [&] {
        weights(p0, out0);
        weights(p1, out1);
    };
    if (n < 2 || dims == 0) return alone();
    for (int i = 0; i < n; ++i) {
        Pair d2 = {0.0, 0.0};
        for (int k = 0; k < dims; ++k) {
            const double x = m_positions[size_t(i * dims + k)];
            const Pair d = Pair{x, x} - Pair{double(p0[size_t(k)]), double(p1[size_t(k)])};
            store(m_toSample2, size_t(i * dims + k), d);
            d2 += d * d;
        }
#if defined(__SSE2__)
        const Pair root = _mm_sqrt_pd(d2);
#else
        const Pair root = {std::sqrt(d2[0]), std::sqrt(d2[1])};
#endif
        // Rounded to float as the engine rounds its distances, through memory: GCC folds
        // the pair of conversions (double to float to double) of a vector into nothing.
        volatile float rounded[2];
        rounded[0] = float(root[0]);
        rounded[1] = float(root[1]);
        const float f0 = rounded[0], f1 = rounded[1];
        if (f0 < 1e-6f || f1 < 1e-6f) return alone(); // on a sample: that point's own way
        const Pair dist = {double(f0), double(f1)};
        store(m_dist2, size_t(i), dist);
        store(m_inverse2, size_t(i), Pair{1.0, 1.0} / dist);
    }
    for (int i = 0; i < n; ++i)
        for (int j = i + 1; j < n; ++j) {
            Pair c = {0.0, 0.0};
            for (int k = 0; k < dims; ++k)
                c += load(m_toSample2, size_t(i * dims + k)) *
                     load(m_toSample2, size_t(j * dims + k));
            c /= load(m_dist2, size_t(i)) * load(m_dist2, size_t(j));
            store(m_alignment2, size_t(i * n + j), Pair{1.0, 1.0} - c);
            store(m_alignment2, size_t(j * n + i), Pair{1.0, 1.0} - c);
        }
    Pair sum = {0.0, 0.0};
    for (int i = 0; i < n; ++i) {
        Pair num = {0.0, 0.0}, den = {0.0, 0.0};
        for (int j = 0; j < n; ++j) {
            if (j == i) continue;
            const Pair sj = load(m_inverse2, size_t(j));
            num += sj * load(m_alignment2, size_t(i * n + j));
            den += sj;
        }
        const Pair q = num / den;
        const Pair t = {den[0] > 0 ? q[0] : 0.0, den[1] > 0 ? q[1] : 0.0};
        const Pair si = load(m_inverse2, size_t(i));
        const Pair w = si * si * (Pair{1.0, 1.0} + t);
        out0[size_t(i)] = float(w[0]);
        out1[size_t(i)] = float(w[1]);
        sum += w;
    }
    for (int i = 0; i < n; ++i) {
        const Pair w = Pair{double(out0[size_t(i)]), double(out1[size_t(i)])} / sum;
        out0[size_t(i)] = float(w[0]);
        out1[size_t(i)] = float(w[1]);
    }
}

} // namespace mpml3d::anim
