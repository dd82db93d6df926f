// The gesture animation engine: blending weights, keytime alignment, the five transition
// variants and the baselines, the gesture channel with vital phases, secondary motion.

#include "synthetic.h"

#include "anim/channel.h"
#include "anim/face.h"
#include "anim/gaze.h"
#include "anim/quat.h"
#include "anim/shepard.h"
#include "anim/transition.h"
#include "formats/characterloader.h"

#include <QTest>

#include <cstring>
#include <random>

using namespace mpml3d::anim;
Q_DECLARE_METATYPE(mpml3d::anim::TransitionVariant)

namespace {

glm::quat randomRotation(std::mt19937 &rng, float maxAngle)
{
    std::uniform_real_distribution<float> u(-1, 1);
    glm::vec3 axis(u(rng), u(rng), u(rng));
    if (glm::length(axis) < 1e-3f) axis = {1, 0, 0};
    return glm::angleAxis(maxAngle * (0.5f + 0.5f * u(rng)), glm::normalize(axis));
}

glm::vec3 randomVector(std::mt19937 &rng, float scale)
{
    std::uniform_real_distribution<float> u(-scale, scale);
    return {u(rng), u(rng), u(rng)};
}

Configuration randomConfiguration(const Skeleton &s, std::mt19937 &rng, float speed)
{
    Configuration c{Pose::rest(s), PoseVelocity::zero(s.size())};
    for (int j = 0; j < s.size(); ++j) {
        c.pose.rotations[size_t(j)] = randomRotation(rng, 1.2f);
        c.velocity.angular[size_t(j)] = randomVector(rng, speed);
    }
    c.pose.translations[0] += randomVector(rng, 0.05f);
    c.velocity.linear[0] = randomVector(rng, 0.2f);
    return c;
}

bool unit(const glm::quat &q)
{
    return std::abs(std::sqrt(dot4(q, q)) - 1) < 1e-4f;
}

bool finite(const Pose &p)
{
    for (const glm::quat &q : p.rotations)
        if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) ||
            !std::isfinite(q.z))
            return false;
    for (const glm::vec3 &v : p.translations)
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z)) return false;
    return true;
}

GestureRequest request(int gesture, std::vector<float> adverbs = {}, bool interrupt = false,
                       bool repeat = false, bool hold = false)
{
    GestureRequest r;
    r.gesture = gesture;
    r.adverbs = std::move(adverbs);
    r.interrupt = interrupt;
    r.repeat = repeat;
    r.hold = hold;
    return r;
}

bool promisesC1(TransitionVariant v)
{
    return v == TransitionVariant::C1 || v == TransitionVariant::C1A ||
           v == TransitionVariant::C1AL || v == TransitionVariant::C1ALS;
}

} // namespace

class TestAnim : public QObject
{
    Q_OBJECT

private slots:
    // --- Quaternion helpers.
    void fastSlerpMatchesSlerp()
    {
        std::mt19937 rng(7);
        float worst = 0, worstSmall = 0;
        for (int i = 0; i < 20000; ++i) {
            const glm::quat a = randomRotation(rng, 3.1f), b = randomRotation(rng, 3.1f);
            const float t = float(i % 101) / 100;
            const float e = angleBetween(slerpExact(a, b, t), slerpFast(a, b, t));
            worst = std::max(worst, e);
            if (angleBetween(a, b) < float(M_PI) / 3) worstSmall = std::max(worstSmall, e);
        }
        // As quat.h states: 8e-4 rad at the worst, 4e-5 rad for rotations up to 60 degrees.
        QVERIFY2(worst < 8e-4f, qPrintable(QString::number(worst)));
        QVERIFY2(worstSmall < 4e-5f, qPrintable(QString::number(worstSmall)));
    }

    void rotationVectorRoundTrips()
    {
        std::mt19937 rng(3);
        for (int i = 0; i < 1000; ++i) {
            const glm::quat q = randomRotation(rng, 3.0f);
            QVERIFY(angleBetween(q, rotationVector(rotationVectorOf(q))) < 1e-5f);
        }
    }

    // --- Clips.
    void cursorSamplingEqualsSearch()
    {
        const Skeleton s = synthetic::skeleton();
        Clip c = synthetic::lift("x", 1, 0.3f);
        QVERIFY(c.bind(s).empty());
        QCOMPARE(QString::fromStdString(c.validate()), QString());
        ClipCursor cursor;
        Pose a = Pose::rest(s), b = Pose::rest(s);
        for (int f = 0; f <= 120; ++f) {
            const float t = float(f) / 100;
            sampleClip(c, t, cursor, a);
            sampleClip(c, t, b);
            for (int j = 0; j < s.size(); ++j)
                QCOMPARE(angleBetween(a.rotations[size_t(j)], b.rotations[size_t(j)]), 0.0f);
        }
        // Backwards still works.
        sampleClip(c, 0.1f, cursor, a);
        sampleClip(c, 0.1f, b);
        QCOMPARE(angleBetween(a.rotations[3], b.rotations[3]), 0.0f);
    }

    void clipValidation()
    {
        Clip c = synthetic::lift("x", 1, 0);
        c.rotations[0].times[3] = c.rotations[0].times[2];
        QVERIFY(QString::fromStdString(c.validate()).contains("ascend"));
        c = synthetic::lift("x", 1, 0);
        c.phases[1].begin = 0.1f;
        QVERIFY(QString::fromStdString(c.validate()).contains("phase 'stroke'"));
    }

    // --- Verbs and adverbs.
    void weightsReproduceSamples()
    {
        const std::vector<float> pos = {0, 0, 0, 1, 1, 0, 1, 1, 0.3f, 0.6f};
        std::vector<float> w;
        for (int i = 0; i < 5; ++i) {
            shepardWeights(pos, 2, std::span<const float>(&pos[size_t(2 * i)], 2), w);
            for (int k = 0; k < 5; ++k)
                QCOMPARE(w[size_t(k)], k == i ? 1.0f : 0.0f);
        }
    }

