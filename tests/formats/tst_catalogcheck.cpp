// The catalog checks (formats/catalogcheck.h): each check on constructed broken catalogs,
// with its code, severity and place; distances on normalised adverb axes; every shipped
// catalog clean; `mpml3d check` on a gestures file as a process (output and exit status).
#include "formats/catalogcheck.h"
#include "mpml/catalogdiagnostics.h"
#include "mpml/reference.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QProcess>
#include <QTemporaryDir>
#include <QtTest>

#include <map>

using namespace mpml3d;
using formats::CatalogIssue;

namespace {

/// An animation file of duration 1 with the given phases ("name begin end [flags]" each,
/// flags a run of p, v and h for performing, vital and vitalHold) and one rotation channel
/// per joint.
QByteArray animation(const QStringList &phases, const QStringList &joints = {"root", "spine"})
{
    QByteArray out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                     "<Animation version=\"1\" name=\"x\" duration=\"1\">\n"
                     "    <Phases>\n";
    for (const QString &p : phases) {
        const QStringList f = p.split(u' ');
        out += QStringLiteral("        <Phase name=\"%1\" begin=\"%2\" end=\"%3\"")
                   .arg(f[0], f[1], f[2])
                   .toUtf8();
        const QString flags = f.size() > 3 ? f[3] : QString();
        if (flags.contains(u'p')) out += " performing=\"true\"";
        if (flags.contains(u'v')) out += " vital=\"true\"";
        if (flags.contains(u'h')) out += " vitalHold=\"true\"";
        out += "/>\n";
    }
    out += "    </Phases>\n";
    for (const QString &j : joints)
        out += QStringLiteral("    <Channel joint=\"%1\" type=\"rotation\">\n        0 1 0 0 0\n"
                              "    </Channel>\n")
                   .arg(j)
                   .toUtf8();
    return out + "</Animation>\n";
}

const QStringList kPhases{QStringLiteral("preparation 0 0.3"), QStringLiteral("stroke 0.3 0.6 p"),
                          QStringLiteral("retraction 0.6 1")};

const QByteArray kCatalog = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                            "<Gestures version=\"1\" model=\"m.model.xml\">\n"
                            "    <Gesture name=\"beat\">\n"
                            "        <Adverb name=\"speed\" min=\"0\" max=\"1\" default=\"0.5\"/>\n"
                            "        <Adverb name=\"size\" min=\"0\" max=\"1\"/>\n"
                            "        <Sample animation=\"a.anim.xml\" position=\"0 0\"/>\n"
                            "        <Sample animation=\"b.anim.xml\" position=\"1 0\"/>\n"
                            "        <Sample animation=\"c.anim.xml\" position=\"0 1\"/>\n"
                            "    </Gesture>\n"
                            "    <Gesture name=\"nod\">\n"
                            "        <Sample animation=\"n.anim.xml\"/>\n"
                            "    </Gesture>\n"
                            "</Gestures>\n";

/// The files of a clean catalog: its gestures file, model and animations.
std::map<QString, QByteArray> cleanFiles()
{
    return {{QStringLiteral("gestures.xml"), kCatalog},
            {QStringLiteral("m.model.xml"),
             "<Model version=\"1\" name=\"m\">\n    <Joints>\n"
             "        <Joint name=\"root\"/>\n        <Joint name=\"spine\" parent=\"root\"/>\n"
             "    </Joints>\n</Model>\n"},
            {QStringLiteral("a.anim.xml"), animation(kPhases)},
            {QStringLiteral("b.anim.xml"), animation(kPhases)},
            {QStringLiteral("c.anim.xml"), animation(kPhases)},
            {QStringLiteral("n.anim.xml"), animation({QStringLiteral("nod 0 1 p")})}};
}

formats::CatalogFileReader readerOf(const std::map<QString, QByteArray> &files)
{
    return [files](const QString &name, QByteArray &bytes, QString *why, bool *missing) {
        const auto it = files.find(name);
        *missing = it == files.end();
        if (*missing) {
            *why = QStringLiteral("does not exist");
            return false;
        }
        bytes = it->second;
        return true;
    };
}

formats::CatalogIssues check(const std::map<QString, QByteArray> &files)
{
    return formats::checkCatalog(files.at(QStringLiteral("gestures.xml")),
                                 QStringLiteral("gestures.xml"), readerOf(files));
}

QString describe(const formats::CatalogIssues &issues)
{
    QStringList out;
    for (const CatalogIssue &i : issues)
        out << QStringLiteral("%1:%2 [%3] %4")
                   .arg(i.at.line)
                   .arg(i.at.column)
                   .arg(i.code, i.at.message);
    return out.join(u'\n');
}

/// 1-based line and column (in characters) of the last occurrence of `marker` in `text`.
std::pair<int, int> placeOf(const QByteArray &text, const QByteArray &marker)
{
    const qsizetype at = text.lastIndexOf(marker);
    if (at < 0) return {0, 0};
    const QString before = QString::fromUtf8(text.left(at));
    const qsizetype lineStart = before.lastIndexOf(u'\n') + 1;
    return {int(before.count(u'\n')) + 1, int(before.size() - lineStart) + 1};
}

QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

} // namespace

