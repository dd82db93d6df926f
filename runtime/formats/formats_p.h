#pragma once

// Private to the formats library: what the parsers know about places in a file beyond the
// public API, and the helpers the writers share.

#include "formats/nativeformats.h"

#include <QDir>
#include <QStringList>
#include <QXmlStreamWriter>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

namespace mpml3d::formats::detail {

struct Place
{
    int line = 0, column = 0;
};

/// A <Mesh> entry of a model file: which attributes it sets (they override the mesh file's).
struct MeshRef
{
    QString file;
    bool hasName = false, hasMaterial = false, hasColor = false;
    Place place, filePlace;
};

struct AnimationPlaces
{
    Place root;
    std::vector<Place> rotations, translations; ///< the <Channel> elements, by track
    std::vector<Place> phases;                  ///< the <Phase> elements
};

struct CatalogPlaces
{
    Place root, secondary, model;
    std::vector<Place> gestures;
    std::vector<std::vector<Place>> samples; ///< the animation attribute of each sample
    std::vector<Place> gestureNames;         ///< the name attribute of each gesture
    /// Of each gesture's adverbs: the element, its max and its default attribute.
    std::vector<std::vector<Place>> adverbs, adverbMax, adverbDefault;
    /// Of each gesture's samples: the element, and the position attribute (the element's
    /// place when it has none).
    std::vector<std::vector<Place>> sampleElements, positions;
    /// Set by the caller: what the catalog checker reports with codes of its own (a gesture
    /// name used twice, an adverb range or default that does not hold, a sample outside the
    /// range or at another's position) is read without a complaint.
    bool lenient = false;
};

bool parseModelImpl(const QByteArray &xml, const QString &fileName, anim::Model &out,
                    std::vector<MeshRef> &meshes, FormatErrors &errors);
/// `jointCount` < 0: skin joints are only checked against the 16-bit range. `outline`: the
/// elements and attributes are read and checked, the numbers skipped unread: the mesh gets
/// its name, material, color and the names of its morph targets (without deltas).
bool parseMeshImpl(const QByteArray &xml, const QString &fileName, anim::Mesh &out, int jointCount,
                   FormatErrors &errors, bool outline);
/// `headOnly`: stops at the first <Channel> (the name, duration and phases are read, the
/// tracks stay empty); `xml` may then end anywhere after that element's start tag.
bool parseAnimationImpl(const QByteArray &xml, const QString &fileName, anim::Clip &out,
                        AnimationPlaces *places, FormatErrors &errors, bool headOnly = false);
bool parseCatalogImpl(const QByteArray &xml, const QString &fileName, anim::GestureCatalog &out,
                      CatalogPlaces *places, FormatErrors &errors);

/// Checks a BVH file as assimp's reader would read it, before assimp does: the keywords in
/// their places, joints nested at most 256 deep (assimp recurses per joint), channel names,
/// finite numbers of at most 1e7 in magnitude, a whole number of frames from 1 (at most 10
/// million keys over all joints), a frame time above 0 and at least as many motion values
/// as the frames and channels call for. The first problem goes to `errors` with line and
/// column; values after the announced frames (which assimp leaves out) are a warning.
bool checkBvh(const QByteArray &data, const QString &path, FormatErrors &errors,
              QStringList *warnings = nullptr);

/// Whether `name`, relative to the folder `dir`, lies in `dir` or below it, symlinks
/// followed as far as the path exists; `pointsTo` receives where it leads (absolute). The
/// files a character names (meshes, model, animations) must, and nothing outside is
/// opened.
bool staysInside(const QDir &dir, const QString &name, QString *pointsTo = nullptr);

/// Reads a model file as readModel does, without its meshes: the skeleton, and each mesh
/// entry's name, material and color; the folder rule is checked for every mesh file, none
/// is opened.
bool readModelOutline(const QString &path, anim::Model &out, FormatErrors &errors);
/// Reads a model file and the outline of each mesh file it names (parseMeshImpl's
/// `outline`); `refs` receives the model's mesh entries, for readMeshFiles.
bool readModelAndMeshOutlines(const QString &path, anim::Model &out, std::vector<MeshRef> &refs,
                              FormatErrors &errors);
/// Reads the mesh files of the entries `refs` of the model file `modelPath` into `meshes`
/// (one per entry, holding the model's name, material and color, which the entry's
/// attributes keep), skin joints checked against `jointCount` (-1: the 16-bit range; -2:
/// only the folder rule is checked and no file opened). Every broken mesh is reported.
bool readMeshFiles(const QString &modelPath, const std::vector<MeshRef> &refs, int jointCount,
                   std::vector<anim::Mesh> &meshes, FormatErrors &errors, bool outline);

/// Reads a whole file (at most kMaxFileSize bytes).
bool readFileBytes(const QString &path, QByteArray &out, FormatErrors &errors);
/// Reads the beginning of an animation file: up to the end of the first "<Channel" tag in
/// its text (the whole file when there is none; `whole` tells which), at most kMaxFileSize
/// bytes. The text found may be inside a comment: a parse of the head that runs out of
/// text must read the whole file.
bool readAnimationHead(const QString &path, QByteArray &out, FormatErrors &errors, bool &whole);

/// While one lives on a thread, every file the readers open on that thread (readFileBytes,
/// readAnimationHead) is added to it, once: the files a load depended on, which the
/// resource cache checks for changes. Recorders nest; each sees the files read in its time.
class ReadRecorder
{
public:
    ReadRecorder();
    ~ReadRecorder();
    ReadRecorder(const ReadRecorder &) = delete;
    ReadRecorder &operator=(const ReadRecorder &) = delete;

    /// Absolute paths, in the order first read.
    const QStringList &files() const { return m_files; }
    /// Adds `path` to every recorder alive on this thread (nothing when there is none).
    static void note(const QString &path);

private:
    QStringList m_files;
    ReadRecorder *m_outer;
};
/// Writes a whole file atomically.
bool saveFileBytes(const QString &path, const QByteArray &bytes, FormatErrors &errors);

/// Text that reads back (toFloat) as exactly `v`: 9 significant digits; "-0" keeps its sign,
/// which QString::number drops.
inline QString num(float v)
{
    if (v == 0 && std::signbit(v)) return QStringLiteral("-0");
    return QString::number(double(v), 'g', 9);
}
QString nums(const float *v, int n);
inline QString str(const std::string &s)
{
    return QString::fromStdString(s);
}

/// Writes the bulk text of the element just started at nesting `depth` (the root is 0): one
/// row per line, indented one level deeper than the element, and the indentation of its end
/// tag. Writes nothing when there are no rows (the element is then written as <X/>).
void writeRows(QXmlStreamWriter &w, int depth, size_t rows,
               const std::function<QString(size_t)> &row);
/// Starts a document with the writer's formatting (4 spaces).
void startDocument(QXmlStreamWriter &w);

} // namespace mpml3d::formats::detail
