// Native XML formats (model, mesh, animation, gestures) and the assimp import.
#include "anim/skeleton.h"
#include "formats/importer.h"
#include "formats/nativeformats.h"

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QProcess>
#include <QRandomGenerator>
#include <QTemporaryDir>
#include <QtTest>

#include <bit>
#include <cmath>
#include <map>

using namespace mpml3d;
using namespace mpml3d::formats;

namespace {

const QString kModels = QStringLiteral("/usr/share/assimp/models");

// --- Exact comparison, field by field; the first difference is returned as text. ---------

bool same(float a, float b)
{
    return std::bit_cast<std::uint32_t>(a) == std::bit_cast<std::uint32_t>(b);
}
template<int N, class T> bool same(const glm::vec<N, T> &a, const glm::vec<N, T> &b)
{
    for (int i = 0; i < N; ++i)
        if (!same(float(a[i]), float(b[i]))) return false;
    return true;
}
bool same(const glm::quat &a, const glm::quat &b)
{
    return same(a.w, b.w) && same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z);
}
bool same(std::uint32_t a, std::uint32_t b)
{
    return a == b;
}
bool same(const std::array<std::uint16_t, 4> &a, const std::array<std::uint16_t, 4> &b)
{
    return a == b;
}
template<class T> bool same(const std::vector<T> &a, const std::vector<T> &b)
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

QString diff(const anim::Mesh &a, const anim::Mesh &b)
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

QString diff(const anim::Skeleton &a, const anim::Skeleton &b)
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

QString diff(const anim::Model &a, const anim::Model &b)
{
    DIFF(a.name == b.name, "model name");
    if (QString d = diff(a.skeleton, b.skeleton); !d.isEmpty()) return d;
    DIFF(a.meshes.size() == b.meshes.size(), "mesh count");
    for (size_t i = 0; i < a.meshes.size(); ++i)
        if (QString d = diff(a.meshes[i], b.meshes[i]); !d.isEmpty()) return d;
    return {};
}

QString diff(const anim::Clip &a, const anim::Clip &b)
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

QString diff(const anim::GestureCatalog &a, const anim::GestureCatalog &b)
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

QString joined(const FormatErrors &errors)
{
    QStringList s;
    for (const FormatError &e : errors)
        s << e.toString();
    return s.join(u'\n');
}

// --- Constructed data with awkward floats. -----------------------------------------------

const float kOdd[] = {
    0.1f,        1.0f / 3.0f, -2.5e-7f,         3.14159274f, -0.0f, 1e-40f /* denormal */,
    123456.789f, 3.0e38f,     -1.17549435e-38f, 0.999999940f};
float odd(int i)
{
    return kOdd[size_t(i) % std::size(kOdd)];
}

anim::Mesh makeMesh()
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

anim::Model makeModel()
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

anim::Clip makeClip(const std::string &name = "beat", float stretch = 1)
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

anim::GestureCatalog makeCatalog()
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

bool writeBytes(const QString &path, const QByteArray &bytes)
{
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

// --- Independent evaluation of an assimp scene ------------------------------------------

template<class Key> const Key *keyAtOrBefore(const Key *keys, unsigned n, double ticks)
{
    const Key *k = &keys[0];
    for (unsigned i = 0; i < n && keys[i].mTime <= ticks; ++i)
        k = &keys[i];
    return k;
}

/// World positions of every node at `ticks`, from assimp's own node transforms with the
/// animation's keys applied (interpolated like assimp's viewer: slerp and lerp).
void assimpWorld(const aiNode *node, const aiAnimation &anim, double ticks,
                 const aiMatrix4x4 &parent, std::map<std::string, aiVector3D> &out)
{
    aiMatrix4x4 local = node->mTransformation;
    for (unsigned c = 0; c < anim.mNumChannels; ++c) {
        const aiNodeAnim *ch = anim.mChannels[c];
        if (ch->mNodeName != node->mName) continue;
        aiVector3D s, t;
        aiQuaternion q;
        node->mTransformation.Decompose(s, q, t);
        auto interp = [ticks](const auto *keys, unsigned n, auto lerp) {
            const auto *k = keyAtOrBefore(keys, n, ticks);
            const auto *next = k + 1 < keys + n ? k + 1 : k;
            if (next == k || next->mTime <= k->mTime) return k->mValue;
            return lerp(k->mValue, next->mValue,
                        float((ticks - k->mTime) / (next->mTime - k->mTime)));
        };
        if (ch->mNumPositionKeys)
            t = interp(
                ch->mPositionKeys, ch->mNumPositionKeys,
                [](const aiVector3D &a, const aiVector3D &b, float u) { return a + (b - a) * u; });
        if (ch->mNumRotationKeys)
            q = interp(ch->mRotationKeys, ch->mNumRotationKeys,
                       [](const aiQuaternion &a, const aiQuaternion &b, float u) {
                           aiQuaternion r;
                           aiQuaternion::Interpolate(r, a, b, u);
                           return r.Normalize();
                       });
        if (ch->mNumScalingKeys)
            s = keyAtOrBefore(ch->mScalingKeys, ch->mNumScalingKeys, ticks)->mValue;
        local = aiMatrix4x4(s, q, t);
    }
    const aiMatrix4x4 global = parent * local;
    out[node->mName.C_Str()] = aiVector3D(global.a4, global.b4, global.c4);
    for (unsigned i = 0; i < node->mNumChildren; ++i)
        assimpWorld(node->mChildren[i], anim, ticks, global, out);
}

#define REQUIRE_MODELS()                                                                           \
    do {                                                                                           \
        if (!QDir(kModels).exists())                                                               \
            QSKIP("the assimp test models are missing (/usr/share/assimp/models); install the "    \
                  "Debian package assimp-testmodels");                                             \
    } while (false)

} // namespace

