// `mpml3d help`, the man page and the bash completion, and the commands that only print:
// schema, reference, paths.
#include "help.h"

#include "anim.h"
#include "check.h"
#include "graph.h"
#include "import.h"
#include "modules.h"
#include "presentation.h"
#include "run.h"

#include "mpml/datadirs.h"
#include "mpml/reference.h"
#include "mpml/schema.h"

#include <QDir>

#include <cstdio>

namespace mpml3d::cli {

namespace {

const Command &schemaCommand()
{
    static const Command c{
        .name = QStringLiteral("schema"),
        .summary = QStringLiteral("print the XML Schema of the dialect"),
        .description = QStringLiteral("Prints the W3C XML Schema of the MPML3D dialect, "
                                      "generated from the language's registry."),
    };
    return c;
}

const Command &referenceCommand()
{
    static const Command c{
        .name = QStringLiteral("reference"),
        .summary = QStringLiteral("print the language reference (Markdown)"),
        .description = QStringLiteral("Prints the language reference in Markdown, generated "
                                      "from the language's registry (the IDE's F1 help)."),
    };
    return c;
}

const Command &pathsCommand()
{
    static const Command c{
        .name = QStringLiteral("paths"),
        .summary = QStringLiteral("where the shipped characters, examples and documentation are"),
        .description = QStringLiteral(
            "Prints the data folder in use and where it came from (--data-dir, "
            "MPML3D_DATA_DIR, installed beside the program, or the source tree of a build "
            "tree), then the folder of each kind of data."),
        .exitStatus = QStringLiteral("no data folder is found."),
        .takesDataDir = true,
    };
    return c;
}

const Command &helpCommand()
{
    static const Command c{
        .name = QStringLiteral("help"),
        .synopsis = QStringLiteral("[COMMAND] [--man | --completion]"),
        .summary = QStringLiteral("this list, a command's help, the man page or the bash "
                                  "completion"),
        .description = QStringLiteral(
            "Without arguments lists the commands; with one, prints its help (as COMMAND "
            "--help does). --man prints the man page, --completion the bash completion "
            "script, both generated from the commands' definitions."),
        .options =
            {
                QCommandLineOption(QStringLiteral("man"),
                                   QStringLiteral("Prints the man page (troff).")),
                QCommandLineOption(QStringLiteral("completion"),
                                   QStringLiteral("Prints the bash completion script.")),
            },
        .arguments = {{QStringLiteral("[COMMAND]"), QStringLiteral("the command"), {}}},
    };
    return c;
}

QString overview(const QList<const Command *> &commands)
{
    QString text = QStringLiteral("Usage: mpml3d <command> [options] [arguments]\n"
                                  "       mpml3d <command> --help\n"
                                  "       mpml3d --version\n\nCommands:\n");
    for (const Command *c : commands)
        text += wrapCommand((c->name + u' ' + c->synopsis).trimmed(), 2, 6) +
                QStringLiteral("      %1\n").arg(c->summary);
    text += QStringLiteral("\nExit status:\n") + exitStatusTable(QString());
    text += QStringLiteral("\nThe shipped data is found beside the program; MPML3D_DATA_DIR or "
                           "--data-dir DIR\npoints elsewhere (mpml3d paths shows where).\n");
    return text;
}

bool simpleCommand(const Command &command, const QStringList &args, int *status)
{
    CommandLine line(command);
    if (const auto s = line.parse(args)) {
        *status = *s;
        return false;
    }
    if (!line.positionalArguments().isEmpty()) {
        *status = line.usageError(QStringLiteral("%1 takes no arguments").arg(command.name));
        return false;
    }
    return true;
}

} // namespace

QList<const Command *> allCommands()
{
    QList<const Command *> all{&checkCommand(), &runCommand(), &graphCommand(), &importCommand()};
    all += animCommands();
    all += guiCommands();
    all += {&schemaCommand(), &referenceCommand(), &pathsCommand(), &helpCommand()};
    return all;
}

int help(const QStringList &args)
{
    CommandLine line(helpCommand());
    if (const auto status = line.parse(args)) return *status;
    const QList<const Command *> commands = allCommands();
    if (line.isSet(QStringLiteral("man"))) {
        writeText(stdout, manPage(commands, versionText().section(u' ', 1).trimmed()));
        return ExitOk;
    }
    if (line.isSet(QStringLiteral("completion"))) {
        writeText(stdout, bashCompletion(commands));
        return ExitOk;
    }
    const QString name = line.positionalArguments().join(u' ');
    if (name.isEmpty()) {
        writeText(stdout, overview(commands));
        return ExitOk;
    }
    for (const Command *c : commands)
        if (c->name == name) {
            writeText(stdout, helpText(*c));
            return ExitOk;
        }
    return line.usageError(QStringLiteral("no command '%1'").arg(name));
}

int unknownCommand(const QString &message)
{
    writeText(stderr, QStringLiteral("mpml3d: ") + message + QStringLiteral("\n\n") +
                          overview(allCommands()));
    return ExitUsage;
}

int schema(const QStringList &args)
{
    int status = ExitOk;
    if (!simpleCommand(schemaCommand(), args, &status)) return status;
    const QByteArray xsd = generateXsd();
    std::fwrite(xsd.constData(), 1, size_t(xsd.size()), stdout);
    std::fflush(stdout);
    return ExitOk;
}

int reference(const QStringList &args)
{
    int status = ExitOk;
    if (!simpleCommand(referenceCommand(), args, &status)) return status;
    const QByteArray md = generateReference();
    std::fwrite(md.constData(), 1, size_t(md.size()), stdout);
    std::fflush(stdout);
    return ExitOk;
}

int paths(const QStringList &args)
{
    int status = ExitOk;
    if (!simpleCommand(pathsCommand(), args, &status)) return status;
    const DataDirs::Root root = DataDirs::root();
    if (root.path.isEmpty()) {
        writeText(stderr, QStringLiteral("mpml3d paths: no data folder: the program is not "
                                         "installed with its share/mpml3d-studio; set %1 or "
                                         "pass --data-dir\n")
                              .arg(QString::fromLatin1(DataDirs::environmentVariable())));
        return ExitProblems;
    }
    using Kind = DataDirs::Kind;
    writeText(stdout,
              QStringLiteral("data\t%1\t(%2)\ncharacters\t%3\nexamples\t%4\ndoc\t%5\nschema\t%6\n")
                  .arg(root.path, DataDirs::originName(root.origin),
                       DataDirs::path(Kind::Characters), DataDirs::path(Kind::Examples),
                       DataDirs::path(Kind::Documentation), DataDirs::path(Kind::Schema)));
    return ExitOk;
}

} // namespace mpml3d::cli
