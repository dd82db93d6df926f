#include "gestures.h"

#include <cmath>

namespace mpml3d::generator {

using anim::GestureDefinition;
using glm::vec3;

namespace {

constexpr float kPi = 3.14159265358979f;

vec3 dir(float x, float y, float z)
{
    return glm::normalize(vec3(x, y, z));
}
vec3 rotateAbout(vec3 v, vec3 axis, float degrees)
{
    return rotationDeg(degrees, axis) * v;
}

// --- Hand shapes (degrees per joint on top of the relaxed rest curl; thumb first).
HandShape loose()
{
    return {{8, 12, 16, 20, 24}, 0};
}
HandShape open()
{
    return {{-8, -14, -14, -13, -12}, 6};
}
HandShape fist()
{
    return {{35, 70, 78, 80, 80}, -2};
}
HandShape pointing()
{
    return {{30, -15, 82, 86, 86}, -2};
}
HandShape cupped()
{
    return {{5, 22, 26, 30, 34}, 0};
}

/// The catalog under construction.
struct Builder
{
    const Rig &rig;
    GestureSet set;
    PoseParams rest;

    explicit Builder(const Rig &r) : rig(r), rest(r.restParams()) {}

    GestureDefinition &gesture(const std::string &name, anim::MotionType type,
                               const std::string &doc, std::vector<anim::AdverbDimension> adverbs)
    {
        GestureDefinition g;
        g.name = name;
        g.type = type;
        g.doc = doc;
        g.adverbs = std::move(adverbs);
        set.catalog.gestures.push_back(std::move(g));
        return set.catalog.gestures.back();
    }

    void sample(const std::string &gesture, const std::string &file, std::vector<float> position,
                const std::function<PoseParams(float)> &pose, const std::vector<PhaseSpec> &phases)
    {
        const std::string path = "animations/" + file + ".anim.xml";
        anim::Clip clip = bakeClip(rig, file, pose, phases, {"spine", "chest", "neck", "head"});
        set.files.push_back({path, std::move(clip)});
        for (GestureDefinition &g : set.catalog.gestures)
            if (g.name == gesture) g.samples.push_back({path, std::move(position), -1});
    }

