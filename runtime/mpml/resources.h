#pragma once

#include <QString>
#include <QStringList>

namespace mpml3d {

/// Where a resourcePath leads (ResourceLocator::lookupCharacter()).
struct CharacterLookup
{
    enum class Kind {
        Default, ///< resourcePath is empty: the default character's folder (if it exists)
        Found,   ///< a character folder inside the base it was looked up in
        Leaves,  ///< found, but the path leaves the document's folder (`../`, an absolute
                 ///< path, a symlink) and lands in it elsewhere or in the shipped characters
        Outside, ///< it points outside the document's folder and the shipped characters:
                 ///< nothing there is opened, `folder` is empty
        Missing, ///< no character folder of that name: `folder` is the default character's
    };
    Kind kind = Kind::Missing;
    QString folder;   ///< canonical path of the folder to load; empty when there is none
    QString pointsTo; ///< for Leaves and Outside: the path it points to (symlinks followed)
};

/// Finds the resources a script names: character folders (`resourcePath`). A character
/// folder is a directory holding a model file (`*.model.xml`). It is looked up relative
/// to the script's folder, then in each search directory (the player's
/// resources/characters). Characters are only opened inside the script's folder (and
/// below) and inside the search directories: a path that leads anywhere else, by `../`,
/// an absolute path or a symlink, is refused (CharacterLookup::Outside).
class ResourceLocator
{
public:
    ResourceLocator();
    /// Looks in `characterDirs` (in this order) after the script's folder.
    explicit ResourceLocator(QStringList characterDirs);

    /// The shipped characters' folder (DataDirs::Kind::Characters) when it exists.
    static QStringList defaultCharacterDirs();

    /// Where `resourcePath` of a script at `scriptFile` (empty for an unsaved one: then
    /// only the search directories are looked in) leads; see CharacterLookup. Only checks
    /// that folders exist and lists the ones inside the allowed places.
    CharacterLookup lookupCharacter(const QString &resourcePath, const QString &scriptFile) const;

    /// The canonical path of the character folder (Found or Leaves), or an empty string.
    QString findCharacter(const QString &resourcePath, const QString &scriptFile) const;

    const QStringList &characterDirs() const { return m_characterDirs; }

    /// The character a human with this resourcePath gets: its folder, or the default
    /// character's when it cannot be found (or is empty); empty if neither exists or the
    /// path points outside the allowed places.
    QString findCharacterOrDefault(const QString &resourcePath, const QString &scriptFile) const;

    /// The character that stands in when a resourcePath cannot be found.
    static QString defaultCharacterName() { return QStringLiteral("mannequin"); }

private:
    QStringList m_characterDirs;
};

} // namespace mpml3d
