// Native XML formats (model, mesh, animation, gestures): exact round trips, positioned
// errors, hostile input.
#include "anim/skeleton.h"
#include "formatcompare.h"
#include "formats/characterloader.h"
#include "formats/nativeformats.h"
#include "formats/readfile.h"
#include "waits.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QProcess>
#include <QRandomGenerator>
#include <QScopeGuard>
#include <QTemporaryDir>
#include <QtTest>

#include <bit>
#include <cmath>
#include <map>

using namespace mpml3d;
using namespace mpml3d::formats;

using namespace formatstest;

namespace {

/// Makes a FIFO at `path` and starts `writer` feeding it with the output of the shell
/// command `feed` (`exec yes`: without end); true once the FIFO exists.
bool startFifo(QProcess &writer, const QString &path, const QString &feed)
{
    writer.start(
        QStringLiteral("/bin/sh"),
        {QStringLiteral("-c"), QStringLiteral("mkfifo \"$0\" && %1 > \"$0\"").arg(feed), path});
    return writer.waitForStarted(test::kProcessTimeoutMs) &&
           QTest::qWaitFor([&] { return QFileInfo(path).exists(); }, test::kEventTimeoutMs);
}

} // namespace

class TestFormats : public QObject
{
    Q_OBJECT

private slots:
    void meshRoundTrip();
    void modelRoundTrip();
    void modelFilesRoundTrip();
    void animationRoundTrip();
    void catalogRoundTrip();
    void readCatalogLoadsAndBinds();
    void readCatalogErrors();
    void readModelErrors();
    void filesStayInTheirFolder_data();
    void filesStayInTheirFolder();
    void characterFilesStayInTheirFolder();
    void parseErrors_data();
    void parseErrors();
    void hostileInput();
    void hugeInputIsRefused();
    void endlessFilesAreRefused_data();
    void endlessFilesAreRefused();
    void readFileBoundedStopsAtTheLimit();
};

void TestFormats::meshRoundTrip()
{
    const anim::Mesh mesh = makeMesh();
    QVERIFY(mesh.validate(65536).empty());
    const QByteArray xml = serializeMesh(mesh);
    anim::Mesh back;
    FormatErrors errors;
    QVERIFY2(parseMesh(xml, QStringLiteral("m.mesh.xml"), back, errors),
             qPrintable(joined(errors)));
    QCOMPARE(diff(mesh, back), QString());
    QCOMPARE(serializeMesh(back), xml);
    // Readable: one vertex per line.
    QVERIFY(xml.contains("\n        0.100000001 0.333333343 -2.49999999e-07\n"));
    QVERIFY(xml.contains("<MorphTarget name=\"smile\" normals=\"true\">"));

    // An empty mesh round-trips too.
    anim::Mesh empty;
    QVERIFY(parseMesh(serializeMesh(empty), QStringLiteral("e"), back, errors));
    QCOMPARE(diff(empty, back), QString());
}

void TestFormats::modelRoundTrip()
{
    const anim::Model model = makeModel();
    const QStringList files{QStringLiteral("yuki.body.mesh.xml"),
                            QStringLiteral("yuki.face.mesh.xml")};
    const QByteArray xml = serializeModel(model, files);
    anim::Model back;
    QStringList backFiles;
    FormatErrors errors;
    QVERIFY2(parseModel(xml, QStringLiteral("yuki.model.xml"), back, backFiles, errors),
             qPrintable(joined(errors)));
    QCOMPARE(backFiles, files);
    QCOMPARE(diff(model.skeleton, back.skeleton), QString());
    QCOMPARE(back.meshes.size(), model.meshes.size());
    for (size_t i = 0; i < model.meshes.size(); ++i) {
        QCOMPARE(back.meshes[i].name, model.meshes[i].name);
        QVERIFY(back.meshes[i].positions.empty());
    }
    QCOMPARE(serializeModel(back, backFiles), xml);
}

void TestFormats::modelFilesRoundTrip()
{
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("yuki.model.xml"));
    const anim::Model model = makeModel();
    FormatErrors errors;
    QVERIFY2(writeModel(path, model, errors), qPrintable(joined(errors)));
    QCOMPARE(meshFileNames(path, model), QStringList({QStringLiteral("yuki.body.mesh.xml"),
                                                      QStringLiteral("yuki.face.mesh.xml")}));
    QVERIFY(QFile::exists(dir.filePath(QStringLiteral("yuki.face.mesh.xml"))));
    anim::Model back;
    QVERIFY2(readModel(path, back, errors), qPrintable(joined(errors)));
    QCOMPARE(diff(model, back), QString());
    // Writing what was read gives the same bytes.
    QTemporaryDir dir2;
    const QString path2 = dir2.filePath(QStringLiteral("yuki.model.xml"));
    QVERIFY(writeModel(path2, back, errors));
    for (const QString &f :
         {QStringLiteral("yuki.model.xml"), QStringLiteral("yuki.body.mesh.xml")}) {
        QFile a(dir.filePath(f)), b(dir2.filePath(f));
        QVERIFY(a.open(QIODevice::ReadOnly) && b.open(QIODevice::ReadOnly));
        QCOMPARE(b.readAll(), a.readAll());
    }
    // Odd mesh names give safe, unique file names.
    anim::Model odd = model;
    odd.meshes[0].name = "../x y";
    odd.meshes[1].name = "../x y";
    QCOMPARE(meshFileNames(path, odd), QStringList({QStringLiteral("yuki._x_y.mesh.xml"),
                                                    QStringLiteral("yuki._x_y-2.mesh.xml")}));
}

