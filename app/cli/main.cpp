// mpml3d: check, run, render and inspect MPML3D presentations from the command line. Each
// command's definition (options, help) and work lie in its own file; help.cpp lists them.
#include "anim.h"
#include "check.h"
#include "graph.h"
#include "help.h"
#include "import.h"
#include "modules.h"
#include "presentation.h"
#include "run.h"

#include <QCoreApplication>
#include <QStringList>

#include <cstdio>

using namespace mpml3d;

int main(int argc, char **argv)
{
    // Rendering needs a QGuiApplication (OpenGL), and the player window a QApplication:
    // those two commands make their own, in the GUI module. Everything else is GUI-free.
    if (argc > 1 && QByteArrayView(argv[1]) == "render") return cli::renderInModule(argc, argv);
    if (argc > 1 && QByteArrayView(argv[1]) == "play") return cli::playInModule(argc, argv);
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("mpml3d"));
    QCoreApplication::setApplicationVersion(QStringLiteral(MPML3D_VERSION));
    QStringList args = app.arguments().mid(1);
    if (args.isEmpty()) return cli::unknownCommand(QStringLiteral("no command given"));
    const QString command = args.takeFirst();
    if (command == u"check") return cli::check(args);
    if (command == u"run") return cli::run(args);
    if (command == u"import") return cli::import(args);
    if (command == u"graph") return cli::graph(args);
    if (command == u"anim") return cli::anim(args);
    if (command == u"schema") return cli::schema(args);
    if (command == u"reference") return cli::reference(args);
    if (command == u"paths") return cli::paths(args);
    if (command == u"help") return cli::help(args);
    if (command == u"--help" || command == u"-h") return cli::help({});
    if (command == u"--version") {
        cli::writeText(stdout, cli::versionText());
        return cli::ExitOk;
    }
    return cli::unknownCommand(QStringLiteral("unknown command '%1'").arg(command));
}
