// `mpml3d anim ...`: inspection of gesture catalogs and the engine from the command line.
#include "anim.h"

#include "anim/inspect.h"
#include "anim/quat.h"
#include "anim/transitionmetrics.h"
#include "formats/characterloader.h"
#include "options.h"
#include "presentation.h"

#include <QFile>
#include <QSaveFile>

#include <cmath>
#include <cstdio>

namespace mpml3d::cli {

namespace {

// The ranges of the numbers that anim's arguments take.
const NumberRange kTime{0, 3600, false, false, "a time in seconds"};
const NumberRange kRate{1, 10000, false, false, "the frame rate in Hz"};
const NumberRange kScale{0, 100, true, false, "the factor on transition durations"};
const NumberRange kAdverb{-1e6, 1e6, false, false, "an adverb value"};

void out(FILE *f, const std::string &s)
{
    std::fwrite(s.data(), 1, s.size(), f);
}

int fail(const QString &message)
{
    out(stderr, ("mpml3d anim: " + message + "\n").toStdString());
    return 1;
}

bool load(const QString &path, formats::LoadedCharacter &c)
{
    formats::FormatErrors errors;
    if (formats::loadCharacter(path, c, errors)) return true;
    for (const formats::FormatError &e : errors)
        out(stderr, (e.toString() + "\n").toStdString());
    return false;
}

/// "a=0.5,b=0.2" or "0.5,0.2" into values per adverb dimension (defaults elsewhere).
bool parseAdverbs(const anim::Verb &verb, const QString &text, std::vector<float> &values,
                  QString &error)
{
    const auto &dims = verb.definition().adverbs;
    values.clear();
    for (const anim::AdverbDimension &a : dims)
        values.push_back(a.defaultValue);
    if (text.trimmed().isEmpty()) return true;
    const QStringList parts = text.split(u',', Qt::SkipEmptyParts);
    for (qsizetype i = 0; i < parts.size(); ++i) {
        const QString part = parts[i].trimmed();
        const qsizetype eq = part.indexOf(u'=');
        int dim = int(i);
        QString number = part;
        if (eq >= 0) {
            const std::string name = part.left(eq).trimmed().toStdString();
            dim = -1;
            for (size_t d = 0; d < dims.size(); ++d)
                if (dims[d].name == name) dim = int(d);
            if (dim < 0) {
                QStringList names;
                for (const anim::AdverbDimension &a : dims)
                    names << QString::fromStdString(a.name);
                error = QStringLiteral("gesture '%1' has no adverb '%2' (%3)")
                            .arg(QString::fromStdString(verb.name()), QString::fromStdString(name),
                                 names.isEmpty() ? QStringLiteral("it has none")
                                                 : "it has " + names.join(", "));
                return false;
            }
            number = part.mid(eq + 1).trimmed();
        }
        if (dim >= int(dims.size())) {
            error = QStringLiteral("'%1': the gesture has %2 adverbs (write A=V or a number per "
                                   "adverb)")
                        .arg(part)
                        .arg(dims.size());
            return false;
        }
        const auto v = parseNumberOption(
            QStringLiteral("adverb '%1'").arg(QString::fromStdString(dims[size_t(dim)].name)),
            number, kAdverb, error);
        if (!v) return false;
        values[size_t(dim)] = float(*v);
    }
    return true;
}

int gestureIndex(const anim::Character &c, const QString &name, QString &error)
{
    const int g = c.findGesture(name.toStdString());
    if (g >= 0) return g;
    QStringList names;
    for (int i = 0; i < c.gestureCount(); ++i)
        names << QString::fromStdString(c.verb(i)->name());
    error = QStringLiteral("unknown gesture '%1' (the catalog has %2)").arg(name, names.join(", "));
    return -1;
}

bool writeFile(const QString &path, const std::string &text)
{
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) ||
        f.write(text.data(), qint64(text.size())) != qint64(text.size()) || !f.commit()) {
        fail(QStringLiteral("cannot write %1: %2").arg(path, f.errorString()));
        return false;
    }
    return true;
}

std::optional<anim::TransitionVariant> variantArg(const QString &v)
{
    return anim::parseVariant(v.toStdString());
}