void TestFormats::animationRoundTrip()
{
    const anim::Clip clip = makeClip();
    QCOMPARE(QString::fromStdString(clip.validate()), QString());
    const QByteArray xml = serializeAnimation(clip);
    anim::Clip back;
    FormatErrors errors;
    QVERIFY2(parseAnimation(xml, QStringLiteral("beat.anim.xml"), back, errors),
             qPrintable(joined(errors)));
    QCOMPARE(diff(clip, back), QString());
    QCOMPARE(serializeAnimation(back), xml);
    // Flags are written only when true.
    QVERIFY(xml.contains("<Phase name=\"preparation\" begin=\"0\" end=\"0.400000006\"/>"));
    QVERIFY(xml.contains("<Phase name=\"hold\" begin=\"0.600000024\" end=\"1.10000002\" "
                         "performing=\"true\" vital=\"true\" vitalHold=\"true\"/>"));
    // Files.
    QTemporaryDir dir;
    const QString path = dir.filePath(QStringLiteral("beat.anim.xml"));
    QVERIFY(writeAnimation(path, clip, errors));
    QVERIFY(readAnimation(path, back, errors));
    QCOMPARE(diff(clip, back), QString());
}

void TestFormats::catalogRoundTrip()
{
    const anim::GestureCatalog catalog = makeCatalog();
    const QByteArray xml = serializeCatalog(catalog);
    anim::GestureCatalog back;
    FormatErrors errors;
    QVERIFY2(parseCatalog(xml, QStringLiteral("gestures.xml"), back, errors),
             qPrintable(joined(errors)));
    QCOMPARE(diff(catalog, back), QString());
    QCOMPARE(serializeCatalog(back), xml);
    QVERIFY(xml.contains("<Sample animation=\"beat-slow-big.anim.xml\" position=\"0 2.5\"/>"));
}

void TestFormats::readCatalogLoadsAndBinds()
{
    QTemporaryDir dir;
    QVERIFY(QDir(dir.path()).mkpath(QStringLiteral("sub")));
    FormatErrors errors;
    const anim::GestureCatalog catalog = makeCatalog();
    const QString path = dir.filePath(QStringLiteral("gestures.xml"));
    QVERIFY(writeCatalog(path, catalog, errors));
    for (const char *f :
         {"beat-slow-small.anim.xml", "beat-fast-small.anim.xml", "beat-slow-big.anim.xml"})
        QVERIFY(writeAnimation(dir.filePath(QString::fromLatin1(f)),
                               makeClip("x", f[5] == 'f' ? 0.5f : 1.0f), errors));
    QVERIFY(
        writeAnimation(dir.filePath(QStringLiteral("sway.anim.xml")), makeClip("sway"), errors));
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("sub/wave.anim.xml")), makeClip("wave"),
                           errors));

    const anim::Model model = makeModel();
    anim::GestureCatalog back;
    QVERIFY2(readCatalog(path, back, errors, &model.skeleton), qPrintable(joined(errors)));
    QCOMPARE(back.clips.size(), size_t(5)); // sway is loaded once, for idle and as secondary
    QCOMPARE(back.secondaryClip, back.gestures[1].samples[0].clip);
    for (const anim::GestureDefinition &g : back.gestures)
        for (const anim::GestureSample &s : g.samples) {
            QVERIFY(s.clip >= 0);
            const anim::Clip &c = back.clips[size_t(s.clip)];
            QCOMPARE(c.name, s.animation); // named after the animation attribute
            QCOMPARE(c.rotations[0].jointIndex, model.skeleton.find("spine"));
            QCOMPARE(c.translations[0].jointIndex, 0);
        }
    QCOMPARE(back.clips[size_t(back.gestures[0].samples[1].clip)].duration, 1.7f * 0.5f);
    // Without a skeleton nothing is bound.
    QVERIFY(readCatalog(path, back, errors));
    QCOMPARE(back.clips[0].rotations[0].jointIndex, -1);
    QCOMPARE(serializeCatalog(back), serializeCatalog(catalog));
}

void TestFormats::readCatalogErrors()
{
    QTemporaryDir dir;
    FormatErrors errors;
    const QString path = dir.filePath(QStringLiteral("gestures.xml"));
    const QByteArray xml = "<Gestures version=\"1\">\n"
                           "  <Gesture name=\"beat\">\n"
                           "    <Adverb name=\"speed\" min=\"0\" max=\"1\"/>\n"
                           "    <Sample animation=\"a.anim.xml\" position=\"0\"/>\n"
                           "    <Sample animation=\"b.anim.xml\" position=\"1\"/>\n"
                           "  </Gesture>\n"
                           "</Gestures>\n";
    QVERIFY(writeBytes(path, xml));
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("a.anim.xml")), makeClip(), errors));
    anim::GestureCatalog c;
    // Missing file: reported at the sample's animation attribute.
    QVERIFY(!readCatalog(path, c, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].file, path);
    QCOMPARE(errors[0].line, 5);
    QCOMPARE(errors[0].column, 13);
    QVERIFY2(errors[0].message.contains(QStringLiteral("does not exist")),
             qPrintable(errors[0].message));

    // Phases that do not match: GestureCatalog::validate() at the second sample.
    anim::Clip b = makeClip();
    b.phases.pop_back();
    b.phases.back().end = 1.7f;
    errors.clear();
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("b.anim.xml")), b, errors));
    QVERIFY(!readCatalog(path, c, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].line, 5);
    QCOMPARE(errors[0].column, 13);
    QVERIFY2(errors[0].message.contains(QStringLiteral("phases")), qPrintable(errors[0].message));

    // A channel for a joint the skeleton lacks: reported in the animation file.
    errors.clear();
    QVERIFY(writeAnimation(dir.filePath(QStringLiteral("b.anim.xml")), makeClip(), errors));
    anim::Skeleton small({{"root", -1, {}, {1, 0, 0, 0}, 0}, {"spine", 0, {}, {1, 0, 0, 0}, 0}});
    QVERIFY(!readCatalog(path, c, errors, &small));
    QVERIFY(!errors.isEmpty());
    QCOMPARE(errors[0].file, dir.filePath(QStringLiteral("a.anim.xml")));
    QVERIFY2(errors[0].message.contains(QStringLiteral("'head'")), qPrintable(errors[0].message));
    QCOMPARE(errors[0].line, 16); // the head's <Channel>
    QCOMPARE(errors[0].column, 5);
}

