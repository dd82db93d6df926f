// The default character `mannequin` (resources/characters/mannequin), made by
// resources/generator: it loads and validates, it is what the generator makes, the body is
// plausible and the gestures have the phases the engine relies on.

#include "anim/catalog.h"
#include "anim/clip.h"
#include "anim/model.h"
#include "anim/skeleton.h"
#include "formats/nativeformats.h"
#include "waits.h"

#include <QDir>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

using namespace mpml3d;

namespace {

const QString kFolder = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");

QString joinErrors(const formats::FormatErrors &errors)
{
    QStringList lines;
    for (const formats::FormatError &e : errors)
        lines << e.toString();
    return lines.join('\n');
}

struct Character
{
    anim::Model model;
    anim::GestureCatalog catalog;
};

bool load(const QString &folder, Character &out, QString &problem)
{
    formats::FormatErrors errors;
    if (!formats::readModel(folder + "/mannequin.model.xml", out.model, errors) ||
        !formats::readCatalog(folder + "/gestures.xml", out.catalog, errors, &out.model.skeleton)) {
        problem = joinErrors(errors);
        return false;
    }
    return true;
}

float angleDeg(const glm::quat &a, const glm::quat &b)
{
    const float d = std::min(1.0f, std::abs(glm::dot(a, b)));
    return glm::degrees(2 * std::acos(d));
}

anim::Pose poseAt(const anim::Skeleton &skeleton, const anim::Clip &clip, float t)
{
    anim::Pose pose = anim::Pose::rest(skeleton);
    anim::sampleClip(clip, t, pose);
    return pose;
}

float maxAngle(const anim::Pose &a, const anim::Pose &b)
{
    float worst = 0;
    for (int i = 0; i < a.size(); ++i)
        worst = std::max(worst, angleDeg(a.rotations[size_t(i)], b.rotations[size_t(i)]));
    return worst;
}

bool near(float a, float b)
{
    return std::abs(a - b) <= 1e-5f;
}
bool near(glm::vec2 a, glm::vec2 b)
{
    return near(a.x, b.x) && near(a.y, b.y);
}
bool near(glm::vec3 a, glm::vec3 b)
{
    return near(a.x, b.x) && near(a.y, b.y) && near(a.z, b.z);
}
bool near(glm::vec4 a, glm::vec4 b)
{
    return near(glm::vec2(a), glm::vec2(b)) && near(a.z, b.z) && near(a.w, b.w);
}
bool near(glm::quat a, glm::quat b)
{
    return near(glm::vec4(a.x, a.y, a.z, a.w), glm::vec4(b.x, b.y, b.z, b.w));
}

template<class T> bool nearAll(const std::vector<T> &a, const std::vector<T> &b)
{
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
        if (!near(a[i], b[i])) return false;
    return true;
}

const char *const kJoints[] = {"hips", "spine", "chest", "neck", "head", "eye_L", "eye_R"};
const char *const kSidedJoints[] = {
    "shoulder", "upperArm", "forearm", "hand",    "thumb1",  "thumb2", "thumb3", "index1",
    "index2",   "index3",   "middle1", "middle2", "middle3", "ring1",  "ring2",  "ring3",
    "pinky1",   "pinky2",   "pinky3",  "thigh",   "shin",    "foot",   "toe"};
const char *const kMorphs[] = {"mouthOpen", "viseme_A",   "viseme_E",  "viseme_I", "viseme_O",
                               "viseme_U",  "viseme_MBP", "viseme_FV", "smile",    "frown",
                               "surprise",  "blink_L",    "blink_R"};

} // namespace

class TestCharacters : public QObject
{
    Q_OBJECT

private:
    Character m_checkedIn;

private slots:
    void initTestCase()
    {
        QString problem;
        QVERIFY2(load(kFolder, m_checkedIn, problem), qPrintable(problem));
    }

