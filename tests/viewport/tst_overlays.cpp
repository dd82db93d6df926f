// Overlays, selection, the script's camera, culling and golden frames: under Xvfb with
// Mesa's software OpenGL.
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"
#include "viewport/playerscene.h"
#include "viewport/selection.h"
#include "viewport/viewportwidget.h"
#include "waits.h"

#include <QApplication>
#include <QImage>
#include <QMouseEvent>
#include <QPainter>
#include <QTemporaryDir>
#include <QtTest>

#include <cmath>

using namespace mpml3d;

namespace {

std::shared_ptr<const Document> load(const QString &text)
{
    const ResourceLocator resources;
    const CheckResult r = checkText(text, QStringLiteral("t.mpml3d"), &resources);
    if (hasErrors(r.diagnostics)) {
        qWarning("%s",
                 qPrintable(formatDiagnosticsText(QStringLiteral("t.mpml3d"), r.diagnostics)));
        return nullptr;
    }
    return r.document;
}

/// Two agents facing each other a little, and a lamp; `head` goes into the Head.
QString twoAgents(const QString &actions, const QString &head = {})
{
    return QStringLiteral(
               "<MPML3D version=\"1.0\"><Head>%2<Entities>"
               "<Entity type=\"human\" name=\"yuki\" resourcePath=\"mannequin\">"
               "<Property name=\"position\">-0.6 0 0</Property>"
               "<Property name=\"rotation\">25</Property></Entity>"
               "<Entity type=\"human\" name=\"ken\" resourcePath=\"mannequin\">"
               "<Property name=\"position\">0.6 0 0</Property>"
               "<Property name=\"rotation\">-25</Property></Entity>"
               "<Entity type=\"object\" name=\"lamp\">"
               "<Property name=\"position\">0 0.4 -0.8</Property></Entity>"
               "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\"><Parallel>%1"
               "</Parallel></Task></Body></MPML3D>")
        .arg(actions, head);
}

void stepFor(player::Player &p, double seconds)
{
    const double until = p.time() + seconds;
    while (p.time() < until - 1e-9)
        p.step();
}

/// Pixels that differ between two images inside `area`.
int changed(const QImage &a, const QImage &b, const QRect &area)
{
    int n = 0;
    for (int y = area.top(); y <= area.bottom(); ++y)
        for (int x = area.left(); x <= area.right(); ++x)
            n += a.pixel(x, y) != b.pixel(x, y);
    return n;
}

QImage withOverlays(QImage frame, const viewport::PlayerScene &scene, const viewport::Camera &c,
                    const viewport::OverlayOptions &o, const viewport::JointRef &selected = {})
{
    QPainter p(&frame);
    viewport::paintOverlays(p, scene.agents, scene.objects, c, frame.size(), o, selected);
    return frame;
}

viewport::OverlayOptions only(bool viewport::OverlayOptions::*field)
{
    viewport::OverlayOptions o{false, false, false, false, false};
    o.*field = true;
    return o;
}

} // namespace

class TestOverlays : public QObject
{
    Q_OBJECT

private slots:
    void overlaysShowWhatTheAgentsDo();
    void parseOverlayLists();
    void clickSelectsAJointAndFFramesTheAgent();
    void theScriptsCameraIsTheInitialView();
    void charactersOutsideTheViewAreCulled();
    void framesMatchTheGoldenImages_data();
    void framesMatchTheGoldenImages();
};

