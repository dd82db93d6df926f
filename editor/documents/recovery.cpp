#include "recovery.h"

#include "formats/readfile.h"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLockFile>
#include <QSaveFile>
#include <QStandardPaths>
#include <QUuid>

#include <algorithm>

namespace mpml3d::editor {

namespace {

constexpr QLatin1StringView kEntrySuffix(".recovery.json");
constexpr QLatin1StringView kLockSuffix(".recovery.lock");

} // namespace

RecoveryStore::RecoveryStore(QString folder) : m_folder(std::move(folder))
{
    if (m_folder.isEmpty())
        m_folder = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) +
                   QStringLiteral("/recovery");
}

RecoveryStore::~RecoveryStore() = default; // each QLockFile unlocks (deletes its file)

QString RecoveryStore::newId()
{
    return QUuid::createUuid().toString(QUuid::WithoutBraces);
}

QString RecoveryStore::fileOf(const QString &id) const
{
    return QDir(m_folder).filePath(id + kEntrySuffix);
}

QString RecoveryStore::lockOf(const QString &id) const
{
    return QDir(m_folder).filePath(id + kLockSuffix);
}

bool RecoveryStore::lock(const QString &id)
{
    if (m_held.count(id)) return true;
    auto l = std::make_unique<QLockFile>(lockOf(id));
    // Held for as long as the process runs: stale only when its owner is gone, not by age.
    l->setStaleLockTime(0);
    if (!l->tryLock(0)) return false;
    m_held[id].lock = std::move(l);
    return true;
}

bool RecoveryStore::write(const QString &id, const QString &path, const QString &text,
                          QString *error)
{
    return write(id, path, text, {}, error);
}

bool RecoveryStore::write(const QString &id, const QString &path, const QString &text,
                          const QMap<QString, QString> &files, QString *error)
{
    if (!QDir().mkpath(m_folder)) {
        if (error) *error = QStringLiteral("cannot create %1").arg(m_folder);
        return false;
    }
    // The lock first: an entry on disk always has its owner's lock beside it.
    if (!lock(id)) {
        if (error) *error = QStringLiteral("%1 belongs to another process").arg(lockOf(id));
        return false;
    }
    m_held[id].ours = true;
    QJsonObject o;
    o.insert(QStringLiteral("path"), path);
    o.insert(QStringLiteral("text"), text);
    if (!files.isEmpty()) {
        QJsonObject companions;
        for (auto it = files.constBegin(); it != files.constEnd(); ++it)
            companions.insert(it.key(), it.value());
        o.insert(QStringLiteral("files"), companions);
    }
    o.insert(QStringLiteral("written"),
             QDateTime::currentDateTimeUtc().toString(Qt::ISODateWithMs));
    QSaveFile f(fileOf(id));
    if (!f.open(QIODevice::WriteOnly) ||
        f.write(QJsonDocument(o).toJson(QJsonDocument::Compact)) < 0 || !f.commit()) {
        if (error) *error = f.errorString();
        return false;
    }
    return true;
}

void RecoveryStore::remove(const QString &id)
{
    if (!m_held.count(id) && (!QFile::exists(fileOf(id)) || !lock(id)))
        return; // nothing there, or another live process's entry
    QFile::remove(fileOf(id));
    m_held.erase(id); // the entry first, then its lock
}

void RecoveryStore::release(const QString &id)
{
    const auto it = m_held.find(id);
    if (it != m_held.end() && !it->second.ours) m_held.erase(it);
}

QList<RecoveryStore::Entry> RecoveryStore::entries()
{
    QList<Entry> out;
    const QDir dir(m_folder);
    for (const QString &name :
         dir.entryList({QStringLiteral("*.recovery.json")}, QDir::Files, QDir::Name)) {
        const QString id = name.chopped(kEntrySuffix.size());
        const auto held = m_held.find(id);
        if (held != m_held.end() ? held->second.ours : !lock(id))
            continue; // this process's own live work, or another live process's
        // A recovery file holds one script (at most the parser's limit) as JSON.
        const formats::FileRead r = formats::readFileBounded(dir.filePath(name), qint64(512) << 20);
        const QJsonObject o = r.ok() ? QJsonDocument::fromJson(r.bytes).object() : QJsonObject();
        if (!o.contains(QStringLiteral("text"))) {
            release(id);
            continue;
        }
        Entry e;
        e.id = id;
        e.path = o.value(QStringLiteral("path")).toString();
        e.text = o.value(QStringLiteral("text")).toString();
        const QJsonObject files = o.value(QStringLiteral("files")).toObject();
        for (auto it = files.constBegin(); it != files.constEnd(); ++it)
            if (it.value().isString()) e.files.insert(it.key(), it.value().toString());
        e.written =
            QDateTime::fromString(o.value(QStringLiteral("written")).toString(), Qt::ISODateWithMs);
        out << e;
    }
    // Locks left by a process that died before it wrote its first entry.
    for (const QString &name :
         dir.entryList({QStringLiteral("*.recovery.lock")}, QDir::Files, QDir::Name)) {
        const QString id = name.chopped(kLockSuffix.size());
        if (!m_held.count(id) && !QFile::exists(fileOf(id)) && lock(id)) m_held.erase(id);
    }
    std::sort(out.begin(), out.end(), [](const Entry &a, const Entry &b) {
        return a.written != b.written ? a.written > b.written : a.id < b.id;
    });
    return out;
}

} // namespace mpml3d::editor
