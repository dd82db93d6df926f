// Golden traces: one folder per case with the script, optional input and seed, and the
// expected JSON Lines. MPML3D_UPDATE_GOLDEN=1 rewrites them; review the diff.
#include "goldentraces.h"

using namespace mpml3d;
using test::readAll;

class TestTraces : public QObject
{
    Q_OBJECT

private slots:
    void golden_data();
    void golden();
};

void TestTraces::golden_data()
{
    test::addGoldenTraceRows();
}

void TestTraces::golden()
{
    QFETCH(QString, dir);
    const test::GoldenCase c = test::loadGoldenCase(dir);
    const CheckResult &r = c.check;
    QVERIFY2(!hasErrors(r.diagnostics),
             qPrintable(formatDiagnosticsText(QStringLiteral("script"), r.diagnostics)));
    player::Player p(r.plot, c.options);
    if (c.input) {
        QVERIFY(c.input->diagnostics.isEmpty());
        QVERIFY(c.input->check(*r.document).isEmpty());
        p.setInput(*c.input);
    }
    player::TraceRecorder rec;
    p.addObserver(&rec);
    p.start();
    while (!p.finished() && p.time() < 60)
        p.step();
    QVERIFY2(p.finished(), "the plot did not finish within 60 s");
    const QByteArray actual = rec.lines().toUtf8();
    const QString expectedPath = dir + QStringLiteral("/expected.jsonl");
    if (qEnvironmentVariableIsSet("MPML3D_UPDATE_GOLDEN")) {
        QFile f(expectedPath);
        QVERIFY(f.open(QIODevice::WriteOnly));
        f.write(actual);
    }
    QCOMPARE(QString::fromUtf8(actual), QString::fromUtf8(readAll(expectedPath)));
}

QTEST_GUILESS_MAIN(TestTraces)
#include "tst_traces.moc"
