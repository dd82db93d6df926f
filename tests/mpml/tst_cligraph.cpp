// `mpml3d graph` as a shell script calls it: the JSON against what each script says (read
// here from its parsed elements), the DOT accepted by Graphviz, SVG through dot, and what
// happens on errors, bad arguments and without Graphviz.
#include "mpml/parser.h"
#include "waits.h"

#include <QDir>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <map>

using namespace mpml3d;

namespace {

struct Run
{
    int exitCode = -1;
    QByteArray out, err;
};

Run run(const QStringList &args, const QProcessEnvironment &env = QProcessEnvironment())
{
    QProcess p;
    if (!env.isEmpty()) p.setProcessEnvironment(env);
    p.start(QStringLiteral(MPML3D_CLI), args);
    const bool finished = p.waitForFinished(mpml3d::test::kProcessTimeoutMs);
    return {finished && p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1,
            p.readAllStandardOutput(), p.readAllStandardError()};
}

bool inBody(const Document &doc, int i)
{
    for (int p = doc.element(i).parent; p >= 0; p = doc.element(p).parent)
        if (doc.element(p).is(lang::ElementKind::Body)) return true;
    return false;
}

QString kindOf(const Element &e)
{
    using K = lang::ElementKind;
    if (e.is(K::Task)) return QStringLiteral("task");
    if (e.is(K::Action)) return QStringLiteral("action");
    if (e.is(K::Perception)) return QStringLiteral("perception");
    if (e.is(K::Parallel) || e.is(K::Sequential) || e.is(K::Selected))
        return QStringLiteral("container");
    return {};
}

QStringList scripts()
{
    QStringList out;
    const QDir examples(QStringLiteral(MPML3D_SOURCE_DIR "/examples"));
    for (const QString &f : examples.entryList({QStringLiteral("*.mpml3d")}, QDir::Files))
        out << examples.filePath(f);
    const QDir traces(QStringLiteral(MPML3D_SOURCE_DIR "/tests/runtime/traces"));
    for (const QString &n : traces.entryList(QDir::Dirs | QDir::NoDotAndDotDot))
        out << traces.filePath(n + QStringLiteral("/script.mpml3d"));
    return out;
}

QString writeFile(const QTemporaryDir &dir, const char *name, const QByteArray &text)
{
    const QString path = dir.filePath(QString::fromUtf8(name));
    QFile f(path);
    if (!f.open(QIODevice::WriteOnly)) return {};
    f.write(text);
    return path;
}

} // namespace

class TestCliGraph : public QObject
{
    Q_OBJECT

private slots:
    void jsonMatchesTheScript_data()
    {
        QTest::addColumn<QString>("path");
        for (const QString &s : scripts())
            QTest::newRow(qPrintable(QDir(QStringLiteral(MPML3D_SOURCE_DIR)).relativeFilePath(s)))
                << s;
    }

