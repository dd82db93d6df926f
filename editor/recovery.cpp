#include "recovery.h"

#include "formats/readfile.h"

#include <QDir>
#include <QFile>
#include <QJsonDocument>
#include <QJsonObject>
#include <QSaveFile>
#include <QStandardPaths>
#include <QUuid>

#include <algorithm>

namespace mpml3d::editor {

RecoveryStore::RecoveryStore(QString folder) : m_folder(std::move(folder))
{
    if (m_folder.isEmpty())
        m_folder = QStandardPaths::writableLocation(QStandardPaths::AppLocalDataLocation) +
                   QStringLiteral("/recovery");
}

QString RecoveryStore::newId()
{
    return QUuid::createUuid().toString(QUuid::WithoutBraces);
}

QString RecoveryStore::fileOf(const QString &id) const
{
    return QDir(m_folder).filePath(id + QStringLiteral(".recovery.json"));
}

bool RecoveryStore::write(const QString &id, const QString &path, const QString &text,
                          QString *error) const
{
    if (!QDir().mkpath(m_folder)) {
        if (error) *error = QStringLiteral("cannot create %1").arg(m_folder);
        return false;
    }
    QJsonObject o;
    o.insert(QStringLiteral("path"), path);
    o.insert(QStringLiteral("text"), text);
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

void RecoveryStore::remove(const QString &id) const
{
    QFile::remove(fileOf(id));
}

QList<RecoveryStore::Entry> RecoveryStore::entries() const
{
    QList<Entry> out;
    const QDir dir(m_folder);
    for (const QString &name :
         dir.entryList({QStringLiteral("*.recovery.json")}, QDir::Files, QDir::Name)) {
        // A recovery file holds one script (at most the parser's limit) as JSON.
        const formats::FileRead r = formats::readFileBounded(dir.filePath(name), qint64(512) << 20);
        if (!r.ok()) continue;
        const QJsonObject o = QJsonDocument::fromJson(r.bytes).object();
        if (!o.contains(QStringLiteral("text"))) continue;
        Entry e;
        e.id = name.chopped(int(qstrlen(".recovery.json")));
        e.path = o.value(QStringLiteral("path")).toString();
        e.text = o.value(QStringLiteral("text")).toString();
        e.written =
            QDateTime::fromString(o.value(QStringLiteral("written")).toString(), Qt::ISODateWithMs);
        out << e;
    }
    std::sort(out.begin(), out.end(),
              [](const Entry &a, const Entry &b) { return a.written > b.written; });
    return out;
}

} // namespace mpml3d::editor
