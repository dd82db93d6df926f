// Common parts of the native formats, and the model and mesh files.
#include "formats/nativeformats.h"

#include "formats/readfile.h"
#include "formats_p.h"
#include "xmlinput_p.h"

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSaveFile>
#include <QSet>

#include <cmath>
#include <unordered_map>

namespace mpml3d::formats {

using namespace detail;
using L1 = QLatin1StringView;

QString FormatError::toString() const
{
    if (line > 0)
        return QStringLiteral("%1:%2:%3: error: %4").arg(file).arg(line).arg(column).arg(message);
    return QStringLiteral("%1: error: %2").arg(file, message);
}

namespace detail {

QString nums(const float *v, int n)
{
    QString s;
    for (int i = 0; i < n; ++i) {
        if (i) s += u' ';
        s += num(v[i]);
    }
    return s;
}

void startDocument(QXmlStreamWriter &w)
{
    w.setAutoFormatting(true);
    w.setAutoFormattingIndent(4);
    w.writeStartDocument();
}

void writeRows(QXmlStreamWriter &w, int depth, size_t rows,
               const std::function<QString(size_t)> &row)
{
    if (rows == 0) return;
    const QString indent(4 * (depth + 1), u' ');
    QString text;
    for (size_t i = 0; i < rows; ++i) {
        text += u'\n';
        text += indent;
        text += row(i);
    }
    text += u'\n';
    text += QString(4 * depth, u' ');
    w.writeCharacters(text);
}

bool staysInside(const QDir &dir, const QString &name, QString *pointsTo)
{
    const QString absolute = QDir::cleanPath(dir.absoluteFilePath(name));
    QString target = absolute;
    if (const QFileInfo info(absolute); info.exists()) {
        target = info.canonicalFilePath();
    } else if (const QFileInfo parent(QFileInfo(absolute).absolutePath()); parent.exists()) {
        target = parent.canonicalFilePath() + u'/' + QFileInfo(absolute).fileName();
    }
    if (pointsTo) *pointsTo = target;
    QString root = dir.canonicalPath();
    if (root.isEmpty()) root = QDir::cleanPath(dir.absolutePath());
    return target.startsWith(root.endsWith(u'/') ? root : root + u'/');
}

namespace {
thread_local ReadRecorder *t_recorder = nullptr;
}

ReadRecorder::ReadRecorder() : m_outer(t_recorder)
{
    t_recorder = this;
}

ReadRecorder::~ReadRecorder()
{
    t_recorder = m_outer;
}

void ReadRecorder::note(const QString &path)
{
    if (!t_recorder) return;
    const QString absolute = QFileInfo(path).absoluteFilePath();
    for (ReadRecorder *r = t_recorder; r; r = r->m_outer)
        if (!r->m_files.contains(absolute)) r->m_files.append(absolute);
}

bool readFileBytes(const QString &path, QByteArray &out, FormatErrors &errors)
{
    ReadRecorder::note(path);
    FileRead r = readFileBounded(path, kMaxFileSize);
    if (r.status == FileRead::Status::TooLarge) {
        errors.append({path, 0, 0, tooLargeMessage(kMaxFileSize)});
        return false;
    }
    if (!r.ok()) {
        errors.append({path, 0, 0, QStringLiteral("cannot read the file: %1").arg(r.error)});
        return false;
    }
    out = std::move(r.bytes);
    return true;
}

bool readAnimationHead(const QString &path, QByteArray &out, FormatErrors &errors, bool &whole)
{
    whole = false;
    ReadRecorder::note(path);
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) {
        errors.append(
            {path, 0, 0, QStringLiteral("cannot read the file: %1").arg(f.errorString())});
        return false;
    }
    // In chunks, so that a pipe or an endless stream is read no further than the limit.
    constexpr qint64 kChunk = 16384;
    out.clear();
    qsizetype searchFrom = 0;
    for (;;) {
        const QByteArray chunk = f.read(kChunk);
        if (chunk.isEmpty()) {
            if (f.error() != QFileDevice::NoError) {
                errors.append(
                    {path, 0, 0, QStringLiteral("cannot read the file: %1").arg(f.errorString())});
                return false;
            }
            whole = true;
            return true;
        }
        out += chunk;
        if (out.size() > kMaxFileSize) {
            out.clear();
            errors.append({path, 0, 0, tooLargeMessage(kMaxFileSize)});
            return false;
        }
        const qsizetype channel = out.indexOf("<Channel", std::max<qsizetype>(0, searchFrom - 8));
        if (channel >= 0 && out.indexOf('>', channel) >= 0) return true;
        searchFrom = channel >= 0 ? channel + 8 : out.size();
    }
}

bool saveFileBytes(const QString &path, const QByteArray &bytes, FormatErrors &errors)
{
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit()) {
        errors.append(
            {path, 0, 0, QStringLiteral("cannot write the file: %1").arg(f.errorString())});
        return false;
    }
    return true;
}

