// `mpml3d check`, `schema`, `reference`, `run` and `anim` as a shell script or an editor
// calls them.
#include "speech/wav.h"
#include "waits.h"

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QRegularExpression>
#include <QTemporaryDir>
#include <QtTest>

class TestCli : public QObject
{
    Q_OBJECT

private:
    struct Run
    {
        int exitCode = -1;
        QByteArray out, err;
    };
    Run run(const QStringList &args, const QString &program = QStringLiteral(MPML3D_CLI))
    {
        QProcess p;
        p.start(program, args);
        const bool finished = p.waitForFinished(mpml3d::test::kProcessTimeoutMs);
        return {finished && p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
                p.readAllStandardOutput(), p.readAllStandardError()};
    }

private slots:
    void checkCleanExitsZero();
    void checkErrorsExitOneInCompilerFormat();
    void checkJson();
    void usageErrors();
    void schemaAndReference();
    void runWritesTheTrace();
    void runWritesTheSpeechTrack();
    void renderWritesTheSpeechTrackBesideTheFrames();
    void animInspects();
    void numericOptionsRefuseBadNumbers_data();
    void numericOptionsRefuseBadNumbers();
    void runStreamsTheTrace();
    void diagnosticsSurviveNulBytes();
    void endlessFilesAreRefused();
    void numbersOutOfRangeArePlaced();
    void startsWithoutGuiOrImportLibraries();
    void missingModuleIsReported();
};