class TestCatalogCheck : public QObject
{
    Q_OBJECT

private slots:
    void aCleanCatalogHasNoIssues()
    {
        const formats::CatalogIssues issues = check(cleanFiles());
        QVERIFY2(issues.isEmpty(), qPrintable(describe(issues)));
    }

    void eachCheck_data()
    {
        // An edit of one file (FILE, FROM, TO, ...) and the one issue it gives: its code,
        // severity and where it is (the last occurrence of the marker in the gestures file).
        QTest::addColumn<QStringList>("edits");
        QTest::addColumn<QString>("code");
        QTest::addColumn<QByteArray>("marker");
        QTest::addColumn<bool>("warning");
        const QString g = QStringLiteral("gestures.xml"), b = QStringLiteral("b.anim.xml");
        auto row = [](const char *tag, QStringList edits, const char *code, QByteArray marker,
                      bool warning = false) {
            QTest::newRow(tag) << edits << QString::fromLatin1(code) << marker << warning;
        };
        row("the same gesture name", {g, "name=\"nod\"", "name=\"beat\""},
            "catalog-duplicate-gesture", "name=\"beat\"");
        row("a gesture name differing in case", {g, "name=\"nod\"", "name=\"BEAT\""},
            "catalog-duplicate-gesture", "name=\"BEAT\"");
        row("min equal to max",
            {g, "min=\"0\" max=\"1\" default=\"0.5\"", "min=\"0.5\" max=\"0.5\" default=\"0.5\""},
            "catalog-adverb-range", "max=\"0.5\"");
        row("min above max",
            {g, "min=\"0\" max=\"1\" default=\"0.5\"", "min=\"2\" max=\"1\" default=\"1.5\""},
            "catalog-adverb-range", "max=\"1\" default=\"1.5\"");
        row("a default above the range", {g, "default=\"0.5\"", "default=\"1.5\""},
            "catalog-adverb-default", "default=\"1.5\"");
        row("a default below the range", {g, "default=\"0.5\"", "default=\"-1\""},
            "catalog-adverb-default", "default=\"-1\"");
        row("ranges ten times apart",
            {g, "name=\"size\" min=\"0\" max=\"1\"", "name=\"size\" min=\"0\" max=\"10\""},
            "catalog-adverb-scale", "<Adverb name=\"size\"", true);
        row("a coordinate above its range", {g, "position=\"1 0\"", "position=\"1.5 0\""},
            "catalog-sample-outside", "position=\"1.5 0\"");
        row("a coordinate below its range", {g, "position=\"0 1\"", "position=\"0 -0.5\""},
            "catalog-sample-outside", "position=\"0 -0.5\"");
        row("two samples at one position", {g, "position=\"0 1\"", "position=\"1 0\""},
            "catalog-sample-duplicate", "position=\"1 0\"");
        row("two samples nearly at one position", {g, "position=\"0 1\"", "position=\"0.995 0\""},
            "catalog-sample-close", "position=\"0.995 0\"", true);
        row("a sample's animation missing", {g, "a.anim.xml", "z.anim.xml"},
            "catalog-missing-animation", "animation=\"z.anim.xml\"");
        row("the secondary motion missing", {g, "model=", "secondary=\"s.anim.xml\" model="},
            "catalog-missing-animation", "secondary=");
        row("an animation that does not read", {b, "</Animation>", ""}, "catalog-animation-format",
            "animation=\"b.anim.xml\"");
        row("the model missing", {g, "m.model.xml", "x.model.xml"}, "catalog-model", "model=");
        row("the model does not read", {"m.model.xml", "</Model>", "</Modell>"}, "catalog-model",
            "model=");
        row("a joint the model lacks", {b, "joint=\"spine\"", "joint=\"tail\""},
            "catalog-animation-joints", "animation=\"b.anim.xml\"");
        row("a phase too few", {b, "<Phase name=\"retraction\" begin=\"0.6\" end=\"1\"/>", ""},
            "catalog-phase-missing", "animation=\"b.anim.xml\"");
        row("a phase too many",
            {b, "end=\"1\"/>",
             "end=\"0.8\"/>\n<Phase name=\"rest\" "
             "begin=\"0.8\" end=\"1\"/>"},
            "catalog-phase-missing", "animation=\"b.anim.xml\"");
        row("the phases in another order",
            {b, "name=\"preparation\" begin=\"0\" end=\"0.3\"/>",
             "name=\"stroke\" begin=\"0\" end=\"0.3\" performing=\"true\"/>", b,
             "name=\"stroke\" begin=\"0.3\" end=\"0.6\" performing=\"true\"/>",
             "name=\"preparation\" begin=\"0.3\" end=\"0.6\"/>"},
            "catalog-phase-order", "animation=\"b.anim.xml\"");
        row("a phase named differently", {b, "name=\"preparation\"", "name=\"ready\""},
            "catalog-phase-names", "animation=\"b.anim.xml\"");
        row("the first sample's phase named differently",
            {QStringLiteral("a.anim.xml"), "name=\"preparation\"", "name=\"ready\""},
            "catalog-phase-names", "animation=\"a.anim.xml\"");
        row("a phase flag differing", {b, " performing=\"true\"", " vital=\"true\""},
            "catalog-phase-flags", "animation=\"b.anim.xml\"");
        row("a gap between phases", {b, "end=\"0.3\"/>", "end=\"0.2\"/>"},
            "catalog-phase-boundaries", "animation=\"b.anim.xml\"");
        row("an unknown attribute", {g, "position=\"0 0\"/>", "position=\"0 0\" speed=\"1\"/>"},
            "catalog-format", "speed=");
        row("a gesture without samples", {g, "        <Sample animation=\"n.anim.xml\"/>\n", ""},
            "catalog-format", "<Gesture name=\"nod\"");
    }