void TestFormats::readModelErrors()
{
    QTemporaryDir dir;
    FormatErrors errors;
    const QString path = dir.filePath(QStringLiteral("m.model.xml"));
    anim::Model model = makeModel();
    QVERIFY(writeModel(path, model, errors));
    QFile::remove(dir.filePath(QStringLiteral("m.face.mesh.xml")));
    anim::Model back;
    QVERIFY(!readModel(path, back, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].line, 11);
    QCOMPARE(errors[0].column, 15);
    QVERIFY(errors[0].message.contains(QStringLiteral("m.face.mesh.xml")));

    // A mesh skinned to a joint the model does not have: at the row in the mesh file.
    model.meshes.pop_back();
    model.meshes[0].joints[2][1] = 7;
    errors.clear();
    QVERIFY(writeModel(path, model, errors));
    QVERIFY(!readModel(path, back, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].file, dir.filePath(QStringLiteral("m.body.mesh.xml")));
    QCOMPARE(errors[0].line, 30);
    QCOMPARE(errors[0].column, 9);
    QVERIFY2(errors[0].message.contains(QStringLiteral("joint 7")), qPrintable(errors[0].message));
}

void TestFormats::filesStayInTheirFolder_data()
{
    // A model in ROOT/char names one of its meshes, and a gestures file there one of its
    // animations, as `name`. The file is put at `copyTo` (under ROOT) and `link` (under
    // ROOT/char) is made a symlink to `linkTo` (under ROOT). Only files inside ROOT/char
    // may be opened; `target` is where an outside name points.
    QTest::addColumn<QString>("name");
    QTest::addColumn<QString>("copyTo");
    QTest::addColumn<QString>("link");
    QTest::addColumn<QString>("linkTo");
    QTest::addColumn<QString>("target"); // empty: the file is inside and loads
    QTest::newRow("absolute, outside") << "/etc/passwd"
                                       << ""
                                       << ""
                                       << ""
                                       << "/etc/passwd";
    QTest::newRow("parent folder") << "../x.xml"
                                   << "x.xml"
                                   << ""
                                   << ""
                                   << "ROOT/x.xml";
    QTest::newRow("down and up out") << "sub/../../x.xml"
                                     << "x.xml"
                                     << ""
                                     << ""
                                     << "ROOT/x.xml";
    QTest::newRow("symlinked file out") << "link.xml"
                                        << "x.xml"
                                        << "link.xml"
                                        << "x.xml"
                                        << "ROOT/x.xml";
    QTest::newRow("symlinked folder out") << "linked/x.xml"
                                          << "x.xml"
                                          << "linked"
                                          << "."
                                          << "ROOT/x.xml";
    QTest::newRow("absolute, inside") << "ROOT/char/in/x.xml"
                                      << "char/in/x.xml"
                                      << ""
                                      << ""
                                      << "";
    QTest::newRow("subfolder") << "in/x.xml"
                               << "char/in/x.xml"
                               << ""
                               << ""
                               << "";
    QTest::newRow("dot segments inside") << "./in/../in/x.xml"
                                         << "char/in/x.xml"
                                         << ""
                                         << ""
                                         << "";
    QTest::newRow("symlink inside") << "inner.xml"
                                    << "char/in/x.xml"
                                    << "inner.xml"
                                    << "char/in/x.xml"
                                    << "";
}