QList<QCommandLineOption> transitionOptions()
{
    return {
        QCommandLineOption(QStringLiteral("variant"),
                           QStringLiteral("The transition variant: C0, C1, C1A, C1AL or C1ALS "
                                          "(fade inertialization)."),
                           QStringLiteral("v"), QStringLiteral("C1AL")),
        QCommandLineOption(QStringLiteral("scale"),
                           QStringLiteral("A factor on transition durations."), QStringLiteral("s"),
                           QStringLiteral("1")),
        QCommandLineOption(QStringLiteral("rate"),
                           QStringLiteral("The frame rate of the CSV in Hz."), QStringLiteral("hz"),
                           QStringLiteral("60")),
        QCommandLineOption(QStringLiteral("csv"),
                           QStringLiteral("Writes the values to this CSV file."),
                           QStringLiteral("out")),
    };
}

const QList<std::pair<QString, QStringList>> kVariantValues{
    {QStringLiteral("variant"),
     {QStringLiteral("C0"), QStringLiteral("C1"), QStringLiteral("C1A"), QStringLiteral("C1AL"),
      QStringLiteral("C1ALS"), QStringLiteral("fade"), QStringLiteral("inertialization")}}};

const QString kCatalogArgument = QStringLiteral("a character folder or its gestures.xml");

/// --rate, --scale and --variant, shared by transition and trigger: false with `error` on a
/// bad value.
bool readTransitionOptions(const CommandLine &line, anim::TransitionSettings &settings,
                           double &rate, QString &error)
{
    if (line.isSet(QStringLiteral("variant"))) {
        const QString value = line.value(QStringLiteral("variant"));
        const auto v = variantArg(value);
        if (!v) {
            error =
                QStringLiteral("--variant takes C0, C1, C1A, C1AL or C1ALS, not '%1'").arg(value);
            return false;
        }
        settings.variant = *v;
    }
    if (line.isSet(QStringLiteral("rate"))) {
        const auto v =
            parseNumberOption(u"--rate", line.value(QStringLiteral("rate")), kRate, error);
        if (!v) return false;
        rate = *v;
    }
    if (line.isSet(QStringLiteral("scale"))) {
        const auto v =
            parseNumberOption(u"--scale", line.value(QStringLiteral("scale")), kScale, error);
        if (!v) return false;
        settings.durationScale = float(*v);
    }
    return true;
}

std::string fmt(double v)
{
    return anim::formatNumber(v);
}

const Command &weightsCommand()
{
    static const Command c{
        .name = QStringLiteral("anim weights"),
        .synopsis = QStringLiteral("CATALOG GESTURE [V1 V2 ...]"),
        .summary = QStringLiteral("the weight of each sample of a gesture at adverb values"),
        .description = QStringLiteral(
            "Prints the weight of each sample of the gesture at the adverb values given (in "
            "the order of the gesture's adverbs, or as NAME=VALUE; defaults where left out) "
            "and the keytimes there."),
        .arguments = {{QStringLiteral("CATALOG"), kCatalogArgument},
                      {QStringLiteral("GESTURE"), QStringLiteral("the gesture's name"), {}},
                      {QStringLiteral("[V1 V2 ...]"), QStringLiteral("the adverb values"), {}}},
        .optionsEndAtFirstArgument = true,
        .exitStatus = QStringLiteral("the catalog cannot be loaded or has no such "
                                     "gesture or adverb."),
    };
    return c;
}

