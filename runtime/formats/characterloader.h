#pragma once

#include "formats/nativeformats.h"

#include "anim/character.h"

#include <memory>
#include <mutex>

namespace mpml3d::formats {

namespace detail {
struct MeshRef;
}

/// The meshes of a loaded character, read from their files when first asked for: the
/// engine needs none of them, only what draws the character does.
class MeshSource
{
public:
    MeshSource(QString modelFile, std::vector<detail::MeshRef> refs,
               std::shared_ptr<const anim::Model> outline);
    ~MeshSource();
    MeshSource(const MeshSource &) = delete;
    MeshSource &operator=(const MeshSource &) = delete;

    /// The model with every mesh read in full (positions, skin, triangles, morph deltas),
    /// skin joints checked against its skeleton. The first call reads the mesh files, on
    /// whatever thread it runs; calls at the same time wait for it, and all share its
    /// result. nullptr when a mesh file is broken (or changed into a broken one since the
    /// character was loaded), with the problems (file, line, column) in `errors` at every
    /// call.
    std::shared_ptr<const anim::Model> model(FormatErrors *errors = nullptr) const;

private:
    QString m_modelFile;
    std::vector<detail::MeshRef> m_refs;
    std::shared_ptr<const anim::Model> m_outline;
    mutable std::once_flag m_once;
    mutable std::shared_ptr<const anim::Model> m_model;
    mutable FormatErrors m_errors;
};

/// A character ready for the engine, with the model it was built from.
struct LoadedCharacter
{
    std::shared_ptr<const anim::Character> character;
    /// The skeleton and, per mesh, its name, material, color and the names of its morph
    /// targets; no vertices (anim::Mesh::positions and the rest are empty, morph targets
    /// have no deltas). The meshes in full come from `meshes`.
    std::shared_ptr<const anim::Model> model;
    /// Reads the meshes in full when first asked (MeshSource::model); null for a character
    /// made by hand, whose `model` then holds whatever meshes it has.
    std::shared_ptr<const MeshSource> meshes;
    QString folder; ///< the character folder

    /// The model with its meshes in full: `meshes->model(errors)`, or `model` itself when
    /// there is no MeshSource.
    std::shared_ptr<const anim::Model> modelWithMeshes(FormatErrors *errors = nullptr) const
    {
        return meshes ? meshes->model(errors) : model;
    }
};

/// Loads a character from its folder (the `*.model.xml` and `gestures.xml` in it) or from
/// a gestures file (whose `model` attribute names the model file). Reads the model, the
/// catalog and every animation, binds them and builds the engine's Character. Of the mesh
/// files it reads the outlines (elements, attributes, morph target names; a file that is
/// missing, unreadable or not well-formed is an error here), not their numbers: those are
/// read, and their problems reported, by LoadedCharacter::meshes when something draws the
/// character. Every file a character names (meshes, the model, animations) must lie in the
/// folder of the file that names it or below (symlinks followed); a file elsewhere is an
/// error and is never opened. Errors carry file, line and column; nothing is returned on
/// error.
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
