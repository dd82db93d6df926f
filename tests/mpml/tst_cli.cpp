// `mpml3d check`, `schema`, `reference`, `run` and `anim` as a shell script or an editor
// calls them.
#include "waits.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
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
    Run run(const QStringList &args)
    {
        QProcess p;
        p.start(QStringLiteral(MPML3D_CLI), args);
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
    void animInspects();
};

void TestCli::checkCleanExitsZero()
{
    const Run r = run({QStringLiteral("check"),
                       QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d")});
    QCOMPARE(r.exitCode, 0);
    QVERIFY(r.err.contains("0 errors"));
}

void TestCli::checkErrorsExitOneInCompilerFormat()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("bad.mpml3d"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write("<MPML3D>\n<Body>\n  <Task name=\"t\">\n    <Action>nobody.speak(\"x\")</Action>\n  "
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
            "<Body><Task name=\"t\"><Action>a.speek(\"x\")</Action></Task></Body></MPML3D>");
    f.close();
    const Run r =
        run({QStringLiteral("check"), QStringLiteral("--format"), QStringLiteral("json"), path});
    QCOMPARE(r.exitCode, 1);
    const QJsonArray a = QJsonDocument::fromJson(r.out).array();
    QCOMPARE(a.size(), 1);
    const QJsonObject d = a.first().toObject();
    QCOMPARE(d["code"].toString(), QStringLiteral("unknown-command"));
    QCOMPARE(d["severity"].toString(), QStringLiteral("error"));
    QCOMPARE(d["range"]["start"]["offset"].toInt(), 104);
    QCOMPARE(d["range"]["end"]["offset"].toInt(), 109);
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
                 "bad.txt:1:1: error: user has no state 'atention' (did you mean 'attention'?)"),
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

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