namespace {

Place placeOf(const XmlInput &in, qint64 offset)
{
    Place p;
    in.place(offset, p.line, p.column);
    return p;
}

bool isUnit(const glm::quat &q)
{
    const float n = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
    return std::isfinite(n) && std::abs(n - 1.0f) <= 1e-3f;
}

} // namespace

// --- Model file --------------------------------------------------------------------------

bool parseModelImpl(const QByteArray &xml, const QString &fileName, anim::Model &out,
                    std::vector<MeshRef> &meshes, FormatErrors &errors)
{
    XmlInput in(xml, fileName, errors);
    out = {};
    meshes.clear();
    if (!in.readRoot(L1("Model")) || !in.allowAttributes({L1("version"), L1("name")}) ||
        !in.string(L1("name"), out.name, false))
        return false;
    const qint64 rootOffset = in.elementOffset();
    std::vector<anim::Joint> joints;
    std::unordered_map<std::string, int> jointIndex;
    bool seenJoints = false, seenMeshes = false;
    while (in.nextChild()) {
        if (in.name() == u"Joints") {
            if (seenJoints)
                return in.errorAtElement(QStringLiteral("a model has one <Joints> list"));
            if (!in.allowAttributes({})) return false;
            seenJoints = true;
            while (in.nextChild()) {
                if (in.name() != u"Joint") return in.unknownElement(L1("Joints"), "<Joint>");
                if (joints.size() >= 65536)
                    return in.errorAtElement(QStringLiteral("a model has at most 65536 joints"));
                if (!in.allowAttributes(
                        {L1("name"), L1("parent"), L1("offset"), L1("rotation"), L1("length")}))
                    return false;
                anim::Joint j;
                std::string parent;
                float rotation[4] = {1, 0, 0, 0};
                if (!in.string(L1("name"), j.name, true) ||
                    !in.string(L1("parent"), parent, false) ||
                    !in.vector(L1("offset"), &j.offset.x, 3, "x y z", false) ||
                    !in.vector(L1("rotation"), rotation, 4, "w x y z", false) ||
                    !in.number(L1("length"), j.length, false))
                    return false;
                j.rotation = glm::quat(rotation[0], rotation[1], rotation[2], rotation[3]);
                if (j.name.empty())
                    return in.errorAtAttribute(u"name", QStringLiteral("the joint name is empty"));
                if (!jointIndex.emplace(j.name, int(joints.size())).second)
                    return in.errorAtAttribute(
                        u"name", QStringLiteral("joint '%1' is defined twice; joint names "
                                                "must be unique")
                                     .arg(str(j.name)));
                if (in.has(L1("parent"))) {
                    const auto found = jointIndex.find(parent);
                    j.parent = found == jointIndex.end() || found->second == int(joints.size())
                                   ? -1
                                   : found->second;
                    if (j.parent < 0)
                        return in.errorAtAttribute(
                            u"parent", QStringLiteral("parent '%1' is not a joint listed above "
                                                      "'%2'; list every parent before its "
                                                      "children")
                                           .arg(str(parent), str(j.name)));
                }
                if (!isUnit(j.rotation))
                    return in.errorAtAttribute(
                        u"rotation", QStringLiteral("the rotation of joint '%1' is not a unit "
                                                    "quaternion (w x y z); normalize it")
                                         .arg(str(j.name)));
                if (j.length < 0)
                    return in.errorAtAttribute(u"length",
                                               QStringLiteral("the length must not be negative"));
                joints.push_back(std::move(j));
                if (!in.endEmpty()) return false;
            }
            if (in.failed()) return false;
        } else if (in.name() == u"Meshes") {
            if (seenMeshes)
                return in.errorAtElement(QStringLiteral("a model has one <Meshes> list"));
            if (!in.allowAttributes({})) return false;
            seenMeshes = true;
            while (in.nextChild()) {
                if (in.name() != u"Mesh") return in.unknownElement(L1("Meshes"), "<Mesh>");
                if (meshes.size() >= 10000)
                    return in.errorAtElement(QStringLiteral("a model has at most 10000 meshes"));
                if (!in.allowAttributes({L1("file"), L1("name"), L1("material"), L1("color")}))
                    return false;
                MeshRef ref;
                anim::Mesh m;
                std::string file;
                if (!in.string(L1("file"), file, true) || !in.string(L1("name"), m.name, false) ||
                    !in.string(L1("material"), m.material, false) ||
                    !in.vector(L1("color"), &m.color.r, 4, "r g b a", false))
                    return false;
                if (file.empty())
                    return in.errorAtAttribute(u"file", QStringLiteral("the mesh file name is "
                                                                       "empty"));
                ref.file = str(file);
                ref.hasName = in.has(L1("name"));
                ref.hasMaterial = in.has(L1("material"));
                ref.hasColor = in.has(L1("color"));
                ref.place = placeOf(in, in.elementOffset());
                ref.filePlace = placeOf(in, in.attributeOffset(u"file"));
                meshes.push_back(ref);
                out.meshes.push_back(std::move(m));
                if (!in.endEmpty()) return false;
            }
            if (in.failed()) return false;
        } else {
            return in.unknownElement(L1("Model"), "<Joints> and <Meshes>");
        }
    }
    if (!in.finish()) return false;
    out.skeleton = anim::Skeleton(std::move(joints));
    if (const std::string e = out.skeleton.validate(); !e.empty())
        return in.error(rootOffset, str(e));
    return true;
}

