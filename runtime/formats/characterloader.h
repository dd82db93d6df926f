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

/// What validation and completion need of the character at `path` (a folder or a gestures
/// file, found as loadCharacter finds it): its gestures file read by readCatalogOutline
/// (gesture names, adverbs and their ranges, phases). The model file is read and checked
/// as loadCharacter does (its joints, and that its mesh files stay in the folder), but no
/// mesh file is opened and no keyframe read: a character whose meshes are missing or broken
/// still has an outline. The first error is the one loadCharacter would report, but for
/// those in meshes and keyframes, which only loadCharacter finds.
bool loadCatalogOutline(const QString &path, anim::GestureCatalog &out, FormatErrors &errors);

/// Characters and outlines shared by the players, the validator and the views, with a
/// check for changed files: formats::ResourceCache (resourcecache.h).

} // namespace mpml3d::formats