void TestOverlays::overlaysShowWhatTheAgentsDo()
{
    const auto doc = load(twoAgents(QStringLiteral(
        "<Action>yuki.speak(\"Look at the lamp, ken.\")</Action>"
        "<Action>ken.write(\"A lamp!\", 5)</Action>"
        "<Action>yuki.gaze(lamp)</Action><Action>yuki.gesture(\"point\")</Action>")));
    QVERIFY(doc);
    player::Player p(doc, player::Player::Options{});
    p.start();
    stepFor(p, 0.8);
    const QSize size(480, 360);
    viewport::OffscreenRenderer renderer;
    QString error;
    QVERIFY2(renderer.create(size, &error), qPrintable(error));
    const viewport::PlayerScene scene = viewport::PlayerScene::of(p);
    QCOMPARE(scene.agents.size(), size_t(2));
    QCOMPARE(scene.objects.size(), size_t(1));
    const viewport::Camera camera = scene.initialCamera(480.0f / 360.0f);
    const QImage bare = renderer.render(scene.characters, camera, scene.props);
    using O = viewport::OverlayOptions;

    // Subtitles: yuki's sentence along the bottom, nothing above it.
    const QImage subtitles = withOverlays(bare, scene, camera, only(&O::subtitles));
    QVERIFY(changed(bare, subtitles, QRect(0, 300, 480, 60)) > 400);
    QCOMPARE(changed(bare, subtitles, QRect(0, 0, 480, 280)), 0);

    // The bubble: above ken's head (the right half of the view), not over yuki.
    const auto kenTop = viewport::project(camera, size, scene.agents[1].top);
    QVERIFY(kenTop);
    const QImage bubbles = withOverlays(bare, scene, camera, only(&O::bubbles));
    QVERIFY(changed(bare, bubbles, QRect(int(kenTop->x()) - 40, 0, 80, int(kenTop->y()))) > 300);
    QCOMPARE(changed(bare, bubbles, QRect(0, 0, 200, 360)), 0);

    // The gaze ray ends at the lamp: pixels around its projection change.
    const auto lamp = viewport::project(camera, size, *scene.agents[0].status.gazePoint);
    QVERIFY(lamp);
    const QImage gaze = withOverlays(bare, scene, camera, only(&O::gazeRays));
    QVERIFY(changed(bare, gaze, QRect(int(lamp->x()) - 6, int(lamp->y()) - 6, 13, 13)) > 10);

    // The skeleton: every joint's projection is painted; the right hand of the pointing
    // arm too. A selected joint is highlighted even without the skeleton.
    const QImage skeleton = withOverlays(bare, scene, camera, only(&O::skeleton));
    const anim::Skeleton &s = *scene.agents[0].skeleton;
    for (const char *joint : {"hand_R", "head", "foot_L", "spine"}) {
        const auto at =
            viewport::project(camera, size, scene.agents[0].joints[size_t(s.find(joint))]);
        QVERIFY(at);
        QVERIFY2(changed(bare, skeleton, QRect(int(at->x()) - 2, int(at->y()) - 2, 5, 5)) > 0,
                 joint);
    }
    const auto hand =
        viewport::project(camera, size, scene.agents[0].joints[size_t(s.find("hand_R"))]);
    const QImage selected =
        withOverlays(bare, scene, camera, only(&O::subtitles), {QStringLiteral("yuki"), "hand_R"});
    QVERIFY(changed(subtitles, selected, QRect(int(hand->x()) - 8, int(hand->y()) - 8, 17, 17)) >
            30);

    // Tasks: a label with the agent's task and gesture over each head, the lamp's name.
    QCOMPARE(scene.agents[0].status.task, QStringLiteral("t"));
    QCOMPARE(scene.agents[0].status.gesture, QStringLiteral("point"));
    const QImage status = withOverlays(bare, scene, camera, only(&O::status));
    const auto yukiTop = viewport::project(camera, size, scene.agents[0].top);
    QVERIFY(changed(bare, status, QRect(int(yukiTop->x()) - 30, int(yukiTop->y()) - 24, 60, 22)) >
            100);

    QImage all = withOverlays(bare, scene, camera, *viewport::parseOverlays(QStringLiteral("all")));
    all.save(QStringLiteral(MPML3D_BUILD_DIR "/overlays.png"));
}

void TestOverlays::parseOverlayLists()
{
    const auto some = viewport::parseOverlays(QStringLiteral("skeleton, gaze"));
    QVERIFY(some && some->skeleton && some->gazeRays && !some->subtitles && !some->bubbles &&
            !some->status);
    const auto none = viewport::parseOverlays(QStringLiteral("all,none,tasks"));
    QVERIFY(none && none->status && !none->skeleton);
    QString error;
    QVERIFY(!viewport::parseOverlays(QStringLiteral("skeleton,skelton"), &error));
    QVERIFY2(error.contains(QStringLiteral("'skelton'")) &&
                 error.contains(QStringLiteral("skeleton")),
             qPrintable(error));
}

