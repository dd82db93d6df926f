// Parse + validate throughput on generated scripts of 100 KB, 1 MB and 10 MB, next to
// QXmlStreamReader alone on the same text (the floor any QXmlStreamReader-based parser
// stands on). Target: >= 40 MB/s and linear in size.
//
// From 64 KB on the parser cuts a script in two at a tag and reads and builds each part on
// a core of its own, and from 1000 elements the validator checks half of them on the second
// core, so these figures are wall-clock time (UseRealTime); the CPU column shows the
// calling thread only, the `cores` counter both. The *OneThread variants keep parsing on
// one thread. Phases takes parse + validate apart; InParallel is the cost of one hand-over
// to the second core.
#include "mpml/parser.h"
#include "mpml/script.h"
#include "mpml/validator.h"
#include "worker_p.h"
#include "xmltokens_p.h"

#include <QXmlStreamReader>
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <limits>
#include <sys/resource.h>

using namespace mpml3d;

namespace {

/// A valid presentation of about `bytes` bytes: entities with state parameters, tasks
/// with nested containers, sync references, conditions and perceptions.
QString generateScript(qsizetype bytes)
{
    QString s;
    s.reserve(bytes + 4096);
    s += QStringLiteral("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<MPML3D version=\"1.0\">\n"
                        "  <Head>\n    <Title>Generated</Title>\n    <Entities>\n");
    for (int e = 0; e < 8; ++e)
        s +=
            QStringLiteral(
                "      <Entity type=\"human\" name=\"agent%1\">\n"
                "        <Property name=\"voice\">en+f3</Property>\n"
                "        <Property name=\"position\">%1 0 0</Property>\n"
                "        <StateParameter name=\"arousal\" type=\"float\" value=\"0.3\"/>\n"
                "        <AdverbBinding parameter=\"arousal\" gesture=\"beat\" adverb=\"speed\"/>\n"
                "      </Entity>\n")
                .arg(e);
    s += QStringLiteral("      <Entity type=\"user\" name=\"user\"/>\n    </Entities>\n  </Head>\n"
                        "  <Body startImmediately=\"task0\">\n");
    for (int t = 0; s.size() < bytes; ++t) {
        const int a = t % 8, b = (t + 1) % 8;
        s +=
            QStringLiteral(
                "    <Perception name=\"heard%1\" condition=\"agent%2.arousal &gt; 0.5 and "
                "user.attention &lt; 0.3\"> onEvent(user, \"saysWord\", \"word%1\") </Perception>\n"
                "    <Task name=\"task%1\" priority=\"%4\" manager=\"agent%2\" "
                "startOn=\"heard%1%5\">\n"
                "      <Parallel>\n"
                "        <Action name=\"q%1\"> agent%2.speak(\"Now what do you think about "
                "topic number %1, my friend?\") </Action>\n"
                "        <Action startOn=\"q%1[4].begin\"> agent%2.gaze(agent%3) </Action>\n"
                "        <Action startOn=\"q%1[6].end\"> agent%2.gesture(\"beat\", speed=0.8, "
                "amplitude=0.4) </Action>\n"
                "      </Parallel>\n"
                "      <Selected>\n"
                "        <Action condition=\"agent%3.arousal &gt;= 0.7\"> agent%3.speak(\"Yes!\") "
                "</Action>\n"
                "        <Action weight=\"2\"> agent%3.speak(\"Maybe &amp; perhaps.\") </Action>\n"
                "      </Selected>\n"
                "      <Action> agent%2.setStateParameter(\"arousal\", 0.9, 2.0) </Action>\n"
                "    </Task>\n")
                .arg(t)
                .arg(a)
                .arg(b)
                .arg(t % 5)
                .arg(t > 0 && t % 4 == 0 ? QStringLiteral(", task%1.end").arg(t - 1) : QString());
    }
    s += QStringLiteral("  </Body>\n</MPML3D>\n");
    return s;
}

const QByteArray &script(qsizetype bytes)
{
    static std::map<qsizetype, QByteArray> cache;
    auto it = cache.find(bytes);
    if (it == cache.end()) it = cache.emplace(bytes, generateScript(bytes).toUtf8()).first;
    return it->second;
}

/// Page faults of the process so far (a page the kernel had to find and zero).
double processPageFaults()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return double(u.ru_minflt + u.ru_majflt);
}

