// Motion that stays human (issue 21), measured on the default character's catalog:
// continuity at the junctions by finite differences of the sampled motion.

#include "motionmeasures.h"

#include "synthetic.h"

#include "anim/gaze.h"
#include "anim/limits.h"
#include "formats/characterloader.h"

#include <QTest>

#include <functional>
#include <random>

using namespace mpml3d::anim;
using namespace motionmeasures;
Q_DECLARE_METATYPE(mpml3d::anim::TransitionVariant)

namespace {

std::shared_ptr<const Character> mannequin()
{
    static std::shared_ptr<const Character> ch = [] {
        mpml3d::formats::LoadedCharacter loaded;
        mpml3d::formats::FormatErrors errors;
        mpml3d::formats::loadCharacter(
            QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"), loaded, errors);
        return loaded.character;
    }();
    return ch;
}

/// One cut of the catalog: gesture `from` at blended time `at` (adverbs a1) into gesture
/// `to` (adverbs a2), or into rest when `to` is -1.
struct Cut
{
    int from = 0, to = -1;
    float at = 0;
    std::vector<float> a1, a2;
};

/// Every ordered pair of the catalog's gestures, and each gesture into rest, cut at
/// `perPair` random times with random adverbs.
std::vector<Cut> catalogCuts(const Character &ch, int perPair, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> unit(0, 1);
    std::vector<Cut> cuts;
    for (int a = 0; a < ch.gestureCount(); ++a)
        for (int b = -1; b < ch.gestureCount(); ++b)
            for (int k = 0; k < perPair; ++k) {
                Cut c;
                c.from = a;
                c.to = b;
                for (int d = 0; d < ch.verb(a)->dimensions(); ++d)
                    c.a1.push_back(unit(rng));
                if (b >= 0)
                    for (int d = 0; d < ch.verb(b)->dimensions(); ++d)
                        c.a2.push_back(unit(rng));
                c.at = unit(rng);
                cuts.push_back(std::move(c));
            }
    return cuts;
}

Junctions junctionsOf(const Character &ch, const Cut &c)
{
    GestureState from(ch.verb(c.from), ch.restPose());
    from.setAdverbs(c.a1);
    std::optional<GestureState> to;
    if (c.to >= 0) {
        to.emplace(ch.verb(c.to), ch.restPose());
        to->setAdverbs(c.a2);
    }
    return junctions(ch, from, to ? &*to : nullptr, c.at * from.duration());
}

QString describe(const Character &ch, const Cut &c)
{
    return QString("%1@%2 -> %3")
        .arg(QString::fromStdString(ch.verb(c.from)->name()))
        .arg(c.at)
        .arg(c.to >= 0 ? QString::fromStdString(ch.verb(c.to)->name()) : QString("rest"));
}

} // namespace

class TestMotion : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase() { QVERIFY(mannequin()); }

    void velocityIsContinuousAtEveryJunction_data()
    {
        QTest::addColumn<TransitionVariant>("variant");
        QTest::addColumn<float>("scale");
        for (TransitionVariant v : {TransitionVariant::C1, TransitionVariant::C1A,
                                    TransitionVariant::C1AL, TransitionVariant::C1ALS})
            for (float scale : {0.25f, 0.5f, 1.0f, 2.0f, 3.0f, 4.0f})
                QTest::addRow("%s x%g", std::string(variantName(v)).c_str(), double(scale))
                    << v << scale;
    }

    void velocityIsContinuousAtEveryJunction()
    {
        // Every catalog pair (and every gesture into rest), cut at random times with
        // random adverbs: at both junctions the transition's velocity (second-order
        // differences of the sampled curve) matches the motion's on the other side
        // (differences of the source and target motions themselves) within 2 % of the
        // junction speed + 0.05 rad/s, whatever the duration scale. (Also reported: the
        // cuts that leave the natural limits or overshoot, for the figures of issue 21.)
        QFETCH(TransitionVariant, variant);
        QFETCH(float, scale);
        const Character &ch = *mannequin();
        TransitionSettings st;
        st.variant = variant;
        st.durationScale = scale;
        int broken = 0, outside = 0, overshootOk = 0;
        float worstOvershoot = 0;
        CutMeasure worst;
        QString worstCut, firstBroken;
        const std::vector<Cut> cuts = catalogCuts(ch, 3, 21);
        for (const Cut &c : cuts) {
            const Junctions j = junctionsOf(ch, c);
            const Transition tr = Transition::generate(ch.skeleton(), j.start, j.end, st);
            const CutMeasure m = measure(ch.skeleton(), tr, j, &ch.limits());
            if (m.broken && broken++ == 0) firstBroken = describe(ch, c);
            outside += m.outside;
            overshootOk += m.overshootWithin;
            worstOvershoot = std::max(worstOvershoot, m.overshoot);
            if (m.worstJump > worst.worstJump) {
                worst = m;
                worstCut = describe(ch, c);
            }
        }
        qInfo("%s x%g: %d of %zu cuts break C1; worst jump %.3f rad/s at %.3f rad/s (%s, %s)",
              std::string(variantName(variant)).c_str(), double(scale), broken, cuts.size(),
              double(worst.worstJump), double(worst.worstJumpSpeed),
              worst.worstJumpJoint >= 0 ? ch.skeleton()[worst.worstJumpJoint].name.c_str() : "-",
              qPrintable(worstCut));
        qInfo("  %d cuts leave the natural limits; %d within the overshoot bound, worst %.1f deg",
              outside, overshootOk, double(glm::degrees(worstOvershoot)));
        QVERIFY2(
            broken == 0,
            qPrintable(QString("%1 cuts break C1, the first %2").arg(broken).arg(firstBroken)));
    }

