// The transition curve plots (issue 20): what is plotted is the engine's motion, the table
// is the engine's metrics, a captured transition is the one that played, the viewport's joint
// selection selects here, the cursor poses the character; exports; screenshots. Under Xvfb.
#include "anim/channel.h"
#include "anim/quat.h"
#include "editor/curves/curvesview.h"
#include "editor/curves/transitioncapture.h"
#include "formats/characterloader.h"
#include "player/playback.h"
#include "player/player.h"
#include "waits.h"
#include "workspace/workspace.h"

#include <QApplication>
#include <QFile>
#include <QPainter>
#include <QSignalSpy>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QTreeWidget>
#include <QtTest>

using namespace mpml3d;
using curves::CurvesView;

namespace {

const QString kMannequin = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");

std::shared_ptr<const formats::LoadedCharacter> mannequin()
{
    auto c = std::make_shared<formats::LoadedCharacter>();
    formats::FormatErrors errors;
    if (!formats::loadCharacter(kMannequin, *c, errors)) qFatal("the mannequin does not load");
    return c;
}

} // namespace

class TestCurves : public QObject
{
    Q_OBJECT

private Q_SLOTS:
    void plottedValuesAreTheEnginesCurves_data();
    void plottedValuesAreTheEnginesCurves();
    void tableIsTheMetricsAndSortsWorstFirst();
    void capturedTransitionIsTheOneThatPlayed();
    void capturesWhatAPlayingAgentPlays();
    void jointSelectionFollowsTheWorkspace();
    void cursorPosesTheCharacter();
    void exportsWhatIsShown();
    void bothDrawingPathsPutCurvesWhereTheirValuesAre_data();
    void bothDrawingPathsPutCurvesWhereTheirValuesAre();
    void screenshots();
};

void TestCurves::plottedValuesAreTheEnginesCurves_data()
{
    QTest::addColumn<int>("layout");
    QTest::newRow("overlay") << int(CurvesView::Layout::Overlay);
    QTest::newRow("stacked") << int(CurvesView::Layout::Stacked);
}

void TestCurves::plottedValuesAreTheEnginesCurves()
{
    // Every plotted quaternion component of the transition piece is the engine's
    // Transition, generated here from the gestures' own configurations at the cut; before
    // the cut the predecessor, after the transition the successor.
    QFETCH(int, layout);
    const auto ch = mannequin();
    CurvesView view(nullptr);
    view.setCharacter(QStringLiteral("ken"), ch);
    view.setPlotLayout(CurvesView::Layout(layout));
    view.setCase(QStringLiteral("beat"), QStringLiteral("amplitude=0.8"), 0.55,
                 QStringLiteral("point"));
    view.selectJoints({QStringLiteral("forearm_R"), QStringLiteral("hand_R")});
    const anim::Character &c = *ch->character;
    anim::GestureState from(c.verb(c.findGesture("beat")), c.restPose()),
        to(c.verb(c.findGesture("point")), c.restPose());
    std::vector<float> adverbs;
    for (const anim::AdverbDimension &a : from.verb().definition().adverbs)
        adverbs.push_back(a.name == "amplitude" ? 0.8f : a.defaultValue);
    from.setAdverbs(adverbs);
    from.seek(0.55f);
    to.seekKey(to.verb().performBeginKey());
    const anim::Configuration start = from.configuration(true), end = to.configuration(false);
    const auto &series = view.plot()->content().series;
    QCOMPARE(series.size(), size_t(2 * 4 * 7)); // joints x components x variants
    anim::Pose p = c.restPose();
    int checked = 0;
    for (const curves::PlotSeries &s : series) {
        const auto v = anim::TransitionVariant(s.variant);
        anim::TransitionSettings settings;
        settings.variant = v;
        const anim::Transition tr = anim::Transition::generate(c.skeleton(), start, end, settings);
        const std::vector<float> &t = *s.times;
        QCOMPARE(t.size(), s.values.size());
        const int comp = s.quantity - int(anim::CurveQuantity::QuatW);
        for (size_t k = 0; k < t.size(); ++k) {
            glm::quat q;
            if (t[k] < 0 || (k + 1 < t.size() && t[k] == 0 && t[k + 1] == 0)) {
                from.evaluateAt(0.55f + t[k], p);
                q = p.rotations[size_t(s.joint)];
            } else if (t[k] <= tr.duration() && !tr.targetPlays() &&
                       !(k > 0 && t[k - 1] == tr.duration())) {
                tr.evaluate(t[k], p);
                q = p.rotations[size_t(s.joint)];
            } else {
                continue; // the baselines and the successor: tst_transitioncurves
            }
            // Signs follow the curve: compare with the sign that continues it.
            const float sign =
                glm::dot(q, view.samples()[size_t(s.variant)].rotation(s.joint, int(k))) < 0 ? -1.0f
                                                                                             : 1.0f;
            const float expected = sign * (comp == 0   ? q.w
                                           : comp == 1 ? q.x
                                           : comp == 2 ? q.y
                                                       : q.z);
            QVERIFY2(std::abs(s.values[k] - expected) < 1e-5f,
                     qPrintable(QStringLiteral("%1 at %2: %3 vs %4")
                                    .arg(s.name)
                                    .arg(t[k])
                                    .arg(s.values[k])
                                    .arg(expected)));
            ++checked;
        }
    }
    QVERIFY(checked > 1000);
}