void TestOverlays::clickSelectsAJointAndFFramesTheAgent()
{
    const auto doc = load(twoAgents(QStringLiteral("<Action>yuki.wait(1)</Action>")));
    QVERIFY(doc);
    player::Player p(doc, player::Player::Options{});
    p.start();
    viewport::ViewportWidget w;
    w.resize(480, 360);
    w.show();
    QVERIFY(QTest::qWaitForWindowExposed(&w, mpml3d::test::kEventTimeoutMs));
    w.setScene(viewport::PlayerScene::of(p));
    viewport::OverlayOptions o;
    o.skeleton = true;
    w.setOverlays(o);
    const viewport::AgentOverlay &ken = w.scene().agents[1];
    const auto head = viewport::project(w.orbitCamera().camera(), w.size(),
                                        ken.joints[size_t(ken.skeleton->find("head"))]);
    QVERIFY(head);
    // Hovering names the joint; a click selects it, and everybody sharing the selection
    // hears of it.
    QSignalSpy changes(w.selection(), &viewport::Selection::changed);
    QMouseEvent move(QEvent::MouseMove, *head, w.mapToGlobal(*head), Qt::NoButton, Qt::NoButton,
                     Qt::NoModifier);
    QApplication::sendEvent(&w, &move);
    QCOMPARE(w.hovered(), (viewport::JointRef{QStringLiteral("ken"), "head"}));
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier, head->toPoint());
    QCOMPARE(w.selection()->current(), (viewport::JointRef{QStringLiteral("ken"), "head"}));
    QCOMPARE(changes.size(), 1);
    // F orbits around the selected agent, close enough to fill the view.
    const float before = w.orbitCamera().distance();
    QTest::keyClick(&w, Qt::Key_F);
    const glm::vec3 centre = (ken.min + ken.max) * 0.5f;
    QVERIFY(glm::length(w.orbitCamera().centre() - centre) < 1e-3f);
    QVERIFY(w.orbitCamera().distance() < before);
    // A drag orbits around it and does not select; A frames everyone; a click on nothing
    // clears the selection.
    QTest::mousePress(&w, Qt::LeftButton, Qt::NoModifier, QPoint(100, 100));
    QMouseEvent drag(QEvent::MouseMove, QPointF(160, 100), w.mapToGlobal(QPointF(160, 100)),
                     Qt::NoButton, Qt::LeftButton, Qt::NoModifier);
    QApplication::sendEvent(&w, &drag);
    QTest::mouseRelease(&w, Qt::LeftButton, Qt::NoModifier, QPoint(160, 100));
    QVERIFY(glm::length(w.orbitCamera().centre() - centre) < 1e-3f);
    QCOMPARE(w.selection()->current().agent, QStringLiteral("ken"));
    QTest::keyClick(&w, Qt::Key_A);
    QVERIFY(std::abs(w.orbitCamera().centre().x) < 0.1f);
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier, QPoint(5, 5));
    QVERIFY(w.selection()->current().empty());
    // Without the skeleton a click picks the agent as a whole.
    w.setOverlays(viewport::OverlayOptions{});
    QTest::keyClick(&w, Qt::Key_R);
    const auto again = viewport::project(w.orbitCamera().camera(), w.size(),
                                         ken.joints[size_t(ken.skeleton->find("head"))]);
    QTest::mouseClick(&w, Qt::LeftButton, Qt::NoModifier, again->toPoint());
    QCOMPARE(w.selection()->current(), (viewport::JointRef{QStringLiteral("ken"), {}}));
}

void TestOverlays::theScriptsCameraIsTheInitialView()
{
    const auto doc = load(twoAgents(QStringLiteral("<Action>yuki.gaze(camera)</Action>"),
                                    QStringLiteral("<Camera position=\"-2 1.6 2.5\" "
                                                   "target=\"-0.6 1.4 0\" fov=\"25\"/>")));
    QVERIFY(doc);
    player::Player p(doc, player::Player::Options{});
    p.start();
    const viewport::PlayerScene scene = viewport::PlayerScene::of(p);
    const viewport::Camera c = scene.initialCamera(1.5f);
    QCOMPARE(c.eye, glm::vec3(-2, 1.6f, 2.5f));
    QCOMPARE(c.target, glm::vec3(-0.6f, 1.4f, 0));
    QCOMPARE(c.fovY, 25.0f);
    // The widget starts there and R comes back to it.
    viewport::ViewportWidget w;
    w.resize(300, 200);
    w.setScene(scene);
    w.orbitCamera().orbit(80, 20, 200);
    QTest::keyClick(&w, Qt::Key_R);
    const viewport::Camera home = w.orbitCamera().camera();
    QVERIFY(glm::length(home.eye - c.eye) < 1e-4f);
    QVERIFY(glm::length(home.target - c.target) < 1e-4f);
    // yuki looks at the viewer: her gaze ray points at the camera's eye.
    stepFor(p, 1);
    QCOMPARE(p.agentStatus(QStringLiteral("yuki")).gazePoint.value(), c.eye);
}

