// The offscreen renderer draws the player's poses: under Xvfb with Mesa's software OpenGL.
#include "anim/skeleton.h"
#include "formats/characterloader.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"
#include "viewport/playerscene.h"

#include "viewport/orbitcamera.h"
#include "viewport/viewportwidget.h"
#include "waits.h"

#include <QApplication>
#include <QImage>
#include <QMouseEvent>
#include <QTemporaryDir>
#include <QtTest>

#include <glm/gtc/matrix_transform.hpp>

using namespace mpml3d;

class TestRender : public QObject
{
    Q_OBJECT

    std::shared_ptr<const Document> load(const QByteArray &script)
    {
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("s.mpml3d"));
        QFile f(path);
        if (!f.open(QIODevice::WriteOnly)) return nullptr;
        f.write(script);
        f.close();
        const ResourceLocator resources;
        const CheckResult r = checkFile(path, &resources);
        return hasErrors(r.diagnostics) ? nullptr : r.document;
    }

    static QByteArray script(const char *actions)
    {
        return QByteArray(
                   "<MPML3D version=\"1.0\"><Head><Entities>"
                   "<Entity type=\"human\" name=\"yuki\" resourcePath=\"mannequin\"/>"
                   "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\"><Sequential>") +
               actions + "</Sequential></Task></Body></MPML3D>";
    }

    /// Where a model-space point of the first character lands in the image.
    static QPoint project(const viewport::PlayerScene &scene, const viewport::Camera &camera,
                          QSize size, const glm::vec3 &p)
    {
        const glm::vec4 clip = camera.projection(float(size.width()) / float(size.height())) *
                               camera.view() * scene.characters.front().model * glm::vec4(p, 1.0f);
        const glm::vec3 ndc = glm::vec3(clip) / clip.w;
        return {int((ndc.x * 0.5f + 0.5f) * float(size.width())),
                int((0.5f - ndc.y * 0.5f) * float(size.height()))};
    }

    static bool covered(const QImage &withCharacter, const QImage &without, QPoint at,
                        int radius = 2)
    {
        for (int dy = -radius; dy <= radius; ++dy)
            for (int dx = -radius; dx <= radius; ++dx) {
                const QPoint q = at + QPoint(dx, dy);
                if (!withCharacter.rect().contains(q)) continue;
                if (withCharacter.pixel(q) != without.pixel(q)) return true;
            }
        return false;
    }