bool parseMeshImpl(const QByteArray &xml, const QString &fileName, anim::Mesh &out, int jointCount,
                   FormatErrors &errors, bool outline)
{
    XmlInput in(xml, fileName, errors);
    out = {};
    if (!in.readRoot(L1("Mesh")) ||
        !in.allowAttributes({L1("version"), L1("name"), L1("material"), L1("color")}) ||
        !in.string(L1("name"), out.name, false) ||
        !in.string(L1("material"), out.material, false) ||
        !in.vector(L1("color"), &out.color.r, 4, "r g b a", false))
        return false;
    const qint64 rootOffset = in.elementOffset();
    // Offsets of the elements and of each row, for the checks once everything is read.
    qint64 normalsAt = -1, uvsAt = -1, skinAt = -1;
    std::vector<qint64> skinRows, triangleRows;
    QSet<QString> seen;
    // Reads rows of `arity` numbers; `onToken(row, column, token, offset)`.
    auto rows = [&](int arity, const char *layout, auto &&onToken,
                    std::vector<qint64> *rowOffsets) {
        if (outline) return in.skipElement();
        const QString element = in.name().toString();
        qint64 lastRow = in.elementOffset();
        qsizetype count = 0;
        const bool ok = in.readTokens(
            [&](qsizetype i, std::string_view t, qint64 at) {
                if (i % arity == 0) {
                    lastRow = at;
                    if (rowOffsets) rowOffsets->push_back(at);
                }
                return onToken(size_t(i / arity), int(i % arity), t, at);
            },
            count);
        if (!ok) return false;
        if (count % arity != 0)
            return in.error(lastRow, QStringLiteral("<%1> holds %2 numbers, not a multiple of "
                                                    "%3; each row is '%4'")
                                         .arg(element)
                                         .arg(count)
                                         .arg(arity)
                                         .arg(QLatin1StringView(layout)));
        return true;
    };
    auto vec3Rows = [&](std::vector<glm::vec3> &v, const char *what) {
        return rows(
            3, "x y z",
            [&](size_t r, int c, std::string_view t, qint64 at) {
                if (c == 0) v.emplace_back(0.0f);
                return in.toFloat(t, at, v[r][c], what);
            },
            nullptr);
    };
    while (in.nextChild()) {
        const QString element = in.name().toString();
        if (seen.contains(element))
            return in.errorAtElement(
                QStringLiteral("<%1> appears twice; a mesh has one").arg(element));
        seen.insert(element);
        if (element == u"Positions") {
            if (!in.allowAttributes({}) || !vec3Rows(out.positions, "a position coordinate"))
                return false;
        } else if (element == u"Normals") {
            normalsAt = in.elementOffset();
            if (!in.allowAttributes({}) || !vec3Rows(out.normals, "a normal coordinate"))
                return false;
        } else if (element == u"TexCoords") {
            uvsAt = in.elementOffset();
            if (!in.allowAttributes({}) || !rows(
                                               2, "u v",
                                               [&](size_t r, int c, std::string_view t, qint64 at) {
                                                   if (c == 0) out.uvs.emplace_back(0.0f);
                                                   return in.toFloat(t, at, out.uvs[r][c],
                                                                     "a texture coordinate");
                                               },
                                               nullptr))
                return false;
        } else if (element == u"Skin") {
            skinAt = in.elementOffset();
            if (!in.allowAttributes({}) ||
                !rows(
                    8, "j0 j1 j2 j3 w0 w1 w2 w3",
                    [&](size_t r, int c, std::string_view t, qint64 at) {
                        if (c == 0) {
                            out.joints.push_back({0, 0, 0, 0});
                            out.weights.emplace_back(0.0f);
                        }
                        if (c < 4) {
                            std::uint32_t j = 0;
                            if (!in.toIndex(t, at, j, "a joint index")) return false;
                            if (j > 65535)
                                return in.error(at, QStringLiteral("joint index %1 is out of "
                                                                   "range (at most 65535)")
                                                        .arg(j));
                            out.joints[r][size_t(c)] = std::uint16_t(j);
                            return true;
                        }
                        float &w = out.weights[r][c - 4];
                        if (!in.toFloat(t, at, w, "a skin weight")) return false;
                        if (w < 0)
                            return in.error(at, QStringLiteral("skin weights must not be "
                                                               "negative"));
                        return true;
                    },
                    &skinRows))
                return false;
        } else if (element == u"Triangles") {
            if (!in.allowAttributes({}) || !rows(
                                               3, "a b c",
                                               [&](size_t, int, std::string_view t, qint64 at) {
                                                   std::uint32_t i = 0;
                                                   if (!in.toIndex(t, at, i, "a vertex index"))
                                                       return false;
                                                   out.indices.push_back(i);
                                                   return true;
                                               },
                                               &triangleRows))
                return false;
        } else if (element == u"MorphTargets") {
            if (!in.allowAttributes({})) return false;
            while (in.nextChild()) {
                if (in.name() != u"MorphTarget")
                    return in.unknownElement(L1("MorphTargets"), "<MorphTarget>");
                if (out.morphs.size() >= 10000)
                    return in.errorAtElement(QStringLiteral("a mesh has at most 10000 morph "
                                                            "targets"));
                anim::MorphTarget m;
                bool normals = false;
                if (!in.allowAttributes({L1("name"), L1("normals")}) ||
                    !in.string(L1("name"), m.name, true) || !in.boolean(L1("normals"), normals))
                    return false;
                const int arity = normals ? 7 : 4;
                std::vector<qint64> vertexRows;
                if (!rows(
                        arity, normals ? "vertex dx dy dz nx ny nz" : "vertex dx dy dz",
                        [&](size_t r, int c, std::string_view t, qint64 at) {
                            if (c == 0) {
                                std::uint32_t v = 0;
                                if (!in.toIndex(t, at, v, "a vertex index")) return false;
                                m.vertices.push_back(v);
                                m.positionDeltas.emplace_back(0.0f);
                                if (normals) m.normalDeltas.emplace_back(0.0f);
                                return true;
                            }
                            float &f =
                                c < 4 ? m.positionDeltas[r][c - 1] : m.normalDeltas[r][c - 4];
                            return in.toFloat(t, at, f, "a morph delta");
                        },
                        &vertexRows))
                    return false;
                for (size_t k = 0; k < m.vertices.size(); ++k)
                    if (m.vertices[k] >= out.positions.size())
                        return in.error(vertexRows[k],
                                        QStringLiteral("morph target '%1' moves vertex %2, but "
                                                       "the mesh has %3 positions (list "
                                                       "<Positions> first)")
                                            .arg(str(m.name))
                                            .arg(m.vertices[k])
                                            .arg(out.positions.size()));
                out.morphs.push_back(std::move(m));
            }
            if (in.failed()) return false;
        } else {
            return in.unknownElement(L1("Mesh"), "<Positions>, <Normals>, <TexCoords>, <Skin>, "
                                                 "<Triangles> and <MorphTargets>");
        }
    }
    if (!in.finish()) return false;
    if (outline) return true;
    const size_t n = out.positions.size();
    if (out.normals.size() != n)
        return in.error(normalsAt >= 0 ? normalsAt : rootOffset,
                        QStringLiteral("<Normals> has %1 rows for %2 positions; give one normal "
                                       "per position")
                            .arg(out.normals.size())
                            .arg(n));
    if (!out.uvs.empty() && out.uvs.size() != n)
        return in.error(uvsAt, QStringLiteral("<TexCoords> has %1 rows for %2 positions; give "
                                              "one per position or leave it out")
                                   .arg(out.uvs.size())
                                   .arg(n));
    if (out.joints.size() != n)
        return in.error(skinAt >= 0 ? skinAt : rootOffset,
                        QStringLiteral("<Skin> has %1 rows for %2 positions; every vertex needs "
                                       "its joints and weights")
                            .arg(out.joints.size())
                            .arg(n));
    for (size_t v = 0; v < n; ++v) {
        const glm::vec4 &w = out.weights[v];
        const float sum = w.x + w.y + w.z + w.w;
        if (std::abs(sum - 1.0f) > 1e-3f)
            return in.error(skinRows[v], QStringLiteral("the weights of vertex %1 sum to %2; "
                                                        "they must sum to 1")
                                             .arg(v)
                                             .arg(double(sum)));
        for (int k = 0; k < 4; ++k)
            if (jointCount >= 0 && w[k] > 0 && out.joints[v][size_t(k)] >= jointCount)
                return in.error(skinRows[v],
                                QStringLiteral("vertex %1 is skinned to joint %2, but the "
                                               "model has %3 joints")
                                    .arg(v)
                                    .arg(out.joints[v][size_t(k)])
                                    .arg(jointCount));
    }
    for (size_t k = 0; k < out.indices.size(); ++k)
        if (out.indices[k] >= n)
            return in.error(triangleRows[k / 3],
                            QStringLiteral("triangle index %1 is out of range: the mesh has %2 "
                                           "positions")
                                .arg(out.indices[k])
                                .arg(n));
    if (const std::string e = out.validate(jointCount >= 0 ? jointCount : 65536); !e.empty())
        return in.error(rootOffset, str(e));
    return true;
}

} // namespace detail

