#pragma once

#include <QString>

namespace mpml3d {

/// Where the data the programs ship lies (characters, examples, the language reference,
/// the schema), wherever they are installed. Looked up once per process, in this order:
///   1. the folder given by setOverride() (a program's --data-dir option);
///   2. the environment variable MPML3D_DATA_DIR;
///   3. installed: `../share/mpml3d-studio` from the folder of the running executable
///      (GNUInstallDirs' layout, so a prefix can be moved as a whole);
///   4. only when the executable lies in the build tree it was built in: the source tree.
/// A folder given by 1 or 2 is used even where it lacks something (nothing else is mixed
/// in); either may also be a source checkout (a folder with resources/ and examples/).
class DataDirs
{
public:
    enum class Kind {
        Characters,    ///< the shipped character folders (the mannequin)
        Examples,      ///< the example presentations
        Documentation, ///< language-reference.md and its pictures
        Schema,        ///< mpml3d.xsd
    };
    enum class Origin { Option, Environment, Installed, BuildTree, None };

    /// The data folder in use and where it came from; an empty path with Origin::None when
    /// none is found (an executable moved out of its prefix without its data).
    struct Root
    {
        QString path;
        Origin origin = Origin::None;
        bool sourceLayout = false; ///< resources/ and examples/ of a checkout
    };
    static Root root();

    /// The folder of `kind` in the data folder (canonical when it exists); empty when there
    /// is no data folder.
    static QString path(Kind kind);

    /// Uses `folder` as the data folder from now on (the --data-dir option); an empty string
    /// goes back to the lookup above.
    static void setOverride(const QString &folder);

    /// "--data-dir", "MPML3D_DATA_DIR", "installed", "build tree" or "none".
    static QString originName(Origin origin);

    /// The name of the environment variable (2. above).
    static constexpr const char *environmentVariable() { return "MPML3D_DATA_DIR"; }
};

} // namespace mpml3d
