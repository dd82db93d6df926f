#include "characterloader.h"
#include "formats_p.h"

#include <QDir>
#include <QFileInfo>

namespace mpml3d::formats {

namespace {

/// The gestures file of a character folder or gestures file, and (for a folder) its model
/// file, with the folder rule checked; nothing is read.
bool locate(const QString &path, QString &catalogFile, QString &modelFile, FormatErrors &errors)
{
    const QFileInfo info(path);
    auto fail = [&errors](const QString &file, const QString &message) {
        errors.append({file, 0, 0, message});
        return false;
    };
    if (info.isDir()) {
        const QDir dir(info.absoluteFilePath());
        const QStringList models =
            dir.entryList({QStringLiteral("*.model.xml")}, QDir::Files, QDir::Name);
        if (models.isEmpty())
            return fail(path, QStringLiteral(
                                  "the folder has no model file (*.model.xml); a character folder "
                                  "holds NAME.model.xml and gestures.xml"));
        if (!QFileInfo::exists(dir.filePath(QStringLiteral("gestures.xml"))))
            return fail(path, QStringLiteral("the folder has no gestures.xml"));
        modelFile = dir.filePath(models.front());
        catalogFile = dir.filePath(QStringLiteral("gestures.xml"));
        // Both may be links, which must not lead out of the folder.
        for (const QString &name : {models.front(), QStringLiteral("gestures.xml")})
            if (QString target; !detail::staysInside(dir, name, &target))
                return fail(dir.filePath(name),
                            QStringLiteral("the file is a link to %1, outside the character's "
                                           "folder; nothing outside it is opened")
                                .arg(target));
    } else if (info.isFile()) {
        catalogFile = info.absoluteFilePath();
    } else {
        return fail(path, QStringLiteral("no such file or folder"));
    }
    return true;
}

/// Reads the gestures file (without its animations) and, unless the folder gave it, finds
/// the model file it names, with the folder rule checked.
bool readGesturesAndFindModel(const QString &catalogFile, QString &modelFile,
                              anim::GestureCatalog &catalog, FormatErrors &errors)
{
    auto fail = [&errors](const QString &file, const QString &message) {
        errors.append({file, 0, 0, message});
        return false;
    };
    QByteArray xml;
    if (!detail::readFileBytes(catalogFile, xml, errors)) return false;
    if (!parseCatalog(xml, catalogFile, catalog, errors)) return false;
    if (!modelFile.isEmpty()) return true;
    if (catalog.model.empty())
        return fail(catalogFile, QStringLiteral("the gestures file names no model (attribute "
                                                "'model' of the root element)"));
    const QDir dir = QFileInfo(catalogFile).dir();
    const QString model = QString::fromStdString(catalog.model);
    modelFile = QDir::cleanPath(dir.filePath(model)); // opened as checked
    if (QString target; !detail::staysInside(dir, model, &target))
        return fail(catalogFile,
                    QStringLiteral("the model '%1' points to %2, outside the gestures file's "
                                   "folder; the files a character names stay in its folder "
                                   "(or below), and nothing outside is opened")
                        .arg(model, target));
    return true;
}

} // namespace

bool loadCharacter(const QString &path, LoadedCharacter &out, FormatErrors &errors)
{
    QString catalogFile, modelFile;
    auto catalog = std::make_shared<anim::GestureCatalog>();
    // The catalog names its model; read it first without binding, then bind to the model.
    if (!locate(path, catalogFile, modelFile, errors) ||
        !readGesturesAndFindModel(catalogFile, modelFile, *catalog, errors))
        return false;
    auto model = std::make_shared<anim::Model>();
    std::vector<detail::MeshRef> refs;
    if (!detail::readModelAndMeshOutlines(modelFile, *model, refs, errors)) return false;
    if (!readCatalog(catalogFile, *catalog, errors, &model->skeleton)) return false;
    std::string error;
    auto character = anim::Character::build(model->skeleton, catalog, &error);
    if (!character) {
        errors.append({catalogFile, 0, 0, QString::fromStdString(error)});
        return false;
    }
    out.character = std::move(character);
    out.meshes = std::make_shared<MeshSource>(modelFile, std::move(refs), model);
    out.model = std::move(model);
    out.folder = QFileInfo(catalogFile).absolutePath();
    return true;
}

MeshSource::MeshSource(QString modelFile, std::vector<detail::MeshRef> refs,
                       std::shared_ptr<const anim::Model> outline)
    : m_modelFile(std::move(modelFile)), m_refs(std::move(refs)), m_outline(std::move(outline))
{
}

MeshSource::~MeshSource() = default;

std::shared_ptr<const anim::Model> MeshSource::model(FormatErrors *errors) const
{
    std::call_once(m_once, [this] {
        auto whole = std::make_shared<anim::Model>(*m_outline);
        if (detail::readMeshFiles(m_modelFile, m_refs, whole->skeleton.size(), whole->meshes,
                                  m_errors, false))
            m_model = std::move(whole);
    });
    if (errors) errors->append(m_errors);
    return m_model;
}

bool loadCatalogOutline(const QString &path, anim::GestureCatalog &out, FormatErrors &errors)
{
    // In the order loadCharacter reads, so that the first problem is the same; the model
    // without its meshes, the animations without their keyframes.
    QString catalogFile, modelFile;
    anim::Model model;
    return locate(path, catalogFile, modelFile, errors) &&
           readGesturesAndFindModel(catalogFile, modelFile, out, errors) &&
           detail::readModelOutline(modelFile, model, errors) &&
           readCatalogOutline(catalogFile, out, errors);
}

} // namespace mpml3d::formats