class TestFormats : public QObject
{
    Q_OBJECT

private slots:
    void meshRoundTrip();
    void modelRoundTrip();
    void modelFilesRoundTrip();
    void animationRoundTrip();
    void catalogRoundTrip();
    void readCatalogLoadsAndBinds();
    void readCatalogErrors();
    void readModelErrors();
    void parseErrors_data();
    void parseErrors();
    void hostileInput();
    void hugeInputIsRefused();

    void importBvh_data();
    void importBvh();
    void bvhWorldPositionsMatchAssimp();
    void importSkinned_data();
    void importSkinned();
    void importMorphTargets();
    void importInvalid();
    void cliImport();
};

void TestFormats::meshRoundTrip()
{
    const anim::Mesh mesh = makeMesh();
    QVERIFY(mesh.validate(65536).empty());
    const QByteArray xml = serializeMesh(mesh);
    anim::Mesh back;
    FormatErrors errors;
    QVERIFY2(parseMesh(xml, QStringLiteral("m.mesh.xml"), back, errors),
             qPrintable(joined(errors)));
    QCOMPARE(diff(mesh, back), QString());
    QCOMPARE(serializeMesh(back), xml);
    // Readable: one vertex per line.
    QVERIFY(xml.contains("\n        0.100000001 0.333333343 -2.49999999e-07\n"));
    QVERIFY(xml.contains("<MorphTarget name=\"smile\" normals=\"true\">"));

    // An empty mesh round-trips too.
    anim::Mesh empty;
    QVERIFY(parseMesh(serializeMesh(empty), QStringLiteral("e"), back, errors));
    QCOMPARE(diff(empty, back), QString());
}

void TestFormats::modelRoundTrip()
{
    const anim::Model model = makeModel();
    const QStringList files{QStringLiteral("yuki.body.mesh.xml"),
                            QStringLiteral("yuki.face.mesh.xml")};
    const QByteArray xml = serializeModel(model, files);
    anim::Model back;
    QStringList backFiles;
    FormatErrors errors;
    QVERIFY2(parseModel(xml, QStringLiteral("yuki.model.xml"), back, backFiles, errors),
             qPrintable(joined(errors)));
    QCOMPARE(backFiles, files);
    QCOMPARE(diff(model.skeleton, back.skeleton), QString());
    QCOMPARE(back.meshes.size(), model.meshes.size());
    for (size_t i = 0; i < model.meshes.size(); ++i) {
        QCOMPARE(back.meshes[i].name, model.meshes[i].name);
        QVERIFY(back.meshes[i].positions.empty());
    }
    QCOMPARE(serializeModel(back, backFiles), xml);
}

void TestFormats::modelFilesRoundTrip()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("yuki.model.xml"));
    const anim::Model model = makeModel();
    FormatErrors errors;
    QVERIFY2(writeModel(path, model, errors), qPrintable(joined(errors)));
    QCOMPARE(meshFileNames(path, model), QStringList({QStringLiteral("yuki.body.mesh.xml"),
                                                      QStringLiteral("yuki.face.mesh.xml")}));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("yuki.face.mesh.xml"))));
    anim::Model back;
    QVERIFY2(readModel(path, back, errors), qPrintable(joined(errors)));
    QCOMPARE(diff(model, back), QString());
    // Writing what was read gives the same bytes.
    QTemporaryDir dir2;
    const QString path2 = dir2.filePath(QStringLiteral("yuki.model.xml"));
    QVERIFY(writeModel(path2, back, errors));
    for (const QString &f :
         {QStringLiteral("yuki.model.xml"), QStringLiteral("yuki.body.mesh.xml")}) {
        QFile a(dir.filePath(f)), b(dir2.filePath(f));
        QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
        QCOMPARE(b.readAll(), a.readAll());
    }
    // Odd mesh names give safe, unique file names.
    anim::Model odd = model;
    odd.meshes[0].name = "../x y";
    odd.meshes[1].name = "../x y";
    QCOMPARE(meshFileNames(path, odd), QStringList({QStringLiteral("yuki._x_y.mesh.xml"),
                                                    QStringLiteral("yuki._x_y-2.mesh.xml")}));
}

void TestFormats::animationRoundTrip()
{
    const anim::Clip clip = makeClip();
    QCOMPARE(QString::fromStdString(clip.validate()), QString());
    const QByteArray xml = serializeAnimation(clip);
    anim::Clip back;
    FormatErrors errors;
    QVERIFY2(parseAnimation(xml, QStringLiteral("beat.anim.xml"), back, errors),
             qPrintable(joined(errors)));
    QCOMPARE(diff(clip, back), QString());
    QCOMPARE(serializeAnimation(back), xml);
    // Flags are written only when true.
    QVERIFY(xml.contains("<Phase name=\"preparation\" begin=\"0\" end=\"0.400000006\"/>"));
    QVERIFY(xml.contains("<Phase name=\"hold\" begin=\"0.600000024\" end=\"1.10000002\" "
                         "performing=\"true\" vital=\"true\" vitalHold=\"true\"/>"));
    // Files.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("beat.anim.xml"));
    QVERIFY(writeAnimation(path, clip, errors));
    QVERIFY(readAnimation(path, back, errors));
    QCOMPARE(diff(clip, back), QString());
}

void TestFormats::catalogRoundTrip()
{
    const anim::GestureCatalog catalog = makeCatalog();
    const QByteArray xml = serializeCatalog(catalog);
    anim::GestureCatalog back;
    FormatErrors errors;
    QVERIFY2(parseCatalog(xml, QStringLiteral("gestures.xml"), back, errors),
             qPrintable(joined(errors)));
    QCOMPARE(diff(catalog, back), QString());
    QCOMPARE(serializeCatalog(back), xml);
    QVERIFY(xml.contains("<Sample animation=\"beat-slow-big.anim.xml\" position=\"0 2.5\"/>"));
}

