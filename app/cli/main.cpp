// mpml3d: check, inspect and (in later versions) run MPML3D presentations headless.
#include "anim.h"
#include "formats/catalogcheck.h"
#include "formats/importer.h"
#include "formats/readfile.h"
#include "formats/resourcecache.h"
#include "graph.h"
#include "modules.h"
#include "mpml/catalogdiagnostics.h"
#include "mpml/diagnostic.h"
#include "mpml/parser.h"
#include "mpml/reference.h"
#include "mpml/resources.h"
#include "mpml/schema.h"
#include "mpml/validator.h"
#include "options.h"
#include "player/player.h"
#include "presentation.h"
#include "soundtrack.h"

#include <QCoreApplication>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QStringList>

#include <cstdio>

using namespace mpml3d;
using mpml3d::cli::NumberRange;
using mpml3d::cli::parseNumberOption;

namespace {

const char *const kUsage =
    "usage: mpml3d <command> [options]\n"
    "\n"
    "commands:\n"
    "  check FILE... [--format text|json]   check scripts and gesture catalogs; exit\n"
    "                                       status 1 on any error\n"
    "  run FILE [--input IN] [--until S] [--seed N] [--step S] [--trace OUT]\n"
    "                                       play a presentation headless; the trace\n"
    "                                       (JSON Lines) goes to OUT or stdout\n"
    "  graph FILE [--format dot|svg|json]   the plot graph: tasks in lanes by manager,\n"
    "                                       perceptions and every link (dot by default;\n"
    "                                       svg runs Graphviz's dot); exit status 1 when\n"
    "                                       the script has errors, the graph still printed\n"
    "  import IN --out DIR [--scale S]      import a character or animation (BVH, glTF,\n"
    "                                       FBX, Collada...) into native model, mesh and\n"
    "                                       animation files in DIR\n"
    "  anim weights|sample|transition|trigger CATALOG ...\n"
    "                                       inspect gesture catalogs and the animation\n"
    "                                       engine (mpml3d anim help)\n"
    "  render FILE (--at T1,T2 | --fps N --until S) --out DIR\n"
    "         [--input IN] [--size WxH] [--overlays LIST] [--skinning lbs|dq]\n"
    "                                       frames of a presentation as PNG (OpenGL; with\n"
    "                                       no display it starts a private Xvfb)\n"
    "  play FILE [--input IN] [--speed S] [--overlays LIST]\n"
    "                                       the presentation in a window, in real time\n"
    "                                       LIST: skeleton,gaze,subtitles,bubbles,tasks,\n"
    "                                       all or none\n"
    "  schema                               print the XML Schema of the dialect\n"
    "  reference                            print the language reference (Markdown)\n"
    "  help                                 this text\n";

void write(FILE *f, const QByteArray &bytes)
{
    std::fwrite(bytes.constData(), 1, size_t(bytes.size()), f);
    std::fflush(f);
}

int usageError(const QString &message)
{
    write(stderr, ("mpml3d: " + message + "\n\n").toUtf8() + kUsage);
    return 2;
}

/// Holds `document` until the process ends, in place of the one held before (freed now,
/// so that the next file's parse reuses its memory). Freeing the document of a large
/// script costs a few percent of its check, where the system takes all the memory back
/// at once when the process ends. Held from a global that is never destroyed, so that a
/// leak checker sees it held, not lost.
void keepUntilExit(std::shared_ptr<const Document> document)
{
    static auto *held = new std::shared_ptr<const Document>;
    *held = std::move(document);
}

/// Whether the file at `path` is a gestures file (a <Gestures> root, found in its first
/// 64 KiB) rather than a script.
bool isCatalogFile(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) && formats::isCatalogXml(f.read(64 * 1024));
}

/// A gestures file's catalog checks, as `check` reports them.
CheckResult checkCatalog(const QString &path)
{
    CheckResult r;
    const formats::FileRead read = formats::readFileBounded(path, ParseLimits().maxBytes);
    if (!read.ok()) { // the script path says what is wrong with the file
        return Validator().check(Parser().parseFile(path), ValidatorOptions{});
    }
    const CatalogCheck c =
        checkCatalogText(QString::fromUtf8(read.bytes), path, formats::catalogFilesBeside(path));
    r.document = c.document;
    r.diagnostics = c.diagnostics;
    r.omitted = c.omitted;
    return r;
}

