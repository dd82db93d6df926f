// `mpml3d render`: frames of a presentation, drawn offscreen by the viewport's renderer.
#include "render.h"

#include "options.h"
#include "presentation.h"
#include "soundtrack.h"

#include "formats/resourcecache.h"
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
    writeText(stderr, QStringLiteral("mpml3d render: ") + message + u'\n');
    return code;
}

const char *kUsage = "usage: mpml3d render FILE [--input IN] (--at T1,T2,... | --fps N --until S) "
                     "--out DIR [--size WxH] [--overlays LIST] [--skinning lbs|dq] [--wav OUT]";

const NumberRange kTime{0, 3600, false, false, "times in seconds"};
const NumberRange kFps{0, 240, true, false, "frames per second"};
const NumberRange kUntil{0, 3600, false, false, "the last time in seconds"};
const NumberRange kSide{16, 8192, false, true, "a side of the image in pixels"};

} // namespace

int render(int argc, char **argv)
{
    // The arguments are checked before a display is looked for (or started).
    QStringList args;
    for (int i = 2; i < argc; ++i) // past "mpml3d render"
        args << QString::fromLocal8Bit(argv[i]);
    QString file, input, out, wav, error;
    QList<double> times;
    double fps = 0, until = -1;
    QSize size(640, 480);
    viewport::OverlayOptions overlays;
    auto skinning = viewport::SceneRenderer::Skinning::LinearBlend;
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        const bool takesValue = a == u"--input" || a == u"--out" || a == u"--at" || a == u"--fps" ||
                                a == u"--until" || a == u"--size" || a == u"--skinning" ||
                                a == u"--wav" || a == u"--overlays";
        if (takesValue && i + 1 >= args.size()) return fail(a + " needs a value", 2);
        if (a == u"--input") {
            input = args[++i];
        } else if (a == u"--out") {
            out = args[++i];
        } else if (a == u"--wav") {
            wav = args[++i];
        } else if (a == u"--at") {
            const auto at = parseNumberListOption(a, args[++i], kTime, error);
            if (!at) return fail(error, 2);
            times << *at;
        } else if (a == u"--fps") {
            const auto v = parseNumberOption(a, args[++i], kFps, error);
            if (!v) return fail(error, 2);
            fps = *v;
        } else if (a == u"--until") {
            const auto v = parseNumberOption(a, args[++i], kUntil, error);
            if (!v) return fail(error, 2);
            until = *v;
        } else if (a == u"--size") {
            const QString value = args[++i];
            const QStringList wh = value.split(u'x');
            const auto w =
                wh.size() == 2 ? parseNumberOption(a, wh[0], kSide, error) : std::nullopt;
            const auto h = w ? parseNumberOption(a, wh[1], kSide, error) : std::nullopt;
            if (!w || !h)
                return fail(QStringLiteral("--size takes WIDTHxHEIGHT, whole numbers of %1 to %2 "
                                           "pixels such as 640x480, not '%3'")
                                .arg(kSide.min)
                                .arg(kSide.max)
                                .arg(value),
                            2);
            size = QSize(int(*w), int(*h));
        } else if (a == u"--skinning") {
            const QString v = args[++i];
            if (v != u"lbs" && v != u"dq")
                return fail("--skinning takes lbs (linear blend) or dq (dual quaternion)", 2);
            skinning = v == u"dq" ? viewport::SceneRenderer::Skinning::DualQuaternion
                                  : viewport::SceneRenderer::Skinning::LinearBlend;
        } else if (a == u"--overlays") {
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
    viewport::HeadlessDisplay display; // a machine without a display gets a private Xvfb
    if (!display.ensure(&error)) return fail(error);
    QGuiApplication app(argc, argv);
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    const ResourceLocator resources;
    formats::ResourceCache cache;
    cache.setWatching(false);
    player::Player::Options options;
    options.cache = &cache;
    const auto player = loadPresentation(file, input, options, resources);
    if (!player) return 1;
    player::Player &p = *player;
    if (!QDir().mkpath(out)) return fail("cannot create " + out);
    viewport::OffscreenRenderer renderer;
    if (!renderer.create(size, &error)) return fail(error);
    renderer.setSkinning(skinning);
    player::SpeechTrack speech;
    if (!wav.isEmpty()) p.addObserver(&speech);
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
        writeText(stdout, path + u'\n');
    }
    // The speech to the last frame, sample-aligned with the frames' times: frame k of
    // --fps N is at sample k * 22050 / N.
    if (!wav.isEmpty()) {
        if (!writeSpeechTrack(speech, times.back(), wav, "render")) return 1;
        writeText(stdout, wav + u'\n');
    }
    return 0;
}

} // namespace mpml3d::cli