void TestFormats::readCatalogLoadsAndBinds()
{
    QTemporaryDir dir;
    QVERIFY(QDir(dir.path()).mkpath(QStringLiteral("sub")));
    FormatErrors errors;
    const anim::GestureCatalog catalog = makeCatalog();
    const QString path = dir.filePath(QStringLiteral("gestures.xml"));
    QVERIFY(writeCatalog(path, catalog, errors));
    for (const char *f :
         {"beat-slow-small.anim.xml", "beat-fast-small.anim.xml", "beat-slow-big.anim.xml"})
        QVERIFY(writeAnimation(dir.filePath(QString::fromLatin1(f)),
                               makeClip("x", f[5] == 'f' ? 0.5f : 1.0f), errors));
    QVERIFY(
        writeAnimation(dir.filePath(QStringLiteral("sway.anim.xml")), makeClip("sway"), errors));
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("sub/wave.anim.xml")), makeClip("wave"),
                           errors));

    const anim::Model model = makeModel();
    anim::GestureCatalog back;
    QVERIFY2(readCatalog(path, back, errors, &model.skeleton), qPrintable(joined(errors)));
    QCOMPARE(back.clips.size(), size_t(5)); // sway is loaded once, for idle and as secondary
    QCOMPARE(back.secondaryClip, back.gestures[1].samples[0].clip);
    for (const anim::GestureDefinition &g : back.gestures)
        for (const anim::GestureSample &s : g.samples) {
            QVERIFY(s.clip >= 0);
            const anim::Clip &c = back.clips[size_t(s.clip)];
            QCOMPARE(c.name, s.animation); // named after the animation attribute
            QCOMPARE(c.rotations[0].jointIndex, model.skeleton.find("spine"));
            QCOMPARE(c.translations[0].jointIndex, 0);
        }
    QCOMPARE(back.clips[size_t(back.gestures[0].samples[1].clip)].duration, 1.7f * 0.5f);
    // Without a skeleton nothing is bound.
    QVERIFY(readCatalog(path, back, errors));
    QCOMPARE(back.clips[0].rotations[0].jointIndex, -1);
    QCOMPARE(serializeCatalog(back), serializeCatalog(catalog));
}

void TestFormats::readCatalogErrors()
{
    QTemporaryDir dir;
    FormatErrors errors;
    const QString path = dir.filePath(QStringLiteral("gestures.xml"));
    const QByteArray xml = "<Gestures version=\"1\">\n"
                           "  <Gesture name=\"beat\">\n"
                           "    <Adverb name=\"speed\" min=\"0\" max=\"1\"/>\n"
                           "    <Sample animation=\"a.anim.xml\" position=\"0\"/>\n"
                           "    <Sample animation=\"b.anim.xml\" position=\"1\"/>\n"
                           "  </Gesture>\n"
                           "</Gestures>\n";
    QVERIFY(writeBytes(path, xml));
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("a.anim.xml")), makeClip(), errors));
    anim::GestureCatalog c;
    // Missing file: reported at the sample's animation attribute.
    QVERIFY(!readCatalog(path, c, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].file, path);
    QCOMPARE(errors[0].line, 5);
    QCOMPARE(errors[0].column, 13);
    QVERIFY2(errors[0].message.contains(QStringLiteral("does not exist")),
             qPrintable(errors[0].message));

    // Phases that do not match: GestureCatalog::validate() at the second sample.
    anim::Clip b = makeClip();
    b.phases.pop_back();
    b.phases.back().end = 1.7f;
    errors.clear();
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("b.anim.xml")), b, errors));
    QVERIFY(!readCatalog(path, c, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].line, 5);
    QCOMPARE(errors[0].column, 13);
    QVERIFY2(errors[0].message.contains(QStringLiteral("phases")), qPrintable(errors[0].message));

    // A channel for a joint the skeleton lacks: reported in the animation file.
    errors.clear();
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("b.anim.xml")), makeClip(), errors));
    anim::Skeleton small({{"root", -1, {}, {1, 0, 0, 0}, 0}, {"spine", 0, {}, {1, 0, 0, 0}, 0}});
    QVERIFY(!readCatalog(path, c, errors, &small));
    QVERIFY(!errors.isEmpty());
    QCOMPARE(errors[0].file, dir.filePath(QStringLiteral("a.anim.xml")));
    QVERIFY2(errors[0].message.contains(QStringLiteral("'head'")), qPrintable(errors[0].message));
    QCOMPARE(errors[0].line, 16); // the head's <Channel>
    QCOMPARE(errors[0].column, 5);
}

void TestFormats::readModelErrors()
{
    QTemporaryDir dir;
    FormatErrors errors;
    const QString path = dir.filePath(QStringLiteral("m.model.xml"));
    anim::Model model = makeModel();
    QVERIFY(writeModel(path, model, errors));
    QFile::remove(dir.filePath(QStringLiteral("m.face.mesh.xml")));
    anim::Model back;
    QVERIFY(!readModel(path, back, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].line, 11);
    QCOMPARE(errors[0].column, 15);
    QVERIFY(errors[0].message.contains(QStringLiteral("m.face.mesh.xml")));

    // A mesh skinned to a joint the model does not have: at the row in the mesh file.
    model.meshes.pop_back();
    model.meshes[0].joints[2][1] = 7;
    errors.clear();
    QVERIFY(writeModel(path, model, errors));
    QVERIFY(!readModel(path, back, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].file, dir.filePath(QStringLiteral("m.body.mesh.xml")));
    QCOMPARE(errors[0].line, 30);
    QCOMPARE(errors[0].column, 9);
    QVERIFY2(errors[0].message.contains(QStringLiteral("joint 7")), qPrintable(errors[0].message));
}

