#include "body.h"

#include "meshbuilder.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::generator {

using glm::vec3;

Profile::Profile(std::initializer_list<std::pair<float, float>> points) : m_points(points) {}

float Profile::operator()(float x) const
{
    const auto &p = m_points;
    if (x <= p.front().first) return p.front().second;
    if (x >= p.back().first) return p.back().second;
    size_t i = 0;
    while (x > p[i + 1].first)
        ++i;
    const float x0 = p[i].first, x1 = p[i + 1].first, h = x1 - x0;
    auto slope = [&](size_t k) {
        if (k == 0 || k + 1 == p.size()) return 0.0f;
        return (p[k + 1].second - p[k - 1].second) / (p[k + 1].first - p[k - 1].first);
    };
    const float t = (x - x0) / h, t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p[i].second + (t3 - 2 * t2 + t) * h * slope(i) +
           (-2 * t3 + 3 * t2) * p[i + 1].second + (t3 - t2) * h * slope(i + 1);
}

namespace {

// --- Torso: one profile from the crotch to the base of the neck, split into the trousers'
// pelvis and the shirt.
const Profile kTorsoHalfWidth{{0.80f, 0.115f}, {0.86f, 0.158f},  {0.92f, 0.171f}, {0.98f, 0.166f},
                              {1.04f, 0.147f}, {1.10f, 0.136f},  {1.17f, 0.140f}, {1.24f, 0.150f},
                              {1.30f, 0.158f}, {1.35f, 0.164f},  {1.39f, 0.166f}, {1.42f, 0.150f},
                              {1.45f, 0.110f}, {1.475f, 0.070f}, {1.49f, 0.052f}};
const Profile kTorsoFront{{0.80f, 0.070f}, {0.86f, 0.083f}, {0.92f, 0.088f}, {0.98f, 0.086f},
                          {1.04f, 0.086f}, {1.10f, 0.089f}, {1.17f, 0.095f}, {1.24f, 0.108f},
                          {1.30f, 0.112f}, {1.35f, 0.100f}, {1.39f, 0.083f}, {1.43f, 0.066f},
                          {1.47f, 0.052f}, {1.50f, 0.045f}};
const Profile kTorsoBack{{0.80f, 0.075f}, {0.86f, 0.108f}, {0.92f, 0.117f}, {0.98f, 0.101f},
                         {1.04f, 0.086f}, {1.10f, 0.082f}, {1.17f, 0.085f}, {1.24f, 0.090f},
                         {1.30f, 0.095f}, {1.35f, 0.095f}, {1.39f, 0.089f}, {1.43f, 0.072f},
                         {1.47f, 0.056f}, {1.50f, 0.046f}};
const Profile kTorsoCenterZ{{0.80f, 0.0f},    {0.92f, -0.005f}, {1.04f, 0.0f},
                            {1.17f, -0.005f}, {1.30f, 0.0f},    {1.35f, -0.008f},
                            {1.39f, -0.015f}, {1.47f, -0.022f}, {1.50f, -0.020f}};
const Profile kTorsoExponent{
    {0.80f, 2.2f}, {0.95f, 2.4f}, {1.10f, 2.3f}, {1.30f, 2.7f}, {1.45f, 2.2f}};

std::vector<Ring> torsoRings(float y0, float y1, int count, float inflate)
{
    std::vector<Ring> rings;
    for (int k = 0; k < count; ++k) {
        const float y = y0 + (y1 - y0) * float(k) / float(count - 1);
        Ring r;
        r.center = {0, y, kTorsoCenterZ(y)};
        r.axisX = {1, 0, 0};
        r.axisY = {0, 0, 1};
        r.rx = kTorsoHalfWidth(y) + inflate;
        r.ryPos = kTorsoFront(y) + inflate;
        r.ryNeg = kTorsoBack(y) + inflate;
        r.exponent = kTorsoExponent(y);
        r.s = y;
        rings.push_back(r);
    }
    return rings;
}

Influences torsoWeights(const Rig &rig, vec3 p)
{
    const WeightChain chain(
        {rig.joint("hips"), rig.joint("spine"), rig.joint("chest"), rig.joint("neck")},
        {rig.rest("spine").y + 0.01f, rig.rest("chest").y, rig.rest("neck").y},
        {0.07f, 0.09f, 0.03f});
    Influences w = chain.at(p.y);
    const Side side = p.x >= 0 ? Side::Left : Side::Right;
    const float ax = std::abs(p.x);
    // The pelvis below the hip joints follows the thighs a little.
    const float thigh = 0.45f * smoothstep(0.91f, 0.82f, p.y) * smoothstep(0.02f, 0.09f, ax);
    w = w.blend(Influences(rig.joint(sided("thigh", side))), thigh);
    // The upper lateral chest follows the clavicle, the armpit region the upper arm.
    const float clavicle = 0.8f * smoothstep(0.04f, 0.15f, ax) * smoothstep(1.26f, 1.38f, p.y);
    w = w.blend(Influences(rig.joint(sided("shoulder", side))), clavicle);
    const float arm = 0.5f * smoothstep(0.12f, 0.17f, ax) * smoothstep(1.24f, 1.36f, p.y);
    return w.blend(Influences(rig.joint(sided("upperArm", side))), arm);
}

void addTorso(const Rig &rig, MeshBuilder &shirt, MeshBuilder &trousers)
{
    auto weight = [&](vec3 p, const Ring &) { return torsoWeights(rig, p); };
    trousers.loft(torsoRings(0.80f, 1.07f, 14, 0.0f), 32, 0.035f, 0, weight);
    shirt.loft(torsoRings(1.02f, 1.49f, 26, 0.006f), 32, 0, 0.015f, weight);
}

// --- Limbs.

void addSleeve(const Rig &rig, Side side, MeshBuilder &shirt)
{
    const vec3 S = rig.rest(sided("upperArm", side)), E = rig.rest(sided("forearm", side)),
               W = rig.rest(sided("hand", side));
    const float se = glm::length(E - S), ew = glm::length(W - E);
    const Profile radius{{-0.03f, 0.049f},     {0.0f, 0.053f},       {0.07f, 0.049f},
                         {0.16f, 0.044f},      {se - 0.03f, 0.038f}, {se, 0.037f},
                         {se + 0.06f, 0.039f}, {se + 0.16f, 0.034f}, {se + ew, 0.031f}};
    const WeightChain chain({rig.joint(sided("shoulder", side)), rig.joint(sided("upperArm", side)),
                             rig.joint(sided("forearm", side))},
                            {-0.025f, se}, {0.035f, 0.045f});
    const std::vector<Ring> rings =
        ringsAlong({S, E, W}, -0.03f, se + ew - 0.01f, 28, {0, 0, 1}, [&](Ring &r, float s) {
            r.rx = radius(s);
            r.ryPos = radius(s) * 0.95f;
            r.ryNeg = radius(s) * 1.02f;
        });
    shirt.loft(rings, 16, 0.035f, 0.004f, [&](vec3, const Ring &r) { return chain.at(r.s); });
}

void addLeg(const Rig &rig, Side side, MeshBuilder &trousers)
{
    const vec3 H = rig.rest(sided("thigh", side)), K = rig.rest(sided("shin", side)),
               A = rig.rest(sided("foot", side));
    const float hk = glm::length(K - H), ka = glm::length(A - K);
    const Profile radius{{-0.07f, 0.072f},     {0.0f, 0.084f},       {0.10f, 0.080f},
                         {0.25f, 0.068f},      {hk - 0.03f, 0.055f}, {hk, 0.053f},
                         {hk + 0.11f, 0.057f}, {hk + 0.22f, 0.053f}, {hk + 0.32f, 0.048f},
                         {hk + ka, 0.050f}};
    const WeightChain chain(
        {rig.joint("hips"), rig.joint(sided("thigh", side)), rig.joint(sided("shin", side))},
        {0.02f, hk}, {0.08f, 0.05f});
    const std::vector<Ring> rings =
        ringsAlong({H, K, A}, -0.07f, hk + ka - 0.02f, 30, {0, 0, 1}, [&](Ring &r, float s) {
            r.rx = radius(s) * 0.96f;
            r.ryPos = radius(s);
            r.ryNeg = radius(s) * 1.04f;
        });
    trousers.loft(rings, 20, 0.03f, 0.004f, [&](vec3, const Ring &r) { return chain.at(r.s); });
}

void addShoe(const Rig &rig, Side side, MeshBuilder &shoes)
{
    const float s = sideSign(side);
    const vec3 ankle = rig.rest(sided("foot", side)), ball = rig.rest(sided("toe", side));
    const Profile top{{-0.085f, 0.085f}, {-0.04f, 0.105f}, {0.0f, 0.098f}, {0.06f, 0.074f},
                      {0.12f, 0.052f},   {0.17f, 0.042f},  {0.19f, 0.036f}};
    const Profile width{{-0.085f, 0.032f}, {-0.04f, 0.040f}, {0.02f, 0.044f},
                        {0.08f, 0.049f},   {0.13f, 0.051f},  {0.19f, 0.040f}};
    std::vector<Ring> rings;
    const int count = 18;
    for (int k = 0; k < count; ++k) {
        const float z = -0.085f + 0.275f * float(k) / float(count - 1);
        Ring r;
        const float h = top(z);
        r.center = {ankle.x + s * 0.06f * std::max(0.0f, z), 0.5f * h, z};
        r.axisX = {1, 0, 0};
        r.axisY = {0, 1, 0};
        r.rx = width(z);
        r.ryPos = r.ryNeg = 0.5f * h;
        r.exponent = 3.2f;
        r.s = z;
        rings.push_back(r);
    }
    const WeightChain chain({rig.joint(sided("foot", side)), rig.joint(sided("toe", side))},
                            {ball.z}, {0.03f});
    shoes.loft(rings, 20, 0.012f, 0.018f, [&](vec3 p, const Ring &r) {
        const float collar = 0.5f * smoothstep(0.07f, 0.10f, p.y) * smoothstep(0.03f, -0.03f, p.z);
        return chain.at(r.s).blend(Influences(rig.joint(sided("shin", side))), collar);
    });
}

// --- Hands.

void addHand(const Rig &rig, Side side, MeshBuilder &skin)
{
    const float s = sideSign(side);
    const vec3 W = rig.rest(sided("hand", side));
    const vec3 K = rig.rest(sided("middle1", side)) + vec3(0, 0, -0.004f);
    const float wk = glm::length(K - W);
    const vec3 palmNormal(-s, 0, 0);
    const Profile halfWidth{
        {-0.03f, 0.025f}, {0.0f, 0.027f}, {0.03f, 0.036f}, {0.06f, 0.042f}, {wk, 0.044f}};
    const Profile halfThick{{-0.03f, 0.018f}, {0.0f, 0.017f}, {0.04f, 0.016f}, {wk, 0.012f}};
    // axisY is the palm normal (ryPos: palm side, ryNeg: back of the hand), axisX across the hand.
    const std::vector<Ring> rings =
        ringsAlong({W, K}, -0.03f, wk + 0.004f, 12, palmNormal, [&](Ring &r, float t) {
            r.rx = halfWidth(t);
            r.ryPos = r.ryNeg = halfThick(t);
            r.exponent = 2.8f;
        });
    const WeightChain wrist({rig.joint(sided("forearm", side)), rig.joint(sided("hand", side))},
                            {0.0f}, {0.022f});
    skin.loft(rings, 16, 0.01f, 0.012f, [&](vec3 p, const Ring &r) {
        Influences w = wrist.at(r.s);
        // The knuckle end follows the nearest finger a little.
        const float t = 0.45f * smoothstep(wk - 0.025f, wk + 0.006f, r.s);
        if (t > 0) {
            int best = 1;
            for (int f = 2; f < 5; ++f)
                if (std::abs(p.z - rig.rest(std::string(kFingers[f]) + "1" + sideSuffix(side)).z) <
                    std::abs(p.z -
                             rig.rest(std::string(kFingers[best]) + "1" + sideSuffix(side)).z))
                    best = f;
            w = w.blend(Influences(rig.joint(std::string(kFingers[best]) + "1" + sideSuffix(side))),
                        t);
        }
        return w;
    });

    // Fingers: tubes through the joints, starting inside the palm, rounded tips.
    const float baseRadius[5] = {0.0112f, 0.0093f, 0.0096f, 0.0090f, 0.0078f};
    for (int f = 0; f < 5; ++f) {
        const std::string name = kFingers[f];
        std::vector<vec3> pts;
        std::vector<int> joints{rig.joint(sided("hand", side))};
        for (int k = 1; k <= 3; ++k) {
            pts.push_back(rig.rest(name + std::to_string(k) + sideSuffix(side)));
            joints.push_back(rig.joint(name + std::to_string(k) + sideSuffix(side)));
        }
        const float len3 = rig.skeleton()[joints.back()].length;
        pts.push_back(pts[2] + glm::normalize(pts[2] - pts[1]) * len3);
        const float l1 = glm::length(pts[1] - pts[0]), l2 = glm::length(pts[2] - pts[1]);
        const float total = l1 + l2 + len3;
        const float r0 = baseRadius[f];
        const float start = f == 0 ? -0.006f : -0.014f;
        const Profile radius = f == 0 ? Profile{{start, r0 * 1.5f},
                                                {0.02f, r0 * 1.15f},
                                                {l1, r0},
                                                {l1 + l2, r0 * 0.92f},
                                                {total, r0 * 0.82f}}
                                      : Profile{{start, r0 * 1.05f},
                                                {0.0f, r0},
                                                {l1, r0 * 0.93f},
                                                {l1 + l2, r0 * 0.86f},
                                                {total, r0 * 0.78f}};
        const WeightChain chain(joints, {0.0f, l1, l1 + l2}, {0.010f, 0.007f, 0.006f});
        const float tip = r0 * 0.75f;
        const std::vector<Ring> fingerRings =
            ringsAlong(pts, start, total - tip, 12, palmNormal, [&](Ring &r, float t) {
                r.rx = radius(t);
                r.ryPos = radius(t) * 0.85f;
                r.ryNeg = radius(t) * 0.88f;
            });
        skin.loft(fingerRings, 10, r0 * 0.5f, tip,
                  [&](vec3, const Ring &r) { return chain.at(r.s); });
    }
}

void addNeck(const Rig &rig, MeshBuilder &skin)
{
    const vec3 base = vec3(0, 1.41f, -0.025f), top = vec3(0, 1.585f, 0.0f);
    const WeightChain chain({rig.joint("chest"), rig.joint("neck"), rig.joint("head")},
                            {rig.rest("neck").y - 1.41f, rig.rest("head").y - 1.41f},
                            {0.03f, 0.03f});
    const std::vector<Ring> rings =
        ringsAlong({base, top}, 0, glm::length(top - base), 12, {0, 0, 1}, [](Ring &r, float) {
            r.rx = 0.056f;
            r.ryPos = 0.052f;
            r.ryNeg = 0.054f;
        });
    skin.loft(rings, 20, 0, 0.02f, [&](vec3 p, const Ring &) { return chain.at(p.y - 1.41f); });
}

} // namespace

std::vector<anim::Mesh> makeBodyMeshes(const Rig &rig)
{
    MeshBuilder shirt("shirt", "shirt", palette::shirt);
    MeshBuilder trousers("trousers", "trousers", palette::trousers);
    MeshBuilder shoes("shoes", "shoes", palette::shoes);
    MeshBuilder skin("skin", "skin", palette::skin);
    addTorso(rig, shirt, trousers);
    for (Side side : {Side::Left, Side::Right}) {
        addSleeve(rig, side, shirt);
        addLeg(rig, side, trousers);
        addShoe(rig, side, shoes);
        addHand(rig, side, skin);
    }
    addNeck(rig, skin);
    return {skin.take(), shirt.take(), trousers.take(), shoes.take()};
}

} // namespace mpml3d::generator
