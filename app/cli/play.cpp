// `mpml3d play` (and `mpml3d-studio --play`): the presentation in the player window.
#include "play.h"

#include "options.h"
#include "presentation.h"

#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "viewport/playerwindow.h"

#include <QApplication>

#include <cstdio>

namespace mpml3d::cli {

namespace {

struct PlayOptions
{
    QString file, input;
    double speed = 1;
    viewport::OverlayOptions overlays;
};

/// The options of play, or nullopt after writing what is wrong (and `usage`) to stderr.
std::optional<PlayOptions> parsePlayOptions(const QStringList &args, const char *usage)
{
    PlayOptions o;
    const auto bad = [usage](const QString &message) -> std::optional<PlayOptions> {
        writeText(stderr, QStringLiteral("mpml3d play: ") + message + u'\n' +
                              QString::fromUtf8(usage) + u'\n');
        return std::nullopt;
    };
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        const bool takesValue = a == u"--input" || a == u"--speed" || a == u"--overlays";
        if (takesValue && i + 1 >= args.size()) return bad(a + QStringLiteral(" needs a value"));
        QString error;
        if (a == u"--input") {
            o.input = args[++i];
        } else if (a == u"--speed") {
            const auto s = parseNumberOption(
                a, args[++i], {0.1, 2, false, false, "the speed (0.1 is slow motion)"}, error);
            if (!s) return bad(error);
            o.speed = *s;
        } else if (a == u"--overlays") {
            const auto overlays = viewport::parseOverlays(args[++i], &error);
            if (!overlays) return bad(error);
            o.overlays = *overlays;
        } else if (a.startsWith(u'-')) {
            return bad(QStringLiteral("unknown option ") + a);
        } else {
            o.file = a;
        }
    }
    if (o.file.isEmpty()) return bad(QStringLiteral("play needs a script"));
    return o;
}

int playWindow(QApplication &app, const PlayOptions &o)
{
    const ResourceLocator resources;
    // Watched: a character saved while the window plays is taken up by the running player,
    // and a restart reads what changed.
    formats::ResourceCache cache;
    player::Player::Options options;
    options.cache = &cache;
    viewport::PlayerWindow window(
        [&] { return loadPresentation(o.file, o.input, options, resources); });
    if (!window.restart()) return 1; // the diagnostics went to stderr
    window.setWindowTitle(QStringLiteral("MPML3D Player - %1").arg(o.file));
    window.setSpeed(o.speed);
    window.setOverlays(o.overlays);
    window.show();
    return app.exec();
}

} // namespace

int playWindow(QApplication &app, const QStringList &args, const char *usage)
{
    const auto options = parsePlayOptions(args, usage);
    return options ? playWindow(app, *options) : 2;
}

int play(int argc, char **argv)
{
    // The arguments are checked before the application exists: a mistake is reported
    // without a display.
    QStringList args;
    for (int i = 2; i < argc; ++i)
        args << QString::fromLocal8Bit(argv[i]);
    const auto options = parsePlayOptions(
        args, "usage: mpml3d play FILE [--input IN] [--speed S] [--overlays LIST]");
    if (!options) return 2;
    QApplication app(argc, argv);
    return playWindow(app, *options);
}

} // namespace mpml3d::cli