    void eachCheck()
    {
        QFETCH(QStringList, edits);
        QFETCH(QString, code);
        QFETCH(QByteArray, marker);
        QFETCH(bool, warning);
        std::map<QString, QByteArray> files = cleanFiles();
        for (qsizetype i = 0; i + 2 < edits.size(); i += 3) {
            QByteArray &bytes = files[edits[i]];
            QVERIFY2(bytes.contains(edits[i + 1].toUtf8()), qPrintable(edits[i + 1]));
            bytes.replace(edits[i + 1].toUtf8(), edits[i + 2].toUtf8());
        }
        const formats::CatalogIssues issues = check(files);
        QVERIFY2(issues.size() == 1, qPrintable(describe(issues)));
        const CatalogIssue &issue = issues.front();
        QCOMPARE(issue.code, code);
        QCOMPARE(issue.severity,
                 warning ? CatalogIssue::Severity::Warning : CatalogIssue::Severity::Error);
        QCOMPARE(issue.at.file, QStringLiteral("gestures.xml"));
        const auto [line, column] = placeOf(files[QStringLiteral("gestures.xml")], marker);
        QVERIFY(line > 0);
        QCOMPARE(std::pair(issue.at.line, issue.at.column), std::pair(line, column));
        QVERIFY(!issue.at.message.isEmpty());
    }