    void anyTurnOfAControlPointKeepsC1_data()
    {
        QTest::addColumn<TransitionVariant>("variant");
        for (TransitionVariant v : {TransitionVariant::C1, TransitionVariant::C1A,
                                    TransitionVariant::C1AL, TransitionVariant::C1ALS})
            QTest::newRow(std::string(variantName(v)).c_str()) << v;
    }

    void anyTurnOfAControlPointKeepsC1()
    {
        // The class behind the catalog's failures: junction speeds up to 25 rad/s about any
        // axis, durations scaled 0.25 to 4, so that control points turn from a fraction of
        // a radian to many turns. The curve leaves and arrives with the junction
        // velocities within 2 % + 0.05 rad/s, and every pose is a unit quaternion.
        QFETCH(TransitionVariant, variant);
        const Skeleton s = synthetic::skeleton();
        std::mt19937 rng(77);
        std::uniform_real_distribution<float> u(-1, 1), speed(0, 25), scale(0.25f, 4);
        auto randomVelocity = [&] {
            glm::vec3 axis(u(rng), u(rng), u(rng));
            if (glm::length(axis) < 1e-3f) axis = {0, 1, 0};
            return glm::normalize(axis) * speed(rng);
        };
        int turned = 0;
        for (int trial = 0; trial < 300; ++trial) {
            Junctions j;
            j.start = {Pose::rest(s), PoseVelocity::zero(s.size())};
            j.end = j.start;
            for (int k = 0; k < s.size(); ++k) {
                const size_t i = size_t(k);
                j.start.pose.rotations[i] =
                    glm::angleAxis(2 * u(rng), glm::normalize(glm::vec3(u(rng), 1, u(rng))));
                j.end.pose.rotations[i] =
                    glm::angleAxis(2 * u(rng), glm::normalize(glm::vec3(1, u(rng), u(rng))));
                j.start.velocity.angular[i] = randomVelocity();
                j.end.velocity.angular[i] = randomVelocity();
            }
            j.sourceVelocity = j.start.velocity.angular;
            j.targetVelocity = j.end.velocity.angular;
            TransitionSettings st;
            st.variant = variant;
            st.durationScale = scale(rng);
            const Transition tr = Transition::generate(s, j.start, j.end, st);
            for (int k = 0; k < s.size(); ++k)
                turned += glm::length(j.start.velocity.angular[size_t(k)]) * tr.duration() / 3 >
                          float(M_PI);
            const CutMeasure m = measure(s, tr, j);
            QVERIFY2(!m.broken, qPrintable(QString("trial %1, joint %2: %3 rad/s off at %4 rad/s")
                                               .arg(trial)
                                               .arg(m.worstJumpJoint)
                                               .arg(m.worstJump)
                                               .arg(m.worstJumpSpeed)));
            Pose p = j.start.pose;
            for (int f = 0; f <= 20; ++f) {
                tr.evaluate(tr.duration() * float(f) / 20, p);
                for (const glm::quat &q : p.rotations)
                    QVERIFY(std::abs(dot4(q, q) - 1) < 1e-4f);
            }
        }
        QVERIFY(turned > 100); // the class is covered: many control points turn past pi
    }