void TestCli::checkCleanExitsZero()
{
    const Run r = run({QStringLiteral("check"),
                       QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.err.contains("0 errors"));
}

void TestCli::startsWithoutGuiOrImportLibraries()
{
    // What the dynamic loader maps as the tool starts (LD_TRACE_LOADED_OBJECTS: the list
    // ldd prints): no Qt Gui, Widgets or OpenGL, no assimp, and nothing they need. render,
    // play and import load those with their modules.
    QProcess p;
    QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
    env.insert(QStringLiteral("LD_TRACE_LOADED_OBJECTS"), QStringLiteral("1"));
    p.setProcessEnvironment(env);
    p.start(QStringLiteral(MPML3D_CLI),
            {QStringLiteral("check"),
             QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d")});
    QVERIFY(p.waitForFinished(mpml3d::test::kProcessTimeoutMs));
    const QByteArray loaded = p.readAllStandardOutput();
    QVERIFY2(loaded.contains("libQt6Core.so"), loaded.constData());
    for (const char *library :
         {"libQt6Gui.so", "libQt6Widgets.so", "libQt6OpenGL", "libGL", "libOpenGL.so", "libEGL.so",
          "libharfbuzz.so", "libfreetype.so", "libassimp.so", "libdraco.so"})
        QVERIFY2(!loaded.contains(library), library);
}

void TestCli::missingModuleIsReported()
{
    // A tool without its modules beside it (nor installed) says which one a command needs
    // and where it looked; the commands that need none work as before.
    QTemporaryDir dir;
    const QString tool = dir.filePath(QStringLiteral("mpml3d"));
    QVERIFY(QFile::copy(QStringLiteral(MPML3D_CLI), tool));
    const QString example = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");
    for (const auto &[command, module] :
         {std::pair{"render", "mpml3d-gui.so"}, std::pair{"play", "mpml3d-gui.so"},
          std::pair{"import", "mpml3d-import.so"}}) {
        const QStringList args = command == QByteArrayView("render")
                                     ? QStringList{QStringLiteral("render"), example,
                                                   QStringLiteral("--at"),   QStringLiteral("1"),
                                                   QStringLiteral("--out"),  dir.filePath("f")}
                                 : command == QByteArrayView("play")
                                     ? QStringList{QStringLiteral("play"), example}
                                     : QStringList{QStringLiteral("import"), example,
                                                   QStringLiteral("--out"), dir.filePath("i")};
        const Run r = run(args, tool);
        QCOMPARE(r.exitCode, 1);
        const QString expected =
            QStringLiteral("mpml3d %1: cannot find its module %2 (looked for %3")
                .arg(QLatin1StringView(command), QLatin1StringView(module),
                     dir.filePath(QLatin1StringView(module)));
        QVERIFY2(QString::fromUtf8(r.err).startsWith(expected), r.err.constData());
        QVERIFY2(r.err.contains("reinstall mpml3d"), r.err.constData());
    }
    const Run checked = run({QStringLiteral("check"), example}, tool);
    QCOMPARE(checked.exitCode, 0);
}

void TestCli::checkErrorsExitOneInCompilerFormat()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("bad.mpml3d"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("<MPML3D>\n<Body startImmediately=\"t\">\n  <Task name=\"t\">\n    "
            "<Action>nobody.speak(\"x\")</Action>\n  "
            "</Task>\n</Body>\n</MPML3D>\n");
    f.close();
    const Run r = run({QStringLiteral("check"), path});
    QCOMPARE(r.exitCode, 1);
    const QString expected = path + QStringLiteral(":4:13: error: there is no entity 'nobody'; "
                                                   "declare it in <Entities> [unknown-entity]\n");
    QCOMPARE(QString::fromUtf8(r.out), expected);
}

void TestCli::checkJson()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("bad.mpml3d"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("<MPML3D><Head><Entities><Entity type=\"human\" name=\"a\"/></Entities></Head>"
            "<Body startImmediately=\"t\"><Task name=\"t\"><Action>a.speek(\"x\")</Action></Task>"
            "</Body></MPML3D>");
    f.close();
    const Run r =
        run({QStringLiteral("check"), QStringLiteral("--format"), QStringLiteral("json"), path});
    QCOMPARE(r.exitCode, 1);
    const QJsonArray a = QJsonDocument::fromJson(r.out).array();
    QCOMPARE(a.size(), 1);
    const QJsonObject d = a.first().toObject();
    QCOMPARE(d["code"].toString(), QStringLiteral("unknown-command"));
    QCOMPARE(d["severity"].toString(), QStringLiteral("error"));
    QCOMPARE(d["range"]["start"]["offset"].toInt(), 125);
    QCOMPARE(d["range"]["end"]["offset"].toInt(), 130);
    QCOMPARE(d["fix"]["edits"][0]["newText"].toString(), QStringLiteral("speak"));
}

void TestCli::usageErrors()
{
    QCOMPARE(run({}).exitCode, 2);
    QCOMPARE(run({QStringLiteral("frobnicate")}).exitCode, 2);
    QCOMPARE(run({QStringLiteral("check")}).exitCode, 2);
    const Run missing = run({QStringLiteral("check"), QStringLiteral("/nonexistent/x.mpml3d")});
    QCOMPARE(missing.exitCode, 1);
    QVERIFY(missing.out.contains("cannot read the file"));
}

void TestCli::schemaAndReference()
{
    const Run s = run({QStringLiteral("schema")});
    QCOMPARE(s.exitCode, 0);
    QVERIFY(s.out.contains("<xs:schema"));
    const Run r = run({QStringLiteral("reference")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.out.startsWith("# MPML3D language reference"));
}

void TestCli::runWritesTheSpeechTrack()
{
    QTemporaryDir dir;
    const QString script = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");
    const QString trace = dir.filePath(QStringLiteral("trace.jsonl"));
    const QString wav = dir.filePath(QStringLiteral("speech.wav"));
    const Run r = run({QStringLiteral("run"), script, QStringLiteral("--trace"), trace,
                       QStringLiteral("--wav"), wav});
    QVERIFY2(r.exitCode == 0, r.err.constData());
    const mpml3d::speech::WavFile w = mpml3d::speech::readWav(wav);
    QVERIFY2(w.ok, qPrintable(w.error));
    QCOMPARE(w.sampleRate, 22050);
    QFile f(trace);
    QVERIFY(f.open(QIODevice::ReadOnly));
    double last = 0;
    QList<double> words;
    for (const QByteArray &l : f.readAll().split('\n')) {
        const QJsonObject o = QJsonDocument::fromJson(l).object();
        if (o.isEmpty()) continue;
        last = o.value(u"t").toDouble();
        if (o.value(u"ev").toString() == u"speech.word") words << last;
    }
    QVERIFY(words.size() > 10);
    // As long as the plot: to its last event, within the step that ends it.
    const double seconds = double(w.samples.size()) / 22050;
    QVERIFY2(
        seconds >= last - 0.001 && seconds <= last + 1.0 / 60 + 0.001,
        qPrintable(QStringLiteral("%1 s of audio, the plot ends at %2 s").arg(seconds).arg(last)));
    // Speech where the words are.
    for (double t : words) {
        const size_t from = size_t(t * 22050), to = std::min(w.samples.size(), from + 1500);
        double e = 0;
        for (size_t i = from; i < to; ++i)
            e += double(w.samples[i]) * w.samples[i];
        QVERIFY2(to > from && std::sqrt(e / double(to - from)) > 200,
                 qPrintable(QStringLiteral("silent at the word at %1 s").arg(t)));
    }
    // --until cuts the track where the run stops; a file that cannot be written fails.
    const Run two = run({QStringLiteral("run"), script, QStringLiteral("--until"),
                         QStringLiteral("2"), QStringLiteral("--wav"), wav});
    QCOMPARE(two.exitCode, 0);
    QCOMPARE(qsizetype(mpml3d::speech::readWav(wav).samples.size()), qsizetype(2 * 22050));
    const Run bad =
        run({QStringLiteral("run"), script, QStringLiteral("--until"), QStringLiteral("1"),
             QStringLiteral("--wav"), dir.filePath(QStringLiteral("missing/speech.wav"))});
    QCOMPARE(bad.exitCode, 1);
    QVERIFY2(bad.err.contains("cannot write") && bad.err.contains("missing/speech.wav"),
             bad.err.constData());
}

void TestCli::renderWritesTheSpeechTrackBesideTheFrames()
{
    QTemporaryDir dir;
    const QString script = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");
    const QString wav = dir.filePath(QStringLiteral("frames/speech.wav"));
    // Under the sanitizers, Mesa's driver leaks a few bytes it allocates when the context is
    // made and frees no more once it is unloaded (the report names no module of ours), as
    // tests/viewport says for its render suites: leak checking is off for this render only.
    const QByteArray asanOptions = qgetenv("ASAN_OPTIONS");
    qputenv("ASAN_OPTIONS",
            asanOptions.isEmpty() ? QByteArray("detect_leaks=0") : asanOptions + ":detect_leaks=0");
    const Run r = run({QStringLiteral("render"), script, QStringLiteral("--fps"),
                       QStringLiteral("4"), QStringLiteral("--until"), QStringLiteral("2"),
                       QStringLiteral("--size"), QStringLiteral("64x48"), QStringLiteral("--out"),
                       dir.filePath(QStringLiteral("frames")), QStringLiteral("--wav"), wav});
    if (asanOptions.isEmpty())
        qunsetenv("ASAN_OPTIONS");
    else
        qputenv("ASAN_OPTIONS", asanOptions);
    QVERIFY2(r.exitCode == 0, r.err.constData());
    QCOMPARE(r.out.count(".png\n"), 9);
    QVERIFY(r.out.endsWith("speech.wav\n"));
    // The track to the last frame, the same as run writes.
    const mpml3d::speech::WavFile frames = mpml3d::speech::readWav(wav);
    QVERIFY2(frames.ok, qPrintable(frames.error));
    QCOMPARE(qsizetype(frames.samples.size()), qsizetype(2 * 22050));
    const QString ran = dir.filePath(QStringLiteral("run.wav"));
    QCOMPARE(run({QStringLiteral("run"), script, QStringLiteral("--until"), QStringLiteral("2"),
                  QStringLiteral("--wav"), ran})
                 .exitCode,
             0);
    QCOMPARE(frames.samples, mpml3d::speech::readWav(ran).samples);
}

void TestCli::runWritesTheTrace()
{
    QTemporaryDir dir;
    const QString input = dir.filePath(QStringLiteral("in.txt"));
    QFile in(input);
    QVERIFY(in.open(QIODevice::WriteOnly));
    in.write("# the user looks away\n0.5 user.attention 0.1\n");
    in.close();
    const QString script = QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d");
    const QString trace = dir.filePath(QStringLiteral("trace.jsonl"));
    const Run r =
        run({QStringLiteral("run"), script, QStringLiteral("--input"), input,
             QStringLiteral("--until"), QStringLiteral("3"), QStringLiteral("--trace"), trace});
    QCOMPARE(r.exitCode, 0);
    QFile f(trace);
    QVERIFY(f.open(QIODevice::ReadOnly));
    const QList<QByteArray> lines = f.readAll().split('\n');
    QVERIFY(lines.size() > 10);
    QVERIFY(lines.first().startsWith("{\"t\":0.000,\"ev\":\"task.start\""));
    bool preempted = false;
    for (const QByteArray &l : lines) {
        preempted =
            preempted || (l.contains("\"task.preempt\"") && l.contains("\"by\":\"regain\""));
        if (!l.isEmpty()) QVERIFY2(QJsonDocument::fromJson(l).isObject(), l.constData());
    }
    QVERIFY(preempted);
    // Stdout by default, and the same trace twice.
    const Run a =
        run({QStringLiteral("run"), script, QStringLiteral("--until"), QStringLiteral("2")});
    const Run b =
        run({QStringLiteral("run"), script, QStringLiteral("--until"), QStringLiteral("2")});
    QCOMPARE(a.exitCode, 0);
    QVERIFY(!a.out.isEmpty());
    QCOMPARE(a.out, b.out);
    // An invalid script or input is refused with its diagnostics.
    const QString bad = dir.filePath(QStringLiteral("bad.txt"));
    QFile bf(bad);
    QVERIFY(bf.open(QIODevice::WriteOnly));
    bf.write("1 user.atention 0.1\n");
    bf.close();
    const Run c = run({QStringLiteral("run"), script, QStringLiteral("--input"), bad});
    QCOMPARE(c.exitCode, 1);
    QVERIFY2(c.err.contains(
                 "bad.txt:1:8: error: user has no state 'atention' (did you mean 'attention'?)"),
             c.err.constData());
}

void TestCli::animInspects()
{
    const QString catalog = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");
    // Weights: one line per sample, summing to 1; at a sample's position that sample alone.
    const Run w = run({QStringLiteral("anim"), QStringLiteral("weights"), catalog,
                       QStringLiteral("beat"), QStringLiteral("0.3"), QStringLiteral("0.7")});
    QCOMPARE(w.exitCode, 0);
    double sum = 0;
    int samples = 0;
    for (const QByteArray &line : w.out.split('\n'))
        if (line.contains(".anim.xml")) {
            sum += line.split('\t').first().toDouble();
            ++samples;
        }
    QCOMPARE(samples, 4);
    QVERIFY(std::abs(sum - 1) < 1e-4);
    const Run corner =
        run({QStringLiteral("anim"), QStringLiteral("weights"), catalog, QStringLiteral("beat"),
             QStringLiteral("speed=1"), QStringLiteral("amplitude=1")});
    QVERIFY2(corner.out.contains("1\tanimations/beat_fast_large.anim.xml"), corner.out.constData());
    // A transition: d_max, per channel d_i and control points; the CSV has its header.
    QTemporaryDir dir;
    const QString csv = dir.filePath(QStringLiteral("tr.csv"));
    const Run t = run({QStringLiteral("anim"), QStringLiteral("transition"), catalog,
                       QStringLiteral("--from"), QStringLiteral("beat@0.5"), QStringLiteral("--to"),
                       QStringLiteral("point"), QStringLiteral("--variant"),
                       QStringLiteral("C1ALS"), QStringLiteral("--csv"), csv});
    QCOMPARE(t.exitCode, 0);
    QVERIFY(t.out.contains("variant C1ALS, d_max "));
    QVERIFY(t.out.contains("d_i ") && t.out.contains("b0..b3"));
    QFile f(csv);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QVERIFY(f.readLine().startsWith("t,joint,channel,c0,c1,c2,c3,d0,d1,d2"));
    // --metrics: a row per moving channel and variant, all seven unless --variant names one;
    // into rest as well as into a gesture.
    const QStringList metrics{
        QStringLiteral("anim"),   QStringLiteral("transition"), catalog,
        QStringLiteral("--from"), QStringLiteral("wave@0.8"),   QStringLiteral("--to"),
        QStringLiteral("rest"),   QStringLiteral("--metrics")};
    const Run m = run(metrics);
    QCOMPARE(m.exitCode, 0);
    const QList<QByteArray> rows = m.out.trimmed().split('\n');
    QVERIFY(rows.first().startsWith("joint\tchannel\tvariant\td_i(s)\td_max(s)\tgap(deg|mm)"));
    QSet<QByteArray> variants;
    for (qsizetype i = 1; i < rows.size(); ++i) {
        const QList<QByteArray> cells = rows[i].split('\t');
        QCOMPARE(cells.size(), 10);
        variants.insert(cells[2]);
    }
    QCOMPARE(variants,
             (QSet<QByteArray>{"C0", "C1", "C1A", "C1AL", "C1ALS", "fade", "inertialization"}));
    QCOMPARE(run(metrics).out, m.out); // deterministic
    const Run one = run(metrics + QStringList{QStringLiteral("--variant"), QStringLiteral("C1A"),
                                              QStringLiteral("--to"), QStringLiteral("point")});
    QCOMPARE(one.exitCode, 0);
    const QList<QByteArray> oneRows = one.out.trimmed().split('\n');
    QVERIFY(oneRows.size() > 1);
    for (qsizetype i = 1; i < oneRows.size(); ++i)
        QCOMPARE(oneRows[i].split('\t').at(2), QByteArray("C1A"));
    // A trigger session: queue, interrupt, stop; the same run twice gives the same output.
    const QStringList session{QStringLiteral("anim"), QStringLiteral("trigger"), catalog,
                              QStringLiteral("beat@0; invite@0.5!; stop@1.2")};
    const Run a = run(session), b = run(session);
    QCOMPARE(a.exitCode, 0);
    QCOMPARE(a.out, b.out);
    QVERIFY2(a.out.contains("0.5      gesture.end beat#1 (interrupted)"), a.out.constData());
    QVERIFY(a.out.contains("transition.begin C1AL") && a.out.contains("-> rest"));
    // Mistakes are named with what exists.
    const Run bad =
        run({QStringLiteral("anim"), QStringLiteral("trigger"), catalog, QStringLiteral("bet@0")});
    QCOMPARE(bad.exitCode, 1);
    QVERIFY2(bad.err.contains("column 1: unknown gesture 'bet'"), bad.err.constData());
    const Run syntax =
        run({QStringLiteral("anim"), QStringLiteral("trigger"), catalog, QStringLiteral("beat 0")});
    QCOMPARE(syntax.exitCode, 1);
    QVERIFY2(syntax.err.contains("expected '@TIME'"), syntax.err.constData());
}

void TestCli::numericOptionsRefuseBadNumbers_data()
{
    // Every numeric argument of every command, with {} where the number goes. Each is given
    // what is not a finite number in its range; the file named does not exist, so a good
    // value gets past the option (exit 1, or a usage error that does not name it).
    QTest::addColumn<QStringList>("args");
    QTest::addColumn<QString>("option"); ///< how the message names it
    QTest::addColumn<QString>("good");
    QTest::addColumn<QStringList>("bad"); ///< besides those that no option takes
    const QString script = QStringLiteral("/nonexistent/x.mpml3d");
    const QString catalog = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");
    const QString none = QStringLiteral("/nonexistent/catalog");
    const QStringList negative{QStringLiteral("-5"), QStringLiteral("-0.5")};
    const QStringList nonPositive = negative + QStringList{QStringLiteral("0")};
    auto row = [](const char *name, const QString &line, const char *option, const char *good,
                  const QStringList &bad) {
        QTest::newRow(name) << line.split(u' ') << QString::fromUtf8(option)
                            << QString::fromUtf8(good) << bad;
    };
    row("run --until", "run " + script + " --until {}", "--until", "3", negative);
    row("run --step", "run " + script + " --step {}", "--step", "0.01", nonPositive);
    row("run --seed", "run " + script + " --seed {}", "--seed", "7",
        negative + QStringList{QStringLiteral("1.5"), QStringLiteral("4294967296")});
    row("render --fps", "render " + script + " --fps {} --until 1", "--fps", "25", nonPositive);
    row("render --until", "render " + script + " --fps 25 --until {}", "--until", "2", negative);
    row("render --at", "render " + script + " --at 0.5,{}", "--at", "1", negative);
    row("render --size", "render " + script + " --at 1 --size {}x480", "--size", "640",
        nonPositive + QStringList{QStringLiteral("8")});
    row("play --speed", "play " + script + " --speed {}", "--speed", "0.5", nonPositive);
    row("import --scale", "import /nonexistent/x.bvh --out /nonexistent --scale {}", "--scale",
        "0.01", nonPositive);
    row("anim sample --at", "anim sample " + none + " beat --at {}", "--at", "0.5", negative);
    row("anim transition --from", "anim transition " + none + " --from beat@{} --to point",
        "--from", "0.5", negative);
    row("anim transition --rate", "anim transition " + none + " --from beat@1 --to point --rate {}",
        "--rate", "30", nonPositive);
    row("anim transition --scale",
        "anim transition " + none + " --from beat@1 --to point --scale {}", "--scale", "0.5",
        nonPositive);
    row("anim trigger --rate", "anim trigger " + none + " beat@0 --rate {}", "--rate", "30",
        nonPositive);
    row("anim trigger --scale", "anim trigger " + none + " beat@0 --scale {}", "--scale", "2",
        nonPositive);
    row("anim trigger --duration", "anim trigger " + none + " beat@0 --duration {}", "--duration",
        "5", negative);
    row("anim weights values", "anim weights " + catalog + " beat {} 0.5", "adverb 'speed'", "0.5",
        {});
    row("anim sample --adverbs", "anim sample " + catalog + " beat --adverbs speed={} --at 0.5",
        "adverb 'speed'", "0.5", {});
    row("anim trigger time", "anim trigger " + catalog + " beat@{}", "script: column", "0.5",
        negative);
}

void TestCli::numericOptionsRefuseBadNumbers()
{
    QFETCH(QStringList, args);
    QFETCH(QString, option);
    QFETCH(QString, good);
    QFETCH(QStringList, bad);
    auto with = [&](const QString &value) {
        QStringList a = args;
        for (QString &s : a)
            s.replace(QStringLiteral("{}"), value);
        return a;
    };
    // A good value is taken: whatever fails next does not concern the option. (play opens
    // its window offscreen, to fail on the missing file.)
    qputenv("QT_QPA_PLATFORM", "offscreen");
    const Run ok = run(with(good));
    qunsetenv("QT_QPA_PLATFORM");
    QVERIFY2(ok.exitCode != -1, "crashed");
    QVERIFY2(!ok.err.contains(" takes ") && !ok.err.contains("times are"), ok.err.constData());
    const QStringList always{QStringLiteral("nan"),    QStringLiteral("inf"),
                             QStringLiteral("-inf"),   QStringLiteral("1e300"),
                             QStringLiteral("1e999"),  QStringLiteral("abc"),
                             QStringLiteral("12abc"),  QStringLiteral("0x10"),
                             QStringLiteral("\u0663"), QStringLiteral("\uFF11")};
    for (const QString &value : always + bad) {
        const QStringList a = with(value);
        const Run r = run(a);
        const QByteArray what = (a.join(u' ')).toUtf8();
        // 2 for a usage error; 1 where the number is checked against what a catalog holds.
        QVERIFY2(r.exitCode == 2 || r.exitCode == 1,
                 what + ": " + QByteArray::number(r.exitCode) + " " + r.err);
        QVERIFY2(r.err.contains(option.toUtf8()), what + ": " + r.err);
        if (option.startsWith(u"script")) continue; // the trigger script's own messages
        // The message quotes what was given: the number, or the argument that holds it.
        const QString arg = a[args.indexOf(QRegularExpression(QStringLiteral(".*\\{\\}.*")))];
        QVERIFY2(r.err.contains(" takes ") && (r.err.contains("'" + value.toUtf8() + "'") ||
                                               r.err.contains("'" + arg.toUtf8() + "'")),
                 what + ": " + r.err);
    }
}

void TestCli::runStreamsTheTrace()
{
    // Two tasks that start each other, with time passing: a run without end. Its trace
    // comes out while it plays, and a run that is killed leaves whole lines behind.
    QTemporaryDir dir;
    const QString script = dir.filePath(QStringLiteral("loop.mpml3d"));
    QFile f(script);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/></Entities></Head>"
            "<Body startImmediately=\"ping\">"
            "<Task name=\"ping\" startOn=\"pong.end\"><Action>yuki.speak(\"Ping.\")</Action>"
            "<Action>yuki.wait(0.5)</Action></Task>"
            "<Task name=\"pong\" startOn=\"ping.end\"><Action>yuki.speak(\"Pong.\")</Action>"
            "<Action>yuki.wait(0.5)</Action></Task></Body></MPML3D>");
    f.close();
    const QString trace = dir.filePath(QStringLiteral("trace.jsonl"));
    for (const bool toFile : {true, false}) {
        QProcess p;
        QStringList args{QStringLiteral("run"), script, QStringLiteral("--until"),
                         QStringLiteral("1e9")};
        if (toFile) args << QStringLiteral("--trace") << trace;
        p.start(QStringLiteral(MPML3D_CLI), args);
        QVERIFY(p.waitForStarted(30000));
        QByteArray out;
        const auto lines = [&] {
            if (toFile) {
                QFile t(trace);
                return t.open(QIODevice::ReadOnly) ? t.readAll().count('\n') : qsizetype(0);
            }
            out += p.readAllStandardOutput();
            return out.count('\n');
        };
        QTRY_VERIFY_WITH_TIMEOUT(lines() > 2000, 60000);
        QCOMPARE(p.state(), QProcess::Running); // still playing
        p.kill();
        p.waitForFinished(30000);
        if (toFile) {
            QFile t(trace);
            QVERIFY(t.open(QIODevice::ReadOnly));
            out = t.readAll();
        }
        const QList<QByteArray> all = out.left(out.lastIndexOf('\n')).split('\n');
        QVERIFY(all.size() > 2000);
        for (const QByteArray &l : all)
            QVERIFY2(QJsonDocument::fromJson(l).isObject(), l.constData());
        QVERIFY(all.first().startsWith("{\"t\":0.000,\"ev\":\"task.start\""));
    }
}

void TestCli::diagnosticsSurviveNulBytes()
{
    // Binary junk in an input file: every diagnostic is printed, those after a NUL too.
    QTemporaryDir dir;
    const QString input = dir.filePath(QStringLiteral("junk.txt"));
    QFile in(input);
    QVERIFY(in.open(QIODevice::WriteOnly));
    static const char junk[] = "1 user.attention \0\x01\x02junk\n2 usr.attention 0.1\n"
                               "\0\0\0\n3 user.atention 0.1\n";
    in.write(junk, sizeof junk - 1);
    in.close();
    const Run r = run({QStringLiteral("run"),
                       QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d"),
                       QStringLiteral("--input"), input});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.err.contains("junk.txt:1:18: error: unexpected control character U+0000"),
             r.err.constData());
    QVERIFY2(r.err.contains("junk.txt:3:1: error: unexpected control character U+0000"),
             r.err.constData());
    QVERIFY2(r.err.contains("junk.txt:2:3: error: the script declares no entity 'usr'"),
             r.err.constData());
    QVERIFY2(r.err.contains("junk.txt:4:8: error: user has no state 'atention'"),
             r.err.constData());
    QVERIFY(!r.err.contains('\0'));
}

void TestCli::endlessFilesAreRefused()
{
    // A script, an input file, a catalog and a file to import, each a symlink to /dev/zero
    // (size() 0, no end): refused with a message, never read until memory runs out.
    QTemporaryDir dir;
    const QString zero = dir.filePath(QStringLiteral("zero.mpml3d"));
    QVERIFY(QFile::link(QStringLiteral("/dev/zero"), zero));
    const QString catalog = dir.filePath(QStringLiteral("character"));
    QVERIFY(QDir().mkpath(catalog));
    QVERIFY(QFile::link(QStringLiteral("/dev/zero"), catalog + QStringLiteral("/gestures.xml")));
    QVERIFY(QFile::link(
        QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin/mannequin.model.xml"),
        catalog + QStringLiteral("/mannequin.model.xml")));
    const QString bvh = dir.filePath(QStringLiteral("zero.bvh"));
    QVERIFY(QFile::link(QStringLiteral("/dev/zero"), bvh));
    const QString script = QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d");
    const QList<QStringList> commands{
        {QStringLiteral("check"), zero},
        {QStringLiteral("run"), zero},
        {QStringLiteral("run"), script, QStringLiteral("--input"), zero},
        {QStringLiteral("anim"), QStringLiteral("weights"), catalog, QStringLiteral("beat")},
        {QStringLiteral("import"), bvh, QStringLiteral("--out"), dir.filePath("out")}};
    for (const QStringList &c : commands) {
        const Run r = run(c);
        QVERIFY2(r.exitCode == 1, qPrintable(c.join(u' ') + u' ' + QString::number(r.exitCode)));
        const QByteArray said = r.out + r.err;
        // Refused unread: at the limit, or (a link out of a character's folder) before it.
        QVERIFY2(said.contains("does not end") || said.contains("not a regular file") ||
                     said.contains("outside the character's folder"),
                 said.constData());
    }
}

void TestCli::numbersOutOfRangeArePlaced()
{
    // wait(1e999) used to wait 0 s: now an error at the number, file:line:col.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("n.mpml3d"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\"/></Entities></Head>\n"
            "<Body><Task name=\"t\"><Action>yuki.wait(1e999)</Action></Task></Body></MPML3D>\n");
    f.close();
    const Run r = run({QStringLiteral("check"), path});
    QCOMPARE(r.exitCode, 1);
    QVERIFY2(r.out.contains(path.toUtf8() + ":2:40: error: 1e999 is out of range"),
             r.out.constData());
}

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
