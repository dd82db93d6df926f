#include "document.h"

#include "documents/livevalidator.h"
#include "documents/recovery.h"
#include "formats/readfile.h"
#include "mpml/parser.h"

#include <QFileInfo>
#include <QSaveFile>

namespace mpml3d::studio {

namespace {

constexpr char kBom[] = "\xef\xbb\xbf";
constexpr QChar kNulSymbol(0x2400); ///< SYMBOL FOR NULL

/// Why `bytes` (a file's content after `skipped` bytes of byte order mark) is not text
/// that the document holds unchanged, or empty: the first NUL byte, or the first character
/// where decoding as UTF-8 and encoding again differ (a byte that starts no character, an
/// overlong, truncated or surrogate sequence), with where it is.
QString notTextReason(const QString &path, const QByteArray &bytes, const QString &decoded,
                      qsizetype skipped)
{
    const QByteArray again = decoded.toUtf8();
    qsizetype bad = 0;
    while (bad < bytes.size() && bad < again.size() && bytes[bad] == again[bad])
        ++bad;
    if (bad == bytes.size() && bad == again.size()) bad = -1;
    // The start of the character that differs (the bytes before it are the same).
    while (bad > 0 && bad < again.size() && (uchar(again[bad]) & 0xc0) == 0x80)
        --bad;
    const qsizetype nul = bytes.indexOf('\0');
    const bool isNul = nul >= 0 && (bad < 0 || nul <= bad);
    const qsizetype at = isNul ? nul : bad;
    if (at < 0) return {};
    const qsizetype line = bytes.left(at).count('\n') + 1;
    const qsizetype column = at - (at > 0 ? bytes.lastIndexOf('\n', at - 1) + 1 : 0) + 1;
    const QString where =
        QStringLiteral("byte %1 (line %2, column %3)").arg(at + skipped).arg(line).arg(column);
    const QString what =
        isNul ? QStringLiteral("%1 is not text: %2 is a NUL byte").arg(path, where)
              : QStringLiteral("%1 is not UTF-8 text: %2 starts an invalid UTF-8 sequence (%3)")
                    .arg(path, where, QString::fromLatin1(bytes.mid(at, 4).toHex(' ').toUpper()));
    return what +
           QStringLiteral(". It is open read-only: the text shown is not what the file "
                          "holds, and saving it would destroy the file.") +
           (isNul ? QString()
                  : QStringLiteral(" To edit it here, convert it to UTF-8 first (for a Latin-1 "
                                   "file: iconv -f LATIN1 -t UTF-8)."));
}

} // namespace

Document::Document(editor::RecoveryStore *recovery, QObject *parent)
    : TextDocument(parent), m_recovery(recovery), m_recoveryId(editor::RecoveryStore::newId())
{
    m_autosave.setSingleShot(true);
    connect(&m_autosave, &QTimer::timeout, this, &Document::autosaveNow);
    connect(this, &TextDocument::contentsChanged, this, &Document::onEdited);
    connect(undoStack(), &QUndoStack::cleanChanged, this, &Document::titleChanged);
    connect(&m_watcher, &QFileSystemWatcher::fileChanged, this, [this](const QString &) {
        const QByteArray now = formats::readFileBounded(m_path, ParseLimits().maxBytes).bytes;
        watch(); // an atomic replace drops the watch
        if (QFileInfo::exists(m_path) && now != m_diskBytes) Q_EMIT changedOnDisk();
    });
}

Document::~Document()
{
    // The undo stack (a member of the base) is cleared as it goes: nothing of this object
    // is left to hear it then.
    undoStack()->disconnect(this);
}

QByteArray Document::currentBytes() const
{
    return m_bom ? QByteArray(kBom) + text().toUtf8() : text().toUtf8();
}

void Document::setReadOnlyReason(const QString &reason)
{
    if (reason == m_readOnlyReason) return;
    m_readOnlyReason = reason;
    Q_EMIT readOnlyChanged();
}

bool Document::load(const QString &path, QString *error)
{
    formats::FileRead r = formats::readFileBounded(path, ParseLimits().maxBytes);
    if (!r.ok()) {
        if (error)
            *error = QStringLiteral("%1: %2").arg(
                path, r.status == formats::FileRead::Status::TooLarge
                          ? formats::tooLargeMessage(ParseLimits().maxBytes)
                          : r.error);
        return false;
    }
    m_diskBytes = std::move(r.bytes);
    const QString absolute = QFileInfo(path).absoluteFilePath();
    const bool moved = absolute != m_path;
    m_path = absolute; // pathChanged() once the text is the new file's
    m_bom = m_diskBytes.startsWith(kBom);
    const QByteArray body = m_bom ? m_diskBytes.mid(3) : m_diskBytes;
    const QString decoded = QString::fromUtf8(body);
    const QString reason = notTextReason(m_path, body, decoded, m_bom ? 3 : 0);
    m_diverged = false;
    m_autosave.stop();
    // The reason first: what listens to reset() (the check, the views) knows whether the
    // text is the file's.
    setReadOnlyReason(reason);
    resetText(reason.isEmpty() ? decoded : QString(decoded).replace(QChar(0), kNulSymbol));
    if (moved) Q_EMIT pathChanged();
    watch();
    Q_EMIT titleChanged();
    return true;
}

bool Document::reload(QString *error)
{
    if (!load(m_path, error)) return false;
    if (m_companion) m_companion->reloadFiles();
    m_recovery->remove(m_recoveryId);
    return true;
}

void Document::restore(const QString &path, const QString &recovered)
{
    if (!path.isEmpty()) {
        QString ignored;
        if (!load(path, &ignored)) {
            setPath(QFileInfo(path).absoluteFilePath()); // the file is gone: saving writes it anew
            m_diskBytes.clear();
        } else if (isReadOnly()) {
            setPath({}); // the file is no text now: Save asks where the text goes
            m_diskBytes.clear();
            m_bom = false;
            watch();
        }
    }
    setReadOnlyReason({});
    m_diverged = true; // unsaved, even where the recovered text equals the file
    resetText(recovered);
    autosaveNow();
    Q_EMIT titleChanged();
}

bool Document::save(QString *error)
{
    if (m_path.isEmpty()) {
        if (error) *error = QStringLiteral("the document has no file yet: use Save As");
        return false;
    }
    return saveAs(m_path, error);
}

bool Document::saveAs(const QString &path, QString *error)
{
    if (isReadOnly()) {
        if (error) *error = QStringLiteral("not saved: %1").arg(m_readOnlyReason);
        return false;
    }
    const QString absolute = QFileInfo(path).absoluteFilePath();
    // The companion's files first: each is written or keeps its text, whatever becomes of
    // this one.
    QString companionError;
    const bool companionSaved = !m_companion || m_companion->saveFiles(&companionError);
    const QByteArray bytes = currentBytes();
    QSaveFile f(absolute);
    if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit()) {
        if (error) {
            *error = QStringLiteral("cannot save %1: %2").arg(absolute, f.errorString());
            if (!companionSaved) *error += u'\n' + companionError;
        }
        if (!companionSaved) autosaveNow();
        return false; // QSaveFile left the old file as it was
    }
    m_diskBytes = bytes;
    setPath(absolute);
    m_diverged = false;
    undoStack()->setClean();
    m_autosave.stop();
    m_recovery->remove(m_recoveryId);
    watch();
    Q_EMIT titleChanged();
    Q_EMIT saved(absolute); // the resource cache reads the file again
    if (!companionSaved) {
        if (error) *error = companionError;
        autosaveNow(); // what could not be written stays recoverable
        Q_EMIT titleChanged();
        return false;
    }
    return true;
}

