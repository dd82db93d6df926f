#pragma once

// Readers and writers of the native XML formats of thesis 6.2.2: model (joints and the
// meshes attached to them), mesh, animation and gestures. A file written by a writer reads
// back to the same data, exactly (floats are written with 9 significant digits, "-0" keeps
// its sign), and writing what was read gives the same bytes. Readers never throw and never
// crash on bad input: they report the first problem with file, 1-based line and column (of
// the element, attribute or number at fault) and a hint how to fix it. They refuse files
// over 128 MiB, more than 10 million numbers or 1 million elements per file. Writers are
// atomic (QSaveFile): a failed write leaves the old file.
//
// Every root element carries version="1"; unknown elements and attributes are errors.
// Bulk numbers are whitespace-separated text, one row (vertex, key) per line.
//
//   NAME.model.xml  <Model version="1" name="yuki">
//                     <Joints>  <Joint name="spine" parent="root" offset="x y z"
//                                      rotation="w x y z" length="0.25"/>  (parents first;
//                                      parent omitted for a root; offset, rotation and
//                                      length default to 0, identity, 0)
//                     <Meshes>  <Mesh file="yuki.body.mesh.xml" name="body" material="skin"
//                                     color="r g b a"/>  (name, material and color, when
//                                     given, override the mesh file's)
//   *.mesh.xml      <Mesh version="1" name="body" material="skin" color="r g b a">
//                     <Positions> x y z rows   <Normals> x y z rows   <TexCoords> u v rows
//                     <Skin> "j0 j1 j2 j3 w0 w1 w2 w3" rows   <Triangles> "a b c" rows
//                     <MorphTargets> <MorphTarget name="smile" normals="true"> rows
//                                    "vertex dx dy dz" (+ " nx ny nz" with normals="true")
//   NAME.anim.xml   <Animation version="1" name="beat" duration="1.7">  (seconds)
//                     <Phases> <Phase name="stroke" begin="0.4" end="0.6" performing="true"
//                                     vital="true" vitalHold="true"/>  (flags only when true)
//                     <Channel joint="spine" type="rotation"> "t w x y z" rows </Channel>
//                     <Channel joint="root" type="translation"> "t x y z" rows </Channel>
//   gestures.xml    <Gestures version="1" model="yuki.model.xml" secondary="sway.anim.xml">
//                     <Gesture name="beat" type="posture|culmination|motion">
//                       <Doc>text</Doc>
//                       <Adverb name="speed" min="0" max="1" default="0.5"/>  (default: min)
//                       <Sample animation="beat-slow-small.anim.xml" position="0 0"/>

#include "anim/catalog.h"
#include "anim/model.h"

#include <QByteArray>
#include <QList>
#include <QString>

namespace mpml3d::formats {

/// A problem in a file: where it is and what to do about it.
struct FormatError
{
    QString file;
    int line = 0, column = 0; ///< 1-based; 0 when the problem is not at a place (I/O)
    QString message;

    /// "FILE:LINE:COL: error: MESSAGE", the compiler style `mpml3d check` uses.
    QString toString() const;
};
using FormatErrors = QList<FormatError>;

// --- Parsing from memory. `fileName` is only used in the errors. On failure `out` is
// unspecified and `errors` holds one entry more.
bool parseMesh(const QByteArray &xml, const QString &fileName, anim::Mesh &out,
               FormatErrors &errors);
bool parseAnimation(const QByteArray &xml, const QString &fileName, anim::Clip &out,
                    FormatErrors &errors);
/// Reads the model file only; the meshes it names are listed in `meshFiles`, in order,
/// and `out.meshes` holds one empty mesh (name, material, color) per entry.
bool parseModel(const QByteArray &xml, const QString &fileName, anim::Model &out,
                QStringList &meshFiles, FormatErrors &errors);
/// Reads the gestures file only; clips stay empty.
bool parseCatalog(const QByteArray &xml, const QString &fileName, anim::GestureCatalog &out,
                  FormatErrors &errors);

QByteArray serializeMesh(const anim::Mesh &mesh);
QByteArray serializeAnimation(const anim::Clip &clip);
QByteArray serializeModel(const anim::Model &model, const QStringList &meshFiles);
QByteArray serializeCatalog(const anim::GestureCatalog &catalog);

// --- Files.
/// Reads a model file and every mesh file it names (relative to the model file); skin joints
/// are checked against the model's skeleton. Problems in a mesh file are reported there.
bool readModel(const QString &path, anim::Model &out, FormatErrors &errors);
/// Writes `path` and one mesh file per mesh beside it, named as meshFileNames() says.
bool writeModel(const QString &path, const anim::Model &model, FormatErrors &errors);
/// The mesh files writeModel() writes beside `modelPath`: `<model base>.<mesh>.mesh.xml`,
/// where the model base is the file name without ".model.xml" and the mesh part is
/// safeFileStem(mesh name) ("mesh<i>" when that is empty), made unique with "-2", "-3"...
QStringList meshFileNames(const QString &modelPath, const anim::Model &model);
/// `name` with every character other than ASCII letters, digits, '-', '_' and '.' replaced
/// by '_', without leading dots, at most 100 characters: safe in a file name anywhere.
QString safeFileStem(const QString &name);
bool readAnimation(const QString &path, anim::Clip &out, FormatErrors &errors);
bool writeAnimation(const QString &path, const anim::Clip &clip, FormatErrors &errors);
/// Reads a gestures file and every animation it names (relative to it; each file once, the
/// clip named after the animation attribute), sets the samples' clip and secondaryClip,
/// binds the clips to `skeleton` when given (unknown joints are errors, reported at the
/// channel in the animation file) and runs GestureCatalog::validate() (its message is
/// reported at the gesture or sample it names, else at the root element).
bool readCatalog(const QString &path, anim::GestureCatalog &out, FormatErrors &errors,
                 const anim::Skeleton *skeleton = nullptr);
/// As readCatalog without a skeleton, but of every animation only the head is read: its name,
/// duration and phases, what comes before its first <Channel> (the clips have no tracks and
/// cannot be played). Gesture names, adverbs with their ranges and phases are all there, as
/// validation and completion need them; validate() runs as in readCatalog.
bool readCatalogOutline(const QString &path, anim::GestureCatalog &out, FormatErrors &errors);
/// Writes the gestures file only (animations are written with writeAnimation).
bool writeCatalog(const QString &path, const anim::GestureCatalog &catalog, FormatErrors &errors);

} // namespace mpml3d::formats
