#pragma once

// Headless inspection of the engine for authors and tests: what `mpml3d anim` prints.
// Text out, nothing else: tables for people, CSV for plots.

#include "channel.h"

#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace mpml3d::anim {

/// One command of a Gesture Trigger session (thesis 6.3.1).
struct TriggerCommand
{
    double time = 0;
    bool stop = false; ///< "stop@T": interrupt, transit to the next queued or rest
    std::string gesture;
    std::vector<std::pair<std::string, float>> adverbs;
    bool interrupt = false; ///< "!": anytime interruption instead of queueing
    bool repeat = false;    ///< "*": repeat mode
    int column = 1;         ///< where the command starts in the script (1-based)
};

/// Parses "beat@0; invite(amplitude=0.8)@0.5!; wave*@1; stop@2.4". Commands are separated
/// by ';', each NAME[(adverb=value, ...)][*]@TIME[!]. On error returns false and sets
/// `error` to "column N: what is wrong".
bool parseTrigger(std::string_view text, std::vector<TriggerCommand> &out, std::string *error);

/// Checks the commands against a character: unknown gestures or adverbs, with the names
/// that exist. Empty when all is well.
std::string checkTrigger(const Character &character, const std::vector<TriggerCommand> &commands);

/// Runs a session on a fresh channel at `rate` frames per second for `duration` seconds
/// (a negative duration: until the channel rests after the last command, at most 60 s
/// after it). A command at time T acts when the channel's clock reaches T (rounded up to
/// the frame). `frame` is called every frame with the channel and that frame's events.
void runTrigger(
    std::shared_ptr<const Character> character, const std::vector<TriggerCommand> &commands,
    const TransitionSettings &settings, bool secondary, double rate, double duration,
    const std::function<void(const GestureChannel &, const std::vector<ChannelEvent> &)> &frame);

/// A number as the inspection output writes it: 6 significant digits, no "-0".
std::string formatNumber(double v);

/// "t,joint,qw,qx,qy,qz,tx,ty,tz" header and one row per joint for a pose at time t.
std::string poseCsvHeader();
std::string poseCsvRows(const Skeleton &skeleton, const Pose &pose, double t,
                        std::string_view extra = {});

/// A readable line for a channel event ("0.5  transition.begin C1AL 0.43 s: beat#1 -> invite#2").
/// `verbOfId[id]` is the verb of the gesture with that id (nullptr for unknown ids).
std::string describeEvent(const ChannelEvent &event, const std::vector<const Verb *> &verbOfId);

/// A transition's inspection: per channel the junction values and velocities, control
/// points, d_i, f_i; d_max; then, in `csv`, values and derivatives (central differences
/// over 1e-4 s) at `rate` samples per second: "t,joint,channel,c0,c1,c2,c3,d0,d1,d2".
/// Rotations: quaternion w x y z and angular velocity (rad/s, body frame); translations:
/// x y z and velocity (m/s).
std::string describeTransition(const Skeleton &skeleton, const Transition &transition);
std::string transitionCsv(const Skeleton &skeleton, const Transition &transition, double rate);

} // namespace mpml3d::anim