    // A node per task, container, action and perception of the body, with its kind, name,
    // line and manager; a startOn edge per reference in the startOn attributes, a stopOn
    // edge per stopOn reference, a startImmediately edge per name; edges name nodes that
    // exist.
    void jsonMatchesTheScript()
    {
        QFETCH(QString, path);
        const Run r = run(
            {QStringLiteral("graph"), path, QStringLiteral("--format"), QStringLiteral("json")});
        QCOMPARE(r.exitCode, 0);
        QJsonParseError error;
        const QJsonDocument json = QJsonDocument::fromJson(r.out, &error);
        QCOMPARE(error.error, QJsonParseError::NoError);
        const QJsonArray nodes = json[QStringLiteral("nodes")].toArray();
        const QJsonArray edges = json[QStringLiteral("edges")].toArray();

        const auto doc = Parser().parseFile(path);
        // The oracle: the script's elements in the body, in document order (after Start).
        QList<const Element *> expected;
        std::map<QString, int> edgeCounts;
        for (size_t i = 0; i < doc->elements.size(); ++i) {
            const Element &e = doc->elements[i];
            if (e.is(lang::ElementKind::Body))
                edgeCounts["startImmediately"] +=
                    int(e.attributeValue(QStringLiteral("startImmediately")).split(u',').size());
            if (!inBody(*doc, int(i)) || kindOf(e).isEmpty()) continue;
            expected << &e;
            for (const char *attribute : {"startOn", "stopOn"})
                if (const Attribute *a = e.attribute(QString::fromLatin1(attribute)))
                    edgeCounts[attribute] += int(a->value.toString().split(u',').size());
            if (e.parent >= 0 && kindOf(doc->element(e.parent)) != u"perception" &&
                !kindOf(doc->element(e.parent)).isEmpty())
                ++edgeCounts["contains"];
            if (e.is(lang::ElementKind::Action) &&
                e.text.trimmed().startsWith(QStringLiteral("scene.startTask")))
                ++edgeCounts["startTask"];
            if (e.is(lang::ElementKind::Action) &&
                e.text.trimmed().startsWith(QStringLiteral("scene.stopTask")))
                ++edgeCounts["stopTask"];
        }
        QCOMPARE(nodes.size(), expected.size() + 1);
        QCOMPARE(nodes[0][QStringLiteral("kind")].toString(), QStringLiteral("start"));
        for (qsizetype k = 0; k < expected.size(); ++k) {
            const Element &e = *expected[k];
            const QJsonObject n = nodes[k + 1].toObject();
            QCOMPARE(n[QStringLiteral("id")].toInt(), int(k + 1));
            QCOMPARE(n[QStringLiteral("kind")].toString(), kindOf(e));
            QCOMPARE(n[QStringLiteral("line")].toInt(), doc->range(e.span).start.line);
            if (const Attribute *name = e.attribute(QStringLiteral("name")))
                QCOMPARE(n[QStringLiteral("name")].toString(), name->value.toString());
            QVERIFY(!n[QStringLiteral("key")].toString().isEmpty());
            if (e.is(lang::ElementKind::Task)) {
                QCOMPARE(n[QStringLiteral("manager")].toString(),
                         e.attributeValue(QStringLiteral("manager"), QStringLiteral("scene")));
                QCOMPARE(n[QStringLiteral("priority")].toInt(),
                         e.attributeValue(QStringLiteral("priority"), QStringLiteral("0")).toInt());
                QVERIFY(n[QStringLiteral("parent")].isNull());
            } else if (kindOf(e) == u"perception") {
                QVERIFY(n[QStringLiteral("manager")].isNull());
            } else {
                QVERIFY(n[QStringLiteral("parent")].toInt() > 0);
            }
        }
        std::map<QString, int> counts;
        for (const QJsonValue &v : edges) {
            const QJsonObject e = v.toObject();
            ++counts[e[QStringLiteral("kind")].toString()];
            QVERIFY(!e[QStringLiteral("broken")].toBool());
            QVERIFY(e[QStringLiteral("from")].toInt() < nodes.size());
            QVERIFY(e[QStringLiteral("to")].toInt() < nodes.size());
            QVERIFY(e[QStringLiteral("line")].toInt() > 0);
        }
        std::map<QString, int> expectedCounts;
        for (const auto &[k, c] : edgeCounts)
            if (c > 0) expectedCounts[k] = c;
        QCOMPARE(counts, expectedCounts);
    }

    // A script with errors: its graph is printed all the same, with broken edges carrying
    // the unresolved names, the diagnostics go to stderr, and the exit status is 1.
    void errorsPrintTheGraphAndExitOne()
    {
        QTemporaryDir dir;
        const QString path =
            writeFile(dir, "bad.mpml3d",
                      "<MPML3D>\n<Body startImmediately=\"intro, missing\">\n"
                      "  <Task name=\"intro\"><Action>scene.wait(1)</Action></Task>\n"
                      "  <Task name=\"next\" startOn=\"intro.end, ghost.end\">"
                      "<Action>scene.startTask(\"nowhere\")</Action></Task>\n</Body>\n</MPML3D>\n");
        const Run r = run({QStringLiteral("graph"), path, QStringLiteral("--format=json")});
        QCOMPARE(r.exitCode, 1);
        QVERIFY(r.err.contains(":2:32: error: there is no task 'missing'"));
        QVERIFY(r.err.contains(":4:41: error: there is no activity or perception named 'ghost'"));
        const QJsonDocument json = QJsonDocument::fromJson(r.out);
        QVERIFY(json.isObject());
        QStringList broken;
        for (const QJsonValue &v : json[QStringLiteral("edges")].toArray())
            if (v[QStringLiteral("broken")].toBool())
                broken << v[QStringLiteral("kind")].toString() + u' ' +
                              v[QStringLiteral("unresolved")].toString() + u' ' +
                              QString::number(v[QStringLiteral("line")].toInt());
        QCOMPARE(broken, QStringList({QStringLiteral("startImmediately missing 2"),
                                      QStringLiteral("startOn ghost.end 4"),
                                      QStringLiteral("startTask nowhere 4")}));
        // The dot form of the same file: exit 1, a graph on stdout.
        const Run dot = run({QStringLiteral("graph"), path});
        QCOMPARE(dot.exitCode, 1);
        QVERIFY(dot.out.startsWith("digraph plot {"));
    }

