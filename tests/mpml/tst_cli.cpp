// `mpml3d check`, `schema` and `reference` as a shell script or an editor calls them.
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
        p.waitForFinished(60000);
        return {p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
                p.readAllStandardOutput(), p.readAllStandardError()};
    }

private slots:
    void checkCleanExitsZero();
    void checkErrorsExitOneInCompilerFormat();
    void checkJson();
    void usageErrors();
    void schemaAndReference();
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

QTEST_GUILESS_MAIN(TestCli)
#include "tst_cli.moc"