void TestFormats::filesStayInTheirFolder()
{
    QFETCH(QString, name);
    QFETCH(QString, copyTo);
    QFETCH(QString, link);
    QFETCH(QString, linkTo);
    QFETCH(QString, target);
    QTemporaryDir tmp;
    const QString root = QDir(tmp.path()).canonicalPath();
    name.replace(QStringLiteral("ROOT"), root);
    target.replace(QStringLiteral("ROOT"), root);
    const QDir dir(root + QStringLiteral("/char"));
    QVERIFY(dir.mkpath(QStringLiteral("in")));
    FormatErrors errors;

    // A mesh of a model.
    const QString modelPath = dir.filePath(QStringLiteral("m.model.xml"));
    const anim::Model model = makeModel();
    QVERIFY(writeModel(modelPath, model, errors));
    auto place = [&](const QString &from) {
        if (!copyTo.isEmpty()) {
            QFile::remove(root + u'/' + copyTo);
            QVERIFY(QFile::copy(from, root + u'/' + copyTo));
        }
        if (!link.isEmpty() && !QFileInfo(dir.filePath(link)).isSymLink())
            QVERIFY(QFile::link(root + u'/' + linkTo, dir.filePath(link)));
    };
    place(dir.filePath(QStringLiteral("m.face.mesh.xml")));
    QFile::remove(dir.filePath(QStringLiteral("m.face.mesh.xml")));
    QByteArray xml;
    {
        QFile f(modelPath);
        QVERIFY(f.open(QIODevice::ReadOnly));
        xml = f.readAll();
    }
    QVERIFY(xml.contains("file=\"m.face.mesh.xml\""));
    QVERIFY(writeBytes(modelPath, QByteArray(xml).replace("m.face.mesh.xml", name.toUtf8())));
    anim::Model back;
    errors.clear();
    const bool modelOk = readModel(modelPath, back, errors);
    if (target.isEmpty()) {
        QVERIFY2(modelOk, qPrintable(joined(errors)));
        QCOMPARE(back.meshes.size(), model.meshes.size());
    } else {
        QVERIFY(!modelOk);
        QCOMPARE(errors.size(), 1);
        QCOMPARE(errors[0].file, modelPath);
        QCOMPARE(errors[0].line, 11); // the <Mesh>'s file attribute
        QCOMPARE(errors[0].column, 15);
        QVERIFY2(errors[0].message.contains(QStringLiteral("points to %1, outside the model's "
                                                           "folder")
                                                .arg(target)),
                 qPrintable(errors[0].toString()));
    }

    // An animation of a gestures file.
    const QString catalogPath = dir.filePath(QStringLiteral("gestures.xml"));
    QVERIFY(writeCatalog(catalogPath, makeCatalog(), errors));
    for (const char *f : {"beat-slow-small.anim.xml", "beat-fast-small.anim.xml", "sway.anim.xml",
                          "sub/wave.anim.xml"}) {
        QVERIFY(dir.mkpath(QStringLiteral("sub")));
        QVERIFY(writeAnimation(dir.filePath(QString::fromLatin1(f)), makeClip("x"), errors));
    }
    const QString clip = root + QStringLiteral("/clip.anim.xml");
    QVERIFY(writeAnimation(clip, makeClip("x"), errors));
    place(clip);
    {
        QFile f(catalogPath);
        QVERIFY(f.open(QIODevice::ReadOnly));
        xml = f.readAll();
    }
    QVERIFY(xml.contains("\"beat-slow-big.anim.xml\""));
    QVERIFY(writeBytes(catalogPath,
                       xml.replace("\"beat-slow-big.anim.xml\"", '"' + name.toUtf8() + '"')));
    anim::GestureCatalog catalog;
    errors.clear();
    const bool catalogOk = readCatalog(catalogPath, catalog, errors);
    if (target.isEmpty()) {
        QVERIFY2(catalogOk, qPrintable(joined(errors)));
    } else {
        QVERIFY(!catalogOk);
        QVERIFY(!errors.isEmpty());
        QCOMPARE(errors[0].file, catalogPath);
        QVERIFY2(
            errors[0].message.contains(
                QStringLiteral("points to %1, outside the gestures file's folder").arg(target)),
            qPrintable(errors[0].toString()));
    }
}

void TestFormats::characterFilesStayInTheirFolder()
{
    // The model a gestures file names, and the model and gestures files of a character
    // folder when they are links, stay in the character's folder too.
    QTemporaryDir tmp;
    const QString root = QDir(tmp.path()).canonicalPath();
    const QDir dir(root + QStringLiteral("/char"));
    QVERIFY(dir.mkpath(QStringLiteral(".")));
    FormatErrors errors;
    QVERIFY(writeModel(root + QStringLiteral("/m.model.xml"), makeModel(), errors));
    anim::GestureCatalog catalog = makeCatalog();
    catalog.model = "../m.model.xml";
    QVERIFY(writeCatalog(dir.filePath(QStringLiteral("gestures.xml")), catalog, errors));
    LoadedCharacter loaded;
    QVERIFY(!loadCharacter(dir.filePath(QStringLiteral("gestures.xml")), loaded, errors));
    QCOMPARE(errors.size(), 1);
    QVERIFY2(
        errors[0].message.contains(QStringLiteral("points to %1/m.model.xml, outside").arg(root)),
        qPrintable(errors[0].toString()));

    QVERIFY(QFile::link(root + QStringLiteral("/m.model.xml"),
                        dir.filePath(QStringLiteral("m.model.xml"))));
    errors.clear();
    QVERIFY(!loadCharacter(dir.path(), loaded, errors));
    QCOMPARE(errors.size(), 1);
    QCOMPARE(errors[0].file, dir.filePath(QStringLiteral("m.model.xml")));
    QVERIFY2(
        errors[0].message.contains(QStringLiteral("a link to %1/m.model.xml, outside").arg(root)),
        qPrintable(errors[0].toString()));
}

