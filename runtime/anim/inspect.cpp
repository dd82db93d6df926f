#include "inspect.h"

#include "quat.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace mpml3d::anim {

namespace {

std::string num(double v)
{
    return formatNumber(v);
}

struct Cursor
{
    std::string_view text;
    size_t pos = 0;
    void skipSpace()
    {
        while (pos < text.size() && std::isspace(static_cast<unsigned char>(text[pos])))
            ++pos;
    }
    bool eat(char c)
    {
        skipSpace();
        if (pos < text.size() && text[pos] == c) {
            ++pos;
            return true;
        }
        return false;
    }
    std::string name()
    {
        skipSpace();
        const size_t b = pos;
        while (pos < text.size() && (std::isalnum(static_cast<unsigned char>(text[pos])) ||
                                     text[pos] == '_' || text[pos] == '-'))
            ++pos;
        return std::string(text.substr(b, pos - b));
    }
    bool number(double &v)
    {
        skipSpace();
        // Decimal only (from_chars: no locale, hex, inf or nan), and in the range of a double.
        const char *b = text.data() + pos, *e = text.data() + text.size();
        const auto [end, ec] = std::from_chars(b, e, v);
        if (end == b || ec != std::errc() || !std::isfinite(v)) return false;
        pos += size_t(end - b);
        return true;
    }
    std::string at() const { return "column " + std::to_string(pos + 1) + ": "; }
};

} // namespace

std::string formatNumber(double v)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", std::abs(v) < 5e-10 ? 0.0 : v);
    return buf;
}

bool parseTrigger(std::string_view text, std::vector<TriggerCommand> &out, std::string *error)
{
    auto fail = [error](std::string m) {
        if (error) *error = std::move(m);
        return false;
    };
    out.clear();
    Cursor c{text};
    while (true) {
        c.skipSpace();
        if (c.pos >= text.size()) break;
        if (c.eat(';')) continue;
        TriggerCommand cmd;
        cmd.column = int(c.pos + 1);
        cmd.gesture = c.name();
        if (cmd.gesture.empty()) return fail(c.at() + "expected a gesture name or 'stop'");
        if (cmd.gesture == "stop") {
            cmd.stop = true;
            cmd.gesture.clear();
        } else if (c.eat('(')) {
            while (!c.eat(')')) {
                const std::string adverb = c.name();
                if (adverb.empty())
                    return fail(c.at() + "expected an adverb name, e.g. beat(speed=0.5)@0");
                if (!c.eat('=')) return fail(c.at() + "expected '=' after adverb '" + adverb + "'");
                double v;
                if (!c.number(v))
                    return fail(c.at() + "expected a number for adverb '" + adverb + "'");
                cmd.adverbs.emplace_back(adverb, float(v));
                if (!c.eat(',') && (c.skipSpace(), c.pos >= text.size() || text[c.pos] != ')'))
                    return fail(c.at() + "expected ',' or ')'");
            }
        }
        if (!cmd.stop && c.eat('*')) cmd.repeat = true;
        if (!c.eat('@')) return fail(c.at() + "expected '@TIME' after the command, e.g. beat@0.5");
        if (!c.number(cmd.time) || cmd.time < 0)
            return fail(c.at() + "expected a time in seconds (>= 0)");
        if (c.eat('!')) cmd.interrupt = true;
        c.skipSpace();
        if (c.pos < text.size() && text[c.pos] != ';')
            return fail(c.at() + "expected ';' between commands");
        out.push_back(std::move(cmd));
    }
    std::stable_sort(out.begin(), out.end(), [](const TriggerCommand &a, const TriggerCommand &b) {
        return a.time < b.time;
    });
    return true;
}

std::string checkTrigger(const Character &character, const std::vector<TriggerCommand> &commands)
{
    for (const TriggerCommand &c : commands) {
        if (c.stop) continue;
        const int g = character.findGesture(c.gesture);
        if (g < 0) {
            std::string names;
            for (int i = 0; i < character.gestureCount(); ++i)
                names += (i ? ", " : "") + character.verb(i)->name();
            return "column " + std::to_string(c.column) + ": unknown gesture '" + c.gesture +
                   "' (the catalog has " + names + ")";
        }
        const GestureDefinition &def = character.verb(g)->definition();
        for (const auto &[name, value] : c.adverbs) {
            bool found = false;
            std::string names;
            for (const AdverbDimension &a : def.adverbs) {
                found = found || a.name == name;
                names += (names.empty() ? "" : ", ") + a.name;
            }
            if (!found)
                return "column " + std::to_string(c.column) + ": gesture '" + c.gesture +
                       "' has no adverb '" + name + "' (" +
                       (names.empty() ? std::string("it has none") : "it has " + names) + ")";
        }
    }
    return {};
}

