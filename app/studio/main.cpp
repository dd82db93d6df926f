// mpml3d-studio: the IDE. `--play FILE [--input IN]` opens only the player window.
#include "cli/play.h"
#include "editor/mainwindow.h"

#include <QApplication>
#include <QFileInfo>
#include <QSettings>

#include <cstdio>

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("MPML3D Studio"));
    QApplication::setOrganizationName(QStringLiteral("MPML3D"));
    const QStringList args = app.arguments().mid(1);
    if (args.value(0) == u"--play")
        return mpml3d::cli::playWindow(app, args.mid(1),
                                       "usage: mpml3d-studio --play FILE [--input IN] "
                                       "[--speed S] [--overlays LIST]");
    QString recoveryFolder;
    QStringList files;
    bool run = false;
    for (qsizetype i = 0; i < args.size(); ++i) {
        if (args[i] == u"--recovery-dir" && i + 1 < args.size()) {
            recoveryFolder = args[++i];
        } else if (args[i] == u"--run") {
            run = true;
        } else if (args[i].startsWith(u'-')) {
            std::fprintf(stderr, "usage: mpml3d-studio [FILE...] [--run] [--recovery-dir DIR]\n"
                                 "       mpml3d-studio --play FILE [--input IN] [--speed S] "
                                 "[--overlays LIST]\n");
            return 2;
        } else {
            files << args[i];
        }
    }
    mpml3d::editor::MainWindow window(recoveryFolder);
    window.show();
    window.offerRecovery(); // what a crash left unsaved, before anything else
    for (const QString &f : files)
        window.open(f);
    QSettings settings;
    if (window.documentCount() == 0) {
        // The default example on first start, as the user's copy (saving never changes the
        // shipped file); afterwards the file worked on last.
        const QStringList recent = window.recentFiles();
        const bool first = !settings.value(QStringLiteral("started")).toBool();
        if (!first && !recent.isEmpty() && QFileInfo::exists(recent.first()))
            window.open(recent.first());
        else
            window.openExampleCopy(QStringLiteral(MPML3D_DEFAULT_EXAMPLE));
    }
    settings.setValue(QStringLiteral("started"), true);
    if (run) window.play(); // --run: play the (last) file at once
    return app.exec();
}
