// The adverb-space view of a gestures file (issue 19): the weights it shows are the engine's,
// a drag is one undo step that undo takes back byte for byte, typed coordinates and text
// edits move the points, drags stay inside the ranges. Under Xvfb.
#include "anim/channel.h"
#include "anim/verb.h"
#include "catalogfixture.h"
#include "documents/catalogdocument.h"
#include "editor/adverbs/adverbplot.h"
#include "editor/adverbs/bindings.h"
#include "editor/adverbs/catalogpane.h"
#include "editor/adverbs/gesturepreview.h"
#include "editor/adverbs/weightbars.h"
#include "editor/mainwindow.h"
#include "editor/problemspane.h"
#include "editor/scripteditor.h"
#include "formats/nativeformats.h"
#include "player/clock.h"
#include "player/playback.h"
#include "viewport/viewportwidget.h"
#include "waits.h"
#include "workspace/workspace.h"

#include <QApplication>
#include <QCheckBox>
#include <QDir>
#include <QDirIterator>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QListWidget>
#include <QSettings>
#include <QSlider>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableWidget>
#include <QTemporaryDir>
#include <QUndoStack>
#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::editor;
using mpml3d::test::bytesOf;
using mpml3d::test::CatalogFixture;
using mpml3d::test::kWait;
using studio::CatalogDocument;
using studio::Workspace;

namespace {

/// The engine's weights for a gesture of the gestures file at `path` (the clips loaded, the
/// verb built as a player builds it).
std::vector<float> engineWeights(const anim::GestureCatalog &loaded, int gesture,
                                 const std::vector<float> &adverbs)
{
    std::string error;
    const auto verb = anim::Verb::build(loaded, gesture, &error);
    if (!verb) qWarning("%s", error.c_str());
    std::vector<float> w;
    if (verb) verb->weights(adverbs, w);
    return w;
}

QPoint pixel(QPointF p)
{
    return p.toPoint();
}

} // namespace

