// `mpml3d play` (and `mpml3d-studio --play`): the presentation in the player window.
#include "play.h"

#include "options.h"
#include "presentation.h"

#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "viewport/playerwindow.h"

#include <QApplication>

#include <cstdio>
#include <variant>

namespace mpml3d::cli {

namespace {

struct PlayOptions
{
    QString file, input;
    double speed = 1;
    viewport::OverlayOptions overlays;
};

/// The options of play, or the status to exit with now (after --help, or a usage error
/// written to stderr).
std::variant<PlayOptions, int> parsePlayOptions(const QStringList &args)
{
    CommandLine line(playCommand());
    if (const auto status = line.parse(args)) return *status;
    PlayOptions o;
    QString error;
    o.input = line.value(QStringLiteral("input"));
    if (line.isSet(QStringLiteral("speed"))) {
        const auto s =
            parseNumberOption(u"--speed", line.value(QStringLiteral("speed")),
                              {0.1, 2, false, false, "the speed (0.1 is slow motion)"}, error);
        if (!s) return line.usageError(error);
        o.speed = *s;
    }
    if (line.isSet(QStringLiteral("overlays"))) {
        const auto overlays =
            viewport::parseOverlays(line.value(QStringLiteral("overlays")), &error);
        if (!overlays) return line.usageError(error);
        o.overlays = *overlays;
    }
    const QStringList files = line.positionalArguments();
    if (files.size() != 1) return line.usageError(QStringLiteral("play needs one script"));
    o.file = files.front();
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

const Command &playCommand()
{
    static const Command c{
        .name = QStringLiteral("play"),
        .synopsis = QStringLiteral("FILE [--input IN] [--speed S] [--overlays LIST]"),
        .summary = QStringLiteral("the presentation in a window, in real time"),
        .description = QStringLiteral(
            "Plays a presentation in the player window, in real time, with the viewport and "
            "the transport controls. A character saved while it plays is taken up."),
        .options =
            {
                QCommandLineOption(QStringLiteral("input"),
                                   QStringLiteral("The user's input: a file of timed events."),
                                   QStringLiteral("in")),
                QCommandLineOption(QStringLiteral("speed"),
                                   QStringLiteral("The speed, 0.1 (slow motion) to 2."),
                                   QStringLiteral("s"), QStringLiteral("1")),
                QCommandLineOption(QStringLiteral("overlays"),
                                   QStringLiteral("What is drawn over the scene: "
                                                  "skeleton,gaze,subtitles,bubbles,tasks, all "
                                                  "or none."),
                                   QStringLiteral("list")),
            },
        .arguments = {{QStringLiteral("FILE"), QStringLiteral("the script")}},
        .exitStatus = QStringLiteral("the script has errors."),
        .takesDataDir = true,
        .optionValues = {{QStringLiteral("overlays"),
                          {QStringLiteral("all"), QStringLiteral("none"),
                           QStringLiteral("skeleton"), QStringLiteral("gaze"),
                           QStringLiteral("subtitles"), QStringLiteral("bubbles"),
                           QStringLiteral("tasks")}}},
    };
    return c;
}

int playWindow(QApplication &app, const QStringList &args)
{
    const auto options = parsePlayOptions(args);
    if (const int *status = std::get_if<int>(&options)) return *status;
    return playWindow(app, std::get<PlayOptions>(options));
}

int play(int argc, char **argv)
{
    // The arguments are checked before the application exists: a mistake is reported
    // without a display.
    QStringList args;
    for (int i = 2; i < argc; ++i)
        args << QString::fromLocal8Bit(argv[i]);
    const auto options = parsePlayOptions(args);
    if (const int *status = std::get_if<int>(&options)) return *status;
    QApplication app(argc, argv);
    return playWindow(app, std::get<PlayOptions>(options));
}

} // namespace mpml3d::cli
