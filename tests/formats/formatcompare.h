#pragma once

// Shared by the formats tests: exact field-by-field comparison of the engine's data (the
// first difference as text) and constructed data with awkward floats.

#include "formats/nativeformats.h"

#include <QFile>
#include <QString>

#include <bit>
#include <cmath>

namespace formatstest {

using namespace mpml3d;
using namespace mpml3d::formats;

// --- Exact comparison, field by field; the first difference is returned as text. ---------

inline bool same(float a, float b)
{
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}
template<int N, class T> inline bool same(const glm::vec<N, T> &a, const glm::vec<N, T> &b)
{
    for (int i = 0; i < N; ++i)
        if (!same(float(a[i]), float(b[i]))) return false;
    return true;
}
inline bool same(const glm::quat &a, const glm::quat &b)
{
    return same(a.w, b.w) && same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
inline bool same(std::uint32_t a, std::uint32_t b)
{
    return a == b;
}
inline bool same(const std::array<std::uint16_t, 4> &a, const std::array<std::uint16_t, 4> &b)
{
    return a == b;
}
template<class T> inline bool same(const std::vector<T> &a, const std::vector<T> &b)
{
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (!same(a[i], b[i])) return false;
    return true;
}

#define DIFF(cond, what)                                                                           \
    do {                                                                                           \
        if (!(cond)) return QStringLiteral(what);                                                  \
    } while (false)

inline QString diff(const anim::Mesh &a, const anim::Mesh &b)
{
    DIFF(a.name == b.name, "mesh name");
    DIFF(a.material == b.material, "material");
    DIFF(same(a.color, b.color), "color");
    DIFF(same(a.positions, b.positions), "positions");
    DIFF(same(a.normals, b.normals), "normals");
    DIFF(same(a.uvs, b.uvs), "uvs");
    DIFF(same(a.joints, b.joints), "skin joints");
    DIFF(same(a.weights, b.weights), "skin weights");
    DIFF(same(a.indices, b.indices), "indices");
    DIFF(a.morphs.size() == b.morphs.size(), "morph count");
    for (size_t i = 0; i < a.morphs.size(); ++i) {
        DIFF(a.morphs[i].name == b.morphs[i].name, "morph name");
        DIFF(same(a.morphs[i].vertices, b.morphs[i].vertices), "morph vertices");
        DIFF(same(a.morphs[i].positionDeltas, b.morphs[i].positionDeltas), "morph position deltas");
        DIFF(same(a.morphs[i].normalDeltas, b.morphs[i].normalDeltas), "morph normal deltas");
    }
    return {};
}

inline QString diff(const anim::Skeleton &a, const anim::Skeleton &b)
{
    DIFF(a.size() == b.size(), "joint count");
    for (int i = 0; i < a.size(); ++i) {
        DIFF(a[i].name == b[i].name, "joint name");
        DIFF(a[i].parent == b[i].parent, "joint parent");
        DIFF(same(a[i].offset, b[i].offset), "joint offset");
        DIFF(same(a[i].rotation, b[i].rotation), "joint rotation");
        DIFF(same(a[i].length, b[i].length), "joint length");
    }
    return {};
}

inline QString diff(const anim::Model &a, const anim::Model &b)
{
    DIFF(a.name == b.name, "model name");
    if (QString d = diff(a.skeleton, b.skeleton); !d.isEmpty()) return d;
    DIFF(a.meshes.size() == b.meshes.size(), "mesh count");
    for (size_t i = 0; i < a.meshes.size(); ++i)
        if (QString d = diff(a.meshes[i], b.meshes[i]); !d.isEmpty()) return d;
    return {};
}

inline QString diff(const anim::Clip &a, const anim::Clip &b)
{
    DIFF(a.name == b.name, "clip name");
    DIFF(same(a.duration, b.duration), "duration");
    DIFF(a.phases.size() == b.phases.size(), "phase count");
    for (size_t i = 0; i < a.phases.size(); ++i) {
        const anim::Phase &p = a.phases[i], &q = b.phases[i];
        DIFF(p.name == q.name && same(p.begin, q.begin) && same(p.end, q.end), "phase");
        DIFF(p.performing == q.performing && p.vital == q.vital && p.vitalHold == q.vitalHold,
             "phase flags");
    }
    DIFF(a.rotations.size() == b.rotations.size(), "rotation track count");
    for (size_t i = 0; i < a.rotations.size(); ++i) {
        DIFF(a.rotations[i].joint == b.rotations[i].joint, "rotation joint");
        DIFF(a.rotations[i].jointIndex == b.rotations[i].jointIndex, "rotation joint index");
        DIFF(same(a.rotations[i].times, b.rotations[i].times), "rotation times");
        DIFF(same(a.rotations[i].values, b.rotations[i].values), "rotation values");
    }
    DIFF(a.translations.size() == b.translations.size(), "translation track count");
    for (size_t i = 0; i < a.translations.size(); ++i) {
        DIFF(a.translations[i].joint == b.translations[i].joint, "translation joint");
        DIFF(a.translations[i].jointIndex == b.translations[i].jointIndex, "translation index");
        DIFF(same(a.translations[i].times, b.translations[i].times), "translation times");
        DIFF(same(a.translations[i].values, b.translations[i].values), "translation values");
    }
    return {};
}

inline QString diff(const anim::GestureCatalog &a, const anim::GestureCatalog &b)
{
    DIFF(a.model == b.model && a.secondary == b.secondary, "catalog model or secondary");
    DIFF(a.secondaryClip == b.secondaryClip, "secondary clip");
    DIFF(a.gestures.size() == b.gestures.size(), "gesture count");
    for (size_t g = 0; g < a.gestures.size(); ++g) {
        const anim::GestureDefinition &x = a.gestures[g], &y = b.gestures[g];
        DIFF(x.name == y.name && x.type == y.type && x.doc == y.doc, "gesture name, type or doc");
        DIFF(x.adverbs.size() == y.adverbs.size(), "adverb count");
        for (size_t i = 0; i < x.adverbs.size(); ++i)
            DIFF(x.adverbs[i].name == y.adverbs[i].name &&
                     same(x.adverbs[i].min, y.adverbs[i].min) &&
                     same(x.adverbs[i].max, y.adverbs[i].max) &&
                     same(x.adverbs[i].defaultValue, y.adverbs[i].defaultValue),
                 "adverb");
        DIFF(x.samples.size() == y.samples.size(), "sample count");
        for (size_t i = 0; i < x.samples.size(); ++i)
            DIFF(x.samples[i].animation == y.samples[i].animation &&
                     same(x.samples[i].position, y.samples[i].position) &&
                     x.samples[i].clip == y.samples[i].clip,
                 "sample");
    }
    DIFF(a.clips.size() == b.clips.size(), "clip count");
    for (size_t i = 0; i < a.clips.size(); ++i)
        if (QString d = diff(a.clips[i], b.clips[i]); !d.isEmpty()) return d;
    return {};
}

inline QString joined(const FormatErrors &errors)
{
    QStringList s;
    for (const FormatError &e : errors)
        s << e.toString();
    return s.join(u'\n');
}

// --- Constructed data with awkward floats. -----------------------------------------------

inline constexpr float kOdd[] = {
    0.1f,        1.0f / 3.0f, -2.5e-7f,         3.14159274f, -0.0f, 1e-40f /* denormal */,
    123456.789f, 3.0e38f,     -1.17549435e-38f, 0.999999940f};
inline float odd(int i)
{
    return kOdd[size_t(i) % std::size(kOdd)];
}

inline anim::Mesh makeMesh()
{
    anim::Mesh m;
    m.name = "face & <head>";
    m.material = "skin \"soft\"";
    m.color = {0.1f, 0.2f, 1.0f / 3.0f, 0.75f};
    for (int v = 0; v < 6; ++v) {
        m.positions.emplace_back(odd(v), odd(v + 1), odd(v + 2));
        m.normals.push_back(glm::normalize(glm::vec3(0.3f + v, 0.7f, -0.2f * v)));
        m.uvs.emplace_back(odd(v + 3), 1.0f / float(v + 7));
        m.joints.push_back({std::uint16_t(v % 3), 2, 0, std::uint16_t(65535 * (v == 5))});
        const float a = 0.1f * float(v), b = 0.3f;
        m.weights.emplace_back(1.0f - a - b, a, b, 0.0f);
    }
    m.indices = {0, 1, 2, 2, 3, 4, 5, 4, 0};
    anim::MorphTarget smile;
    smile.name = "smile";
    smile.vertices = {1, 4};
    smile.positionDeltas = {{0.01f, -0.02f, 1e-6f}, {odd(3), odd(4), odd(5)}};
    smile.normalDeltas = {{0.1f, 0.0f, -0.1f}, {0.0f, 1.0f / 7.0f, 0.0f}};
    anim::MorphTarget blink;
    blink.name = "blink";
    blink.vertices = {0, 2, 5};
    blink.positionDeltas = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9.5f}};
    m.morphs = {smile, blink};
    return m;
}

