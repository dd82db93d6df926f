#include "livevalidator.h"

#include "anim/catalog.h"
#include "anim/clip.h"
#include "anim/model.h"
#include "formats/catalogcheck.h"
#include "formats/nativeformats.h"
#include "formats/resourcecache.h"
#include "mpml/catalogdiagnostics.h"
#include "mpml/resources.h"

#include <QCoreApplication>
#include <QDir>
#include <QFileInfo>
#include <QThreadPool>

#include <condition_variable>
#include <mutex>

namespace mpml3d::editor {

namespace {

void addCommandTokens(const Document &doc, const script::Command &c,
                      std::vector<std::pair<script::Span, TokenKind>> &out)
{
    out.emplace_back(c.entitySpan, TokenKind::Entity);
    out.emplace_back(c.nameSpan, TokenKind::Command);
    for (const script::Argument &a : c.args) {
        if (!a.name.isEmpty()) out.emplace_back(a.nameSpan, TokenKind::Keyword);
        switch (a.value.kind) {
        case script::Value::Kind::String:
            out.emplace_back(a.value.span, TokenKind::String);
            break;
        case script::Value::Kind::Number:
            out.emplace_back(a.value.span, TokenKind::Number);
            break;
        case script::Value::Kind::Bool:
            out.emplace_back(a.value.span, TokenKind::Keyword);
            break;
        case script::Value::Kind::Identifier:
            out.emplace_back(a.value.span, TokenKind::Entity);
            break;
        case script::Value::Kind::None:
            break;
        }
    }
    Q_UNUSED(doc);
}

} // namespace

LiveValidator::LiveValidator(QObject *parent)
    : QObject(parent), m_resources(std::make_shared<ResourceLocator>()),
      m_alive(std::make_shared<bool>(true))
{
    m_timer.setSingleShot(true);
    m_timer.setInterval(250);
    connect(&m_timer, &QTimer::timeout, this, &LiveValidator::start);
}

LiveValidator::~LiveValidator()
{
    *m_alive = false; // a worker still running drops its result
}

void LiveValidator::schedule(const QString &text)
{
    m_pending = text;
    ++m_generation;
    m_timer.start();
}

void LiveValidator::checkNow(const QString &text)
{
    m_pending = text;
    ++m_generation;
    m_timer.stop();
    start();
}

/// One check on the worker: its result, handed over under the mutex.
struct LiveValidator::Job
{
    std::mutex mutex;
    std::condition_variable done;
    std::shared_ptr<const Validation> result; ///< set once, by the worker
    bool settled = false;                     ///< GUI thread only
};

void LiveValidator::start()
{
    const quint64 generation = m_generation;
    const QString text = m_pending, fileName = m_fileName;
    auto resources = m_resources;
    auto cache = m_cache;
    const QMap<QString, QString> unsaved = m_unsaved;
    auto alive = m_alive;
    auto job = std::make_shared<Job>();
    m_newest = job;
    ++m_running;
    QThreadPool::globalInstance()->start(
        [this, generation, text, fileName, resources, cache, unsaved, alive, job] {
            auto v = std::make_shared<const Validation>(
                run(generation, text, fileName, resources.get(), cache.get(), unsaved));
            {
                const std::lock_guard lock(job->mutex);
                job->result = v;
            }
            job->done.notify_all();
            // Delivered through the application object, which outlives the validator: `alive`
            // tells on the GUI thread whether the validator still exists.
            QMetaObject::invokeMethod(
                QCoreApplication::instance(),
                [this, job, alive] {
                    if (*alive) settle(job);
                },
                Qt::QueuedConnection);
        });
}

void LiveValidator::settle(const std::shared_ptr<Job> &job)
{
    if (job->settled) return;
    job->settled = true;
    --m_running;
    if (job->result->generation == m_generation) Q_EMIT finished(job->result);
}

void LiveValidator::flush()
{
    if (!m_timer.isActive()) return;
    m_timer.stop();
    start();
}

std::shared_ptr<const Validation> LiveValidator::waitForNewest()
{
    flush();
    const std::shared_ptr<Job> job = m_newest;
    if (!job) return nullptr;
    {
        std::unique_lock lock(job->mutex);
        job->done.wait(lock, [&] { return job->result != nullptr; });
    }
    settle(job);
    return job->result;
}

qsizetype utf16Index(const QString &text, qsizetype byteOffset)
{
    qsizetype bytes = 0;
    for (qsizetype i = 0; i < text.size(); ++i) {
        if (bytes >= byteOffset) return i;
        const char16_t c = text[i].unicode();
        if (QChar::isHighSurrogate(c) && i + 1 < text.size()) {
            bytes += 4;
            ++i;
        } else {
            bytes += c < 0x80 ? 1 : c < 0x800 ? 2 : 3;
        }
    }
    return text.size();
}

QString rootElementName(const QString &text)
{
    qsizetype i = 0;
    for (;;) {
        i = text.indexOf(u'<', i);
        if (i < 0 || i + 1 >= text.size()) return {};
        // The XML declaration, processing instructions, comments and the doctype come first.
        const QChar next = text[i + 1];
        const char *end = text.mid(i, 4) == u"<!--" ? "-->"
                          : next == u'?'            ? "?>"
                          : next == u'!'            ? ">"
                                                    : nullptr;
        if (!end) break;
        const qsizetype close = text.indexOf(QLatin1String(end), i + 2);
        if (close < 0) return {};
        i = close + qsizetype(qstrlen(end));
    }
    qsizetype e = i + 1;
    while (e < text.size() && (text[e].isLetterOrNumber() || text[e] == u'_' || text[e] == u'-' ||
                               text[e] == u'.' || text[e] == u':'))
        ++e;
    return text.mid(i + 1, e - i - 1);
}

namespace {

/// A gesture catalog, model, mesh or animation file: checked by the native formats'
/// reader; its errors become diagnostics at their line and column.
bool checkNativeFormat(const QString &root, const QString &text, const QString &fileName,
                       const QMap<QString, QString> &unsaved, CheckResult &out)
{
    const QByteArray xml = text.toUtf8();
    formats::FormatErrors errors;
    if (root == u"Gestures") {
        // The catalog's checks, with the files it names read beside it once it has a file.
        const bool onDisk = QFileInfo(fileName).isAbsolute();
        formats::CatalogFileReader read;
        if (onDisk) read = formats::catalogFilesBeside(fileName);
        if (onDisk && !unsaved.isEmpty()) {
            // Unsaved texts stand in for their files; the rest is read as the disk has it.
            const QDir folder = QFileInfo(fileName).absoluteDir();
            read = [disk = std::move(read), unsaved, folder](const QString &name, QByteArray &bytes,
                                                             QString *why, bool *missing) {
                const auto it = unsaved.constFind(QDir::cleanPath(folder.absoluteFilePath(name)));
                if (it == unsaved.constEnd()) return disk(name, bytes, why, missing);
                bytes = it->toUtf8();
                return true;
            };
        }
        CatalogCheck c = checkCatalogText(text, fileName, read);
        out.document = std::move(c.document);
        out.diagnostics = std::move(c.diagnostics);
        out.omitted = c.omitted;
        return true;
    }
    if (root == u"Animation") {
        anim::Clip clip;
        formats::parseAnimation(xml, fileName, clip, errors);
    } else if (root == u"Mesh") {
        anim::Mesh mesh;
        formats::parseMesh(xml, fileName, mesh, errors);
    } else if (root == u"Model") {
        anim::Model model;
        QStringList meshes;
        formats::parseModel(xml, fileName, model, meshes, errors);
    } else {
        return false;
    }
    auto doc = std::make_shared<Document>();
    doc->fileName = fileName;
    doc->text = text;
    for (const formats::FormatError &e : errors) {
        Diagnostic d;
        const qsizetype at = doc->sourceMap().indexOf(std::max(1, e.line), std::max(1, e.column));
        d.range =
            doc->sourceMap().range(std::max<qsizetype>(at, 0), std::max<qsizetype>(at, 0) + 1);
        d.code = QStringLiteral("format");
        d.message = e.message;
        out.diagnostics << d;
    }
    out.document = doc;
    return true;
}

} // namespace

Validation LiveValidator::run(quint64 generation, const QString &text, const QString &fileName,
                              const ResourceLocator *resources, formats::ResourceCache *cache,
                              const QMap<QString, QString> &unsavedFiles)
{
    Validation v;
    v.generation = generation;
    v.text = text;
    if (checkNativeFormat(rootElementName(text), text, fileName, unsavedFiles, v.result)) return v;
    v.result = checkText(text, fileName, resources, cache);
    const Document &doc = *v.result.document;
    std::vector<std::pair<script::Span, TokenKind>> spans;
    for (const Element &e : doc.elements) {
        if (e.command) addCommandTokens(doc, *e.command, spans);
        for (const Attribute &a : e.attributes)
            if (a.eventRefs)
                for (const script::EventRef &r : *a.eventRefs)
                    spans.emplace_back(r.span, TokenKind::Reference);
    }
    v.names = occurrences(*v.result.plot);
    v.tokens.reserve(spans.size());
    for (const auto &[span, kind] : spans)
        if (span.end > span.begin)
            v.tokens.push_back({doc.sourceMap().pos(span.begin).offset,
                                doc.sourceMap().pos(span.end).offset, kind});
    return v;
}

} // namespace mpml3d::editor