    void sample(const std::string &gesture, const std::string &file, std::vector<float> position,
                const Timeline &timeline, const std::vector<PhaseSpec> &phases)
    {
        sample(
            gesture, file, std::move(position), [timeline](float t) { return timeline.at(t); },
            phases);
    }
};

using anim::MotionType;

// --- beat: a baton stroke of the right hand on the stressed word.

void addBeat(Builder &b)
{
    b.gesture(
        "beat", MotionType::Culmination,
        "A baton: the right hand rises in front of the body and beats down on the stressed word. "
        "speed shortens every phase, amplitude makes the beat larger and involves the head.",
        {{"speed", 0, 1, 0.5f}, {"amplitude", 0, 1, 0.5f}});
    for (int fast = 0; fast < 2; ++fast)
        for (int large = 0; large < 2; ++large) {
            const float a = float(large);
            const float prep = fast ? 0.34f : 0.56f, stroke = fast ? 0.28f : 0.45f,
                        retr = fast ? 0.42f : 0.66f;
            PoseParams ready = b.rest;
            ArmParams &r = ready.arm(Side::Right);
            r.wrist = {-0.19f, 1.04f + 0.05f * a, 0.19f + 0.04f * a};
            r.pole = dir(-0.6f, -0.6f, -0.5f);
            r.fingers = dir(0.25f, -0.05f + 0.1f * a, 1);
            r.palm = dir(0.85f, -0.45f, 0);
            r.hand = loose();
            r.clavicleForward = 3;
            ready.arm(Side::Left).wrist += vec3(0, 0.01f, 0.025f);
            ready.arm(Side::Left).hand = loose();
            ready.body.chest = {1, -2, 0};
            ready.body.head = {-1 - 2 * a, -2, 0};

            PoseParams lift = ready;
            lift.arm(Side::Right).wrist += vec3(0, 0.015f + 0.02f * a, -0.005f);
            lift.body.head.x -= 1 + a;

            const float drop = 0.05f + 0.08f * a;
            PoseParams hit = ready;
            hit.arm(Side::Right).wrist += vec3(0.005f, -drop, 0.02f);
            hit.arm(Side::Right).fingers = dir(0.25f, -0.45f - 0.35f * a, 1);
            hit.arm(Side::Right).hand = cupped();
            hit.body.chest = {2 + 2 * a, -3, 0};
            hit.body.head = {3 + 5 * a, -3, 0};
            hit.body.neck = {1 + a, 0, 0};

            PoseParams rebound = ready;
            rebound.arm(Side::Right).wrist += vec3(0.003f, -0.6f * drop, 0.012f);
            rebound.arm(Side::Right).fingers = dir(0.25f, -0.2f - 0.1f * a, 1);
            rebound.body.chest = {1.5f + a, -2.5f, 0};
            rebound.body.head = {1 + 2 * a, -2.5f, 0};

            Timeline tl;
            tl.handLag = fast ? 0.04f : 0.06f;
            tl.keys = {{0, b.rest},
                       {prep, ready},
                       {prep + 0.30f * stroke, lift, true},
                       {prep + 0.55f * stroke, hit},
                       {prep + stroke, rebound},
                       {prep + stroke + retr, b.rest}};
            const std::string name =
                std::string("beat_") + (fast ? "fast" : "slow") + "_" + (large ? "large" : "small");
            b.sample("beat", name, {float(fast), a}, tl,
                     {{"preparation", prep},
                      {"stroke", prep + stroke, true},
                      {"retraction", prep + stroke + retr}});
        }
}

// --- wave: the raised right hand waves; the stroke is one cycle that repeats seamlessly.

void addWave(Builder &b)
{
    b.gesture(
        "wave", MotionType::Motion,
        "Waving hello with the raised right hand. The stroke is one wave cycle that starts and "
        "ends "
        "in the same pose, so it can be repeated. speed shortens the cycle, amplitude widens it.",
        {{"speed", 0, 1, 0.5f}, {"amplitude", 0, 1, 0.5f}});
    for (int fast = 0; fast < 2; ++fast)
        for (int large = 0; large < 2; ++large) {
            const float a = float(large);
            const float prep = fast ? 0.45f : 0.65f, cycle = fast ? 0.62f : 1.0f,
                        retr = fast ? 0.5f : 0.75f;
            const float swing = 0.035f + 0.035f * a, tilt = 14 + 14 * a;
            PoseParams center = b.rest;
            ArmParams &r = center.arm(Side::Right);
            r.wrist = {-0.30f, 1.47f, 0.09f};
            r.pole =
                dir(-0.7f, -0.35f,
                    -0.6f); // out and back: away from the arm's sweep, so the elbow never flips
            r.fingers = dir(-0.08f, 1, 0.05f);
            r.palm = dir(0, 0, 1);
            r.hand = open();
            r.clavicleUp = 9;
            r.clavicleForward = 4;
            center.body.chest = {-1, -4, 1.5f};
            center.body.head = {-2, -6, -3};
            center.arm(Side::Left).hand = loose();
            // The cycle: cos() starts at one extreme with zero velocity; the hand follows the
            // forearm a little later (drag), with the same period, so the cycle closes.
            auto cyclePose = [=](float u) {
                PoseParams p = center;
                const float c = std::cos(2 * kPi * u / cycle),
                            cl = std::cos(2 * kPi * (u - 0.09f * cycle) / cycle);
                p.arm(Side::Right).wrist += vec3(swing * c, -0.008f * (1 - c * c), 0);
                p.arm(Side::Right).fingers =
                    rotateAbout(center.arm(Side::Right).fingers, {0, 0, 1}, -tilt * cl);
                p.arm(Side::Right).palm =
                    rotateAbout(center.arm(Side::Right).palm, {0, 0, 1}, -tilt * cl);
                p.body.head.z += 1.0f * c;
                return p;
            };
            // On the way up and down the hand passes a forward-pointing key: fingers that
            // turned from down to up in one interpolation would pass through no direction at
            // all and flip the hand.
            Timeline straight;
            straight.keys = {{0, b.rest}, {1, cyclePose(0)}};
            PoseParams mid = straight.at(0.5f);
            mid.arm(Side::Right).fingers = dir(-0.05f, 0, 1);
            mid.arm(Side::Right).palm = b.rest.arm(Side::Right).palm;
            Timeline in, out;
            in.handLag = out.handLag = 0.05f;
            in.keys = {{0, b.rest}, {0.5f * prep, mid, true}, {prep, cyclePose(0)}};
            out.keys = {{prep + cycle, cyclePose(cycle)},
                        {prep + cycle + 0.5f * retr, mid, true},
                        {prep + cycle + retr, b.rest}};
            auto pose = [=](float t) {
                if (t <= prep) return in.at(t);
                if (t <= prep + cycle) return cyclePose(t - prep);
                return out.at(t);
            };
            const std::string name =
                std::string("wave_") + (fast ? "fast" : "slow") + "_" + (large ? "large" : "small");
            b.sample("wave", name, {float(fast), a}, pose,
                     {{"preparation", prep},
                      {"stroke", prep + cycle, true},
                      {"retraction", prep + cycle + retr}});
        }
}

// --- point: the right index finger points in a direction.

void addPoint(Builder &b)
{
    b.gesture(
        "point", MotionType::Culmination,
        "Points with the right index finger. direction runs from the character's left (0) over "
        "straight ahead (0.5) to its right (1), height from low (0) to high (1).",
        {{"direction", 0, 1, 0.5f}, {"height", 0, 1, 0.5f}});
    const vec3 shoulder = b.rig.rest("upperArm_R");
    const char *dirNames[3] = {"left", "ahead", "right"};
    for (int d = 0; d < 3; ++d)
        for (int h = 0; h < 2; ++h) {
            const float direction = 0.5f * float(d), height = float(h);
            const float yaw = glm::mix(32.0f, -70.0f, direction),
                        pitch = glm::mix(-22.0f, 28.0f, height);
            const vec3 aim(std::sin(glm::radians(yaw)) * std::cos(glm::radians(pitch)),
                           std::sin(glm::radians(pitch)),
                           std::cos(glm::radians(yaw)) * std::cos(glm::radians(pitch)));
            PoseParams target = b.rest;
            ArmParams &r = target.arm(Side::Right);
            r.wrist = shoulder + vec3(0, -0.03f, 0.03f) + aim * 0.46f;
            r.pole = dir(-0.7f, -0.7f, -0.1f);
            r.fingers = aim;
            r.palm = glm::normalize(vec3(0.45f, -1, 0) - glm::dot(vec3(0.45f, -1, 0), aim) * aim);
            r.hand = pointing();
            r.clavicleForward = 5;
            r.clavicleUp = 2 + 6 * height;
            target.body.chest = {0, 0.15f * yaw, 0};
            target.body.neck = {0, 0.15f * yaw, 0};
            target.body.head = {-0.3f * pitch, 0.25f * yaw, 0};
            target.body.eyes = {0.3f * yaw, 0.3f * pitch};
            target.arm(Side::Left).hand = loose();
            PoseParams approach = target;
            approach.arm(Side::Right).wrist = shoulder + vec3(0, -0.06f, 0.02f) + aim * 0.40f;
            approach.arm(Side::Right).hand = fist();
            PoseParams settle = target;
            settle.arm(Side::Right).wrist -= aim * 0.01f;

            const float prep = 0.5f, stroke = 0.8f, retr = 0.65f;
            Timeline tl;
            tl.keys = {{0, b.rest},
                       {prep, approach},
                       {prep + 0.18f, target},
                       {prep + stroke, settle},
                       {prep + stroke + retr, b.rest}};
            b.sample("point", std::string("point_") + dirNames[d] + "_" + (h ? "high" : "low"),
                     {direction, height}, tl,
                     {{"preparation", prep},
                      {"stroke", prep + stroke, true},
                      {"retraction", prep + stroke + retr}});
        }
}

// --- invite: the open right palm is offered to the listener.

void addInvite(Builder &b)
{
    b.gesture(
        "invite", MotionType::Culmination,
        "Offers the open right palm to the listener (\"please\", \"go ahead\"). With amplitude the "
        "hand reaches further and the left hand joins in.",
        {{"amplitude", 0, 1, 0.5f}});
    for (int large = 0; large < 2; ++large) {
        const float a = float(large);
        PoseParams offer = b.rest;
        ArmParams &r = offer.arm(Side::Right);
        r.wrist = {-0.22f - 0.03f * a, 1.05f + 0.02f * a, 0.25f + 0.08f * a};
        r.pole = dir(-0.6f, -0.75f, -0.3f);
        r.fingers = dir(-0.35f, 0.02f, 1);
        r.palm = dir(0, 1, 0);
        r.hand = open();
        r.clavicleForward = 4 + 3 * a;
        ArmParams &l = offer.arm(Side::Left);
        l.wrist =
            glm::mix(b.rest.arm(Side::Left).wrist, vec3(0.21f, 0.98f, 0.20f), 0.3f + 0.7f * a);
        l.pole = dir(0.6f, -0.75f, -0.3f);
        l.fingers = glm::normalize(
            glm::mix(b.rest.arm(Side::Left).fingers, dir(0.3f, -0.1f, 1), 0.3f + 0.7f * a));
        l.palm = glm::normalize(
            glm::mix(b.rest.arm(Side::Left).palm, dir(-0.2f, 1, 0), 0.3f + 0.7f * a));
        l.hand = a > 0 ? open() : loose();
        offer.body.chest = {3 + 2 * a, -3, 0};
        offer.body.head = {2, -5, -3 - 2 * a};
        PoseParams rise = offer;
        rise.arm(Side::Right).wrist += vec3(0.03f, -0.03f, -0.07f);
        rise.arm(Side::Right).palm = dir(0.6f, 0.6f, 0);
        rise.arm(Side::Right).hand = cupped();
        rise.arm(Side::Left).wrist = glm::mix(b.rest.arm(Side::Left).wrist, l.wrist, 0.6f);
        PoseParams settle = offer;
        settle.arm(Side::Right).wrist += vec3(-0.01f, -0.01f, 0.015f);
        settle.body.head.x += 1;
        const float prep = 0.55f + 0.1f * a, stroke = 0.8f, retr = 0.7f;
        Timeline tl;
        tl.keys = {{0, b.rest},
                   {prep, rise},
                   {prep + 0.35f, offer},
                   {prep + stroke, settle},
                   {prep + stroke + retr, b.rest}};
        b.sample("invite", std::string("invite_") + (large ? "large" : "small"), {a}, tl,
                 {{"preparation", prep},
                  {"stroke", prep + stroke, true},
                  {"retraction", prep + stroke + retr}});
    }
}

// --- shrug: shoulders up, forearms out, palms up.

void addShrug(Builder &b)
{
    b.gesture("shrug", MotionType::Culmination,
              "\"I don't know\": both shoulders rise, the forearms turn out with the palms up and "
              "the head "
              "tilts. amplitude raises the shoulders higher and opens the arms wider.",
              {{"amplitude", 0, 1, 0.5f}});
    for (int large = 0; large < 2; ++large) {
        const float a = float(large);
        PoseParams peak = b.rest;
        for (Side side : {Side::Left, Side::Right}) {
            const float s = sideSign(side);
            ArmParams &arm = peak.arm(side);
            arm.wrist = {s * (0.27f + 0.05f * a), 0.99f + 0.04f * a, 0.13f + 0.04f * a};
            arm.pole = dir(s * 0.3f, -1, -0.45f);
            arm.fingers = dir(s * 0.75f, 0.05f, 0.65f);
            arm.palm = dir(0, 1, 0);
            arm.hand = open();
            arm.clavicleUp = 8 + 8 * a;
            arm.clavicleForward = 4;
        }
        peak.body.chest = {-2, 0, 0};
        peak.body.neck = {-2, 0, 2};
        peak.body.head = {-2 - 2 * a, 3, 5 + 3 * a};
        peak.body.eyes = {0, 4};
        PoseParams held = peak;
        for (ArmParams &arm : held.arms) {
            arm.clavicleUp -= 2;
            arm.wrist.y -= 0.01f;
        }
        held.body.head.z -= 1;
        const float prep = 0.38f, stroke = 0.62f, retr = 0.62f;
        Timeline tl;
        tl.keys = {
            {0, b.rest}, {prep, peak}, {prep + stroke, held}, {prep + stroke + retr, b.rest}};
        b.sample("shrug", std::string("shrug_") + (large ? "large" : "small"), {a}, tl,
                 {{"preparation", prep},
                  {"stroke", prep + stroke, true},
                  {"retraction", prep + stroke + retr}});
    }
}

// --- nod: the head nods (yes).

void addNod(Builder &b)
{
    b.gesture("nod", MotionType::Culmination,
              "Nods in agreement: down, a little up, down again. amplitude deepens it.",
              {{"amplitude", 0, 1, 0.5f}});
    for (int large = 0; large < 2; ++large) {
        const float a = 7 + 9 * float(large);
        auto head = [&](float pitch) {
            PoseParams p = b.rest;
            p.body.neck = {0.4f * pitch, 0, 0};
            p.body.head = {0.6f * pitch, 0, 0};
            p.body.chest = {0.08f * pitch, 0, 0};
            p.body.eyes = {0, 0.3f * pitch};
            return p;
        };
        const float prep = 0.16f, stroke = 0.78f, retr = 0.3f;
        Timeline tl;
        tl.handLag = 0;
        tl.keys = {{0, b.rest},
                   {prep, head(-0.2f * a)},
                   {prep + 0.24f, head(a)},
                   {prep + 0.46f, head(0.1f * a), true},
                   {prep + 0.64f, head(0.6f * a)},
                   {prep + stroke, head(0.15f * a)},
                   {prep + stroke + retr, b.rest}};
        b.sample("nod", std::string("nod_") + (large ? "large" : "small"), {float(large)}, tl,
                 {{"preparation", prep},
                  {"stroke", prep + stroke, true},
                  {"retraction", prep + stroke + retr}});
    }
}

// --- think: right hand to the chin, the left arm across the waist under the right elbow.

void addThink(Builder &b)
{
    b.gesture(
        "think", MotionType::Posture,
        "Pondering: the right hand goes to the chin, the left forearm rests across the waist under "
        "the right elbow, the eyes look up and aside.",
        {});
    PoseParams hold = b.rest;
    ArmParams &r = hold.arm(Side::Right);
    r.wrist = {-0.045f, 1.385f, 0.110f};
    r.pole = dir(-0.25f, -1, 0.15f);
    r.fingers = dir(0.35f, 0.85f, 0.35f);
    r.palm = dir(0.9f, -0.3f, -0.1f);
    r.hand = {{20, 45, 75, 85, 90}, -3};
    r.clavicleForward = 6;
    ArmParams &l = hold.arm(Side::Left);
    l.wrist = {-0.05f, 1.11f, 0.155f};
    l.pole = dir(0.7f, -0.6f, -0.3f);
    l.fingers = dir(-1, 0.2f, -0.1f);
    l.palm = dir(0, 1, 0.25f);
    l.hand = cupped();
    l.clavicleForward = 4;
    hold.body.chest = {2, -4, 0};
    hold.body.neck = {2, -3, 0};
    hold.body.head = {-4, -6, -5};
    hold.body.eyes = {14, 10};
    PoseParams midway = b.rest;
    midway.arm(Side::Right).wrist = {-0.17f, 1.13f, 0.22f};
    midway.arm(Side::Right).pole = dir(-0.4f, -1, -0.2f);
    midway.arm(Side::Right).fingers = dir(0.2f, 0.3f, 1);
    midway.arm(Side::Right).palm = dir(0.9f, 0, -0.2f);
    midway.arm(Side::Right).hand = loose();
    midway.arm(Side::Left).wrist = {0.11f, 0.99f, 0.20f};
    midway.arm(Side::Left).pole = dir(0.7f, -0.6f, -0.3f);
    midway.arm(Side::Left).fingers = dir(-0.6f, -0.2f, 0.8f);
    midway.arm(Side::Left).palm = dir(-0.5f, 0.8f, 0);
    midway.body.head = {-1, -2, -2};
    PoseParams later = hold;
    later.body.head = {-5, -8, -6};
    later.body.eyes = {17, 8};
    later.arm(Side::Right).wrist += vec3(0.004f, 0.004f, 0);
    const float prep = 0.8f, holdEnd = prep + 2.0f, retr = 0.85f;
    Timeline tl;
    tl.keys = {{0, b.rest},
               {0.45f, midway, true},
               {prep, hold},
               {prep + 1.2f, later},
               {holdEnd, hold},
               {holdEnd + 0.45f, midway, true},
               {holdEnd + retr, b.rest}};
    b.sample("think", "think", {}, tl,
             {{"preparation", prep}, {"hold", holdEnd, true}, {"retraction", holdEnd + retr}});
}

// --- restPose: a short hold in the rest pose.

void addRestPose(Builder &b)
{
    b.gesture("restPose", MotionType::Posture,
              "Stands relaxed with the arms hanging beside the torso.", {});
    Timeline tl;
    tl.keys = {{0, b.rest}, {1, b.rest}};
    b.sample("restPose", "restPose", {}, tl,
             {{"preparation", 0.2f}, {"hold", 0.8f, true}, {"retraction", 1.0f}});
}

// --- armsFolded: the arms fold on the chest (vital: arms cross each other and the torso).

void addArmsFolded(Builder &b)
{
    b.gesture("armsFolded", MotionType::Posture,
              "Folds the arms on the chest, the right forearm over the left. Folding, holding and "
              "unfolding "
              "are vital: an interruption waits until the arms are apart again.",
              {});
    PoseParams folded = b.rest;
    ArmParams &r = folded.arm(Side::Right), &l = folded.arm(Side::Left);
    r.wrist = {0.085f, 1.215f, 0.205f};
    r.pole = dir(-0.5f, -0.8f, -0.1f);
    r.fingers = dir(1, 0.05f, -0.45f);
    r.palm = dir(0.1f, 0, -1);
    r.hand = {{10, 30, 35, 40, 45}, 0};
    r.clavicleForward = 8;
    l.wrist = {-0.095f, 1.165f, 0.155f};
    l.pole = dir(0.5f, -0.8f, -0.1f);
    l.fingers = dir(-1, 0, -0.5f);
    l.palm = dir(0, 0.2f, -1);
    l.hand = {{10, 40, 45, 50, 55}, 0};
    l.clavicleForward = 7;
    folded.body.chest = {-1, 0, 0};
    folded.body.head = {-2, 2, 1};
    PoseParams forward = b.rest;
    for (Side side : {Side::Left, Side::Right}) {
        const float s = sideSign(side);
        forward.arm(side).wrist = {s * 0.2f, 0.96f, 0.13f};
        forward.arm(side).pole = dir(s * 0.5f, -0.8f, -0.3f);
        forward.arm(side).fingers = dir(-s * 0.2f, -0.4f, 1);
        forward.arm(side).palm = dir(-s, 0, 0);
    }
    PoseParams crossing = folded;
    crossing.arm(Side::Left).wrist = {0.02f, 1.12f, 0.215f};
    crossing.arm(Side::Right).wrist = {-0.12f, 1.15f, 0.265f};
    crossing.arm(Side::Right).fingers = dir(0.6f, 0, 0.8f);
    PoseParams breath = folded;
    breath.body.chest = {-1.8f, 0, 0};
    breath.body.head = {-1.5f, 3, 1.5f};
    const float prep = 0.35f, fold = 1.05f, hold = 2.65f, unfold = 3.3f, end = 3.8f;
    Timeline tl;
    tl.keys = {
        {0, b.rest},     {prep, forward, true}, {0.72f, crossing, true}, {fold, folded},
        {1.85f, breath}, {hold, folded},        {2.95f, crossing, true}, {unfold, forward, true},
        {end, b.rest}};
    b.sample("armsFolded", "armsFolded", {}, tl,
             {{"preparation", prep},
              {"fold", fold, false, true},
              {"hold", hold, true, true},
              {"unfold", unfold, false, true},
              {"retraction", end}});
}

// --- handsBehindBack: the right hand holds the left wrist behind the back.

void addHandsBehindBack(Builder &b)
{
    b.gesture(
        "handsBehindBack", MotionType::Posture,
        "Clasps the hands behind the back. Reaching back and returning are vital, the hold is a "
        "vital hold that an interruption skips.",
        {});
    PoseParams behind = b.rest;
    ArmParams &r = behind.arm(Side::Right), &l = behind.arm(Side::Left);
    l.wrist = {0.055f, 0.985f, -0.16f};
    l.pole = dir(0.8f, -0.3f, -0.5f);
    l.fingers = dir(-0.55f, -0.8f, -0.15f);
    l.palm = dir(0, 0, -1);
    l.hand = loose();
    r.wrist = {-0.045f, 0.975f, -0.175f};
    r.pole = dir(-0.8f, -0.3f, -0.5f);
    r.fingers = dir(0.85f, -0.45f, 0);
    r.palm = dir(0, 0.2f, 1);
    r.hand = {{30, 50, 55, 60, 60}, 0};
    behind.body.chest = {-2, 0, 0};
    behind.body.head = {-2, 0, 0};
    PoseParams outward = b.rest, passing = b.rest;
    for (Side side : {Side::Left, Side::Right}) {
        const float s = sideSign(side);
        outward.arm(side).wrist = {s * 0.235f, 0.86f, -0.06f};
        outward.arm(side).pole = dir(s * 0.6f, -0.3f, -0.7f);
        outward.arm(side).fingers = dir(s * 0.1f, -1, -0.2f);
        outward.arm(side).palm = dir(-s, 0, 0.3f);
        passing.arm(side).wrist = {s * 0.25f, 0.93f, -0.12f};
        passing.arm(side).pole = dir(s * 0.8f, -0.3f, -0.5f);
        passing.arm(side).fingers = dir(-s * 0.3f, -1, -0.2f);
        passing.arm(side).palm = dir(-s * 0.5f, 0, -1);
        passing.arm(side).hand = loose();
    }
    passing.body.chest = {-1, 0, 0};
    PoseParams proud = behind;
    proud.body.chest = {-3, 0, 0};
    proud.body.head = {-3, 2, 0};
    const float prep = 0.35f, reach = 1.0f, hold = 2.45f, ret = 3.05f, end = 3.45f;
    Timeline tl;
    tl.keys = {{0, b.rest},   {prep, outward, true}, {0.68f, passing, true}, {reach, behind},
               {1.7f, proud}, {hold, behind},        {2.75f, passing, true}, {ret, outward, true},
               {end, b.rest}};
    b.sample("handsBehindBack", "handsBehindBack", {}, tl,
             {{"preparation", prep},
              {"reach", reach, false, true},
              {"hold", hold, true, false, true},
              {"return", ret, false, true},
              {"retraction", end}});
}

// --- sway: breathing and weight shift, the secondary motion.

anim::Clip makeSway(const Rig &rig)
{
    const PoseParams rest = rig.restParams();
    constexpr float period = 8.0f; // every component repeats within it
    auto pose = [rest](float t) {
        PoseParams p = rest;
        const float w = 2 * kPi * t / period;
        const float breath = 0.5f - 0.5f * std::cos(2 * w); // two breaths per loop
        const float shift = std::sin(w);
        p.body.hipsShift = {0.007f * shift, -0.0004f * breath, 0.002f * std::sin(w + 1.1f)};
        p.body.pelvis = {0.3f * std::sin(w + 0.5f), 0.5f * std::sin(w + 1.2f), 0.35f * shift};
        p.body.spine = {-0.3f * breath, -0.3f * std::sin(w + 1.2f), -0.4f * shift};
        p.body.chest = {-0.9f * breath, 0.2f * std::sin(2 * w + 0.4f), -0.35f * shift};
        p.body.neck = {0.5f * breath, 0.4f * std::sin(w + 2.0f), 0.1f * shift};
        p.body.head = {0.4f * breath + 0.3f * std::sin(3 * w), 0.6f * std::sin(w + 2.6f),
                       0.2f * std::sin(2 * w + 1)};
        for (ArmParams &a : p.arms)
            a.clavicleUp = 0.7f * breath;
        return p;
    };
    return bakeClip(rig, "sway", pose, {{"loop", period, true}}, {}, 15.0f, 0.05f);
}

} // namespace

GestureSet makeGestures(const Rig &rig, const std::string &modelFile)
{
    Builder b(rig);
    b.set.catalog.model = modelFile;
    addRestPose(b);
    addBeat(b);
    addWave(b);
    addPoint(b);
    addInvite(b);
    addShrug(b);
    addNod(b);
    addThink(b);
    addArmsFolded(b);
    addHandsBehindBack(b);
    b.set.catalog.secondary = "animations/sway.anim.xml";
    b.set.files.push_back({b.set.catalog.secondary, makeSway(rig)});
    return b.set;
}

} // namespace mpml3d::generator