void TestFormats::parseErrors_data()
{
    QTest::addColumn<QString>("kind");
    QTest::addColumn<QByteArray>("xml");
    QTest::addColumn<int>("line");
    QTest::addColumn<int>("column");
    QTest::addColumn<QString>("message");

    const QByteArray mesh3 =
        "  <Positions>\n    0 0 0\n    1 0 0\n    0 1 0\n  </Positions>\n"
        "  <Normals>\n    0 0 1\n    0 0 1\n    0 0 1\n  </Normals>\n"
        "  <Skin>\n    0 0 0 0 1 0 0 0\n    0 0 0 0 1 0 0 0\n    0 0 0 0 1 0 0 0\n"
        "  </Skin>\n";
    auto row = [](const char *name, const char *kind, const QByteArray &xml, int line, int column,
                  const char *message) {
        QTest::newRow(name) << QString::fromLatin1(kind) << xml << line << column
                            << QString::fromLatin1(message);
    };
    // -- any file
    row("not well-formed", "mesh", "<Mesh version=\"1\">\n  <Positions>\n</Mesh>\n", 3, -1,
        "not well-formed");
    row("empty file", "mesh", "", 1, -1, "not well-formed");
    row("wrong root", "animation", "<?xml version=\"1.0\"?>\n<Model version=\"1\"/>", 2, 1,
        "starts with <Animation");
    row("no version", "mesh", "<Mesh>\n</Mesh>", 1, 1, "version=\"1\"");
    row("unsupported version", "mesh", "<Mesh  version=\"2\"/>", 1, 8, "not supported");
    row("unknown attribute", "mesh", "<Mesh version=\"1\" colour=\"1 1 1 1\"/>", 1, 19,
        "no attribute 'colour'");
    row("unknown element", "mesh", "<Mesh version=\"1\">\n  <Colors/>\n</Mesh>", 2, 3,
        "unknown element <Colors>");
    row("stray text", "animation",
        "<Animation version=\"1\" duration=\"1\">\n  <Phases>\n    hello\n  "
        "</Phases>\n</Animation>",
        3, 5, "unexpected text");
    row("unknown entity", "catalog", "<Gestures version=\"1\">&nbsp;</Gestures>", 1, -1, "");
    // -- mesh
    row("bad color", "mesh", "<Mesh version=\"1\"\n      color=\"1 1 1\"/>", 2, 7,
        "4 numbers (r g b a), not 3");
    row("bad number", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n    1 x 0\n  </Positions>\n</Mesh>", 4, 7,
        "'x' is not a finite number");
    row("infinite number", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 1e39\n  </Positions>\n</Mesh>", 3, 9,
        "not a finite number");
    row("wrong count", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n    1 0\n  </Positions>\n</Mesh>", 4, 5,
        "5 numbers, not a multiple of 3");
    row("child in numbers", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0 <b/>\n  </Positions>\n</Mesh>", 3, 11,
        "numbers only");
    row("twice", "mesh", "<Mesh version=\"1\">\n  <Positions/>\n  <Positions/>\n</Mesh>", 3, 3,
        "appears twice");
    row("normals count", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n  </Positions>\n  <Normals>\n  "
        "</Normals>\n</Mesh>",
        5, 3, "0 rows for 1 positions");
    row("triangle out of range", "mesh",
        "<Mesh version=\"1\">\n" + mesh3 +
            "  <Triangles>\n    0 1 2\n    2 1 3\n  </Triangles>\n</Mesh>",
        19, 5, "triangle index 3 is out of range");
    row("weights sum", "mesh",
        "<Mesh version=\"1\">\n" +
            QByteArray(mesh3).replace("    0 0 0 0 1 0 0 0\n  </Skin>",
                                      "    0 0 0 0 0.5 0.25 0 0\n  </Skin>") +
            "</Mesh>",
        15, 5, "sum to 0.75");
    row("negative weight", "mesh",
        "<Mesh version=\"1\">\n" +
            QByteArray(mesh3).replace("    0 0 0 0 1 0 0 0\n  </Skin>",
                                      "    0 1 0 0 1.5 -0.5 0 0\n  </Skin>") +
            "</Mesh>",
        15, 17, "must not be negative");
    row("joint index range", "mesh",
        "<Mesh version=\"1\">\n" +
            QByteArray(mesh3).replace("    0 0 0 0 1 0 0 0\n  </Skin>",
                                      "    0 70000 0 0 1 0 0 0\n  </Skin>") +
            "</Mesh>",
        15, 7, "out of range");
    row("bad index", "mesh",
        "<Mesh version=\"1\">\n" + mesh3 + "  <Triangles>\n    0 1 -2\n  </Triangles>\n</Mesh>", 18,
        9, "'-2' is not an index");
    row("morph vertex", "mesh",
        "<Mesh version=\"1\">\n" + mesh3 +
            "  <MorphTargets>\n    <MorphTarget name=\"a\">\n      0 1 0 0\n      3 1 0 0\n    "
            "</MorphTarget>\n"
            "  </MorphTargets>\n</Mesh>",
        20, 7, "moves vertex 3");
    row("morph bool", "mesh",
        "<Mesh version=\"1\">\n  <MorphTargets>\n    <MorphTarget name=\"a\" normals=\"yes\"/>\n  "
        "</MorphTargets>\n</Mesh>",
        3, 27, "not a boolean");
    row("missing skin", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n  </Positions>\n  <Normals>\n    0 0 1\n  "
        "</Normals>\n</Mesh>",
        1, 1, "<Skin> has 0 rows for 1 positions");
    // -- model
    const QByteArray joints = "<Model version=\"1\">\n  <Joints>\n    <Joint name=\"a\"/>\n";
    row("unknown parent", "model",
        joints + "    <Joint name=\"b\" parent=\"c\"/>\n  </Joints>\n</Model>", 4, 21,
        "parent 'c' is not a joint listed above 'b'");
    row("non-unit rotation", "model",
        joints + "    <Joint name=\"b\" rotation=\"1 1 0 0\"/>\n  </Joints>\n</Model>", 4, 21,
        "not a unit quaternion");
    row("duplicate joint", "model", joints + "    <Joint name=\"a\"/>\n  </Joints>\n</Model>", 4,
        12, "defined twice");
    row("bad offset", "model",
        joints + "    <Joint name=\"b\" offset=\"0 0 abc\"/>\n  </Joints>\n</Model>", 4, 21,
        "'abc' is not a finite number");
    row("negative length", "model",
        joints + "    <Joint name=\"b\" length=\"-1\"/>\n  </Joints>\n</Model>", 4, 21,
        "must not be negative");
    row("joint child", "model",
        joints + "    <Joint name=\"b\"><x/></Joint>\n  </Joints>\n</Model>", 4, 21,
        "takes no child elements");
    row("mesh without file", "model",
        "<Model version=\"1\">\n  <Meshes>\n    <Mesh name=\"x\"/>\n  </Meshes>\n</Model>", 3, 5,
        "needs the attribute 'file'");
    row("no joints", "model", "<Model version=\"1\"/>", 1, 1, "no joints");
    // -- animation
    const QByteArray anim = "<Animation version=\"1\" duration=\"2\">\n";
    row("keys not ascending", "animation",
        anim + "  <Channel joint=\"a\" type=\"translation\">\n    0 0 0 0\n    1 0 0 0\n    1 0 0 "
               "0\n  </Channel>\n</Animation>",
        5, 5, "keytimes must ascend");
    row("non-unit key", "animation",
        anim + "  <Channel joint=\"a\" type=\"rotation\">\n    0 1 0 0 0\n    1 0.5 0 0 0\n  "
               "</Channel>\n</Animation>",
        4, 5, "not a unit quaternion");
    row("key count", "animation",
        anim + "  <Channel joint=\"a\" type=\"rotation\">\n    0 1 0 0 0\n    1 1 0 0\n  "
               "</Channel>\n</Animation>",
        4, 5, "9 numbers, not a multiple of 5");
    row("empty channel", "animation",
        anim + "  <Channel joint=\"a\" type=\"rotation\"/>\n</Animation>", 2, 3, "has no keys");
    row("channel type", "animation", anim + "  <Channel joint=\"a\" type=\"scale\"/>\n</Animation>",
        2, 22, "not a channel type");
    row("second channel", "animation",
        anim + "  <Channel joint=\"a\" type=\"translation\">0 0 0 0</Channel>\n"
               "  <Channel joint=\"a\" type=\"translation\">0 0 0 0</Channel>\n</Animation>",
        3, 3, "second translation channel");
    row("bad bool", "animation",
        anim + "  <Phases>\n    <Phase name=\"s\" begin=\"0\" end=\"1\" performing=\"yes\"/>\n  "
               "</Phases>\n</Animation>",
        3, 39, "not a boolean");
    row("missing end", "animation",
        anim + "  <Phases>\n    <Phase name=\"s\" begin=\"0\"/>\n  </Phases>\n</Animation>", 3, 5,
        "needs the attribute 'end'");
    row("phase after duration", "animation",
        anim +
            "  <Phases>\n    <Phase name=\"s\" begin=\"0\" end=\"3\"/>\n  </Phases>\n</Animation>",
        3, 31, "after the duration");
    row("phases overlap", "animation",
        anim + "  <Phases>\n    <Phase name=\"a\" begin=\"0\" end=\"1\"/>\n    <Phase name=\"b\" "
               "begin=\"0.5\" end=\"2\"/>\n"
               "  </Phases>\n</Animation>",
        4, 21, "do not overlap");
    row("zero duration", "animation", "<Animation version=\"1\" duration=\"0\"/>", 1, 24,
        "positive");
    row("missing duration", "animation", "<Animation version=\"1\"/>", 1, 1, "'duration'");
    // -- gestures
    const QByteArray gesture = "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Adverb "
                               "name=\"a\" min=\"0\" max=\"1\"/>\n";
    row("position count", "catalog",
        gesture + "    <Sample animation=\"x\" position=\"0 1\"/>\n  </Gesture>\n</Gestures>", 4,
        27, "2 coordinates but the gesture has 1 adverbs");
    row("position range", "catalog",
        gesture + "    <Sample animation=\"x\" position=\"2\"/>\n  </Gesture>\n</Gestures>", 4, 27,
        "outside the adverb's range");
    row("same position", "catalog",
        gesture + "    <Sample animation=\"x\" position=\"1\"/>\n    <Sample animation=\"y\" "
                  "position=\"1\"/>\n"
                  "  </Gesture>\n</Gestures>",
        5, 5, "same position as 'x'");
    row("adverb range", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Adverb name=\"a\" min=\"1\" "
        "max=\"1\"/>\n",
        3, 30, "greater than min");
    row("no samples", "catalog", gesture + "  </Gesture>\n</Gestures>", 2, 3, "has no samples");
    row("motion type", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\" type=\"beat\"/>\n</Gestures>", 2, 21,
        "not a motion type");
    row("duplicate gesture", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Sample animation=\"x\"/>\n  "
        "</Gesture>\n"
        "  <Gesture name=\"g\"/>\n</Gestures>",
        5, 12, "defined twice");
    row("doc with element", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Doc>see <b>this</b></Doc>\n  "
        "</Gesture>\n</Gestures>",
        3, 14, "text only");
}