    void loadsAndValidates()
    {
        const anim::Model &m = m_checkedIn.model;
        QCOMPARE(QString::fromStdString(m.skeleton.validate()), QString());
        for (const anim::Mesh &mesh : m.meshes)
            QCOMPARE(QString::fromStdString(mesh.validate(m.skeleton.size())), QString());
        QCOMPARE(QString::fromStdString(m_checkedIn.catalog.validate()), QString());
        for (const anim::Clip &clip : m_checkedIn.catalog.clips)
            QCOMPARE(QString::fromStdString(clip.validate()), QString());
        QCOMPARE(m_checkedIn.catalog.model, std::string("mannequin.model.xml"));
        QVERIFY(m_checkedIn.catalog.secondaryClip >= 0);
    }

    void skeletonHasTheJoints()
    {
        const anim::Skeleton &s = m_checkedIn.model.skeleton;
        QCOMPARE(s.size(), 53);
        for (const char *j : kJoints)
            QVERIFY2(s.find(j) >= 0, j);
        for (const char *j : kSidedJoints)
            for (const char *side : {"_L", "_R"}) {
                const std::string name = std::string(j) + side;
                QVERIFY2(s.find(name) >= 0, name.c_str());
            }
        QCOMPARE(s[s.find("hips")].parent, -1);
        for (const anim::Joint &j : s.joints())
            if (j.name != "hips") QVERIFY2(j.length > 0, j.name.c_str());
    }

