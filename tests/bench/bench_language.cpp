// Parse + validate throughput on generated scripts of 100 KB, 1 MB and 10 MB, next to
// QXmlStreamReader alone reading the same text to the end (the floor any
// QXmlStreamReader-based parser stands on; the generated scripts are plain XML, which the
// parser reads with its own reader: ParseLimits::plainXml). Targets: parse + validate at
// least 0.6x the reader's throughput at every size, and linear in size. Parsing and
// validating run on the calling thread only. Phases takes parse + validate apart.
//
// `bench_language --write-script=BYTES:PATH` writes the generated script of about BYTES
// bytes to PATH and exits, for benchmarks of the whole `mpml3d check` command
// (tests/bench/bench_check.sh).
#include "mpml/parser.h"
#include "mpml/script.h"
#include "mpml/validator.h"

#include <QFile>
#include <QXmlStreamReader>
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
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

void parseValidate(benchmark::State &state)
{
    const QByteArray &bytes = script(state.range(0));
    const Parser parser;
    {
        const auto doc = parser.parse(bytes, QStringLiteral("bench.mpml3d"));
        const Diagnostics d = Validator().validate(*doc);
        if (hasErrors(d)) {
            state.SkipWithError(
                qPrintable(formatDiagnosticsText(QStringLiteral("bench"), d).left(500)));
            return;
        }
    }
    for (auto _ : state) {
        const auto doc = parser.parse(bytes, QStringLiteral("bench.mpml3d"));
        Diagnostics d = Validator().validate(*doc);
        benchmark::DoNotOptimize(d);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
}

void BM_ParseValidate(benchmark::State &state)
{
    parseValidate(state);
}

/// ParseValidate taken apart: the milliseconds of parsing, validating and freeing the
/// document, and the page faults each took.
void BM_Phases(benchmark::State &state)
{
    const QByteArray &bytes = script(state.range(0));
    const Parser parser;
    double wall[3] = {}, faults[3] = {};
    for (auto _ : state) {
        double f0 = processPageFaults();
        auto w0 = std::chrono::steady_clock::now();
        auto lap = [&](int phase) {
            const double f = processPageFaults();
            const auto w = std::chrono::steady_clock::now();
            wall[phase] += std::chrono::duration<double>(w - w0).count();
            faults[phase] += f - f0;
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
        state.counters[std::string(names[i]) + "_faults"] = faults[i] / double(state.iterations());
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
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

void BM_ParseOnly(benchmark::State &state)
{
    const QByteArray &bytes = script(state.range(0));
    const Parser parser;
    for (auto _ : state) {
        const auto doc = parser.parse(bytes, QStringLiteral("bench.mpml3d"));
        benchmark::DoNotOptimize(doc);
    }
    state.SetBytesProcessed(int64_t(state.iterations()) * bytes.size());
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

/// --write-script=BYTES:PATH: writes the script of that size; the exit status.
int writeScript(const char *arg)
{
    const QString spec = QString::fromLocal8Bit(arg);
    const qsizetype colon = spec.indexOf(u':');
    bool ok = false;
    const qsizetype bytes = colon > 0 ? spec.left(colon).toLongLong(&ok) : 0;
    QFile out(spec.mid(colon + 1));
    if (!ok || bytes <= 0 || !out.open(QIODevice::WriteOnly | QIODevice::Truncate) ||
        out.write(script(bytes)) != script(bytes).size()) {
        std::fprintf(stderr, "bench_language: --write-script=BYTES:PATH, a writable PATH\n");
        return 2;
    }
    return 0;
}

void sizes(benchmark::internal::Benchmark *b)
{
    b->ArgName("bytes")
        ->Arg(100 * 1000)
        ->Arg(1000 * 1000)
        ->Arg(10 * 1000 * 1000)
        ->Unit(benchmark::kMillisecond);
}

} // namespace

BENCHMARK(BM_ParseValidate)->Apply(sizes)->Name("ParseValidate");
BENCHMARK(BM_Phases)->Apply(sizes)->Name("Phases");
BENCHMARK(BM_ParseOnly)->Apply(sizes)->Name("ParseOnly");
BENCHMARK(BM_ValidateOnly)->Apply(sizes)->Name("ValidateOnly");
BENCHMARK(BM_QXmlStreamReaderAlone)->Apply(sizes)->Name("QXmlStreamReaderAlone");

BENCHMARK(BM_QXmlStreamReaderOnString)
    ->ArgNames({"bytes", "namespaces"})
    ->ArgsProduct({{100 * 1000, 1000 * 1000, 10 * 1000 * 1000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->Name("QXmlStreamReaderOnString");

int main(int argc, char **argv)
{
    constexpr const char *kWrite = "--write-script=";
    if (argc == 2 && std::strncmp(argv[1], kWrite, std::strlen(kWrite)) == 0)
        return writeScript(argv[1] + std::strlen(kWrite));
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