    void theWeigherGivesTheEnginesWeightsBitForBit()
    {
        // Random sample sets of every size class (one sample, a pair, the pane's eight, more
        // than the engine keeps on its stack) in one to four dimensions, with coincident and
        // nearly coincident samples, weighed at random points inside and outside the unit
        // box, on samples and within 1e-6 of them: every weight identical to the engine's.
        std::mt19937 rng(19);
        std::uniform_real_distribution<float> unit(0, 1), wide(-0.5f, 1.5f), tiny(-2e-6f, 2e-6f);
        int points = 0;
        for (int dims = 1; dims <= 4; ++dims)
            for (int n : {1, 2, 3, 8, 16, 70}) {
                std::vector<float> pos;
                for (int i = 0; i < n * dims; ++i)
                    pos.push_back(unit(rng));
                if (n >= 3) { // a sample twice, and one a hair from another
                    std::copy_n(pos.begin(), dims, pos.begin() + dims);
                    for (int k = 0; k < dims; ++k)
                        pos[size_t(2 * dims + k)] = pos[size_t(k)] + tiny(rng);
                }
                ShepardWeigher weigher(pos, dims);
                QCOMPARE(weigher.sampleCount(), n);
                std::vector<float> engine, fast(static_cast<size_t>(n));
                std::vector<float> p(static_cast<size_t>(dims));
                for (int trial = 0; trial < 400; ++trial) {
                    const int kind = trial % 4;
                    const int s = int(rng() % unsigned(n));
                    for (int k = 0; k < dims; ++k)
                        p[size_t(k)] = kind == 0   ? unit(rng)
                                       : kind == 1 ? wide(rng)
                                       : kind == 2 ? pos[size_t(s * dims + k)]
                                                   : pos[size_t(s * dims + k)] + tiny(rng);
                    shepardWeights(pos, dims, p, engine);
                    std::fill(fast.begin(), fast.end(), -1.0f);
                    weigher.weights(p, fast);
                    QCOMPARE(engine.size(), fast.size());
                    QVERIFY2(std::memcmp(engine.data(), fast.data(), fast.size() * sizeof(float)) ==
                                 0,
                             qPrintable(QStringLiteral("dims %1, %2 samples, trial %3")
                                            .arg(dims)
                                            .arg(n)
                                            .arg(trial)));
                    // Two points at once (the field's pixel pairs): each lane as it is alone,
                    // also where one of the two sits on a sample and the other does not.
                    std::vector<float> q(pos.begin() + (trial * 7 % n) * dims,
                                         pos.begin() + (trial * 7 % n + 1) * dims);
                    if (trial % 3) std::generate(q.begin(), q.end(), [&] { return wide(rng); });
                    std::vector<float> engineQ, pairP(fast.size(), -1.0f),
                        pairQ(fast.size(), -1.0f);
                    shepardWeights(pos, dims, q, engineQ);
                    const bool swap = trial % 2;
                    if (swap)
                        weigher.weights(q, p, pairQ, pairP);
                    else
                        weigher.weights(p, q, pairP, pairQ);
                    QVERIFY(std::memcmp(engine.data(), pairP.data(), fast.size() * 4) == 0);
                    QVERIFY(std::memcmp(engineQ.data(), pairQ.data(), fast.size() * 4) == 0);
                    ++points;
                }
            }
        QCOMPARE(points, 4 * 6 * 400);
        // No dimensions: one weight, as the engine gives.
        ShepardWeigher none(std::vector<float>{}, 0);
        std::vector<float> engine, fast(1);
        shepardWeights({}, 0, {}, engine);
        none.weights({}, fast);
        QCOMPARE(fast, engine);
    }

    void weightsSumToOneAndVaryContinuously()
    {
        const std::vector<float> pos = {0, 0, 0, 1, 1, 0, 1, 1, 0.3f, 0.6f};
        std::mt19937 rng(11);
        std::uniform_real_distribution<float> u(-0.2f, 1.2f);
        std::vector<float> w, w2;
        for (int i = 0; i < 2000; ++i) {
            const float p[2] = {u(rng), u(rng)};
            shepardWeights(pos, 2, p, w);
            float sum = 0;
            for (float x : w) {
                QVERIFY(x >= 0);
                sum += x;
            }
            QVERIFY(std::abs(sum - 1) < 1e-5f);
            const float q[2] = {p[0] + 1e-4f, p[1] - 1e-4f};
            shepardWeights(pos, 2, q, w2);
            for (size_t k = 0; k < w.size(); ++k)
                QVERIFY2(std::abs(w[k] - w2[k]) < 1e-2f, "weights jump");
        }
        // Approaching a sample, its weight tends to 1.
        const float near[2] = {1e-3f, 1e-3f};
        shepardWeights(pos, 2, near, w);
        QVERIFY(w[0] > 0.99f);
    }

    void weightsCoverEverySampleOfALargeGesture_data()
    {
        QTest::addColumn<int>("samples");
        for (int n : {2, 63, 64, 65, 100, 300})
            QTest::addRow("%d samples", n) << n;
    }

    void weightsCoverEverySampleOfALargeGesture()
    {
        // Every sample counts however many there are: each is reproduced at its own
        // position, and between samples every one has a share.
        QFETCH(int, samples);
        std::vector<float> pos;
        for (int i = 0; i < samples; ++i) {
            pos.push_back(float(i % 17) / 16.0f);
            pos.push_back(float(i) / float(samples));
        }
        std::vector<float> w;
        for (int i = 0; i < samples; ++i) {
            shepardWeights(pos, 2, std::span<const float>(&pos[size_t(2 * i)], 2), w);
            QCOMPARE(int(w.size()), samples);
            QVERIFY2(w[size_t(i)] == 1.0f, qPrintable(QString("sample %1 weighs %2 at its own "
                                                              "position")
                                                          .arg(i)
                                                          .arg(w[size_t(i)])));
        }
        const float p[2] = {0.51f, 0.999f};
        shepardWeights(pos, 2, p, w);
        float sum = 0;
        for (float x : w) {
            QVERIFY(x > 0);
            sum += x;
        }
        QVERIFY(std::abs(sum - 1) < 1e-4f);
    }

