#include "datadirs.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QMutex>

#ifndef MPML3D_SOURCE_DIR
#error                                                                                             \
    "MPML3D_SOURCE_DIR, MPML3D_BUILD_DIR and MPML3D_DATA_FROM_BIN come from runtime/CMakeLists.txt"
#endif

namespace mpml3d {

namespace {

QMutex s_mutex;
QString s_override;

/// The folder of the running executable, links resolved. /proc/self/exe rather than
/// QCoreApplication, which render and play create only after their first look-up.
QString executableDir()
{
    const QString exe = QFileInfo(QStringLiteral("/proc/self/exe")).canonicalFilePath();
    if (!exe.isEmpty()) return QFileInfo(exe).absolutePath();
    return QCoreApplication::instance() ? QCoreApplication::applicationDirPath() : QString();
}

bool isInside(const QString &path, const QString &root)
{
    return !root.isEmpty() && (path == root || path.startsWith(root + u'/'));
}

DataDirs::Root given(const QString &folder, DataDirs::Origin origin)
{
    const QFileInfo info(folder);
    const QString path =
        info.exists() ? info.canonicalFilePath() : QDir::cleanPath(info.absoluteFilePath());
    const bool source = QFileInfo(path + QStringLiteral("/resources/characters")).isDir() &&
                        QFileInfo(path + QStringLiteral("/examples")).isDir();
    return {path, origin, source};
}

} // namespace

DataDirs::Root DataDirs::root()
{
    {
        const QMutexLocker lock(&s_mutex);
        if (!s_override.isEmpty()) return given(s_override, Origin::Option);
    }
    const QString env = qEnvironmentVariable(environmentVariable());
    if (!env.isEmpty()) return given(env, Origin::Environment);
    const QString bin = executableDir();
    if (!bin.isEmpty()) {
        const QFileInfo installed(bin + u'/' + QStringLiteral(MPML3D_DATA_FROM_BIN));
        if (installed.isDir()) return {installed.canonicalFilePath(), Origin::Installed, false};
        const QString build = QFileInfo(QStringLiteral(MPML3D_BUILD_DIR)).canonicalFilePath();
        const QString source = QFileInfo(QStringLiteral(MPML3D_SOURCE_DIR)).canonicalFilePath();
        if (isInside(bin, build) && !source.isEmpty()) return {source, Origin::BuildTree, true};
    }
    return {};
}

QString DataDirs::path(Kind kind)
{
    const Root r = root();
    if (r.path.isEmpty()) return {};
    QString sub;
    switch (kind) {
    case Kind::Characters:
        sub =
            r.sourceLayout ? QStringLiteral("resources/characters") : QStringLiteral("characters");
        break;
    case Kind::Examples:
        sub = QStringLiteral("examples");
        break;
    case Kind::Documentation:
        sub = r.sourceLayout ? QStringLiteral("resources/doc") : QStringLiteral("doc");
        break;
    case Kind::Schema:
        sub = r.sourceLayout ? QStringLiteral("resources/schema") : QStringLiteral("schema");
        break;
    }
    const QFileInfo info(r.path + u'/' + sub);
    return info.exists() ? info.canonicalFilePath() : info.absoluteFilePath();
}

void DataDirs::setOverride(const QString &folder)
{
    const QMutexLocker lock(&s_mutex);
    s_override = folder;
}

QString DataDirs::originName(Origin origin)
{
    switch (origin) {
    case Origin::Option:
        return QStringLiteral("--data-dir");
    case Origin::Environment:
        return QString::fromLatin1(environmentVariable());
    case Origin::Installed:
        return QStringLiteral("installed");
    case Origin::BuildTree:
        return QStringLiteral("build tree");
    case Origin::None:
        break;
    }
    return QStringLiteral("none");
}

} // namespace mpml3d