void TestCurves::tableIsTheMetricsAndSortsWorstFirst()
{
    CurvesView view(nullptr);
    view.setCharacter(QStringLiteral("ken"), mannequin());
    view.setCase(QStringLiteral("wave"), {}, 1.0, QStringLiteral("rest"));
    QTableWidget *t = view.table();
    QCOMPARE(t->rowCount(), int(view.metrics().size()));
    QVERIFY(t->rowCount() > 7);
    view.sortByWorst();
    float worst = 0;
    for (const anim::ChannelMetrics &m : view.metrics())
        worst = std::max(worst, m.overshoot * (m.translation ? 1000.0f : float(180 / M_PI)));
    QVERIFY(std::abs(t->item(0, 6)->data(Qt::DisplayRole).toDouble() - worst) < 1e-3);
    for (int r = 1; r < t->rowCount(); ++r)
        QVERIFY(t->item(r, 6)->data(Qt::DisplayRole).toDouble() <=
                t->item(r - 1, 6)->data(Qt::DisplayRole).toDouble());
    // A click on a row plots its joint.
    const QString joint = t->item(0, 0)->text();
    Q_EMIT t->cellClicked(0, 0);
    QCOMPARE(view.selectedJoints(), QStringList{joint});
}

void TestCurves::capturedTransitionIsTheOneThatPlayed()
{
    // A channel plays beat, point cuts in; the transition event the player would send is
    // captured, and the view's study of it moves as the channel moved, frame by frame.
    for (anim::TransitionVariant variant :
         {anim::TransitionVariant::C1AL, anim::TransitionVariant::C0,
          anim::TransitionVariant::Inertialization}) {
        const auto ch = mannequin();
        const anim::Character &c = *ch->character;
        CurvesView view(nullptr);
        view.setCharacter(QStringLiteral("ken"), ch);
        anim::GestureChannel channel(ch->character);
        channel.setSecondaryEnabled(false);
        anim::GestureRequest beat;
        beat.gesture = c.findGesture("beat");
        const std::uint64_t first = channel.play(beat);
        player::GestureEvent began;
        began.entity = QStringLiteral("ken");
        began.gesture = QStringLiteral("beat");
        began.id = first;
        view.capture()->gesture(began);
        const float dt = 1.0f / 60;
        for (int k = 0; k < 40; ++k)
            channel.update(dt);
        const float cut = channel.gestureState(first)->time();
        anim::GestureRequest point;
        point.gesture = c.findGesture("point");
        point.interrupt = true;
        point.variant = variant;
        const std::uint64_t second = channel.play(point);
        std::vector<anim::ChannelEvent> events;
        channel.update(dt, &events);
        const bool began2 = std::any_of(events.begin(), events.end(), [](const auto &e) {
            return e.type == anim::ChannelEvent::TransitionBegan;
        });
        QVERIFY(began2 && channel.transition());
        player::TransitionEvent e;
        e.entity = QStringLiteral("ken");
        e.from = QStringLiteral("beat");
        e.to = QStringLiteral("point");
        e.fromId = first;
        e.toId = second;
        e.variant = variant;
        e.transition = channel.transition();
        view.capture()->transition(e);
        QCOMPARE(view.capture()->of(QStringLiteral("ken")).size(), size_t(1));
        QVERIFY(view.showCaptured(0));
        const anim::TransitionStudy *study = view.study();
        QVERIFY(study);
        QVERIFY2(std::abs(study->transitionCase().cut - cut) < 2e-3f,
                 qPrintable(QStringLiteral("%1 vs %2").arg(study->transitionCase().cut).arg(cut)));
        const anim::Transition &played = study->transition(variant);
        QCOMPARE(played.duration(), channel.transition()->duration());
        QCOMPARE(played.rotationCurves().size(), channel.transition()->rotationCurves().size());
        anim::Pose p = c.restPose();
        float t = dt;
        for (int k = 0; k < 40 && channel.state() == anim::GestureChannel::State::Transition; ++k) {
            study->evaluate(variant, t, p);
            float worst = 0;
            for (int j = 0; j < p.size(); ++j)
                worst =
                    std::max(worst, anim::angleBetween(p.rotations[size_t(j)],
                                                       channel.primaryPose().rotations[size_t(j)]));
            QVERIFY2(worst < 2e-3f, qPrintable(QStringLiteral("%1 at %2: %3")
                                                   .arg(anim::variantName(variant).data())
                                                   .arg(t)
                                                   .arg(worst)));
            channel.update(dt);
            t += dt;
        }
    }
}

