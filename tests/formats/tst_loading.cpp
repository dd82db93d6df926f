// Fast character loading: bulk numbers read from the bytes as QString::toFloat and
// toULongLong read them, the same data and errors whether or not the reader is handed
// collapsed number text, and meshes read in full only when asked for.
#include "formatcompare.h"
#include "formats/characterloader.h"
#include "formats/nativeformats.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QRandomGenerator>
#include <QTemporaryDir>
#include <QtTest>

#include <bit>
#include <cmath>
#include <future>

using namespace mpml3d;
using namespace mpml3d::formats;
using namespace formatstest;

namespace {

/// A mesh of three vertices whose first position coordinate is `token`; `padding` rows of
/// more positions (and normals, skin rows) make the number text long enough to be
/// collapsed for the reader.
QByteArray meshWithCoordinate(const QByteArray &token, int padding)
{
    const int n = 3 + padding;
    QByteArray positions = "    " + token + " 0 0\n", normals, skin;
    for (int i = 1; i < n; ++i)
        positions += "    " + QByteArray::number(i) + " 0.5 -0.25\n";
    for (int i = 0; i < n; ++i) {
        normals += "    0 0 1\n";
        skin += "    0 0 0 0 1 0 0 0\n";
    }
    return "<?xml version=\"1.0\"?>\n<Mesh version=\"1\">\n  <Positions>\n" + positions +
           "  </Positions>\n  <Normals>\n" + normals + "  </Normals>\n  <Skin>\n" + skin +
           "  </Skin>\n  <Triangles>\n    0 1 2\n  </Triangles>\n</Mesh>\n";
}

/// The same document with a comment after its XML declaration: the reader then reads the
/// number text itself (nothing is collapsed), at the same lines (and columns but on line 1).
QByteArray uncollapsed(const QByteArray &xml)
{
    QByteArray copy = xml;
    const qsizetype end = copy.indexOf("?>");
    return end >= 0 ? copy.insert(end + 2, "<!---->") : "<!---->" + copy;
}

struct Parsed
{
    bool ok = false;
    anim::Mesh mesh;
    FormatErrors errors;
};

Parsed parse(const QByteArray &xml)
{
    Parsed p;
    p.ok = parseMesh(xml, QStringLiteral("m.mesh.xml"), p.mesh, p.errors);
    return p;
}

/// The first difference of two parses: success, data and errors.
QString difference(const Parsed &a, const Parsed &b)
{
    if (a.ok != b.ok)
        return QStringLiteral("one reads, the other does not: %1 | %2")
            .arg(joined(a.errors), joined(b.errors));
    if (a.ok) return diff(a.mesh, b.mesh);
    if (a.errors.size() != b.errors.size()) return QStringLiteral("error counts");
    for (qsizetype i = 0; i < a.errors.size(); ++i) {
        const FormatError &x = a.errors[i], &y = b.errors[i];
        if (x.line != y.line || (x.line != 1 && x.column != y.column) || x.message != y.message)
            return x.toString() + QStringLiteral(" | ") + y.toString();
    }
    return {};
}

} // namespace

class TestLoading : public QObject
{
    Q_OBJECT

private slots:
    void numbersReadAsQtReadsThem_data();
    void numbersReadAsQtReadsThem();
    void indicesReadAsQtReadsThem();
    void collapsedNumberTextReadsAsTheFile();
    void meshesAreReadWhenAskedFor();
    void brokenMeshNumbersAreReportedWhenRead();
};

void TestLoading::numbersReadAsQtReadsThem_data()
{
    QTest::addColumn<QByteArray>("token");
    const char *const fixed[] = {"0",
                                 "-0",
                                 "+0",
                                 "1",
                                 "+1.5",
                                 "-1.5",
                                 ".5",
                                 "5.",
                                 "-.5",
                                 "1e5",
                                 "1E-5",
                                 "1e+5",
                                 "+1e5",
                                 "007",
                                 "0.1",
                                 "1e38",
                                 "3.4e38",
                                 "3.5e38",
                                 "1e39",
                                 "-1e39",
                                 "1e-38",
                                 "1e-45",
                                 "1e-46",
                                 "1e-400",
                                 "1e400",
                                 "",
                                 "1e",
                                 "e1",
                                 "--1",
                                 "+-1",
                                 "-+1",
                                 "++1",
                                 "1,5",
                                 "1.5.5",
                                 "0x10",
                                 "nan",
                                 "NaN",
                                 "inf",
                                 "-inf",
                                 "infinity",
                                 "1.5f",
                                 "1d",
                                 ".",
                                 "-",
                                 "+",
                                 "1e5.5",
                                 "1..",
                                 "\xc3\xa9",
                                 "1\xc2\xa0",
                                 "123456789012345678901234567890",
                                 "0.000000000000000000000000000000000000000000001",
                                 "1.00000005960464477539062"};
    for (const char *t : fixed)
        QTest::addRow("'%s'", t) << QByteArray(t);
    // Floats as the writers write them and as people do.
    QRandomGenerator random(24);
    for (int i = 0; i < 200; ++i) {
        const float f = std::bit_cast<float>(random.generate());
        if (!std::isfinite(f)) continue;
        const char format = "gef"[i % 3];
        const int precision = i % 3 == 2 ? 12 : 1 + i % 10;
        QTest::addRow("random %d", i) << QByteArray::number(double(f), format, precision);
    }
}

