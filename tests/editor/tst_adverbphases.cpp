// The phases of a gesture's samples in the adverb-space pane (issue 19, item 5): on one time
// axis with the engine's blended keytimes, a dragged boundary is one undo step that undo takes
// back byte for byte, typed times and flags, the live check of unsaved phase edits and the
// reload prompt that names the animation file. And the preview (items 1, 3): F5 on a gestures
// file plays the gesture on its character in the viewport, in the engine's pose for the
// probe, held with the scrubber or looping, following the probe as it is dragged. Under Xvfb.
#include "anim/character.h"
#include "anim/verb.h"
#include "catalogfixture.h"
#include "documents/catalogdocument.h"
#include "documents/xmlspans.h"
#include "editor/adverbs/adverbplot.h"
#include "editor/adverbs/catalogpane.h"
#include "editor/adverbs/gesturepreview.h"
#include "editor/adverbs/phasetimeline.h"
#include "editor/mainwindow.h"
#include "editor/problemspane.h"
#include "formats/nativeformats.h"
#include "formats/resourcecache.h"
#include "player/playback.h"
#include "viewport/viewportwidget.h"

#include <QApplication>
#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QMessageBox>
#include <QSaveFile>
#include <QSettings>
#include <QSlider>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolButton>
#include <QUndoStack>
#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::editor;
using mpml3d::test::bytesOf;
using mpml3d::test::CatalogFixture;
using mpml3d::test::kWait;

namespace {

const QString kSlowSmall = QStringLiteral("animations/beat_slow_small.anim.xml");

/// Shows the page of the pane's tabs that holds `w`.
void showPageOf(QWidget *w)
{
    for (QWidget *p = w; p; p = p->parentWidget())
        if (auto *tabs = qobject_cast<QTabWidget *>(
                p->parentWidget() ? p->parentWidget()->parentWidget() : nullptr)) {
            tabs->setCurrentWidget(p);
            return;
        }
}

bool hasCode(const studio::Document *d, const QString &code)
{
    const auto check = d->lastCheck();
    if (!check) return false;
    for (const Diagnostic &x : check->result.diagnostics)
        if (x.code == code) return true;
    return false;
}

/// The skinning matrices of the character in the engine's pose of `gesture` for `probe` at
/// blended time `t`: the gesture's verb as the character loads it, performed by the engine.
std::vector<glm::mat4> enginePose(const formats::LoadedCharacter &loaded, const char *gesture,
                                  const std::vector<float> &probe, double t)
{
    const anim::Character &ch = *loaded.character;
    anim::GestureState state(ch.verb(ch.findGesture(gesture)), ch.restPose());
    state.setAdverbs(probe);
    state.seek(float(t));
    anim::Pose pose = ch.restPose();
    state.evaluate(pose);
    std::vector<glm::mat4> joints, skinning;
    anim::localToModel(ch.skeleton(), pose, joints);
    anim::skinningMatrices(joints, ch.inverseBind(), skinning);
    return skinning;
}

} // namespace