int weights(const QStringList &argv)
{
    CommandLine line(weightsCommand());
    if (const auto status = line.parse(argv)) return *status;
    const QStringList args = line.positionalArguments();
    if (args.size() < 2)
        return line.usageError(QStringLiteral("weights needs CATALOG and GESTURE"));
    formats::LoadedCharacter c;
    if (!load(args[0], c)) return 1;
    QString error;
    const int g = gestureIndex(*c.character, args[1], error);
    if (g < 0) return fail(error);
    const anim::Verb &verb = *c.character->verb(g);
    std::vector<float> values;
    if (!parseAdverbs(verb, args.mid(2).join(u','), values, error)) return fail(error);
    anim::GestureState state(c.character->verb(g), c.character->restPose());
    state.setAdverbs(values);
    std::string s = "gesture " + verb.name() + " at";
    for (size_t d = 0; d < values.size(); ++d)
        s += " " + verb.definition().adverbs[d].name + "=" + fmt(state.adverbs()[d]);
    s += "\n";
    for (int i = 0; i < verb.sampleCount(); ++i) {
        const anim::GestureSample &sample = verb.definition().samples[size_t(i)];
        s += fmt(state.weights()[size_t(i)]) + "\t" + sample.animation + "\t(";
        for (size_t d = 0; d < sample.position.size(); ++d)
            s += (d ? " " : "") + fmt(sample.position[d]);
        s += ")\n";
    }
    s += "keytimes";
    for (int k = 0; k < verb.keytimeCount(); ++k)
        s += " " + fmt(state.keytime(k));
    s += "\n";
    out(stdout, s);
    return 0;
}

const Command &sampleCommand()
{
    static const Command c{
        .name = QStringLiteral("anim sample"),
        .synopsis = QStringLiteral("CATALOG GESTURE [--adverbs A=V,...] --at T [--csv OUT]"),
        .summary = QStringLiteral("the pose of a gesture at a time"),
        .description = QStringLiteral(
            "Prints the pose of the gesture at time T: the local rotation and translation of "
            "each joint, and its angle from the rest pose."),
        .options =
            {
                QCommandLineOption(QStringLiteral("adverbs"),
                                   QStringLiteral("The adverb values, A=V,... or V,... in the "
                                                  "order of the gesture's adverbs."),
                                   QStringLiteral("values")),
                QCommandLineOption(QStringLiteral("at"),
                                   QStringLiteral("The time in seconds into the gesture."),
                                   QStringLiteral("t")),
                QCommandLineOption(QStringLiteral("csv"),
                                   QStringLiteral("Writes the pose to this CSV file."),
                                   QStringLiteral("out")),
            },
        .arguments = {{QStringLiteral("CATALOG"), kCatalogArgument},
                      {QStringLiteral("GESTURE"), QStringLiteral("the gesture's name"), {}}},
        .exitStatus = QStringLiteral("the catalog cannot be loaded or has no such "
                                     "gesture or adverb."),
    };
    return c;
}

int sample(const QStringList &args)
{
    CommandLine line(sampleCommand());
    if (const auto status = line.parse(args)) return *status;
    const QStringList pos = line.positionalArguments();
    const QString adverbs = line.value(QStringLiteral("adverbs")),
                  csv = line.value(QStringLiteral("csv"));
    double at = -1;
    if (line.isSet(QStringLiteral("at"))) {
        QString error;
        const auto v = parseNumberOption(u"--at", line.value(QStringLiteral("at")), kTime, error);
        if (!v) return line.usageError(error);
        at = *v;
    }
    if (pos.size() != 2 || at < 0)
        return line.usageError(QStringLiteral("sample needs CATALOG GESTURE --at T"));
    formats::LoadedCharacter c;
    if (!load(pos[0], c)) return 1;
    QString error;
    const int g = gestureIndex(*c.character, pos[1], error);
    if (g < 0) return fail(error);
    std::vector<float> values;
    if (!parseAdverbs(*c.character->verb(g), adverbs, values, error)) return fail(error);
    anim::GestureState state(c.character->verb(g), c.character->restPose());
    state.setAdverbs(values);
    state.seek(float(at));
    anim::Pose pose = c.character->restPose();
    state.evaluate(pose);
    const anim::Skeleton &sk = c.character->skeleton();
    std::string s = "gesture " + state.verb().name() + " at t=" + fmt(state.time()) + " s of " +
                    fmt(state.duration()) + " s";
    const int phase = state.phase();
    if (phase >= 0) s += ", phase " + state.verb().phases()[size_t(phase)].name;
    s += "\njoint\tqw qx qy qz\tangle from rest (deg)\ttranslation\n";
    for (int j = 0; j < sk.size(); ++j) {
        const glm::quat &q = pose.rotations[size_t(j)];
        const glm::vec3 &t = pose.translations[size_t(j)];
        s += sk[j].name + "\t" + fmt(q.w) + " " + fmt(q.x) + " " + fmt(q.y) + " " + fmt(q.z) +
             "\t" + fmt(glm::degrees(anim::angleBetween(q, sk[j].rotation))) + "\t" + fmt(t.x) +
             " " + fmt(t.y) + " " + fmt(t.z) + "\n";
    }
    out(stdout, s);
    if (!csv.isEmpty() &&
        !writeFile(csv, anim::poseCsvHeader() + "\n" + anim::poseCsvRows(sk, pose, at)))
        return 1;
    return 0;
}

