#include "formats/importer.h"
#include "formats_p.h"
#include "formats/readfile.h"

#include <assimp/DefaultIOSystem.h>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <QDir>
#include <QFile>
#include <QFileInfo>
#include <QSet>

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace mpml3d::formats {

namespace {

struct Node
{
    const aiNode *node = nullptr;
    int parent = -1;          ///< index into the node list
    int joint = -1;           ///< joint index, -1 when the node is not a joint
    aiMatrix4x4 global;       ///< rest transform in scene space, scale included
    glm::vec3 translation{0}; ///< decomposed local rest transform
    glm::quat rotation{1, 0, 0, 0};
    glm::vec3 scale{1};
    glm::vec3 accumulatedScale{1}; ///< product of the scales from the root down to this node
    bool needed = false;
};

glm::vec3 toGlm(const aiVector3D &v)
{
    return {v.x, v.y, v.z};
}
glm::quat toGlm(const aiQuaternion &q)
{
    return {q.w, q.x, q.y, q.z};
}

bool finite(const glm::vec3 &v)
{
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

QString fromAi(const aiString &s)
{
    return QString::fromUtf8(s.C_Str(), int(s.length));
}

/// A name usable in the native files: no control characters.
std::string cleanName(const aiString &s)
{
    std::string n(s.C_Str(), s.length);
    for (char &c : n)
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '_';
    return n;
}

/// `name`, or `name_2`, `name_3`... when taken.
std::string unique(std::string name, std::unordered_set<std::string> &used)
{
    if (used.insert(name).second) return name;
    for (int k = 2;; ++k)
        if (std::string n = name + "_" + std::to_string(k); used.insert(n).second) return n;
}

/// assimp's OFF reader trusts the counts of the header and allocates for them; refuse counts
/// that the file cannot hold before assimp sees them.
bool checkOffHeader(const QString &path, FormatErrors &errors)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) return true; // assimp reports it
    const qint64 size = f.size();
    const QList<QByteArray> lines = f.read(4096).split('\n');
    QList<QByteArray> tokens;
    for (const QByteArray &l : lines) {
        const QByteArray t = l.trimmed();
        if (t.startsWith('#')) continue;
        tokens += t.simplified().split(' ');
        if (tokens.size() >= 4) break;
    }
    if (tokens.isEmpty() || !tokens[0].endsWith("OFF")) return true;
    for (qsizetype i = 1; i < std::min<qsizetype>(tokens.size(), 3); ++i) {
        bool ok = false;
        const qulonglong n = tokens[i].toULongLong(&ok);
        if (ok && n > qulonglong(size / 2)) {
            errors.append({path, 0, 0,
                           QStringLiteral("the OFF header announces %1 %2, more than a file of "
                                          "%3 bytes can hold; the file is damaged")
                               .arg(n)
                               .arg(i == 1 ? "vertices" : "faces")
                               .arg(size)});
            return false;
        }
    }
    return true;
}

/// A BVH file (by its suffix or its first word, as assimp recognizes it) passes
/// detail::checkBvh(); other files pass untouched.
bool checkBvhFile(const QString &path, FormatErrors &errors, QStringList &warnings)
{
    const bool bySuffix =
        QFileInfo(path).suffix().compare(QStringLiteral("bvh"), Qt::CaseInsensitive) == 0;
    if (!bySuffix) {
        QFile f(path);
        if (!f.open(QIODevice::ReadOnly)) return true; // assimp reports it
        if (!f.read(64).trimmed().startsWith("HIERARCHY")) return true;
    }
    QByteArray data;
    if (!detail::readFileBytes(path, data, errors)) return false;
    return detail::checkBvh(data, path, errors, &warnings);
}
/// Files larger than this are not imported.
constexpr qint64 kMaxImportBytes = qint64(1) << 30;

/// assimp opens the file and the files it names (glTF buffers, OBJ materials, textures)
/// itself and trusts their sizes: each must be a regular file (after symlinks) of at most
/// kMaxImportBytes, so that a device, a FIFO or a symlink to one is refused rather than read
/// until memory runs out.
class BoundedIOSystem : public Assimp::DefaultIOSystem
{
public:
    Assimp::IOStream *Open(const char *file, const char *mode = "rb") override
    {
        const QFileInfo info(QFile::decodeName(file));
        if (!info.isFile() || info.size() > kMaxImportBytes) return nullptr;
        return DefaultIOSystem::Open(file, mode);
    }
};

class SceneImport
{
public:
    SceneImport(const aiScene &scene, const QString &path, const ImportOptions &options,
                ImportResult &out, FormatErrors &errors)
        : m_scene(scene), m_path(path), m_options(options), m_out(out), m_errors(errors)
    {
    }

    bool run();

private:
    bool collectNodes();
    void selectJoints();
    bool buildSkeleton();
    void importMeshes();
    void importMesh(const aiMesh &mesh, int nodeIndex, std::unordered_set<std::string> &names);
    void importAnimations();
    int nodeByName(const aiString &name) const;
    bool error(const QString &message)
    {
        m_errors.append({m_path, 0, 0, message});
        return false;
    }
    void warn(const QString &message) { m_out.warnings << message; }
    bool isSkeletonDisplayMesh(const aiMesh &mesh) const;

    const aiScene &m_scene;
    QString m_path;
    ImportOptions m_options;
    ImportResult &m_out;
    FormatErrors &m_errors;
    std::vector<Node> m_nodes; ///< depth first, parents before children
    std::unordered_map<std::string, int> m_byName;
    std::vector<int> m_jointNode; ///< node of each joint
    bool m_bvh = false;
};

int SceneImport::nodeByName(const aiString &name) const
{
    const auto it = m_byName.find(std::string(name.C_Str(), name.length));
    return it == m_byName.end() ? -1 : it->second;
}

bool SceneImport::isSkeletonDisplayMesh(const aiMesh &mesh) const
{
    // assimp builds a stick figure ("SkeletonMaterial") for formats without meshes (BVH).
    if (mesh.mMaterialIndex >= m_scene.mNumMaterials) return false;
    aiString name;
    return m_scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS &&
           std::string(name.C_Str()) == "SkeletonMaterial";
}

bool SceneImport::collectNodes()
{
    // Iterative depth first walk; a node met twice (a cycle) is refused.
    std::vector<std::pair<const aiNode *, int>> stack{{m_scene.mRootNode, -1}};
    std::unordered_set<const aiNode *> seen;
    while (!stack.empty()) {
        const auto [node, parent] = stack.back();
        stack.pop_back();
        if (!node) continue;
        if (!seen.insert(node).second) return error(QStringLiteral("the node tree has a cycle"));
        if (m_nodes.size() >= 1'000'000)
            return error(QStringLiteral("the scene has too many nodes"));
        Node n;
        n.node = node;
        n.parent = parent;
        n.global = parent < 0 ? node->mTransformation
                              : m_nodes[size_t(parent)].global * node->mTransformation;
        aiVector3D s, t;
        aiQuaternion q;
        node->mTransformation.Decompose(s, q, t);
        n.translation = toGlm(t);
        n.rotation = glm::normalize(toGlm(q));
        n.scale = toGlm(s);
        if (!finite(n.translation) || !finite(n.scale) || !std::isfinite(n.rotation.w))
            return error(QStringLiteral("node '%1' has a transform that is not finite")
                             .arg(fromAi(node->mName)));
        const glm::vec3 parentScale =
            parent < 0 ? glm::vec3(m_options.scale) : m_nodes[size_t(parent)].accumulatedScale;
        n.accumulatedScale = parentScale * n.scale;
        const int index = int(m_nodes.size());
        m_nodes.push_back(n);
        m_byName.emplace(std::string(node->mName.C_Str(), node->mName.length), index);
        for (unsigned i = node->mNumChildren; i-- > 0;)
            stack.emplace_back(node->mChildren[i], index);
    }
    return true;
}

void SceneImport::selectJoints()
{
    auto mark = [this](int n) {
        if (n >= 0) m_nodes[size_t(n)].needed = true;
    };
    for (unsigned a = 0; a < m_scene.mNumAnimations; ++a) {
        const aiAnimation *anim = m_scene.mAnimations[a];
        for (unsigned c = 0; c < anim->mNumChannels; ++c)
            mark(nodeByName(anim->mChannels[c]->mNodeName));
    }
    for (size_t n = 0; n < m_nodes.size(); ++n) {
        const aiNode *node = m_nodes[n].node;
        for (unsigned k = 0; k < node->mNumMeshes; ++k) {
            if (node->mMeshes[k] >= m_scene.mNumMeshes) continue;
            const aiMesh &mesh = *m_scene.mMeshes[node->mMeshes[k]];
            if (isSkeletonDisplayMesh(mesh)) continue;
            if (mesh.mNumBones == 0) {
                m_nodes[n].needed = true;
                continue;
            }
            std::vector<float> sum(mesh.mNumVertices, 0.0f);
            for (unsigned b = 0; b < mesh.mNumBones; ++b) {
                const aiBone *bone = mesh.mBones[b];
                const int boneNode = nodeByName(bone->mName);
                if (boneNode < 0) continue; // its weights are left out, see importMesh()
                mark(boneNode);
                for (unsigned w = 0; w < bone->mNumWeights; ++w) {
                    const aiVertexWeight &vw = bone->mWeights[w];
                    if (vw.mVertexId < mesh.mNumVertices && vw.mWeight > 0 &&
                        std::isfinite(vw.mWeight))
                        sum[vw.mVertexId] += vw.mWeight;
                }
            }
            if (std::any_of(sum.begin(), sum.end(), [](float s) { return !(s > 0); }))
                m_nodes[n].needed = true; // unweighted vertices follow the mesh's node
        }
    }
    for (size_t n = m_nodes.size(); n-- > 1;)
        if (m_nodes[n].needed && m_nodes[n].parent >= 0)
            m_nodes[size_t(m_nodes[n].parent)].needed = true;
    if (!m_nodes.empty()) m_nodes[0].needed = true;
}

bool SceneImport::buildSkeleton()
{
    std::vector<anim::Joint> joints;
    std::unordered_set<std::string> used;
    bool nonUniform = false, mirrored = false;
    for (size_t n = 0; n < m_nodes.size(); ++n) {
        Node &node = m_nodes[n];
        if (!node.needed) continue;
        if (joints.size() >= 65535)
            return error(QStringLiteral("the skeleton has more than 65535 joints"));
        anim::Joint j;
        const std::string original = cleanName(node.node->mName);
        j.name =
            unique(original.empty() ? "joint" + std::to_string(joints.size()) : original, used);
        if (j.name != original)
            warn(QStringLiteral("node '%1' is called '%2' in the skeleton (names must be unique "
                                "and not empty)")
                     .arg(QString::fromStdString(original), QString::fromStdString(j.name)));
        const glm::vec3 parentScale = node.parent < 0
                                          ? glm::vec3(m_options.scale)
                                          : m_nodes[size_t(node.parent)].accumulatedScale;
        j.parent = node.parent < 0 ? -1 : m_nodes[size_t(node.parent)].joint;
        j.offset = parentScale * node.translation;
        j.rotation = node.rotation;
        // Length: the farthest child node, a leaf half its own offset.
        float longest = -1;
        for (unsigned c = 0; c < node.node->mNumChildren; ++c) {
            aiVector3D s, t;
            aiQuaternion q;
            node.node->mChildren[c]->mTransformation.Decompose(s, q, t);
            const float l = glm::length(node.accumulatedScale * toGlm(t));
            if (std::isfinite(l)) longest = std::max(longest, l);
        }
        j.length = longest >= 0 ? longest : 0.5f * glm::length(j.offset);
        const glm::vec3 &s = node.scale;
        if (std::abs(s.x - s.y) > 1e-4f * std::abs(s.x) ||
            std::abs(s.x - s.z) > 1e-4f * std::abs(s.x))
            nonUniform = true;
        if (s.x < 0 || s.y < 0 || s.z < 0) mirrored = true;
        node.joint = int(joints.size());
        m_jointNode.push_back(int(n));
        joints.push_back(std::move(j));
    }
    if (nonUniform)
        warn(QStringLiteral("the scene has non-uniform scale; joint offsets approximate it"));
    if (mirrored)
        warn(QStringLiteral("the scene has mirroring scale, which rigid joints cannot show"));
    m_out.model.skeleton = anim::Skeleton(std::move(joints));
    return true;
}

void SceneImport::importMeshes()
{
    std::unordered_set<unsigned> skinnedDone;
    std::unordered_set<std::string> names;
    for (size_t n = 0; n < m_nodes.size(); ++n) {
        const aiNode *node = m_nodes[n].node;
        for (unsigned k = 0; k < node->mNumMeshes; ++k) {
            const unsigned index = node->mMeshes[k];
            if (index >= m_scene.mNumMeshes) continue;
            const aiMesh &mesh = *m_scene.mMeshes[index];
            if (isSkeletonDisplayMesh(mesh)) continue;
            if (mesh.mNumBones > 0 && !skinnedDone.insert(index).second) continue;
            importMesh(mesh, int(n), names);
        }
    }
}

void SceneImport::importMesh(const aiMesh &mesh, int nodeIndex,
                             std::unordered_set<std::string> &names)
{
    const QString meshName = fromAi(mesh.mName);
    if (!(mesh.mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || mesh.mNumFaces == 0) {
        warn(QStringLiteral("mesh '%1' has no triangles and is left out").arg(meshName));
        return;
    }
    const unsigned nv = mesh.mNumVertices;
    const Node &owner = m_nodes[size_t(nodeIndex)];
    // Influences per vertex: (joint, weight, transform from mesh space to scene space).
    struct Influence
    {
        int joint;
        float weight;
        const aiMatrix4x4 *matrix;
    };
    std::vector<std::vector<Influence>> influences(nv);
    std::vector<aiMatrix4x4> boneMatrices(mesh.mNumBones);
    for (unsigned b = 0; b < mesh.mNumBones; ++b) {
        const aiBone *bone = mesh.mBones[b];
        const int node = nodeByName(bone->mName);
        if (node < 0 || m_nodes[size_t(node)].joint < 0) {
            warn(QStringLiteral("bone '%1' of mesh '%2' has no node; its weights are left out")
                     .arg(fromAi(bone->mName), meshName));
            continue;
        }
        boneMatrices[b] = m_nodes[size_t(node)].global * bone->mOffsetMatrix;
        for (unsigned w = 0; w < bone->mNumWeights; ++w) {
            const aiVertexWeight &vw = bone->mWeights[w];
            if (vw.mVertexId < nv && vw.mWeight > 0 && std::isfinite(vw.mWeight))
                influences[vw.mVertexId].push_back(
                    {m_nodes[size_t(node)].joint, vw.mWeight, &boneMatrices[b]});
        }
    }
    anim::Mesh out;
    const std::string base =
        cleanName(mesh.mName).empty() ? cleanName(owner.node->mName) : cleanName(mesh.mName);
    out.name = unique(base.empty() ? "mesh" : base, names);
    if (mesh.mMaterialIndex < m_scene.mNumMaterials) {
        const aiMaterial *mat = m_scene.mMaterials[mesh.mMaterialIndex];
        aiString name;
        if (mat->Get(AI_MATKEY_NAME, name) == aiReturn_SUCCESS) out.material = cleanName(name);
        aiColor4D c;
        if (mat->Get(AI_MATKEY_BASE_COLOR, c) == aiReturn_SUCCESS ||
            mat->Get(AI_MATKEY_COLOR_DIFFUSE, c) == aiReturn_SUCCESS)
            out.color = glm::vec4(c.r, c.g, c.b, c.a);
        float opacity = 1;
        if (mat->Get(AI_MATKEY_OPACITY, opacity) == aiReturn_SUCCESS && std::isfinite(opacity))
            out.color.a = opacity;
        for (int i = 0; i < 4; ++i)
            out.color[i] =
                std::isfinite(out.color[i]) ? std::clamp(out.color[i], 0.0f, 1.0f) : 1.0f;
    }
    const aiMatrix4x4 scaleMatrix =
        aiMatrix4x4(aiVector3D(m_options.scale), aiQuaternion(), aiVector3D());
    const aiMatrix4x4 rigid = scaleMatrix * owner.global;
    out.positions.resize(nv);
    out.normals.resize(nv);
    if (mesh.mTextureCoords[0]) out.uvs.resize(nv);
    out.joints.resize(nv);
    out.weights.resize(nv);
    std::vector<aiMatrix4x4> vertexMatrix(nv); // mesh space -> model space, per vertex
    for (unsigned v = 0; v < nv; ++v) {
        std::vector<Influence> &inf = influences[v];
        std::sort(inf.begin(), inf.end(),
                  [](const Influence &a, const Influence &b) { return a.weight > b.weight; });
        if (inf.size() > 4) inf.resize(4);
        float sum = 0;
        for (const Influence &i : inf)
            sum += i.weight;
        aiMatrix4x4 m;
        if (inf.empty() || !(sum > 0)) {
            m = rigid;
            out.joints[v] = {std::uint16_t(std::max(owner.joint, 0)), 0, 0, 0};
            out.weights[v] = glm::vec4(1, 0, 0, 0);
        } else {
            for (int r = 0; r < 4; ++r)
                for (int c = 0; c < 4; ++c)
                    m[r][c] = 0;
            std::array<std::uint16_t, 4> js{0, 0, 0, 0};
            glm::vec4 ws(0.0f);
            for (size_t k = 0; k < inf.size(); ++k) {
                js[k] = std::uint16_t(inf[k].joint);
                ws[int(k)] = inf[k].weight / sum;
                for (int r = 0; r < 4; ++r)
                    for (int c = 0; c < 4; ++c)
                        m[r][c] += ws[int(k)] * (*inf[k].matrix)[r][c];
            }
            // Weights that sum to exactly 1 in float.
            ws[0] = 1.0f - (ws[1] + ws[2] + ws[3]);
            m = scaleMatrix * m;
            out.joints[v] = js;
            out.weights[v] = ws;
        }
        vertexMatrix[v] = m;
        out.positions[v] = toGlm(m * mesh.mVertices[v]);
        if (!finite(out.positions[v])) {
            warn(QStringLiteral("mesh '%1' has a vertex that is not finite and is left out")
                     .arg(meshName));
            return;
        }
        aiVector3D n(0, 0, 1);
        if (mesh.mNormals) {
            aiMatrix3x3 nm(m);
            nm.Inverse().Transpose();
            n = nm * mesh.mNormals[v];
        }
        glm::vec3 normal = toGlm(n);
        const float len = glm::length(normal);
        out.normals[v] = std::isfinite(len) && len > 0 ? normal / len : glm::vec3(0, 0, 1);
        if (mesh.mTextureCoords[0]) {
            const aiVector3D &t = mesh.mTextureCoords[0][v];
            out.uvs[v] =
                std::isfinite(t.x) && std::isfinite(t.y) ? glm::vec2(t.x, t.y) : glm::vec2(0.0f);
        }
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace &face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;
        for (int k = 0; k < 3; ++k)
            out.indices.push_back(face.mIndices[k]);
    }
    for (unsigned a = 0; a < mesh.mNumAnimMeshes; ++a) {
        const aiAnimMesh *am = mesh.mAnimMeshes[a];
        if (!am || !am->mVertices || am->mNumVertices != nv) {
            warn(QStringLiteral(
                     "morph target %1 of mesh '%2' does not match the mesh and is left out")
                     .arg(a)
                     .arg(meshName));
            continue;
        }
        anim::MorphTarget target;
        std::unordered_set<std::string> morphNames;
        for (const anim::MorphTarget &t : out.morphs)
            morphNames.insert(t.name);
        const std::string name = cleanName(am->mName);
        target.name = unique(name.empty() ? "morph" + std::to_string(a) : name, morphNames);
        const bool normals = am->mNormals && mesh.mNormals;
        for (unsigned v = 0; v < nv; ++v) {
            const aiVector3D dp = am->mVertices[v] - mesh.mVertices[v];
            const aiVector3D dn = normals ? am->mNormals[v] - mesh.mNormals[v] : aiVector3D();
            if (dp == aiVector3D() && dn == aiVector3D()) continue;
            aiMatrix3x3 lin(vertexMatrix[v]);
            const glm::vec3 p = toGlm(lin * dp);
            glm::vec3 n(0.0f);
            if (normals) {
                aiMatrix3x3 nm(vertexMatrix[v]);
                nm.Inverse().Transpose();
                n = toGlm(nm * dn);
            }
            if (!finite(p) || !finite(n)) continue;
            target.vertices.push_back(v);
            target.positionDeltas.push_back(p);
            if (normals) target.normalDeltas.push_back(n);
        }
        out.morphs.push_back(std::move(target));
    }
    m_out.model.meshes.push_back(std::move(out));
}

void SceneImport::importAnimations()
{
    const anim::Skeleton &skeleton = m_out.model.skeleton;
    std::unordered_set<std::string> clipNames;
    const std::string fileBase = QFileInfo(m_path).completeBaseName().toStdString();
    int droppedKeys = 0;
    for (unsigned a = 0; a < m_scene.mNumAnimations; ++a) {
        const aiAnimation &anim = *m_scene.mAnimations[a];
        const double tps = anim.mTicksPerSecond > 0 ? anim.mTicksPerSecond : 25.0;
        anim::Clip clip;
        std::string name = m_bvh ? fileBase : cleanName(anim.mName);
        if (name.empty())
            name = m_scene.mNumAnimations == 1 ? fileBase : fileBase + "-" + std::to_string(a + 1);
        clip.name = unique(name, clipNames);
        float lastKey = 0;
        for (unsigned c = 0; c < anim.mNumChannels; ++c) {
            const aiNodeAnim &ch = *anim.mChannels[c];
            const int nodeIndex = nodeByName(ch.mNodeName);
            if (nodeIndex < 0 || m_nodes[size_t(nodeIndex)].joint < 0) {
                warn(QStringLiteral("animation '%1' moves node '%2', which does not exist; the "
                                    "channel is left out")
                         .arg(fromAi(anim.mName), fromAi(ch.mNodeName)));
                continue;
            }
            const Node &node = m_nodes[size_t(nodeIndex)];
            const anim::Joint &joint = skeleton[node.joint];
            const glm::vec3 parentScale = node.parent < 0
                                              ? glm::vec3(m_options.scale)
                                              : m_nodes[size_t(node.parent)].accumulatedScale;
            auto seconds = [tps](double ticks) { return float(ticks / tps); };
            anim::RotationTrack rot;
            rot.joint = joint.name;
            rot.jointIndex = node.joint;
            bool rotationMoves = false;
            for (unsigned k = 0; k < ch.mNumRotationKeys; ++k) {
                const float t = seconds(ch.mRotationKeys[k].mTime);
                glm::quat q = toGlm(ch.mRotationKeys[k].mValue);
                const float len = std::sqrt(q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
                if (!std::isfinite(t) || !std::isfinite(len) || len < 1e-6f ||
                    (!rot.times.empty() && !(t > rot.times.back()))) {
                    ++droppedKeys;
                    continue;
                }
                q = q / len;
                rotationMoves = rotationMoves || q != joint.rotation;
                rot.times.push_back(t);
                rot.values.push_back(q);
            }
            if (!rot.times.empty()) lastKey = std::max(lastKey, rot.times.back());
            if (rotationMoves) clip.rotations.push_back(std::move(rot));
            anim::TranslationTrack tr;
            tr.joint = joint.name;
            tr.jointIndex = node.joint;
            bool translationMoves = false;
            for (unsigned k = 0; k < ch.mNumPositionKeys; ++k) {
                const float t = seconds(ch.mPositionKeys[k].mTime);
                const glm::vec3 p = parentScale * toGlm(ch.mPositionKeys[k].mValue);
                if (!std::isfinite(t) || !finite(p) ||
                    (!tr.times.empty() && !(t > tr.times.back()))) {
                    ++droppedKeys;
                    continue;
                }
                translationMoves = translationMoves || p != joint.offset;
                tr.times.push_back(t);
                tr.values.push_back(p);
            }
            if (!tr.times.empty()) lastKey = std::max(lastKey, tr.times.back());
            if (translationMoves) clip.translations.push_back(std::move(tr));
            for (unsigned k = 0; k < ch.mNumScalingKeys; ++k) {
                const glm::vec3 s = toGlm(ch.mScalingKeys[k].mValue);
                if (glm::length(s - node.scale) > 1e-4f * std::max(1.0f, glm::length(node.scale))) {
                    warn(QStringLiteral("animation '%1' scales node '%2'; animated scale is "
                                        "ignored")
                             .arg(fromAi(anim.mName), fromAi(ch.mNodeName)));
                    break;
                }
            }
        }
        if (anim.mNumMorphMeshChannels > 0 || anim.mNumMeshChannels > 0)
            warn(QStringLiteral("animation '%1' animates meshes or morph weights; only joint "
                                "animation is imported")
                     .arg(fromAi(anim.mName)));
        clip.duration = float(anim.mDuration / tps);
        if (!(clip.duration > 0) || !std::isfinite(clip.duration)) clip.duration = lastKey;
        if (!(clip.duration > 0)) clip.duration = float(1.0 / tps);
        m_out.clips.push_back(std::move(clip));
    }
    if (droppedKeys > 0)
        warn(QStringLiteral("%1 keys that were not finite or did not advance in time are left out")
                 .arg(droppedKeys));
}

bool SceneImport::run()
{
    if (!m_scene.mRootNode) return error(QStringLiteral("the scene has no nodes"));
    m_bvh = QFileInfo(m_path).suffix().compare(QStringLiteral("bvh"), Qt::CaseInsensitive) == 0;
    m_out.model.name = QFileInfo(m_path).completeBaseName().toStdString();
    if (!collectNodes()) return false;
    selectJoints();
    if (!buildSkeleton()) return false;
    importMeshes();
    importAnimations();
    if (m_out.model.meshes.empty() && m_out.clips.empty())
        return error(QStringLiteral("the file holds neither meshes nor animations to import"));
    if (const std::string e = m_out.model.skeleton.validate(); !e.empty())
        return error(QStringLiteral("the imported skeleton is not usable: %1")
                         .arg(QString::fromStdString(e)));
    for (const anim::Mesh &m : m_out.model.meshes)
        if (const std::string e = m.validate(m_out.model.skeleton.size()); !e.empty())
            return error(QStringLiteral("the imported mesh is not usable: %1")
                             .arg(QString::fromStdString(e)));
    for (const anim::Clip &c : m_out.clips)
        if (const std::string e = c.validate(); !e.empty())
            return error(QStringLiteral("the imported animation '%1' is not usable: %2")
                             .arg(QString::fromStdString(c.name), QString::fromStdString(e)));
    if (m_scene.mFlags & AI_SCENE_FLAGS_VALIDATION_WARNING)
        warn(QStringLiteral("assimp found the file's data questionable (validation warnings)"));
    return true;
}

} // namespace

bool importScene(const QString &path, ImportResult &out, FormatErrors &errors,
                 const ImportOptions &options)
{
    out = {};
    const QFileInfo info(path);
    if (!info.exists()) {
        errors.append({path, 0, 0, QStringLiteral("the file does not exist")});
        return false;
    }
    if (!info.isFile()) {
        errors.append({path, 0, 0,
                       QStringLiteral("not a regular file (a folder, a device or a pipe); "
                                      "import a file")});
        return false;
    }
    if (info.size() > kMaxImportBytes) {
        errors.append({path, 0, 0, tooLargeMessage(kMaxImportBytes)});
        return false;
    }
    if (!(options.scale > 0) || !std::isfinite(options.scale)) {
        errors.append({path, 0, 0, QStringLiteral("the import scale must be a positive number")});
        return false;
    }
    if (QFileInfo(path).suffix().compare(QStringLiteral("off"), Qt::CaseInsensitive) == 0 &&
        !checkOffHeader(path, errors))
        return false;
    if (!checkBvhFile(path, errors, out.warnings)) return false;
    try {
        Assimp::Importer importer;
        importer.SetIOHandler(new BoundedIOSystem); // the importer owns it
        importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
        importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                                    aiPrimitiveType_POINT | aiPrimitiveType_LINE);
        // Validation first: later steps (and we) may assume a consistent scene.
        const unsigned flags = aiProcess_ValidateDataStructure | aiProcess_Triangulate |
                               aiProcess_SortByPType | aiProcess_GenSmoothNormals |
                               aiProcess_JoinIdenticalVertices;
        const aiScene *scene = importer.ReadFile(QFile::encodeName(path).toStdString(), flags);
        if (!scene) {
            QString why = QString::fromUtf8(importer.GetErrorString()).trimmed();
            if (why.isEmpty()) why = QStringLiteral("assimp could not read it");
            errors.append({path, 0, 0, QStringLiteral("cannot import the file: %1").arg(why)});
            return false;
        }
        return SceneImport(*scene, path, options, out, errors).run();
    } catch (const std::exception &e) {
        errors.append(
            {path, 0, 0,
             QStringLiteral("cannot import the file: %1").arg(QString::fromUtf8(e.what()))});
    } catch (...) {
        errors.append({path, 0, 0, QStringLiteral("cannot import the file")});
    }
    return false;
}

bool writeImport(const ImportResult &result, const QString &outDir, FormatErrors &errors,
                 QStringList *written)
{
    QDir dir(outDir);
    if (!dir.mkpath(QStringLiteral("."))) {
        errors.append({outDir, 0, 0, QStringLiteral("cannot create the folder")});
        return false;
    }
    QString base = safeFileStem(QString::fromStdString(result.model.name));
    if (base.isEmpty()) base = QStringLiteral("model");
    const QString modelPath = dir.filePath(base + QStringLiteral(".model.xml"));
    if (!writeModel(modelPath, result.model, errors)) return false;
    if (written) {
        *written << modelPath;
        for (const QString &m : meshFileNames(modelPath, result.model))
            *written << dir.filePath(m);
    }
    QSet<QString> used;
    for (size_t i = 0; i < result.clips.size(); ++i) {
        QString stem = safeFileStem(QString::fromStdString(result.clips[i].name));
        if (stem.isEmpty()) stem = QStringLiteral("clip%1").arg(i);
        QString name = stem + QStringLiteral(".anim.xml");
        for (int k = 2; used.contains(name.toLower()); ++k)
            name = QStringLiteral("%1-%2.anim.xml").arg(stem).arg(k);
        used.insert(name.toLower());
        const QString path = dir.filePath(name);
        if (!writeAnimation(path, result.clips[i], errors)) return false;
        if (written) *written << path;
    }
    return true;
}

} // namespace mpml3d::formats