int check(const QStringList &args)
{
    QString format = QStringLiteral("text");
    QStringList files;
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        if (a == u"--format" && i + 1 < args.size())
            format = args[++i];
        else if (a.startsWith(QStringLiteral("--format=")))
            format = a.mid(9);
        else if (a.startsWith(u'-'))
            return usageError(QStringLiteral("unknown option %1").arg(a));
        else
            files << a;
    }
    if (format != u"text" && format != u"json")
        return usageError(QStringLiteral("--format takes text or json"));
    if (files.isEmpty()) return usageError(QStringLiteral("check needs at least one file"));
    const ResourceLocator resources;
    // One cache for the run: files named twice (two humans of one character, several
    // scripts) are read once. Nothing changes under a one-shot command: no watching.
    formats::ResourceCache cache;
    cache.setWatching(false);
    bool errors = false;
    int errorCount = 0, warningCount = 0;
    QJsonArray all;
    for (const QString &file : files) {
        ValidatorOptions checking;
        checking.resources = &resources;
        checking.cache = &cache;
        checking.plot = false; // only the diagnostics are reported
        CheckResult r = isCatalogFile(file) ? checkCatalog(file)
                                            : Validator().check(Parser().parseFile(file), checking);
        errors = errors || hasErrors(r.diagnostics);
        errorCount += int(r.count(Severity::Error));
        warningCount += int(r.count(Severity::Warning));
        if (format == u"json") {
            const QJsonArray part =
                QJsonDocument::fromJson(formatDiagnosticsJson(file, r.diagnostics)).array();
            for (const QJsonValue &v : part)
                all.append(v);
        } else {
            write(stdout, formatDiagnosticsText(file, r.diagnostics).toUtf8());
        }
        keepUntilExit(std::move(r.document));
    }
    if (format == u"json")
        write(stdout, QJsonDocument(all).toJson(QJsonDocument::Indented));
    else
        write(stderr, QStringLiteral("%1 file%2 checked: %3 error%4, %5 warning%6\n")
                          .arg(files.size())
                          .arg(files.size() == 1 ? "" : "s")
                          .arg(errorCount)
                          .arg(errorCount == 1 ? "" : "s")
                          .arg(warningCount)
                          .arg(warningCount == 1 ? "" : "s")
                          .toUtf8());
    return errors ? 1 : 0;
}

// The ranges of the numeric options of run. A step below 0.1 ms or a time past a billion
// seconds would make a run that never ends (or time that stops advancing in doubles).
const NumberRange kUntil{0, 1e9, false, false, "the last time in seconds"};
const NumberRange kStep{1e-4, 1, false, false, "the simulation step in seconds"};
const NumberRange kSeed{0, 4294967295.0, false, true, "the random seed"};

