// What the transition curve plots and `mpml3d anim transition --metrics` are given by the
// engine: the samples of a transition study per variant, and its metrics (overshoot beyond
// the junction interval, velocity jumps at the junctions) on cases with known answers.

#include "synthetic.h"

#include "anim/channel.h"
#include "anim/transitionmetrics.h"
#include "anim/transitionsamples.h"

#include <QTest>

#include <random>

using namespace mpml3d::anim;
Q_DECLARE_METATYPE(mpml3d::anim::TransitionVariant)

namespace {

/// A character whose gesture "turn" rotates the upper arm about z at `omega` rad/s for
/// 2 s (performing phase 0.5 to 1.5 s): at any cut its angle is omega * t and its
/// velocity omega, exactly.
std::shared_ptr<const Character> turning(float omega)
{
    auto cat = std::make_shared<GestureCatalog>();
    Clip c;
    c.name = "turn";
    c.duration = 2;
    c.phases = {{"preparation", 0, 0.5f}, {"stroke", 0.5f, 1.5f, true}, {"retraction", 1.5f, 2}};
    c.rotations.push_back(
        synthetic::track("upperArm", 2, {0, 0, 1}, [omega](float t) { return omega * t; }));
    cat->clips = {c};
    GestureDefinition g;
    g.name = "turn";
    g.samples = {{"turn", {}, 0}};
    cat->gestures = {g};
    std::string error;
    auto ch = Character::build(synthetic::skeleton(), cat, &error);
    if (!ch) qFatal("%s", error.c_str());
    return ch;
}

/// The largest value of the cubic Bezier (a, b, 0, 0) over [0, 1], where a, b > 0 (the
/// angle of a turn leaving a with control point b towards 0 at rest): at u* = (b - a) /
/// (3b - a) if that lies in (0, 1), else a.
double bezierPeak(double a, double b)
{
    auto f = [&](double u) {
        return (1 - u) * (1 - u) * (1 - u) * a + 3 * (1 - u) * (1 - u) * u * b;
    };
    double best = a;
    if (3 * b - a > 0) {
        const double u = (b - a) / (3 * b - a);
        if (u > 0 && u < 1) best = std::max(best, f(u));
    }
    return best;
}

const ChannelMetrics *find(const std::vector<ChannelMetrics> &m, int joint, bool translation,
                           TransitionVariant v)
{
    for (const ChannelMetrics &x : m)
        if (x.joint == joint && x.translation == translation && x.variant == v) return &x;
    return nullptr;
}

float poseDistance(const Pose &a, const Pose &b)
{
    float worst = 0;
    for (int j = 0; j < a.size(); ++j) {
        const size_t i = size_t(j);
        worst = std::max(worst, angleBetween(a.rotations[i], b.rotations[i]));
        worst = std::max(worst, glm::length(a.translations[i] - b.translations[i]));
    }
    return worst;
}

} // namespace

class TestTransitionCurves : public QObject
{
    Q_OBJECT

private Q_SLOTS:
    void overshootAndJumpsOfATurnIntoRest_data();
    void overshootAndJumpsOfATurnIntoRest();
    void jumpAtTheFarJunction_data();
    void jumpAtTheFarJunction();
    void distanceFromArcIsTheExcessAndTheSidewaysAngle();
    void samplesAreTheStudysMotion_data();
    void samplesAreTheStudysMotion();
    void studyPlaysAsTheChannelPlays_data();
    void studyPlaysAsTheChannelPlays();
    void eulerFilterKeepsCurvesContinuous();
    void metricsTableHasARowPerChannelAndVariant();
};

void TestTransitionCurves::overshootAndJumpsOfATurnIntoRest_data()
{
    QTest::addColumn<float>("omega");
    QTest::addColumn<float>("cut");
    QTest::addColumn<TransitionVariant>("variant");
    for (float omega : {1.0f, 2.5f, -1.5f})
        for (float cut : {0.4f, 0.6f})
            for (TransitionVariant v : {TransitionVariant::C0, TransitionVariant::C1,
                                        TransitionVariant::C1A, TransitionVariant::C1AL})
                QTest::addRow("omega %g cut %g %s", double(omega), double(cut),
                              variantName(v).data())
                    << omega << cut << v;
}