void runTrigger(
    std::shared_ptr<const Character> character, const std::vector<TriggerCommand> &commands,
    const TransitionSettings &settings, bool secondary, double rate, double duration,
    const std::function<void(const GestureChannel &, const std::vector<ChannelEvent> &)> &frame)
{
    GestureChannel channel(character);
    channel.setSettings(settings);
    channel.setSecondaryEnabled(secondary);
    const double dt = 1.0 / std::max(rate, 1.0);
    const double lastCommand = commands.empty() ? 0.0 : commands.back().time;
    const double limit = duration >= 0 ? duration : lastCommand + 60;
    size_t next = 0;
    std::vector<ChannelEvent> events;
    for (long step = 0;; ++step) {
        const double t = double(step) * dt;
        if (t > limit + 1e-9) break;
        events.clear();
        if (step > 0) channel.update(float(dt), &events);
        bool played = false;
        while (next < commands.size() && commands[next].time <= t + 1e-9) {
            const TriggerCommand &c = commands[next++];
            played = true;
            if (c.stop) {
                channel.stop();
                continue;
            }
            GestureRequest r;
            r.gesture = character->findGesture(c.gesture);
            if (r.gesture < 0) continue;
            const GestureDefinition &def = character->verb(r.gesture)->definition();
            for (const AdverbDimension &a : def.adverbs)
                r.adverbs.push_back(a.defaultValue);
            for (const auto &[name, value] : c.adverbs)
                for (size_t d = 0; d < def.adverbs.size(); ++d)
                    if (def.adverbs[d].name == name) r.adverbs[d] = value;
            r.interrupt = c.interrupt;
            r.repeat = c.repeat;
            channel.play(r);
        }
        if (played || step == 0) channel.update(0.0f, &events); // act on them now
        frame(channel, events);
        if (duration < 0 && next >= commands.size() &&
            channel.state() == GestureChannel::State::Rest && channel.queued().empty())
            break;
    }
}

std::string poseCsvHeader()
{
    return "t,joint,qw,qx,qy,qz,tx,ty,tz";
}

std::string poseCsvRows(const Skeleton &skeleton, const Pose &pose, double t,
                        std::string_view extra)
{
    std::string s;
    for (int j = 0; j < skeleton.size(); ++j) {
        const glm::quat &q = pose.rotations[size_t(j)];
        const glm::vec3 &p = pose.translations[size_t(j)];
        s += num(t) + "," + skeleton[j].name + "," + num(q.w) + "," + num(q.x) + "," + num(q.y) +
             "," + num(q.z) + "," + num(p.x) + "," + num(p.y) + "," + num(p.z);
        if (!extra.empty()) s += "," + std::string(extra);
        s += "\n";
    }
    return s;
}

std::string describeEvent(const ChannelEvent &e, const std::vector<const Verb *> &verbOfId)
{
    auto verb = [&](std::uint64_t id) -> const Verb * {
        return id < verbOfId.size() ? verbOfId[id] : nullptr;
    };
    auto who = [&](std::uint64_t id) {
        if (id == 0) return std::string("rest");
        const Verb *v = verb(id);
        return (v ? v->name() : std::string("?")) + "#" + std::to_string(id);
    };
    auto phaseName = [&](std::uint64_t id, int phase) {
        if (const Verb *v = verb(id))
            if (phase >= 0 && phase < int(v->phases().size()))
                return v->phases()[size_t(phase)].name;
        return "phase " + std::to_string(phase + 1);
    };
    std::string s = num(e.time);
    s.resize(std::max<size_t>(s.size(), 8), ' ');
    switch (e.type) {
    case ChannelEvent::GestureBegan:
        return s + " gesture.begin " + who(e.id);
    case ChannelEvent::GestureEnded:
        return s + " gesture.end " + who(e.id) + (e.interrupted ? " (interrupted)" : "");
    case ChannelEvent::PhaseBegan:
        return s + " phase.begin " + who(e.id) + " " + phaseName(e.id, e.phase);
    case ChannelEvent::PhaseEnded:
        return s + " phase.end " + who(e.id) + " " + phaseName(e.id, e.phase);
    case ChannelEvent::Repeated:
        return s + " repeat " + who(e.id);
    case ChannelEvent::TransitionBegan:
        return s + " transition.begin " + std::string(variantName(e.variant)) + " " +
               num(e.duration) + " s: " + who(e.id) + " -> " + who(e.target);
    case ChannelEvent::TransitionEnded:
        return s + " transition.end -> " + who(e.target);
    case ChannelEvent::InterruptDeferred:
        return s + " interrupt.deferred " + who(e.id) + " in vital phase " +
               phaseName(e.id, e.phase) + ": the interruption waits for the next non-vital phase";
    }
    return s;
}