bool parseMesh(const QByteArray &xml, const QString &fileName, anim::Mesh &out,
               FormatErrors &errors)
{
    return parseMeshImpl(xml, fileName, out, -1, errors, false);
}

bool parseModel(const QByteArray &xml, const QString &fileName, anim::Model &out,
                QStringList &meshFiles, FormatErrors &errors)
{
    std::vector<MeshRef> refs;
    meshFiles.clear();
    if (!parseModelImpl(xml, fileName, out, refs, errors)) return false;
    for (const MeshRef &r : refs)
        meshFiles << r.file;
    return true;
}

QByteArray serializeMesh(const anim::Mesh &mesh)
{
    QByteArray out;
    QXmlStreamWriter w(&out);
    startDocument(w);
    w.writeStartElement(QStringLiteral("Mesh"));
    w.writeAttribute(QStringLiteral("version"), QStringLiteral("1"));
    w.writeAttribute(QStringLiteral("name"), str(mesh.name));
    w.writeAttribute(QStringLiteral("material"), str(mesh.material));
    w.writeAttribute(QStringLiteral("color"), nums(&mesh.color.r, 4));
    auto vec3s = [&w](const QString &element, const std::vector<glm::vec3> &v) {
        w.writeStartElement(element);
        writeRows(w, 1, v.size(), [&v](size_t i) { return nums(&v[i].x, 3); });
        w.writeEndElement();
    };
    vec3s(QStringLiteral("Positions"), mesh.positions);
    vec3s(QStringLiteral("Normals"), mesh.normals);
    if (!mesh.uvs.empty()) {
        w.writeStartElement(QStringLiteral("TexCoords"));
        writeRows(w, 1, mesh.uvs.size(), [&mesh](size_t i) { return nums(&mesh.uvs[i].x, 2); });
        w.writeEndElement();
    }
    w.writeStartElement(QStringLiteral("Skin"));
    writeRows(w, 1, std::min(mesh.joints.size(), mesh.weights.size()), [&mesh](size_t i) {
        const auto &j = mesh.joints[i];
        return QStringLiteral("%1 %2 %3 %4 ").arg(j[0]).arg(j[1]).arg(j[2]).arg(j[3]) +
               nums(&mesh.weights[i].x, 4);
    });
    w.writeEndElement();
    w.writeStartElement(QStringLiteral("Triangles"));
    writeRows(w, 1, mesh.indices.size() / 3, [&mesh](size_t i) {
        return QStringLiteral("%1 %2 %3")
            .arg(mesh.indices[3 * i])
            .arg(mesh.indices[3 * i + 1])
            .arg(mesh.indices[3 * i + 2]);
    });
    w.writeEndElement();
    if (!mesh.morphs.empty()) {
        w.writeStartElement(QStringLiteral("MorphTargets"));
        for (const anim::MorphTarget &m : mesh.morphs) {
            w.writeStartElement(QStringLiteral("MorphTarget"));
            w.writeAttribute(QStringLiteral("name"), str(m.name));
            const bool normals = !m.normalDeltas.empty();
            if (normals) w.writeAttribute(QStringLiteral("normals"), QStringLiteral("true"));
            const size_t rows = std::min(m.vertices.size(), m.positionDeltas.size());
            writeRows(w, 2, rows, [&m, normals](size_t i) {
                QString s = QString::number(m.vertices[i]) + u' ' + nums(&m.positionDeltas[i].x, 3);
                if (normals && i < m.normalDeltas.size()) s += u' ' + nums(&m.normalDeltas[i].x, 3);
                return s;
            });
            w.writeEndElement();
        }
        w.writeEndElement();
    }
    w.writeEndElement();
    w.writeEndDocument();
    return out;
}

