// `mpml3d play` (and `mpml3d-studio --play`): the presentation in the player window.
#include "play.h"

#include "presentation.h"

#include "mpml/resources.h"
#include "viewport/playerwindow.h"

#include <QApplication>

#include <cstdio>

namespace mpml3d::cli {

int playWindow(QApplication &app, const QStringList &args, const char *usage)
{
    QString file, input;
    double speed = 1;
    viewport::OverlayOptions overlays;
    for (qsizetype i = 0; i < args.size(); ++i) {
        const bool more = i + 1 < args.size();
        if (args[i] == u"--input" && more) {
            input = args[++i];
        } else if (args[i] == u"--speed" && more) {
            speed = args[++i].toDouble();
        } else if (args[i] == u"--overlays" && more) {
            QString error;
            const auto o = viewport::parseOverlays(args[++i], &error);
            if (!o) {
                std::fprintf(stderr, "%s\n", qPrintable(error));
                return 2;
            }
            overlays = *o;
        } else if (args[i].startsWith(u'-')) {
            std::fprintf(stderr, "unknown option %s\n%s\n", qPrintable(args[i]), usage);
            return 2;
        } else {
            file = args[i];
        }
    }
    if (!(speed >= 0.1 && speed <= 2)) {
        std::fprintf(stderr, "--speed takes 0.1 (slow motion) to 2\n%s\n", usage);
        return 2;
    }
    if (file.isEmpty()) {
        std::fprintf(stderr, "%s\n", usage);
        return 2;
    }
    const ResourceLocator resources;
    viewport::PlayerWindow window(
        [&] { return loadPresentation(file, input, player::Player::Options{}, resources); });
    if (!window.restart()) return 1; // the diagnostics went to stderr
    window.setWindowTitle(QStringLiteral("MPML3D Player - %1").arg(file));
    window.setSpeed(speed);
    window.setOverlays(overlays);
    window.show();
    return app.exec();
}

int play(int argc, char **argv)
{
    QApplication app(argc, argv);
    return playWindow(app, app.arguments().mid(2),
                      "usage: mpml3d play FILE [--input IN] [--speed S] [--overlays LIST]");
}

} // namespace mpml3d::cli
