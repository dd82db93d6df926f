#pragma once

// The checks of a gesture catalog's contents (thesis 5.1.2, 5.2, 6.2.4): what `mpml3d check
// gestures.xml` and the editor's live check report for a gestures file, beyond whether it
// reads. GUI-free; the files the catalog names are read through a reader the caller gives
// (the disk beside the gestures file, or texts held in memory).

#include "formats/nativeformats.h"

#include <QByteArray>
#include <QList>
#include <QString>

#include <functional>

namespace mpml3d::formats {

/// One problem of a catalog: where it is in the gestures file (file, 1-based line and
/// column, message), how bad, and a stable code (the codes are listed in the language
/// reference's Diagnostics table):
///
/// | code | severity | what |
/// | catalog-format | error | the gestures file does not read (the reader's message) |
/// | catalog-duplicate-gesture | error | a gesture name used twice (ignoring case) |
/// | catalog-adverb-range | error | an adverb whose min is not below its max |
/// | catalog-adverb-default | error | an adverb default outside its range |
/// | catalog-adverb-scale | warning | adverb ranges of one gesture that differ 10x or more |
/// | catalog-sample-outside | error | a sample coordinate outside its adverb's range |
/// | catalog-sample-duplicate | error | two samples of a gesture at the same position |
/// | catalog-sample-close | warning | two samples closer than kCloseSamples (normalised) |
/// | catalog-missing-animation | error | an animation file that is missing or outside |
/// | catalog-animation-format | error | an animation file that does not read |
/// | catalog-model | error | the model file is missing or does not read |
/// | catalog-animation-joints | error | an animation channel of a joint the model lacks |
/// | catalog-phase-missing | error | a sample with fewer or more phases than the others |
/// | catalog-phase-order | error | the same phases as the others, in another order |
/// | catalog-phase-names | error | phases named differently from the others' |
/// | catalog-phase-flags | error | phase flags (performing, vital...) that differ |
/// | catalog-phase-boundaries | error | phase boundaries that do not pair up (a gap) |
///
/// A problem in an animation or model file is reported at the gestures file's attribute
/// that names the file; `related` then holds the place in that file. The phases of a
/// gesture's samples are compared with those of the sample most of the others align with
/// (the first of those on a tie): the sample that differs is the one reported.
struct CatalogIssue
{
    enum class Severity { Error, Warning };
    Severity severity = Severity::Error;
    QString code;
    FormatError at;
    QList<FormatError> related; ///< a second place: the first definition, the faulty line
};
using CatalogIssues = QList<CatalogIssue>;

/// Distances between samples are taken on the adverb axes normalised to their ranges
/// ((value - min) / (max - min), as the engine weighs them): closer than this is "nearly the
/// same position".
inline constexpr float kCloseSamples = 0.01f;
/// Adverb ranges of one gesture whose widths differ by this factor or more would let the
/// widest axis dominate distances without the normalisation: a warning.
inline constexpr float kAdverbScaleRatio = 10.0f;

/// Reads a file that the gestures file names (relative to it): true with its bytes, or
/// false with why in `why` (it does not exist, lies outside the catalog's folder, cannot be
/// read). `missing` tells a file that is not there from one that cannot be read.
using CatalogFileReader =
    std::function<bool(const QString &name, QByteArray &bytes, QString *why, bool *missing)>;

/// The reader of the files beside the gestures file at `catalogPath` (on disk, within its
/// folder as the readers require, at most as large as they read).
CatalogFileReader catalogFilesBeside(const QString &catalogPath);

/// Every problem of the gestures file `xml` (named `fileName` in the issues), by position
/// in the file; empty when the catalog loads and plays as it is. A file that does not read
/// gives one catalog-format issue. Animation and model files come from `read` (null: they
/// are not checked).
CatalogIssues checkCatalog(const QByteArray &xml, const QString &fileName,
                           const CatalogFileReader &read);
/// The same for the file at `path`, the files it names read beside it.
CatalogIssues checkCatalogFile(const QString &path);

/// Whether `xml`'s root element is <Gestures> (what tells a catalog from a script).
bool isCatalogXml(const QByteArray &xml);

} // namespace mpml3d::formats