private slots:
    void rendersWhereTheJointsAre()
    {
        // The right hand of a pointing gesture, the head and the feet, projected from the
        // pose the player computed, fall on pixels the character covers.
        const auto doc =
            load(script("<Action>yuki.gesture(\"point\", direction=0.0, height=1.0)</Action>"));
        QVERIFY(doc);
        player::Player p(doc, player::Player::Options{});
        p.start();
        const QSize size(320, 400);
        viewport::OffscreenRenderer renderer;
        QString error;
        QVERIFY2(renderer.create(size, &error), qPrintable(error));
        viewport::PlayerScene scene = viewport::PlayerScene::of(p);
        QCOMPARE(scene.characters.size(), size_t(1));
        const viewport::Camera camera =
            viewport::Camera::framing(scene.min, scene.max, 320.0f / 400.0f);
        const QImage empty = renderer.render({}, camera);
        for (int f = 0; f < 60; ++f)
            p.step(); // 1 s: the stroke
        scene = viewport::PlayerScene::of(p);
        const QImage frame = renderer.render(scene.characters, camera);
        QCOMPARE(frame.size(), size);
        const anim::Character &ch = *scene.characters.front().character->character;
        std::vector<glm::mat4> joints;
        anim::localToModel(ch.skeleton(), *p.bodyPose(QStringLiteral("yuki")), joints);
        for (const char *joint : {"hand_R", "index3_R", "head", "foot_L", "foot_R", "chest"}) {
            const QPoint at = project(scene, camera, size,
                                      glm::vec3(joints[size_t(ch.skeleton().find(joint))][3]));
            QVERIFY2(covered(frame, empty, at),
                     qPrintable(QStringLiteral("%1 at %2,%3").arg(joint).arg(at.x()).arg(at.y())));
        }
        // Far from the character, the background is untouched.
        QVERIFY(!covered(frame, empty, QPoint(5, 5)));
        // The same pose renders the same image.
        QCOMPARE(renderer.render(scene.characters, camera), frame);
        QTemporaryDir out;
        QVERIFY(frame.save(out.filePath(QStringLiteral("point.png"))));
    }

    void dualQuaternionSkinningIsAnOption()
    {
        // At rest both skinnings give the same frame; while pointing they cover the same
        // joints and differ a little around the bent ones.
        const auto doc = load(script("<Action>yuki.gesture(\"shrug\")</Action>"));
        QVERIFY(doc);
        player::Player p(doc, player::Player::Options{});
        p.start();
        const QSize size(240, 320);
        viewport::OffscreenRenderer renderer;
        QString error;
        QVERIFY2(renderer.create(size, &error), qPrintable(error));
        viewport::PlayerScene scene = viewport::PlayerScene::of(p);
        const viewport::Camera camera = scene.initialCamera(240.0f / 320.0f);
        const QImage empty = renderer.render({}, camera);
        auto both = [&](QImage &lbs, QImage &dq) {
            renderer.setSkinning(viewport::SceneRenderer::Skinning::LinearBlend);
            lbs = renderer.render(scene.characters, camera);
            renderer.setSkinning(viewport::SceneRenderer::Skinning::DualQuaternion);
            dq = renderer.render(scene.characters, camera);
        };
        QImage lbs, dq;
        both(lbs, dq);
        auto differ = [](const QImage &a, const QImage &b) {
            int n = 0;
            for (int y = 0; y < a.height(); ++y)
                for (int x = 0; x < a.width(); ++x)
                    n += qGray(a.pixel(x, y)) / 16 != qGray(b.pixel(x, y)) / 16;
            return n;
        };
        QVERIFY2(differ(lbs, dq) < 20, qPrintable(QString::number(differ(lbs, dq))));
        for (int f = 0; f < 50; ++f)
            p.step();
        scene = viewport::PlayerScene::of(p);
        both(lbs, dq);
        const int character = differ(lbs, empty), changed = differ(lbs, dq);
        QVERIFY2(changed > 0 && changed < character / 10,
                 qPrintable(QStringLiteral("%1 of %2").arg(changed).arg(character)));
        const anim::Skeleton &s = scene.characters.front().character->character->skeleton();
        for (const char *joint : {"hand_R", "hand_L", "forearm_L", "head"}) {
            QVERIFY2(s.find(joint) >= 0, joint);
            const auto at =
                viewport::project(camera, size, scene.agents.front().joints[size_t(s.find(joint))]);
            QVERIFY2(at && covered(dq, empty, at->toPoint()), joint);
        }
        qInfo("dual quaternion and linear blend differ in %d of %d pixels", changed, character);
    }

    void theImageFollowsThePose()
    {
        // Rest pose and the stroke of a wave differ where the arm moved, hardly below the
        // waist (the secondary sway, which moves everything a little, is off).
        const auto doc = load(script("<Action>yuki.gesture(\"wave\", amplitude=1.0)</Action>"));
        QVERIFY(doc);
        player::Player p(doc, player::Player::Options{});
        p.body(QStringLiteral("yuki"))->setSecondaryEnabled(false); // only the gesture moves
        p.start();
        const QSize size(240, 320);
        viewport::OffscreenRenderer renderer;
        QString error;
        QVERIFY2(renderer.create(size, &error), qPrintable(error));
        viewport::PlayerScene rest = viewport::PlayerScene::of(p);
        const viewport::Camera camera =
            viewport::Camera::framing(rest.min, rest.max, 240.0f / 320.0f);
        const QImage a = renderer.render(rest.characters, camera);
        for (int f = 0; f < 60; ++f)
            p.step();
        const QImage b = renderer.render(viewport::PlayerScene::of(p).characters, camera);
        int changedTop = 0, changedBottom = 0;
        for (int y = 0; y < size.height(); ++y)
            for (int x = 0; x < size.width(); ++x)
                if (a.pixel(x, y) != b.pixel(x, y))
                    (y < size.height() / 2 ? changedTop : changedBottom)++;
        QVERIFY2(changedTop > 500, qPrintable(QString::number(changedTop)));
        QVERIFY2(changedBottom < changedTop / 4,
                 qPrintable(QString("%1 %2").arg(changedTop).arg(changedBottom)));
    }

    void orbitCameraOrbitsZoomsPansAndResets()
    {
        viewport::OrbitCamera c;
        c.frame(glm::vec3(-0.3f, 0, -0.2f), glm::vec3(0.3f, 1.8f, 0.2f), 1.0f);
        const viewport::Camera home = c.camera();
        QVERIFY(home.eye.z > 1 && std::abs(home.eye.x) < 1e-4f); // in front
        // A drag across half the view's width turns a quarter turn around the centre.
        c.orbit(-250, 0, 500);
        const viewport::Camera side = c.camera();
        QVERIFY(std::abs(glm::length(side.eye - side.target) -
                         glm::length(home.eye - home.target)) < 1e-4f);
        QVERIFY2(std::abs(side.eye.x - side.target.x - c.distance() * std::cos(c.pitch())) < 1e-3f,
                 "a quarter turn to the character's left");
        // Pitch stops short of the pole.
        c.orbit(0, 100000, 500);
        QVERIFY(c.pitch() < 1.49f);
        // Zoom: a notch brings the camera 15 % closer, within bounds.
        const float d = c.distance();
        c.zoom(120);
        QVERIFY(std::abs(c.distance() - 0.85f * d) < 1e-4f);
        c.zoom(-120000);
        QCOMPARE(c.distance(), 100.0f);
        c.pan(10, 0, 500);
        QVERIFY(glm::length(c.centre() - home.target) > 0);
        c.reset();
        QVERIFY(glm::length(c.camera().eye - home.eye) < 1e-4f);
    }

    void widgetShowsThePlayersPoseAndOrbits()
    {
        const auto doc = load(script("<Action>yuki.posture(\"armsFolded\")</Action>"));
        QVERIFY(doc);
        player::Player p(doc, player::Player::Options{});
        p.start();
        for (int f = 0; f < 150; ++f)
            p.step(); // arms folded
        viewport::ViewportWidget w;
        w.resize(320, 400);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w, mpml3d::test::kEventTimeoutMs));
        const viewport::PlayerScene scene = viewport::PlayerScene::of(p);
        w.setScene(scene);
        const QImage front = w.grabFramebuffer();
        QVERIFY2(w.error().isEmpty(), qPrintable(w.error()));
        // The widget draws what the offscreen renderer draws for the same pose and view.
        viewport::OffscreenRenderer renderer;
        QString error;
        QVERIFY2(renderer.create(front.size(), &error), qPrintable(error));
        const QImage offscreen = renderer.render(scene.characters, w.orbitCamera().camera());
        int differ = 0;
        for (int y = 0; y < front.height(); ++y)
            for (int x = 0; x < front.width(); ++x)
                differ += qGray(front.pixel(x, y)) / 8 != qGray(offscreen.pixel(x, y)) / 8;
        QVERIFY2(differ < front.width() * front.height() / 20, qPrintable(QString::number(differ)));
        // Dragging orbits; R restores the view.
        const float yaw = w.orbitCamera().yaw();
        QMouseEvent press(QEvent::MouseButtonPress, QPointF(100, 200), QPointF(100, 200),
                          Qt::LeftButton, Qt::LeftButton, Qt::NoModifier);
        QMouseEvent move(QEvent::MouseMove, QPointF(180, 200), QPointF(180, 200), Qt::NoButton,
                         Qt::LeftButton, Qt::NoModifier);
        QApplication::sendEvent(&w, &press);
        QApplication::sendEvent(&w, &move);
        QVERIFY(w.orbitCamera().yaw() != yaw);
        QVERIFY(w.grabFramebuffer() != front);
        QTest::keyClick(&w, Qt::Key_R);
        QCOMPARE(w.orbitCamera().yaw(), yaw);
        w.grabFramebuffer().save(QStringLiteral(MPML3D_BUILD_DIR "/viewport-widget.png"));
    }

    void morphTargetsMoveTheShapeAsBakedDeltasDo()
    {
        // The shader's morphing against the same weights baked into the vertices on the CPU,
        // for single targets, several at once (deltas that add up) and in both skinnings:
        // the same face, and not the unmorphed one.
        formats::FormatErrors errors;
        auto loaded = std::make_shared<formats::LoadedCharacter>();
        QVERIFY(formats::loadCharacter(
            QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"), *loaded, errors));
        const std::shared_ptr<const anim::Model> whole = loaded->modelWithMeshes(&errors);
        QVERIFY(whole);
        const QSize size(160, 160);
        viewport::OffscreenRenderer renderer;
        QString error;
        QVERIFY2(renderer.create(size, &error), qPrintable(error));
        const viewport::Camera camera = viewport::Camera::framing(
            glm::vec3(-0.13f, 1.45f, -0.1f), glm::vec3(0.13f, 1.75f, 0.15f), 1.0f);
        viewport::CharacterDraw draw;
        draw.character = loaded;
        draw.skinning.assign(size_t(whole->skeleton.size()), glm::mat4(1.0f));
        using Weights = std::vector<std::pair<std::string, float>>;
        const Weights sets[] = {{{"smile", 1.0f}},
                                {{"viseme_O", 0.6f}},
                                {{"blink_L", 1.0f}, {"blink_R", 0.4f}},
                                {{"smile", 0.7f}, {"viseme_A", 0.5f}, {"surprise", 0.3f}}};
        auto differ = [](const QImage &a, const QImage &b, int tolerance) {
            int n = 0;
            for (int y = 0; y < a.height(); ++y)
                for (int x = 0; x < a.width(); ++x) {
                    const QRgb p = a.pixel(x, y), q = b.pixel(x, y);
                    n += std::abs(qRed(p) - qRed(q)) > tolerance ||
                         std::abs(qGreen(p) - qGreen(q)) > tolerance ||
                         std::abs(qBlue(p) - qBlue(q)) > tolerance;
                }
            return n;
        };
        for (const auto skinning : {viewport::SceneRenderer::Skinning::LinearBlend,
                                    viewport::SceneRenderer::Skinning::DualQuaternion}) {
            renderer.setSkinning(skinning);
            draw.morphs.clear();
            const QImage rest = renderer.render({draw}, camera);
            for (const Weights &weights : sets) {
                auto baked = std::make_shared<anim::Model>(*whole);
                int moved = 0;
                for (anim::Mesh &mesh : baked->meshes) {
                    for (const anim::MorphTarget &t : mesh.morphs)
                        for (const auto &[name, w] : weights)
                            if (t.name == name)
                                for (size_t k = 0; k < t.vertices.size(); ++k, ++moved) {
                                    mesh.positions[t.vertices[k]] += w * t.positionDeltas[k];
                                    if (!t.normalDeltas.empty())
                                        mesh.normals[t.vertices[k]] += w * t.normalDeltas[k];
                                }
                    mesh.morphs.clear();
                }
                QVERIFY(moved > 0);
                auto bakedCharacter = std::make_shared<formats::LoadedCharacter>(*loaded);
                bakedCharacter->model = baked;
                bakedCharacter->meshes = nullptr;
                viewport::CharacterDraw b = draw;
                b.character = bakedCharacter;
                draw.morphs = weights;
                const QImage gpu = renderer.render({draw}, camera),
                             cpu = renderer.render({b}, camera);
                QVERIFY2(differ(gpu, rest, 8) > 20, weights.front().first.c_str());
                QVERIFY2(differ(gpu, cpu, 3) <= 2,
                         qPrintable(QString::fromStdString(weights.front().first) + u' ' +
                                    QString::number(differ(gpu, cpu, 3))));
            }
        }
    }

    void smallCharactersAreDrawnAtALevelOfDetail()
    {
        // The farther away (the smaller on screen), the coarser the level; a character
        // without a bounding sphere is drawn in full. A coarse level looks like the full
        // mesh at the size it is drawn at.
        formats::FormatErrors errors;
        auto loaded = std::make_shared<formats::LoadedCharacter>();
        QVERIFY(formats::loadCharacter(
            QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"), *loaded, errors));
        const QSize size(320, 240);
        viewport::OffscreenRenderer renderer;
        QString error;
        QVERIFY2(renderer.create(size, &error), qPrintable(error));
        viewport::CharacterDraw draw;
        draw.character = loaded;
        draw.skinning.assign(size_t(loaded->character->skeleton().size()), glm::mat4(1.0f));
        draw.centre = glm::vec3(0, 0.9f, 0);
        draw.radius = 1.1f;
        viewport::Camera camera;
        camera.target = draw.centre;
        int previous = -1;
        for (const float distance : {2.5f, 5.0f, 10.0f, 20.0f, 40.0f}) {
            camera.eye = draw.centre + glm::vec3(0, 0, distance);
            viewport::CharacterDraw full = draw;
            full.radius = 0;
            const QImage coarse = renderer.render({draw}, camera);
            const int level = renderer.levels().at(0);
            const QImage whole = renderer.render({full}, camera);
            QCOMPARE(renderer.levels().at(0), 0);
            QVERIFY2(level >= previous, qPrintable(QString::number(distance)));
            previous = level;
            double sum = 0;
            for (int y = 0; y < size.height(); ++y)
                for (int x = 0; x < size.width(); ++x) {
                    const QRgb a = coarse.pixel(x, y), b = whole.pixel(x, y);
                    sum += std::max({std::abs(qRed(a) - qRed(b)), std::abs(qGreen(a) - qGreen(b)),
                                     std::abs(qBlue(a) - qBlue(b))});
                }
            const double mean = sum / (size.width() * size.height());
            QVERIFY2(mean < 1.0, qPrintable(QStringLiteral("level %1 at %2 m: mean difference %3")
                                                .arg(level)
                                                .arg(distance)
                                                .arg(mean)));
            if (distance == 2.5f) QCOMPARE(level, 0);
        }
        QCOMPARE(previous, 3); // at 40 m the coarsest
    }

    void theMouthFollowsTheSpeech()
    {
        // "Hello": the rounded vowel of "-llo" opens the mouth into an O about 0.3 s in;
        // the face (the top 30 % of a full-body frame) changes and nothing below it.
        const auto doc = load(script("<Action>yuki.speak(\"Hello, how are you?\")</Action>"));
        QVERIFY(doc);
        player::Player p(doc, player::Player::Options{});
        p.body(QStringLiteral("yuki"))->setSecondaryEnabled(false);
        p.start();
        const QSize size(300, 400);
        viewport::OffscreenRenderer renderer;
        QString error;
        QVERIFY2(renderer.create(size, &error), qPrintable(error));
        const viewport::PlayerScene silent = viewport::PlayerScene::of(p);
        QVERIFY(p.bodyMorphs(QStringLiteral("yuki")).empty());
        const viewport::Camera camera =
            viewport::Camera::framing(silent.min, silent.max, 300.0f / 400.0f);
        const QImage a = renderer.render(silent.characters, camera);
        for (int f = 0; f < 18; ++f)
            p.step(); // 0.3 s
        float o = 0;
        for (const auto &[name, weight] : p.bodyMorphs(QStringLiteral("yuki")))
            if (name == "viseme_O") o = weight;
        QVERIFY2(o > 0.5f, qPrintable(QString::number(o)));
        const QImage b = renderer.render(viewport::PlayerScene::of(p).characters, camera);
        int face = 0, below = 0;
        for (int y = 0; y < size.height(); ++y)
            for (int x = 0; x < size.width(); ++x)
                if (a.pixel(x, y) != b.pixel(x, y)) (y < size.height() * 3 / 10 ? face : below)++;
        QVERIFY2(face > 10, qPrintable(QString::number(face)));
        QCOMPARE(below, 0);
    }
};

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    TestRender t;
    return QTest::qExec(&t, argc, argv);
}
#include "tst_render.moc"