void TestFormats::parseErrors_data()
{
    QTest::addColumn<QString>("kind");
    QTest::addColumn<QByteArray>("xml");
    QTest::addColumn<int>("line");
    QTest::addColumn<int>("column");
    QTest::addColumn<QString>("message");

    const QByteArray mesh3 =
        "  <Positions>\n    0 0 0\n    1 0 0\n    0 1 0\n  </Positions>\n"
        "  <Normals>\n    0 0 1\n    0 0 1\n    0 0 1\n  </Normals>\n"
        "  <Skin>\n    0 0 0 0 1 0 0 0\n    0 0 0 0 1 0 0 0\n    0 0 0 0 1 0 0 0\n"
        "  </Skin>\n";
    auto row = [](const char *name, const char *kind, const QByteArray &xml, int line, int column,
                  const char *message) {
        QTest::newRow(name) << QString::fromLatin1(kind) << xml << line << column
                            << QString::fromLatin1(message);
    };
    // -- any file
    row("not well-formed", "mesh", "<Mesh version=\"1\">\n  <Positions>\n</Mesh>\n", 3, -1,
        "not well-formed");
    row("empty file", "mesh", "", 1, -1, "not well-formed");
    row("wrong root", "animation", "<?xml version=\"1.0\"?>\n<Model version=\"1\"/>", 2, 1,
        "starts with <Animation");
    row("no version", "mesh", "<Mesh>\n</Mesh>", 1, 1, "version=\"1\"");
    row("unsupported version", "mesh", "<Mesh  version=\"2\"/>", 1, 8, "not supported");
    row("unknown attribute", "mesh", "<Mesh version=\"1\" colour=\"1 1 1 1\"/>", 1, 19,
        "no attribute 'colour'");
    row("unknown element", "mesh", "<Mesh version=\"1\">\n  <Colors/>\n</Mesh>", 2, 3,
        "unknown element <Colors>");
    row("stray text", "animation",
        "<Animation version=\"1\" duration=\"1\">\n  <Phases>\n    hello\n  "
        "</Phases>\n</Animation>",
        3, 5, "unexpected text");
    row("unknown entity", "catalog", "<Gestures version=\"1\">&nbsp;</Gestures>", 1, -1, "");
    // -- mesh
    row("bad color", "mesh", "<Mesh version=\"1\"\n      color=\"1 1 1\"/>", 2, 7,
        "4 numbers (r g b a), not 3");
    row("bad number", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n    1 x 0\n  </Positions>\n</Mesh>", 4, 7,
        "'x' is not a finite number");
    row("infinite number", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 1e39\n  </Positions>\n</Mesh>", 3, 9,
        "not a finite number");
    row("wrong count", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n    1 0\n  </Positions>\n</Mesh>", 4, 5,
        "5 numbers, not a multiple of 3");
    row("child in numbers", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0 <b/>\n  </Positions>\n</Mesh>", 3, 11,
        "numbers only");
    row("twice", "mesh", "<Mesh version=\"1\">\n  <Positions/>\n  <Positions/>\n</Mesh>", 3, 3,
        "appears twice");
    row("normals count", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n  </Positions>\n  <Normals>\n  "
        "</Normals>\n</Mesh>",
        5, 3, "0 rows for 1 positions");
    row("triangle out of range", "mesh",
        "<Mesh version=\"1\">\n" + mesh3 +
            "  <Triangles>\n    0 1 2\n    2 1 3\n  </Triangles>\n</Mesh>",
        19, 5, "triangle index 3 is out of range");
    row("weights sum", "mesh",
        "<Mesh version=\"1\">\n" +
            QByteArray(mesh3).replace("    0 0 0 0 1 0 0 0\n  </Skin>",
                                      "    0 0 0 0 0.5 0.25 0 0\n  </Skin>") +
            "</Mesh>",
        15, 5, "sum to 0.75");
    row("negative weight", "mesh",
        "<Mesh version=\"1\">\n" +
            QByteArray(mesh3).replace("    0 0 0 0 1 0 0 0\n  </Skin>",
                                      "    0 1 0 0 1.5 -0.5 0 0\n  </Skin>") +
            "</Mesh>",
        15, 17, "must not be negative");
    row("joint index range", "mesh",
        "<Mesh version=\"1\">\n" +
            QByteArray(mesh3).replace("    0 0 0 0 1 0 0 0\n  </Skin>",
                                      "    0 70000 0 0 1 0 0 0\n  </Skin>") +
            "</Mesh>",
        15, 7, "out of range");
    row("bad index", "mesh",
        "<Mesh version=\"1\">\n" + mesh3 + "  <Triangles>\n    0 1 -2\n  </Triangles>\n</Mesh>", 18,
        9, "'-2' is not an index");
    row("morph vertex", "mesh",
        "<Mesh version=\"1\">\n" + mesh3 +
            "  <MorphTargets>\n    <MorphTarget name=\"a\">\n      0 1 0 0\n      3 1 0 0\n    "
            "</MorphTarget>\n"
            "  </MorphTargets>\n</Mesh>",
        20, 7, "moves vertex 3");
    row("morph bool", "mesh",
        "<Mesh version=\"1\">\n  <MorphTargets>\n    <MorphTarget name=\"a\" normals=\"yes\"/>\n  "
        "</MorphTargets>\n</Mesh>",
        3, 27, "not a boolean");
    row("missing skin", "mesh",
        "<Mesh version=\"1\">\n  <Positions>\n    0 0 0\n  </Positions>\n  <Normals>\n    0 0 1\n  "
        "</Normals>\n</Mesh>",
        1, 1, "<Skin> has 0 rows for 1 positions");
    // -- model
    const QByteArray joints = "<Model version=\"1\">\n  <Joints>\n    <Joint name=\"a\"/>\n";
    row("unknown parent", "model",
        joints + "    <Joint name=\"b\" parent=\"c\"/>\n  </Joints>\n</Model>", 4, 21,
        "parent 'c' is not a joint listed above 'b'");
    row("non-unit rotation", "model",
        joints + "    <Joint name=\"b\" rotation=\"1 1 0 0\"/>\n  </Joints>\n</Model>", 4, 21,
        "not a unit quaternion");
    row("duplicate joint", "model", joints + "    <Joint name=\"a\"/>\n  </Joints>\n</Model>", 4,
        12, "defined twice");
    row("bad offset", "model",
        joints + "    <Joint name=\"b\" offset=\"0 0 abc\"/>\n  </Joints>\n</Model>", 4, 21,
        "'abc' is not a finite number");
    row("negative length", "model",
        joints + "    <Joint name=\"b\" length=\"-1\"/>\n  </Joints>\n</Model>", 4, 21,
        "must not be negative");
    row("joint child", "model",
        joints + "    <Joint name=\"b\"><x/></Joint>\n  </Joints>\n</Model>", 4, 21,
        "takes no child elements");
    row("mesh without file", "model",
        "<Model version=\"1\">\n  <Meshes>\n    <Mesh name=\"x\"/>\n  </Meshes>\n</Model>", 3, 5,
        "needs the attribute 'file'");
    row("no joints", "model", "<Model version=\"1\"/>", 1, 1, "no joints");
    // -- animation
    const QByteArray anim = "<Animation version=\"1\" duration=\"2\">\n";
    row("keys not ascending", "animation",
        anim + "  <Channel joint=\"a\" type=\"translation\">\n    0 0 0 0\n    1 0 0 0\n    1 0 0 "
               "0\n  </Channel>\n</Animation>",
        5, 5, "keytimes must ascend");
    row("non-unit key", "animation",
        anim + "  <Channel joint=\"a\" type=\"rotation\">\n    0 1 0 0 0\n    1 0.5 0 0 0\n  "
               "</Channel>\n</Animation>",
        4, 5, "not a unit quaternion");
    row("key count", "animation",
        anim + "  <Channel joint=\"a\" type=\"rotation\">\n    0 1 0 0 0\n    1 1 0 0\n  "
               "</Channel>\n</Animation>",
        4, 5, "9 numbers, not a multiple of 5");
    row("empty channel", "animation",
        anim + "  <Channel joint=\"a\" type=\"rotation\"/>\n</Animation>", 2, 3, "has no keys");
    row("channel type", "animation", anim + "  <Channel joint=\"a\" type=\"scale\"/>\n</Animation>",
        2, 22, "not a channel type");
    row("second channel", "animation",
        anim + "  <Channel joint=\"a\" type=\"translation\">0 0 0 0</Channel>\n"
               "  <Channel joint=\"a\" type=\"translation\">0 0 0 0</Channel>\n</Animation>",
        3, 3, "second translation channel");
    row("bad bool", "animation",
        anim + "  <Phases>\n    <Phase name=\"s\" begin=\"0\" end=\"1\" performing=\"yes\"/>\n  "
               "</Phases>\n</Animation>",
        3, 39, "not a boolean");
    row("missing end", "animation",
        anim + "  <Phases>\n    <Phase name=\"s\" begin=\"0\"/>\n  </Phases>\n</Animation>", 3, 5,
        "needs the attribute 'end'");
    row("phase after duration", "animation",
        anim +
            "  <Phases>\n    <Phase name=\"s\" begin=\"0\" end=\"3\"/>\n  </Phases>\n</Animation>",
        3, 31, "after the duration");
    row("phases overlap", "animation",
        anim + "  <Phases>\n    <Phase name=\"a\" begin=\"0\" end=\"1\"/>\n    <Phase name=\"b\" "
               "begin=\"0.5\" end=\"2\"/>\n"
               "  </Phases>\n</Animation>",
        4, 21, "do not overlap");
    row("zero duration", "animation", "<Animation version=\"1\" duration=\"0\"/>", 1, 24,
        "positive");
    row("missing duration", "animation", "<Animation version=\"1\"/>", 1, 1, "'duration'");
    // -- gestures
    const QByteArray gesture = "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Adverb "
                               "name=\"a\" min=\"0\" max=\"1\"/>\n";
    row("position count", "catalog",
        gesture + "    <Sample animation=\"x\" position=\"0 1\"/>\n  </Gesture>\n</Gestures>", 4,
        27, "2 coordinates but the gesture has 1 adverbs");
    row("position range", "catalog",
        gesture + "    <Sample animation=\"x\" position=\"2\"/>\n  </Gesture>\n</Gestures>", 4, 27,
        "outside the adverb's range");
    row("same position", "catalog",
        gesture + "    <Sample animation=\"x\" position=\"1\"/>\n    <Sample animation=\"y\" "
                  "position=\"1\"/>\n"
                  "  </Gesture>\n</Gestures>",
        5, 5, "same position as 'x'");
    row("adverb range", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Adverb name=\"a\" min=\"1\" "
        "max=\"1\"/>\n",
        3, 30, "greater than min");
    row("no samples", "catalog", gesture + "  </Gesture>\n</Gestures>", 2, 3, "has no samples");
    row("motion type", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\" type=\"beat\"/>\n</Gestures>", 2, 21,
        "not a motion type");
    row("duplicate gesture", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Sample animation=\"x\"/>\n  "
        "</Gesture>\n"
        "  <Gesture name=\"g\"/>\n</Gestures>",
        5, 12, "defined twice");
    row("doc with element", "catalog",
        "<Gestures version=\"1\">\n  <Gesture name=\"g\">\n    <Doc>see <b>this</b></Doc>\n  "
        "</Gesture>\n</Gestures>",
        3, 14, "text only");
}

