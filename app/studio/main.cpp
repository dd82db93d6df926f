// mpml3d-studio: the IDE. `--play FILE [--input IN]` opens only the player window.
#include "cli/play.h"
#include "editor/mainwindow.h"

#include "mpml/datadirs.h"

#include <QApplication>
#include <QCommandLineParser>
#include <QFileInfo>
#include <QSettings>

#include <cstdio>

namespace {

void nameApplication()
{
    QCoreApplication::setApplicationName(QStringLiteral("MPML3D Studio"));
    QCoreApplication::setOrganizationName(QStringLiteral("MPML3D"));
    QCoreApplication::setApplicationVersion(QStringLiteral(MPML3D_VERSION));
}

const QCommandLineOption kRun(QStringLiteral("run"),
                              QStringLiteral("Plays the (last) file at once."));
const QCommandLineOption
    kRecovery(QStringLiteral("recovery-dir"),
              QStringLiteral("Keeps the recovery copies of unsaved work in DIR."),
              QStringLiteral("dir"));
const QCommandLineOption kData(QStringLiteral("data-dir"),
                               QStringLiteral("Takes the shipped characters, examples and "
                                              "documentation from DIR (as MPML3D_DATA_DIR does)."),
                               QStringLiteral("dir"));

/// The IDE's options. --play FILE ... (the player window alone) is read before them.
void defineOptions(QCommandLineParser &parser)
{
    parser.setApplicationDescription(
        QStringLiteral("MPML3D Studio: write, play and debug MPML3D presentations and the "
                       "gesture catalogs of their agents.\n"
                       "mpml3d-studio --play FILE [--input IN] [--speed S] [--overlays LIST] "
                       "opens only the player window (mpml3d play --help).\n"
                       "Exit status: 0 ok, 1 problems found, 2 a wrong command line."));
    parser.addPositionalArgument(QStringLiteral("FILE"), QStringLiteral("Scripts to open."),
                                 QStringLiteral("[FILE...]"));
    parser.addOptions({kRun, kRecovery, kData});
    parser.addHelpOption();
    parser.addVersionOption();
}

} // namespace

int main(int argc, char **argv)
{
    // The command line is read before the GUI application exists: help, the version and
    // what is wrong with it need no display.
    QStringList args;
    for (int i = 0; i < argc; ++i)
        args << QString::fromLocal8Bit(argv[i]);
    QCommandLineParser parser;
    defineOptions(parser);
    if (args.value(1) == u"--play") { // the player window alone, as `mpml3d play`
        nameApplication();
        return mpml3d::cli::play(argc, argv);
    }
    if (!parser.parse(args)) {
        std::fprintf(stderr, "mpml3d-studio: %s\nTry 'mpml3d-studio --help' for more.\n",
                     qPrintable(parser.errorText()));
        return 2;
    }
    if (parser.isSet(QStringLiteral("help")) || parser.isSet(QStringLiteral("version"))) {
        QCoreApplication core(argc, argv);
        nameApplication();
        parser.process(core); // prints and exits
        return 0;
    }
    QApplication app(argc, argv);
    nameApplication();
    const QCommandLineOption &dataOption = kData;
    if (parser.isSet(dataOption)) {
        if (!QFileInfo(parser.value(dataOption)).isDir()) {
            std::fprintf(stderr, "mpml3d-studio: --data-dir takes a folder, and %s is none\n",
                         qPrintable(parser.value(dataOption)));
            return 2;
        }
        mpml3d::DataDirs::setOverride(parser.value(dataOption));
    }
    const QString recoveryFolder = parser.value(kRecovery);
    const QStringList files = parser.positionalArguments();
    const bool run = parser.isSet(kRun);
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