inline anim::Model makeModel()
{
    anim::Model model;
    model.name = "yuki";
    std::vector<anim::Joint> joints(4);
    joints[0] = {"root", -1, {0, 0.95f, 0}, {1, 0, 0, 0}, 0.1f};
    joints[1] = {"spine",
                 0,
                 {0.01f, 0.1f / 3.0f, -1e-5f},
                 glm::normalize(glm::quat(0.9f, 0.1f, 0.2f, 0.3f)),
                 0.25f};
    joints[2] = {"head", 1, {0, 0.3f, 0}, glm::normalize(glm::quat(0.7f, -0.7f, 0.01f, 0)), 0.2f};
    joints[3] = {"r_arm", 1, {-0.2f, 0.25f, 0}, {1, 0, 0, 0}, 0};
    model.skeleton = anim::Skeleton(joints);
    anim::Mesh body = makeMesh();
    body.name = "body";
    for (auto &j : body.joints)
        j = {std::uint16_t(j[0] % 4), std::uint16_t(j[1] % 4), 0, 0};
    for (auto &w : body.weights)
        w = {w.x + w.w, w.y + w.z, 0, 0};
    anim::Mesh face = body;
    face.name = "face";
    face.morphs.clear();
    face.uvs.clear();
    model.meshes = {body, face};
    return model;
}

