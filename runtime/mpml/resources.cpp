#include "resources.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>

#ifndef MPML3D_SOURCE_RESOURCES
#define MPML3D_SOURCE_RESOURCES ""
#endif

namespace mpml3d {

ResourceLocator::ResourceLocator() : m_characterDirs(defaultCharacterDirs()) {}

ResourceLocator::ResourceLocator(QStringList characterDirs)
    : m_characterDirs(std::move(characterDirs))
{
}

QStringList ResourceLocator::defaultCharacterDirs()
{
    QStringList candidates;
    const QByteArray env = qgetenv("MPML3D_RESOURCES");
    if (!env.isEmpty()) candidates << QString::fromLocal8Bit(env) + QStringLiteral("/characters");
    if (QCoreApplication::instance())
        candidates << QCoreApplication::applicationDirPath() +
                          QStringLiteral("/../share/mpml3d/resources/characters");
    candidates << QStringLiteral(MPML3D_SOURCE_RESOURCES "/characters");
    QStringList dirs;
    for (const QString &c : candidates) {
        const QFileInfo info(c);
        if (!c.startsWith(u'/') && !QFileInfo(c).isAbsolute()) continue;
        if (info.isDir() && !dirs.contains(info.canonicalFilePath()))
            dirs << info.canonicalFilePath();
    }
    return dirs;
}

static bool isCharacterFolder(const QString &path)
{
    const QDir dir(path);
    return dir.exists() && !dir.entryList({QStringLiteral("*.model.xml")}, QDir::Files).isEmpty();
}

QString ResourceLocator::findCharacterOrDefault(const QString &resourcePath,
                                                const QString &scriptFile) const
{
    const QString folder = findCharacter(resourcePath, scriptFile);
    return folder.isEmpty() ? findCharacter(defaultCharacterName(), scriptFile) : folder;
}

QString ResourceLocator::findCharacter(const QString &resourcePath, const QString &scriptFile) const
{
    if (resourcePath.isEmpty()) return {};
    QStringList bases;
    if (!scriptFile.isEmpty()) bases << QFileInfo(scriptFile).absolutePath();
    bases += m_characterDirs;
    for (const QString &base : bases) {
        const QString candidate = QDir(base).absoluteFilePath(resourcePath);
        if (isCharacterFolder(candidate)) return QDir::cleanPath(candidate);
    }
    return {};
}

} // namespace mpml3d