void TestCurves::capturesWhatAPlayingAgentPlays()
{
    // A run of the museum guide: the view takes the agent's character when the run loads,
    // and the transitions it plays arrive through the workspace's playback; the one kept is
    // the one running on the body, and the view's study of it poses the body as it is.
    QTemporaryDir dir;
    studio::Workspace ws(dir.filePath(QStringLiteral("recovery")));
    CurvesView view(&ws);
    QString error;
    studio::ScriptDocument *doc =
        ws.open(QStringLiteral(MPML3D_SOURCE_DIR "/examples/museum-guide.mpml3d"), &error);
    QVERIFY2(doc, qPrintable(error));
    ws.setFront(doc);
    QTRY_VERIFY_WITH_TIMEOUT(doc->validationCurrent(), test::kEventTimeoutMs);
    const auto played = ws.play(doc);
    QVERIFY2(played.started || played.pending, qPrintable(played.message));
    QTRY_VERIFY_WITH_TIMEOUT(ws.playback()->loaded(), test::kEventTimeoutMs);
    ws.playback()->pause();
    QCOMPARE(view.entity(), QStringLiteral("guide"));
    player::Player *p = ws.playback()->player();
    for (int i = 0; i < 60 * 20 && view.capture()->of(QStringLiteral("guide")).empty(); ++i)
        ws.playback()->advance(1.0 / 60);
    const auto &kept = view.capture()->of(QStringLiteral("guide"));
    QVERIFY(!kept.empty());
    const anim::GestureChannel *body = p->body(QStringLiteral("guide"));
    QVERIFY(body && body->transition());
    const anim::Transition &running = *body->transition();
    const curves::CapturedTransition &c = kept.back();
    QCOMPARE(c.transition.variant(), running.variant());
    QCOMPARE(c.transition.duration(), running.duration());
    QCOMPARE(c.transition.rotationCurves().size(), running.rotationCurves().size());
    for (size_t i = 0; i < running.rotationCurves().size(); ++i)
        for (int k = 0; k < 4; ++k)
            QCOMPARE(c.transition.rotationCurves()[i].b[k], running.rotationCurves()[i].b[k]);
    QVERIFY(view.showCaptured(int(kept.size()) - 1));
    anim::Pose pose = view.study()->rest();
    view.study()->evaluate(running.variant(), body->transitionTime(), pose);
    for (int j = 0; j < pose.size(); ++j)
        QVERIFY(anim::angleBetween(pose.rotations[size_t(j)],
                                   body->primaryPose().rotations[size_t(j)]) < 1e-4f);
    ws.stop();
}

