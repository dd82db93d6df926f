// `mpml3d anim ...`: inspection of gesture catalogs and the engine from the command line.
#include "anim.h"

#include "anim/inspect.h"
#include "anim/quat.h"
#include "anim/transitionmetrics.h"
#include "formats/characterloader.h"
#include "options.h"

#include <QFile>
#include <QSaveFile>

#include <cmath>
#include <cstdio>

namespace mpml3d::cli {

namespace {

const char *const kAnimUsage =
    "usage:\n"
    "  mpml3d anim weights CATALOG GESTURE [V1 V2 ...]\n"
    "      weight of each sample at the adverb values (defaults where left out)\n"
    "  mpml3d anim sample CATALOG GESTURE [--adverbs A=V,...] --at T\n"
    "      the pose (local rotation and translation per joint) at time T of the gesture\n"
    "  mpml3d anim transition CATALOG --from G1@T --to G2 [--variant V] [--scale S]\n"
    "      [--from-adverbs A=V,...] [--to-adverbs A=V,...] [--rate HZ] [--csv OUT]\n"
    "      [--metrics]\n"
    "      the transition from G1 at time T into G2's performing phase (G2 \"rest\": the\n"
    "      rest pose): junction and control points, d_i and d_max; OUT gets values and\n"
    "      derivatives per channel. --metrics prints instead, per joint and variant (all\n"
    "      seven unless --variant names one), d_i, d_max, the gap, the overshoot beyond\n"
    "      [C_S, C_E] and the velocity jumps at J_S and J_E, the baselines as they play\n"
    "  mpml3d anim trigger CATALOG \"beat@0; invite@0.5!; stop@1.2\" [--variant V]\n"
    "      [--scale S] [--rate HZ] [--duration S] [--no-secondary] [--csv OUT]\n"
    "      a headless Gesture Trigger session: NAME[(A=V,...)][*]@TIME[!] queues a\n"
    "      gesture (! interrupts, * repeats), stop@TIME stops; prints the events, OUT\n"
    "      gets the pose of every frame\n"
    "CATALOG is a character folder or its gestures.xml. Variants: C0 C1 C1A C1AL C1ALS\n"
    "fade inertialization (default C1AL).\n";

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

int usage(const QString &message)
{
    out(stderr, ("mpml3d anim: " + message + "\n\n").toStdString() + kAnimUsage);
    return 2;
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

/// --rate, --scale and --variant, shared by transition and trigger. Returns 1 when it took
/// the option (and its value), 0 when `args[i]` is another option, -1 on a bad value (with
/// `error`).
int transitionOption(const QStringList &args, qsizetype &i, anim::TransitionSettings &settings,
                     double &rate, QString &error)
{
    const QString &a = args[i];
    if (a != u"--rate" && a != u"--scale" && a != u"--variant") return 0;
    if (i + 1 >= args.size()) {
        error = a + QStringLiteral(" needs a value");
        return -1;
    }
    const QString &value = args[++i];
    if (a == u"--variant") {
        const auto v = variantArg(value);
        if (!v) {
            error = QStringLiteral("unknown variant ") + value;
            return -1;
        }
        settings.variant = *v;
    } else {
        const auto v = parseNumberOption(a, value, a == u"--rate" ? kRate : kScale, error);
        if (!v) return -1;
        if (a == u"--rate")
            rate = *v;
        else
            settings.durationScale = float(*v);
    }
    return 1;
}

std::string fmt(double v)
{
    return anim::formatNumber(v);
}

int weights(const QStringList &args)
{
    if (args.size() < 2) return usage(QStringLiteral("weights needs CATALOG and GESTURE"));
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

int sample(const QStringList &args)
{
    QStringList pos;
    QString adverbs, csv;
    double at = -1;
    for (qsizetype i = 0; i < args.size(); ++i) {
        if (args[i] == u"--adverbs" && i + 1 < args.size())
            adverbs = args[++i];
        else if (args[i] == u"--at" && i + 1 < args.size()) {
            QString error;
            const auto v = parseNumberOption(args[i], args[i + 1], kTime, error);
            if (!v) return usage(error);
            at = *v;
            ++i;
        } else if (args[i] == u"--csv" && i + 1 < args.size())
            csv = args[++i];
        else if (args[i].startsWith(u"--"))
            return usage("unknown option " + args[i]);
        else
            pos << args[i];
    }
    if (pos.size() != 2 || at < 0)
        return usage(QStringLiteral("sample needs CATALOG GESTURE --at T"));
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

int transition(const QStringList &args)
{
    QStringList pos;
    QString from, to, fromAdverbs, toAdverbs, csv, error;
    anim::TransitionSettings settings;
    double rate = 60;
    bool metrics = false, oneVariant = false;
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        const bool more = i + 1 < args.size();
        oneVariant = oneVariant || a == u"--variant";
        if (a == u"--metrics")
            metrics = true;
        else if (a == u"--from" && more)
            from = args[++i];
        else if (a == u"--to" && more)
            to = args[++i];
        else if (a == u"--from-adverbs" && more)
            fromAdverbs = args[++i];
        else if (a == u"--to-adverbs" && more)
            toAdverbs = args[++i];
        else if (a == u"--csv" && more)
            csv = args[++i];
        else if (const int took = transitionOption(args, i, settings, rate, error); took < 0)
            return usage(error);
        else if (took > 0)
            continue;
        else if (a.startsWith(u"--"))
            return usage("unknown option " + a);
        else
            pos << a;
    }
    if (pos.size() != 1 || from.isEmpty() || to.isEmpty())
        return usage(QStringLiteral("transition needs CATALOG --from G1@T --to G2"));
    const qsizetype at = from.lastIndexOf(u'@');
    if (at <= 0) return usage(QStringLiteral("--from takes GESTURE@TIME, e.g. beat@0.4"));
    const auto time = parseNumberOption(QStringLiteral("the time of --from (GESTURE@TIME)"),
                                        from.mid(at + 1), kTime, error);
    if (!time) return usage(error);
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
    if (metrics) {
        std::vector<anim::TransitionVariant> variants(std::begin(anim::kAllVariants),
                                                      std::end(anim::kAllVariants));
        if (oneVariant) variants = {settings.variant};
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

int trigger(const QStringList &args)
{
    QStringList pos;
    QString csv, error;
    anim::TransitionSettings settings;
    double rate = 60, duration = -1;
    bool secondary = true;
    for (qsizetype i = 0; i < args.size(); ++i) {
        const QString &a = args[i];
        const bool more = i + 1 < args.size();
        if (a == u"--csv" && more)
            csv = args[++i];
        else if (a == u"--duration" && more) {
            const auto v = parseNumberOption(a, args[i + 1], kTime, error);
            if (!v) return usage(error);
            duration = *v;
            ++i;
        } else if (a == u"--no-secondary")
            secondary = false;
        else if (const int took = transitionOption(args, i, settings, rate, error); took < 0)
            return usage(error);
        else if (took > 0)
            continue;
        else if (a.startsWith(u"--"))
            return usage("unknown option " + a);
        else
            pos << a;
    }
    if (pos.size() != 2) return usage(QStringLiteral("trigger needs CATALOG and a script"));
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

int anim(const QStringList &args)
{
    if (args.isEmpty() || args[0] == u"help" || args[0] == u"--help") {
        out(args.isEmpty() ? stderr : stdout, kAnimUsage);
        return args.isEmpty() ? 2 : 0;
    }
    const QString sub = args[0];
    const QStringList rest = args.mid(1);
    if (sub == u"weights") return weights(rest);
    if (sub == u"sample") return sample(rest);
    if (sub == u"transition") return transition(rest);
    if (sub == u"trigger") return trigger(rest);
    return usage("unknown anim command " + sub);
}

} // namespace mpml3d::cli