void TestTransitionCurves::overshootAndJumpsOfATurnIntoRest()
{
    // The arm turns away from rest at omega; cut at `cut`, it returns to rest. The band is
    // [0, omega cut]; C0 stays in it and stops dead (jump |omega| at J_S); the C1 variants
    // keep the velocity (no jump) and overshoot by the peak of the Bezier (alpha, alpha +
    // omega d / 3, 0, 0) beyond alpha.
    QFETCH(float, omega);
    QFETCH(float, cut);
    QFETCH(TransitionVariant, variant);
    const auto ch = turning(omega);
    TransitionCase c;
    c.from = ch->verb(0);
    c.cut = cut;
    const TransitionStudy study(ch->skeleton(), ch->restPose(), c);
    MetricsOptions options;
    options.steps = 4000;
    const auto metrics = transitionMetrics(study, std::span(&variant, 1), options);
    const int arm = ch->skeleton().find("upperArm");
    const ChannelMetrics *m = find(metrics, arm, false, variant);
    QVERIFY(m);
    QCOMPARE(metrics.size(), size_t(1)); // nothing else moves
    const double alpha = std::abs(double(omega) * cut);
    const float d = study.transition(variant).duration();
    QCOMPARE(m->duration, d);
    QVERIFY(std::abs(m->gap - alpha) < 1e-4);
    if (variant == TransitionVariant::C0) {
        QVERIFY2(m->overshoot < 1e-4f, qPrintable(QString::number(m->overshoot)));
        QVERIFY(std::abs(m->jumpStart - std::abs(omega)) < 1e-2f);
    } else {
        const double peak = bezierPeak(alpha, alpha + std::abs(double(omega)) * d / 3);
        // Within the engine's slerp approximation (at most 8e-4 rad, see slerpFast).
        QVERIFY2(std::abs(m->overshoot - (peak - alpha)) < 1e-3,
                 qPrintable(QStringLiteral("%1 vs %2").arg(m->overshoot).arg(peak - alpha)));
        QVERIFY(std::abs(m->overshootPercent - (peak - alpha) / alpha * 100) < 0.1 / alpha);
        QVERIFY2(m->jumpStart < 1e-2f, qPrintable(QString::number(m->jumpStart)));
    }
    QVERIFY2(m->jumpEnd < 1e-2f, qPrintable(QString::number(m->jumpEnd)));
    QVERIFY(m->overshootTime >= 0 && m->overshootTime <= d);
}

void TestTransitionCurves::jumpAtTheFarJunction_data()
{
    QTest::addColumn<TransitionVariant>("variant");
    QTest::addColumn<bool>("jumps");
    QTest::newRow("C0") << TransitionVariant::C0 << true;
    QTest::newRow("C1") << TransitionVariant::C1 << false;
    QTest::newRow("C1A") << TransitionVariant::C1A << false;
    QTest::newRow("C1AL") << TransitionVariant::C1AL << false;
    QTest::newRow("C1ALS") << TransitionVariant::C1ALS << false;
}

void TestTransitionCurves::jumpAtTheFarJunction()
{
    // Into the same turn's performing phase, which leaves at omega: C0 arrives at rest
    // speed, so the successor's start is a jump of |omega|; the C1 variants meet it.
    QFETCH(TransitionVariant, variant);
    QFETCH(bool, jumps);
    const float omega = 2;
    const auto ch = turning(omega);
    TransitionCase c;
    c.from = ch->verb(0);
    c.cut = 1.2f;
    c.to = ch->verb(0);
    const TransitionStudy study(ch->skeleton(), ch->restPose(), c);
    const auto metrics = transitionMetrics(study, std::span(&variant, 1));
    const ChannelMetrics *m = find(metrics, ch->skeleton().find("upperArm"), false, variant);
    QVERIFY(m);
    if (jumps) {
        QVERIFY(std::abs(m->jumpStart - omega) < 1e-2f);
        QVERIFY(std::abs(m->jumpEnd - omega) < 1e-2f);
    } else {
        QVERIFY2(m->jumpStart < 2e-2f && m->jumpEnd < 2e-2f,
                 qPrintable(QStringLiteral("%1 %2").arg(m->jumpStart).arg(m->jumpEnd)));
    }
}