std::string describeTransition(const Skeleton &skeleton, const Transition &tr)
{
    std::string s = "variant " + std::string(variantName(tr.variant())) + ", d_max " +
                    num(tr.duration()) + " s";
    if (tr.longestChannelDuration() > 0)
        s += " (longest channel " + num(tr.longestChannelDuration()) + " s before bounds)";
    s += "\n";
    auto q = [](const glm::quat &v) {
        return "(" + num(v.w) + " " + num(v.x) + " " + num(v.y) + " " + num(v.z) + ")";
    };
    auto v3 = [](const glm::vec3 &v) {
        return "(" + num(v.x) + " " + num(v.y) + " " + num(v.z) + ")";
    };
    for (const RotationCurve &c : tr.rotationCurves()) {
        const size_t i = size_t(c.joint);
        s += skeleton[c.joint].name + " rotation: d_i " + num(c.d) + " s, f_i " + num(c.f) + "\n";
        s += "  J_S " + q(tr.start().pose.rotations[i]) + " velocity " +
             v3(tr.start().velocity.angular[i]) + "\n";
        s += "  J_E " + q(tr.end().pose.rotations[i]) + " velocity " +
             v3(tr.end().velocity.angular[i]) + "\n";
        s += "  b0..b3 " + q(c.b[0]) + " " + q(c.b[1]) + " " + q(c.b[2]) + " " + q(c.b[3]) + "\n";
    }
    for (const TranslationCurve &c : tr.translationCurves()) {
        const size_t i = size_t(c.joint);
        s +=
            skeleton[c.joint].name + " translation: d_i " + num(c.d) + " s, f_i " + num(c.f) + "\n";
        s += "  J_S " + v3(tr.start().pose.translations[i]) + " velocity " +
             v3(tr.start().velocity.linear[i]) + "\n";
        s += "  J_E " + v3(tr.end().pose.translations[i]) + " velocity " +
             v3(tr.end().velocity.linear[i]) + "\n";
        s += "  b0..b3 " + v3(c.b[0]) + " " + v3(c.b[1]) + " " + v3(c.b[2]) + " " + v3(c.b[3]) +
             "\n";
    }
    return s;
}

std::string transitionCsv(const Skeleton &skeleton, const Transition &tr, double rate)
{
    std::string s = "t,joint,channel,c0,c1,c2,c3,d0,d1,d2\n";
    const Pose &target = tr.end().pose;
    Pose p = target, a = target, b = target;
    constexpr float h = 1e-4f;
    const int steps = std::max(1, int(std::ceil(double(tr.duration()) * rate)));
    for (int k = 0; k <= steps; ++k) {
        const float t = std::min(tr.duration(), float(double(k) / rate));
        tr.evaluate(t, &tr.start().pose, target, p);
        const float t0 = std::max(0.0f, t - h), t1 = std::min(tr.duration(), t + h);
        tr.evaluate(t0, &tr.start().pose, target, a);
        tr.evaluate(t1, &tr.start().pose, target, b);
        for (const RotationCurve &c : tr.rotationCurves()) {
            const size_t i = size_t(c.joint);
            const glm::quat &v = p.rotations[i];
            const glm::vec3 w = angularVelocity(a.rotations[i], b.rotations[i], t1 - t0);
            s += num(t) + "," + skeleton[c.joint].name + ",rotation," + num(v.w) + "," + num(v.x) +
                 "," + num(v.y) + "," + num(v.z) + "," + num(w.x) + "," + num(w.y) + "," +
                 num(w.z) + "\n";
        }
        for (const TranslationCurve &c : tr.translationCurves()) {
            const size_t i = size_t(c.joint);
            const glm::vec3 &v = p.translations[i];
            const glm::vec3 w = (b.translations[i] - a.translations[i]) / (t1 - t0);
            s += num(t) + "," + skeleton[c.joint].name + ",translation," + num(v.x) + "," +
                 num(v.y) + "," + num(v.z) + ",," + num(w.x) + "," + num(w.y) + "," + num(w.z) +
                 "\n";
        }
    }
    return s;
}

} // namespace mpml3d::anim