QByteArray serializeModel(const anim::Model &model, const QStringList &meshFiles)
{
    QByteArray out;
    QXmlStreamWriter w(&out);
    startDocument(w);
    w.writeStartElement(QStringLiteral("Model"));
    w.writeAttribute(QStringLiteral("version"), QStringLiteral("1"));
    w.writeAttribute(QStringLiteral("name"), str(model.name));
    w.writeStartElement(QStringLiteral("Joints"));
    for (const anim::Joint &j : model.skeleton.joints()) {
        w.writeEmptyElement(QStringLiteral("Joint"));
        w.writeAttribute(QStringLiteral("name"), str(j.name));
        if (j.parent >= 0 && j.parent < model.skeleton.size())
            w.writeAttribute(QStringLiteral("parent"), str(model.skeleton[j.parent].name));
        w.writeAttribute(QStringLiteral("offset"), nums(&j.offset.x, 3));
        const float q[4] = {j.rotation.w, j.rotation.x, j.rotation.y, j.rotation.z};
        w.writeAttribute(QStringLiteral("rotation"), nums(q, 4));
        w.writeAttribute(QStringLiteral("length"), num(j.length));
    }
    w.writeEndElement();
    w.writeStartElement(QStringLiteral("Meshes"));
    for (size_t i = 0; i < model.meshes.size(); ++i) {
        const anim::Mesh &m = model.meshes[i];
        w.writeEmptyElement(QStringLiteral("Mesh"));
        w.writeAttribute(QStringLiteral("file"),
                         qsizetype(i) < meshFiles.size() ? meshFiles[qsizetype(i)] : QString());
        w.writeAttribute(QStringLiteral("name"), str(m.name));
        w.writeAttribute(QStringLiteral("material"), str(m.material));
        w.writeAttribute(QStringLiteral("color"), nums(&m.color.r, 4));
    }
    w.writeEndElement();
    w.writeEndElement();
    w.writeEndDocument();
    return out;
}