void TestOverlays::charactersOutsideTheViewAreCulled()
{
    const auto doc = load(twoAgents(QStringLiteral("<Action>yuki.wait(1)</Action>")));
    QVERIFY(doc);
    player::Player p(doc, player::Player::Options{});
    p.start();
    viewport::PlayerScene scene = viewport::PlayerScene::of(p);
    viewport::OffscreenRenderer renderer;
    QString error;
    QVERIFY2(renderer.create(QSize(160, 120), &error), qPrintable(error));
    viewport::Camera camera = scene.initialCamera(160.0f / 120.0f);
    const QImage both = renderer.render(scene.characters, camera);
    QCOMPARE(renderer.stats().drawn, 2);
    QCOMPARE(renderer.stats().culled, 0);
    // Looking the other way, nobody is drawn and the frame is the empty one.
    camera.target = camera.eye + (camera.eye - camera.target);
    const QImage away = renderer.render(scene.characters, camera);
    QCOMPARE(renderer.stats().culled, 2);
    QCOMPARE(away, renderer.render({}, camera));
    QVERIFY(both != away);
}

void TestOverlays::framesMatchTheGoldenImages_data()
{
    QTest::addColumn<QString>("actions");
    QTest::addColumn<double>("at");
    QTest::addColumn<QString>("overlays");
    QTest::newRow("point") << QStringLiteral("<Action>yuki.gesture(\"point\", direction=1, "
                                             "height=0.5)</Action><Action>ken.gaze(yuki)</Action>")
                           << 1.0 << QStringLiteral("none");
    QTest::newRow("wave-smile")
        << QStringLiteral("<Action>ken.gesture(\"wave\")</Action>"
                          "<Action>ken.setStateParameter(\"expression\", \"smile\")</Action>"
                          "<Action>yuki.posture(\"armsFolded\")</Action>")
        << 1.4 << QStringLiteral("none");
    QTest::newRow("overlays") << QStringLiteral("<Action>yuki.speak(\"Good morning.\")</Action>"
                                                "<Action>ken.write(\"Hi!\", 4)</Action>"
                                                "<Action>yuki.gaze(ken)</Action>")
                              << 0.6 << QStringLiteral("all");
}

void TestOverlays::framesMatchTheGoldenImages()
{
    // Frames of fixed scripts against reviewed images in tests/viewport/golden. Software
    // rendering is deterministic on one Mesa version; the tolerance absorbs another's
    // rounding. MPML3D_UPDATE_GOLDEN=1 writes the images anew (review them before a commit).
    QFETCH(QString, actions);
    QFETCH(double, at);
    QFETCH(QString, overlays);
    const auto doc = load(twoAgents(actions));
    QVERIFY(doc);
    player::Player p(doc, player::Player::Options{});
    p.start();
    stepFor(p, at);
    const QSize size(360, 270);
    viewport::OffscreenRenderer renderer;
    QString error;
    QVERIFY2(renderer.create(size, &error), qPrintable(error));
    const viewport::PlayerScene scene = viewport::PlayerScene::of(p);
    const viewport::Camera camera = scene.initialCamera(float(size.width()) / float(size.height()));
    const QImage frame = withOverlays(renderer.render(scene.characters, camera, scene.props), scene,
                                      camera, *viewport::parseOverlays(overlays))
                             .convertToFormat(QImage::Format_RGB32);
    const QString golden = QStringLiteral(MPML3D_SOURCE_DIR "/tests/viewport/golden/%1.png")
                               .arg(QString::fromLatin1(QTest::currentDataTag()));
    if (qEnvironmentVariableIntValue("MPML3D_UPDATE_GOLDEN")) QVERIFY(frame.save(golden));
    const QImage expected = QImage(golden).convertToFormat(QImage::Format_RGB32);
    QVERIFY2(!expected.isNull(), qPrintable(golden + " is missing"));
    QCOMPARE(expected.size(), size);
    const QString actualPath = QStringLiteral(MPML3D_BUILD_DIR "/%1-actual.png")
                                   .arg(QString::fromLatin1(QTest::currentDataTag()));
    double sum = 0;
    int far = 0;
    for (int y = 0; y < size.height(); ++y)
        for (int x = 0; x < size.width(); ++x) {
            const QRgb a = frame.pixel(x, y), b = expected.pixel(x, y);
            const int d = std::max({std::abs(qRed(a) - qRed(b)), std::abs(qGreen(a) - qGreen(b)),
                                    std::abs(qBlue(a) - qBlue(b))});
            sum += d;
            far += d > 48;
        }
    const double mean = sum / (size.width() * size.height());
    if (mean > 1.0 || far > size.width() * size.height() / 200) frame.save(actualPath);
    QVERIFY2(mean <= 1.0,
             qPrintable(QStringLiteral("mean difference %1 (see %2)").arg(mean).arg(actualPath)));
    QVERIFY2(far <= size.width() * size.height() / 200,
             qPrintable(QStringLiteral("%1 pixels differ much (see %2)").arg(far).arg(actualPath)));
}

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    TestOverlays t;
    return QTest::qExec(&t, argc, argv);
}
#include "tst_overlays.moc"