void TestFormats::parseErrors()
{
    QFETCH(QString, kind);
    QFETCH(QByteArray, xml);
    QFETCH(int, line);
    QFETCH(int, column);
    QFETCH(QString, message);
    FormatErrors errors;
    const QString file = QStringLiteral("in.xml");
    bool ok = true;
    if (kind == u"mesh") {
        anim::Mesh m;
        ok = parseMesh(xml, file, m, errors);
    } else if (kind == u"model") {
        anim::Model m;
        QStringList files;
        ok = parseModel(xml, file, m, files, errors);
    } else if (kind == u"animation") {
        anim::Clip c;
        ok = parseAnimation(xml, file, c, errors);
    } else {
        anim::GestureCatalog c;
        ok = parseCatalog(xml, file, c, errors);
    }
    QVERIFY(!ok);
    QCOMPARE(errors.size(), 1);
    const FormatError &e = errors[0];
    QCOMPARE(e.file, file);
    QVERIFY2(e.message.contains(message), qPrintable(e.toString()));
    QCOMPARE(e.line, line);
    if (column >= 0) QCOMPARE(e.column, column);
    QVERIFY(e.column >= 1);
    QVERIFY(
        e.toString().startsWith(QStringLiteral("in.xml:%1:%2: error: ").arg(e.line).arg(e.column)));
}