namespace detail {

bool readMeshFiles(const QString &modelPath, const std::vector<MeshRef> &refs, int jointCount,
                   std::vector<anim::Mesh> &meshes, FormatErrors &errors, bool outline)
{
    const QDir dir = QFileInfo(modelPath).dir();
    bool ok = true;
    for (size_t i = 0; i < refs.size() && i < meshes.size(); ++i) {
        const MeshRef &r = refs[i];
        // Opened as checked: with `..` resolved.
        const QString meshPath = QDir::cleanPath(dir.filePath(r.file));
        if (QString target; !staysInside(dir, r.file, &target)) {
            errors.append({modelPath, r.filePlace.line, r.filePlace.column,
                           QStringLiteral("mesh file '%1' points to %2, outside the model's "
                                          "folder; the files a character names stay in its "
                                          "folder (or below), and nothing outside is opened")
                               .arg(r.file, target)});
            ok = false;
            continue;
        }
        if (jointCount < -1) continue; // the folder rule only
        if (!QFileInfo(meshPath).isFile()) {
            errors.append({modelPath, r.filePlace.line, r.filePlace.column,
                           QStringLiteral("mesh file '%1' does not exist; mesh files are named "
                                          "relative to the model file")
                               .arg(r.file)});
            ok = false;
            continue;
        }
        QByteArray meshXml;
        anim::Mesh mesh;
        if (!readFileBytes(meshPath, meshXml, errors) ||
            !parseMeshImpl(meshXml, meshPath, mesh, jointCount, errors, outline)) {
            ok = false;
            continue;
        }
        anim::Mesh &entry = meshes[i];
        if (r.hasName) mesh.name = entry.name;
        if (r.hasMaterial) mesh.material = entry.material;
        if (r.hasColor) mesh.color = entry.color;
        entry = std::move(mesh);
    }
    return ok;
}

} // namespace detail

