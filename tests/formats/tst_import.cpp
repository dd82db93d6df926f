// The assimp import: BVH, glTF, FBX, Collada into the native data, checked against
// assimp's own evaluation of the scene.
#include "anim/skeleton.h"
#include "formatcompare.h"
#include "formats/importer.h"
#include "formats/nativeformats.h"
#include "waits.h"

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

using namespace formatstest;

namespace {

const QString kModels = QStringLiteral("/usr/share/assimp/models");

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

class TestImport : public QObject
{
    Q_OBJECT

private slots:

    void importBvh_data();
    void importBvh();
    void bvhWorldPositionsMatchAssimp();
    void importSkinned_data();
    void importSkinned();
    void importMorphTargets();
    void importInvalid();
    void malformedBvh_data();
    void malformedBvh();
    void wellFormedBvh_data();
    void wellFormedBvh();
    void cliImport();
};

namespace {

/// A small BVH clip that imports: two joints and an end site, two frames. Rows of the
/// tables below edit it.
const QByteArray kBvh = "HIERARCHY\n"
                        "ROOT Hips\n"
                        "{\n"
                        "  OFFSET 0 0 0\n"
                        "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                        "  JOINT Spine\n"
                        "  {\n"
                        "    OFFSET 0 10 0\n"
                        "    CHANNELS 3 Zrotation Yrotation Xrotation\n"
                        "    End Site\n"
                        "    {\n"
                        "      OFFSET 0 5 0\n"
                        "    }\n"
                        "  }\n"
                        "}\n"
                        "MOTION\n"
                        "Frames: 2\n"
                        "Frame Time: 0.04\n"
                        "0 0 0 0 0 0 0 0 0\n"
                        "1 2 3 4 5 6 7 8 9\n";

/// kBvh with `from` replaced by `to` (which must occur once).
QByteArray bvhWith(const QByteArray &from, const QByteArray &to)
{
    Q_ASSERT(kBvh.count(from) == 1);
    QByteArray b = kBvh;
    return b.replace(from, to);
}

/// A hierarchy of `depth` joints, each the child of the one before, with one frame in
/// which the last joint turns (so that every joint is imported); '@' before joint
/// `markBefore`.
QByteArray nestedBvh(int depth, int markBefore = -1)
{
    QByteArray b = "HIERARCHY\nROOT J1\n{\nOFFSET 0 0 0\n";
    for (int i = 2; i <= depth; ++i) {
        b += "CHANNELS 3 Zrotation Xrotation Yrotation\n";
        if (i == markBefore) b += '@';
        b += "JOINT J" + QByteArray::number(i) + "\n{\nOFFSET 0 1 0\n";
    }
    b += "CHANNELS 3 Zrotation Xrotation Yrotation\nEnd Site\n{\nOFFSET 0 1 0\n}\n";
    for (int i = 0; i < depth; ++i)
        b += "}\n";
    b += "MOTION\nFrames: 1\nFrame Time: 0.04\n";
    for (int i = 1; i < depth; ++i)
        b += "0 0 0 ";
    return b + "0 0 30\n";
}

} // namespace

void TestImport::importBvh_data()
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

void TestImport::importBvh()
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

void TestImport::bvhWorldPositionsMatchAssimp()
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

void TestImport::importSkinned_data()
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

void TestImport::importSkinned()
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

void TestImport::importMorphTargets()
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

void TestImport::importInvalid()
{
    REQUIRE_MODELS();
    QDirIterator it(kModels + QStringLiteral("/invalid"), QDir::Files);
    int failed = 0, files = 0;
    while (it.hasNext()) {
        const QString path = it.next();
        ++files;
        ImportResult r;
        FormatErrors errors;
        // A hang is CTest's to catch (its timeout); the log then names the file.
        qInfo("importing %s", qPrintable(path));
        const bool ok = importScene(path, r, errors);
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

void TestImport::malformedBvh_data()
{
    // Each row is a BVH file with '@' where the error must point; the message must contain
    // the last column's text.
    QTest::addColumn<QByteArray>("bvh");
    QTest::addColumn<QString>("message");
    const QByteArray frame2 = "1 2 3 4 5 6 7 8 9";
    for (const char *bad :
         {"nan", "NaN", "inf", "-inf", "infinity", "1e308", "-1e308", "1e999", "1e8"}) {
        QTest::addRow("motion %s", bad)
            << bvhWith(frame2, "1 2 3 4 @" + QByteArray(bad) + " 6 7 8 9")
            << QStringLiteral("frame 2's Yrotation of joint 'Hips'");
    }
    QTest::newRow("motion abc") << bvhWith(frame2, "1 2 3 4 5 6 7 @abc 9")
                                << QStringLiteral("frame 2's Yrotation of joint 'Spine' must be a "
                                                  "number, not 'abc'");
    QTest::newRow("motion 1.5x") << bvhWith(frame2, "1 2 3 4 5 6 7 8 @1.5x")
                                 << QStringLiteral("not '1.5x'");
    QTest::newRow("motion too few values") << bvhWith(frame2 + "\n", "1 2 3 4 5 6 7 8\n@")
                                           << QStringLiteral("the file ends where frame 2's "
                                                             "Xrotation of joint 'Spine'");
    QTest::newRow("frames negative")
        << bvhWith("Frames: 2", "Frames: @-5") << QStringLiteral("at least 1, not '-5'");
    QTest::newRow("frames zero") << bvhWith("Frames: 2", "Frames: @0")
                                 << QStringLiteral("at least 1, not '0'");
    QTest::newRow("frames fraction")
        << bvhWith("Frames: 2", "Frames: @2.5") << QStringLiteral("whole number");
    QTest::newRow("frames nan") << bvhWith("Frames: 2", "Frames: @nan")
                                << QStringLiteral("the number of frames is 'nan'");
    QTest::newRow("frames abc") << bvhWith("Frames: 2", "Frames: @abc")
                                << QStringLiteral("the number of frames must be a number");
    QTest::newRow("frames huge") << bvhWith("Frames: 2", "Frames: @9000000")
                                 << QStringLiteral("split the file");
    QTest::newRow("frames keyword")
        << bvhWith("Frames: 2", "@Frame: 2") << QStringLiteral("expected Frames: here");
    for (const char *bad : {"0", "-0.04", "-0", "nan", "inf"})
        QTest::addRow("frame time %s", bad)
            << bvhWith("Frame Time: 0.04", "Frame Time: @" + QByteArray(bad))
            << QStringLiteral("the frame time");
    QTest::newRow("frame time missing")
        << bvhWith("Frame Time: 0.04\n", "Frame Time:\n@") << QStringLiteral("the frame time");
    QTest::newRow("no hierarchy") << "@HIERARCH\n" + kBvh.mid(10)
                                  << QStringLiteral("expected HIERARCHY here, found 'HIERARCH'");
    QTest::newRow("empty") << QByteArray("@") << QStringLiteral("found the end of the file");
    QTest::newRow("truncated") << QByteArray("HIERARCHY\nROOT Hips\n{\n@")
                               << QStringLiteral("found the end of the file");
    QTest::newRow("offset abc") << bvhWith("OFFSET 0 10 0", "OFFSET 0 @ten 0")
                                << QStringLiteral("the offset's y must be a number");
    QTest::newRow("offset nan") << bvhWith("OFFSET 0 10 0", "OFFSET 0 10 @nan")
                                << QStringLiteral("the offset's z is 'nan'");
    QTest::newRow("channels 7") << bvhWith("CHANNELS 3 Zrotation", "CHANNELS @7 Zrotation")
                                << QStringLiteral("0 to 6");
    QTest::newRow("channels -1") << bvhWith("CHANNELS 3 Zrotation", "CHANNELS @-1 Zrotation")
                                 << QStringLiteral("0 to 6");
    QTest::newRow("channel name") << bvhWith("3 Zrotation Yrotation", "3 Zrotation @Wrotation")
                                  << QStringLiteral("found 'Wrotation'");
    QTest::newRow("unknown keyword") << bvhWith("  JOINT Spine", "  @JOINTS Spine")
                                     << QStringLiteral("in joint 'Hips', found 'JOINTS'");
    QTest::newRow("end without site")
        << bvhWith("End Site", "End @Sight") << QStringLiteral("End Site");
    QTest::newRow("joint without name")
        << bvhWith("  JOINT Spine\n  {", "  JOINT\n  @{") << QStringLiteral("the joint's name");
    QTest::newRow("nested 257 deep") << nestedBvh(257, 257) << QStringLiteral("more than 256 deep");
    QTest::newRow("nested 40000 deep")
        << nestedBvh(40000, 257) << QStringLiteral("more than 256 deep");
}

void TestImport::malformedBvh()
{
    QFETCH(QByteArray, bvh);
    QFETCH(QString, message);
    const qsizetype at = bvh.indexOf('@');
    QVERIFY(at >= 0);
    const int line = int(bvh.left(at).count('\n')) + 1;
    const qsizetype lineStart = at == 0 ? 0 : bvh.lastIndexOf('\n', at - 1) + 1;
    const int column = int(at - lineStart) + 1;
    bvh.remove(at, 1);
    QTemporaryDir dir;
    // By its suffix and, named otherwise, by its first word as assimp recognizes it.
    for (const QString &name : {QStringLiteral("clip.bvh"), QStringLiteral("clip.txt")}) {
        if (name == u"clip.txt" && !bvh.startsWith("HIERARCHY")) continue;
        const QString path = dir.filePath(name);
        QVERIFY(writeBytes(path, bvh));
        ImportResult r;
        FormatErrors errors;
        QVERIFY2(!importScene(path, r, errors), qPrintable(name));
        QCOMPARE(errors.size(), 1);
        const FormatError &e = errors.front();
        QCOMPARE(e.file, path);
        QVERIFY2(e.message.contains(message), qPrintable(e.toString()));
        QCOMPARE(e.line, line);
        QCOMPARE(e.column, column);
    }
}

void TestImport::wellFormedBvh_data()
{
    QTest::addColumn<QByteArray>("bvh");
    QTest::addColumn<int>("joints");
    QTest::newRow("the base clip") << kBvh << 2;
    QTest::newRow("signs and short forms")
        << bvhWith("1 2 3 4 5 6 7 8 9", "+1 -2 .5 -.5 1. 1e3 -1E-3 0.0 9999999") << 2;
    QTest::newRow("braces without spaces")
        << bvhWith("  {\n    OFFSET 0 10 0", "  {OFFSET 0 10 0") << 2;
    QTest::newRow("CRLF") << QByteArray(kBvh).replace("\n", "\r\n") << 2;
    QTest::newRow("trailing space") << kBvh + "  \n\n" << 2;
    QTest::newRow("nested 256 deep") << nestedBvh(256) << 256;
    // More frames than announced (Boxing_Toes.bvh has one): assimp reads the announced.
    QTest::newRow("values beyond the frames") << kBvh + "1 2 3 4 5 6 7 8 9\n" << 2;
}

void TestImport::wellFormedBvh()
{
    QFETCH(QByteArray, bvh);
    QFETCH(int, joints);
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("clip.bvh"));
    QVERIFY(writeBytes(path, bvh));
    ImportResult r;
    FormatErrors errors;
    QVERIFY2(importScene(path, r, errors), qPrintable(joined(errors)));
    QCOMPARE(r.model.skeleton.size(), joints);
    QCOMPARE(r.clips.size(), size_t(1));
    const bool extra = QTest::currentDataTag() == QByteArray("values beyond the frames");
    QCOMPARE(r.warnings.join(u'\n').contains(QStringLiteral("line 21")), extra);
}

void TestImport::cliImport()
{
    REQUIRE_MODELS();
    QTemporaryDir dir;
    QProcess p;
    p.start(QStringLiteral(MPML3D_CLI),
            {QStringLiteral("import"), kModels + QStringLiteral("/BVH/01_01.bvh"),
             QStringLiteral("--out"), dir.path()});
    QVERIFY(p.waitForFinished(mpml3d::test::kProcessTimeoutMs));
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
    QVERIFY(p.waitForFinished(mpml3d::test::kProcessTimeoutMs));
    QCOMPARE(p.exitCode(), 1);
    const QString err = QString::fromUtf8(p.readAllStandardError());
    // The end of the file, where the root joint's contents should follow.
    QVERIFY2(err.startsWith(bad + QStringLiteral(":4:1: error: ")), qPrintable(err));
}

QTEST_GUILESS_MAIN(TestImport)
#include "tst_import.moc"
