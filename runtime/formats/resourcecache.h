#pragma once

#include "formats/characterloader.h"

#include <QDateTime>
#include <QHash>
#include <QMutex>
#include <QObject>
#include <QStringList>
#include <QTimer>

#include <atomic>
#include <memory>

class QFileSystemWatcher;

namespace mpml3d::formats {

/// The characters and gesture catalogs that players, the validator and the views share,
/// loaded once and checked for change. There is no process-wide cache: whoever needs one
/// owns one (the IDE's workspace, one per command-line run) and hands it to the validator
/// (ValidatorOptions::cache), the player (Player::Options::cache) and the language service.
///
/// Entries are keyed by the absolute path they were looked up by (a character folder or a
/// gestures file) and remember the modification time and size of every file their load
/// read (the folder itself included). A lookup whose files changed (or one of which is
/// gone) loads again; so does one after invalidate(). An external change is seen without
/// a lookup too: a QFileSystemWatcher watches the files of the live entries, and changed()
/// tells who holds one that it is stale.
///
/// Memory: an entry that nobody but the cache holds is given back once it has not been
/// looked up for idleTimeout() (60 s unless set); every lookup and a timer in the cache's
/// thread sweep. What the cache holds is thus what its users hold plus what was used in the
/// last idleTimeout(). A failed load is not remembered.
///
/// Thread-safe: lookups may come from any thread (the IDE's checking thread, the GUI thread);
/// two threads that miss at once may both load, and the first entry stored wins. The
/// watcher and the timer live in the thread the cache belongs to.
class ResourceCache : public QObject
{
    Q_OBJECT

public:
    explicit ResourceCache(QObject *parent = nullptr);
    ~ResourceCache() override;

    /// The character at `path` (loadCharacter), nullptr with `errors` on failure.
    std::shared_ptr<const LoadedCharacter> character(const QString &path, FormatErrors &errors);
    /// The outline of the character at `path` (loadCatalogOutline: gesture names, adverbs,
    /// phases; no mesh file opened, no keyframe read), nullptr with `errors` on failure.
    std::shared_ptr<const anim::GestureCatalog> catalog(const QString &path, FormatErrors &errors);

    /// Forgets every entry that is keyed by `path`, read `path`, or lies in the folder
    /// `path`, and emits changed() for each: a save through the IDE calls it. Holders keep
    /// what they have; their next lookup loads the files again.
    void invalidate(const QString &path);

    /// Increases whenever an entry is found stale (invalidate(), a changed file seen by a
    /// lookup or the watcher): a player compares it each step, without a lookup, to learn
    /// that something it holds may have changed.
    quint64 generation() const { return m_generation.load(std::memory_order_acquire); }

    /// How long an entry nobody else holds stays after its last lookup; 0 gives such
    /// entries back at the next sweep.
    void setIdleTimeout(int milliseconds);
    int idleTimeout() const;
    /// Gives back the entries nobody else holds that were not looked up for idleTimeout().
    void releaseIdle();
    /// Entries held now (characters and catalogs).
    int entryCount() const;
    /// Whether changes are watched for (on by default; a one-shot command turns it off).
    void setWatching(bool on);
    /// The files watched now (absolute paths).
    QStringList watchedFiles() const;

Q_SIGNALS:
    /// The entry looked up by `path` (absolute, as the lookup made it) is stale: one of its
    /// files changed, or it was invalidated. Emitted from the thread that found out.
    void changed(const QString &path);

private:
    struct FileStamp
    {
        QString path;
        QDateTime modified;
        qint64 size = -1;
        bool exists = false;
    };
    struct Entry
    {
        std::shared_ptr<const void> value;
        QList<FileStamp> files;
        qint64 lastUsed = 0;
    };
    enum class Kind { Character, Catalog };

    std::shared_ptr<const void> lookup(Kind kind, const QString &path, FormatErrors &errors);
    static QList<FileStamp> stamp(const QStringList &files);
    static bool stale(const Entry &e);
    /// Removes stale or matching entries (under the lock) and returns their keys.
    QStringList takeStale(const QString &file);
    void forgotten(const QStringList &keys);
    void releaseIdleLocked(qint64 now);
    void scheduleWatchSync();
    void syncWatches();
    void fileEvent(const QString &path);

    mutable QMutex m_mutex;
    QHash<QString, Entry> m_entries[2]; ///< by Kind
    int m_idleTimeout = 60000;
    bool m_watching = true;
    bool m_syncPending = false;
    std::atomic<quint64> m_generation{0};
    QFileSystemWatcher *m_watcher = nullptr;
    QTimer m_sweep;
};

} // namespace mpml3d::formats