    void everyCodeIsInTheReference()
    {
        // The codes eachCheck produces, each explained in the language reference.
        const QString md = QString::fromUtf8(generateReference());
        for (const char *code :
             {"catalog-format", "catalog-duplicate-gesture", "catalog-adverb-range",
              "catalog-adverb-default", "catalog-adverb-scale", "catalog-sample-outside",
              "catalog-sample-duplicate", "catalog-sample-close", "catalog-missing-animation",
              "catalog-animation-format", "catalog-model", "catalog-animation-joints",
              "catalog-phase-missing", "catalog-phase-order", "catalog-phase-names",
              "catalog-phase-flags", "catalog-phase-boundaries"})
            QVERIFY2(md.contains(QStringLiteral("| `%1` |").arg(QLatin1StringView(code))), code);
        QVERIFY(md.contains(QStringLiteral("normalised to their ranges")));
    }

    void everyProblemIsReportedAtOnce()
    {
        // Several problems in one catalog: each is reported, in the order of the file.
        std::map<QString, QByteArray> files = cleanFiles();
        QByteArray &g = files[QStringLiteral("gestures.xml")];
        g.replace("position=\"1 0\"", "position=\"1.5 0\"")
            .replace("name=\"nod\"", "name=\"beat\"");
        g.replace("a.anim.xml", "z.anim.xml");
        files[QStringLiteral("c.anim.xml")].replace("name=\"stroke\"", "name=\"strike\"");
        const formats::CatalogIssues issues = check(files);
        QStringList codes;
        for (const CatalogIssue &i : issues)
            codes << i.code;
        QCOMPARE(codes, (QStringList{"catalog-missing-animation", "catalog-sample-outside",
                                     "catalog-phase-names", "catalog-duplicate-gesture"}));
    }

    void closenessIsMeasuredOnNormalisedAxes_data()
    {
        QTest::addColumn<QByteArray>("range");
        QTest::addColumn<QByteArray>("near"); // the third sample's position, beside "1000 0"
        QTest::addColumn<bool>("close");
        // 5 apart on an axis 1000 wide is close; 0.0005 apart on one 0.001 wide is not.
        QTest::newRow("wide axis, far in raw units")
            << QByteArray("0\" max=\"1000") << QByteArray("995 0") << true;
        QTest::newRow("wide axis, farther")
            << QByteArray("0\" max=\"1000") << QByteArray("900 0") << false;
        QTest::newRow("narrow axis, near in raw units")
            << QByteArray("0\" max=\"0.001") << QByteArray("0.0005 0") << false;
        QTest::newRow("narrow axis, nearer")
            << QByteArray("0\" max=\"0.001") << QByteArray("0.000995 0") << true;
    }

    void closenessIsMeasuredOnNormalisedAxes()
    {
        QFETCH(QByteArray, range);
        QFETCH(QByteArray, near);
        QFETCH(bool, close);
        std::map<QString, QByteArray> files = cleanFiles();
        QByteArray &g = files[QStringLiteral("gestures.xml")];
        const QByteArray max = range.mid(range.lastIndexOf('"') + 1);
        g.replace("name=\"speed\" min=\"0\" max=\"1\" default=\"0.5\"",
                  "name=\"speed\" min=\"" + range + "\" default=\"0\"");
        g.replace("position=\"1 0\"", "position=\"" + max + " 0\"");
        g.replace("position=\"0 1\"", "position=\"" + near + "\"");
        formats::CatalogIssues issues = check(files);
        // The ranges differ (a scale warning where they do 10x); closeness is the question.
        issues.removeIf([](const CatalogIssue &i) { return i.code == u"catalog-adverb-scale"; });
        QStringList codes;
        for (const CatalogIssue &i : issues)
            codes << i.code;
        QCOMPARE(codes, close ? QStringList{"catalog-sample-close"} : QStringList{});
    }