const Command &transitionCommand()
{
    static const Command c{
        .name = QStringLiteral("anim transition"),
        .synopsis = QStringLiteral("CATALOG --from G1@T --to G2 [--variant V] [--scale S] "
                                   "[--from-adverbs A=V,...] [--to-adverbs A=V,...] [--rate HZ] "
                                   "[--csv OUT] [--metrics]"),
        .summary = QStringLiteral("the transition from one gesture into another"),
        .description = QStringLiteral(
            "Prints the transition from G1 at time T into G2's performing phase (G2 \"rest\": "
            "the rest pose): the junction and control points, d_i and d_max. The CSV gets the "
            "values and derivatives of every channel. With --metrics it prints instead, per "
            "joint and variant (all seven unless --variant names one), d_i, d_max, the gap, "
            "the overshoot beyond [C_S, C_E] and the velocity jumps at J_S and J_E, the "
            "baselines (fade, inertialization) as they play."),
        .options =
            QList<QCommandLineOption>{
                QCommandLineOption(QStringLiteral("from"),
                                   QStringLiteral("The gesture and time it leaves, "
                                                  "GESTURE@TIME such as beat@0.4."),
                                   QStringLiteral("gesture@t")),
                QCommandLineOption(QStringLiteral("to"),
                                   QStringLiteral("The gesture it goes into."),
                                   QStringLiteral("gesture")),
                QCommandLineOption(QStringLiteral("from-adverbs"),
                                   QStringLiteral("The adverb values of the first "
                                                  "gesture, A=V,..."),
                                   QStringLiteral("values")),
                QCommandLineOption(QStringLiteral("to-adverbs"),
                                   QStringLiteral("The adverb values of the second "
                                                  "gesture, A=V,..."),
                                   QStringLiteral("values")),
                QCommandLineOption(QStringLiteral("metrics"),
                                   QStringLiteral("Prints the metrics table per joint and "
                                                  "variant instead of the description.")),
            } +
            transitionOptions(),
        .arguments = {{QStringLiteral("CATALOG"), kCatalogArgument}},
        .exitStatus = QStringLiteral("the catalog cannot be loaded or has no such "
                                     "gesture or adverb."),
        .optionValues = kVariantValues,
    };
    return c;
}

