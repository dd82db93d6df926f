// `mpml3d run`: a presentation played headless, its trace streamed as JSON Lines.
#include "run.h"

#include "options.h"
#include "presentation.h"

#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "player/player.h"
#include "player/trace.h"
#include "soundtrack.h"

#include <QElapsedTimer>
#include <QFile>

#include <cstdio>

namespace mpml3d::cli {

namespace {

// The ranges of the numeric options. A step below 0.1 ms or a time past a billion seconds
// would make a run that never ends (or time that stops advancing in doubles).
const NumberRange kUntil{0, 1e9, false, false, "the last time in seconds"};
const NumberRange kStep{1e-4, 1, false, false, "the simulation step in seconds"};
const NumberRange kSeed{0, 4294967295.0, false, true, "the random seed"};

int cannotWrite(const QString &traceFile, const QString &why)
{
    writeText(stderr, QStringLiteral("mpml3d: cannot write %1: %2\n")
                          .arg(traceFile.isEmpty() ? QStringLiteral("stdout") : traceFile, why));
    return ExitProblems;
}

} // namespace

const Command &runCommand()
{
    static const Command c{
        .name = QStringLiteral("run"),
        .synopsis = QStringLiteral("FILE [--input IN] [--until S] [--seed N] [--step S] "
                                   "[--trace OUT] [--wav OUT]"),
        .summary = QStringLiteral("play a presentation headless; its trace as JSON Lines"),
        .description = QStringLiteral(
            "Plays a presentation headless, as fast as it computes, and writes its trace (one "
            "JSON object per event, as it happens) to OUT or stdout. The same script, input "
            "and seed give the same trace."),
        .options =
            {
                QCommandLineOption(QStringLiteral("input"),
                                   QStringLiteral("The user's input: a file of timed events."),
                                   QStringLiteral("in")),
                QCommandLineOption(QStringLiteral("until"),
                                   QStringLiteral("Stops at this time in seconds."),
                                   QStringLiteral("s"), QStringLiteral("600")),
                QCommandLineOption(QStringLiteral("seed"),
                                   QStringLiteral("The random seed, a whole number."),
                                   QStringLiteral("n"), QStringLiteral("0")),
                QCommandLineOption(QStringLiteral("step"),
                                   QStringLiteral("The simulation step in seconds."),
                                   QStringLiteral("s"), QStringLiteral("0.0166667")),
                QCommandLineOption(QStringLiteral("trace"),
                                   QStringLiteral("Writes the trace to this file, not stdout."),
                                   QStringLiteral("out")),
                QCommandLineOption(QStringLiteral("wav"),
                                   QStringLiteral("Writes the speech track (22050 Hz mono, "
                                                  "16 bit, as long as the run) to this WAVE "
                                                  "file."),
                                   QStringLiteral("out")),
            },
        .arguments = {{QStringLiteral("FILE"), QStringLiteral("the script")}},
        .exitStatus = QStringLiteral("the script has errors or the trace cannot be "
                                     "written."),
        .takesDataDir = true,
    };
    return c;
}

int run(const QStringList &args)
{
    CommandLine line(runCommand());
    if (const auto status = line.parse(args)) return *status;
    double until = 600, step = 1.0 / 60.0;
    quint32 seed = 0;
    QString error;
    for (const auto &[name, range, target] :
         {std::tuple{"until", &kUntil, &until}, std::tuple{"step", &kStep, &step}}) {
        if (!line.isSet(QString::fromLatin1(name))) continue;
        const auto v = parseNumberOption(QStringLiteral("--") + QString::fromLatin1(name),
                                         line.value(QString::fromLatin1(name)), *range, error);
        if (!v) return line.usageError(error);
        *target = *v;
    }
    if (line.isSet(QStringLiteral("seed"))) {
        const auto v =
            parseNumberOption(u"--seed", line.value(QStringLiteral("seed")), kSeed, error);
        if (!v) return line.usageError(error);
        seed = quint32(*v);
    }
    const QStringList files = line.positionalArguments();
    if (files.size() != 1) return line.usageError(QStringLiteral("run needs one script"));
    const QString file = files.front(), input = line.value(QStringLiteral("input")),
                  traceFile = line.value(QStringLiteral("trace")),
                  wavFile = line.value(QStringLiteral("wav"));
    const ResourceLocator resources;
    formats::ResourceCache cache;
    cache.setWatching(false);
    player::Player::Options options;
    options.cache = &cache;
    options.step = step;
    options.seed = seed;
    const auto player = loadPresentation(file, input, options, resources);
    if (!player) return ExitProblems;
    // The trace goes out as it happens: a long run holds no more of it than a buffer, and
    // a run that is stopped leaves what it played.
    QFile out;
    const bool opened =
        traceFile.isEmpty()
            ? out.open(fileno(stdout), QIODevice::WriteOnly | QIODevice::Unbuffered)
            : (out.setFileName(traceFile), out.open(QIODevice::WriteOnly | QIODevice::Unbuffered));
    if (!opened) return cannotWrite(traceFile, out.errorString());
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
    if (!writer.flush()) return cannotWrite(traceFile, writer.error());
    // The track lasts as long as the run: to the plot's end, or --until.
    if (!wavFile.isEmpty() && !writeSpeechTrack(speech, p.time(), wavFile, "run"))
        return ExitProblems;
    return ExitOk;
}

} // namespace mpml3d::cli