void TestFormats::parseErrors()
{
    QFETCH(QString, kind);
    QFETCH(QByteArray, xml);
    QFETCH(int, line);
    QFETCH(int, column);
    QFETCH(QString, message);
    FormatErrors errors;
    const QString file = QStringLiteral("in.xml");
    bool ok = true;
    if (kind == u"mesh") {
        anim::Mesh m;
        ok = parseMesh(xml, file, m, errors);
    } else if (kind == u"model") {
        anim::Model m;
        QStringList files;
        ok = parseModel(xml, file, m, files, errors);
    } else if (kind == u"animation") {
        anim::Clip c;
        ok = parseAnimation(xml, file, c, errors);
    } else {
        anim::GestureCatalog c;
        ok = parseCatalog(xml, file, c, errors);
    }
    QVERIFY(!ok);
    QCOMPARE(errors.size(), 1);
    const FormatError &e = errors[0];
    QCOMPARE(e.file, file);
    QVERIFY2(e.message.contains(message), qPrintable(e.toString()));
    QCOMPARE(e.line, line);
    if (column >= 0) QCOMPARE(e.column, column);
    QVERIFY(e.column >= 1);
    QVERIFY(
        e.toString().startsWith(QStringLiteral("in.xml:%1:%2: error: ").arg(e.line).arg(e.column)));
}