    void theScaleWarningStartsAtTenfold_data()
    {
        QTest::addColumn<QByteArray>("max");
        QTest::addColumn<bool>("warned");
        QTest::newRow("9.9 times") << QByteArray("9.9") << false;
        QTest::newRow("10 times") << QByteArray("10") << true;
        QTest::newRow("50 times") << QByteArray("50") << true;
    }

    void theScaleWarningStartsAtTenfold()
    {
        QFETCH(QByteArray, max);
        QFETCH(bool, warned);
        std::map<QString, QByteArray> files = cleanFiles();
        files[QStringLiteral("gestures.xml")].replace(
            "name=\"size\" min=\"0\" max=\"1\"", "name=\"size\" min=\"0\" max=\"" + max + "\"");
        const formats::CatalogIssues issues = check(files);
        QCOMPARE(issues.size(), warned ? 1 : 0);
        if (warned) QCOMPARE(issues.front().code, QStringLiteral("catalog-adverb-scale"));
    }

    void everyShippedCatalogIsClean_data()
    {
        QTest::addColumn<QString>("path");
        int found = 0;
        for (const char *folder : {"examples", "resources"}) {
            QDirIterator it(QStringLiteral(MPML3D_SOURCE_DIR "/") + QLatin1StringView(folder),
                            {QStringLiteral("*.xml")}, QDir::Files, QDirIterator::Subdirectories);
            while (it.hasNext()) {
                const QString path = it.next();
                if (!formats::isCatalogXml(readAll(path))) continue;
                QTest::newRow(
                    qPrintable(QDir(QStringLiteral(MPML3D_SOURCE_DIR)).relativeFilePath(path)))
                    << path;
                ++found;
            }
        }
        QVERIFY(found >= 1);
    }

    void everyShippedCatalogIsClean()
    {
        QFETCH(QString, path);
        const formats::CatalogIssues issues = formats::checkCatalogFile(path);
        QVERIFY2(issues.isEmpty(), qPrintable(describe(issues)));
    }

    void theFilesComeFromBesideTheGesturesFile()
    {
        // On disk: the files the catalog names, relative to it, and nothing outside its folder.
        QTemporaryDir dir;
        QVERIFY(QDir().mkpath(dir.filePath(QStringLiteral("char"))));
        std::map<QString, QByteArray> files = cleanFiles();
        files[QStringLiteral("gestures.xml")].replace("\"c.anim.xml\"", "\"../c.anim.xml\"");
        for (const auto &[name, bytes] : files) {
            QFile f(
                dir.filePath((name == u"c.anim.xml" ? QString() : QStringLiteral("char/")) + name));
            QVERIFY(f.open(QIODevice::WriteOnly));
            f.write(bytes);
        }
        const formats::CatalogIssues issues =
            formats::checkCatalogFile(dir.filePath(QStringLiteral("char/gestures.xml")));
        QVERIFY2(issues.size() == 1, qPrintable(describe(issues)));
        QCOMPARE(issues.front().code, QStringLiteral("catalog-missing-animation"));
        QVERIFY2(issues.front().at.message.contains(QStringLiteral("outside")),
                 qPrintable(issues.front().at.message));
        QCOMPARE(issues.front().at.line, 8);
    }

