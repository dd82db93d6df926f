#pragma once

// Where a transition leaves natural limits (thesis 5.2.3.2, 5.2.4.1): per joint and variant,
// how far the motion strays beyond the junction interval [C_S, C_E] and how much the
// velocity jumps at the junctions J_S and J_E.

#include "transitionsamples.h"

#include <string>

namespace mpml3d::anim {

/// The numbers of one channel (a joint's rotation or translation) under one variant.
///
/// The band: the thesis bounds each degree of freedom by [C_S, C_E]. For a rotation the
/// band is the shortest arc from C_S to C_E, and the overshoot the largest angle between
/// the transition's rotation and the nearest rotation on that arc: for a joint that turns
/// about one axis it is exactly how far the angle leaves [C_S, C_E]. For a translation the
/// band is the segment from C_S to C_E, the overshoot the largest distance from it.
struct ChannelMetrics
{
    int joint = -1;
    bool translation = false;
    TransitionVariant variant = TransitionVariant::C1AL;
    float duration = 0;        ///< d_max of the variant (seconds)
    float channelDuration = 0; ///< the channel's own d_i (seconds); 0: it has no curve (holds)
    float gap = 0;             ///< angle (radians) or distance (metres) from C_S to C_E
    float overshoot = 0;       ///< radians or metres beyond the band (>= 0)
    float overshootTime = 0;   ///< when the overshoot is largest (seconds from the cut)
    /// overshoot / gap in percent; negative when the gap is below 1e-4 (then a percentage
    /// says nothing).
    float overshootPercent = 0;
    /// |velocity after - velocity before| at J_S (t = 0) and J_E (t = d): rad/s (body
    /// frame) or m/s, from one-sided differences over 1e-4 s on each side.
    float jumpStart = 0, jumpEnd = 0;
};

struct MetricsOptions
{
    int steps = 400; ///< samples of the transition where the overshoot is sought
};

/// The metrics of every joint's rotation and (where the skeleton translates it in either
/// configuration or the transition) translation, for each of `variants`, in that order:
/// variant-major, rotations of all joints then translations.
std::vector<ChannelMetrics> transitionMetrics(const TransitionStudy &study,
                                              std::span<const TransitionVariant> variants,
                                              const MetricsOptions &options = {});

/// Distance of `q` from the shortest arc between `a` and `b` (radians, [0, pi]).
float distanceFromArc(const glm::quat &q, const glm::quat &a, const glm::quat &b);
/// Distance of `p` from the segment between `a` and `b`.
float distanceFromSegment(const glm::vec3 &p, const glm::vec3 &a, const glm::vec3 &b);

/// The metrics as a table for people and scripts: a header line, then one tab-separated
/// row per channel and variant (joint, channel, variant, d_i, d_max, gap, overshoot in
/// degrees or millimetres and in % of the gap, the jumps in rad/s or m/s).
std::string metricsTable(const Skeleton &skeleton, const std::vector<ChannelMetrics> &metrics);

} // namespace mpml3d::anim