    void gazeTurnsTheBodyBeyondAComfortableHeadTurn()
    {
        // Gaze as a look-at with body weights: a small look is the head's alone; a look far
        // to the side or down is shared by spine, chest, neck and head, and the eyes reach
        // the target; the eyes lead, the body follows last, and clearing the target relaxes
        // the same way. Every turn stays within the documented limits, and no joint jumps.
        const Character &ch = *mannequin();
        const Skeleton &s = ch.skeleton();
        const int spine = s.find("spine"), chest = s.find("chest"), head = s.find("head"),
                  eye = s.find("eye_L");
        GazeController gaze(s);
        Pose p = ch.restPose(), last = p;
        std::vector<glm::mat4> m;
        auto forward = [&](int joint) {
            return glm::normalize(glm::vec3(m[size_t(joint)] * glm::vec4(0, 0, 1, 0)));
        };
        auto yaw = [&](int joint) {
            const glm::vec3 f = forward(joint);
            return glm::degrees(std::atan2(f.x, f.z));
        };
        auto eyeError = [&](const glm::vec3 &target) {
            const glm::vec3 at = glm::vec3(m[size_t(eye)][3]);
            return glm::degrees(std::acos(
                std::clamp(glm::dot(forward(eye), glm::normalize(target - at)), -1.0f, 1.0f)));
        };
        float jump = 0, saccade = 0;
        auto step = [&](int frames, const std::function<void(int)> &each = {}) {
            for (int f = 0; f < frames; ++f) {
                p = ch.restPose();
                gaze.update(1.0f / 60, s, glm::mat4(1.0f), p);
                localToModel(s, p, m);
                for (int j = 0; j < p.size(); ++j) {
                    const float a = angleBetween(last.rotations[size_t(j)], p.rotations[size_t(j)]);
                    // The eyes move in saccades, up to 400 degrees a second.
                    if (s[j].name.starts_with("eye_"))
                        saccade = std::max(saccade, a);
                    else
                        jump = std::max(jump, a);
                }
                last = p;
                const glm::vec2 b = glm::abs(gaze.bodyTurn()), h = glm::abs(gaze.headTurn());
                QVERIFY(b.x <= GazeController::kBodyLimit.x && b.y <= GazeController::kBodyLimit.y);
                QVERIFY(h.x <= GazeController::kHeadLimit.x + 1e-5f &&
                        h.y <= GazeController::kHeadLimit.y + 1e-5f);
                QVERIFY(glm::all(glm::lessThanEqual(glm::abs(gaze.eyeTurn()),
                                                    glm::vec2(GazeController::kEyeLimit + 1e-5f))));
                if (each) each(f);
            }
        };
        const glm::vec3 eyes(0, 1.6f, 0);
        // 15 degrees to the left: the head alone.
        const glm::vec3 near = eyes + 2.0f * glm::vec3(std::sin(0.26f), 0, std::cos(0.26f));
        gaze.setTarget(near);
        step(120);
        QVERIFY2(eyeError(near) < 3, qPrintable(QString::number(eyeError(near))));
        QVERIFY(glm::degrees(std::abs(gaze.bodyTurn().x)) < 0.5f);
        QVERIFY(angleBetween(p.rotations[size_t(spine)], ch.restPose().rotations[size_t(spine)]) <
                0.01f);
        // 100 degrees to the left: body, head and eyes together; the eyes lead, then the
        // head, then the body.
        const glm::vec3 far = eyes + 2.0f * glm::vec3(std::sin(1.745f), 0, std::cos(1.745f));
        gaze.setTarget(far);
        bool leads = true;
        step(12, [&](int) {
            leads = leads && yaw(eye) >= yaw(head) - 0.5f && yaw(head) >= yaw(chest) - 0.5f;
        });
        QVERIFY(leads);
        step(180);
        QVERIFY2(eyeError(far) < 4, qPrintable(QString::number(eyeError(far))));
        QVERIFY2(glm::degrees(gaze.bodyTurn().x) > 25,
                 qPrintable(QString::number(glm::degrees(gaze.bodyTurn().x))));
        for (int j : {spine, chest})
            QVERIFY(angleBetween(p.rotations[size_t(j)], ch.restPose().rotations[size_t(j)]) >
                    glm::radians(8.0f));
        QVERIFY(yaw(chest) > 25 && yaw(head) > yaw(chest) + 30);
        // Cleared: the head looks ahead again before the body has come round.
        const float bodyBefore = yaw(chest);
        gaze.setTarget(std::nullopt);
        bool headFirst = false;
        step(90, [&](int) {
            headFirst = headFirst || (std::abs(yaw(head)) < 0.5f * std::abs(yaw(chest)) &&
                                      std::abs(yaw(chest)) > 0.3f * bodyBefore);
        });
        QVERIFY(headFirst);
        step(240);
        for (int j : {spine, chest, head, eye})
            QVERIFY(angleBetween(p.rotations[size_t(j)], ch.restPose().rotations[size_t(j)]) <
                    glm::radians(1.0f));
        // Far down (the floor half a metre ahead): the chest bends forward too, the head
        // stays within 35 degrees.
        gaze.setTarget(glm::vec3(0, 0, 0.5f));
        step(240);
        QVERIFY2(glm::degrees(gaze.bodyTurn().y) < -5,
                 qPrintable(QString::number(glm::degrees(gaze.bodyTurn().y))));
        QVERIFY(gaze.headTurn().y < -0.4f);
        QVERIFY2(jump < 0.05f, qPrintable(QString::number(jump)));
        QVERIFY2(saccade < 0.12f, qPrintable(QString::number(saccade)));
    }

