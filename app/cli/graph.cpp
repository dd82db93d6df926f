// `mpml3d graph`: the plot graph of a script as DOT, SVG (Graphviz's dot, run as its own
// process) or JSON.
#include "graph.h"

#include "presentation.h"

#include "formats/resourcecache.h"
#include "mpml/diagnostic.h"
#include "mpml/parser.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "plot/graph.h"

#include <QProcess>
#include <QStandardPaths>

#include <cstdio>

namespace mpml3d::cli {

namespace {

/// How long dot may take to lay out a graph before it is given up on.
constexpr int kDotTimeoutMs = 120000;

int fail(const QString &message)
{
    writeText(stderr, QStringLiteral("mpml3d graph: ") + message + u'\n');
    return 1;
}

/// SVG of `dot` by Graphviz's dot program, or an empty array after writing why not.
QByteArray runDot(const QString &dot, int *status)
{
    *status = 1;
    const QString program = QStandardPaths::findExecutable(QStringLiteral("dot"));
    if (program.isEmpty()) {
        fail(QStringLiteral("--format svg needs Graphviz's dot program, which is not on the "
                            "PATH; install Graphviz (the graphviz package) or use --format dot "
                            "and lay it out elsewhere"));
        return {};
    }
    QProcess p;
    p.start(program, {QStringLiteral("-Tsvg")});
    if (!p.waitForStarted(30000)) {
        fail(QStringLiteral("cannot start %1: %2").arg(program, p.errorString()));
        return {};
    }
    p.write(dot.toUtf8());
    p.closeWriteChannel();
    if (!p.waitForFinished(kDotTimeoutMs)) {
        p.kill();
        p.waitForFinished(30000);
        fail(QStringLiteral("%1 did not finish the layout within %2 seconds")
                 .arg(program)
                 .arg(kDotTimeoutMs / 1000));
        return {};
    }
    if (p.exitStatus() != QProcess::NormalExit || p.exitCode() != 0) {
        const QString why = QString::fromUtf8(p.readAllStandardError()).trimmed();
        fail(QStringLiteral("%1 failed (%2)%3")
                 .arg(program,
                      p.exitStatus() == QProcess::NormalExit
                          ? QStringLiteral("exit status %1").arg(p.exitCode())
                          : QStringLiteral("it crashed"),
                      why.isEmpty() ? QString() : QStringLiteral(": ") + why));
        return {};
    }
    *status = 0;
    return p.readAllStandardOutput();
}

} // namespace

const Command &graphCommand()
{
    static const Command c{
        .name = QStringLiteral("graph"),
        .synopsis = QStringLiteral("FILE [--format dot|svg|json]"),
        .summary = QStringLiteral("the plot graph: tasks in lanes by manager, perceptions, "
                                  "every link"),
        .description = QStringLiteral(
            "Prints the plot graph of an MPML3D script: its tasks in lanes by task manager "
            "(with priorities), their containers and actions, its perceptions, and every "
            "link (startImmediately, startOn and stopOn on begin, end, words, gesture phases "
            "and perceptions, scene.startTask and stopTask). A reference that does not "
            "resolve is a broken edge to or from nothing. A script with errors still gets "
            "its graph; the diagnostics go to stderr and the exit status is 1."),
        .options = {QCommandLineOption(
            QStringLiteral("format"),
            QStringLiteral("dot (Graphviz source, the default: it needs no other program), "
                           "svg (laid out by Graphviz's dot program) or json (nodes with id, "
                           "kind, name, key, line, manager, priority, parent; edges with kind, "
                           "point, from, to, label, line, broken, unresolved)."),
            QStringLiteral("format"), QStringLiteral("dot"))},
        .arguments = {{QStringLiteral("FILE"), QStringLiteral("the script")}},
        .exitStatus = QStringLiteral("the script has errors (the graph is still "
                                     "printed) or svg cannot be made."),
        .takesDataDir = true,
        .optionValues = {{QStringLiteral("format"),
                          {QStringLiteral("dot"), QStringLiteral("svg"), QStringLiteral("json")}}},
    };
    return c;
}

int graph(const QStringList &args)
{
    CommandLine line(graphCommand());
    if (const auto status = line.parse(args)) return *status;
    const QString kind = line.value(QStringLiteral("format"));
    if (kind != u"dot" && kind != u"svg" && kind != u"json")
        return line.usageError(
            QStringLiteral("--format takes dot, svg or json, not '%1'").arg(kind));
    const QStringList files = line.positionalArguments();
    if (files.size() != 1) return line.usageError(QStringLiteral("graph needs one script"));

    const ResourceLocator resources;
    formats::ResourceCache cache;
    cache.setWatching(false);
    ValidatorOptions checking;
    checking.resources = &resources;
    checking.cache = &cache;
    const CheckResult r = Validator().check(Parser().parseFile(files.front()), checking);
    const bool errors = hasErrors(r.diagnostics);
    if (!r.diagnostics.isEmpty())
        writeText(stderr, formatDiagnosticsText(files.front(), r.diagnostics));
    if (!r.plot) return fail(QStringLiteral("%1 has no plot to draw").arg(files.front()));

    const plot::Graph g = plot::buildGraph(*r.plot);
    if (kind == u"json") {
        const QByteArray json = plot::toJson(g, *r.plot);
        std::fwrite(json.constData(), 1, size_t(json.size()), stdout);
    } else if (kind == u"dot") {
        writeText(stdout, plot::toDot(g, *r.plot));
    } else {
        int status = 0;
        const QByteArray svg = runDot(plot::toDot(g, *r.plot), &status);
        if (status != 0) return status;
        std::fwrite(svg.constData(), 1, size_t(svg.size()), stdout);
    }
    std::fflush(stdout);
    return errors ? 1 : 0;
}

} // namespace mpml3d::cli
