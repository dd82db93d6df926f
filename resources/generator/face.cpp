#include "face.h"

#include "body.h"
#include "meshbuilder.h"

#include <algorithm>
#include <cmath>
#include <functional>

namespace mpml3d::generator {

using glm::vec3;

namespace {

constexpr float kPi = 3.14159265358979f;

// --- Face state: what the morph targets change, as a few named muscles.

struct FaceState
{
    float jawOpen = 0, lipsPart = 0, wide = 0, pucker = 0, cornerUp = 0, cornerDown = 0;
    float lipPress = 0, lowerLipTuck = 0, cheekUp = 0;
    float blinkL = 0, blinkR = 0, eyesWide = 0, browUp = 0, browFrown = 0;
};

struct MorphSpec
{
    std::string name;
    FaceState state;
};

const std::vector<MorphSpec> &morphSpecs()
{
    static const std::vector<MorphSpec> specs = [] {
        std::vector<MorphSpec> m;
        auto add = [&](const char *name, auto set) {
            FaceState s;
            set(s);
            m.push_back({name, s});
        };
        add("mouthOpen", [](FaceState &s) {
            s.jawOpen = 1;
            s.lipsPart = 0.3f;
        });
        add("viseme_A", [](FaceState &s) {
            s.jawOpen = 0.75f;
            s.lipsPart = 0.5f;
            s.wide = 0.2f;
        });
        add("viseme_E", [](FaceState &s) {
            s.jawOpen = 0.35f;
            s.lipsPart = 0.5f;
            s.wide = 0.7f;
        });
        add("viseme_I", [](FaceState &s) {
            s.jawOpen = 0.15f;
            s.lipsPart = 0.5f;
            s.wide = 1.0f;
            s.cornerUp = 0.2f;
        });
        add("viseme_O", [](FaceState &s) {
            s.jawOpen = 0.5f;
            s.lipsPart = 0.6f;
            s.pucker = 0.8f;
        });
        add("viseme_U", [](FaceState &s) {
            s.jawOpen = 0.15f;
            s.lipsPart = 0.25f;
            s.pucker = 1.0f;
        });
        add("viseme_MBP", [](FaceState &s) { s.lipPress = 1; });
        add("viseme_FV", [](FaceState &s) {
            s.jawOpen = 0.1f;
            s.lowerLipTuck = 1;
        });
        add("smile", [](FaceState &s) {
            s.cornerUp = 1;
            s.wide = 0.45f;
            s.cheekUp = 1;
        });
        add("frown", [](FaceState &s) {
            s.cornerDown = 1;
            s.browFrown = 1;
        });
        add("surprise", [](FaceState &s) {
            s.browUp = 1;
            s.eyesWide = 1;
            s.jawOpen = 0.45f;
            s.lipsPart = 0.3f;
            s.pucker = 0.2f;
        });
        add("blink_L", [](FaceState &s) { s.blinkL = 1; });
        add("blink_R", [](FaceState &s) { s.blinkR = 1; });
        return m;
    }();
    return specs;
}

// --- The head's shape.

const vec3 kCenter(0, 1.585f, 0.010f);
constexpr float kHalfHeight = 0.118f;

/// A Gaussian bump that is exactly zero beyond three sigma (so morph targets stay sparse).
float gauss(float d, float sigma)
{
    return std::exp(-(d * d) / (sigma * sigma)) * smoothstep(3 * sigma, 2 * sigma, std::abs(d));
}
float signedPow(float v, float p)
{
    return std::copysign(std::pow(std::abs(v), p), v);
}

/// The mouth line, chosen on a row boundary of the grid (set by makeHeadMeshes).
struct MouthLine
{
    float y = 1.521f;
    float lat = 0;
    float cornerX = 0.024f;
};
MouthLine g_mouth;

/// Skull and jaw without the face: an ellipsoid, flatter in front, narrower at the jaw.
vec3 skull(float lat, float lon)
{
    const float sl = std::sin(lat), cl = std::cos(lat);
    const float u = std::sin(lon), w = std::cos(lon);
    const float hs = sl >= 0 ? cl : std::pow(std::max(cl, 0.0f), 0.72f);
    const float rx =
        0.077f * (1 - 0.12f * smoothstep(-0.1f, -0.6f, sl) - 0.3f * smoothstep(-0.55f, -1.0f, sl));
    const float front = 0.097f * (1 - 0.12f * smoothstep(-0.55f, -1.0f, sl));
    const float back = 0.101f * (1 - 0.42f * smoothstep(-0.05f, -0.8f, sl));
    const float n = w > 0 ? 2.35f : 2.0f;
    return {rx * signedPow(u, 2 / n) * hs, kCenter.y + kHalfHeight * sl,
            kCenter.z + (w >= 0 ? front : back) * signedPow(w, 2 / n) * hs};
}

/// Nose, brows, cheeks, lips, chin and ears as offsets of the skull.
vec3 faceFeatures(vec3 p)
{
    const float x = p.x, y = p.y, ax = std::abs(x);
    const float front = smoothstep(kCenter.z + 0.03f, kCenter.z + 0.075f, p.z);
    float dz = 0;
    dz += 0.005f * gauss(y - 1.613f, 0.007f) * smoothstep(0.07f, 0.03f, ax); // brow ridge
    const Profile noseHeight{{1.532f, 0.0f},   {1.540f, 0.014f}, {1.549f, 0.025f}, {1.565f, 0.016f},
                             {1.585f, 0.008f}, {1.600f, 0.003f}, {1.610f, 0.0f}};
    const Profile noseWidth{{1.532f, 0.012f},
                            {1.542f, 0.011f},
                            {1.552f, 0.0075f},
                            {1.575f, 0.0055f},
                            {1.605f, 0.0075f}};
    dz += noseHeight(y) * gauss(x, noseWidth(y) * 1.41f);
    dz += 0.006f * gauss(ax - 0.0125f, 0.006f) * gauss(y - 1.542f, 0.006f); // nostril wings
    dz += 0.005f * gauss(ax - 0.045f, 0.018f) * gauss(y - 1.565f, 0.016f);  // cheekbones
    const float ym = g_mouth.y;
    dz += 0.0045f * gauss(x, 0.03f) * gauss(y - (ym + 0.015f), 0.011f);    // above the lip
    dz += 0.0055f * gauss(x, 0.022f) * gauss(y - (ym + 0.0045f), 0.0045f); // upper lip
    dz += 0.0060f * gauss(x, 0.020f) * gauss(y - (ym - 0.0055f), 0.005f);  // lower lip
    dz += 0.0065f * gauss(x, 0.02f) * gauss(y - 1.483f, 0.012f);           // chin
    p.z += dz * front;
    // Ears on the sides.
    const float ear = 0.008f * gauss(y - 1.578f, 0.022f) *
                      gauss(p.z - (kCenter.z - 0.01f), 0.014f) * smoothstep(0.05f, 0.07f, ax);
    p.x += std::copysign(ear, x);
    return p;
}

/// Eye socket with lids around the eyeball; the state opens, closes or widens the lids.
vec3 eyeSocket(vec3 p, const Rig &rig, const FaceState &st)
{
    for (Side side : {Side::Left, Side::Right}) {
        const vec3 e = rig.rest(sided("eye", side));
        const float dx = p.x - e.x, dy0 = p.y - e.y;
        const float region =
            std::sqrt((dx / 0.018f) * (dx / 0.018f) + (dy0 / 0.0135f) * (dy0 / 0.0135f));
        if (region > 1.2f || p.z < kCenter.z) continue;
        const float blink = side == Side::Left ? st.blinkL : st.blinkR;
        constexpr float R = 0.0122f, lid = R + 0.0013f;
        // The opening: an almond, higher above the centre than below it.
        const float dy = dy0 + 0.0022f * blink;
        const float open = std::max(0.0004f, 1 - blink);
        const float up = 0.0050f * (1 + 0.5f * st.eyesWide) * open,
                    down = 0.0042f * (1 - 0.3f * st.cheekUp) * open;
        constexpr float ex = 0.0135f;
        const float b = dy >= 0 ? up : down;
        const float o = std::sqrt((dx / ex) * (dx / ex) + (dy / b) * (dy / b));
        const float r2 = dx * dx + dy0 * dy0;
        const float zEye = e.z + std::sqrt(std::max(R * R - r2, 0.0f));
        const float zLid = e.z + std::sqrt(std::max(lid * lid - r2, 0.0f));
        const float inner = glm::mix(zEye - 0.0025f, zLid, smoothstep(0.85f, 1.08f, o));
        p.z = glm::mix(inner, p.z, smoothstep(0.7f, 1.15f, region));
    }
    return p;
}

/// Mouth, cheek and brow movements as a displacement field over rest positions. `lipSide` is
/// +1 for the upper and -1 for the lower lip vertices on the mouth line, 0 elsewhere.
vec3 faceDelta(vec3 p, int lipSide, const FaceState &st)
{
    const float x = p.x, ax = std::abs(x), dy = p.y - g_mouth.y, xc = g_mouth.cornerX;
    const int side = dy > 1e-4f ? 1 : dy < -1e-4f ? -1 : lipSide;
    const float front = smoothstep(kCenter.z - 0.01f, kCenter.z + 0.06f, p.z);
    const float lipOpen = std::max(0.0f, 1 - (x / xc) * (x / xc));
    const float area = gauss(x, 0.035f) * gauss(dy, 0.016f) * front;
    const float corner = gauss(ax - xc, 0.013f) * gauss(dy, 0.013f) * front;
    vec3 d(0);
    if (side < 0) {
        const float jaw = smoothstep(0.0f, -0.03f, dy) * smoothstep(0.08f, 0.035f, ax) * front;
        const float lip = lipOpen * gauss(dy, 0.013f) * front;
        d += st.jawOpen * 0.016f * std::max(jaw, lip) * vec3(0, -1, -0.25f);
        d += st.lipsPart * 0.003f * lip * vec3(0, -1, 0.2f);
        d += st.lowerLipTuck * lipOpen * gauss(dy + 0.004f, 0.007f) * front *
             vec3(0, 0.0025f, -0.0055f);
    } else if (side > 0) {
        const float lip = lipOpen * gauss(dy, 0.009f) * front;
        d += (st.lipsPart * 0.003f + st.jawOpen * 0.0015f + st.lowerLipTuck * 0.0015f) * lip *
             vec3(0, 1, 0.1f);
    }
    d.x += (st.wide * 0.30f - st.pucker * 0.38f) * x * area;
    d.z += -st.wide * 0.003f * (x / xc) * (x / xc) * area +
           st.pucker * 0.007f * gauss(x, 0.024f) * gauss(dy, 0.011f) * front;
    d.z += -st.lipPress * 0.0025f * lipOpen * gauss(dy, 0.007f) * front;
    d.y += (st.cornerUp * 0.0065f - st.cornerDown * 0.0055f) * corner;
    d.z += -st.cornerUp * 0.003f * corner;
    const float cheek = gauss(ax - 0.042f, 0.018f) * gauss(p.y - 1.567f, 0.015f) * front;
    d += st.cheekUp * cheek * vec3(0, 0.003f, 0.002f);
    // Brows and forehead.
    const float brow = gauss(p.y - 1.614f, 0.013f) * smoothstep(0.085f, 0.045f, ax) * front;
    d.y += st.browUp * 0.0065f * brow;
    const float inner = gauss(ax - 0.014f, 0.016f) * gauss(p.y - 1.611f, 0.010f) * front;
    d += st.browFrown * inner * vec3(-std::copysign(0.0022f, x), -0.004f, 0.001f);
    return d;
}

vec3 headRest(const Rig &rig, float lat, float lon)
{
    return eyeSocket(faceFeatures(skull(lat, lon)), rig, {});
}

// --- Head grid: rows dense over the face, columns dense in front.

struct HeadGrid
{
    int rows = 56, columns = 68;
    std::vector<float> lats;
    int mouthRow = 0;  ///< the mouth line lies between this row and the next
    int mouthHalf = 0; ///< columns -mouthHalf..mouthHalf are cut open