void TestCurves::jointSelectionFollowsTheWorkspace()
{
    QTemporaryDir dir;
    studio::Workspace ws(dir.path());
    CurvesView view(&ws);
    view.setCharacter(QStringLiteral("ken"), mannequin());
    view.setCase(QStringLiteral("beat"), {}, 0.5, QStringLiteral("rest"));
    ws.selectJoint(QStringLiteral("ken"), QStringLiteral("hand_L"));
    QCOMPARE(view.selectedJoints(), QStringList{QStringLiteral("hand_L")});
    // Another agent's joint does not select here.
    ws.selectJoint(QStringLiteral("yuki"), QStringLiteral("head"));
    QCOMPARE(view.selectedJoints(), QStringList{QStringLiteral("hand_L")});
    // Selecting in the tree selects in the workspace (so in the viewport).
    QTreeWidgetItem *head =
        view.jointTree()
            ->findItems(QStringLiteral("head"), Qt::MatchExactly | Qt::MatchRecursive)
            .first();
    view.jointTree()->setCurrentItem(head);
    QCOMPARE(ws.selection().entity, QStringLiteral("ken"));
    QCOMPARE(ws.selection().joint, QStringLiteral("head"));
    // Search hides what does not match (but keeps the ancestors of what does).
    view.setJointFilter(QStringLiteral("thumb"));
    QVERIFY(head->isHidden());
    QTreeWidgetItem *thumb =
        view.jointTree()
            ->findItems(QStringLiteral("thumb1_L"), Qt::MatchExactly | Qt::MatchRecursive)
            .first();
    QVERIFY(!thumb->isHidden() && !thumb->parent()->isHidden());
}

void TestCurves::cursorPosesTheCharacter()
{
    CurvesView view(nullptr);
    view.setCharacter(QStringLiteral("ken"), mannequin());
    view.setCase(QStringLiteral("beat"), {}, 0.5, QStringLiteral("point"));
    QSignalSpy posed(&view, &CurvesView::poseAt);
    view.setTime(0.2f);
    QCOMPARE(posed.size(), 1);
    QCOMPARE(posed.first().at(0).toString(), QStringLiteral("ken"));
    const auto pose = posed.first().at(1).value<anim::Pose>();
    anim::Pose expected = view.study()->rest();
    view.study()->evaluate(anim::TransitionVariant::C0, 0.2f, expected);
    for (int j = 0; j < pose.size(); ++j)
        QVERIFY(anim::angleBetween(pose.rotations[size_t(j)], expected.rotations[size_t(j)]) <
                1e-6f);
    QCOMPARE(view.plot()->cursorTime(), 0.2f);
}

void TestCurves::exportsWhatIsShown()
{
    CurvesView view(nullptr);
    view.resize(900, 600);
    view.setCharacter(QStringLiteral("ken"), mannequin());
    view.setCase(QStringLiteral("beat"), {}, 0.5, QStringLiteral("point"));
    view.selectJoints({QStringLiteral("hand_R")});
    view.setShow(CurvesView::Show::AngleFromRest);
    QTemporaryDir dir;
    const QString csv = dir.filePath(QStringLiteral("c.csv")),
                  png = dir.filePath(QStringLiteral("c.png"));
    QVERIFY(view.exportCsv(csv));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QList<QByteArray> lines = f.readAll().trimmed().split('\n');
    QCOMPARE(lines.first(), QByteArray("variant,joint,quantity,t,value"));
    size_t expected = 0;
    for (const curves::PlotSeries &s : view.plot()->content().series)
        expected += s.values.size();
    QCOMPARE(size_t(lines.size() - 1), expected);
    const curves::PlotSeries &s0 = view.plot()->content().series.front();
    const QList<QByteArray> row = lines[1].split(',');
    QCOMPARE(row[1], QByteArray("hand_R"));
    QVERIFY(std::abs(row[4].toFloat() - s0.values[0]) < 1e-4f);
    QVERIFY(view.exportPng(png));
    QImage image(png);
    QVERIFY(!image.isNull() && image.width() >= view.plot()->width());
}

void TestCurves::bothDrawingPathsPutCurvesWhereTheirValuesAre_data()
{
    // A light plot draws antialiased polylines, a heavy one (many samples) by pixel columns.
    QTest::addColumn<int>("series");
    QTest::addColumn<int>("samples");
    QTest::newRow("light") << 3 << 200;
    QTest::newRow("heavy") << 60 << 3000;
}