int transition(const QStringList &args)
{
    CommandLine line(transitionCommand());
    if (const auto status = line.parse(args)) return *status;
    const QStringList pos = line.positionalArguments();
    const QString from = line.value(QStringLiteral("from")), to = line.value(QStringLiteral("to")),
                  fromAdverbs = line.value(QStringLiteral("from-adverbs")),
                  toAdverbs = line.value(QStringLiteral("to-adverbs")),
                  csv = line.value(QStringLiteral("csv"));
    QString error;
    anim::TransitionSettings settings;
    double rate = 60;
    if (!readTransitionOptions(line, settings, rate, error)) return line.usageError(error);
    if (pos.size() != 1 || from.isEmpty() || to.isEmpty())
        return line.usageError(QStringLiteral("transition needs CATALOG --from G1@T --to G2"));
    const qsizetype at = from.lastIndexOf(u'@');
    if (at <= 0) return line.usageError(QStringLiteral("--from takes GESTURE@TIME, e.g. beat@0.4"));
    const auto time = parseNumberOption(QStringLiteral("the time of --from (GESTURE@TIME)"),
                                        from.mid(at + 1), kTime, error);
    if (!time) return line.usageError(error);
    const float t = float(*time);
    formats::LoadedCharacter c;
    if (!load(pos[0], c)) return 1;
    const int g1 = gestureIndex(*c.character, from.left(at), error);
    if (g1 < 0) return fail(error);
    const bool toRest = to == u"rest" && c.character->findGesture("rest") < 0;
    const int g2 = toRest ? -1 : gestureIndex(*c.character, to, error);
    if (g2 < 0 && !toRest) return fail(error);
    std::vector<float> a1, a2;
    if (!parseAdverbs(*c.character->verb(g1), fromAdverbs, a1, error) ||
        (!toRest && !parseAdverbs(*c.character->verb(g2), toAdverbs, a2, error)))
        return fail(error);
    anim::TransitionCase tc;
    tc.from = c.character->verb(g1);
    tc.fromAdverbs = a1;
    tc.cut = t;
    if (!toRest) tc.to = c.character->verb(g2);
    tc.toAdverbs = a2;
    tc.settings = settings;
    const anim::TransitionStudy study(c.character->skeleton(), c.character->restPose(), tc);
    if (line.isSet(QStringLiteral("metrics"))) {
        std::vector<anim::TransitionVariant> variants(std::begin(anim::kAllVariants),
                                                      std::end(anim::kAllVariants));
        if (line.isSet(QStringLiteral("variant"))) variants = {settings.variant};
        out(stdout,
            anim::metricsTable(c.character->skeleton(), anim::transitionMetrics(study, variants)));
    } else {
        std::string into = "rest";
        if (!toRest) {
            anim::GestureState s2(c.character->verb(g2), c.character->restPose());
            s2.setAdverbs(a2);
            s2.seekKey(s2.verb().performBeginKey());
            into = s2.verb().name() + " at " + fmt(s2.time()) + " s (its performing phase)";
        }
        out(stdout, "from " + tc.from->name() + " at " + fmt(study.transitionCase().cut) +
                        " s into " + into + "\n" +
                        anim::describeTransition(c.character->skeleton(),
                                                 study.transition(settings.variant)));
    }
    if (!csv.isEmpty() &&
        !writeFile(csv, anim::transitionCsv(c.character->skeleton(),
                                            study.transition(settings.variant), rate)))
        return 1;
    return 0;
}

const Command &triggerCommand()
{
    static const Command c{
        .name = QStringLiteral("anim trigger"),
        .synopsis = QStringLiteral("CATALOG \"beat@0; invite@0.5!; stop@1.2\" [--variant V] "
                                   "[--scale S] [--rate HZ] [--duration S] [--no-secondary] "
                                   "[--csv OUT]"),
        .summary = QStringLiteral("a headless Gesture Trigger session"),
        .description = QStringLiteral(
            "Runs a headless Gesture Trigger session and prints its events. In the script, "
            "NAME[(A=V,...)][*]@TIME[!] queues a gesture (! interrupts, * repeats) and "
            "stop@TIME stops. The CSV gets the pose of every frame."),
        .options =
            QList<QCommandLineOption>{
                QCommandLineOption(QStringLiteral("duration"),
                                   QStringLiteral("How long the session lasts in "
                                                  "seconds (by default until the last "
                                                  "command and a minute more)."),
                                   QStringLiteral("s")),
                QCommandLineOption(QStringLiteral("no-secondary"),
                                   QStringLiteral("Leaves out the secondary motion.")),
            } +
            transitionOptions(),
        .arguments = {{QStringLiteral("CATALOG"), kCatalogArgument},
                      {QStringLiteral("SCRIPT"),
                       QStringLiteral("the commands, separated by ';'"),
                       {}}},
        .exitStatus = QStringLiteral("the catalog cannot be loaded or the script is "
                                     "wrong."),
        .optionValues = kVariantValues,
    };
    return c;
}