    float lon(int c) const
    {
        const float q = 2 * kPi * float(c) / float(columns);
        return q - 0.55f * std::sin(q);
    }
    /// +1 upper lip, -1 lower lip, 0 elsewhere.
    int lipSide(int r, int c) const
    {
        const int cc = c > columns / 2 ? c - columns : c;
        if (std::abs(cc) > mouthHalf) return 0;
        return r == mouthRow + 1 ? 1 : r == mouthRow ? -1 : 0;
    }
    /// How far a vertex is pulled onto the mouth line.
    float pull(int r, int c) const
    {
        if (r != mouthRow && r != mouthRow + 1) return 0;
        const int cc = std::abs(c > columns / 2 ? c - columns : c);
        return cc <= mouthHalf ? 1.0f : cc == mouthHalf + 1 ? 0.5f : 0.0f;
    }
};

HeadGrid makeHeadGrid()
{
    HeadGrid g;
    // Row latitudes from a density that is three times higher over the face.
    const int fine = 2000;
    std::vector<float> cum{0};
    auto density = [](float lat) {
        return 1 + 2.4f * smoothstep(-1.05f, -0.85f, lat) * smoothstep(0.45f, 0.3f, lat);
    };
    for (int i = 1; i <= fine; ++i) {
        const float lat = -0.5f * kPi + kPi * (float(i) - 0.5f) / float(fine);
        cum.push_back(cum.back() + density(lat));
    }
    for (int r = 0; r < g.rows; ++r) {
        const float target = cum.back() * float(r) / float(g.rows - 1);
        const size_t i = size_t(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
        const float i0 = float(std::max<size_t>(i, 1) - 1);
        const float c0 = cum[size_t(i0)], c1 = cum[std::min(i, cum.size() - 1)];
        const float t = c1 > c0 ? (target - c0) / (c1 - c0) : 0;
        g.lats.push_back(-0.5f * kPi + kPi * (i0 + t) / float(fine));
    }
    g.lats.front() = -0.5f * kPi;
    g.lats.back() = 0.5f * kPi;
    // The mouth line: the row boundary nearest to 1.521 m.
    float best = 1e9f;
    for (int r = 1; r + 2 < g.rows; ++r) {
        const float y =
            kCenter.y +
            kHalfHeight * 0.5f * (std::sin(g.lats[size_t(r)]) + std::sin(g.lats[size_t(r + 1)]));
        if (std::abs(y - 1.521f) < best) best = std::abs(y - 1.521f), g.mouthRow = r;
    }
    g_mouth.y = kCenter.y + kHalfHeight * 0.5f *
                                (std::sin(g.lats[size_t(g.mouthRow)]) +
                                 std::sin(g.lats[size_t(g.mouthRow + 1)]));
    g_mouth.lat = std::asin((g_mouth.y - kCenter.y) / kHalfHeight);
    int half = 0;
    while (skull(g_mouth.lat, g.lon(half + 1)).x < g_mouth.cornerX)
        ++half;
    g.mouthHalf = half;
    g_mouth.cornerX = skull(g_mouth.lat, g.lon(half)).x;
    return g;
}

// --- Meshes.

anim::Mesh makeHead(const Rig &rig, const HeadGrid &g)
{
    MeshBuilder head("head", "skin", palette::skin);
    auto latAt = [&](int r, int c) {
        return glm::mix(g.lats[size_t(r)], g_mouth.lat, g.pull(r, c));
    };
    auto vertex = [&](int r, int c, const FaceState &st) {
        const float lat = latAt(r, c), lon = r == 0 || r == g.rows - 1 ? 0 : g.lon(c);
        // The lips part by a hair's breadth even when closed: the mouth line shows.
        const int lip = g.lipSide(r, c);
        const float x = skull(lat, lon).x;
        const vec3 parted(0,
                          float(lip) * 0.0007f *
                              std::max(0.0f, 1 - (x / g_mouth.cornerX) * (x / g_mouth.cornerX)),
                          0);
        const vec3 rest = headRest(rig, lat, lon) + parted;
        const vec3 p = eyeSocket(faceFeatures(skull(lat, lon)), rig, st) + parted;
        return p + faceDelta(rest, lip, st);
    };
    auto weight = [&](vec3 p) {
        const float neck = 0.6f * smoothstep(1.50f, 1.46f, p.y) *
                           smoothstep(kCenter.z + 0.04f, kCenter.z - 0.02f, p.z);
        return Influences(rig.joint("head")).blend(Influences(rig.joint("neck")), neck);
    };
    const MeshBuilder::Grid grid = head.sphereGrid(
        g.rows, g.columns, [&](int r, int c) { return vertex(r, c, {}); }, weight,
        [&](int r, int c) {
            return r == g.mouthRow && g.lipSide(r, c) != 0 && g.lipSide(r, c + 1) != 0;
        });
    anim::Mesh mesh = head.take();

    // Morph targets: the difference of the whole head in each state, kept where it moves.
    std::vector<std::pair<int, int>> rc(mesh.positions.size());
    rc[grid.bottomPole] = {0, 0};
    rc[grid.topPole] = {g.rows - 1, 0};
    for (int r = 1; r < g.rows - 1; ++r)
        for (int c = 0; c < g.columns; ++c)
            rc[grid.at(r, c)] = {r, c};
    for (const MorphSpec &spec : morphSpecs()) {
        std::vector<vec3> moved(mesh.positions.size());
        for (size_t v = 0; v < moved.size(); ++v)
            moved[v] = vertex(rc[v].first, rc[v].second, spec.state);
        const std::vector<vec3> normals = vertexNormals(moved, mesh.indices);
        anim::MorphTarget m;
        m.name = spec.name;
        for (size_t v = 0; v < moved.size(); ++v) {
            const vec3 dp = moved[v] - mesh.positions[v], dn = normals[v] - mesh.normals[v];
            if (glm::length(dp) < 2e-4f && glm::length(dn) < 0.05f) continue;
            m.vertices.push_back(std::uint32_t(v));
            m.positionDeltas.push_back(dp);
            m.normalDeltas.push_back(dn);
        }
        mesh.morphs.push_back(std::move(m));
    }
    return mesh;
}

/// Adds morph targets (positions only) to a mesh that moves along with the face:
/// `delta(position, state)` says how far each vertex goes.
void addFieldMorphs(anim::Mesh &mesh, const std::function<vec3(vec3, const FaceState &)> &delta)
{
    for (const MorphSpec &spec : morphSpecs()) {
        anim::MorphTarget m;
        m.name = spec.name;
        for (size_t v = 0; v < mesh.positions.size(); ++v) {
            const vec3 dp = delta(mesh.positions[v], spec.state);
            if (glm::length(dp) < 1e-4f) continue;
            m.vertices.push_back(std::uint32_t(v));
            m.positionDeltas.push_back(dp);
        }
        if (!m.vertices.empty()) mesh.morphs.push_back(std::move(m));
    }
}

/// A sphere cap (or whole sphere for maxAngle >= pi) around `center`, facing +Z.
void addSphere(MeshBuilder &b, vec3 center, float radius, float maxAngle, int rows, int columns,
               const Influences &w)
{
    if (maxAngle >= kPi) {
        b.sphereGrid(
            rows, columns,
            [&](int r, int c) {
                const float lat = -0.5f * kPi + kPi * float(r) / float(rows - 1),
                            lon = 2 * kPi * float(c) / float(columns);
                return center + radius * vec3(std::sin(lon) * std::cos(lat), std::sin(lat),
                                              std::cos(lon) * std::cos(lat));
            },
            [&](vec3) { return w; });
        return;
    }
    // A cap: a pole at +Z and rings out to maxAngle.
    const std::uint32_t pole = b.addVertex(center + vec3(0, 0, radius), w);
    const std::uint32_t first = b.vertexCount();
    for (int r = 1; r <= rows; ++r) {
        const float a = maxAngle * float(r) / float(rows);
        for (int c = 0; c < columns; ++c) {
            const float phi = 2 * kPi * float(c) / float(columns);
            b.addVertex(center + radius * vec3(std::sin(a) * std::cos(phi),
                                               std::sin(a) * std::sin(phi), std::cos(a)),
                        w);
        }
    }
    auto at = [&](int r, int c) {
        return first + std::uint32_t((r - 1) * columns + (c % columns));
    };
    for (int c = 0; c < columns; ++c)
        b.addTriangle(pole, at(1, c), at(1, c + 1));
    for (int r = 1; r < rows; ++r)
        for (int c = 0; c < columns; ++c) {
            b.addTriangle(at(r, c), at(r + 1, c), at(r, c + 1));
            b.addTriangle(at(r, c + 1), at(r + 1, c), at(r + 1, c + 1));
        }
}

std::vector<anim::Mesh> makeEyes(const Rig &rig)
{
    MeshBuilder eyes("eyes", "eyes", palette::eyes), iris("irises", "iris", palette::iris),
        pupils("pupils", "pupil", palette::pupil);
    for (Side side : {Side::Left, Side::Right}) {
        const vec3 c = rig.rest(sided("eye", side));
        const Influences w(rig.joint(sided("eye", side)));
        addSphere(eyes, c, 0.0122f, kPi, 12, 16, w);
        addSphere(iris, c, 0.01235f, 0.62f, 4, 16, w);
        addSphere(pupils, c, 0.0125f, 0.26f, 2, 12, w);
    }
    return {eyes.take(), iris.take(), pupils.take()};
}

/// Hair: a shell over the skull from a hairline (high on the forehead, above the ears, down
/// to the nape) to the crown, thicker on top.
anim::Mesh makeHair(const Rig &rig)
{
    MeshBuilder hair("hair", "hair", palette::hair);
    const int rows = 16, columns = 56;
    auto edge = [](float lon) {
        return 0.116f + 0.5565f * std::cos(lon) - 0.140f * std::cos(2 * lon);
    };
    const std::uint32_t first = hair.vertexCount();
    for (int r = 0; r < rows; ++r)
        for (int c = 0; c < columns; ++c) {
            const float lon = 2 * kPi * float(c) / float(columns);
            const float v = float(r) / float(rows);
            const float lat = glm::mix(edge(lon), 0.5f * kPi, v);
            const vec3 p = skull(lat, lon);
            const vec3 n = glm::normalize((p - kCenter) *
                                          vec3(1.0f / 0.077f, 1.0f / kHalfHeight, 1.0f / 0.1f));
            const float thick =
                0.002f + 0.011f * smoothstep(0.0f, 0.3f, v) + 0.006f * smoothstep(0.4f, 0.9f, v);
            hair.addVertex(p + n * thick, Influences(rig.joint("head")));
        }
    const std::uint32_t top =
        hair.addVertex(skull(0.5f * kPi, 0) + vec3(0, 0.019f, 0), Influences(rig.joint("head")));
    auto at = [&](int r, int c) { return first + std::uint32_t(r * columns + (c % columns)); };
    for (int r = 0; r + 1 < rows; ++r)
        for (int c = 0; c < columns; ++c) {
            hair.addTriangle(at(r, c), at(r, c + 1), at(r + 1, c));
            hair.addTriangle(at(r, c + 1), at(r + 1, c + 1), at(r + 1, c));
        }
    for (int c = 0; c < columns; ++c)
        hair.addTriangle(at(rows - 1, c), at(rows - 1, c + 1), top);
    return hair.take();
}

/// Where the rest head surface is at (x, y) in front: searches the grid coordinates.
vec3 frontSurface(const Rig &rig, float x, float y)
{
    const float lat = std::asin(std::clamp((y - kCenter.y) / kHalfHeight, -1.0f, 1.0f));
    float lo = 0, hi = 0.5f * kPi * std::copysign(1.0f, x);
    for (int i = 0; i < 40; ++i) {
        const float mid = 0.5f * (lo + hi);
        if (std::abs(skull(lat, mid).x) < std::abs(x))
            lo = mid;
        else
            hi = mid;
    }
    return headRest(rig, lat, 0.5f * (lo + hi));
}

anim::Mesh makeBrows(const Rig &rig)
{
    MeshBuilder brows("brows", "hair", palette::hair);
    for (Side side : {Side::Left, Side::Right}) {
        const float s = sideSign(side);
        std::vector<vec3> pts;
        for (int k = 0; k <= 8; ++k) {
            const float t = float(k) / 8;
            const float x = s * (0.011f + 0.046f * t),
                        y = 1.607f + 0.0085f * std::sin(kPi * (0.25f + 0.65f * t)) - 0.004f * t;
            pts.push_back(frontSurface(rig, x, y) + vec3(0, 0, 0.0012f));
        }
        float total = 0;
        for (size_t i = 1; i < pts.size(); ++i)
            total += glm::length(pts[i] - pts[i - 1]);
        const std::vector<Ring> rings =
            ringsAlong(pts, 0, total, 12, {0, 0, 1}, [&](Ring &r, float t) {
                const float u = t / total;
                r.rx = 0.0032f * (1 - 0.55f * u) * (0.6f + 0.4f * smoothstep(0.0f, 0.15f, u));
                r.ryPos = 0.0012f;
                r.ryNeg = 0.0015f;
            });
        brows.loft(
            rings, 8, 0.002f, 0.002f,
            [&](vec3, const Ring &) { return Influences(rig.joint("head")); }, 2);
    }
    anim::Mesh mesh = brows.take();
    addFieldMorphs(mesh, [](vec3 p, const FaceState &st) { return faceDelta(p, 0, st); });
    return mesh;
}

std::vector<anim::Mesh> makeMouth(const Rig &rig)
{
    const vec3 lips = frontSurface(rig, 0, g_mouth.y);
    const Influences w(rig.joint("head"));
    MeshBuilder cavity("mouth", "mouth", palette::mouth);
    const vec3 c(0, g_mouth.y - 0.004f, lips.z - 0.034f);
    cavity.sphereGrid(
        10, 16,
        [&](int r, int col) {
            const float lat = -0.5f * kPi + kPi * float(r) / 9.0f,
                        lon = 2 * kPi * float(col) / 16.0f;
            return c + vec3(0.021f * std::sin(lon) * std::cos(lat), 0.014f * std::sin(lat),
                            0.016f * std::cos(lon) * std::cos(lat));
        },
        [&](vec3) { return w; });
    MeshBuilder teeth("teeth", "teeth", palette::teeth);
    for (int jaw = 0; jaw < 2; ++jaw) {
        const float y = jaw == 0 ? g_mouth.y + 0.0042f : g_mouth.y - 0.0048f;
        const float back = jaw == 0 ? 0.030f : 0.034f; // the lower teeth sit behind the upper ones
        std::vector<vec3> arc;
        for (int k = 0; k <= 10; ++k) {
            const float a = -1.05f + 2.1f * float(k) / 10;
            arc.push_back(vec3(0.019f * std::sin(a), y, lips.z - back + 0.019f * std::cos(a)));
        }
        float total = 0;
        for (size_t i = 1; i < arc.size(); ++i)
            total += glm::length(arc[i] - arc[i - 1]);
        teeth.loft(
            ringsAlong(arc, 0, total, 11, {0, 1, 0},
                       [](Ring &r, float) {
                           r.rx = 0.0016f;
                           r.ryPos = r.ryNeg = 0.0034f;
                           r.exponent = 4;
                       }),
            8, 0.001f, 0.001f, [&](vec3, const Ring &) { return w; }, 1);
    }
    anim::Mesh cavityMesh = cavity.take(), teethMesh = teeth.take();
    // The lower teeth and the floor of the mouth go down with the jaw, rigidly.
    const vec3 chin(0, g_mouth.y - 0.006f, lips.z);
    addFieldMorphs(cavityMesh, [&](vec3 p, const FaceState &st) {
        return faceDelta(vec3(0.8f * p.x, chin.y, chin.z), -1, st) *
               smoothstep(g_mouth.y, g_mouth.y - 0.012f, p.y);
    });
    addFieldMorphs(teethMesh, [&](vec3 p, const FaceState &st) {
        return p.y < g_mouth.y ? faceDelta(chin, -1, st) : vec3(0);
    });
    return {cavityMesh, teethMesh};
}

} // namespace

const std::vector<std::string> &faceMorphNames()
{
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const MorphSpec &m : morphSpecs())
            n.push_back(m.name);
        return n;
    }();
    return names;
}

std::vector<anim::Mesh> makeHeadMeshes(const Rig &rig)
{
    const HeadGrid grid = makeHeadGrid();
    std::vector<anim::Mesh> meshes{makeHead(rig, grid)};
    for (anim::Mesh &m : makeEyes(rig))
        meshes.push_back(std::move(m));
    meshes.push_back(makeHair(rig));
    meshes.push_back(makeBrows(rig));
    for (anim::Mesh &m : makeMouth(rig))
        meshes.push_back(std::move(m));
    return meshes;
}

} // namespace mpml3d::generator