    void bodyIsPlausible()
    {
        const anim::Model &m = m_checkedIn.model;
        float low = 1e9f, high = -1e9f;
        std::set<std::string> materials;
        for (const anim::Mesh &mesh : m.meshes) {
            materials.insert(mesh.material);
            QVERIFY2(mesh.normals.size() == mesh.positions.size(), mesh.name.c_str());
            for (size_t v = 0; v < mesh.positions.size(); ++v) {
                low = std::min(low, mesh.positions[v].y);
                high = std::max(high, mesh.positions[v].y);
                float sum = 0, largest = 0;
                for (int k = 0; k < 4; ++k)
                    sum += mesh.weights[v][k], largest = std::max(largest, mesh.weights[v][k]);
                QVERIFY2(std::abs(sum - 1) < 1e-3f && largest > 0, mesh.name.c_str());
                QVERIFY(std::abs(glm::length(mesh.normals[v]) - 1) < 1e-3f);
            }
            // Watertight-ish: a manifold surface with few open edges (sleeve ends, the mouth,
            // the hairline are open on purpose).
            std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
            for (size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
                for (int k = 0; k < 3; ++k) {
                    std::uint32_t a = mesh.indices[i + size_t(k)],
                                  b = mesh.indices[i + size_t((k + 1) % 3)];
                    ++edges[{std::min(a, b), std::max(a, b)}];
                }
            size_t open = 0;
            for (const auto &[edge, count] : edges) {
                QVERIFY2(count <= 2, mesh.name.c_str());
                if (count == 1) ++open;
            }
            // The irises and pupils are caps on the eyeballs, the hair a shell on the scalp.
            const bool shell =
                mesh.material == "iris" || mesh.material == "pupil" || mesh.material == "hair";
            QVERIFY2(shell || open * 20 <= edges.size(),
                     qPrintable(QStringLiteral("%1: %2 of %3 edges are open")
                                    .arg(QString::fromStdString(mesh.name))
                                    .arg(open)
                                    .arg(edges.size())));
        }
        QVERIFY2(low > -0.01f && low < 0.02f, "the soles stand on the ground");
        QVERIFY2(high - low > 1.6f && high - low < 1.8f, "about 1.70 m tall");
        for (const char *mat : {"skin", "shirt", "trousers", "shoes", "hair", "eyes"})
            QVERIFY2(materials.count(mat), mat);
        // Eyes skinned to the eye joints.
        const int eyeL = m.skeleton.find("eye_L"), eyeR = m.skeleton.find("eye_R");
        bool eyes = false;
        for (const anim::Mesh &mesh : m.meshes)
            if (mesh.material == "eyes") {
                eyes = true;
                for (size_t v = 0; v < mesh.positions.size(); ++v)
                    QVERIFY(int(mesh.joints[v][0]) == eyeL || int(mesh.joints[v][0]) == eyeR);
            }
        QVERIFY(eyes);
        // The face morph targets on the head mesh.
        auto head = std::find_if(m.meshes.begin(), m.meshes.end(),
                                 [](const anim::Mesh &x) { return x.name == "head"; });
        QVERIFY(head != m.meshes.end());
        for (const char *name : kMorphs) {
            auto it = std::find_if(head->morphs.begin(), head->morphs.end(),
                                   [&](const anim::MorphTarget &t) { return t.name == name; });
            QVERIFY2(it != head->morphs.end(), name);
            QVERIFY2(!it->vertices.empty(), name);
        }
    }

    void regeneratesTheSameData()
    {
        QTemporaryDir dir;
        QVERIFY(dir.isValid());
        QProcess generator;
        generator.start(QStringLiteral(MPML3D_CHARACTER_GENERATOR),
                        {QStringLiteral("--out"), dir.path()});
        QVERIFY(generator.waitForFinished(mpml3d::test::kProcessTimeoutMs));
        QVERIFY2(generator.exitCode() == 0, generator.readAllStandardError().constData());
        Character fresh;
        QString problem;
        QVERIFY2(load(dir.path() + "/mannequin", fresh, problem), qPrintable(problem));

        const anim::Model &a = m_checkedIn.model, &b = fresh.model;
        QCOMPARE(a.skeleton.size(), b.skeleton.size());
        for (int i = 0; i < a.skeleton.size(); ++i) {
            QCOMPARE(a.skeleton[i].name, b.skeleton[i].name);
            QCOMPARE(a.skeleton[i].parent, b.skeleton[i].parent);
            QVERIFY2(near(a.skeleton[i].offset, b.skeleton[i].offset) &&
                         near(a.skeleton[i].rotation, b.skeleton[i].rotation) &&
                         near(a.skeleton[i].length, b.skeleton[i].length),
                     a.skeleton[i].name.c_str());
        }
        QCOMPARE(a.meshes.size(), b.meshes.size());
        for (size_t m = 0; m < a.meshes.size(); ++m) {
            const anim::Mesh &x = a.meshes[m], &y = b.meshes[m];
            const char *what = x.name.c_str();
            QCOMPARE(x.name, y.name);
            QCOMPARE(x.material, y.material);
            QVERIFY2(near(x.color, y.color), what);
            QVERIFY2(nearAll(x.positions, y.positions) && nearAll(x.normals, y.normals) &&
                         nearAll(x.uvs, y.uvs),
                     what);
            QVERIFY2(x.joints == y.joints && nearAll(x.weights, y.weights) &&
                         x.indices == y.indices,
                     what);
            QCOMPARE(x.morphs.size(), y.morphs.size());
            for (size_t t = 0; t < x.morphs.size(); ++t) {
                QCOMPARE(x.morphs[t].name, y.morphs[t].name);
                QVERIFY2(x.morphs[t].vertices == y.morphs[t].vertices &&
                             nearAll(x.morphs[t].positionDeltas, y.morphs[t].positionDeltas) &&
                             nearAll(x.morphs[t].normalDeltas, y.morphs[t].normalDeltas),
                         x.morphs[t].name.c_str());
            }
        }

        const anim::GestureCatalog &c = m_checkedIn.catalog, &d = fresh.catalog;
        QCOMPARE(c.model, d.model);
        QCOMPARE(c.secondary, d.secondary);
        QCOMPARE(c.gestures.size(), d.gestures.size());
        for (size_t g = 0; g < c.gestures.size(); ++g) {
            const anim::GestureDefinition &x = c.gestures[g], &y = d.gestures[g];
            QCOMPARE(x.name, y.name);
            QCOMPARE(int(x.type), int(y.type));
            QCOMPARE(x.doc, y.doc);
            QCOMPARE(x.adverbs.size(), y.adverbs.size());
            for (size_t k = 0; k < x.adverbs.size(); ++k) {
                QCOMPARE(x.adverbs[k].name, y.adverbs[k].name);
                QVERIFY(near(x.adverbs[k].min, y.adverbs[k].min) &&
                        near(x.adverbs[k].max, y.adverbs[k].max) &&
                        near(x.adverbs[k].defaultValue, y.adverbs[k].defaultValue));
            }
            QCOMPARE(x.samples.size(), y.samples.size());
            for (size_t s = 0; s < x.samples.size(); ++s) {
                QCOMPARE(x.samples[s].animation, y.samples[s].animation);
                QVERIFY(nearAll(x.samples[s].position, y.samples[s].position));
            }
        }
        QCOMPARE(c.clips.size(), d.clips.size());
        for (const anim::Clip &x : c.clips) {
            const int j = d.findClip(x.name);
            QVERIFY2(j >= 0, x.name.c_str());
            const anim::Clip &y = d.clips[size_t(j)];
            QVERIFY2(near(x.duration, y.duration), x.name.c_str());
            QCOMPARE(x.phases.size(), y.phases.size());
            for (size_t p = 0; p < x.phases.size(); ++p) {
                QCOMPARE(x.phases[p].name, y.phases[p].name);
                QVERIFY(near(x.phases[p].begin, y.phases[p].begin) &&
                        near(x.phases[p].end, y.phases[p].end));
                QCOMPARE(x.phases[p].performing, y.phases[p].performing);
                QCOMPARE(x.phases[p].vital, y.phases[p].vital);
                QCOMPARE(x.phases[p].vitalHold, y.phases[p].vitalHold);
            }
            // The keys themselves may differ: which keys the generator's reduction keeps
            // depends on the last bits of floating point (another compiler decides some
            // differently). What must not differ is the motion: sampled at 120 Hz, every
            // joint within 0.7 degrees (twice the reduction's tolerance) and 1 mm.
            int joints = 0;
            for (const anim::RotationTrack &r : x.rotations)
                joints = std::max(joints, r.jointIndex + 1);
            for (const anim::RotationTrack &r : y.rotations)
                joints = std::max(joints, r.jointIndex + 1);
            for (const anim::TranslationTrack &r : x.translations)
                joints = std::max(joints, r.jointIndex + 1);
            for (const anim::TranslationTrack &r : y.translations)
                joints = std::max(joints, r.jointIndex + 1);
            QVERIFY2(joints > 0, "the clips must be bound to the skeleton");
            anim::Pose px, py;
            px.rotations.assign(size_t(joints), glm::quat(1, 0, 0, 0));
            px.translations.assign(size_t(joints), glm::vec3(0));
            for (int k = 0; k <= int(x.duration * 120); ++k) {
                py = px;
                anim::Pose qx = px;
                anim::sampleClip(x, float(k) / 120, qx);
                anim::sampleClip(y, float(k) / 120, py);
                for (int jj = 0; jj < joints; ++jj) {
                    const float cosHalf = std::min(
                        1.0f,
                        std::abs(glm::dot(qx.rotations[size_t(jj)], py.rotations[size_t(jj)])));
                    QVERIFY2(glm::degrees(2 * std::acos(cosHalf)) < 0.7f,
                             (x.name + " joint " + std::to_string(jj)).c_str());
                    QVERIFY2(glm::length(qx.translations[size_t(jj)] -
                                         py.translations[size_t(jj)]) < 1e-3f,
                             x.name.c_str());
                }
            }
        }
    }

    void gesturesHaveTheirPhases_data()
    {
        QTest::addColumn<QString>("gesture");
        QTest::addColumn<int>("minSamples");
        QTest::addColumn<QStringList>("phases"); // name, '*' performing, '!' vital, '~' vital hold
        const QStringList culmination{"preparation", "stroke*", "retraction"};
        const QStringList posture{"preparation", "hold*", "retraction"};
        QTest::newRow("beat") << "beat" << 4 << culmination;
        QTest::newRow("wave") << "wave" << 4 << culmination;
        QTest::newRow("point") << "point" << 4 << culmination;
        QTest::newRow("invite") << "invite" << 1 << culmination;
        QTest::newRow("shrug") << "shrug" << 1 << culmination;
        QTest::newRow("nod") << "nod" << 1 << culmination;
        QTest::newRow("think") << "think" << 1 << posture;
        QTest::newRow("restPose") << "restPose" << 1 << posture;
        QTest::newRow("armsFolded")
            << "armsFolded" << 1
            << QStringList{"preparation", "fold!", "hold*!", "unfold!", "retraction"};
        QTest::newRow("handsBehindBack")
            << "handsBehindBack" << 1
            << QStringList{"preparation", "reach!", "hold*~", "return!", "retraction"};
    }

    void gesturesHaveTheirPhases()
    {
        QFETCH(QString, gesture);
        QFETCH(int, minSamples);
        QFETCH(QStringList, phases);
        const anim::GestureCatalog &c = m_checkedIn.catalog;
        const int g = c.find(gesture.toStdString());
        QVERIFY(g >= 0);
        const anim::GestureDefinition &def = c.gestures[size_t(g)];
        QVERIFY(int(def.samples.size()) >= minSamples);
        for (const anim::GestureSample &s : def.samples) {
            const anim::Clip &clip = c.clips[size_t(s.clip)];
            QCOMPARE(int(clip.phases.size()), int(phases.size()));
            for (int p = 0; p < phases.size(); ++p) {
                QString want = phases[p];
                const bool performing = want.contains('*'), vital = want.contains('!'),
                           hold = want.contains('~');
                want.remove('*').remove('!').remove('~');
                const anim::Phase &phase = clip.phases[size_t(p)];
                QCOMPARE(QString::fromStdString(phase.name), want);
                QCOMPARE(phase.performing, performing);
                QCOMPARE(phase.vital, vital);
                QCOMPARE(phase.vitalHold, hold);
                QVERIFY(phase.end > phase.begin);
            }
            QVERIFY(clip.performEnd() > clip.performBegin());
            // Gestures start and end in the rest pose.
            const anim::Skeleton &sk = m_checkedIn.model.skeleton;
            const anim::Pose rest = anim::Pose::rest(sk);
            QVERIFY2(maxAngle(poseAt(sk, clip, 0), rest) < 0.5f, s.animation.c_str());
            QVERIFY2(maxAngle(poseAt(sk, clip, clip.duration), rest) < 0.5f, s.animation.c_str());
        }
    }

    void waveCycleCloses()
    {
        const anim::GestureCatalog &c = m_checkedIn.catalog;
        const anim::Skeleton &sk = m_checkedIn.model.skeleton;
        const anim::GestureDefinition &wave = c.gestures[size_t(c.find("wave"))];
        for (const anim::GestureSample &s : wave.samples) {
            const anim::Clip &clip = c.clips[size_t(s.clip)];
            const float d = maxAngle(poseAt(sk, clip, clip.performBegin()),
                                     poseAt(sk, clip, clip.performEnd()));
            QVERIFY2(d < 0.5f, qPrintable(QStringLiteral("%1: %2 degrees")
                                              .arg(QString::fromStdString(s.animation))
                                              .arg(d)));
            // and it is a motion: the hand moves during the cycle
            const float mid =
                maxAngle(poseAt(sk, clip, clip.performBegin()),
                         poseAt(sk, clip, 0.5f * (clip.performBegin() + clip.performEnd())));
            QVERIFY(mid > 5);
        }
    }

    void swayIsSubtleAndLoops()
    {
        const anim::GestureCatalog &c = m_checkedIn.catalog;
        const anim::Skeleton &sk = m_checkedIn.model.skeleton;
        const anim::Clip &sway = c.clips[size_t(c.secondaryClip)];
        const anim::Pose rest = anim::Pose::rest(sk);
        const int hips = sk.find("hips");
        float worst = 0, shift = 0;
        std::string worstJoint;
        for (float t = 0; t <= sway.duration; t += 0.05f) {
            const anim::Pose p = poseAt(sk, sway, t);
            for (int j = 0; j < sk.size(); ++j) {
                const float d = angleDeg(p.rotations[size_t(j)], rest.rotations[size_t(j)]);
                if (d > worst) worst = d, worstJoint = sk[j].name;
            }
            shift = std::max(
                shift, glm::length(p.translations[size_t(hips)] - rest.translations[size_t(hips)]));
        }
        QVERIFY2(worst < 3.0f, qPrintable(QStringLiteral("%1 turns by %2 degrees")
                                              .arg(QString::fromStdString(worstJoint))
                                              .arg(worst)));
        QVERIFY(worst > 0.2f);
        QVERIFY(shift < 0.02f);
        QVERIFY(maxAngle(poseAt(sk, sway, 0), poseAt(sk, sway, sway.duration)) < 0.05f);
    }
};

QTEST_GUILESS_MAIN(TestCharacters)
#include "tst_characters.moc"