void TestFormats::hostileInput()
{
    // Truncations and random damage of valid files of every kind: errors, never a crash.
    const QList<QPair<QString, QByteArray>> files = {
        {QStringLiteral("mesh"), serializeMesh(makeMesh())},
        {QStringLiteral("model"),
         serializeModel(makeModel(), {QStringLiteral("a"), QStringLiteral("b")})},
        {QStringLiteral("animation"), serializeAnimation(makeClip())},
        {QStringLiteral("catalog"), serializeCatalog(makeCatalog())},
    };
    auto parse = [](const QString &kind, const QByteArray &xml) {
        FormatErrors errors;
        bool ok;
        if (kind == u"mesh") {
            anim::Mesh m;
            ok = parseMesh(xml, QStringLiteral("x"), m, errors);
        } else if (kind == u"model") {
            anim::Model m;
            QStringList f;
            ok = parseModel(xml, QStringLiteral("x"), m, f, errors);
        } else if (kind == u"animation") {
            anim::Clip c;
            ok = parseAnimation(xml, QStringLiteral("x"), c, errors);
        } else {
            anim::GestureCatalog c;
            ok = parseCatalog(xml, QStringLiteral("x"), c, errors);
        }
        return ok ? 1 : (errors.isEmpty() || errors[0].message.isEmpty() ? -1 : 0);
    };
    QRandomGenerator random(20240601);
    const char junk[] = "<>&\"'= \n/x0.-e9!?[]";
    for (const auto &[kind, xml] : files) {
        QCOMPARE(parse(kind, xml), 1);
        for (qsizetype n = 0; n < xml.size() - 3; n += 7)
            QVERIFY(parse(kind, xml.left(n)) == 0);
        for (int i = 0; i < 1500; ++i) {
            QByteArray damaged = xml;
            for (int k = 0, edits = 1 + random.bounded(3); k < edits; ++k) {
                const qsizetype at = random.bounded(int(damaged.size()));
                switch (random.bounded(3)) {
                case 0:
                    damaged[at] = junk[random.bounded(int(sizeof(junk) - 1))];
                    break;
                case 1:
                    damaged.remove(at, 1 + random.bounded(5));
                    break;
                default:
                    damaged.insert(at, junk[random.bounded(int(sizeof(junk) - 1))]);
                    break;
                }
            }
            QVERIFY(parse(kind, damaged) >= 0); // success, or an error with a message
        }
    }
    // Deep nesting, entity expansion, binary junk, an enormous number.
    QVERIFY(parse(QStringLiteral("mesh"),
                  "<Mesh version=\"1\">" + QByteArray(100000 * 3, 'x').replace("xxx", "<a>")) == 0);
    const QByteArray laughs =
        "<?xml version=\"1.0\"?>\n<!DOCTYPE Mesh [\n <!ENTITY a "
        "\"aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\">\n"
        " <!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">\n"
        " <!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\">\n"
        " <!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\">\n"
        " <!ENTITY e \"&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;\">\n]>\n"
        "<Mesh version=\"1\" name=\"&e;\"/>";
    QVERIFY(parse(QStringLiteral("mesh"), laughs) == 0);
    QByteArray binary(4096, '\0');
    for (char &c : binary)
        c = char(random.bounded(256));
    for (const auto &[kind, xml] : files)
        QVERIFY(parse(kind, binary) == 0);
    QVERIFY(parse(QStringLiteral("animation"),
                  "<Animation version=\"1\" duration=\"1" + QByteArray(100000, '0') + "\"/>") == 0);
    QVERIFY(
        parse(QStringLiteral("catalog"),
              "<Gestures version=\"1\"><Gesture name=\"g\"><Sample animation=\"a\" position=\"" +
                  QByteArray(5000, '1').replace("11", "1 ") + "\"/></Gesture></Gestures>") == 0);
}

void TestFormats::hugeInputIsRefused()
{
    // More than 10 million numbers: refused before they are all stored.
    QByteArray xml = "<Mesh version=\"1\">\n<Positions>\n";
    xml += QByteArray("0 0 0\n").repeated(3'333'334);
    xml += "</Positions>\n</Mesh>\n";
    anim::Mesh m;
    FormatErrors errors;
    QVERIFY(!parseMesh(xml, QStringLiteral("big"), m, errors));
    QVERIFY2(errors.size() == 1 &&
                 errors[0].message.contains(QStringLiteral("more than 10000000 numbers")),
             qPrintable(joined(errors)));
    QCOMPARE(errors[0].line, 3'333'336);
    // More joints than skin indices can address.
    QByteArray model = "<Model version=\"1\"><Joints>\n<Joint name=\"j0\"/>\n";
    for (int i = 1; i <= 65536; ++i)
        model += "<Joint name=\"j" + QByteArray::number(i) + "\" parent=\"j0\"/>\n";
    model += "</Joints></Model>";
    anim::Model mm;
    QStringList files;
    errors.clear();
    QVERIFY(!parseModel(model, QStringLiteral("big"), mm, files, errors));
    QVERIFY2(errors[0].message.contains(QStringLiteral("at most 65536 joints")),
             qPrintable(joined(errors)));
}