namespace {

/// `meshes`: none opened (the folder rule checked), their outlines or all of them.
enum class Meshes { None, Outline, Whole };

bool readModelImpl(const QString &path, anim::Model &out, std::vector<MeshRef> &refs,
                   FormatErrors &errors, Meshes meshes)
{
    QByteArray xml;
    if (!readFileBytes(path, xml, errors)) return false;
    if (!parseModelImpl(xml, path, out, refs, errors)) return false;
    return readMeshFiles(path, refs, meshes == Meshes::None ? -2 : out.skeleton.size(), out.meshes,
                         errors, meshes == Meshes::Outline);
}

} // namespace

bool readModel(const QString &path, anim::Model &out, FormatErrors &errors)
{
    std::vector<MeshRef> refs;
    return readModelImpl(path, out, refs, errors, Meshes::Whole);
}

namespace detail {

bool readModelOutline(const QString &path, anim::Model &out, FormatErrors &errors)
{
    std::vector<MeshRef> refs;
    return readModelImpl(path, out, refs, errors, Meshes::None);
}

bool readModelAndMeshOutlines(const QString &path, anim::Model &out, std::vector<MeshRef> &refs,
                              FormatErrors &errors)
{
    return readModelImpl(path, out, refs, errors, Meshes::Outline);
}

} // namespace detail

QStringList meshFileNames(const QString &modelPath, const anim::Model &model)
{
    QString base = QFileInfo(modelPath).fileName();
    if (base.endsWith(QStringLiteral(".model.xml"), Qt::CaseInsensitive))
        base.chop(10);
    else if (base.endsWith(QStringLiteral(".xml"), Qt::CaseInsensitive))
        base.chop(4);
    QStringList names;
    QSet<QString> used;
    for (size_t i = 0; i < model.meshes.size(); ++i) {
        QString stem = safeFileStem(str(model.meshes[i].name));
        if (stem.isEmpty()) stem = QStringLiteral("mesh%1").arg(i);
        QString name = QStringLiteral("%1.%2.mesh.xml").arg(base, stem);
        for (int k = 2; used.contains(name.toLower()); ++k)
            name = QStringLiteral("%1.%2-%3.mesh.xml").arg(base, stem).arg(k);
        used.insert(name.toLower());
        names << name;
    }
    return names;
}

QString safeFileStem(const QString &name)
{
    QString s;
    for (QChar c : name) {
        const bool ok = (c >= u'a' && c <= u'z') || (c >= u'A' && c <= u'Z') ||
                        (c >= u'0' && c <= u'9') || c == u'-' || c == u'_' || c == u'.';
        s += ok ? c : u'_';
    }
    while (s.startsWith(u'.'))
        s.remove(0, 1);
    return s.left(100);
}

bool writeModel(const QString &path, const anim::Model &model, FormatErrors &errors)
{
    const QStringList files = meshFileNames(path, model);
    const QDir dir = QFileInfo(path).dir();
    for (size_t i = 0; i < model.meshes.size(); ++i)
        if (!saveFileBytes(dir.filePath(files[qsizetype(i)]), serializeMesh(model.meshes[i]),
                           errors))
            return false;
    return saveFileBytes(path, serializeModel(model, files), errors);
}

} // namespace mpml3d::formats
