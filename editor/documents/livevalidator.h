#pragma once

#include "documents/languageservice.h"
#include "mpml/validator.h"

#include <QMap>
#include <QObject>
#include <QTimer>

#include <memory>
#include <vector>

namespace mpml3d {
class ResourceLocator;
namespace formats {
class ResourceCache;
}
} // namespace mpml3d

namespace mpml3d::editor {

/// What the editor colours inside command text and event references.
enum class TokenKind { Entity, Command, String, Number, Keyword, Reference };

/// One coloured run, in UTF-8 byte offsets of the text that was checked.
struct Token
{
    qsizetype begin = 0, end = 0;
    TokenKind kind = TokenKind::Entity;
};

/// The name of a document's root element ("" if the text has none yet): tells a
/// presentation from a gesture catalog, model, mesh or animation file.
QString rootElementName(const QString &text);

/// The UTF-16 index in `text` of a UTF-8 byte offset into it (what diagnostics and the
/// editor widget count in); the text's length for an offset at or past its end.
qsizetype utf16Index(const QString &text, qsizetype byteOffset);

/// The outcome of checking one version of the text.
struct Validation
{
    quint64 generation = 0;
    QString text;              ///< the text that was checked
    CheckResult result;        ///< its document and diagnostics
    std::vector<Token> tokens; ///< command-text colouring
    QList<Occurrence> names;   ///< every name's definition and uses (UTF-16 indices)

    /// The UTF-8 byte offset of a UTF-16 index of `text`.
    qsizetype byteOffset(qsizetype index) const
    {
        return result.document->sourceMap().pos(index).offset;
    }
};

/// Validation while typing: schedule() restarts a short debounce; then the text is checked
/// on a worker thread (parser, validator and colouring tokens), and finished() delivers the
/// result on the GUI thread. A result for text that has changed since is dropped, so what
/// arrives always belongs to the newest text the editor had when it was checked.
class LiveValidator : public QObject
{
    Q_OBJECT

public:
    explicit LiveValidator(QObject *parent = nullptr);
    ~LiveValidator() override;

    void setDelay(int milliseconds) { m_timer.setInterval(milliseconds); }
    void setFileName(const QString &name) { m_fileName = name; }
    /// The characters and catalogs the checks read (by default the standard folders).
    void setResources(std::shared_ptr<const ResourceLocator> resources)
    {
        m_resources = std::move(resources);
    }
    /// The text changed: check it after the delay (the latest text wins).
    void schedule(const QString &text);
    /// Checks now, without the delay.
    void checkNow(const QString &text);
    /// The generation of the newest scheduled text.
    quint64 generation() const { return m_generation; }
    /// Whether a check is waiting or running.
    bool busy() const { return m_timer.isActive() || m_running > 0; }
    /// Starts the check of the newest scheduled text now if its delay still runs; returns at
    /// once (finished() brings the result).
    void flush();
    /// The check of the newest scheduled text: starts it now if its delay still runs, waits
    /// for the worker (blocking the caller) and delivers it through finished() at once.
    /// Null if nothing was ever scheduled.
    std::shared_ptr<const Validation> waitForNewest();

    /// Gesture catalogs come from `cache` (shared with the player and the views; null: each
    /// check reads them).
    void setResourceCache(std::shared_ptr<formats::ResourceCache> cache)
    {
        m_cache = std::move(cache);
    }
    const std::shared_ptr<formats::ResourceCache> &resourceCache() const { return m_cache; }
    /// Files the checks read as this text rather than from disk (absolute path to text): a
    /// gestures file's unsaved animation files (CatalogDocument::unsavedFiles()), so that its
    /// check is of what a save would write. Takes effect with the next check.
    void setUnsavedFiles(QMap<QString, QString> files) { m_unsaved = std::move(files); }
    const QMap<QString, QString> &unsavedFiles() const { return m_unsaved; }

    /// The check itself, as the worker runs it (tests and benchmarks call it directly).
    static Validation run(quint64 generation, const QString &text, const QString &fileName,
                          const ResourceLocator *resources, formats::ResourceCache *cache = nullptr,
                          const QMap<QString, QString> &unsavedFiles = {});

Q_SIGNALS:
    void finished(const std::shared_ptr<const mpml3d::editor::Validation> &validation);

private:
    struct Job;
    void start();
    /// The result of a job, on the GUI thread: counted off and delivered once.
    void settle(const std::shared_ptr<Job> &job);

    QTimer m_timer;
    std::shared_ptr<Job> m_newest; ///< the job of the newest text started
    QString m_pending, m_fileName;
    quint64 m_generation = 0;
    int m_running = 0;
    std::shared_ptr<const ResourceLocator> m_resources;
    std::shared_ptr<formats::ResourceCache> m_cache;
    QMap<QString, QString> m_unsaved;
    std::shared_ptr<bool> m_alive;
};

} // namespace mpml3d::editor