void TestFormats::importBvh_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("joints");
    if (!QDir(kModels).exists()) {
        QTest::newRow("missing") << QString() << 0;
        return;
    }
    const QStringList files =
        QDir(kModels + QStringLiteral("/BVH")).entryList({QStringLiteral("*.bvh")});
    for (const QString &f : files)
        QTest::newRow(qPrintable(f))
            << kModels + QStringLiteral("/BVH/") + f << (f == u"01_01.bvh" ? 31 : -1);
}

void TestFormats::importBvh()
{
    REQUIRE_MODELS();
    QFETCH(QString, file);
    QFETCH(int, joints);
    ImportResult r;
    FormatErrors errors;
    QVERIFY2(importScene(file, r, errors), qPrintable(joined(errors)));
    if (joints >= 0) QCOMPARE(r.model.skeleton.size(), joints);
    QVERIFY(r.model.skeleton.size() > 10);
    QVERIFY(r.model.meshes.empty()); // assimp's stick figure is not imported
    QCOMPARE(r.clips.size(), size_t(1));
    const anim::Clip &clip = r.clips[0];
    QCOMPARE(clip.name, QFileInfo(file).completeBaseName().toStdString());
    QVERIFY(clip.duration > 1);
    QVERIFY(clip.rotations.size() >= size_t(r.model.skeleton.size()) - 10);
    QCOMPARE(clip.translations.size(), size_t(1)); // the root; the others never move

    // Through the native writer and reader: exact.
    QTemporaryDir dir;
    QStringList written;
    QVERIFY2(writeImport(r, dir.path(), errors, &written), qPrintable(joined(errors)));
    QCOMPARE(written.size(), 2);
    anim::Model model;
    QVERIFY2(readModel(written[0], model, errors), qPrintable(joined(errors)));
    QCOMPARE(diff(r.model, model), QString());
    anim::Clip back;
    QVERIFY2(readAnimation(written[1], back, errors), qPrintable(joined(errors)));
    back.bind(model.skeleton);
    QCOMPARE(diff(clip, back), QString());
    QFile f(written[1]);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readAll() == serializeAnimation(back));
    QCOMPARE(serializeModel(model, meshFileNames(written[0], model)), serializeModel(r.model, {}));
}

void TestFormats::bvhWorldPositionsMatchAssimp()
{
    REQUIRE_MODELS();
    const QString file = kModels + QStringLiteral("/BVH/01_01.bvh");
    ImportResult r;
    FormatErrors errors;
    QVERIFY2(importScene(file, r, errors), qPrintable(joined(errors)));
    const anim::Skeleton &skeleton = r.model.skeleton;
    const anim::Clip &clip = r.clips[0];

    Assimp::Importer importer;
    const aiScene *scene = importer.ReadFile(file.toStdString(), aiProcess_ValidateDataStructure);
    QVERIFY(scene && scene->mNumAnimations == 1);
    const aiAnimation &anim = *scene->mAnimations[0];
    const double tps = anim.mTicksPerSecond > 0 ? anim.mTicksPerSecond : 25;

    double worst = 0;
    int compared = 0;
    const double frames = anim.mDuration;
    for (double ticks : {0.0, 1.0, 2.5, 100.0, 555.5, 1000.0, 2000.25, frames - 1, frames}) {
        std::map<std::string, aiVector3D> expected;
        assimpWorld(scene->mRootNode, anim, ticks, aiMatrix4x4(), expected);
        anim::Pose pose = anim::Pose::rest(skeleton);
        anim::sampleClip(clip, float(ticks / tps), pose);
        std::vector<glm::mat4> world;
        anim::localToModel(skeleton, pose, world);
        double size = 0;
        for (const auto &[name, p] : expected)
            size = std::max(size, double(p.Length()));
        QVERIFY(size > 1);
        for (int j = 0; j < skeleton.size(); ++j) {
            const auto it = expected.find(skeleton[j].name);
            QVERIFY2(it != expected.end(), skeleton[j].name.c_str());
            const glm::vec3 ours(world[size_t(j)][3]);
            const glm::vec3 theirs(it->second.x, it->second.y, it->second.z);
            const double error =
                glm::length(ours - theirs) / std::max(double(glm::length(theirs)), size * 1e-2);
            worst = std::max(worst, error);
            ++compared;
            if (error > 1e-4)
                QFAIL(qPrintable(
                    QStringLiteral("joint %1 at tick %2: ours (%3 %4 %5), assimp's (%6 %7 %8)")
                        .arg(QString::fromStdString(skeleton[j].name))
                        .arg(ticks)
                        .arg(ours.x)
                        .arg(ours.y)
                        .arg(ours.z)
                        .arg(theirs.x)
                        .arg(theirs.y)
                        .arg(theirs.z)));
        }
    }
    QCOMPARE(compared, 9 * 31);
    qInfo("largest relative error of %d joint world positions: %.3g", compared, worst);
}

void TestFormats::importSkinned_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("clips");
    QTest::addColumn<bool>("blended"); ///< some vertex has weights on two joints
    QTest::newRow("glTF 2.0") << QStringLiteral("glTF2/simple_skin/simple_skin.gltf") << 1 << true;
    QTest::newRow("Collada") << QStringLiteral("Collada/box_nested_animation.dae") << 1 << false;
    QTest::newRow("FBX") << QStringLiteral("FBX/animation_with_skeleton.fbx") << 1 << true;
    QTest::newRow("FBX 2") << QStringLiteral("FBX/huesitos.fbx") << 1 << true;
    QTest::newRow("DirectX") << QStringLiteral("X/anim_test.x") << 1 << true;
}