class TestAdverbs : public QObject
{
    Q_OBJECT

private Q_SLOTS:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear();
    }

    void theFrontGesturesFileIsShownWithItsGestures()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        QCOMPARE(f.pane->gestureList()->count(), int(f.catalog->catalog().gestures.size()));
        QCOMPARE(f.pane->gestureList()->item(1)->text(), QStringLiteral("beat"));
        // A script in front: no catalog, and the pane says so.
        QSignalSpy shown(f.pane.get(), &CatalogPane::catalogShown);
        f.ws->setFront(f.ws->newScript());
        QCOMPARE(f.pane->catalog(), nullptr);
        QCOMPARE(shown.size(), 1);
        QCOMPARE(shown.front().at(0).toBool(), false);
        f.ws->setFront(f.document);
        QCOMPARE(f.pane->catalog(), f.catalog);
    }

    void theWeightsShownAreTheEnginesAtEveryProbe_data()
    {
        QTest::addColumn<QString>("gesture");
        QTest::addColumn<std::vector<float>>("probe");
        QTest::newRow("beat, the default") << "beat" << std::vector<float>{0.5f, 0.5f};
        QTest::newRow("beat, near a corner") << "beat" << std::vector<float>{0.1f, 0.85f};
        QTest::newRow("beat, on a sample") << "beat" << std::vector<float>{1, 0};
        QTest::newRow("beat, off the range (clamped)") << "beat" << std::vector<float>{-3, 7};
        QTest::newRow("point, six samples") << "point" << std::vector<float>{0.3f, 0.62f};
        QTest::newRow("point, on an edge") << "point" << std::vector<float>{0.75f, 1};
        QTest::newRow("invite, a line") << "invite" << std::vector<float>{0.3f};
        QTest::newRow("reach, three adverbs") << "reach" << std::vector<float>{0.2f, 1.3f, 0.4f};
        QTest::newRow("reach, other units") << "reach" << std::vector<float>{0.9f, 0.1f, -0.7f};
    }
    void theWeightsShownAreTheEnginesAtEveryProbe()
    {
        QFETCH(QString, gesture);
        QFETCH(std::vector<float>, probe);
        CatalogFixture f;
        QVERIFY(f.ok);
        anim::GestureCatalog loaded;
        formats::FormatErrors errors;
        QVERIFY(formats::readCatalog(f.path, loaded, errors));
        const int g = f.find(gesture.toUtf8().constData());
        QVERIFY(g >= 0);
        f.pane->selectGesture(g);
        AdverbPlot *plot = f.pane->plot();
        plot->setProbe(probe);
        const std::vector<float> engine = engineWeights(loaded, g, probe);
        QCOMPARE(int(engine.size()), int(loaded.gestures[size_t(g)].samples.size()));
        QCOMPARE(f.pane->weightBars()->weights(), engine);
        QCOMPARE(f.pane->weightBars()->labels().size(), qsizetype(engine.size()));
        // Hovering shows the engine's weights under the pointer.
        const QPointF at = plot->plotRect().topLeft() + QPointF(plot->plotRect().width() * 0.37,
                                                                plot->plotRect().height() * 0.71);
        // (From elsewhere first: a pointer that does not move sends no event.)
        QTest::mouseMove(plot, pixel(at) + QPoint(7, 5));
        QTest::mouseMove(plot, pixel(at));
        // The first move's event may still be on its way: wait for the second one's.
        QTRY_VERIFY_WITH_TIMEOUT(!plot->hoverWeights().empty() &&
                                     plot->hoverValues() == plot->valuesAt(pixel(at)),
                                 kWait);
        QCOMPARE(plot->hoverWeights(), engineWeights(loaded, g, plot->valuesAt(pixel(at))));
    }

    void aDragIsOneUndoStepAndUndoRestoresTheTextByteForByte()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int beat = f.find("beat");
        f.pane->selectGesture(beat);
        AdverbPlot *plot = f.pane->plot();
        QUndoStack *undo = f.document->undoStack();
        const int steps = undo->index();
        const QRect r = plot->plotRect();
        const QPoint from = pixel(plot->samplePoint(1)); // at (0, 1)
        QTest::mousePress(plot, Qt::LeftButton, {}, from);
        for (int i = 1; i <= 10; ++i)
            QTest::mouseMove(plot,
                             from + QPoint(r.width() * 3 * i / 100, r.height() * 2 * i / 100));
        QTest::mouseRelease(plot, Qt::LeftButton, {},
                            from + QPoint(r.width() * 3 / 10, r.height() / 5));
        QCOMPARE(undo->index(), steps + 1);
        const std::vector<float> &moved = f.sample(beat, 1).position;
        QVERIFY2(std::abs(moved[0] - 0.3f) < 0.02f && std::abs(moved[1] - 0.8f) < 0.02f,
                 qPrintable(QStringLiteral("%1 %2").arg(moved[0]).arg(moved[1])));
        QVERIFY(f.document->text().toUtf8() != f.original);
        QVERIFY(f.document->text().contains(
            QStringLiteral("beat_slow_large.anim.xml\" position=\"0.")));
        // The point follows the document.
        QVERIFY((plot->samplePoint(1) - plot->samplePoint(1)).isNull());
        QVERIFY(std::abs(plot->samplePoint(1).x() - (r.left() + 0.3 * r.width())) < 3);
        undo->undo();
        QCOMPARE(f.document->text().toUtf8(), f.original);
        QCOMPARE(f.sample(beat, 1).position, (std::vector<float>{0, 1}));
        QCOMPARE(undo->index(), steps);
        // A second drag is a step of its own; a click without a move is none.
        undo->redo();
        QTest::mouseClick(plot, Qt::LeftButton, {}, pixel(plot->samplePoint(2)));
        QCOMPARE(undo->index(), steps + 1);
        QCOMPARE(f.pane->selectedSample(), 2);
        QCOMPARE(f.ws->selection().gestureSample, 2);
        const QPoint s2 = pixel(plot->samplePoint(2));
        QTest::mousePress(plot, Qt::LeftButton, {}, s2);
        QTest::mouseMove(plot, s2 + QPoint(-20, -20));
        QTest::mouseMove(plot, s2 + QPoint(-40, -40));
        QTest::mouseRelease(plot, Qt::LeftButton, {}, s2 + QPoint(-40, -40));
        QCOMPARE(undo->index(), steps + 2);
        undo->undo();
        undo->undo();
        QCOMPARE(f.document->text().toUtf8(), f.original);
    }

    void aDragOutOfTheRangeIsClampedToIt_data()
    {
        QTest::addColumn<QPoint>("direction");
        QTest::addColumn<std::vector<float>>("expected");
        QTest::newRow("up and left") << QPoint(-1, -1) << std::vector<float>{0, 2};
        QTest::newRow("down and right") << QPoint(1, 1) << std::vector<float>{1, 0};
        QTest::newRow("far right") << QPoint(1, 0) << std::vector<float>{1, 1};
    }
    void aDragOutOfTheRangeIsClampedToIt()
    {
        QFETCH(QPoint, direction);
        QFETCH(std::vector<float>, expected);
        CatalogFixture f;
        QVERIFY(f.ok);
        const int reach = f.find("reach"); // amplitude in [0, 2]: the clamp is in its units
        f.pane->selectGesture(reach);
        AdverbPlot *plot = f.pane->plot();
        QCOMPARE(plot->yAxis(), 1);
        // From the middle of the plot (a sample moved there first by typing).
        QVERIFY2(f.pane->setCoordinate(0, 0, 0.5), qPrintable(f.pane->lastMessage()));
        QVERIFY2(f.pane->setCoordinate(0, 1, 0.5), qPrintable(f.pane->lastMessage()));
        QVERIFY2(f.pane->setCoordinate(0, 1, 1.0), qPrintable(f.pane->lastMessage()));
        const int steps = f.document->undoStack()->index();
        const QPoint from = pixel(plot->samplePoint(0));
        QTest::mousePress(plot, Qt::LeftButton, {}, from);
        const QPoint far = from + direction * 2000;
        QTest::mouseMove(plot, from + direction * 30);
        QTest::mouseMove(plot, far);
        QTest::mouseRelease(plot, Qt::LeftButton, {}, far);
        std::vector<float> at = f.sample(reach, 0).position;
        at.resize(2); // the third adverb stays
        QCOMPARE(at, expected);
        QCOMPARE(f.sample(reach, 0).position[2], -1.0f);
        QCOMPARE(f.document->undoStack()->index(), steps + 1);
    }

    void typingCoordinatesMovesTheSample()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int beat = f.find("beat");
        f.pane->selectGesture(beat);
        QTableWidget *table = f.pane->sampleTable();
        QCOMPARE(table->rowCount(), 4);
        QCOMPARE(table->horizontalHeaderItem(1)->text(), QStringLiteral("speed"));
        const QPointF before = f.pane->plot()->samplePoint(2);
        table->item(2, 2)->setText(QStringLiteral("0.4")); // amplitude of the fast small one
        QCOMPARE(f.sample(beat, 2).position, (std::vector<float>{1, 0.4f}));
        QVERIFY(f.document->text().contains(
            QStringLiteral("beat_fast_small.anim.xml\" position=\"1 0.4\"")));
        const QPointF after = f.pane->plot()->samplePoint(2);
        QCOMPARE(after.x(), before.x());
        QVERIFY(after.y() < before.y() - 0.3 * f.pane->plot()->plotRect().height());
        // Out of the range or not a number: refused, said, and the table shows the value.
        QSignalSpy said(f.pane.get(), &CatalogPane::message);
        table->item(2, 1)->setText(QStringLiteral("1.5"));
        QCOMPARE(f.sample(beat, 2).position, (std::vector<float>{1, 0.4f}));
        QCOMPARE(table->item(2, 1)->text(), QStringLiteral("1"));
        QCOMPARE(said.size(), 1);
        table->item(2, 1)->setText(QStringLiteral("fast"));
        QCOMPARE(said.size(), 2);
        QVERIFY(said.back().at(0).toString().contains(QStringLiteral("not a number")));
        QCOMPARE(table->item(2, 1)->text(), QStringLiteral("1"));
    }

    void aTextEditMovesThePoint()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int beat = f.find("beat");
        f.pane->selectGesture(beat);
        AdverbPlot *plot = f.pane->plot();
        const QString needle = QStringLiteral("beat_fast_large.anim.xml\" position=\"1 1\"");
        const qsizetype at = f.document->text().indexOf(needle);
        QVERIFY(at > 0);
        f.document->replace(at + needle.size() - 4, 3, QStringLiteral("0.5 0.25"));
        QCOMPARE(f.sample(beat, 3).position, (std::vector<float>{0.5f, 0.25f}));
        const QRectF r = plot->plotRect();
        QCOMPARE(plot->samplePoint(3),
                 QPointF(r.left() + 0.5 * r.width(), r.bottom() - 0.25 * r.height()));
        QCOMPARE(f.pane->sampleTable()->item(3, 1)->text(), QStringLiteral("0.5"));
        // A text that does not read: the pane says why and keeps what it last read.
        f.document->replace(at, 0, QStringLiteral("<"));
        QVERIFY(!f.catalog->isValid());
        QCOMPARE(f.sample(beat, 3).position, (std::vector<float>{0.5f, 0.25f}));
        f.document->undoStack()->undo();
        QVERIFY(f.catalog->isValid());
    }

    void aTextEditThatRemovesTheGestureShownLeavesAGestureShown()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int last = int(f.catalog->catalog().gestures.size()) - 1;
        f.pane->selectGesture(last); // reach
        f.pane->selectSample(1);
        const QString text = f.document->text();
        const qsizetype from = text.indexOf(QStringLiteral("    <Gesture name=\"reach\""));
        const qsizetype to = text.indexOf(QStringLiteral("</Gesture>"), from) + 11;
        QVERIFY(from > 0);
        f.document->replace(from, to - from, QString());
        QVERIFY(f.catalog->isValid());
        QCOMPARE(f.pane->gesture(), last - 1);
        QCOMPARE(f.pane->gestureList()->count(), last);
        QCOMPARE(f.pane->gestureList()->currentRow(), last - 1);
        QCOMPARE(f.pane->weightBars()->weights().size(),
                 f.catalog->catalog().gestures[size_t(last - 1)].samples.size());
        f.document->undoStack()->undo();
        QCOMPARE(f.pane->gestureList()->count(), last + 1);
    }

    void snapPutsADragOnTheGrid()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int point = f.find("point");
        f.pane->selectGesture(point);
        AdverbPlot *plot = f.pane->plot();
        f.pane->snapBox()->setChecked(true);
        QVERIFY(plot->snap());
        const QRect r = plot->plotRect();
        const QPoint from = pixel(plot->samplePoint(2)); // (0.5, 0)
        const QPoint to = from + QPoint(int(r.width() * 0.137), -int(r.height() * 0.333));
        QTest::mousePress(plot, Qt::LeftButton, {}, from);
        QTest::mouseMove(plot, to);
        QTest::mouseRelease(plot, Qt::LeftButton, {}, to);
        const std::vector<float> &p = f.sample(point, 2).position;
        QVERIFY2(std::abs(p[0] - 0.6f) < 1e-6f && std::abs(p[1] - 0.3f) < 1e-6f,
                 qPrintable(QStringLiteral("%1 %2").arg(p[0]).arg(p[1])));
    }

    void samplesAreAddedDuplicatedAndRemovedAsStepsOfTheHistory()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int invite = f.find("invite");
        f.pane->selectGesture(invite);
        QCOMPARE(f.pane->plot()->yAxis(), -1); // one adverb: a line
        QUndoStack *undo = f.document->undoStack();
        const int steps = undo->index();
        f.pane->plot()->setProbe({0.5f});
        const QString anim =
            QFileInfo(f.path).absolutePath() + QStringLiteral("/animations/shrug_small.anim.xml");
        QVERIFY2(f.pane->addSampleFrom(anim), qPrintable(f.pane->lastMessage()));
        QCOMPARE(undo->index(), steps + 1);
        QCOMPARE(f.catalog->catalog().gestures[size_t(invite)].samples.size(), size_t(3));
        QCOMPARE(f.sample(invite, 2).animation, std::string("animations/shrug_small.anim.xml"));
        QCOMPARE(f.sample(invite, 2).position, std::vector<float>{0.5f});
        QCOMPARE(f.pane->selectedSample(), 2);
        // Its phases are read from the file.
        QTRY_VERIFY_WITH_TIMEOUT(f.catalog->samplePhases(invite, 2), kWait);
        QVERIFY(f.pane->phaseTable()->columnCount() > 1);
        // A copy a grid step beside it (the probe's place is taken).
        QVERIFY2(f.pane->duplicateSample(2), qPrintable(f.pane->lastMessage()));
        QCOMPARE(undo->index(), steps + 2);
        QCOMPARE(f.sample(invite, 3).animation, f.sample(invite, 2).animation);
        QCOMPARE(f.sample(invite, 3).position, std::vector<float>{0.6f});
        QVERIFY(f.pane->removeSample(0));
        QCOMPARE(undo->index(), steps + 3);
        QCOMPARE(f.catalog->catalog().gestures[size_t(invite)].samples.size(), size_t(3));
        // Leave one out: a row per sample.
        QCOMPARE(f.pane->leaveOneOutTable()->rowCount(), 3);
        while (undo->index() > steps)
            undo->undo();
        QCOMPARE(f.document->text().toUtf8(), f.original);
    }

    void aSampleFromAnotherFormatIsImportedOnTheWay()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int nod = f.find("nod");
        f.pane->selectGesture(nod);
        f.pane->plot()->setProbe({0.5f});
        const QString bvh = f.dir.filePath(QStringLiteral("Nod Deep.bvh"));
        QFile file(bvh);
        QVERIFY(file.open(QIODevice::WriteOnly));
        file.write("HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition "
                   "Zposition Zrotation Yrotation Xrotation\n  JOINT Spine\n  {\n    OFFSET 0 10 "
                   "0\n    CHANNELS 3 Zrotation Yrotation Xrotation\n    End Site\n    {\n      "
                   "OFFSET 0 5 0\n    }\n  }\n}\nMOTION\nFrames: 2\nFrame Time: 0.04\n0 0 0 0 0 0 "
                   "0 0 0\n1 2 3 4 5 6 7 8 9\n");
        file.close();
        QVERIFY2(f.pane->addSampleFrom(bvh), qPrintable(f.pane->lastMessage()));
        const std::string name = f.sample(nod, 2).animation;
        QVERIFY2(QString::fromStdString(name).startsWith(QStringLiteral("animations/")) &&
                     QString::fromStdString(name).endsWith(QStringLiteral(".anim.xml")),
                 name.c_str());
        anim::Clip clip;
        formats::FormatErrors errors;
        QVERIFY(formats::readAnimation(
            QFileInfo(f.path).dir().filePath(QString::fromStdString(name)), clip, errors));
        QCOMPARE(clip.duration, 0.04f);
        // A file the importer refuses: said with the file's name, nothing added.
        const QString broken = f.dir.filePath(QStringLiteral("broken.bvh"));
        QFile b(broken);
        QVERIFY(b.open(QIODevice::WriteOnly));
        b.write("HIERARCHY\nROOT Hips\n{\n");
        b.close();
        const int steps = f.document->undoStack()->index();
        QVERIFY(!f.pane->addSampleFrom(broken));
        QVERIFY2(f.pane->lastMessage().contains(QStringLiteral("broken.bvh")),
                 qPrintable(f.pane->lastMessage()));
        QCOMPARE(f.document->undoStack()->index(), steps);
    }

    void moreThanTwoAdverbsShowASliceThroughTheProbe()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int reach = f.find("reach");
        f.pane->selectGesture(reach);
        auto *pin = f.pane->findChild<QDoubleSpinBox *>();
        QVERIFY(pin);
        QVERIFY(pin->isVisible());
        QCOMPARE(pin->minimum(), -1.0);
        f.pane->plot()->grab(); // draws the field
        const QImage before = f.pane->plot()->field();
        QVERIFY(!before.isNull());
        pin->setValue(0.9);
        QCOMPARE(f.pane->plot()->probe()[2], 0.9f);
        f.pane->plot()->grab();
        QVERIFY(f.pane->plot()->field() != before);
        // The other axes: height against speed, amplitude pinned.
        f.pane->plot()->setAxes(0, 2);
        QCOMPARE(f.pane->plot()->yAxis(), 2);
    }

    void theFieldShowsEachSamplesRegionInItsColour()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        const int point = f.find("point");
        const AdverbSpace space(f.catalog->catalog().gestures[size_t(point)]);
        const QSize size(120, 90);
        const QImage field = regionField(space, FieldSlice{0, 1, {0, 0}}, size, sampleColours());
        QCOMPARE(field.size(), size);
        // Every pixel has the hue of the sample the engine weights most there, and the
        // larger that weight, the stronger the colour.
        std::vector<float> w;
        for (int y = 0; y < size.height(); y += 7)
            for (int x = 0; x < size.width(); x += 7) {
                const float at[2] = {(float(x) + 0.5f) / float(size.width()),
                                     1.0f - (float(y) + 0.5f) / float(size.height())};
                space.weightsAt(at, w);
                const int best = int(std::max_element(w.begin(), w.end()) - w.begin());
                if (w[size_t(best)] < 0.3f) continue; // near a tie the hue is too pale to tell
                const QColor shown = field.pixelColor(x, y);
                const QColor expected = QColor::fromRgb(sampleColours()[size_t(best)]);
                const int hueOff = std::abs(shown.hsvHue() - expected.hsvHue()) % 360;
                QVERIFY2(std::min(hueOff, 360 - hueOff) <= 6,
                         qPrintable(QStringLiteral("at %1,%2: sample %3").arg(x).arg(y).arg(best)));
            }
        const QColor nearSample = field.pixelColor(1, size.height() - 2); // by point_left_low
        const QColor between = field.pixelColor(size.width() / 4, size.height() / 2);
        QVERIFY(nearSample.hsvSaturation() > between.hsvSaturation());
        // A coarse field (a drag's) is the same picture in blocks.
        const QImage coarse =
            regionField(space, FieldSlice{0, 1, {0, 0}}, size, sampleColours(), 3);
        QCOMPARE(coarse.size(), size);
        QCOMPARE(coarse.pixel(0, 0), coarse.pixel(2, 2));
    }

    void theProbeFollowsTheAdverbsTheEnginePlaysTheSelectedAgentWith()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        // Two agents of the copied mannequin beat on and on, each with its speed bound to its
        // own arousal; another gesture's binding and one of another character do not count.
        const QString scriptPath = f.dir.filePath(QStringLiteral("bound.mpml3d"));
        {
            QFile script(scriptPath);
            QVERIFY(script.open(QIODevice::WriteOnly));
            script.write(R"(<MPML3D version="1.0">
  <Head>
    <Entities>
      <Entity type="human" name="yuki" resourcePath="mannequin">
        <StateParameter name="arousal" type="float" value="0.9"/>
        <StateParameter name="reach" type="float" value="0.3"/>
        <AdverbBinding parameter="arousal" gesture="BEAT" adverb="speed"/>
        <AdverbBinding parameter="reach" gesture="point" adverb="height"/>
      </Entity>
      <Entity type="human" name="ken" resourcePath="mannequin">
        <Property name="position">1 0 0</Property>
        <StateParameter name="arousal" type="float" value="0.2"/>
        <AdverbBinding parameter="arousal" gesture="beat" adverb="speed"/>
      </Entity>
    </Entities>
  </Head>
  <Body startImmediately="t">
    <Task name="t">
      <Parallel>
        <Action>yuki.gesture("beat", repeat=true, amplitude=0.8)</Action>
        <Action>ken.gesture("beat", repeat=true)</Action>
      </Parallel>
    </Task>
  </Body>
</MPML3D>
)");
        }
        QString error;
        studio::ScriptDocument *script = f.ws->open(scriptPath, &error);
        QVERIFY2(script, qPrintable(error));
        QTRY_VERIFY_WITH_TIMEOUT(script->lastCheck() && script->checkOfCurrentText(), kWait);
        QCOMPARE(f.ws->front(), f.document);
        const int beat = f.find("beat");
        f.pane->selectGesture(beat);
        // The bindings that drive the beat: both agents' arousal, where they are written.
        QCOMPARE(int(f.pane->bindings().size()), 2);
        const GestureBinding &yuki = f.pane->bindings()[0];
        QCOMPARE(yuki.entity, QStringLiteral("yuki"));
        QCOMPARE(yuki.parameter, QStringLiteral("arousal"));
        QCOMPARE(yuki.adverb, QStringLiteral("speed"));
        QCOMPARE(yuki.adverbIndex, 0);
        QCOMPARE(yuki.line, 7);
        QCOMPARE(f.pane->bindings()[1].entity, QStringLiteral("ken"));
        QCOMPARE(f.pane->bindingTable()->rowCount(), 2);
        QCOMPARE(f.pane->bindingTable()->item(0, 3)->text(), QStringLiteral("bound.mpml3d:7"));
        // The point's binding shows with the point.
        f.pane->selectGesture(f.find("point"));
        QCOMPARE(int(f.pane->bindings().size()), 1);
        QCOMPARE(f.pane->bindings()[0].adverb, QStringLiteral("height"));
        f.pane->selectGesture(beat);

        // Played on a clock that moves only when told.
        player::VirtualClock clock;
        player::Playback *playback = f.ws->playback();
        playback->setClock(&clock);
        const auto started = f.ws->play(script);
        QVERIFY(started.started || started.pending);
        QTRY_VERIFY_WITH_TIMEOUT(playback->loaded(), kWait);
        // The engine's adverbs of the beat performing on an agent now.
        auto engine = [&](const QString &agent) {
            const anim::GestureChannel *body = playback->player()->body(agent);
            const anim::GestureState *s = body ? body->gestureState(body->current()) : nullptr;
            return s ? s->adverbs() : std::vector<float>{};
        };
        auto engineWeights = [&](const QString &agent) {
            const anim::GestureChannel *body = playback->player()->body(agent);
            const anim::GestureState *s = body ? body->gestureState(body->current()) : nullptr;
            return s ? s->weights() : std::vector<float>{};
        };
        auto injectArousal = [&](const QString &agent, double value) {
            player::InputEvent e;
            e.entity = agent;
            e.state = QStringLiteral("arousal");
            e.value.type = player::InputValue::Type::Number;
            e.value.number = value;
            playback->player()->inject(e);
            clock.advance(0.1);
        };
        // No agent selected: the first that performs the beat is followed.
        for (int i = 0; i < 20 && !f.pane->liveAdverbs()->live(); ++i)
            clock.advance(0.1);
        QVERIFY(f.pane->liveAdverbs()->live());
        const QString first = f.pane->liveAdverbs()->entity();
        QVERIFY(first == u"yuki" || first == u"ken");
        QCOMPARE(f.pane->plot()->probe(), engine(first));

        // The selected agent is followed; a change of its bound parameter (simulated input)
        // moves the probe to the values the engine took up, the weights shown with it.
        f.ws->selectJoint(QStringLiteral("yuki"));
        QCOMPARE(f.pane->liveAdverbs()->entity(), QStringLiteral("yuki"));
        QCOMPARE(f.pane->plot()->probe(), engine(QStringLiteral("yuki")));
        QCOMPARE(f.pane->plot()->probe(), (std::vector<float>{0.9f, 0.8f}));
        injectArousal(QStringLiteral("yuki"), 0.35);
        QCOMPARE(engine(QStringLiteral("yuki"))[0], 0.35f);
        QCOMPARE(f.pane->plot()->probe(), engine(QStringLiteral("yuki")));
        QCOMPARE(f.pane->weightBars()->weights(), engineWeights(QStringLiteral("yuki")));
        // Out of the adverb's range: the engine clamps, and so does the probe.
        injectArousal(QStringLiteral("yuki"), 4.0);
        QCOMPARE(engine(QStringLiteral("yuki"))[0], 1.0f);
        QCOMPARE(f.pane->plot()->probe(), engine(QStringLiteral("yuki")));
        // Another agent's change leaves the probe where it is.
        const std::vector<float> before = f.pane->plot()->probe();
        injectArousal(QStringLiteral("ken"), 0.6);
        QCOMPARE(f.pane->plot()->probe(), before);
        // Selecting ken follows his beat.
        f.ws->selectJoint(QStringLiteral("ken"));
        QCOMPARE(f.pane->plot()->probe(), engine(QStringLiteral("ken")));
        QCOMPARE(f.pane->plot()->probe()[0], 0.6f);
        injectArousal(QStringLiteral("ken"), 0.15);
        QCOMPARE(f.pane->plot()->probe(), engine(QStringLiteral("ken")));
        QCOMPARE(f.pane->weightBars()->weights(), engineWeights(QStringLiteral("ken")));

        // Stopped: the probe stays where it was and follows nothing any more.
        f.ws->stop();
        QVERIFY(!f.pane->liveAdverbs()->live());
        QCOMPARE(f.pane->plot()->probe()[0], 0.15f);
        playback->setClock(nullptr);
    }

    void screenshots()
    {
        CatalogFixture f;
        QVERIFY(f.ok);
        f.pane->selectGesture(f.find("point"));
        f.pane->plot()->setProbe({0.3f, 0.7f});
        f.pane->selectSample(3);
        QCoreApplication::sendPostedEvents(); // the layout for the six bars
        f.pane->grab().save(QStringLiteral(MPML3D_BUILD_DIR "/adverbs-pane.png"));
        f.pane->selectGesture(f.find("invite"));
        QCoreApplication::sendPostedEvents();
        f.pane->grab().save(QStringLiteral(MPML3D_BUILD_DIR "/adverbs-line.png"));

        MainWindow w(f.dir.filePath(QStringLiteral("r")));
        w.resize(1024, 768);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.open(f.path));
        auto *dock = w.findChild<QDockWidget *>(QStringLiteral("adverbs"));
        QVERIFY(dock);
        QTRY_VERIFY_WITH_TIMEOUT(dock->isVisible(), kWait);
        auto *pane = w.findChild<CatalogPane *>();
        QVERIFY(pane->catalog());
        pane->selectGesture(pane->catalog()->catalog().find("beat"));
        QCoreApplication::sendPostedEvents();
        w.grab().save(QStringLiteral(MPML3D_BUILD_DIR "/adverbs-window-1024x768.png"));
        QVERIFY(pane->plot()->plotRect().width() > 150);
        // F5 on the gestures file previews the gesture shown; the file gets no error for it.
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w));
        QTest::keyClick(w.windowHandle(), Qt::Key_F5);
        QTRY_VERIFY_WITH_TIMEOUT(pane->preview()->active(), kWait);
        QVERIFY(w.statusBar()->currentMessage().contains(QStringLiteral("Previewing beat")));
        QCOMPARE(w.problems()->count(), 0);
        pane->scrubber()->setValue(450);
        QCoreApplication::sendPostedEvents();
        QTRY_COMPARE_WITH_TIMEOUT(int(w.viewport()->scene().characters.size()), 1, kWait);
        w.viewport()->grabFramebuffer().save(
            QStringLiteral(MPML3D_BUILD_DIR "/adverbs-preview-viewport.png"));
        w.grab().save(QStringLiteral(MPML3D_BUILD_DIR "/adverbs-preview-1024x768.png"));
        QVERIFY(!w.playback()->loaded());
    }
};

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    TestAdverbs t;
    return QTest::qExec(&t, argc, argv);
}
#include "tst_adverbs.moc"