void TestFormats::hostileInput()
{
    // Truncations and random damage of valid files of every kind: errors, never a crash.
    const QList<QPair<QString, QByteArray>> files = {
        {QStringLiteral("mesh"), serializeMesh(makeMesh())},
        {QStringLiteral("model"),
         serializeModel(makeModel(), {QStringLiteral("a"), QStringLiteral("b")})},
        {QStringLiteral("animation"), serializeAnimation(makeClip())},
        {QStringLiteral("catalog"), serializeCatalog(makeCatalog())},
    };
    auto parse = [](const QString &kind, const QByteArray &xml) {
        FormatErrors errors;
        bool ok;
        if (kind == u"mesh") {
            anim::Mesh m;
            ok = parseMesh(xml, QStringLiteral("x"), m, errors);
        } else if (kind == u"model") {
            anim::Model m;
            QStringList f;
            ok = parseModel(xml, QStringLiteral("x"), m, f, errors);
        } else if (kind == u"animation") {
            anim::Clip c;
            ok = parseAnimation(xml, QStringLiteral("x"), c, errors);
        } else {
            anim::GestureCatalog c;
            ok = parseCatalog(xml, QStringLiteral("x"), c, errors);
        }
        return ok ? 1 : (errors.isEmpty() || errors[0].message.isEmpty() ? -1 : 0);
    };
    QRandomGenerator random(20240601);
    const char junk[] = "<>&\"'= \n/x0.-e9!?[]";
    for (const auto &[kind, xml] : files) {
        QCOMPARE(parse(kind, xml), 1);
        for (qsizetype n = 0; n < xml.size() - 3; n += 7)
            QVERIFY(parse(kind, xml.left(n)) == 0);
        for (int i = 0; i < 1500; ++i) {
            QByteArray damaged = xml;
            for (int k = 0, edits = 1 + random.bounded(3); k < edits; ++k) {
                const qsizetype at = random.bounded(int(damaged.size()));
                switch (random.bounded(3)) {
                case 0:
                    damaged[at] = junk[random.bounded(int(sizeof(junk) - 1))];
                    break;
                case 1:
                    damaged.remove(at, 1 + random.bounded(5));
                    break;
                default:
                    damaged.insert(at, junk[random.bounded(int(sizeof(junk) - 1))]);
                    break;
                }
            }
            QVERIFY(parse(kind, damaged) >= 0); // success, or an error with a message
        }
    }
    // Deep nesting, entity expansion, binary junk, an enormous number.
    QVERIFY(parse(QStringLiteral("mesh"),
                  "<Mesh version=\"1\">" + QByteArray(100000 * 3, 'x').replace("xxx", "<a>")) == 0);
    const QByteArray laughs =
        "<?xml version=\"1.0\"?>\n<!DOCTYPE Mesh [\n <!ENTITY a "
        "\"aaaaaaaaaaaaaaaaaaaaaaaaaaaaaaaa\">\n"
        " <!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">\n"
        " <!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\">\n"
        " <!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\">\n"
        " <!ENTITY e \"&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;\">\n]>\n"
        "<Mesh version=\"1\" name=\"&e;\"/>";
    QVERIFY(parse(QStringLiteral("mesh"), laughs) == 0);
    QByteArray binary(4096, '\0');
    for (char &c : binary)
        c = char(random.bounded(256));
    for (const auto &[kind, xml] : files)
        QVERIFY(parse(kind, binary) == 0);
    QVERIFY(parse(QStringLiteral("animation"),
                  "<Animation version=\"1\" duration=\"1" + QByteArray(100000, '0') + "\"/>") == 0);
    QVERIFY(
        parse(QStringLiteral("catalog"),
              "<Gestures version=\"1\"><Gesture name=\"g\"><Sample animation=\"a\" position=\"" +
                  QByteArray(5000, '1').replace("11", "1 ") + "\"/></Gesture></Gestures>") == 0);
}

void TestFormats::hugeInputIsRefused()
{
    // More than 10 million numbers: refused before they are all stored.
    QByteArray xml = "<Mesh version=\"1\">\n<Positions>\n";
    xml += QByteArray("0 0 0\n").repeated(3'333'334);
    xml += "</Positions>\n</Mesh>\n";
    anim::Mesh m;
    FormatErrors errors;
    QVERIFY(!parseMesh(xml, QStringLiteral("big"), m, errors));
    QVERIFY2(errors.size() == 1 &&
                 errors[0].message.contains(QStringLiteral("more than 10000000 numbers")),
             qPrintable(joined(errors)));
    QCOMPARE(errors[0].line, 3'333'336);
    // More joints than skin indices can address.
    QByteArray model = "<Model version=\"1\"><Joints>\n<Joint name=\"j0\"/>\n";
    for (int i = 1; i <= 65536; ++i)
        model += "<Joint name=\"j" + QByteArray::number(i) + "\" parent=\"j0\"/>\n";
    model += "</Joints></Model>";
    anim::Model mm;
    QStringList files;
    errors.clear();
    QVERIFY(!parseModel(model, QStringLiteral("big"), mm, files, errors));
    QVERIFY2(errors[0].message.contains(QStringLiteral("at most 65536 joints")),
             qPrintable(joined(errors)));
}

void TestFormats::endlessFilesAreRefused_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<bool>("fifo"); ///< a FIFO fed without end, or a symlink to /dev/zero
    for (const bool fifo : {true, false}) {
        const char *how = fifo ? "fifo" : "link to /dev/zero";
        QTest::addRow("catalog, %s", how) << QStringLiteral("gestures.xml") << fifo;
        QTest::addRow("model, %s", how) << QStringLiteral("mannequin.model.xml") << fifo;
        QTest::addRow("mesh, %s", how) << QStringLiteral("mannequin.skin.mesh.xml") << fifo;
        QTest::addRow("animation, %s", how)
            << QStringLiteral("animations/beat_fast_large.anim.xml") << fifo;
    }
}