void TestCurves::bothDrawingPathsPutCurvesWhereTheirValuesAre()
{
    QFETCH(int, series);
    QFETCH(int, samples);
    curves::PlotContent content;
    auto times = std::make_shared<std::vector<float>>();
    for (int k = 0; k < samples; ++k)
        times->push_back(float(k) / float(samples - 1));
    for (int i = 0; i < series; ++i) {
        curves::PlotSeries s;
        s.color = QColor::fromHsv(i * 360 / series, 255, 220);
        s.times = times;
        // A ramp up to t = 0.5, then flat at i: both a slope and a level to find.
        for (float t : *times)
            s.values.push_back(float(i) * std::min(1.0f, 2 * t));
        content.series.push_back(std::move(s));
    }
    curves::CurvePlot plot;
    plot.resize(800, 600);
    plot.setContent(content);
    plot.frameAll();
    QImage image(plot.size(), QImage::Format_ARGB32_Premultiplied);
    {
        QPainter p(&image);
        plot.render(p, plot.rect());
    }
    for (int i = 0; i < series; ++i) {
        const QColor want = plot.content().series[size_t(i)].color;
        for (float t : {0.25f, 0.75f}) {
            const QPointF at = plot.toScreen(0, t, float(i) * std::min(1.0f, 2 * t), plot.rect());
            // The curve's colour within a pixel of where its value maps.
            bool found = false;
            for (int dy = -1; dy <= 1 && !found; ++dy)
                for (int dx = -1; dx <= 1 && !found; ++dx) {
                    const QColor c = image.pixelColor(at.toPoint() + QPoint(dx, dy));
                    auto distance = [](const QColor &a, const QColor &b) {
                        return std::abs(a.red() - b.red()) + std::abs(a.green() - b.green()) +
                               std::abs(a.blue() - b.blue());
                    };
                    // Antialiasing blends the line with the background.
                    found = distance(c, want) < distance(c, plot.palette().base().color()) &&
                            distance(c, want) < 260;
                }
            QVERIFY2(found || (t < 0.5f && i > 0 && series > 10), // ramps cross near the start
                     qPrintable(QStringLiteral("series %1 at t %2 (%3, %4): %5 wanted %6")
                                    .arg(i)
                                    .arg(t)
                                    .arg(at.x())
                                    .arg(at.y())
                                    .arg(image.pixelColor(at.toPoint()).name(), want.name())));
        }
    }
}

void TestCurves::screenshots()
{
    // Saved for a look (MPML3D_SCREENSHOTS names the folder), at two sizes.
    const QString folder = qEnvironmentVariable("MPML3D_SCREENSHOTS");
    if (folder.isEmpty()) QSKIP("MPML3D_SCREENSHOTS is not set");
    CurvesView view(nullptr);
    view.setCharacter(QStringLiteral("ken"), mannequin());
    view.setCase(QStringLiteral("wave"), {}, 1.1, QStringLiteral("rest"));
    view.selectJoints({QStringLiteral("forearm_R")});
    for (QSize size : {QSize(1024, 768), QSize(1600, 1000)}) {
        view.resize(size);
        view.show();
        QVERIFY(QTest::qWaitForWindowExposed(&view));
        view.plot()->frameAll();
        for (auto [layout, name] : {std::pair{CurvesView::Layout::Overlay, "overlay"},
                                    std::pair{CurvesView::Layout::Normalised, "normalised"}}) {
            view.setPlotLayout(layout);
            view.setShow(CurvesView::Show::AngleFromRest);
            view.plot()->frameAll();
            view.grab().save(QStringLiteral("%1/curves-%2-%3x%4.png")
                                 .arg(folder, name)
                                 .arg(size.width())
                                 .arg(size.height()));
        }
        view.selectJoints({QStringLiteral("forearm_R"), QStringLiteral("hand_R")});
        view.setPlotLayout(CurvesView::Layout::Stacked);
        view.setShow(CurvesView::Show::Quaternion);
        view.plot()->frameSelection();
        view.grab().save(QStringLiteral("%1/curves-stacked-%2x%3.png")
                             .arg(folder)
                             .arg(size.width())
                             .arg(size.height()));
        view.selectJoints({QStringLiteral("forearm_R")});
    }
}

QTEST_MAIN(TestCurves)
#include "tst_curves.moc"
