#pragma once

#include <QString>
#include <QStringList>

namespace mpml3d {

/// Finds the resources a script names: character folders (`resourcePath`). A character
/// folder is a directory holding a model file (`*.model.xml`). It is looked up relative
/// to the script's folder, then in each search directory (the player's
/// resources/characters).
class ResourceLocator
{
public:
    ResourceLocator();
    explicit ResourceLocator(QStringList characterDirs);

    /// The installed and source-tree resources/characters folders that exist.
    static QStringList defaultCharacterDirs();

    /// The absolute path of the character folder, or an empty string.
    QString findCharacter(const QString &resourcePath, const QString &scriptFile) const;

    const QStringList &characterDirs() const { return m_characterDirs; }

    /// The character a human with this resourcePath gets: its folder, or the default
    /// character's when it cannot be found (or is empty); empty if neither exists.
    QString findCharacterOrDefault(const QString &resourcePath, const QString &scriptFile) const;

    /// The character that stands in when a resourcePath cannot be found.
    static QString defaultCharacterName() { return QStringLiteral("mannequin"); }

private:
    QStringList m_characterDirs;
};

} // namespace mpml3d