    void theDiagnosticsPointAtTheWord()
    {
        std::map<QString, QByteArray> files = cleanFiles();
        QByteArray &g = files[QStringLiteral("gestures.xml")];
        g.replace("name=\"nod\"", "name=\"beat\"");
        const CatalogCheck c =
            checkCatalogText(QString::fromUtf8(g), QStringLiteral("gestures.xml"), readerOf(files));
        QCOMPARE(c.diagnostics.size(), qsizetype(1));
        const Diagnostic &d = c.diagnostics.front();
        QCOMPARE(d.code, QStringLiteral("catalog-duplicate-gesture"));
        QCOMPARE(d.severity, Severity::Error);
        QCOMPARE(g.mid(d.range.start.offset, d.range.end.offset - d.range.start.offset),
                 QByteArray("name"));
        QCOMPARE(d.range.start.line, 10);
        QCOMPARE(d.related.size(), qsizetype(1)); // the first definition
        QCOMPARE(d.related.front().range.start.line, 3);
    }

    void aCatalogReportsAtMostTheLimit()
    {
        // 1500 gestures of one name: 1499 problems, the first 1000 shown and the rest counted.
        QByteArray g = "<Gestures version=\"1\">\n";
        for (int i = 0; i < 1500; ++i)
            g += "  <Gesture name=\"g\"><Sample animation=\"a.anim.xml\"/></Gesture>\n";
        g += "</Gestures>\n";
        const CatalogCheck c = checkCatalogText(QString::fromUtf8(g), QStringLiteral("g.xml"), {});
        QCOMPARE(c.diagnostics.size(), kDiagnosticLimit + 1);
        QCOMPARE(c.diagnostics.back().code, QString(kMoreDiagnosticsCode));
        QCOMPARE(c.omitted.errors, qsizetype(1499) - kDiagnosticLimit);
        QCOMPARE(c.diagnostics.front().range.start.line, 3); // the first by position
    }

    void theCommandLineChecksAGesturesFile()
    {
        QTemporaryDir dir;
        std::map<QString, QByteArray> files = cleanFiles();
        auto writeFiles = [&] {
            for (const auto &[name, bytes] : files) {
                QFile f(dir.filePath(name));
                QVERIFY(f.open(QIODevice::WriteOnly));
                f.write(bytes);
            }
        };
        auto run = [&](const QStringList &args, QByteArray *out) {
            QProcess p;
            p.setWorkingDirectory(dir.path());
            p.start(QStringLiteral(MPML3D_CLI), QStringList{QStringLiteral("check")} + args);
            if (!p.waitForFinished(60000)) return -1;
            *out = p.readAllStandardOutput();
            return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
        };
        writeFiles();
        QByteArray out;
        QCOMPARE(run({QStringLiteral("gestures.xml")}, &out), 0);
        QCOMPARE(out, QByteArray());
        // A warning alone: reported, exit status 0.
        files[QStringLiteral("gestures.xml")].replace("position=\"0 1\"", "position=\"0.995 0\"");
        writeFiles();
        QCOMPARE(run({QStringLiteral("gestures.xml")}, &out), 0);
        QVERIFY2(out.startsWith("gestures.xml:8:40: warning: ") &&
                     out.contains("[catalog-sample-close]"),
                 out.constData());
        // An error: its file, line, column and code, and exit status 1.
        files[QStringLiteral("gestures.xml")].replace("a.anim.xml", "z.anim.xml");
        writeFiles();
        QCOMPARE(run({QStringLiteral("gestures.xml")}, &out), 1);
        QVERIFY2(out.contains("gestures.xml:6:17: error: ") &&
                     out.contains("[catalog-missing-animation]"),
                 out.constData());
        QCOMPARE(run({QStringLiteral("--format"), QStringLiteral("json"),
                      QStringLiteral("gestures.xml")},
                     &out),
                 1);
        QVERIFY2(out.contains("\"code\": \"catalog-missing-animation\""), out.constData());
    }
};

QTEST_GUILESS_MAIN(TestCatalogCheck)
#include "tst_catalogcheck.moc"