    void verbWithManySamplesReachesEach()
    {
        // A gesture of 70 samples along one adverb: at a sample's own adverb value it is
        // played exactly (sample 70 used to weigh 0 anywhere).
        auto cat = synthetic::catalog();
        GestureDefinition many;
        many.name = "many";
        many.adverbs = {{"amplitude", 0, 69, 0}};
        for (int i = 0; i < 70; ++i)
            many.samples.push_back({"lift-slow-low", {float(i)}, 0});
        cat->gestures.push_back(many);
        std::string error;
        auto ch = Character::build(synthetic::skeleton(), cat, &error);
        QVERIFY2(ch, error.c_str());
        const auto &verb = ch->verb(ch->findGesture("many"));
        QCOMPARE(verb->sampleCount(), 70);
        std::vector<float> w;
        for (int i : {0, 63, 64, 69}) {
            const float adverb[1] = {float(i)};
            verb->weights(adverb, w);
            QCOMPARE(w[size_t(i)], 1.0f);
        }
    }

    void gestureNamesIgnoreCase()
    {
        auto ch = synthetic::character();
        const int fold = ch->findGesture("fold");
        QVERIFY(fold >= 0);
        for (const char *name : {"Fold", "FOLD", "fOlD"})
            QCOMPARE(ch->findGesture(name), fold);
        QCOMPARE(ch->catalog().find("LIFT"), ch->catalog().find("lift"));
        QCOMPARE(ch->findGesture("folds"), -1);
        QCOMPARE(ch->findGesture("fol"), -1);
        // Two names that differ only in case would be ambiguous: the catalog is refused.
        auto cat = synthetic::catalog();
        GestureDefinition twin = cat->gestures[1];
        twin.name = "Fold";
        cat->gestures.push_back(twin);
        const QString e = QString::fromStdString(cat->validate());
        QVERIFY2(e.contains("gesture 'Fold'") && e.contains("'fold' has the same name"),
                 qPrintable(e));
        std::string error;
        QVERIFY(!Character::build(synthetic::skeleton(), cat, &error));
    }

    void directionalStageShadowsHiddenSamples()
    {
        // Seen from p = 0, samples at 1 and 2 lie in the same direction and 3 opposite: the
        // far sample behind the near one is shadowed, so it weighs less than the one at
        // the same distance on the free side (plain eq. 5.3 would give them equal weight).
        const std::vector<float> pos = {1, 2, -2};
        std::vector<float> w;
        const float p[1] = {0};
        shepardWeights(pos, 1, p, w);
        QVERIFY2(w[1] < w[2], qPrintable(QString("%1 %2").arg(w[1]).arg(w[2])));
    }

    void samplesStayInPhase()
    {
        // Halfway between a slow and a fast sample, the stroke begins at the blended keytime
        // and every sample is at its own stroke begin then.
        auto ch = synthetic::character();
        const int g = ch->findGesture("lift");
        GestureState s(ch->verb(g), ch->restPose());
        const float adverbs[2] = {0.5f, 0};
        s.setAdverbs(adverbs);
        const Verb &v = s.verb();
        float expected = 0;
        for (int i = 0; i < v.sampleCount(); ++i)
            expected += s.weights()[size_t(i)] * v.sample(i).phases[1].begin;
        QCOMPARE(s.keytime(1), expected);
        s.seekKey(1);
        QCOMPARE(s.time(), expected);
        QCOMPARE(s.phase(), 1);
        // The blended pose at a sample position equals the sample.
        const float corner[2] = {1, 1};
        s.setAdverbs(corner);
        s.seek(0.25f);
        Pose blended = ch->restPose(), single = ch->restPose();
        s.evaluate(blended);
        sampleClip(ch->catalog().clips[3], 0.25f, single);
        for (int j = 0; j < blended.size(); ++j)
            QVERIFY(angleBetween(blended.rotations[size_t(j)], single.rotations[size_t(j)]) <
                    1e-6f);
    }

    void adverbChangeWhilePlayingIsContinuous()
    {
        auto ch = synthetic::character();
        GestureState s(ch->verb(ch->findGesture("lift")), ch->restPose());
        s.advance(0.3f, 99);
        Pose before = ch->restPose(), after = ch->restPose();
        s.evaluate(before);
        const float fraction = s.fraction();
        const float a[2] = {0.3f, 0.55f};
        s.setAdverbs(a);
        QCOMPARE(s.fraction(), fraction); // generic time is kept
        s.evaluate(after);
        for (int j = 0; j < before.size(); ++j)
            QVERIFY(angleBetween(before.rotations[size_t(j)], after.rotations[size_t(j)]) < 0.12f);
    }

    // --- Transitions.
    void continuityAtJunctions_data()
    {
        QTest::addColumn<TransitionVariant>("variant");
        for (TransitionVariant v : kAllVariants)
            QTest::newRow(std::string(variantName(v)).c_str()) << v;
    }

