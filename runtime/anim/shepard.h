#pragma once

// Shepard's weights (verb.h, shepardWeights) for many points over one set of samples: what
// the adverb-space view's field computes for every pixel.

#include <span>
#include <vector>

namespace mpml3d::anim {

/// shepardWeights() over fixed sample positions, for one point after another: everything is
/// allocated once, when it is made, and the directional term of a pair of samples is taken
/// once for both (it is symmetric), with each sample's 1 / d_i once per point. Each point's
/// weights are bit for bit those shepardWeights() gives for the same positions and point:
/// the same operations on the same values in the same order, only none repeated.
class ShepardWeigher
{
public:
    ShepardWeigher() = default;
    /// `positions` holds `dims` floats per sample, as shepardWeights() takes them.
    ShepardWeigher(std::span<const float> positions, int dims);

    /// The number of weights a point gets (shepardWeights() resizes to as many).
    int sampleCount() const { return m_n; }
    int dimensions() const { return m_dims; }
    /// The weights at `p` (dimensions() values) into `out` (sampleCount() floats).
    void weights(std::span<const float> p, std::span<float> out);
    /// The weights at two points at once (neighbouring pixels of a field), each exactly as
    /// weights() gives them: the two points' operations side by side, in one vector register
    /// where the processor has them (SSE2), which halves the time the divisions take.
    void weights(std::span<const float> p0, std::span<const float> p1, std::span<float> out0,
                 std::span<float> out1);

private:
    int m_n = 0, m_dims = 0;
    std::vector<double> m_positions; ///< dims per sample, as doubles
    std::vector<double> m_toSample;  ///< position - p, dims per sample
    std::vector<float> m_dist;
    std::vector<double> m_inverse;   ///< 1 / dist
    std::vector<double> m_alignment; ///< 1 - cos angle(D_i, p, D_j), n x n
    // The same for two points: two doubles each, lane by lane.
    std::vector<double> m_toSample2, m_dist2, m_inverse2, m_alignment2;
};

} // namespace mpml3d::anim