    // DOT is the default and Graphviz accepts it; svg is laid out by dot.
    void dotAndSvg()
    {
        const QString path = QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d");
        const Run r = run({QStringLiteral("graph"), path});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.startsWith("digraph plot {"));
        const QString dot = QStandardPaths::findExecutable(QStringLiteral("dot"));
        if (dot.isEmpty()) QSKIP("Graphviz dot is not installed (setup.sh installs it)");
        QProcess p;
        p.start(dot, {QStringLiteral("-Tplain")});
        QVERIFY(p.waitForStarted(mpml3d::test::kProcessTimeoutMs));
        p.write(r.out);
        p.closeWriteChannel();
        QVERIFY(p.waitForFinished(mpml3d::test::kProcessTimeoutMs));
        QVERIFY2(p.exitCode() == 0, p.readAllStandardError().constData());
        const QByteArray plain = p.readAllStandardOutput();
        QVERIFY(plain.startsWith("graph "));
        QVERIFY(plain.contains("\nnode n1 "));
        const Run svg =
            run({QStringLiteral("graph"), path, QStringLiteral("--format"), QStringLiteral("svg")});
        QCOMPARE(svg.exitCode, 0);
        QVERIFY(svg.out.contains("<svg"));
        QVERIFY(svg.out.contains("</svg>"));
    }

    // Without Graphviz on the PATH svg fails with a message that says what to do; the
    // other formats need no other program.
    void svgWithoutGraphviz()
    {
        QTemporaryDir empty;
        QProcessEnvironment env = QProcessEnvironment::systemEnvironment();
        env.insert(QStringLiteral("PATH"), empty.path());
        const QString path = QStringLiteral(MPML3D_SOURCE_DIR "/examples/regain-attention.mpml3d");
        const Run r =
            run({QStringLiteral("graph"), path, QStringLiteral("--format"), QStringLiteral("svg")},
                env);
        QCOMPARE(r.exitCode, 1);
        QVERIFY(r.out.isEmpty());
        QVERIFY2(r.err.contains("needs Graphviz's dot program, which is not on the PATH"),
                 r.err.constData());
        QCOMPARE(
            run({QStringLiteral("graph"), path, QStringLiteral("--format"), QStringLiteral("json")},
                env)
                .exitCode,
            0);
    }

    void usageErrors_data()
    {
        QTest::addColumn<QStringList>("args");
        QTest::addColumn<QByteArray>("message");
        QTest::newRow("no file") << QStringList{QStringLiteral("graph")}
                                 << QByteArray("graph needs one script");
        QTest::newRow("two files")
            << QStringList{QStringLiteral("graph"), QStringLiteral("a"), QStringLiteral("b")}
            << QByteArray("graph needs one script");
        QTest::newRow("bad format")
            << QStringList{QStringLiteral("graph"), QStringLiteral("a"), QStringLiteral("--format"),
                           QStringLiteral("png")}
            << QByteArray("--format takes dot, svg or json, not 'png'");
        QTest::newRow("unknown option")
            << QStringList{QStringLiteral("graph"), QStringLiteral("a"), QStringLiteral("--lay")}
            << QByteArray("Unknown option 'lay'");
        QTest::newRow("format without value")
            << QStringList{QStringLiteral("graph"), QStringLiteral("a"), QStringLiteral("--format")}
            << QByteArray("Missing value after '--format'");
    }

    void usageErrors()
    {
        QFETCH(QStringList, args);
        QFETCH(QByteArray, message);
        const Run r = run(args);
        QCOMPARE(r.exitCode, 2);
        QVERIFY2(r.err.contains(message), r.err.constData());
        QVERIFY(r.err.contains("Usage: mpml3d graph [options] FILE"));
        QVERIFY(r.out.isEmpty());
    }

    void help()
    {
        const Run r = run({QStringLiteral("graph"), QStringLiteral("--help")});
        QCOMPARE(r.exitCode, 0);
        QVERIFY(r.out.contains("--format <format>"));
        QVERIFY(r.out.contains("exit status is 1"));
        const Run all = run({QStringLiteral("help")});
        QVERIFY(all.out.contains("graph FILE [--format dot|svg|json]"));
    }

    // A file that cannot be read is an error with the file's name, not a crash.
    void missingFile()
    {
        const Run r = run({QStringLiteral("graph"), QStringLiteral("/nonexistent/x.mpml3d")});
        QCOMPARE(r.exitCode, 1);
        QVERIFY(r.err.contains("/nonexistent/x.mpml3d"));
    }
};

QTEST_GUILESS_MAIN(TestCliGraph)
#include "tst_cligraph.moc"
