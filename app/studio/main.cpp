// mpml3d-studio: the IDE. `--play FILE [--input IN]` opens only the player window.
#include "cli/play.h"
#include "editor/mainwindow.h"

#include "mpml/datadirs.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QSettings>

#include <cstdio>

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    QApplication::setApplicationName(QStringLiteral("MPML3D Studio"));
    QApplication::setOrganizationName(QStringLiteral("MPML3D"));
    QApplication::setApplicationVersion(QStringLiteral(MPML3D_VERSION));
    const QStringList args = app.arguments().mid(1);
    if (args.value(0) == u"--play") return mpml3d::cli::playWindow(app, args.mid(1));
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("MPML3D Studio: write, play and debug MPML3D presentations and the "
                       "gesture catalogs of their agents.\n"
                       "mpml3d-studio --play FILE [--input IN] [--speed S] [--overlays LIST] "
                       "opens only the player window (mpml3d play --help)."));
    parser.addPositionalArgument(QStringLiteral("FILE"), QStringLiteral("Scripts to open."),
                                 QStringLiteral("[FILE...]"));
    const QCommandLineOption runOption(QStringLiteral("run"),
                                       QStringLiteral("Plays the (last) file at once."));
    const QCommandLineOption recoveryOption(
        QStringLiteral("recovery-dir"),
        QStringLiteral("Keeps the recovery copies of unsaved work in DIR."), QStringLiteral("dir"));
    const QCommandLineOption dataOption(
        QStringLiteral("data-dir"),
        QStringLiteral("Takes the shipped characters, examples and documentation from DIR "
                       "(as MPML3D_DATA_DIR does)."),
        QStringLiteral("dir"));
    parser.addOptions({runOption, recoveryOption, dataOption});
    parser.addHelpOption();
    parser.addVersionOption();
    if (!parser.parse(app.arguments())) {
        std::fprintf(stderr, "mpml3d-studio: %s\n\n%s", qPrintable(parser.errorText()),
                     qPrintable(parser.helpText()));
        return 2;
    }
    if (parser.isSet(QStringLiteral("help"))) parser.showHelp(0);
    if (parser.isSet(QStringLiteral("version"))) parser.showVersion();
    if (parser.isSet(dataOption)) {
        if (!QFileInfo(parser.value(dataOption)).isDir()) {
            std::fprintf(stderr, "mpml3d-studio: --data-dir takes a folder, and %s is none\n",
                         qPrintable(parser.value(dataOption)));
            return 2;
        }
        mpml3d::DataDirs::setOverride(parser.value(dataOption));
    }
    const QString recoveryFolder = parser.value(recoveryOption);
    const QStringList files = parser.positionalArguments();
    const bool run = parser.isSet(runOption);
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
            window.openExampleCopy(mpml3d::DataDirs::path(mpml3d::DataDirs::Kind::Examples) +
                                   QStringLiteral("/yuki-and-ken.mpml3d"));
    }
    settings.setValue(QStringLiteral("started"), true);
    if (run) window.play(); // --run: play the (last) file at once
    return app.exec();
}