    void continuityAtJunctions()
    {
        // C0 at both junctions for every variant; C1 (the first derivative matches the
        // junction velocities) where the variant promises it. Derivatives are one-sided
        // difference quotients over h = 1e-3 s; tolerances: values 1e-4 rad, velocities
        // 0.05 rad/s + 2 % of the speed (the curve's second derivative times h).
        QFETCH(TransitionVariant, variant);
        const Skeleton s = synthetic::skeleton();
        std::mt19937 rng(42);
        for (int trial = 0; trial < 50; ++trial) {
            const Configuration a = randomConfiguration(s, rng, 2.0f),
                                b = randomConfiguration(s, rng, 2.0f);
            TransitionSettings settings;
            settings.variant = variant;
            const Transition tr = Transition::generate(s, a, b, settings);
            const float D = tr.duration(), h = 1e-3f;
            QVERIFY(D > 0);
            Pose p0 = Pose::rest(s), p1 = Pose::rest(s), q0 = Pose::rest(s), q1 = Pose::rest(s);
            // The baselines play the target on: here the target holds still at b.
            tr.evaluate(0, &a.pose, b.pose, p0);
            tr.evaluate(h, &a.pose, b.pose, p1);
            tr.evaluate(D, &a.pose, b.pose, q1);
            tr.evaluate(D - h, &a.pose, b.pose, q0);
            for (int j = 0; j < s.size(); ++j) {
                const size_t i = size_t(j);
                QVERIFY2(angleBetween(p0.rotations[i], a.pose.rotations[i]) < 1e-4f,
                         "C0 at the start");
                QVERIFY2(angleBetween(q1.rotations[i], b.pose.rotations[i]) < 1e-4f,
                         "C0 at the end");
                QVERIFY(glm::length(p0.translations[i] - a.pose.translations[i]) < 1e-5f);
                QVERIFY(glm::length(q1.translations[i] - b.pose.translations[i]) < 1e-5f);
                if (!promisesC1(variant)) continue;
                const glm::vec3 w0 = angularVelocity(p0.rotations[i], p1.rotations[i], h);
                const glm::vec3 w1 = angularVelocity(q0.rotations[i], q1.rotations[i], h);
                const glm::vec3 ws = a.velocity.angular[i], we = b.velocity.angular[i];
                QVERIFY2(glm::length(w0 - ws) <
                             0.05f + 0.02f * glm::length(ws) + 2.0f * h / (D * D),
                         qPrintable(QString("start joint %1: %2 vs %3")
                                        .arg(j)
                                        .arg(glm::length(w0))
                                        .arg(glm::length(ws))));
                QVERIFY2(glm::length(w1 - we) <
                             0.05f + 0.02f * glm::length(we) + 2.0f * h / (D * D),
                         qPrintable(QString("end joint %1").arg(j)));
                const glm::vec3 v0 = (p1.translations[i] - p0.translations[i]) / h;
                QVERIFY(glm::length(v0 - a.velocity.linear[i]) <
                        0.01f + 0.02f * glm::length(a.velocity.linear[i]));
            }
            if (variant == TransitionVariant::C0) {
                // Flat ends: the velocity at the junctions is zero.
                for (int j = 0; j < s.size(); ++j)
                    QVERIFY(angleBetween(p0.rotations[size_t(j)], p1.rotations[size_t(j)]) / h <
                            0.05f);
            }
        }
    }

    void durationsFollowEquations()
    {
        // One joint moves by theta about x from rest, starting with velocity w about x and
        // arriving still. Eq. 5.4 with unit-duration control points: polygon
        // w/3 + |theta - w/3| + 0, chord theta; d = (polygon + chord) / 2 * s_d.
        const Skeleton s = synthetic::skeleton();
        Configuration a{Pose::rest(s), PoseVelocity::zero(s.size())}, b = a;
        const float theta = 1.0f, w = 0.9f;
        const int arm = s.find("upperArm");
        b.pose.rotations[size_t(arm)] = glm::angleAxis(theta, glm::vec3(1, 0, 0));
        a.velocity.angular[size_t(arm)] = {w, 0, 0};
        TransitionSettings st;
        const float d = (w / 3 + std::abs(theta - w / 3) + theta) / 2 * st.rotationRate;
        QVERIFY(std::abs(rotationChannelDuration(
                             a.pose.rotations[size_t(arm)], a.velocity.angular[size_t(arm)],
                             b.pose.rotations[size_t(arm)], {0, 0, 0}, st.rotationRate) -
                         d) < 1e-5f);
        st.variant = TransitionVariant::C1A;
        QVERIFY(std::abs(Transition::generate(s, a, b, st).duration() - d) < 1e-5f);
        st.variant = TransitionVariant::C1AL; // eq. 5.5
        const float dl = std::sqrt(d * s[arm].length) * st.lengthRate;
        QVERIFY(std::abs(Transition::generate(s, a, b, st).duration() - dl) < 1e-5f);
        // d_max is the longest joint's; a second, shorter move does not change it.
        const int hand = s.find("hand");
        b.pose.rotations[size_t(hand)] = glm::angleAxis(0.3f, glm::vec3(0, 1, 0));
        QVERIFY(std::abs(Transition::generate(s, a, b, st).duration() - dl) < 1e-5f);
        // The global scale multiplies it; constant variants use the constant.
        st.durationScale = 2;
        QVERIFY(std::abs(Transition::generate(s, a, b, st).duration() - 2 * dl) < 1e-5f);
        st.variant = TransitionVariant::C1;
        QVERIFY(std::abs(Transition::generate(s, a, b, st).duration() - 2 * st.constantDuration) <
                1e-5f);
        // C1ALS: f_i = d_i / d_max.
        st.variant = TransitionVariant::C1ALS;
        st.durationScale = 1;
        const Transition t = Transition::generate(s, a, b, st);
        for (const RotationCurve &c : t.rotationCurves())
            QVERIFY(std::abs(c.f - c.d / t.duration()) < 1e-6f);
    }

    void c0StaysInsideTheJunctionInterval()
    {
        const Skeleton s = synthetic::skeleton();
        std::mt19937 rng(5);
        TransitionSettings st;
        st.variant = TransitionVariant::C0;
        for (int trial = 0; trial < 50; ++trial) {
            const Configuration a = randomConfiguration(s, rng, 3),
                                b = randomConfiguration(s, rng, 3);
            const Transition tr = Transition::generate(s, a, b, st);
            Pose p = Pose::rest(s);
            for (int k = 0; k <= 50; ++k) {
                tr.evaluate(tr.duration() * float(k) / 50, p);
                for (int j = 0; j < s.size(); ++j) {
                    const size_t i = size_t(j);
                    // On the arc between the junction orientations: the angles add up.
                    const float total = angleBetween(a.pose.rotations[i], b.pose.rotations[i]);
                    const float via = angleBetween(a.pose.rotations[i], p.rotations[i]) +
                                      angleBetween(p.rotations[i], b.pose.rotations[i]);
                    QVERIFY2(via - total < 1e-3f, qPrintable(QString::number(via - total)));
                    for (int c = 0; c < 3; ++c) {
                        const float lo =
                            std::min(a.pose.translations[i][c], b.pose.translations[i][c]);
                        const float hi =
                            std::max(a.pose.translations[i][c], b.pose.translations[i][c]);
                        QVERIFY(p.translations[i][c] >= lo - 1e-6f &&
                                p.translations[i][c] <= hi + 1e-6f);
                    }
                }
            }
        }
    }