void Document::setPath(const QString &absolute)
{
    if (absolute == m_path) return;
    m_path = absolute;
    Q_EMIT pathChanged();
}

void Document::watch()
{
    if (!m_watcher.files().isEmpty()) m_watcher.removePaths(m_watcher.files());
    if (!m_path.isEmpty() && QFileInfo::exists(m_path)) m_watcher.addPath(m_path);
}

QString Document::displayName() const
{
    return m_path.isEmpty() ? QStringLiteral("untitled.mpml3d") : QFileInfo(m_path).fileName();
}

QString Document::title() const
{
    return hasUnsavedChanges() ? displayName() + u'*' : displayName();
}

bool Document::isModified() const
{
    return !const_cast<Document *>(this)->undoStack()->isClean();
}

void Document::setModified(bool modified)
{
    if (modified)
        undoStack()->resetClean();
    else
        undoStack()->setClean();
    Q_EMIT titleChanged();
}

void Document::markUnsaved()
{
    if (isReadOnly()) return; // nothing here is the user's
    if (m_companion) m_companion->keepFiles();
    m_diverged = true;
    autosaveNow();
    Q_EMIT titleChanged();
}

void Document::companionEdited()
{
    onEdited();
    Q_EMIT titleChanged();
}

QStringList Document::changedOnDiskFiles() const
{
    QStringList files;
    if (!m_path.isEmpty() && QFileInfo::exists(m_path) &&
        formats::readFileBounded(m_path, ParseLimits().maxBytes).bytes != m_diskBytes)
        files << m_path;
    if (m_companion) files << m_companion->changedOnDiskFiles();
    return files;
}

void Document::companionChangedOnDisk()
{
    Q_EMIT changedOnDisk();
}

void Document::setAutosaveDelay(int milliseconds)
{
    m_autosaveDelay = std::clamp(milliseconds, 500, 15000);
    if (m_autosave.isActive() && m_autosave.remainingTime() > m_autosaveDelay)
        m_autosave.start(m_autosaveDelay); // a shorter delay counts from now
}

void Document::onEdited()
{
    // The deadline runs from the first unsaved edit: typing on does not put it off.
    if (hasUnsavedChanges() && !m_autosave.isActive()) m_autosave.start(m_autosaveDelay);
}

void Document::autosaveNow()
{
    m_autosave.stop();
    if (isReadOnly()) return;
    if (!hasUnsavedChanges()) {
        m_recovery->remove(m_recoveryId); // undone back to the file: nothing to recover
        return;
    }
    QString error;
    if (!m_recovery->write(m_recoveryId, m_path, text(),
                           m_companion ? m_companion->unsavedFiles() : QMap<QString, QString>(),
                           &error))
        qWarning("autosave failed: %s", qPrintable(error));
}

void Document::discardRecovery()
{
    m_autosave.stop();
    m_recovery->remove(m_recoveryId);
}

bool Document::checkCurrent() const
{
    return m_check && m_check->text == text();
}

void Document::setCheck(std::shared_ptr<const editor::Validation> check)
{
    m_check = std::move(check);
    Q_EMIT checked(m_check);
}

} // namespace mpml3d::studio
