// mpml3d-studio: the IDE. `--play FILE [--input IN]` opens only the player window.
#include "cli/play.h"

#include <QApplication>

#include <cstdio>

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("MPML3D Studio"));
    QApplication::setOrganizationName(QStringLiteral("MPML3D"));
    const QStringList args = app.arguments().mid(1);
    const char *usage = "usage: mpml3d-studio --play FILE [--input IN] [--speed S] "
                        "[--overlays LIST]";
    if (args.value(0) == u"--play") return mpml3d::cli::playWindow(app, args.mid(1), usage);
    // The editing IDE (issue 6) is not built yet: the player window is what there is.
    std::fprintf(stderr, "mpml3d-studio: the editor is not built yet; opening the player\n");
    return mpml3d::cli::playWindow(
        app, args.isEmpty() ? QStringList{QStringLiteral(MPML3D_DEFAULT_EXAMPLE)} : args, usage);
}