    void retargetKeepsDurationAndMovesTheFarJunction()
    {
        const Skeleton s = synthetic::skeleton();
        std::mt19937 rng(9);
        const Configuration a = randomConfiguration(s, rng, 1), b = randomConfiguration(s, rng, 1),
                            c = randomConfiguration(s, rng, 1);
        Transition tr = Transition::generate(s, a, b, TransitionSettings{});
        const float D = tr.duration();
        Pose before = Pose::rest(s), after = Pose::rest(s);
        tr.evaluate(0, before);
        tr.retarget(c);
        QCOMPARE(tr.duration(), D);
        tr.evaluate(0, after);
        tr.evaluate(D, before);
        for (int j = 0; j < s.size(); ++j) {
            QVERIFY(angleBetween(after.rotations[size_t(j)], a.pose.rotations[size_t(j)]) < 1e-4f);
            QVERIFY(angleBetween(before.rotations[size_t(j)], c.pose.rotations[size_t(j)]) < 1e-4f);
        }
    }

    // --- The channel.
    void queuedGestureFollowsAtPerformingEnd()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        const auto g1 = c.play(request(ch->findGesture("lift")));
        const auto g2 = c.play(request(ch->findGesture("lift"), {1, 1}));
        std::vector<ChannelEvent> ev;
        for (int f = 0; f < 240; ++f)
            c.update(1.0f / 60, &ev);
        // g1 begins at 0, its stroke ends at the blended performing end, then the transition.
        auto find = [&](ChannelEvent::Type t, std::uint64_t id) -> const ChannelEvent * {
            for (const ChannelEvent &e : ev)
                if (e.type == t &&
                    (e.id == id || (t == ChannelEvent::TransitionEnded && e.target == id)))
                    return &e;
            return nullptr;
        };
        QVERIFY(find(ChannelEvent::GestureBegan, g1));
        const ChannelEvent *tb = nullptr;
        for (const ChannelEvent &e : ev)
            if (e.type == ChannelEvent::TransitionBegan && e.target == g2) tb = &e;
        QVERIFY(tb);
        GestureState ref(ch->verb(0), ch->restPose());
        QVERIFY(std::abs(tb->time - ref.keytime(ref.verb().performEndKey())) < 1e-4);
        QCOMPARE(tb->id, g1);
        const ChannelEvent *end1 = find(ChannelEvent::GestureEnded, g1);
        QVERIFY(end1 && !end1->interrupted && std::abs(end1->time - tb->time) < 1e-9);
        // g2's stroke begins when the transition ends; then it plays to its end and rests.
        const ChannelEvent *te = find(ChannelEvent::TransitionEnded, g2);
        QVERIFY(te && std::abs(te->time - (tb->time + tb->duration)) < 1e-4);
        bool strokeAtEnd = false;
        for (const ChannelEvent &e : ev)
            if (e.type == ChannelEvent::PhaseBegan && e.id == g2 && e.phase == 1)
                strokeAtEnd = std::abs(e.time - te->time) < 1e-9;
        QVERIFY(strokeAtEnd);
        QVERIFY(find(ChannelEvent::GestureEnded, g2));
        QCOMPARE(c.state(), GestureChannel::State::Rest);
    }

    void stopTransitsToRestAndPhasesBalance()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        c.setSecondaryEnabled(false);
        const auto g = c.play(request(ch->findGesture("lift")));
        std::vector<ChannelEvent> ev;
        for (int f = 0; f < 15; ++f)
            c.update(1.0f / 60, &ev);
        c.stop();
        c.update(1.0f / 60, &ev);
        QCOMPARE(c.state(), GestureChannel::State::Transition);
        QCOMPARE(c.current(), std::uint64_t(0));
        for (int f = 0; f < 120; ++f)
            c.update(1.0f / 60, &ev);
        QCOMPARE(c.state(), GestureChannel::State::Rest);
        int open = 0;
        bool ended = false;
        for (const ChannelEvent &e : ev) {
            if (e.id != g) continue;
            open += e.type == ChannelEvent::PhaseBegan   ? 1
                    : e.type == ChannelEvent::PhaseEnded ? -1
                                                         : 0;
            if (e.type == ChannelEvent::GestureEnded) ended = e.interrupted;
        }
        QCOMPARE(open, 0);
        QVERIFY(ended);
        for (int j = 0; j < ch->restPose().size(); ++j)
            QVERIFY(angleBetween(c.pose().rotations[size_t(j)],
                                 ch->restPose().rotations[size_t(j)]) < 1e-5f);
    }

    void vitalPhaseDefersTheInterruption()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        c.play(request(ch->findGesture("fold"), {}, false, false, true));
        std::vector<ChannelEvent> ev;
        for (int f = 0; f < 24; ++f)
            c.update(1.0f / 60, &ev); // 0.4 s: in "fold" (vital)
        c.stop();
        double transitionAt = -1;
        for (int f = 0; f < 180 && transitionAt < 0; ++f) {
            ev.clear();
            c.update(1.0f / 60, &ev);
            for (const ChannelEvent &e : ev)
                if (e.type == ChannelEvent::TransitionBegan) transitionAt = e.time;
        }
        // Fold, the whole hold and the unfold play out: the transition waits for the
        // retraction, which begins at 1.5 s.
        QVERIFY2(std::abs(transitionAt - 1.5) < 1e-4, qPrintable(QString::number(transitionAt)));
    }

    void vitalHoldIsSkippedWhenInterrupted()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        c.play(request(ch->findGesture("hide"), {}, false, false, true));
        std::vector<ChannelEvent> ev;
        for (int f = 0; f < 24; ++f)
            c.update(1.0f / 60, &ev); // 0.4 s, in "reach" (vital)
        c.stop();
        double transitionAt = -1;
        Pose last = c.primaryPose();
        float worst = 0;
        for (int f = 0; f < 180 && transitionAt < 0; ++f) {
            ev.clear();
            c.update(1.0f / 60, &ev);
            for (const ChannelEvent &e : ev)
                if (e.type == ChannelEvent::TransitionBegan) transitionAt = e.time;
            for (int j = 0; j < last.size(); ++j)
                worst = std::max(worst, angleBetween(last.rotations[size_t(j)],
                                                     c.primaryPose().rotations[size_t(j)]));
            last = c.primaryPose();
        }
        // 0.2 s left of the fold, the hold skipped, 0.3 s of unfold: at 0.4 + 0.2 + 0.3.
        QVERIFY2(std::abs(transitionAt - 0.9) < 1e-4, qPrintable(QString::number(transitionAt)));
        QVERIFY2(worst < 0.12f, "skipping the hold must not make the pose jump");
    }

    void postureHoldsUntilSomethingFollows()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        const auto p = c.play(request(ch->findGesture("fold"), {}, false, false, true));
        for (int f = 0; f < 300; ++f)
            c.update(1.0f / 60);
        QCOMPARE(c.state(), GestureChannel::State::Gesture);
        QCOMPARE(c.current(), p);
        const auto g = c.play(request(ch->findGesture("lift")));
        std::vector<ChannelEvent> ev;
        for (int f = 0; f < 100 && c.current() != g; ++f)
            c.update(1.0f / 60, &ev);
        QCOMPARE(c.current(), g); // the hold is over: unfold (vital) first, then the lift
    }

    void queuedGestureWaitsForTheVitalPhases_data()
    {
        QTest::addColumn<QString>("gesture");
        QTest::addColumn<bool>("hold");
        QTest::addColumn<double>("queueAt");
        QTest::addColumn<double>("handOverAt");
        // fold and hide: fold (vital) 0.3-0.6, hold (performing; vital, or for hide a vital
        // hold) 0.6-1.2, unfold (vital) 1.2-1.5, retraction 1.5-1.8. A hand-over that is no
        // interruption plays every vital phase, the vital hold too.
        QTest::newRow("queued before it begins") << "fold" << false << 0.0 << 1.5;
        QTest::newRow("queued in the hold") << "fold" << false << 0.9 << 1.5;
        QTest::newRow("queued in the unfold") << "fold" << false << 1.3 << 1.5;
        QTest::newRow("queued in the retraction") << "fold" << false << 1.6 << 1.6;
        QTest::newRow("vital hold, queued before") << "hide" << false << 0.0 << 1.5;
        QTest::newRow("posture held, then queued") << "fold" << true << 3.0 << 3.3;
        QTest::newRow("vital-hold posture held") << "hide" << true << 3.0 << 3.3;
    }

    void queuedGestureWaitsForTheVitalPhases()
    {
        QFETCH(QString, gesture);
        QFETCH(bool, hold);
        QFETCH(double, queueAt);
        QFETCH(double, handOverAt);
        auto ch = synthetic::character();
        GestureChannel c(ch);
        const auto g =
            c.play(request(ch->findGesture(gesture.toStdString()), {}, false, false, hold));
        std::vector<ChannelEvent> ev;
        std::uint64_t next = 0;
        double transitionAt = -1;
        for (int f = 0; f < 600 && transitionAt < 0; ++f) {
            if (!next && c.time() >= queueAt - 1e-6)
                next = c.play(request(ch->findGesture("lift")));
            c.update(1.0f / 60, &ev);
            for (const ChannelEvent &e : ev)
                if (e.type == ChannelEvent::TransitionBegan && e.target == next && next)
                    transitionAt = e.time;
        }
        QVERIFY2(std::abs(transitionAt - handOverAt) < 1e-3,
                 qPrintable(QString::number(transitionAt)));
        // The unfold (phase 3) began and ended before the hand-over; nothing was cut.
        double unfoldBegan = -1, unfoldEnded = -1;
        for (const ChannelEvent &e : ev) {
            if (e.id != g) continue;
            if (e.type == ChannelEvent::PhaseBegan && e.phase == 3) unfoldBegan = e.time;
            if (e.type == ChannelEvent::PhaseEnded && e.phase == 3) unfoldEnded = e.time;
            if (e.type == ChannelEvent::GestureEnded) QVERIFY(!e.interrupted);
            QVERIFY(e.type != ChannelEvent::InterruptDeferred);
        }
        QVERIFY(unfoldBegan >= 0 && unfoldEnded >= unfoldBegan + 0.29);
        QVERIFY(unfoldEnded <= transitionAt + 1e-9);
    }

    void repeatCyclesUntilSomethingIsQueued()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        const auto g = c.play(request(ch->findGesture("lift"), {}, false, true));
        std::vector<ChannelEvent> ev;
        for (int f = 0; f < 400; ++f)
            c.update(1.0f / 60, &ev);
        int cycles = 0;
        for (const ChannelEvent &e : ev)
            cycles += e.type == ChannelEvent::Repeated && e.id == g;
        QVERIFY2(cycles >= 3, qPrintable(QString::number(cycles)));
        QCOMPARE(c.current(), g);
        const auto h = c.play(request(ch->findGesture("fold")));
        for (int f = 0; f < 120; ++f)
            c.update(1.0f / 60, &ev);
        QCOMPARE(c.current(), h);
    }

    void adverbsMoveTheFarJunctionDuringATransition()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        c.setSecondaryEnabled(false);
        c.play(request(ch->findGesture("lift"), {0, 0}));
        for (int f = 0; f < 10; ++f)
            c.update(1.0f / 60);
        const auto g = c.play(request(ch->findGesture("lift"), {0, 0}, true));
        c.update(1.0f / 60);
        QCOMPARE(c.state(), GestureChannel::State::Transition);
        QCOMPARE(c.current(), g);
        const float high[2] = {0, 1};
        c.setAdverbs(g, high);
        c.update(1.0f / 60);
        // The curve now ends where the high sample's performing phase begins.
        GestureState ref(ch->verb(0), ch->restPose());
        ref.setAdverbs(high);
        ref.seekKey(ref.verb().performBeginKey());
        Pose expected = ch->restPose(), end = ch->restPose();
        ref.evaluate(expected);
        c.transition()->evaluate(c.transition()->duration(), end);
        for (int j = 0; j < end.size(); ++j)
            QVERIFY(angleBetween(end.rotations[size_t(j)], expected.rotations[size_t(j)]) < 1e-4f);
    }

    void secondaryMotionIsAdded()
    {
        auto ch = synthetic::character();
        GestureChannel c(ch);
        for (int f = 0; f < 60; ++f)
            c.update(1.0f / 60);
        const int spine = ch->skeleton().find("spine");
        const float expected = 0.02f * std::sin(float(M_PI) * 1.0f / 2);
        QVERIFY(std::abs(angleBetween(c.pose().rotations[size_t(spine)],
                                      ch->restPose().rotations[size_t(spine)]) -
                         expected) < 1e-4f);
        QCOMPARE(angleBetween(c.primaryPose().rotations[size_t(spine)],
                              ch->restPose().rotations[size_t(spine)]),
                 0.0f);
        c.setSecondaryEnabled(false);
        c.update(1.0f / 60);
        QCOMPARE(angleBetween(c.pose().rotations[size_t(spine)],
                              ch->restPose().rotations[size_t(spine)]),
                 0.0f);
    }

    void interruptAnywhereNeverJumps_data()
    {
        QTest::addColumn<TransitionVariant>("variant");
        for (TransitionVariant v : kAllVariants)
            QTest::newRow(std::string(variantName(v)).c_str()) << v;
    }

    void interruptAnywhereNeverJumps()
    {
        // Every pair of gestures, interrupted at 200 random times each (also during
        // transitions): never NaN, never an unnormalized quaternion, never a jump (a
        // frame-to-frame change larger than the fastest motion of the footage allows).
        QFETCH(TransitionVariant, variant);
        auto ch = synthetic::character();
        std::mt19937 rng(1234);
        std::uniform_real_distribution<float> when(0, 2.0f);
        const float dt = 1.0f / 60;
        for (int a = 0; a < ch->gestureCount(); ++a)
            for (int b = 0; b < ch->gestureCount(); ++b)
                for (int trial = 0; trial < 200; ++trial) {
                    GestureChannel c(ch);
                    TransitionSettings st;
                    st.variant = variant;
                    c.setSettings(st);
                    c.play(request(a, {0.5f, 0.5f}));
                    const int cut = int(when(rng) / dt);
                    Pose last = c.pose();
                    float worst = 0;
                    for (int f = 0; f < cut + 90; ++f) {
                        if (f == cut) c.play(request(b, {when(rng) / 2, when(rng) / 2}, true));
                        c.update(dt);
                        const Pose &p = c.pose();
                        QVERIFY(finite(p));
                        for (int j = 0; j < p.size(); ++j) {
                            QVERIFY(unit(p.rotations[size_t(j)]));
                            worst = std::max(worst, angleBetween(last.rotations[size_t(j)],
                                                                 p.rotations[size_t(j)]));
                        }
                        last = p;
                    }
                    // The footage moves at up to ~8 rad/s: 0.14 rad per frame; allow 0.25.
                    QVERIFY2(worst < 0.25f,
                             qPrintable(
                                 QString("%1 -> %2 at %3: %4").arg(a).arg(b).arg(cut).arg(worst)));
                }
    }

    void visemesOverlapAndPeakAtTheirPhoneme()
    {
        const std::vector<VisemeKey> keys = {
            {0, 0.10f, 0.20f, 1}, {1, 0.20f, 0.30f, 0.5f}, {0, 0.40f, 0.50f, 1}};
        std::vector<float> w(2);
        visemeWeights(keys, 0.15f, w);
        QCOMPARE(w[0], 1.0f); // the middle of the first phoneme
        visemeWeights(keys, 0.25f, w);
        QCOMPARE(w[1], 0.5f); // its strength
        visemeWeights(keys, 0.22f, w);
        QVERIFY(w[0] > 0 && w[1] > 0); // neighbours overlap
        visemeWeights(keys, 0.9f, w);
        QVERIFY(w[0] == 0 && w[1] == 0);
        // Blinks: closed at a moment, open most of the time.
        int closed = 0;
        for (int k = 0; k < 400; ++k)
            closed += blinkWeight(k * 0.01, 4.0, 0.5) > 0.5f;
        QVERIFY(closed > 0 && closed < 20);
        QCOMPARE(blinkWeight(0.0, 4.0, 0.5), 0.0f);
    }

    void gazeTurnsHeadAndEyesWithinLimits()
    {
        mpml3d::formats::LoadedCharacter loaded;
        mpml3d::formats::FormatErrors errors;
        QVERIFY(mpml3d::formats::loadCharacter(
            QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"), loaded, errors));
        const Skeleton &s = loaded.character->skeleton();
        const int head = s.find("head"), eye = s.find("eye_L");
        GazeController gaze(s);
        auto forwardOf = [&](const Pose &p, int joint) {
            std::vector<glm::mat4> m;
            localToModel(s, p, m);
            return glm::normalize(glm::vec3(m[size_t(joint)] * glm::vec4(0, 0, 1, 0)));
        };
        bool normalized = true;
        auto run = [&](float seconds) {
            Pose p = loaded.character->restPose();
            for (int f = 0; f < int(seconds * 60); ++f) {
                p = loaded.character->restPose();
                gaze.update(1.0f / 60, s, glm::mat4(1.0f), p);
                for (const glm::quat &q : p.rotations)
                    normalized = normalized && unit(q);
            }
            return p;
        };
        // A person to the character's left (+x) at eye height: the head turns about 45
        // degrees toward it, the eyes look at it.
        gaze.setTarget(glm::vec3(1.6f, 1.62f, 1.6f));
        Pose p = run(2);
        const float headYaw = std::atan2(forwardOf(p, head).x, forwardOf(p, head).z);
        QVERIFY2(std::abs(glm::degrees(headYaw) - 45) < 6,
                 qPrintable(QString::number(glm::degrees(headYaw))));
        const float eyeYaw = std::atan2(forwardOf(p, eye).x, forwardOf(p, eye).z);
        QVERIFY2(std::abs(glm::degrees(eyeYaw) - 45) < 6,
                 qPrintable(QString::number(glm::degrees(eyeYaw))));
        // Behind the character: the head stops at its limit, the eyes add at most theirs.
        gaze.setTarget(glm::vec3(-0.3f, 1.6f, -3));
        p = run(2);
        QVERIFY(std::abs(glm::degrees(gaze.headTurn().x)) <= 70.01f);
        QVERIFY(std::abs(glm::degrees(gaze.eyeTurn().x)) <= 25.01f);
        QVERIFY(std::abs(glm::degrees(gaze.headTurn().x)) > 65);
        // Clearing the target looks ahead again.
        gaze.setTarget(std::nullopt);
        p = run(2);
        QVERIFY(std::abs(glm::degrees(std::atan2(forwardOf(p, head).x, forwardOf(p, head).z))) < 1);
        QVERIFY(normalized);
    }

    void catalogInterruptionsNeverJump_data()
    {
        QTest::addColumn<TransitionVariant>("variant");
        QTest::addColumn<int>("times");
        // 200 random times per pair for the default variant, 20 for the others.
        for (TransitionVariant v : kAllVariants)
            QTest::newRow(std::string(variantName(v)).c_str())
                << v << (v == TransitionVariant::C1AL ? 200 : 20);
    }

    void catalogInterruptionsNeverJump()
    {
        // The default character's catalog: every gesture interrupted by every gesture at
        // random times (also during its own transitions and vital phases). Never NaN,
        // never an unnormalized quaternion, never a jump: no joint turns farther in one
        // frame than 1.5 times (plus 0.02 rad) the fastest any gesture turns it when it
        // plays undisturbed.
        QFETCH(TransitionVariant, variant);
        QFETCH(int, times);
        mpml3d::formats::LoadedCharacter loaded;
        mpml3d::formats::FormatErrors errors;
        QVERIFY2(mpml3d::formats::loadCharacter(
                     QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"), loaded,
                     errors),
                 errors.isEmpty() ? "" : qPrintable(errors.first().toString()));
        auto ch = loaded.character;
        const float dt = 1.0f / 60;
        TransitionSettings st;
        st.variant = variant;
        // The footage's own fastest frame-to-frame turn.
        float footage = 0;
        for (int g = 0; g < ch->gestureCount(); ++g) {
            GestureChannel c(ch);
            c.setSecondaryEnabled(false);
            c.play(request(g, {1, 1}));
            Pose last = c.pose();
            for (int f = 0; f < 600 && (f == 0 || c.state() != GestureChannel::State::Rest); ++f) {
                c.update(dt);
                for (int j = 0; j < last.size(); ++j)
                    footage = std::max(footage, angleBetween(last.rotations[size_t(j)],
                                                             c.pose().rotations[size_t(j)]));
                last = c.pose();
            }
        }
        const float bound = 1.5f * footage + 0.02f;
        std::mt19937 rng(2026);
        std::uniform_int_distribution<int> frame(0, 150);
        std::uniform_real_distribution<float> adverb(0, 1);
        for (int a = 0; a < ch->gestureCount(); ++a) {
            // Snapshots of the channel playing gesture a, one per frame, to cut in from.
            std::vector<GestureChannel> snapshots;
            GestureChannel c(ch);
            c.setSettings(st);
            c.play(request(a, {adverb(rng), adverb(rng)}));
            for (int f = 0; f <= 150; ++f) {
                c.update(f == 0 ? 0.0f : dt);
                snapshots.push_back(c);
            }
            for (int b = 0; b < ch->gestureCount(); ++b)
                for (int trial = 0; trial < times; ++trial) {
                    const int cut = frame(rng);
                    GestureChannel run = snapshots[size_t(cut)];
                    Pose last = run.pose();
                    run.play(request(b, {adverb(rng), adverb(rng)}, true));
                    float worst = 0;
                    for (int f = 0; f < 45; ++f) {
                        run.update(dt);
                        const Pose &p = run.pose();
                        for (int j = 0; j < p.size(); ++j) {
                            const glm::quat &q = p.rotations[size_t(j)];
                            if (!std::isfinite(q.w) || !unit(q))
                                QFAIL(qPrintable(QString("%1 -> %2 at frame %3: bad rotation")
                                                     .arg(a)
                                                     .arg(b)
                                                     .arg(cut)));
                            worst = std::max(worst, angleBetween(last.rotations[size_t(j)], q));
                        }
                        last = p;
                    }
                    if (worst > bound)
                        QFAIL(qPrintable(
                            QString("%1 -> %2 cut at frame %3: %4 rad in a frame (bound %5)")
                                .arg(QString::fromStdString(ch->verb(a)->name()),
                                     QString::fromStdString(ch->verb(b)->name()))
                                .arg(cut)
                                .arg(worst)
                                .arg(bound)));
                }
        }
    }
};

QTEST_GUILESS_MAIN(TestAnim)
#include "tst_anim.moc"
