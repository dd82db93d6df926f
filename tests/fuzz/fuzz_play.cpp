// libFuzzer target: what validates must play. The bytes are a script and, after a line
// `%%`, an input file (simulated user input); the script is parsed and validated, and when
// it has no errors it plays with the input's valid events for a few simulated seconds at
// the default step. Never a crash, a leak, a hang (libFuzzer's -timeout) or undefined
// behaviour; the events a step reports are bounded (a runaway loop is stopped and
// reported, whatever the times inside it), and so is memory (-rss_limit_mb, which also
// caps any one allocation; the observer keeps no event, so what grows is the player's).
#include "formats/resourcecache.h"
#include "mpml/diagnostic.h"
#include "mpml/parser.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/inputscript.h"
#include "player/player.h"
#include "player/trace.h"

#include <QSet>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <limits>

using namespace mpml3d;

namespace {

/// How long each input plays, in simulated seconds.
constexpr double kSeconds = 3;
/// The most events one step may report: a runaway cascade's (Player::Options, at its
/// default, which users run with) and its report, and what else happens in 1/60 s.
const qsizetype kEventsPerStep = 4 * qsizetype(player::Player::Options().eventsPerStep) + 1000;

/// Counts the events and formats each one, as a trace file would (the text is dropped).
class CountingObserver : public player::TraceObserver
{
public:
    void event(const player::TraceEvent &e) override
    {
        ++count;
        if (e.kind.isEmpty() || e.toJsonLine().isEmpty()) std::abort();
    }
    qsizetype count = 0;
};

/// The characters every player shares (LLVMFuzzerInitialize).
formats::ResourceCache *g_cache = nullptr;

void tooMany(const char *where, qsizetype events)
{
    std::fprintf(stderr, "fuzz_play: %lld events in %s (at most %lld allowed)\n",
                 static_cast<long long>(events), where, static_cast<long long>(kEventsPerStep));
    std::abort();
}

} // namespace

extern "C" int LLVMFuzzerInitialize(int *, char ***)
{
    // The default character, loaded before any input is timed (under the sanitizers its
    // load takes longer than libFuzzer allows one input) and kept: every player shares it.
    const QString folder = ResourceLocator().findCharacterOrDefault({}, {});
    formats::FormatErrors errors;
    g_cache = new formats::ResourceCache; // lives as long as the fuzzer
    g_cache->setWatching(false);
    g_cache->setIdleTimeout(std::numeric_limits<int>::max());
    static const auto character = g_cache->character(folder, errors);
    if (!character)
        std::fprintf(stderr, "fuzz_play: no default character in %s\n", qPrintable(folder));
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QByteArray bytes(reinterpret_cast<const char *>(data), qsizetype(size));
    // The script, then the input file after a line that says `%%`.
    const qsizetype split = bytes.indexOf("\n%%\n");
    const QByteArray scriptBytes = split < 0 ? bytes : bytes.first(split + 1);
    const QByteArray inputBytes = split < 0 ? QByteArray() : bytes.sliced(split + 4);

    const auto doc = Parser().parse(scriptBytes, QStringLiteral("fuzz.mpml3d"));
    if (hasErrors(Validator().validate(*doc))) return 0;

    // The input's events that check against the script; the others are left out, as the
    // input panel would refuse them.
    player::InputScript input =
        player::InputScript::parse(QString::fromUtf8(inputBytes), QStringLiteral("fuzz.input"));
    QSet<int> badLines;
    for (const Diagnostic &d : input.diagnostics)
        if (d.severity == Severity::Error) badLines.insert(d.range.start.line);
    for (const Diagnostic &d : input.check(*doc))
        if (d.severity == Severity::Error) badLines.insert(d.range.start.line);
    std::erase_if(input.events,
                  [&](const player::InputEvent &e) { return badLines.contains(e.line); });

    player::Player::Options options;
    options.cache = g_cache;
    player::Player p(doc, options);
    CountingObserver events;
    p.addObserver(&events);
    p.setInput(input);
    p.start();
    if (events.count > kEventsPerStep) tooMany("the first instant", events.count);
    while (!p.finished() && p.time() < kSeconds - 1e-9) {
        const qsizetype before = events.count;
        p.step();
        if (events.count - before > kEventsPerStep) tooMany("one step", events.count - before);
    }
    return 0;
}