int run(const QStringList &args)
{
    QString file, input, traceFile, wavFile;
    double until = 600, step = 1.0 / 60.0;
    quint32 seed = 0;
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        const bool takesValue = a == u"--input" || a == u"--trace" || a == u"--wav" ||
                                a == u"--until" || a == u"--step" || a == u"--seed";
        if (takesValue && i + 1 >= args.size())
            return usageError(QStringLiteral("%1 needs a value").arg(a));
        QString error;
        std::optional<double> number = 0.0;
        if (a == u"--input")
            input = args[++i];
        else if (a == u"--trace")
            traceFile = args[++i];
        else if (a == u"--wav")
            wavFile = args[++i];
        else if (a == u"--until" && (number = parseNumberOption(a, args[++i], kUntil, error)))
            until = *number;
        else if (a == u"--step" && (number = parseNumberOption(a, args[++i], kStep, error)))
            step = *number;
        else if (a == u"--seed" && (number = parseNumberOption(a, args[++i], kSeed, error)))
            seed = quint32(*number);
        else if (!number)
            return usageError(error);
        else if (a.startsWith(u'-'))
            return usageError(QStringLiteral("unknown option %1").arg(a));
        else
            file = a;
    }
    if (file.isEmpty()) return usageError(QStringLiteral("run needs a script"));
    const ResourceLocator resources;
    formats::ResourceCache cache;
    cache.setWatching(false);
    player::Player::Options options;
    options.cache = &cache;
    options.step = step;
    options.seed = seed;
    const auto player = cli::loadPresentation(file, input, options, resources);
    if (!player) return 1;
    // The trace goes out as it happens: a long run holds no more of it than a buffer, and
    // a run that is stopped leaves what it played.
    QFile out;
    const bool opened =
        traceFile.isEmpty()
            ? out.open(fileno(stdout), QIODevice::WriteOnly | QIODevice::Unbuffered)
            : (out.setFileName(traceFile), out.open(QIODevice::WriteOnly | QIODevice::Unbuffered));
    if (!opened) {
        write(stderr, QStringLiteral("mpml3d: cannot write %1: %2\n")
                          .arg(traceFile.isEmpty() ? QStringLiteral("stdout") : traceFile,
                               out.errorString())
                          .toUtf8());
        return 1;
    }
    player::Player &p = *player;
    player::TraceWriter writer(&out);
    p.addObserver(&writer);
    player::SpeechTrack speech;
    if (!wavFile.isEmpty()) p.addObserver(&speech);
    p.start();
    QElapsedTimer sinceFlush;
    sinceFlush.start();
    while (!p.finished() && p.time() < until - 1e-9 && !writer.failed()) {
        p.step();
        if (sinceFlush.elapsed() >= 100) {
            writer.flush();
            sinceFlush.restart();
        }
    }
    if (!writer.flush()) {
        write(stderr,
              QStringLiteral("mpml3d: cannot write %1: %2\n")
                  .arg(traceFile.isEmpty() ? QStringLiteral("stdout") : traceFile, writer.error())
                  .toUtf8());
        return 1;
    }
    // The track lasts as long as the run: to the plot's end, or --until.
    if (!wavFile.isEmpty() && !cli::writeSpeechTrack(speech, p.time(), wavFile, "run")) return 1;
    return 0;
}

int import(const QStringList &args)
{
    QString in, outDir;
    formats::ImportOptions options;
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        if ((a == u"--out" || a == u"--scale") && i + 1 >= args.size()) {
            return usageError(QStringLiteral("%1 needs a value").arg(a));
        } else if (a == u"--out") {
            outDir = args[++i];
        } else if (a == u"--scale") {
            QString error;
            const auto scale = parseNumberOption(
                a, args[++i], {0, 1e6, true, false, "the scale factor of the import"}, error);
            if (!scale) return usageError(error);
            options.scale = float(*scale);
        } else if (a.startsWith(u'-')) {
            return usageError(QStringLiteral("unknown option %1").arg(a));
        } else {
            in = a;
        }
    }
    if (in.isEmpty() || outDir.isEmpty())
        return usageError(QStringLiteral("import needs a file and --out DIR"));
    return cli::importInModule(in, outDir, options);
}

} // namespace

int main(int argc, char **argv)
{
    // Rendering needs a QGuiApplication (OpenGL), and the player window a QApplication:
    // those two commands make their own, in the GUI module. Everything else is GUI-free.
    if (argc > 1 && QByteArrayView(argv[1]) == "render") return cli::renderInModule(argc, argv);
    if (argc > 1 && QByteArrayView(argv[1]) == "play") return cli::playInModule(argc, argv);
    QCoreApplication app(argc, argv);
    QCoreApplication::setApplicationName(QStringLiteral("mpml3d"));
    QStringList args = app.arguments().mid(1);
    if (args.isEmpty()) return usageError(QStringLiteral("no command given"));
    const QString command = args.takeFirst();
    if (command == u"check") return check(args);
    if (command == u"run") return run(args);
    if (command == u"import") return import(args);
    if (command == u"graph") return cli::graph(args);
    if (command == u"anim") return cli::anim(args);
    if (command == u"schema") {
        write(stdout, generateXsd());
        return 0;
    }
    if (command == u"reference") {
        write(stdout, generateReference());
        return 0;
    }
    if (command == u"help" || command == u"--help" || command == u"-h") {
        write(stdout, kUsage);
        return 0;
    }
    return usageError(QStringLiteral("unknown command '%1'").arg(command));
}
