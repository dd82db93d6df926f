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

int fail(const QString &message)
{
    writeText(stderr, QStringLiteral("mpml3d render: ") + message + u'\n');
    return ExitProblems;
}

const NumberRange kTime{0, 3600, false, false, "times in seconds"};
const NumberRange kFps{0, 240, true, false, "frames per second"};
const NumberRange kUntil{0, 3600, false, false, "the last time in seconds"};
const NumberRange kSide{16, 8192, false, true, "a side of the image in pixels"};

} // namespace

const Command &renderCommand()
{
    static const Command c{
        .name = QStringLiteral("render"),
        .synopsis =
            QStringLiteral("FILE (--at T1,T2,... | --fps N --until S) --out DIR [--input IN] "
                           "[--size WxH] [--overlays LIST] [--skinning lbs|dq] [--wav OUT]"),
        .summary = QStringLiteral("frames of a presentation as PNG"),
        .description = QStringLiteral(
            "Plays a presentation headless and draws its frames at the times given (--at) or "
            "at a frame rate up to a time (--fps and --until) as PNG files frame-T.png in "
            "DIR, with OpenGL; on a machine without a display it starts a private Xvfb. The "
            "camera is the script's, or frames everybody at the start."),
        .options =
            {
                QCommandLineOption(QStringLiteral("at"),
                                   QStringLiteral("The times of the frames in seconds, "
                                                  "comma-separated."),
                                   QStringLiteral("times")),
                QCommandLineOption(QStringLiteral("fps"),
                                   QStringLiteral("Frames per second, from 0 to --until."),
                                   QStringLiteral("n")),
                QCommandLineOption(QStringLiteral("until"),
                                   QStringLiteral("The last time in seconds (with --fps)."),
                                   QStringLiteral("s")),
                QCommandLineOption(QStringLiteral("out"),
                                   QStringLiteral("The folder the frames go to."),
                                   QStringLiteral("dir")),
                QCommandLineOption(QStringLiteral("input"),
                                   QStringLiteral("The user's input: a file of timed events."),
                                   QStringLiteral("in")),
                QCommandLineOption(QStringLiteral("size"),
                                   QStringLiteral("The size of the frames in pixels."),
                                   QStringLiteral("wxh"), QStringLiteral("640x480")),
                QCommandLineOption(QStringLiteral("overlays"),
                                   QStringLiteral("What is drawn over the scene: "
                                                  "skeleton,gaze,subtitles,bubbles,tasks, all "
                                                  "or none."),
                                   QStringLiteral("list")),
                QCommandLineOption(QStringLiteral("skinning"),
                                   QStringLiteral("lbs (linear blend) or dq (dual quaternion)."),
                                   QStringLiteral("method"), QStringLiteral("lbs")),
                QCommandLineOption(QStringLiteral("wav"),
                                   QStringLiteral("Writes the speech track up to the last "
                                                  "frame (22050 Hz mono, 16 bit) to this WAVE "
                                                  "file, aligned with the frames' times."),
                                   QStringLiteral("out")),
            },
        .arguments = {{QStringLiteral("FILE"), QStringLiteral("the script")}},
        .exitStatus = QStringLiteral("the script has errors or a frame cannot be drawn "
                                     "or written."),
        .takesDataDir = true,
        .optionValues = {{QStringLiteral("skinning"),
                          {QStringLiteral("lbs"), QStringLiteral("dq")}},
                         {QStringLiteral("overlays"),
                          {QStringLiteral("all"), QStringLiteral("none"),
                           QStringLiteral("skeleton"), QStringLiteral("gaze"),
                           QStringLiteral("subtitles"), QStringLiteral("bubbles"),
                           QStringLiteral("tasks")}}},
    };
    return c;
}

int render(int argc, char **argv)
{
    // The arguments are checked before a display is looked for (or started).
    QStringList args;
    for (int i = 2; i < argc; ++i) // past "mpml3d render"
        args << QString::fromLocal8Bit(argv[i]);
    CommandLine line(renderCommand());
    if (const auto status = line.parse(args)) return *status;
    const QString input = line.value(QStringLiteral("input")),
                  out = line.value(QStringLiteral("out")), wav = line.value(QStringLiteral("wav"));
    QString error;
    QList<double> times;
    double fps = 0, until = -1;
    QSize size(640, 480);
    viewport::OverlayOptions overlays;
    auto skinning = viewport::SceneRenderer::Skinning::LinearBlend;
    for (const QString &at : line.values(QStringLiteral("at"))) {
        const auto v = parseNumberListOption(u"--at", at, kTime, error);
        if (!v) return line.usageError(error);
        times << *v;
    }
    if (line.isSet(QStringLiteral("fps"))) {
        const auto v = parseNumberOption(u"--fps", line.value(QStringLiteral("fps")), kFps, error);
        if (!v) return line.usageError(error);
        fps = *v;
    }
    if (line.isSet(QStringLiteral("until"))) {
        const auto v =
            parseNumberOption(u"--until", line.value(QStringLiteral("until")), kUntil, error);
        if (!v) return line.usageError(error);
        until = *v;
    }
    if (line.isSet(QStringLiteral("size"))) {
        const QString value = line.value(QStringLiteral("size"));
        const QStringList wh = value.split(u'x');
        const auto w =
            wh.size() == 2 ? parseNumberOption(u"--size", wh[0], kSide, error) : std::nullopt;
        const auto h = w ? parseNumberOption(u"--size", wh[1], kSide, error) : std::nullopt;
        if (!w || !h)
            return line.usageError(QStringLiteral("--size takes WIDTHxHEIGHT, whole numbers of "
                                                  "%1 to %2 pixels such as 640x480, not '%3'")
                                       .arg(kSide.min)
                                       .arg(kSide.max)
                                       .arg(value));
        size = QSize(int(*w), int(*h));
    }
    if (line.isSet(QStringLiteral("skinning"))) {
        const QString v = line.value(QStringLiteral("skinning"));
        if (v != u"lbs" && v != u"dq")
            return line.usageError(
                QStringLiteral("--skinning takes lbs (linear blend) or dq (dual quaternion), "
                               "not '%1'")
                    .arg(v));
        skinning = v == u"dq" ? viewport::SceneRenderer::Skinning::DualQuaternion
                              : viewport::SceneRenderer::Skinning::LinearBlend;
    }
    if (line.isSet(QStringLiteral("overlays"))) {
        const auto o = viewport::parseOverlays(line.value(QStringLiteral("overlays")), &error);
        if (!o) return line.usageError(error);
        overlays = *o;
    }
    const QStringList files = line.positionalArguments();
    if (files.size() > 1) return line.usageError(QStringLiteral("render takes one script"));
    const QString file = files.value(0);
    if ((fps > 0) != (until >= 0))
        return line.usageError(
            QStringLiteral("--fps and --until go together: --fps 25 --until 10"));
    for (qint64 k = 0; fps > 0 && double(k) / fps <= until + 1e-9; ++k)
        times << double(k) / fps;
    if (file.isEmpty() || out.isEmpty() || times.isEmpty())
        return line.usageError(
            QStringLiteral("render needs a script, the times (--at, or --fps and --until) and "
                           "--out DIR"));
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