class TestAdverbPhases : public QObject
{
    Q_OBJECT

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
    }

    void theSamplesPhasesShareOneAxisWithTheEnginesBlendedKeytimes_data()
    {
        QTest::addColumn<QString>("gesture");
        QTest::addColumn<std::vector<float>>("probe");
        QTest::newRow("beat, the default") << "beat" << std::vector<float>{0.5f, 0.5f};
        QTest::newRow("beat, a corner") << "beat" << std::vector<float>{1, 0};
        QTest::newRow("point") << "point" << std::vector<float>{0.2f, 0.7f};
        QTest::newRow("invite, a line") << "invite" << std::vector<float>{0.8f};
        QTest::newRow("reach, three adverbs") << "reach" << std::vector<float>{0.2f, 1.3f, 0.4f};
    }
    void theSamplesPhasesShareOneAxisWithTheEnginesBlendedKeytimes()
    {
        QFETCH(QString, gesture);
        QFETCH(std::vector<float>, probe);
        CatalogFixture f;
        QVERIFY(f.ok);
        const int g = f.find(gesture.toUtf8().constData());
        f.pane->selectGesture(g);
        f.pane->plot()->setProbe(probe);
        PhaseTimeline *timeline = f.pane->phaseTimeline();
        const auto &samples = f.catalog->catalog().gestures[size_t(g)].samples;
        QCOMPARE(timeline->sampleCount(), int(samples.size()));
        // Each row is its sample's animation file as the catalog document reads it, at the
        // same scale: a later time is further right, on every row alike.
        for (int s = 0; s < timeline->sampleCount(); ++s) {
            const auto *phases = f.catalog->samplePhases(g, s);
            QVERIFY(phases);
            QCOMPARE(timeline->phases(s).size(), phases->size());
            for (size_t k = 0; k < phases->size(); ++k) {
                QCOMPARE(timeline->phases(s)[k].begin, (*phases)[k].begin);
                QCOMPARE(timeline->phases(s)[k].end, (*phases)[k].end);
                QCOMPARE(timeline->boundaryPoint(s, int(k), true).x(),
                         timeline->xOf(double((*phases)[k].end)));
            }
        }
        QCOMPARE(timeline->xOf(0.5), timeline->xOf(0.5));
        QVERIFY(timeline->xOf(0.6) > timeline->xOf(0.5));
        // The blended row: the keytimes the engine performs at the probe (eq. 5.2).
        anim::GestureCatalog loaded;
        formats::FormatErrors errors;
        QVERIFY(formats::readCatalog(f.path, loaded, errors));
        std::string error;
        const auto verb = anim::Verb::build(loaded, g, &error);
        QVERIFY2(verb, error.c_str());
        anim::GestureState state(verb, anim::Pose{});
        state.setAdverbs(probe);
        QCOMPARE(int(timeline->blendedKeytimes().size()), verb->keytimeCount());
        for (int k = 0; k < verb->keytimeCount(); ++k)
            QCOMPARE(timeline->blendedKeytimes()[size_t(k)], state.keytime(k));
    }

    void aDraggedBoundaryIsOneUndoStepThatMovesBothPhasesThatMeetThere()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        f.pane->selectGesture(f.find("beat"));
        PhaseTimeline *timeline = f.pane->phaseTimeline();
        showPageOf(timeline);
        QTRY_VERIFY_WITH_TIMEOUT(timeline->isVisible() && timeline->width() > 200, kWait);
        QCoreApplication::sendPostedEvents();
        f.pane->grab().save(QStringLiteral(MPML3D_BUILD_DIR "/adverbs-phases.png"));
        const QString file = f.catalog->animationPath(kSlowSmall);
        const QByteArray onDisk = bytesOf(file);
        QCOMPARE(f.catalog->animationText(kSlowSmall).toUtf8(), onDisk);
        QUndoStack *undo = f.catalog->undoStack();
        const int steps = undo->index();
        // The end of the preparation (0.56 s) is the begin of the stroke: dragged right.
        const QPoint from = timeline->boundaryPoint(0, 0, true).toPoint();
        const QPoint to = from + QPoint(40, 0);
        QTest::mousePress(timeline, Qt::LeftButton, {}, from);
        for (int i = 1; i <= 8; ++i)
            QTest::mouseMove(timeline, from + QPoint(5 * i, 0));
        // Nothing is edited while it moves.
        QCOMPARE(undo->index(), steps);
        QTest::mouseRelease(timeline, Qt::LeftButton, {}, to);
        QCOMPARE(undo->index(), steps + 1);
        const float expected = float(std::round(timeline->timeAt(to.x()) * 1000.0) / 1000.0);
        QVERIFY(expected > 0.56f && expected < 1.0f);
        const auto *phases = f.catalog->samplePhases(f.find("beat"), 0);
        QCOMPARE((*phases)[0].end, expected);
        QCOMPARE((*phases)[1].begin, expected);
        QCOMPARE((*phases)[1].end, 1.00999999f); // the stroke's end stays
        // Only the two attributes changed, written as the shortest number that reads back;
        // the file waits for the save, and the gestures file's tab says so.
        const QString written = studio::formatNumber(expected);
        QCOMPARE(f.catalog->animationText(kSlowSmall),
                 QString::fromUtf8(onDisk).replace(QStringLiteral("\"0.560000002\""),
                                                   u'"' + written + u'"'));
        QCOMPARE(bytesOf(file), onDisk);
        QVERIFY(f.document->hasUnsavedChanges());
        // Undo takes it back byte for byte.
        undo->undo();
        QCOMPARE(f.catalog->animationText(kSlowSmall).toUtf8(), onDisk);
        QCOMPARE((*f.catalog->samplePhases(f.find("beat"), 0))[0].end, 0.560000002f);
        // Dragged far beyond the stroke: it stops at the stroke's end.
        QTest::mousePress(timeline, Qt::LeftButton, {}, from);
        QTest::mouseMove(timeline, from + QPoint(300, 0));
        QTest::mouseRelease(timeline, Qt::LeftButton, {}, from + QPoint(600, 0));
        QCOMPARE(undo->index(), steps + 1);
        QCOMPARE((*f.catalog->samplePhases(f.find("beat"), 0))[0].end, 1.00999999f);
        undo->undo();
        QCOMPARE(f.catalog->animationText(kSlowSmall).toUtf8(), onDisk);
        // A click without a move edits nothing; it selects.
        QTest::mouseClick(timeline, Qt::LeftButton, {}, from);
        QCOMPARE(undo->index(), steps);
        QCOMPARE(timeline->selectedSample(), 0);
    }

    void typedTimesAndFlagsAreStepsOfTheHistory()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int beat = f.find("beat");
        f.pane->selectGesture(beat);
        PhaseTimeline *timeline = f.pane->phaseTimeline();
        showPageOf(timeline);
        QTRY_VERIFY_WITH_TIMEOUT(timeline->isVisible() && timeline->width() > 200, kWait);
        const QByteArray onDisk = bytesOf(f.catalog->animationPath(kSlowSmall));
        QUndoStack *undo = f.catalog->undoStack();
        const int steps = undo->index();
        // A click on the stroke of the first sample: its times and flags to type.
        const QPointF stroke(
            (timeline->boundaryPoint(0, 1, false).x() + timeline->boundaryPoint(0, 1, true).x()) /
                2,
            timeline->boundaryPoint(0, 1, false).y());
        QTest::mouseClick(timeline, Qt::LeftButton, {}, stroke.toPoint());
        QCOMPARE(timeline->selectedPhase(), 1);
        QVERIFY(f.pane->phaseEndBox()->isEnabled());
        QCOMPARE(f.pane->phaseEndBox()->value(), 1.01);
        QVERIFY(f.pane->performingBox()->isChecked());
        QVERIFY(!f.pane->vitalBox()->isChecked());
        // The end typed: the stroke's end and the retraction's begin, one step.
        f.pane->phaseEndBox()->setValue(1.2);
        QCOMPARE(undo->index(), steps + 1);
        const auto *phases = f.catalog->samplePhases(beat, 0);
        QCOMPARE((*phases)[1].end, 1.2f);
        QCOMPARE((*phases)[2].begin, 1.2f);
        // Vital: one step, written as the writer writes it.
        f.pane->vitalBox()->click();
        QCOMPARE(undo->index(), steps + 2);
        QVERIFY((*f.catalog->samplePhases(beat, 0))[1].vital);
        QVERIFY(f.catalog->animationText(kSlowSmall)
                    .contains(QStringLiteral("end=\"1.2\" performing=\"true\" vital=\"true\"/>")));
        f.pane->vitalHoldBox()->click();
        QVERIFY((*f.catalog->samplePhases(beat, 0))[1].vitalHold);
        f.pane->performingBox()->click();
        QVERIFY(!(*f.catalog->samplePhases(beat, 0))[1].performing);
        QCOMPARE(undo->index(), steps + 4);
        // A time beyond the neighbours is refused with the range, and nothing is pushed.
        QSignalSpy said(f.pane.get(), &CatalogPane::message);
        f.pane->phaseEndBox()->setValue(1.9);
        QCOMPARE(undo->index(), steps + 4);
        QCOMPARE(said.size(), 1);
        QVERIFY(said.front().at(0).toString().contains(QStringLiteral("1.67")));
        QCOMPARE(f.pane->phaseEndBox()->value(), 1.2); // what the file says
        while (undo->index() > steps)
            undo->undo();
        QCOMPARE(f.catalog->animationText(kSlowSmall).toUtf8(), onDisk);
    }

    void theLiveCheckSeesUnsavedPhaseEdits()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int beat = f.find("beat");
        f.pane->selectGesture(beat);
        QTRY_VERIFY_WITH_TIMEOUT(f.document->lastCheck() && f.document->checkCurrent(), kWait);
        QVERIFY(!hasCode(f.document, QStringLiteral("catalog-phase-names")));
        // One sample's stroke renamed, not saved: the check of the gestures file says that its
        // phases are named differently from the other samples'.
        anim::Phase renamed = (*f.catalog->samplePhases(beat, 0))[1];
        renamed.name = "hit";
        QVERIFY(f.catalog->setPhase(kSlowSmall, 1, renamed));
        QCOMPARE(bytesOf(f.catalog->animationPath(kSlowSmall)),
                 f.catalog->animationText(kSlowSmall).toUtf8().replace("\"hit\"", "\"stroke\""));
        QTRY_VERIFY_WITH_TIMEOUT(hasCode(f.document, QStringLiteral("catalog-phase-names")), kWait);
        // Undone: the problem goes with it.
        f.catalog->undoStack()->undo();
        QTRY_VERIFY_WITH_TIMEOUT(f.document->checkCurrent() &&
                                     !hasCode(f.document, QStringLiteral("catalog-phase-names")),
                                 kWait);
    }

    void theReloadPromptNamesTheAnimationFileThatChanged()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        MainWindow w(f.dir.filePath(QStringLiteral("r")));
        w.resize(1024, 768);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.open(f.path));
        auto *pane = w.findChild<CatalogPane *>();
        QTRY_VERIFY_WITH_TIMEOUT(pane->catalog(), kWait);
        studio::CatalogDocument *catalog = pane->catalog();
        const int beat = catalog->catalog().find("beat");
        pane->selectGesture(beat);
        QVERIFY(catalog->setPhaseFlags(kSlowSmall, 0, false, true, false)); // unsaved
        // Another program writes the animation file: the prompt names it.
        QString asked;
        QTimer poll;
        connect(&poll, &QTimer::timeout, &w, [&] {
            if (auto *box = qobject_cast<QMessageBox *>(QApplication::activeModalWidget())) {
                asked = box->text();
                for (QAbstractButton *b : box->buttons())
                    if (b->text().contains(QStringLiteral("Keep"))) b->click();
            }
        });
        poll.start(20);
        const QString file = catalog->animationPath(kSlowSmall);
        QByteArray other = bytesOf(file);
        other.replace("name=\"preparation\"", "name=\"prep\"");
        QSaveFile out(file);
        QVERIFY(out.open(QIODevice::WriteOnly));
        out.write(other);
        QVERIFY(out.commit());
        QTRY_VERIFY_WITH_TIMEOUT(!asked.isEmpty(), kWait);
        QVERIFY2(asked.contains(file), qPrintable(asked));
        QVERIFY2(asked.contains(QStringLiteral("gestures.xml")), qPrintable(asked));
        QVERIFY(!asked.startsWith(f.path));
        // Kept: the edit here stays.
        QVERIFY((*catalog->phases(kSlowSmall))[0].vital);
    }

    void f5PreviewsTheGestureForTheProbeInTheViewport()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        MainWindow w(f.dir.filePath(QStringLiteral("r")));
        w.resize(1024, 768);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.open(f.path));
        auto *pane = w.findChild<CatalogPane *>();
        QTRY_VERIFY_WITH_TIMEOUT(pane->catalog(), kWait);
        pane->selectGesture(pane->catalog()->catalog().find("beat"));
        pane->plot()->setProbe({0.2f, 0.9f});
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        QTest::keyClick(w.windowHandle(), Qt::Key_F5);
        QTRY_VERIFY_WITH_TIMEOUT(pane->preview()->active(), kWait);
        QVERIFY(pane->previewButton()->isChecked());
        QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("Previewing beat")),
                 qPrintable(w.statusBar()->currentMessage()));
        QVERIFY(!w.playback()->loaded()); // no script, no run
        QCOMPARE(w.problems()->count(), 0);
        formats::FormatErrors errors;
        const auto loaded = w.workspace()->resourceCache()->character(f.path, errors);
        QVERIFY(loaded);
        // Held with the scrubber: the viewport's character is in the engine's pose there.
        pane->scrubber()->setValue(400);
        QVERIFY(!pane->loopBox()->isChecked());
        GesturePreview *preview = pane->preview();
        const double duration = double(preview->state()->duration());
        QCOMPARE(preview->duration(), duration);
        QCOMPARE(preview->time(), duration * 0.4);
        auto shown = [&] {
            const auto &characters = w.viewport()->scene().characters;
            return characters.size() == 1 ? characters.front().skinning : std::vector<glm::mat4>{};
        };
        QVERIFY(shown() == enginePose(*loaded, "beat", {0.2f, 0.9f}, preview->time()));
        QVERIFY(shown() != enginePose(*loaded, "beat", {0.8f, 0.1f}, preview->time()));
        // The probe dragged: every step of the drag shows the pose for the probe there.
        AdverbPlot *plot = pane->plot();
        const QPoint from = plot->probePoint().toPoint();
        QTest::mousePress(plot, Qt::LeftButton, {}, from);
        for (int i = 1; i <= 5; ++i) {
            QTest::mouseMove(plot, from + QPoint(12 * i, 9 * i));
            QTRY_VERIFY_WITH_TIMEOUT(plot->probe() == plot->valuesAt(from + QPoint(12 * i, 9 * i)),
                                     kWait);
            QVERIFY(shown() == enginePose(*loaded, "beat", plot->probe(), preview->time()));
        }
        QTest::mouseRelease(plot, Qt::LeftButton, {}, from + QPoint(60, 45));
        QVERIFY(plot->probe() != (std::vector<float>{0.2f, 0.9f}));
        // An unsaved move of a sample shows at once: the pose is that of the moved gesture.
        const std::vector<glm::mat4> before = shown();
        QVERIFY(pane->catalog()->moveSample(pane->gesture(), 0, {0.3f, 0.4f}));
        QVERIFY(shown() != before);
        pane->catalog()->undoStack()->undo();
        QVERIFY(shown() == before);
        // Looping: the time moves on by itself, the pose with it.
        pane->loopBox()->setChecked(true);
        const double held = preview->time();
        QTRY_VERIFY_WITH_TIMEOUT(preview->time() != held && shown() != before, kWait);
        // Another tab in front: the preview ends and the viewport shows that tab's scene.
        w.newDocument();
        QTRY_VERIFY_WITH_TIMEOUT(!preview->active(), kWait);
        QVERIFY(w.viewport()->scene().characters.empty());
    }
};

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    TestAdverbPhases t;
    return QTest::qExec(&t, argc, argv);
}
#include "tst_adverbphases.moc"