int trigger(const QStringList &args)
{
    CommandLine line(triggerCommand());
    if (const auto status = line.parse(args)) return *status;
    const QStringList pos = line.positionalArguments();
    const QString csv = line.value(QStringLiteral("csv"));
    QString error;
    anim::TransitionSettings settings;
    double rate = 60, duration = -1;
    const bool secondary = !line.isSet(QStringLiteral("no-secondary"));
    if (line.isSet(QStringLiteral("duration"))) {
        const auto v =
            parseNumberOption(u"--duration", line.value(QStringLiteral("duration")), kTime, error);
        if (!v) return line.usageError(error);
        duration = *v;
    }
    if (!readTransitionOptions(line, settings, rate, error)) return line.usageError(error);
    if (pos.size() != 2)
        return line.usageError(QStringLiteral("trigger needs CATALOG and a script"));
    formats::LoadedCharacter c;
    if (!load(pos[0], c)) return 1;
    std::vector<anim::TriggerCommand> commands;
    std::string problem;
    if (!anim::parseTrigger(pos[1].toStdString(), commands, &problem) ||
        !(problem = anim::checkTrigger(*c.character, commands)).empty())
        return fail(QStringLiteral("script: ") + QString::fromStdString(problem));
    // The session lasts until the last command and a minute more: its times are bounded
    // like --duration's, its adverb values like those of the other commands.
    for (const anim::TriggerCommand &cmd : commands) {
        bool ok = cmd.time >= kTime.min && cmd.time <= kTime.max;
        for (const auto &[name, value] : cmd.adverbs)
            ok = ok && value >= kAdverb.min && value <= kAdverb.max;
        if (!ok)
            return fail(QStringLiteral("script: column %1: times are 0 to %2 s and adverb "
                                       "values %3 to %4")
                            .arg(cmd.column)
                            .arg(kTime.max)
                            .arg(kAdverb.min)
                            .arg(kAdverb.max));
    }
    // Ids are given in order of play(): the commands that are gestures.
    std::vector<const anim::Verb *> verbs{nullptr};
    std::vector<std::string> names{""};
    for (const anim::TriggerCommand &cmd : commands)
        if (!cmd.stop) {
            names.push_back(cmd.gesture);
            verbs.push_back(c.character->verb(c.character->findGesture(cmd.gesture)).get());
        }
    std::string log, rows;
    if (!csv.isEmpty()) rows = anim::poseCsvHeader() + ",state,gesture\n";
    const anim::Skeleton &sk = c.character->skeleton();
    anim::runTrigger(
        c.character, commands, settings, secondary, rate, duration,
        [&](const anim::GestureChannel &ch, const std::vector<anim::ChannelEvent> &events) {
            for (const anim::ChannelEvent &e : events)
                log += anim::describeEvent(e, verbs) + "\n";
            if (csv.isEmpty()) return;
            const char *state = ch.state() == anim::GestureChannel::State::Rest      ? "rest"
                                : ch.state() == anim::GestureChannel::State::Gesture ? "gesture"
                                                                                     : "transition";
            const std::uint64_t id = ch.current();
            const std::string extra =
                std::string(state) + "," + (id && id < names.size() ? names[id] : std::string());
            rows += anim::poseCsvRows(sk, ch.pose(), ch.time(), extra);
        });
    out(stdout, log);
    if (!csv.isEmpty() && !writeFile(csv, rows)) return 1;
    return 0;
}

} // namespace

QList<const Command *> animCommands()
{
    return {&weightsCommand(), &sampleCommand(), &transitionCommand(), &triggerCommand()};
}

int anim(const QStringList &args)
{
    const QString sub = args.value(0);
    const QStringList rest = args.mid(1);
    if (sub == u"weights") return weights(rest);
    if (sub == u"sample") return sample(rest);
    if (sub == u"transition") return transition(rest);
    if (sub == u"trigger") return trigger(rest);
    QString list;
    for (const Command *c : animCommands())
        list += QStringLiteral("  mpml3d %1 %2\n      %3\n").arg(c->name, c->synopsis, c->summary);
    list += QStringLiteral("Each takes --help.\n");
    if (sub == u"help" || sub == u"--help" || sub == u"-h") {
        writeText(stdout, QStringLiteral("Usage:\n") + list);
        return ExitOk;
    }
    writeText(stderr,
              (sub.isEmpty() ? QStringLiteral("mpml3d anim: which command?\n\n")
                             : QStringLiteral("mpml3d anim: unknown command '%1'\n\n").arg(sub)) +
                  QStringLiteral("Usage:\n") + list);
    return ExitUsage;
}

} // namespace mpml3d::cli
