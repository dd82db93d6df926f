// Golden traces: one folder per case with the script, optional input and seed, and the
// expected JSON Lines. MPML3D_UPDATE_GOLDEN=1 rewrites them; review the diff.
#include "mpml/validator.h"
#include "player/player.h"

#include <QDir>
#include <QtTest>

using namespace mpml3d;

static QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

class TestTraces : public QObject
{
    Q_OBJECT

private slots:
    void golden_data();
    void golden();
};

void TestTraces::golden_data()
{
    QTest::addColumn<QString>("dir");
    const QDir cases(QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces"));
    const QStringList names = cases.entryList(QDir::Dirs | QDir::NoDotAndDotDot, QDir::Name);
    QVERIFY(names.size() >= 9);
    for (const QString &n : names)
        QTest::newRow(qPrintable(n)) << cases.absoluteFilePath(n);
}

void TestTraces::golden()
{
    QFETCH(QString, dir);
    const CheckResult r = checkFile(dir + QStringLiteral("/script.mpml3d"));
    QVERIFY2(!hasErrors(r.diagnostics),
             qPrintable(formatDiagnosticsText(QStringLiteral("script"), r.diagnostics)));
    const quint32 seed =
        QString::fromUtf8(readAll(dir + QStringLiteral("/seed"))).trimmed().toUInt();
    player::Player::Options options;
    options.seed = seed;
    player::Player p(r.plot, options);
    if (QFile::exists(dir + QStringLiteral("/input.txt"))) {
        const player::InputScript in =
            player::InputScript::parseFile(dir + QStringLiteral("/input.txt"));
        QVERIFY(in.diagnostics.isEmpty());
        QVERIFY(in.check(*r.document).isEmpty());
        p.setInput(in);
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
