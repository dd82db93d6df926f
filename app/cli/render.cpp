// `mpml3d render`: frames of a presentation, drawn offscreen by the viewport's renderer.
#include "render.h"

#include "presentation.h"

#include "mpml/resources.h"
#include "player/player.h"
#include "viewport/headless.h"
#include "viewport/playerscene.h"

#include <QDir>
#include <QGuiApplication>
#include <QImage>
#include <QPainter>

#include <cmath>
#include <cstdio>

namespace mpml3d::cli {

namespace {

int fail(const QString &message, int code = 1)
{
    std::fprintf(stderr, "mpml3d render: %s\n", qPrintable(message));
    return code;
}

const char *kUsage = "usage: mpml3d render FILE [--input IN] (--at T1,T2,... | --fps N --until S) "
                     "--out DIR [--size WxH] [--overlays LIST] [--skinning lbs|dq]";

} // namespace

int render(int argc, char **argv)
{
    viewport::HeadlessDisplay display; // a machine without a display gets a private Xvfb
    QString error;
    if (!display.ensure(&error)) return fail(error);
    QGuiApplication app(argc, argv);
    QStringList args = app.arguments().mid(2); // past "mpml3d render"
    QString file, input, out;
    QList<double> times;
    double fps = 0, until = -1;
    QSize size(640, 480);
    viewport::OverlayOptions overlays;
    auto skinning = viewport::SceneRenderer::Skinning::LinearBlend;
    auto number = [](const QString &s, double *v) {
        bool ok = false;
        *v = s.toDouble(&ok);
        return ok && std::isfinite(*v);
    };
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        const bool more = i + 1 < args.size();
        if (a == u"--input" && more) {
            input = args[++i];
        } else if (a == u"--out" && more) {
            out = args[++i];
        } else if (a == u"--at" && more) {
            for (const QString &t : args[++i].split(u',', Qt::SkipEmptyParts)) {
                double v = 0;
                if (!number(t, &v) || v < 0)
                    return fail("--at takes times in seconds, e.g. --at 0.5,1,2.5", 2);
                times << v;
            }
        } else if (a == u"--fps" && more) {
            if (!number(args[++i], &fps) || fps <= 0 || fps > 240)
                return fail("--fps takes frames per second, e.g. --fps 25", 2);
        } else if (a == u"--until" && more) {
            if (!number(args[++i], &until) || until < 0 || until > 3600)
                return fail("--until takes the last time in seconds, e.g. --until 10", 2);
        } else if (a == u"--size" && more) {
            const QStringList wh = args[++i].split(u'x');
            if (wh.size() != 2 || wh[0].toInt() < 16 || wh[1].toInt() < 16 ||
                wh[0].toInt() > 8192 || wh[1].toInt() > 8192)
                return fail("--size takes WIDTHxHEIGHT, e.g. 640x480", 2);
            size = QSize(wh[0].toInt(), wh[1].toInt());
        } else if (a == u"--skinning" && more) {
            const QString s = args[++i];
            if (s != u"lbs" && s != u"dq")
                return fail("--skinning takes lbs (linear blend) or dq (dual quaternion)", 2);
            skinning = s == u"dq" ? viewport::SceneRenderer::Skinning::DualQuaternion
                                  : viewport::SceneRenderer::Skinning::LinearBlend;
        } else if (a == u"--overlays" && more) {
            const auto o = viewport::parseOverlays(args[++i], &error);
            if (!o) return fail(error, 2);
            overlays = *o;
        } else if (a.startsWith(u'-')) {
            return fail("unknown option " + a + "\n" + kUsage, 2);
        } else {
            file = a;
        }
    }
    if ((fps > 0) != (until >= 0))
        return fail("--fps and --until go together: --fps 25 --until 10", 2);
    for (qint64 k = 0; fps > 0 && double(k) / fps <= until + 1e-9; ++k)
        times << double(k) / fps;
    if (file.isEmpty() || out.isEmpty() || times.isEmpty()) return fail(kUsage, 2);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    const ResourceLocator resources;
    const auto player = loadPresentation(file, input, player::Player::Options{}, resources);
    if (!player) return 1;
    player::Player &p = *player;
    if (!QDir().mkpath(out)) return fail("cannot create " + out);
    viewport::OffscreenRenderer renderer;
    if (!renderer.create(size, &error)) return fail(error);
    renderer.setSkinning(skinning);
    p.start();
    // The camera is the script's, or frames everybody at the start; it stays, so that
    // frames compare.
    const viewport::Camera camera =
        viewport::PlayerScene::of(p).initialCamera(float(size.width()) / float(size.height()));
    for (double t : times) {
        while (p.time() < t - 1e-9)
            p.step();
        const viewport::PlayerScene scene = viewport::PlayerScene::of(p);
        QImage image = renderer.render(scene.characters, camera, scene.props);
        if (!image.isNull()) {
            QPainter painter(&image);
            viewport::paintOverlays(painter, scene.agents, scene.objects, camera, size, overlays);
        }
        const QString path = QDir(out).filePath(QStringLiteral("frame-%1.png").arg(t, 0, 'f', 3));
        if (image.isNull() || !image.save(path)) return fail("cannot write " + path);
        std::printf("%s\n", qPrintable(path));
    }
    return 0;
}

} // namespace mpml3d::cli