void TestTransitionCurves::distanceFromArcIsTheExcessAndTheSidewaysAngle()
{
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(-1, 1);
    auto unit = [&] {
        glm::vec3 v(u(rng), u(rng), u(rng));
        return glm::length(v) < 1e-2f ? glm::vec3(1, 0, 0) : glm::normalize(v);
    };
    for (int i = 0; i < 200; ++i) {
        const glm::quat a = glm::angleAxis(3 * u(rng), unit());
        const glm::vec3 n = unit();
        const float theta = 0.2f + 1.2f * (u(rng) + 1);
        const glm::quat b = a * rotationVector(n * theta);
        // On the arc: 0. Beyond its end by e: e. Beyond its start: e too.
        const float s = (u(rng) + 1) / 2, e = 0.5f * (u(rng) + 1) / 2;
        QVERIFY(distanceFromArc(a * rotationVector(n * (s * theta)), a, b) < 1e-4f);
        QVERIFY(std::abs(distanceFromArc(a * rotationVector(n * (theta + e)), a, b) - e) < 1e-4f);
        QVERIFY(std::abs(distanceFromArc(a * rotationVector(n * -e), a, b) - e) < 1e-4f);
        // Sideways from an inner point by gamma (a tangent orthogonal to the arc): gamma.
        glm::vec3 m = glm::cross(n, unit());
        if (glm::length(m) < 1e-2f) continue;
        m = glm::normalize(m);
        const float gamma = 0.3f * (u(rng) + 1) / 2;
        const glm::quat q = a * rotationVector(n * (0.5f * theta)) * rotationVector(m * gamma);
        QVERIFY2(std::abs(distanceFromArc(q, a, b) - gamma) < 1e-3f,
                 qPrintable(QStringLiteral("%1 vs %2").arg(distanceFromArc(q, a, b)).arg(gamma)));
        // The sign of a quaternion does not matter.
        QVERIFY(std::abs(distanceFromArc(-q, a, -b) - gamma) < 1e-3f);
    }
    QVERIFY(std::abs(distanceFromSegment({0, 1, 0}, {-1, 0, 0}, {1, 0, 0}) - 1) < 1e-6f);
    QVERIFY(std::abs(distanceFromSegment({3, 0, 0}, {-1, 0, 0}, {1, 0, 0}) - 2) < 1e-6f);
}

void TestTransitionCurves::samplesAreTheStudysMotion_data()
{
    QTest::addColumn<TransitionVariant>("variant");
    for (TransitionVariant v : kAllVariants)
        QTest::newRow(variantName(v).data()) << v;
}

