#pragma once

#include "formats/nativeformats.h"

#include "anim/character.h"

#include <memory>

namespace mpml3d::formats {

/// A character ready for the engine, with the model it was built from.
struct LoadedCharacter
{
    std::shared_ptr<const anim::Character> character;
    std::shared_ptr<const anim::Model> model;
    QString folder; ///< the character folder
};

/// Loads a character from its folder (the `*.model.xml` and `gestures.xml` in it) or from
/// a gestures file (whose `model` attribute names the model file). Reads the model and its
/// meshes, the catalog and every animation, binds them and builds the engine's Character.
/// Every file a character names (meshes, the model, animations) must lie in the folder of
/// the file that names it or below (symlinks followed); a file elsewhere is an error and is
/// never opened. Errors carry file, line and column; nothing is returned on error.
bool loadCharacter(const QString &path, LoadedCharacter &out, FormatErrors &errors);

/// The same, loaded once per process and shared (thread-safe): players that show the
/// same character share its data. A failed load is not remembered.
std::shared_ptr<const LoadedCharacter> sharedCharacter(const QString &path, FormatErrors &errors);

} // namespace mpml3d::formats
