// Where the programs find their shipped data (DataDirs, issue 23): the option before the
// environment variable before the build tree's source tree, nothing else mixed in. The
// installed case (relative to the executable) is tests/install/installed.sh.
#include "mpml/datadirs.h"
#include "mpml/resources.h"

#include <QDir>
#include <QTemporaryDir>
#include <QtTest>

using namespace mpml3d;
using Kind = DataDirs::Kind;
using Origin = DataDirs::Origin;

namespace {

QString canonical(const QString &path)
{
    return QFileInfo(path).canonicalFilePath();
}

/// An installed layout under `root`: characters/mannequin with a model file, examples.
void makeInstalled(const QString &root)
{
    QDir().mkpath(root + QStringLiteral("/characters/mannequin"));
    QDir().mkpath(root + QStringLiteral("/examples"));
    QFile model(root + QStringLiteral("/characters/mannequin/mannequin.model.xml"));
    QVERIFY(model.open(QIODevice::WriteOnly));
}

} // namespace

class TestDataDirs : public QObject
{
    Q_OBJECT

private slots:
    void init()
    {
        qunsetenv(DataDirs::environmentVariable());
        DataDirs::setOverride({});
    }
    void cleanup() { init(); }

    // A test runs in the build tree: the source tree's data, in its layout.
    void buildTreeUsesTheSourceTree()
    {
        const DataDirs::Root r = DataDirs::root();
        QCOMPARE(r.origin, Origin::BuildTree);
        QCOMPARE(r.path, canonical(QStringLiteral(MPML3D_SOURCE_DIR)));
        QVERIFY(r.sourceLayout);
        QCOMPARE(DataDirs::path(Kind::Characters),
                 canonical(QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters")));
        QCOMPARE(DataDirs::path(Kind::Examples),
                 canonical(QStringLiteral(MPML3D_SOURCE_DIR "/examples")));
        QCOMPARE(DataDirs::path(Kind::Documentation),
                 canonical(QStringLiteral(MPML3D_SOURCE_DIR "/resources/doc")));
        QCOMPARE(DataDirs::path(Kind::Schema),
                 canonical(QStringLiteral(MPML3D_SOURCE_DIR "/resources/schema")));
        QCOMPARE(ResourceLocator::defaultCharacterDirs(),
                 QStringList{DataDirs::path(Kind::Characters)});
    }

    // The environment variable: an installed layout, used alone (no source-tree fallback,
    // even for what it lacks).
    void environmentVariable()
    {
        QTemporaryDir dir;
        makeInstalled(dir.path());
        qputenv(DataDirs::environmentVariable(), dir.path().toLocal8Bit());
        QCOMPARE(DataDirs::root().origin, Origin::Environment);
        QVERIFY(!DataDirs::root().sourceLayout);
        QCOMPARE(DataDirs::path(Kind::Characters),
                 canonical(dir.filePath(QStringLiteral("characters"))));
        QCOMPARE(ResourceLocator::defaultCharacterDirs(),
                 QStringList{canonical(dir.filePath(QStringLiteral("characters")))});
        QVERIFY(ResourceLocator()
                    .findCharacter(QStringLiteral("mannequin"), {})
                    .startsWith(canonical(dir.path())));
        // It has no doc folder: the path is inside it all the same, not the source tree's.
        QVERIFY(DataDirs::path(Kind::Documentation).startsWith(canonical(dir.path())));
        QVERIFY(!QFileInfo::exists(DataDirs::path(Kind::Documentation)));
        // A folder without characters gives none, rather than the source tree's.
        QTemporaryDir empty;
        qputenv(DataDirs::environmentVariable(), empty.path().toLocal8Bit());
        QVERIFY(ResourceLocator::defaultCharacterDirs().isEmpty());
        QVERIFY(
            ResourceLocator().findCharacterOrDefault(QStringLiteral("mannequin"), {}).isEmpty());
    }

    // A source checkout named by the variable is read in its own layout.
    void sourceCheckout()
    {
        qputenv(DataDirs::environmentVariable(), MPML3D_SOURCE_DIR);
        QCOMPARE(DataDirs::root().origin, Origin::Environment);
        QVERIFY(DataDirs::root().sourceLayout);
        QCOMPARE(DataDirs::path(Kind::Characters),
                 canonical(QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters")));
    }

    // The option (--data-dir) goes before the variable.
    void optionFirst()
    {
        QTemporaryDir a, b;
        makeInstalled(a.path());
        makeInstalled(b.path());
        qputenv(DataDirs::environmentVariable(), a.path().toLocal8Bit());
        DataDirs::setOverride(b.path());
        QCOMPARE(DataDirs::root().origin, Origin::Option);
        QCOMPARE(DataDirs::path(Kind::Examples), canonical(b.filePath(QStringLiteral("examples"))));
        DataDirs::setOverride({});
        QCOMPARE(DataDirs::path(Kind::Examples), canonical(a.filePath(QStringLiteral("examples"))));
        QCOMPARE(DataDirs::originName(Origin::Option), QStringLiteral("--data-dir"));
        QCOMPARE(DataDirs::originName(Origin::Environment), QStringLiteral("MPML3D_DATA_DIR"));
    }
};

QTEST_GUILESS_MAIN(TestDataDirs)
#include "tst_datadirs.moc"