inline anim::Clip makeClip(const std::string &name = "beat", float stretch = 1)
{
    anim::Clip c;
    c.name = name;
    c.duration = 1.7f * stretch;
    c.phases = {{"preparation", 0, 0.4f * stretch, false, false, false},
                {"stroke", 0.4f * stretch, 0.6f * stretch, true, true, false},
                {"hold", 0.6f * stretch, 1.1f * stretch, true, true, true},
                {"retraction", 1.1f * stretch, 1.7f * stretch, false, false, false}};
    anim::RotationTrack r;
    r.joint = "spine";
    for (int k = 0; k < 5; ++k) {
        r.times.push_back(0.1f / 3.0f + 0.4f * float(k) * stretch);
        r.values.push_back(
            glm::normalize(glm::quat(1.0f, odd(k) * 1e-38f, 0.1f * float(k), -0.05f)));
    }
    anim::RotationTrack h;
    h.joint = "head";
    h.times = {0};
    h.values = {glm::quat(0, 0, 1, 0)};
    anim::TranslationTrack t;
    t.joint = "root";
    t.times = {0, 1.0f / 3.0f, 1.7f * stretch};
    t.values = {{0, 0.95f, 0}, {odd(1), odd(2), odd(3)}, {-0.0f, 1e-7f, 2}};
    c.rotations = {r, h};
    c.translations = {t};
    return c;
}

inline anim::GestureCatalog makeCatalog()
{
    anim::GestureCatalog c;
    c.model = "yuki.model.xml";
    c.secondary = "sway.anim.xml";
    anim::GestureDefinition beat;
    beat.name = "beat";
    beat.type = anim::MotionType::Culmination;
    beat.doc = "A beat: small & quick,\n  used for <emphasis>.";
    beat.adverbs = {{"speed", 0, 1, 0.5f}, {"amplitude", -1.0f / 3.0f, 2.5f, 0.1f}};
    beat.samples = {{"beat-slow-small.anim.xml", {0, 0.1f}, -1},
                    {"beat-fast-small.anim.xml", {1, 0.1f}, -1},
                    {"beat-slow-big.anim.xml", {0, 2.5f}, -1}};
    anim::GestureDefinition idle;
    idle.name = "idle";
    idle.type = anim::MotionType::Posture;
    idle.samples = {{"sway.anim.xml", {}, -1}};
    anim::GestureDefinition wave;
    wave.name = "wave";
    wave.type = anim::MotionType::Motion;
    wave.adverbs = {{"height", 0.25f, 0.75f, 0.25f}};
    wave.samples = {{"sub/wave.anim.xml", {0.3f}, -1}};
    c.gestures = {beat, idle, wave};
    return c;
}

inline bool writeBytes(const QString &path, const QByteArray &bytes)
{
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

} // namespace formatstest