void TestLoading::numbersReadAsQtReadsThem()
{
    // A coordinate reads (or is refused) as QString::toFloat reads it, bit for bit, in
    // collapsed number text and in text the reader reads itself.
    QFETCH(QByteArray, token);
    bool qtOk = false;
    const float qt = QString::fromUtf8(token).toFloat(&qtOk);
    qtOk = qtOk && std::isfinite(qt);
    for (const bool collapsed : {true, false}) {
        QByteArray xml = meshWithCoordinate(token.isEmpty() ? "x" : token, collapsed ? 20 : 0);
        if (!collapsed) xml = uncollapsed(xml);
        const Parsed p = parse(xml);
        QVERIFY2(p.ok == (qtOk && !token.isEmpty()),
                 qPrintable(QStringLiteral("%1: %2").arg(collapsed).arg(joined(p.errors))));
        if (p.ok) {
            QVERIFY(same(p.mesh.positions[0].x, qt));
        } else {
            // At the token, saying what it is.
            QCOMPARE(p.errors.size(), 1);
            QCOMPARE(p.errors[0].line, 4);
            QCOMPARE(p.errors[0].column, 5);
            QVERIFY2(p.errors[0].message.contains(QStringLiteral("not a finite number")),
                     qPrintable(p.errors[0].toString()));
        }
    }
}

void TestLoading::indicesReadAsQtReadsThem()
{
    const char *const tokens[] = {
        "0",       "+1",  "2",          "002",        "-1",
        "-0",      "1.0", "1e2",        "0x1",        "",
        "+",       "++1", "4294967295", "4294967296", "99999999999999999999",
        "\xd9\xa1"};
    for (const char *t : tokens) {
        const QByteArray token(t);
        bool qtOk = false;
        const qulonglong qt = QString::fromUtf8(token).toULongLong(&qtOk);
        qtOk = qtOk && qt <= 0xffffffffull && !token.isEmpty();
        // As a triangle index: in range only when it is 0, 1 or 2.
        QByteArray xml = meshWithCoordinate("0", 20);
        xml.replace("    0 1 2\n  </Triangles>",
                    "    " + (token.isEmpty() ? QByteArray("x") : token) + " 1 2\n  </Triangles>");
        for (const QByteArray &doc : {xml, uncollapsed(xml)}) {
            const Parsed p = parse(doc);
            if (!qtOk) {
                QVERIFY2(!p.ok && p.errors[0].message.contains(QStringLiteral("not an index")),
                         qPrintable(joined(p.errors) + u' ' + QString::fromUtf8(token)));
            } else if (qt <= 2) {
                QVERIFY2(p.ok, qPrintable(joined(p.errors)));
                QCOMPARE(p.mesh.indices[0], std::uint32_t(qt));
            } else {
                QVERIFY2(!p.ok && p.errors[0].message.contains(QStringLiteral("out of range")),
                         qPrintable(joined(p.errors)));
            }
        }
    }
}

void TestLoading::collapsedNumberTextReadsAsTheFile()
{
    // Meshes as the writer writes them (with a BOM too), and each of them broken by one
    // character put at random places: read with collapsed number text and as the reader
    // reads the file itself, they give the same mesh or the same error. (With CRLF line
    // ends the reader's text is not the file's, and its errors are at the start of the
    // element's text; collapsed text has them at the number.)
    QByteArray written = serializeMesh(makeMesh());
    anim::Mesh big = makeMesh();
    for (int i = 0; i < 40; ++i) {
        big.positions.push_back(big.positions[size_t(i % 6)]);
        big.normals.push_back(big.normals[size_t(i % 6)]);
        big.uvs.push_back(big.uvs[size_t(i % 6)]);
        big.joints.push_back(big.joints[size_t(i % 6)]);
        big.weights.push_back(big.weights[size_t(i % 6)]);
        big.indices.insert(big.indices.end(), {std::uint32_t(i), std::uint32_t(i + 1), 2});
    }
    const QByteArray bigXml = serializeMesh(big);
    QVERIFY(bigXml.size() > 4000);
    QByteArray crlf = bigXml;
    crlf.replace("\n", "\r\n");
    QCOMPARE(difference(parse(crlf), parse(uncollapsed(crlf))), QString());
    const QByteArray documents[] = {written, bigXml, "\xEF\xBB\xBF" + bigXml};
    QVERIFY2(parse(bigXml).ok, qPrintable(joined(parse(bigXml).errors)));
    QRandomGenerator random(7);
    const char breakers[] = {'x', '<', '>', '&', '"', '-', '.', '/', ' ', '\n', '0', 'e'};
    int compared = 0;
    for (const QByteArray &doc : documents) {
        QCOMPARE(difference(parse(doc), parse(uncollapsed(doc))), QString());
        const qsizetype firstLine = doc.indexOf('\n') + 1;
        for (int k = 0; k < 150; ++k) {
            QByteArray broken = doc;
            const qsizetype at = firstLine + qsizetype(random.bounded(int(doc.size() - firstLine)));
            broken[at] = breakers[random.bounded(int(sizeof breakers))];
            if (k % 5 == 0) broken.truncate(at); // cut short
            QCOMPARE(difference(parse(broken), parse(uncollapsed(broken))), QString());
            ++compared;
        }
    }
    QCOMPARE(compared, 450);
}