void TestTransitionCurves::samplesAreTheStudysMotion()
{
    QFETCH(TransitionVariant, variant);
    const auto ch = synthetic::character();
    TransitionCase c;
    c.from = ch->verb(ch->findGesture("lift"));
    c.fromAdverbs = {0.3f, 0.9f};
    c.cut = 0.5f;
    c.to = ch->verb(ch->findGesture("lift"));
    c.toAdverbs = {1, 0.1f};
    const TransitionStudy study(ch->skeleton(), ch->restPose(), c);
    SampleOptions options;
    options.rate = 120;
    options.before = 0.3f;
    options.after = 0.4f;
    const auto all = sampleTransition(study, std::span(&variant, 1), options);
    QCOMPARE(all.size(), size_t(1));
    const VariantSamples &s = all[0];
    const float d = study.transition(variant).duration();
    QCOMPARE(s.duration, d);
    QCOMPARE(s.times.front(), -0.3f);
    QCOMPARE(s.times[size_t(s.transitionBegin - 1)], 0.0f);
    QCOMPARE(s.times[size_t(s.transitionBegin)], 0.0f);
    QCOMPARE(s.times[size_t(s.successorBegin - 1)], d);
    QCOMPARE(s.times[size_t(s.successorBegin)], d);
    QVERIFY(std::abs(s.times.back() - (d + 0.4f)) < 1e-6f);
    QVERIFY(std::is_sorted(s.times.begin(), s.times.end()));
    // Every sample is the study's pose at its time (the predecessor's piece from the
    // predecessor, the successor's from the successor), as rotations (signs aside).
    Pose p = ch->restPose();
    for (int k = 0; k < s.count(); ++k) {
        const float t = s.times[size_t(k)];
        if (s.piece(k) == 0)
            study.predecessor(t, p);
        else if (s.piece(k) == 2)
            study.successor(study.transition(variant).targetPlays() ? t : t - d, p);
        else
            study.evaluate(variant, t, p);
        for (int j = 0; j < s.joints; ++j) {
            QVERIFY(std::abs(std::abs(glm::dot(s.rotation(j, k), p.rotations[size_t(j)])) - 1) <
                    1e-6f);
            QCOMPARE(s.translation(j, k), p.translations[size_t(j)]);
            if (k > 0) QVERIFY(glm::dot(s.rotation(j, k), s.rotation(j, k - 1)) >= 0);
        }
    }
    // The transition piece is the engine's transition (Bezier variants: evaluate alone).
    if (!study.transition(variant).targetPlays()) {
        for (int k = s.transitionBegin; k < s.successorBegin; ++k) {
            study.transition(variant).evaluate(s.times[size_t(k)], p);
            for (int j = 0; j < s.joints; ++j)
                QVERIFY(angleBetween(s.rotation(j, k), p.rotations[size_t(j)]) < 1e-5f);
        }
    }
    // The curve values: quaternion components are the samples', speeds are >= 0.
    std::vector<float> w, speed;
    const int arm = ch->skeleton().find("upperArm");
    curveValues(s, arm, CurveQuantity::QuatW, ch->restPose().rotations[size_t(arm)], w);
    curveValues(s, arm, CurveQuantity::AngularSpeed, ch->restPose().rotations[size_t(arm)], speed);
    for (int k = 0; k < s.count(); ++k) {
        QCOMPARE(w[size_t(k)], s.rotation(arm, k).w);
        QVERIFY(speed[size_t(k)] >= 0);
    }
}

void TestTransitionCurves::studyPlaysAsTheChannelPlays_data()
{
    samplesAreTheStudysMotion_data();
}

void TestTransitionCurves::studyPlaysAsTheChannelPlays()
{
    // A channel plays lift, and another lift cuts in with `variant`; frame by frame, the
    // channel's motion (without secondary motion) is the study's of the same cut, before,
    // during and after the transition, the baselines playing their gestures as they go.
    QFETCH(TransitionVariant, variant);
    const auto ch = synthetic::character();
    GestureChannel channel(ch);
    channel.setSecondaryEnabled(false);
    const int lift = ch->findGesture("lift");
    GestureRequest first;
    first.gesture = lift;
    first.adverbs = {0.3f, 0.9f};
    const std::uint64_t id = channel.play(first);
    const float dt = 1.0f / 60;
    for (int k = 0; k < 25; ++k)
        channel.update(dt);
    QCOMPARE(channel.state(), GestureChannel::State::Gesture);
    TransitionCase c;
    c.from = ch->verb(lift);
    c.fromAdverbs = first.adverbs;
    c.cut = channel.gestureState(id)->time();
    c.to = ch->verb(lift);
    c.toAdverbs = {1, 0.1f};
    c.settings = channel.settings();
    GestureRequest next;
    next.gesture = lift;
    next.adverbs = c.toAdverbs;
    next.interrupt = true;
    next.variant = variant;
    channel.play(next);
    const TransitionStudy study(ch->skeleton(), ch->restPose(), c);
    Pose p = ch->restPose();
    float t = 0;
    bool transited = false, after = false;
    for (int k = 0; k < 90; ++k) {
        channel.update(dt);
        t += dt;
        transited = transited || channel.state() == GestureChannel::State::Transition;
        after = after || (transited && channel.state() == GestureChannel::State::Gesture);
        study.evaluate(variant, t, p);
        QVERIFY2(
            poseDistance(p, channel.primaryPose()) < 2e-4f,
            qPrintable(
                QStringLiteral("t %1: %2").arg(t).arg(poseDistance(p, channel.primaryPose()))));
        if (k == 0) {
            QVERIFY(channel.transition());
            // The study's transition is the one the channel generated.
            const Transition &played = *channel.transition();
            QCOMPARE(study.transition(variant).duration(), played.duration());
            QCOMPARE(study.transition(variant).rotationCurves().size(),
                     played.rotationCurves().size());
        }
    }
    QVERIFY(transited && after);
}

