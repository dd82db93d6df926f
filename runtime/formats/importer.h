#pragma once

// Import of characters and animations from other formats through assimp: BVH, glTF 2.0,
// FBX, Collada and whatever else assimp 5.2 reads. The result is the native data of the
// engine, ready to be written with writeImport() or the native writers.
//
// What the import does:
// - Skeleton: the joints are the scene nodes that are animated, that are bones of a skinned
//   mesh, or that carry a rigid mesh, together with all their ancestors (so the scene's root
//   node is always the first joint). Nodes below them that are none of these (a BVH "End
//   Site", helper nodes) are left out, but their offsets still give their parent's length.
//   A joint's length is the distance to its farthest child node; a leaf gets half its own
//   offset. Node names become joint names; empty and repeated names are made unique
//   (a warning says so).
// - Node transforms are decomposed into translation, rotation and scale. The engine's joints
//   are rigid, so scale is moved into the offsets: a joint's offset is its translation
//   multiplied by the accumulated scale of its ancestors (component by component). This is
//   exact for uniform scale (FBX unit scales, Collada/glTF roots) and an approximation for
//   non-uniform or mirroring scale (a warning says so). Animated scale is ignored (warning).
// - Meshes: triangles only (assimp triangulates; points and lines are dropped). Positions are
//   in model space of the rest pose of the node tree: rigid meshes are transformed by their
//   node's global transform and skinned with weight 1 to its joint; skinned meshes are
//   deformed by their bones (global node transform times the bone's offset matrix), so a
//   bind pose that differs from the node tree's rest pose is baked into the vertices.
//   Normals are transformed alike and normalized, texture coordinates are assimp's first
//   set (v up, as assimp delivers them). Of a vertex's skin weights the 4 largest are kept
//   and renormalized; a vertex without weights is skinned to its mesh's node. Morph targets
//   come from aiAnimMesh (sparse: only vertices that move), deltas transformed to model
//   space like the vertices. Material name and base/diffuse colour come from the material.
// - Animations: one Clip per aiAnimation, keytimes in seconds (mTicksPerSecond, 25 when it
//   is 0), a rotation and a translation track per animated node. Tracks whose every key
//   equals the joint's rest value are left out (the rest value holds anyway), keys that do
//   not advance in time are dropped. Morph and mesh animations are ignored (warning). A BVH
//   clip is named after the file, others after the animation (made unique).
// - Lengths are in the file's units times ImportOptions::scale; nothing guesses units.
// Bad files give an error with assimp's message; assimp's data validation runs first, so
// broken scenes are refused before anything else looks at them. BVH files are checked
// before assimp reads them (structure, nesting at most 256 joints deep, finite numbers,
// frame count and frame time; see detail::checkBvh()), with file, line and column.

#include "formats/nativeformats.h"

#include <QStringList>

#include <vector>

namespace mpml3d::formats {

struct ImportOptions
{
    float scale = 1.0f; ///< multiplies every length, e.g. 0.01 for centimetres to metres
};

struct ImportResult
{
    anim::Model model;             ///< named after the file (without its suffix)
    std::vector<anim::Clip> clips; ///< bound to model.skeleton
    QStringList warnings;          ///< what was approximated or left out
};

/// Imports the file at `path`. On failure `errors` says why (with the file name, and line
/// and column for BVH; assimp reports none) and `out` is unspecified. The result passes
/// Skeleton::validate(), Mesh::validate() and Clip::validate().
bool importScene(const QString &path, ImportResult &out, FormatErrors &errors,
                 const ImportOptions &options = {});

/// Writes `<base>.model.xml` (base: safeFileStem(model name), "model" when empty), its mesh
/// files and one `<clip>.anim.xml` per clip (safeFileStem of the clip name, made unique)
/// into `outDir`, which is created when missing. `written`, when given, receives the paths.
bool writeImport(const ImportResult &result, const QString &outDir, FormatErrors &errors,
                 QStringList *written = nullptr);

} // namespace mpml3d::formats
