#include "resources.h"

#include "datadirs.h"

#include <QDir>
#include <QFileInfo>

namespace mpml3d {

ResourceLocator::ResourceLocator() : m_characterDirs(defaultCharacterDirs()) {}

ResourceLocator::ResourceLocator(QStringList characterDirs)
{
    // Canonical, so that what a path points to can be compared with them.
    for (const QString &dir : characterDirs) {
        const QString canonical = QFileInfo(dir).canonicalFilePath();
        m_characterDirs << (canonical.isEmpty() ? QDir::cleanPath(QFileInfo(dir).absoluteFilePath())
                                                : canonical);
    }
}

QStringList ResourceLocator::defaultCharacterDirs()
{
    // The one data folder in use (DataDirs): an installed program never reads the source
    // tree's characters, nor a build tree's program those of an installation.
    const QFileInfo info(DataDirs::path(DataDirs::Kind::Characters));
    if (info.filePath().isEmpty() || !info.isDir()) return {};
    return {info.canonicalFilePath()};
}

static bool isCharacterFolder(const QString &path)
{
    const QDir dir(path);
    return dir.exists() && !dir.entryList({QStringLiteral("*.model.xml")}, QDir::Files).isEmpty();
}

/// Whether `path` is `root` or lies below it (both canonical).
static bool isInside(const QString &path, const QString &root)
{
    if (root.isEmpty()) return false;
    if (path == root) return true;
    return path.startsWith(root.endsWith(u'/') ? root : root + u'/');
}

QString ResourceLocator::findCharacterOrDefault(const QString &resourcePath,
                                                const QString &scriptFile) const
{
    return lookupCharacter(resourcePath, scriptFile).folder;
}

QString ResourceLocator::findCharacter(const QString &resourcePath, const QString &scriptFile) const
{
    const CharacterLookup found = lookupCharacter(resourcePath, scriptFile);
    using Kind = CharacterLookup::Kind;
    return found.kind == Kind::Found || found.kind == Kind::Leaves ? found.folder : QString();
}

CharacterLookup ResourceLocator::lookupCharacter(const QString &resourcePath,
                                                 const QString &scriptFile) const
{
    using Kind = CharacterLookup::Kind;
    CharacterLookup result;
    const QString documentDir =
        scriptFile.isEmpty() ? QString()
                             : QFileInfo(QFileInfo(scriptFile).absolutePath()).canonicalFilePath();
    auto allowed = [&](const QString &canonical) {
        if (isInside(canonical, documentDir)) return true;
        for (const QString &dir : m_characterDirs)
            if (isInside(canonical, dir)) return true;
        return false;
    };
    auto defaultFolder = [&] {
        return resourcePath == defaultCharacterName()
                   ? QString()
                   : findCharacter(defaultCharacterName(), scriptFile);
    };
    if (resourcePath.isEmpty()) {
        result.kind = Kind::Default;
        result.folder = findCharacter(defaultCharacterName(), scriptFile);
        return result;
    }
    QStringList bases;
    if (!documentDir.isEmpty()) bases << documentDir;
    bases += m_characterDirs;
    for (const QString &base : bases) {
        const QFileInfo candidate(QDir(base).absoluteFilePath(resourcePath));
        if (!candidate.exists()) continue;
        const QString canonical = candidate.canonicalFilePath();
        if (!allowed(canonical)) {
            // Not even listed: the folder is outside every place characters come from.
            result.kind = Kind::Outside;
            result.pointsTo = canonical;
            return result;
        }
        if (!isCharacterFolder(canonical)) continue;
        result.kind = isInside(canonical, base) ? Kind::Found : Kind::Leaves;
        result.folder = canonical;
        if (result.kind == Kind::Leaves) result.pointsTo = canonical;
        return result;
    }
    result.kind = Kind::Missing;
    result.folder = defaultFolder();
    return result;
}

} // namespace mpml3d
