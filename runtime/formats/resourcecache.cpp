#include "resourcecache.h"

#include "formats_p.h"

#include <QDir>
#include <QFileInfo>
#include <QFileSystemWatcher>
#include <QSet>
#include <QThread>

#include <chrono>

namespace mpml3d::formats {

namespace {

qint64 nowMs()
{
    using namespace std::chrono;
    return duration_cast<milliseconds>(steady_clock::now().time_since_epoch()).count();
}

QString keyOf(const QString &path)
{
    return QDir::cleanPath(QFileInfo(path).absoluteFilePath());
}

} // namespace

ResourceCache::ResourceCache(QObject *parent) : QObject(parent)
{
    m_sweep.setInterval(m_idleTimeout);
    connect(&m_sweep, &QTimer::timeout, this, &ResourceCache::releaseIdle);
}

ResourceCache::~ResourceCache() = default;

std::shared_ptr<const LoadedCharacter> ResourceCache::character(const QString &path,
                                                                FormatErrors &errors)
{
    return std::static_pointer_cast<const LoadedCharacter>(lookup(Kind::Character, path, errors));
}

std::shared_ptr<const anim::GestureCatalog> ResourceCache::catalog(const QString &path,
                                                                   FormatErrors &errors)
{
    return std::static_pointer_cast<const anim::GestureCatalog>(
        lookup(Kind::Catalog, path, errors));
}

std::shared_ptr<const void> ResourceCache::lookup(Kind kind, const QString &path,
                                                  FormatErrors &errors)
{
    const QString key = keyOf(path);
    QHash<QString, Entry> &entries = m_entries[int(kind)];
    QStringList staleKeys;
    {
        QMutexLocker lock(&m_mutex);
        const qint64 now = nowMs();
        releaseIdleLocked(now);
        if (auto it = entries.find(key); it != entries.end()) {
            if (!stale(*it)) {
                it->lastUsed = now;
                return it->value;
            }
            entries.erase(it);
            staleKeys << key;
        }
    }
    forgotten(staleKeys);

    // Load without the lock: a character takes a while, and other lookups go on.
    std::shared_ptr<const void> value;
    QStringList files;
    {
        detail::ReadRecorder recorder;
        if (kind == Kind::Character) {
            auto loaded = std::make_shared<LoadedCharacter>();
            if (loadCharacter(path, *loaded, errors)) value = std::move(loaded);
        } else {
            auto catalog = std::make_shared<anim::GestureCatalog>();
            if (loadCatalogOutline(path, *catalog, errors)) value = std::move(catalog);
        }
        files = recorder.files();
    }
    if (!value) return nullptr;
    // A folder is listed for its model file: a file added or removed there counts too.
    if (QFileInfo(key).isDir() && !files.contains(key)) files.prepend(key);
    Entry entry{value, stamp(files), nowMs()};
    {
        QMutexLocker lock(&m_mutex);
        if (auto it = entries.find(key); it != entries.end() && !stale(*it)) {
            it->lastUsed = entry.lastUsed;
            return it->value; // another thread stored it meanwhile
        }
        entries.insert(key, std::move(entry));
    }
    scheduleWatchSync();
    // The sweep runs where there is an event loop; elsewhere lookups sweep.
    if (!m_sweep.isActive() && QThread::currentThread() == thread() && thread()->eventDispatcher())
        m_sweep.start();
    return value;
}

QList<ResourceCache::FileStamp> ResourceCache::stamp(const QStringList &files)
{
    QList<FileStamp> out;
    out.reserve(files.size());
    for (const QString &f : files) {
        const QFileInfo info(f);
        FileStamp s;
        s.path = f;
        s.exists = info.exists();
        if (s.exists) {
            s.modified = info.lastModified();
            s.size = info.isDir() ? -1 : info.size();
        }
        out.append(std::move(s));
    }
    return out;
}

bool ResourceCache::stale(const Entry &e)
{
    for (const FileStamp &s : e.files) {
        const QFileInfo info(s.path);
        const bool exists = info.exists();
        if (exists != s.exists) return true;
        if (!exists) continue;
        if (info.lastModified() != s.modified || (info.isDir() ? -1 : info.size()) != s.size)
            return true;
    }
    return false;
}

void ResourceCache::invalidate(const QString &path)
{
    const QString p = keyOf(path);
    const QString inside = p + u'/';
    QStringList keys;
    {
        QMutexLocker lock(&m_mutex);
        for (QHash<QString, Entry> &entries : m_entries)
            for (auto it = entries.begin(); it != entries.end();) {
                bool match =
                    it.key() == p || it.key().startsWith(inside) || p.startsWith(it.key() + u'/');
                for (qsizetype f = 0; !match && f < it->files.size(); ++f)
                    match = it->files[f].path == p;
                if (match) {
                    keys << it.key();
                    it = entries.erase(it);
                } else {
                    ++it;
                }
            }
    }
    forgotten(keys);
}

QStringList ResourceCache::takeStale(const QString &file)
{
    QStringList keys;
    QMutexLocker lock(&m_mutex);
    for (QHash<QString, Entry> &entries : m_entries)
        for (auto it = entries.begin(); it != entries.end();) {
            bool reads = false;
            for (const FileStamp &s : it->files)
                reads = reads || s.path == file;
            if (reads && stale(*it)) {
                keys << it.key();
                it = entries.erase(it);
            } else {
                ++it;
            }
        }
    return keys;
}

void ResourceCache::forgotten(const QStringList &keys)
{
    if (keys.isEmpty()) return;
    m_generation.fetch_add(1, std::memory_order_acq_rel);
    scheduleWatchSync();
    // A character and its outline share a key: one signal for both.
    QStringList once = keys;
    once.removeDuplicates();
    for (const QString &k : once)
        Q_EMIT changed(k);
}

void ResourceCache::setIdleTimeout(int milliseconds)
{
    {
        QMutexLocker lock(&m_mutex);
        m_idleTimeout = std::max(0, milliseconds);
    }
    if (QThread::currentThread() == thread()) m_sweep.setInterval(std::max(1000, milliseconds));
}

int ResourceCache::idleTimeout() const
{
    QMutexLocker lock(&m_mutex);
    return m_idleTimeout;
}

void ResourceCache::releaseIdle()
{
    {
        QMutexLocker lock(&m_mutex);
        releaseIdleLocked(nowMs());
    }
    scheduleWatchSync();
}

void ResourceCache::releaseIdleLocked(qint64 now)
{
    for (QHash<QString, Entry> &entries : m_entries)
        for (auto it = entries.begin(); it != entries.end();) {
            if (it->value.use_count() == 1 && now - it->lastUsed >= m_idleTimeout)
                it = entries.erase(it);
            else
                ++it;
        }
}

int ResourceCache::entryCount() const
{
    QMutexLocker lock(&m_mutex);
    return int(m_entries[0].size() + m_entries[1].size());
}

void ResourceCache::setWatching(bool on)
{
    {
        QMutexLocker lock(&m_mutex);
        m_watching = on;
    }
    scheduleWatchSync();
}

QStringList ResourceCache::watchedFiles() const
{
    QMutexLocker lock(&m_mutex);
    if (!m_watcher) return {};
    return m_watcher->files() + m_watcher->directories();
}

void ResourceCache::scheduleWatchSync()
{
    if (QThread::currentThread() == thread()) {
        syncWatches();
        return;
    }
    {
        QMutexLocker lock(&m_mutex);
        if (m_syncPending) return;
        m_syncPending = true;
    }
    QMetaObject::invokeMethod(this, &ResourceCache::syncWatches, Qt::QueuedConnection);
}

void ResourceCache::syncWatches()
{
    QSet<QString> wanted;
    {
        QMutexLocker lock(&m_mutex);
        m_syncPending = false;
        if (m_watching)
            for (const QHash<QString, Entry> &entries : m_entries)
                for (const Entry &e : entries)
                    for (const FileStamp &s : e.files)
                        if (s.exists) wanted.insert(s.path);
        if (!m_watcher) {
            // A watcher needs an event loop to report anything.
            if (wanted.isEmpty() || !thread()->eventDispatcher()) return;
            m_watcher = new QFileSystemWatcher(this);
            connect(m_watcher, &QFileSystemWatcher::fileChanged, this, &ResourceCache::fileEvent);
            connect(m_watcher, &QFileSystemWatcher::directoryChanged, this,
                    &ResourceCache::fileEvent);
        }
    }
    QStringList remove;
    QSet<QString> have;
    for (const QString &f : m_watcher->files() + m_watcher->directories()) {
        if (wanted.contains(f))
            have.insert(f);
        else
            remove << f;
    }
    if (!remove.isEmpty()) m_watcher->removePaths(remove);
    QStringList add;
    for (const QString &f : std::as_const(wanted))
        if (!have.contains(f)) add << f;
    if (!add.isEmpty()) m_watcher->addPaths(add);
}

void ResourceCache::fileEvent(const QString &path)
{
    forgotten(takeStale(keyOf(path)));
    // A file replaced by a rename (an atomic save) is no longer watched: watch again.
    syncWatches();
}

} // namespace mpml3d::formats