void TestTransitionCurves::eulerFilterKeepsCurvesContinuous()
{
    // A joint turning through y = 90 degrees (the gimbal) and another through 180 degrees
    // about z: each angle changes smoothly between samples, by at most its speed allows.
    VariantSamples s;
    s.joints = 2;
    const int n = 201;
    for (int k = 0; k < n; ++k)
        s.times.push_back(float(k) / (n - 1));
    s.transitionBegin = 0;
    s.successorBegin = n;
    s.rotations.resize(size_t(2 * n));
    s.translations.resize(size_t(2 * n));
    for (int k = 0; k < n; ++k) {
        const float u = s.times[size_t(k)];
        s.rotations[size_t(k)] = glm::angleAxis(glm::radians(60 + 60 * u), glm::vec3(0, 1, 0)) *
                                 glm::angleAxis(0.3f, glm::vec3(1, 0, 0));
        s.rotations[size_t(n + k)] = glm::angleAxis(glm::radians(150 + 60 * u), glm::vec3(0, 0, 1));
    }
    std::vector<float> values;
    for (int joint = 0; joint < 2; ++joint)
        for (CurveQuantity q :
             {CurveQuantity::EulerX, CurveQuantity::EulerY, CurveQuantity::EulerZ}) {
            curveValues(s, joint, q, glm::quat(1, 0, 0, 0), values);
            for (int k = 1; k < n; ++k)
                QVERIFY2(std::abs(values[size_t(k)] - values[size_t(k - 1)]) < 3,
                         qPrintable(QStringLiteral("joint %1 %2 at %3: %4 -> %5")
                                        .arg(joint)
                                        .arg(int(q))
                                        .arg(k)
                                        .arg(values[size_t(k - 1)])
                                        .arg(values[size_t(k)])));
        }
    // The z turn reads 150 .. 210 degrees, not a jump to -150.
    curveValues(s, 1, CurveQuantity::EulerZ, glm::quat(1, 0, 0, 0), values);
    QVERIFY(std::abs(values.front() - 150) < 1e-2f && std::abs(values.back() - 210) < 1e-2f);
}

void TestTransitionCurves::metricsTableHasARowPerChannelAndVariant()
{
    const auto ch = synthetic::character();
    TransitionCase c;
    c.from = ch->verb(ch->findGesture("lift"));
    c.cut = 0.5f;
    const TransitionStudy study(ch->skeleton(), ch->restPose(), c);
    const auto metrics = transitionMetrics(study, kAllVariants);
    const std::string table = metricsTable(ch->skeleton(), metrics);
    const QStringList lines = QString::fromStdString(table).split(u'\n', Qt::SkipEmptyParts);
    QCOMPARE(lines.size(), qsizetype(metrics.size()) + 1);
    QVERIFY(lines[0].startsWith(QStringLiteral("joint\tchannel\tvariant\td_i(s)")));
    for (qsizetype i = 1; i < lines.size(); ++i)
        QCOMPARE(lines[i].split(u'\t').size(), 10);
    // lift moves the arm, the forearm, the finger and the hips: in every variant.
    for (TransitionVariant v : kAllVariants) {
        for (const char *joint : {"upperArm", "forearm", "finger"})
            QVERIFY(find(metrics, ch->skeleton().find(joint), false, v));
        QVERIFY(find(metrics, ch->skeleton().find("hips"), true, v));
    }
}

QTEST_GUILESS_MAIN(TestTransitionCurves)
#include "tst_transitioncurves.moc"
