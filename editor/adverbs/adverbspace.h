#pragma once

// One gesture's adverb space as the adverb-space view shows it (thesis 5.1.2): the samples'
// weights at any point, by the engine's own functions, and the field of the samples' regions.

#include "anim/catalog.h"
#include "anim/shepard.h"

#include <QImage>
#include <QRgb>

#include <span>
#include <vector>

namespace mpml3d::editor {

/// The samples of one gesture placed as the engine places them: positions normalized to
/// [0, 1] per adverb range (anim::normalizedAdverb) and weighted by anim::shepardWeights.
/// Made from a definition as the catalog document reads it (no clips loaded), so that the
/// view shows the weights the built verb gives (anim::Verb::weights) while the catalog is
/// edited. A copy: it does not follow the definition.
class AdverbSpace
{
public:
    AdverbSpace() = default;
    explicit AdverbSpace(const anim::GestureDefinition &gesture);

    int dimensions() const { return int(m_adverbs.size()); }
    int sampleCount() const { return m_samples; }
    const std::vector<anim::AdverbDimension> &adverbs() const { return m_adverbs; }
    /// Sample `s`'s normalized position, one value per adverb.
    std::span<const float> normalizedPosition(int s) const;

    /// The samples' weights for adverb values `probe` in the adverbs' units (clamped to the
    /// ranges, a missing value takes the default): what anim::Verb::weights gives for the
    /// gesture once built. `out` gets one weight per sample, summing to 1; empty when the
    /// gesture has no samples.
    void weights(std::span<const float> probe, std::vector<float> &out) const;
    /// The weights at a normalized point (one value per adverb, not clamped).
    void weightsAt(std::span<const float> point, std::vector<float> &out) const;
    /// What weighs many points without allocating (the field): the same weights as
    /// weightsAt(), bit for bit, for a gesture with samples.
    anim::ShepardWeigher weigher() const { return anim::ShepardWeigher(m_positions, dimensions()); }
    /// How the other samples predict sample `s` (the leave-one-out view): their weights at
    /// `s`'s position, one per sample, `s`'s own 0. Empty when the gesture has fewer than
    /// two samples.
    void leaveOneOut(int s, std::vector<float> &out) const;

private:
    std::vector<anim::AdverbDimension> m_adverbs;
    std::vector<float> m_positions; ///< normalized, dimensions() per sample
    int m_samples = 0;
};

/// Which part of the space a field covers: two adverbs as the horizontal and vertical axes
/// (yAxis -1: a line over one adverb), the others pinned at `point`'s values.
struct FieldSlice
{
    int xAxis = 0;
    int yAxis = -1;
    std::vector<float> point; ///< normalized, one value per adverb; the axes' values unused
};

/// The samples' regions over a slice: each pixel has the colour of the sample with the
/// largest weight there (colours[s % colours.size()]) over white, the more opaque the larger
/// that weight is (from 1 / samples, where every sample weighs alike, to 1, on the sample).
/// Pixel centres span the axes' ranges: column i is at (i + 0.5) / width of the x axis,
/// row j at 1 - (j + 0.5) / height of the y axis (up), every row the same for a line.
/// `step` > 1 weights one pixel in step x step and fills the block with it (a coarse field
/// for a drag, step^2 times faster). Empty for a space without samples or dimensions.
/// Nothing is allocated per pixel (AdverbSpace::weigher()).
QImage regionField(const AdverbSpace &space, const FieldSlice &slice, QSize size,
                   std::span<const QRgb> colours, int step = 1);

/// Distinct colours for the samples, in sample order.
std::span<const QRgb> sampleColours();

} // namespace mpml3d::editor