    void limitsLeaveTheFootageAlone()
    {
        // The mannequin's ranges hold every sample animation of its catalog out of their
        // soft zones: the limits change no gesture as authored.
        const Character &ch = *mannequin();
        const Skeleton &s = ch.skeleton();
        int limited = 0;
        for (const JointLimit &l : ch.limits().joints())
            limited += l.limited;
        QVERIFY(limited == s.size() - 1); // every joint but the root
        for (const Clip &clip : ch.catalog().clips) {
            Pose p = ch.restPose();
            for (int f = 0; f <= int(clip.duration * 120); ++f) {
                sampleClip(clip, float(f) / 120, p);
                for (int j = 0; j < s.size(); ++j) {
                    const glm::quat &q = p.rotations[size_t(j)];
                    QVERIFY2(angleBetween(q, ch.limits().limit(s, j, q)) < 1e-5f,
                             qPrintable(QString("%1 at %2 s: %3 (usage %4)")
                                            .arg(QString::fromStdString(clip.name))
                                            .arg(f / 120.0)
                                            .arg(QString::fromStdString(s[j].name))
                                            .arg(ch.limits().usage(s, j, q))));
                }
            }
        }
    }

    void softLimitsAreInsideAndSmooth()
    {
        // Paths through and beyond every joint's range: the limited path stays inside
        // (usage below 1), is the path itself where the path is inside the soft zone's
        // knee, and has no velocity jump (the map is continuously differentiable): the
        // change of velocity between neighbouring steps shrinks with the step.
        const Character &ch = *mannequin();
        const Skeleton &s = ch.skeleton();
        const JointLimits &limits = ch.limits();
        std::mt19937 rng(3);
        std::uniform_real_distribution<float> u(-1, 1);
        for (int j = 1; j < s.size(); ++j)
            for (int trial = 0; trial < 12; ++trial) {
                // Up to 92 degrees from rest, farther than transitions stray beyond the
                // ranges (a twist or swing of half a turn has two sides, and no map into a
                // range can be continuous across it).
                auto within = [](glm::vec3 v) {
                    v *= 1.6f;
                    return glm::length(v) > 1.6f ? v * (1.6f / glm::length(v)) : v;
                };
                const glm::vec3 a = within({u(rng), u(rng), u(rng)}),
                                b = within({u(rng), u(rng), u(rng)});
                // The change of direction between neighbouring steps, per unit of raw
                // step: for a continuously differentiable map it falls with the step
                // (the curvature times the step), at a kink it stays.
                bool inside = true;
                auto kinkAt = [&](int steps) {
                    const float raw = glm::length(b - a) / float(steps);
                    glm::quat before = limits.limit(s, j, rotationVector(a)), prev = before;
                    float worst = 0;
                    for (int k = 1; k <= steps; ++k) {
                        const glm::vec3 v = a + (b - a) * (float(k) / float(steps));
                        const glm::quat q = limits.limit(s, j, rotationVector(v));
                        inside = inside && limits.usage(s, j, q) <= 1.0f + 1e-5f &&
                                 std::abs(dot4(q, q) - 1) < 1e-4f;
                        if (k >= 2) {
                            const glm::vec3 w1 = rotationVectorOf(glm::conjugate(before) * prev),
                                            w2 = rotationVectorOf(glm::conjugate(prev) * q);
                            worst = std::max(worst, glm::length(w2 - w1) / raw);
                        }
                        before = prev;
                        prev = q;
                    }
                    return worst;
                };
                const float coarse = kinkAt(1000), fine = kinkAt(4000);
                QVERIFY(inside);
                QVERIFY2(fine < 0.5f * coarse || fine < 0.02f,
                         qPrintable(QString("%1: %2 at 1000 steps, %3 at 4000")
                                        .arg(QString::fromStdString(s[j].name))
                                        .arg(coarse)
                                        .arg(fine)));
            }
        // Inside the knee nothing changes.
        for (int j = 1; j < s.size(); ++j) {
            const glm::quat q = s[j].rotation * rotationVector(glm::vec3(0.02f, -0.01f, 0.015f));
            QCOMPARE(limits.limit(s, j, q), q);
        }
    }
};

QTEST_GUILESS_MAIN(TestMotion)
#include "tst_motion.moc"