void TestFormats::endlessFilesAreRefused()
{
    // Each file of a character, replaced by an endless stream (whose size() is 0): a FIFO
    // in the folder is read up to the limit, a link to /dev/zero leaves the folder and is
    // not opened at all; either way the loader names the file.
    QFETCH(QString, file);
    QFETCH(bool, fifo);
    QTemporaryDir dir;
    const QString source = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");
    QDirIterator it(source, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString from = it.next();
        const QString to = dir.filePath(QDir(source).relativeFilePath(from));
        QVERIFY(QDir().mkpath(QFileInfo(to).path()));
        QVERIFY(QFile::copy(from, to));
    }
    LoadedCharacter copy;
    FormatErrors errors;
    QVERIFY2(loadCharacter(dir.path(), copy, errors), qPrintable(joined(errors)));
    QVERIFY(QFile::remove(dir.filePath(file)));
    const QString path = dir.filePath(file);
    QProcess writer;
    if (fifo) {
        QVERIFY(startFifo(writer, path, QStringLiteral("exec yes")));
    } else {
        QVERIFY(QFile::link(QStringLiteral("/dev/zero"), path));
    }
    const auto stopWriter = qScopeGuard([&] {
        writer.kill();
        writer.waitForFinished(test::kProcessTimeoutMs);
    });
    LoadedCharacter c;
    errors.clear();
    QVERIFY(!loadCharacter(dir.path(), c, errors));
    QVERIFY2(!errors.isEmpty(), "loaded");
    if (fifo && file.endsWith(u".model.xml")) {
        // The folder is searched for its model among regular files: a FIFO is not one.
        QVERIFY2(joined(errors).contains(QStringLiteral("no model file")),
                 qPrintable(joined(errors)));
        return;
    }
    if (!fifo) {
        QVERIFY2(joined(errors).contains(QFileInfo(file).fileName()) &&
                     joined(errors).contains(QStringLiteral("outside")),
                 qPrintable(joined(errors)));
        return;
    }
    // Meshes and animations are named by the model and the catalog, which refuse what is
    // not a regular file at the reference; an animation read on its own stops at the limit.
    if (file.endsWith(u".mesh.xml")) {
        QVERIFY2(joined(errors).contains(QFileInfo(file).fileName()), qPrintable(joined(errors)));
        return;
    }
    if (file.endsWith(u".anim.xml")) {
        anim::Clip clip;
        QVERIFY(!readAnimation(path, clip, errors));
    }
    QVERIFY2(errors.last().file.endsWith(file) &&
                 errors.last().message.contains(QStringLiteral("does not end")),
             qPrintable(joined(errors)));
}

void TestFormats::readFileBoundedStopsAtTheLimit()
{
    QTemporaryDir dir;
    auto file = [&](const char *name, qsizetype size) {
        QFile f(dir.filePath(QString::fromUtf8(name)));
        if (!f.open(QIODevice::WriteOnly)) return QString();
        f.write(QByteArray(size, 'x'));
        return f.fileName();
    };
    using Status = FileRead::Status;
    const FileRead exact = readFileBounded(file("exact", 1000), 1000);
    QCOMPARE(exact.status, Status::Ok);
    QCOMPARE(exact.bytes, QByteArray(1000, 'x'));
    QCOMPARE(readFileBounded(file("over", 1001), 1000).status, Status::TooLarge);
    const FileRead empty = readFileBounded(file("empty", 0), 1000);
    QCOMPARE(empty.status, Status::Ok);
    QVERIFY(empty.bytes.isEmpty());
    // Larger than the first chunks: read whole.
    const FileRead big = readFileBounded(file("big", 3 << 20), 4 << 20);
    QCOMPARE(big.status, Status::Ok);
    QCOMPARE(big.bytes.size(), 3 << 20);
    const FileRead missing = readFileBounded(dir.filePath(QStringLiteral("missing")), 1000);
    QCOMPARE(missing.status, Status::CannotOpen);
    QVERIFY(!missing.error.isEmpty());
    // Streams whose size() is 0: a device, a symlink to it, a FIFO fed without end.
    QCOMPARE(readFileBounded(QStringLiteral("/dev/zero"), 1 << 20).status, Status::TooLarge);
    const QString link = dir.filePath(QStringLiteral("link"));
    QVERIFY(QFile::link(QStringLiteral("/dev/zero"), link));
    QCOMPARE(readFileBounded(link, 1 << 20).status, Status::TooLarge);
    const QString fifo = dir.filePath(QStringLiteral("fifo"));
    QProcess writer;
    QVERIFY(startFifo(writer, fifo, QStringLiteral("exec yes")));
    QCOMPARE(readFileBounded(fifo, 1 << 20).status, Status::TooLarge);
    writer.kill();
    writer.waitForFinished(test::kProcessTimeoutMs);
    // A FIFO that ends: read whole.
    const QString short_ = dir.filePath(QStringLiteral("short"));
    QProcess echo;
    QVERIFY(startFifo(echo, short_, QStringLiteral("printf 'a b c'")));
    const FileRead ended = readFileBounded(short_, 1 << 20);
    QCOMPARE(ended.status, Status::Ok);
    QCOMPARE(ended.bytes, QByteArray("a b c"));
    echo.waitForFinished(test::kProcessTimeoutMs);
}

QTEST_GUILESS_MAIN(TestFormats)
#include "tst_formats.moc"