void TestFormats::importSkinned()
{
    REQUIRE_MODELS();
    QFETCH(QString, file);
    QFETCH(int, clips);
    QFETCH(bool, blended);
    const QString path = kModels + u'/' + file;
    if (!QFile::exists(path)) QSKIP(qPrintable(path + QStringLiteral(" is missing")));
    ImportResult r;
    FormatErrors errors;
    QVERIFY2(importScene(path, r, errors), qPrintable(joined(errors)));
    QVERIFY(!r.model.meshes.empty());
    QVERIFY(r.model.skeleton.size() >= 2);
    QCOMPARE(int(r.clips.size()), clips);
    bool skinnedToSeveral = false, skinnedToBone = false;
    for (const anim::Mesh &m : r.model.meshes) {
        QCOMPARE(QString::fromStdString(m.validate(r.model.skeleton.size())), QString());
        QVERIFY(!m.indices.empty());
        for (size_t v = 0; v < m.weights.size(); ++v) {
            skinnedToSeveral =
                skinnedToSeveral || (m.weights[v].y > 0 && m.joints[v][1] != m.joints[v][0]);
            skinnedToBone = skinnedToBone || m.joints[v][0] > 0;
        }
    }
    QVERIFY(skinnedToBone);
    QCOMPARE(skinnedToSeveral, blended);
    for (const anim::Clip &c : r.clips) {
        QCOMPARE(QString::fromStdString(c.validate()), QString());
        QVERIFY(!c.rotations.empty() || !c.translations.empty());
    }
    // The import round-trips through the native files.
    QTemporaryDir dir;
    QStringList written;
    QVERIFY2(writeImport(r, dir.path(), errors, &written), qPrintable(joined(errors)));
    anim::Model model;
    QVERIFY2(readModel(written[0], model, errors), qPrintable(joined(errors)));
    QCOMPARE(diff(r.model, model), QString());
    for (size_t i = 0; i < r.clips.size(); ++i) {
        anim::Clip back;
        QVERIFY2(
            readAnimation(written[written.size() - qsizetype(r.clips.size() - i)], back, errors),
            qPrintable(joined(errors)));
        back.bind(model.skeleton);
        QCOMPARE(diff(r.clips[i], back), QString());
    }
}

void TestFormats::importMorphTargets()
{
    REQUIRE_MODELS();
    const QString path =
        kModels +
        QStringLiteral("/glTF2/glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf");
    if (!QFile::exists(path)) QSKIP("AnimatedMorphCube.gltf is missing");
    ImportResult r;
    FormatErrors errors;
    QVERIFY2(importScene(path, r, errors), qPrintable(joined(errors)));
    QCOMPARE(r.model.meshes.size(), size_t(1));
    const anim::Mesh &m = r.model.meshes[0];
    QCOMPARE(m.morphs.size(), size_t(2));
    for (const anim::MorphTarget &t : m.morphs) {
        QVERIFY(!t.vertices.empty());
        QVERIFY(t.vertices.size() < m.positions.size()); // sparse
        QCOMPARE(t.normalDeltas.size(), t.vertices.size());
        for (size_t k = 0; k < t.vertices.size(); ++k)
            QVERIFY(glm::length(t.positionDeltas[k]) > 0 || glm::length(t.normalDeltas[k]) > 0);
    }
    QVERIFY(r.warnings.join(u' ').contains(QStringLiteral("morph weights")));
    QByteArray xml = serializeMesh(m);
    anim::Mesh back;
    QVERIFY(parseMesh(xml, QStringLiteral("cube"), back, errors));
    QCOMPARE(diff(m, back), QString());
}

void TestFormats::importInvalid()
{
    REQUIRE_MODELS();
    QDirIterator it(kModels + QStringLiteral("/invalid"), QDir::Files);
    int failed = 0, files = 0;
    while (it.hasNext()) {
        const QString path = it.next();
        ++files;
        ImportResult r;
        FormatErrors errors;
        QElapsedTimer timer;
        timer.start();
        const bool ok = importScene(path, r, errors);
        QVERIFY2(timer.elapsed() < 20000, qPrintable(path));
        if (ok) {
            // malformed2.obj only names a material that does not exist.
            QVERIFY2(path.endsWith(QStringLiteral("malformed2.obj")), qPrintable(path));
            continue;
        }
        ++failed;
        QCOMPARE(errors.size(), 1);
        QCOMPARE(errors[0].file, path);
        QVERIFY2(errors[0].message.size() > 10, qPrintable(errors[0].toString()));
    }
    QVERIFY(files >= 10);
    QVERIFY(failed >= files - 1);
    FormatErrors errors;
    ImportResult r;
    QVERIFY(!importScene(QStringLiteral("/nonexistent/x.bvh"), r, errors));
    QVERIFY(errors[0].message.contains(QStringLiteral("does not exist")));
}

void TestFormats::cliImport()
{
    REQUIRE_MODELS();
    QTemporaryDir dir;
    QProcess p;
    p.start(QStringLiteral(MPML3D_CLI),
            {QStringLiteral("import"), kModels + QStringLiteral("/BVH/01_01.bvh"),
             QStringLiteral("--out"), dir.path()});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 0);
    const QString out = QString::fromUtf8(p.readAllStandardOutput());
    QVERIFY2(out.contains(QStringLiteral("31 joints, 0 meshes, 1 clips")), qPrintable(out));
    QVERIFY2(
        out.contains(QStringLiteral("wrote ") + dir.filePath(QStringLiteral("01_01.anim.xml"))),
        qPrintable(out));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("01_01.model.xml"))));

    const QString bad = dir.filePath(QStringLiteral("bad.bvh"));
    QVERIFY(writeBytes(bad, "HIERARCHY\nROOT Hips\n{\n"));
    p.start(QStringLiteral(MPML3D_CLI),
            {QStringLiteral("import"), bad, QStringLiteral("--out"), dir.path()});
    QVERIFY(p.waitForFinished(60000));
    QCOMPARE(p.exitCode(), 1);
    const QString err = QString::fromUtf8(p.readAllStandardError());
    QVERIFY2(err.startsWith(bad + QStringLiteral(": error: ")), qPrintable(err));
}

QTEST_GUILESS_MAIN(TestFormats)
#include "tst_formats.moc"
