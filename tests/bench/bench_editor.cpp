// The editor while typing in a 5,000-line script (issue: revalidation after one keystroke
// median <= 50 ms; the GUI thread never blocked more than 16 ms):
//  - BM_Revalidate: parse, validate and colour the whole text after a keystroke (on the
//    validator's worker thread).
//  - BM_Keystroke: what the GUI thread does for one typed character (Scintilla's edit and
//    handing the text to the validator).
//  - BM_ShowValidation: what the GUI thread does when a result arrives (squiggles,
//    markers, colouring of every command).
// Run under Xvfb: xvfb-run -a bench_editor.

#include "documents/livevalidator.h"
#include "documents/recovery.h"
#include "editor/scripteditor.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"
#include "viewport/playerscene.h"

#include <benchmark/benchmark.h>

#include <QApplication>
#include <QElapsedTimer>
#include <QTemporaryDir>
#include <QTest>

using namespace mpml3d;

namespace {

/// A presentation of about `lines` lines: two agents, tasks of speech, gestures and gaze.
QString script(int lines)
{
    QString s = QStringLiteral(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<MPML3D version=\"1.0\">\n  <Head>\n"
        "    <Entities>\n"
        "      <Entity type=\"human\" name=\"yuki\" resourcePath=\"mannequin\">\n"
        "        <StateParameter name=\"arousal\" type=\"float\" value=\"0.3\"/>\n"
        "      </Entity>\n"
        "      <Entity type=\"human\" name=\"ken\" resourcePath=\"mannequin\"/>\n"
        "      <Entity type=\"user\" name=\"user\"/>\n    </Entities>\n  </Head>\n"
        "  <Body startImmediately=\"t0\">\n");
    int n = 13, k = 0;
    while (n < lines - 2) {
        s += QStringLiteral("    <Task name=\"t%1\" priority=\"%2\">\n"
                            "      <Parallel>\n"
                            "        <Action name=\"s%1\"> yuki.speak(\"Sentence number %1 of the "
                            "talk.\") </Action>\n"
                            "        <Action startOn=\"s%1[2].begin\"> yuki.gesture(\"beat\", "
                            "amplitude=0.6) </Action>\n"
                            "        <Action startOn=\"s%1[3].begin\"> yuki.gaze(ken) </Action>\n"
                            "      </Parallel>\n"
                            "      <Sequential>\n"
                            "        <Action> ken.gaze(yuki) </Action>\n"
                            "        <Action> ken.speak(\"I see.\") </Action>\n"
                            "      </Sequential>\n"
                            "    </Task>\n")
                 .arg(k)
                 .arg(k % 3);
        n += 11;
        ++k;
    }
    s += QStringLiteral("  </Body>\n</MPML3D>\n");
    return s;
}

const QString &bigScript()
{
    static const QString s = script(5000);
    return s;
}

void BM_Revalidate(benchmark::State &state)
{
    QString text = bigScript();
    const qsizetype at = text.indexOf(QStringLiteral("number 2500"));
    quint64 generation = 0;
    const ResourceLocator resources; // the characters' catalogs are checked too (loaded once)
    for (auto _ : state) {
        text[at] = (generation & 1) ? u'n' : u'N'; // one keystroke's difference
        const editor::Validation v = editor::LiveValidator::run(
            ++generation, text, QStringLiteral("big.mpml3d"), &resources);
        benchmark::DoNotOptimize(v.tokens.data());
    }
    state.SetLabel(std::to_string(text.count(u'\n')) + " lines, " +
                   std::to_string(text.toUtf8().size() / 1024) + " KiB");
}

void BM_Keystroke(benchmark::State &state)
{
    editor::RecoveryStore recovery(QTemporaryDir().path());
    editor::ScriptEditor e(&recovery);
    e.setText(bigScript());
    e.setCursorPosition(2500, 10);
    bool insert = true;
    for (auto _ : state) {
        if (insert)
            e.insert(QStringLiteral("x")); // textChanged: the validator gets the text
        else
            e.SendScintilla(QsciScintilla::SCI_DELETERANGE,
                            e.SendScintilla(QsciScintilla::SCI_GETCURRENTPOS), 1L);
        insert = !insert;
    }
    e.discardRecovery();
}

void BM_ShowValidation(benchmark::State &state)
{
    editor::RecoveryStore recovery(QTemporaryDir().path());
    editor::ScriptEditor e(&recovery);
    e.setText(bigScript());
    auto v = std::make_shared<const editor::Validation>(
        editor::LiveValidator::run(1, bigScript(), QStringLiteral("big.mpml3d"), nullptr));
    for (auto _ : state)
        e.showValidation(v);
    state.SetLabel(std::to_string(v->tokens.size()) + " coloured runs");
    e.discardRecovery();
}

/// Typing 40 characters into the 5,000-line script with the event loop running between
/// keys (validation results arrive and are shown as they would while a user types): the
/// longest the GUI thread was busy in one go, and the time from the last key to its
/// squiggles on screen (the 30 ms debounce included).
void BM_TypingLatency(benchmark::State &state)
{
    editor::RecoveryStore recovery(QTemporaryDir().path());
    editor::ScriptEditor e(&recovery);
    e.setText(bigScript());
    e.validator().setDelay(30); // results arrive while typing goes on
    double longest = 0, settle = 0;
    for (auto _ : state) {
        e.setCursorPosition(2500, 10);
        QElapsedTimer t, sinceKey;
        for (int k = 0; k < 40; ++k) {
            t.start();
            sinceKey.start();
            QTest::keyClick(&e, Qt::Key(Qt::Key_A + k % 26));
            longest = std::max(longest, double(t.nsecsElapsed()) / 1e6);
            // 80 ms between keys, a fast typist; the loop runs all the while.
            QElapsedTimer pause;
            pause.start();
            while (k < 39 && pause.elapsed() < 80) {
                t.start();
                QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
                longest = std::max(longest, double(t.nsecsElapsed()) / 1e6);
            }
        }
        while (!e.validationCurrent()) {
            t.start();
            QCoreApplication::processEvents(QEventLoop::AllEvents, 5);
            longest = std::max(longest, double(t.nsecsElapsed()) / 1e6);
        }
        settle = double(sinceKey.nsecsElapsed()) / 1e6; // debounce + check + showing it
    }
    state.counters["longest_gui_ms"] = longest;
    state.counters["last_result_ms"] = settle;
    e.discardRecovery();
}

/// While nothing plays, the IDE's viewport shows the scene the current text sets up: a
/// player is built (not started) and its scene taken, on the GUI thread, after a check.
void BM_StillScene(benchmark::State &state)
{
    const ResourceLocator resources;
    const CheckResult r = checkText(bigScript(), QStringLiteral("big.mpml3d"), &resources);
    for (auto _ : state) {
        const player::Player still(r.document, player::Player::Options{});
        benchmark::DoNotOptimize(viewport::PlayerScene::of(still).characters.data());
    }
}

} // namespace

BENCHMARK(BM_StillScene)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_TypingLatency)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Revalidate)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Keystroke)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_ShowValidation)->Unit(benchmark::kMillisecond);

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
