// The animation files of a CatalogDocument over a Document: read from disk, watched, saved,
// recovered and reloaded with the gestures file (DocumentCompanion).
#include "catalogdocument_p.h"

#include "formats/readfile.h"

#include <QDir>
#include <QFileInfo>
#include <QSaveFile>

#include <set>

namespace mpml3d::studio {

namespace {

constexpr char kBom[] = "\xef\xbb\xbf";
/// Animation files are at most as large as the readers take (nativeformats.h).
constexpr qint64 kMaxAnimationBytes = qint64(128) << 20;

} // namespace

QString CatalogDocument::animationPath(const QString &name) const
{
    if (m_fileName.isEmpty() || name.isEmpty()) return {};
    return QDir::cleanPath(QFileInfo(m_fileName).absoluteDir().absoluteFilePath(name));
}

bool CatalogDocument::readAnimationFile(const QString &name, Animation &animation, QString *text)
{
    const formats::FileRead r = formats::readFileBounded(animationPath(name), kMaxAnimationBytes);
    if (!r.ok()) return false;
    const bool bom = r.bytes.startsWith(kBom);
    const QByteArray body = bom ? r.bytes.mid(3) : r.bytes;
    const QString decoded = QString::fromUtf8(body);
    // A file that is not UTF-8 text is never taken: a save would change what it holds.
    if (body.contains('\0') || decoded.toUtf8() != body) return false;
    animation.diskBytes = r.bytes;
    animation.bom = bom;
    *text = decoded;
    return true;
}

void CatalogDocument::loadAnimationFiles()
{
    if (!document() || m_fileName.isEmpty() || !isValid()) return;
    std::set<QString> named;
    for (const anim::GestureDefinition &g : m_catalog.gestures)
        for (const anim::GestureSample &s : g.samples)
            named.insert(QString::fromStdString(s.animation));
    bool added = false;
    for (const QString &name : named) {
        if (m_animations.count(name)) continue;
        auto animation = std::make_unique<Animation>();
        QString text;
        if (!readAnimationFile(name, *animation, &text)) continue; // the check reports it
        animation->fromDisk = true;
        Animation &held = *(m_animations[name] = std::move(animation));
        resetAnimation(name, held, text, text);
        added = true;
    }
    if (added) watchAnimations();
}

void CatalogDocument::rebaseAnimationFiles()
{
    for (auto &[name, animation] : m_animations) {
        if (!animation->fromDisk || isAnimationModified(name)) continue; // unsaved: written anew
        QString text;
        if (readAnimationFile(name, *animation, &text))
            resetAnimation(name, *animation, text, text);
        else // not beside the new file: an edit of it is written there (or says why not)
            animation->diskBytes.clear();
    }
    loadAnimationFiles();
    watchAnimations();
}

void CatalogDocument::watchAnimations()
{
    if (!m_animationWatcher.files().isEmpty())
        m_animationWatcher.removePaths(m_animationWatcher.files());
    QStringList paths;
    for (const auto &[name, animation] : m_animations)
        if (animation->fromDisk && QFileInfo::exists(animationPath(name)))
            paths << animationPath(name);
    if (!paths.isEmpty()) m_animationWatcher.addPaths(paths);
}

void CatalogDocument::animationFileChanged(const QString &path)
{
    for (auto &[name, animation] : m_animations) {
        if (!animation->fromDisk || animationPath(name) != path) continue;
        const formats::FileRead r = formats::readFileBounded(path, kMaxAnimationBytes);
        watchAnimations(); // an atomic replace drops the watch
        if (!r.ok() || r.bytes == animation->diskBytes) return;
        if (!isAnimationModified(name)) {
            QString text;
            if (readAnimationFile(name, *animation, &text))
                resetAnimation(name, *animation, text, text);
            return;
        }
        animation->changedOnDisk = true;
        if (Document *d = document()) d->companionChangedOnDisk();
        return;
    }
}

bool CatalogDocument::hasUnsavedFiles() const
{
    for (const auto &[name, animation] : m_animations)
        if (animation->fromDisk && animation->text.text() != animation->saved) return true;
    return false;
}

bool CatalogDocument::saveFiles(QString *error)
{
    QStringList failed;
    bool wrote = false;
    for (auto &[name, animation] : m_animations) {
        if (!animation->fromDisk || animation->text.text() == animation->saved) continue;
        const QString path = animationPath(name);
        const QByteArray body = animation->text.text().toUtf8();
        const QByteArray bytes = animation->bom ? QByteArray(kBom) + body : body;
        QSaveFile f(path);
        if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit()) {
            failed << tr("cannot save %1: %2; its phase edits are kept here")
                          .arg(path, f.errorString());
            continue; // QSaveFile left the old file as it was
        }
        animation->saved = animation->text.text();
        animation->diskBytes = bytes;
        animation->changedOnDisk = false;
        wrote = true;
        Q_EMIT animationTextChanged(name); // saved now
        Q_EMIT animationSaved(path);
    }
    if (wrote) watchAnimations();
    if (error) *error = failed.join(u'\n');
    return failed.isEmpty();
}

QMap<QString, QString> CatalogDocument::unsavedFiles() const
{
    QMap<QString, QString> out;
    for (const auto &[name, animation] : m_animations)
        if (animation->fromDisk && animation->text.text() != animation->saved)
            out.insert(animationPath(name), animation->text.text());
    return out;
}

void CatalogDocument::reloadFiles()
{
    for (auto &[name, animation] : m_animations) {
        if (!animation->fromDisk) continue;
        // Unsaved edits of a file that did not change on disk stay (the gestures file's
        // reload is no reason to lose them); the next save writes them.
        if (isAnimationModified(name) && !animation->changedOnDisk) continue;
        QString text;
        animation->changedOnDisk = false;
        if (readAnimationFile(name, *animation, &text))
            resetAnimation(name, *animation, text, text);
    }
    loadAnimationFiles(); // the reloaded catalog may name others
    watchAnimations();
}

void CatalogDocument::keepFiles()
{
    for (auto &[name, animation] : m_animations) {
        if (!animation->fromDisk || !animation->changedOnDisk) continue;
        animation->changedOnDisk = false;
        // The text here stays, unsaved against what the file holds now (a file that is gone
        // or no text any more is written anew by the next save).
        const formats::FileRead r =
            formats::readFileBounded(animationPath(name), kMaxAnimationBytes);
        animation->diskBytes = r.ok() ? r.bytes : QByteArray();
        animation->saved =
            r.ok() ? QString::fromUtf8(r.bytes.startsWith(kBom) ? r.bytes.mid(3) : r.bytes)
                   : QString();
        Q_EMIT animationTextChanged(name);
    }
}

QStringList CatalogDocument::changedOnDiskFiles() const
{
    QStringList files;
    for (const auto &[name, animation] : m_animations)
        if (animation->fromDisk && animation->changedOnDisk) files << animationPath(name);
    return files;
}

QStringList CatalogDocument::restoreAnimationFiles(const QMap<QString, QString> &files)
{
    QStringList unknown;
    for (auto it = files.constBegin(); it != files.constEnd(); ++it) {
        bool found = false;
        for (auto &[name, animation] : m_animations)
            if (animation->fromDisk && animationPath(name) == it.key()) {
                found = true;
                resetAnimation(name, *animation, it.value(), animation->saved);
            }
        if (!found) unknown << it.key();
    }
    return unknown;
}

} // namespace mpml3d::studio