void TestLoading::meshesAreReadWhenAskedFor()
{
    // loadCharacter reads the mesh outlines (names, materials, morph target names), the
    // viewport the meshes in full, once, whichever thread asks first.
    const QString folder = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");
    LoadedCharacter loaded;
    FormatErrors errors;
    QVERIFY2(loadCharacter(folder, loaded, errors), qPrintable(joined(errors)));
    anim::Model whole;
    QVERIFY2(readModel(folder + QStringLiteral("/mannequin.model.xml"), whole, errors),
             qPrintable(joined(errors)));
    QCOMPARE(loaded.model->meshes.size(), whole.meshes.size());
    for (size_t i = 0; i < whole.meshes.size(); ++i) {
        const anim::Mesh &outline = loaded.model->meshes[i], &mesh = whole.meshes[i];
        QCOMPARE(outline.name, mesh.name);
        QCOMPARE(outline.material, mesh.material);
        QVERIFY(same(outline.color, mesh.color));
        QVERIFY(outline.positions.empty() && outline.indices.empty());
        QCOMPARE(outline.morphs.size(), mesh.morphs.size());
        for (size_t k = 0; k < mesh.morphs.size(); ++k)
            QCOMPARE(outline.morphs[k].name, mesh.morphs[k].name);
    }
    QVERIFY(loaded.meshes);
    auto other = std::async(std::launch::async, [&loaded] { return loaded.modelWithMeshes(); });
    const std::shared_ptr<const anim::Model> here = loaded.modelWithMeshes(&errors);
    QVERIFY2(here, qPrintable(joined(errors)));
    QCOMPARE(other.get().get(), here.get());
    QCOMPARE(diff(*here, whole), QString());
}

void TestLoading::brokenMeshNumbersAreReportedWhenRead()
{
    // A number that is not one: the character loads (the engine needs no mesh), its meshes
    // do not, with the place of the number, at every ask. A mesh file that is not there is
    // an error of the load.
    QTemporaryDir dir;
    const QString source = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");
    QDirIterator it(source, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString from = it.next();
        const QString to = dir.filePath(QDir(source).relativeFilePath(from));
        QVERIFY(QDir().mkpath(QFileInfo(to).path()));
        QVERIFY(QFile::copy(from, to));
    }
    const QString shirt = dir.filePath(QStringLiteral("mannequin.shirt.mesh.xml"));
    QFile f(shirt);
    QVERIFY(f.open(QIODevice::ReadOnly));
    QByteArray xml = f.readAll();
    f.close();
    const qsizetype row = xml.indexOf("<Positions>") + 11;
    const qsizetype number = xml.indexOf('\n', row) + 9; // the first row, indented 8
    xml[number] = 'q';
    QVERIFY(f.open(QIODevice::WriteOnly | QIODevice::Truncate));
    f.write(xml);
    f.close();
    LoadedCharacter loaded;
    FormatErrors errors;
    QVERIFY2(loadCharacter(dir.path(), loaded, errors), qPrintable(joined(errors)));
    for (int ask = 0; ask < 2; ++ask) {
        errors.clear();
        QVERIFY(!loaded.modelWithMeshes(&errors));
        QCOMPARE(errors.size(), 1);
        QCOMPARE(errors[0].file, shirt);
        QCOMPARE(errors[0].line, 4);
        QCOMPARE(errors[0].column, 9);
        QVERIFY2(errors[0].message.contains(QStringLiteral("not a finite number")),
                 qPrintable(joined(errors)));
    }
    QVERIFY(QFile::remove(shirt));
    errors.clear();
    QVERIFY(!loadCharacter(dir.path(), loaded, errors));
    QVERIFY2(joined(errors).contains(QStringLiteral("mannequin.shirt.mesh.xml")) &&
                 joined(errors).contains(QStringLiteral("does not exist")),
             qPrintable(joined(errors)));
}

QTEST_GUILESS_MAIN(TestLoading)
#include "tst_loading.moc"