/// CPU time of all the process's threads.
double processCpuSeconds()
{
    timespec t{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return double(t.tv_sec) + double(t.tv_nsec) * 1e-9;
}

ParseLimits limitsFor(bool oneThread)
{
    ParseLimits limits;
    if (oneThread) {
        limits.pipelineThreshold = std::numeric_limits<qsizetype>::max();
        limits.splitThreshold = std::numeric_limits<qsizetype>::max();
    }
    return limits;
}

void parseValidate(benchmark::State &state, bool oneThread)
{
    const QByteArray &bytes = script(state.range(0));
    const Parser parser(lang::Registry::builtin(), limitsFor(oneThread));
    {
        const auto doc = parser.parse(bytes, QStringLiteral("bench.mpml3d"));
        const Diagnostics d = Validator().validate(*doc);
        if (hasErrors(d)) {
            state.SkipWithError(
                qPrintable(formatDiagnosticsText(QStringLiteral("bench"), d).left(500)));
            return;
        }
    }
    const double cpu0 = processCpuSeconds();
    const auto wall0 = std::chrono::steady_clock::now();
    for (auto _ : state) {
        const auto doc = parser.parse(bytes, QStringLiteral("bench.mpml3d"));
        Diagnostics d = Validator().validate(*doc);
        benchmark::DoNotOptimize(d);
    }
    const std::chrono::duration<double> wall = std::chrono::steady_clock::now() - wall0;
    // Both cores' time over the wall-clock time: 2 means neither core waited.
    state.counters["cores"] = (processCpuSeconds() - cpu0) / wall.count();
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
}

void BM_ParseValidate(benchmark::State &state)
{
    parseValidate(state, false);
}

/// ParseValidate taken apart: the wall-clock milliseconds of parsing, validating and
/// freeing the document, the cores each used on average (2: neither waited), and the
/// page faults each took.
void BM_Phases(benchmark::State &state)
{
    const QByteArray &bytes = script(state.range(0));
    const Parser parser;
    double wall[3] = {}, cpu[3] = {}, faults[3] = {};
    for (auto _ : state) {
        double c0 = processCpuSeconds(), f0 = processPageFaults();
        auto w0 = std::chrono::steady_clock::now();
        auto lap = [&](int phase) {
            const double c = processCpuSeconds(), f = processPageFaults();
            const auto w = std::chrono::steady_clock::now();
            wall[phase] += std::chrono::duration<double>(w - w0).count();
            cpu[phase] += c - c0;
            faults[phase] += f - f0;
            c0 = c;
            f0 = f;
            w0 = w;
        };
        auto doc = parser.parse(bytes, QStringLiteral("bench.mpml3d"));
        lap(0);
        Diagnostics d = Validator().validate(*doc);
        benchmark::DoNotOptimize(d);
        lap(1);
        doc.reset();
        lap(2);
    }
    const char *names[3] = {"parse", "validate", "free"};
    for (int i = 0; i < 3; ++i) {
        state.counters[std::string(names[i]) + "_ms"] = 1e3 * wall[i] / double(state.iterations());
        state.counters[std::string(names[i]) + "_cores"] = cpu[i] / wall[i];
        state.counters[std::string(names[i]) + "_faults"] = faults[i] / double(state.iterations());
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
}

void BM_ParseValidateOneThread(benchmark::State &state)
{
    parseValidate(state, true);
}

void BM_ValidateOnly(benchmark::State &state)
{
    const QByteArray &bytes = script(state.range(0));
    const auto doc = Parser().parse(bytes, QStringLiteral("bench.mpml3d"));
    for (auto _ : state) {
        Diagnostics d = Validator().validate(*doc);
        benchmark::DoNotOptimize(d);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
}

void parseOnly(benchmark::State &state, bool oneThread)
{
    const QByteArray &bytes = script(state.range(0));
    const Parser parser(lang::Registry::builtin(), limitsFor(oneThread));
    for (auto _ : state) {
        const auto doc = parser.parse(bytes, QStringLiteral("bench.mpml3d"));
        benchmark::DoNotOptimize(doc);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
}

void BM_ParseOnly(benchmark::State &state)
{
    parseOnly(state, false);
}

void BM_ParseOnlyOneThread(benchmark::State &state)
{
    parseOnly(state, true);
}

void BM_QXmlStreamReaderAlone(benchmark::State &state)
{
    const QByteArray &bytes = script(state.range(0));
    for (auto _ : state) {
        QXmlStreamReader r(bytes);
        qint64 n = 0;
        while (!r.atEnd()) {
            if (r.readNext() == QXmlStreamReader::StartElement) n += r.attributes().size();
        }
        benchmark::DoNotOptimize(n);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
}

/// The scan for the place to cut a script in two (about half of it), which the second
/// core does before it starts reading.
void BM_FindSplit(benchmark::State &state)
{
    const QByteArray &bytes = script(state.range(0));
    for (auto _ : state) {
        auto split = detail::findSplit(bytes, bytes.size() / 2);
        if (!split) state.SkipWithError("no cut found");
        benchmark::DoNotOptimize(split);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size() / 2);
}

void BM_QXmlStreamReaderOnString(benchmark::State &state)
{
    const QString text = QString::fromUtf8(script(state.range(0)));
    for (auto _ : state) {
        QXmlStreamReader r(text);
        r.setNamespaceProcessing(state.range(1) != 0);
        qint64 n = 0;
        while (!r.atEnd()) {
            if (r.readNext() == QXmlStreamReader::StartElement) n += r.attributes().size();
        }
        benchmark::DoNotOptimize(n);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * text.size());
}

/// Handing work to the second core and waiting for it, with nothing to do on either:
/// back to back, and after 100 microseconds on this core alone (the other may have gone
/// to sleep by then).
void BM_InParallel(benchmark::State &state)
{
    std::atomic<int> jobs{0};
    const auto gap = std::chrono::microseconds(state.range(0));
    for (auto _ : state) {
        detail::inParallel([&] { ++jobs; }, [&] { ++jobs; });
        const auto until = std::chrono::steady_clock::now() + gap;
        while (std::chrono::steady_clock::now() < until) {
        }
    }
    benchmark::DoNotOptimize(jobs.load());
}
BENCHMARK(BM_InParallel)->ArgName("gap_us")->Arg(0)->Arg(100)->UseRealTime();

void BM_ParseCommand(benchmark::State &state)
{
    const QString text = QStringLiteral(" agent3.gesture(\"beat\", speed=0.8, amplitude=0.4) ");
    for (auto _ : state) {
        auto c = script::parseCommand(text);
        benchmark::DoNotOptimize(c);
    }
}
BENCHMARK(BM_ParseCommand);

void BM_ParseCondition(benchmark::State &state)
{
    const QString text = QStringLiteral("agent2.arousal > 0.5 and user.attention < 0.3");
    for (auto _ : state) {
        auto c = script::parseCondition(text);
        benchmark::DoNotOptimize(c);
    }
}
BENCHMARK(BM_ParseCondition);

void sizes(benchmark::internal::Benchmark *b)
{
    b->ArgName("bytes")
        ->Arg(100 * 1000)
        ->Arg(1000 * 1000)
        ->Arg(10 * 1000 * 1000)
        ->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(BM_ParseValidate)->Apply(sizes)->UseRealTime()->Name("ParseValidate");
BENCHMARK(BM_Phases)->Apply(sizes)->UseRealTime()->Name("Phases");
BENCHMARK(BM_ParseValidateOneThread)->Apply(sizes)->UseRealTime()->Name("ParseValidateOneThread");
BENCHMARK(BM_ParseOnly)->Apply(sizes)->UseRealTime()->Name("ParseOnly");
BENCHMARK(BM_ParseOnlyOneThread)->Apply(sizes)->UseRealTime()->Name("ParseOnlyOneThread");
BENCHMARK(BM_ValidateOnly)->Apply(sizes)->UseRealTime()->Name("ValidateOnly");
BENCHMARK(BM_QXmlStreamReaderAlone)->Apply(sizes)->Name("QXmlStreamReaderAlone");
BENCHMARK(BM_FindSplit)->Apply(sizes)->Name("FindSplit");

BENCHMARK(BM_QXmlStreamReaderOnString)
    ->ArgNames({"bytes", "namespaces"})
    ->ArgsProduct({{100 * 1000, 1000 * 1000, 10 * 1000 * 1000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Name("QXmlStreamReaderOnString");

BENCHMARK_MAIN();
