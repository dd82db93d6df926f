#include "workspace.h"

#include "debugger.h"

#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "player/inputscript.h"
#include "player/playback.h"

#include <QFileInfo>
#include <QThread>

#include <cmath>

#include <utility>

namespace mpml3d::studio {

Workspace::Workspace(const QString &recoveryFolder, QObject *parent)
    : QObject(parent), m_recovery(recoveryFolder), m_resources(std::make_shared<ResourceLocator>()),
      // A checking thread may hold the cache last: it is deleted in its own thread.
      m_cache(new formats::ResourceCache,
              [](formats::ResourceCache *c) {
                  if (QThread::currentThread() == c->thread())
                      delete c;
                  else
                      c->deleteLater();
              }),
      m_playback(new player::Playback(this))
{
    m_playback->setResourceCache(m_cache.get());
    // A character changed on disk or saved here: every script is checked again against it
    // (a running player takes it up by itself).
    connect(m_cache.get(), &formats::ResourceCache::changed, this, [this] {
        for (Document *d : std::as_const(m_documents))
            if (auto *script = qobject_cast<ScriptDocument *>(d))
                script->validator().checkNow(script->text());
    });
    // Runtime diagnostics (runaway loops, speech problems) go to their script lines.
    m_diagnostics =
        std::make_unique<player::DiagnosticObserver>([this](const player::DiagnosticEvent &ev) {
            if (m_playing) m_playing->addRuntimeDiagnostic(ev.line, ev.message);
        });
    m_playback->addObserver(m_diagnostics.get());
    m_debugger = new Debugger(this);
}

Workspace::~Workspace()
{
    delete std::exchange(m_debugger, nullptr); // it observes the playback
    // A catalog goes before the document it sits on (both are children: the documents
    // would go first).
    qDeleteAll(std::exchange(m_catalogs, {}));
    // The playback (a child) goes after this object's members: what it would still report
    // finds nobody.
    m_playback->disconnect(this);
    m_playback->stop();
}

void Workspace::useResources(ScriptDocument *script)
{
    script->validator().setResources(m_resources);
    script->validator().setResourceCache(m_cache);
}

void Workspace::add(Document *document)
{
    document->setParent(this);
    if (auto *script = qobject_cast<ScriptDocument *>(document)) {
        useResources(script);
        connect(script, &Document::checked, this, [this, script] { answerPendingPlay(script); });
    }
    m_documents << document;
    connect(document, &Document::saved, m_cache.get(), &formats::ResourceCache::invalidate);
    m_undo.addStack(document->undoStack());
    connect(document, &Document::changedOnDisk, this,
            [this, document] { Q_EMIT documentChangedOnDisk(document); });
    Q_EMIT documentAdded(document);
}

ScriptDocument *Workspace::newScript()
{
    auto *d = new ScriptDocument(&m_recovery);
    add(d);
    return d;
}

Document *Workspace::documentOf(const QString &path) const
{
    const QString absolute = QFileInfo(path).absoluteFilePath();
    for (Document *d : m_documents)
        if (!d->path().isEmpty() && d->path() == absolute) return d;
    return nullptr;
}

ScriptDocument *Workspace::open(const QString &path, QString *error)
{
    if (auto *open = qobject_cast<ScriptDocument *>(documentOf(path))) return open;
    auto *d = new ScriptDocument(&m_recovery);
    useResources(d);
    if (!d->load(path, error)) {
        delete d;
        return nullptr;
    }
    add(d);
    return d;
}

ScriptDocument *Workspace::recover(const editor::RecoveryStore::Entry &entry)
{
    // The file's document unless it has unsaved text (another recovery, the user's edits):
    // that is never written over.
    ScriptDocument *d = nullptr;
    const QString absolute = QFileInfo(entry.path).absoluteFilePath();
    for (Document *x : m_documents)
        if (!entry.path.isEmpty() && !x->hasUnsavedChanges() && x->path() == absolute && !d)
            d = qobject_cast<ScriptDocument *>(x);
    if (!d) d = newScript();
    d->restore(entry.path, entry.text);
    // The files saved with it (a catalog's animation files) take their unsaved text back;
    // one it no longer names comes back as a document of its own.
    if (!entry.files.isEmpty()) {
        CatalogDocument *catalog = catalogOf(d);
        const QStringList orphans =
            catalog ? catalog->restoreAnimationFiles(entry.files) : entry.files.keys();
        for (const QString &path : orphans) {
            ScriptDocument *own = newScript();
            own->restore(path, entry.files.value(path));
        }
    }
    d->autosaveNow();            // under the document's own id, with its files
    m_recovery.remove(entry.id); // the document keeps it under its own id from now on
    setFront(d);
    return d;
}

void Workspace::close(Document *document)
{
    if (!m_documents.contains(document)) return;
    Q_EMIT documentClosing(document);
    if (document == m_pendingPlay) cancelPendingPlay();
    if (document == m_playing) {
        m_playback->stop();
        m_playing = nullptr;
        m_playingCheck.reset();
    }
    delete m_catalogs.take(document); // before the document, whose text it reads
    document->discardRecovery();
    m_documents.removeAll(document);
    m_undo.removeStack(document->undoStack());
    if (document == m_front) setFront(nullptr);
    document->deleteLater();
}

CatalogDocument *Workspace::catalogOf(Document *document)
{
    if (CatalogDocument *c = existingCatalogOf(document)) return c;
    if (!document || !m_documents.contains(document) || document->isReadOnly() ||
        editor::rootElementName(document->text()) != u"Gestures")
        return nullptr;
    auto *catalog = new CatalogDocument(document, this);
    m_catalogs.insert(document, catalog);
    // An animation file written with the gestures file: the validator and a running player
    // read its new phases.
    connect(catalog, &CatalogDocument::animationSaved, m_cache.get(),
            &formats::ResourceCache::invalidate);
    // The gestures file's own check reads the animation files as a save would write them:
    // the unsaved ones as their text here, the others from disk. It runs again when one is
    // edited, written or read anew.
    if (auto *script = qobject_cast<ScriptDocument *>(document)) {
        auto recheck = [script, catalog] {
            script->validator().setUnsavedFiles(catalog->unsavedFiles());
            if (!script->isReadOnly()) script->validator().schedule(script->text());
        };
        connect(catalog, &CatalogDocument::animationSaved, script, recheck);
        connect(catalog, &CatalogDocument::animationTextChanged, script, recheck);
        connect(catalog, &CatalogDocument::phasesChanged, script, recheck);
        script->validator().setUnsavedFiles(catalog->unsavedFiles());
    }
    Q_EMIT catalogAdded(document, catalog);
    return catalog;
}

CatalogDocument *Workspace::existingCatalogOf(const Document *document) const
{
    return m_catalogs.value(document, nullptr);
}

void Workspace::setFront(Document *document)
{
    if (document == m_front) return;
    m_front = document;
    m_undo.setActiveStack(document ? document->undoStack() : nullptr);
    Q_EMIT frontChanged(document);
}

void Workspace::select(const Selection &selection)
{
    if (selection == m_selection) return;
    m_selection = selection;
    Q_EMIT selectionChanged(m_selection);
}

void Workspace::selectJoint(const QString &entity, const QString &joint)
{
    Selection s = m_selection;
    s.entity = entity;
    s.joint = entity.isEmpty() ? QString() : joint;
    select(s);
}

void Workspace::selectActivity(int activity)
{
    Selection s = m_selection;
    s.activity = std::max(activity, -1);
    select(s);
}

void Workspace::selectGestureSample(int sample)
{
    Selection s = m_selection;
    s.gestureSample = std::max(sample, -1);
    select(s);
}

void Workspace::reveal(Document *document, qsizetype byteOffset)
{
    if (!document || byteOffset < 0) return;
    setFront(document);
    Q_EMIT revealRequested(document, byteOffset);
}

void Workspace::revealLine(Document *document, int line)
{
    if (!document || line < 1) return;
    setFront(document);
    Q_EMIT revealLineRequested(document, line);
}

void Workspace::noteInput(const QString &entity, const QString &state, const QString &valueText)
{
    Q_EMIT inputNoted(entity, state, valueText);
}

Workspace::PlayResult Workspace::play(ScriptDocument *document, const QString &inputFile)
{
    if (!document) return {};
    if (!document->isReadOnly() && !document->checkOfCurrentText()) {
        setPendingPlay(document, inputFile);
        document->requestCheck(); // the worker parses; its result comes back as checked()
        PlayResult r;
        r.pending = true;
        r.file = document->path();
        r.message = tr("Waiting for the check of %1 to play it\u2026").arg(document->displayName());
        return r;
    }
    cancelPendingPlay();
    return startRun(document, document->isReadOnly() ? nullptr : document->validation(), inputFile);
}

void Workspace::setPendingPlay(ScriptDocument *document, const QString &inputFile)
{
    const bool changed = document != m_pendingPlay;
    m_pendingPlay = document;
    m_pendingInput = inputFile;
    if (changed) Q_EMIT playPendingChanged(document);
}

void Workspace::cancelPendingPlay()
{
    if (!m_pendingPlay) return;
    m_pendingPlay = nullptr;
    m_pendingInput.clear();
    Q_EMIT playPendingChanged(nullptr);
}

void Workspace::answerPendingPlay(ScriptDocument *script)
{
    // Only the check of the text as it is now: one of an older text (typed over since)
    // leaves the play waiting for the next.
    if (script != m_pendingPlay || !script->checkOfCurrentText()) return;
    const QString input = std::exchange(m_pendingInput, QString());
    m_pendingPlay = nullptr;
    Q_EMIT playPendingChanged(nullptr);
    const PlayResult r = startRun(script, script->validation(), input);
    Q_EMIT playAnswered(r);
}

Workspace::PlayResult Workspace::startRun(ScriptDocument *document,
                                          const std::shared_ptr<const editor::Validation> &check,
                                          const QString &inputFile)
{
    PlayResult r;
    r.file = document->path();
    if (!check || !check->result.document) {
        r.message = tr("%1 is not checked (it is not UTF-8 text): it cannot play.")
                        .arg(document->displayName());
        return r;
    }
    const QString root = editor::rootElementName(check->text);
    if (root != u"MPML3D") {
        Diagnostic d;
        d.severity = Severity::Error;
        d.code = QStringLiteral("not-a-presentation");
        const qsizetype at = std::max<qsizetype>(check->text.indexOf(u'<' + root), 0);
        d.range = check->result.document->sourceMap().range(at, at + 1 + root.size());
        d.message =
            root.isEmpty()
                ? tr("the document has no root element: a presentation starts with "
                     "<MPML3D>")
                : tr("a <%1> file is not a presentation: only an <MPML3D> script plays").arg(root);
        r.diagnostics << d;
    } else {
        r.diagnostics = check->result.diagnostics;
    }
    if (hasErrors(r.diagnostics)) {
        r.message = tr("Fix the errors first: the presentation cannot play.");
        return r;
    }
    player::InputScript input;
    if (!inputFile.isEmpty()) {
        Diagnostics d;
        if (!player::InputScript::loadChecked(inputFile, *check->result.document, input, d)) {
            r.file = inputFile;
            r.diagnostics = d;
            r.message = tr("The input file has errors.");
            return r;
        }
    }
    Q_EMIT aboutToPlay(document);
    document->setRuntimeDiagnostics({});
    m_playing = document;
    m_playingCheck = check;
    Selection s = m_selection; // the entities and activities of a new run
    s.entity.clear();
    s.joint.clear();
    s.activity = -1;
    select(s);
    m_debugger->prepare(document, check->result.plot);
    m_playback->load(check->result.plot, inputFile.isEmpty() ? nullptr : &input, true);
    r.started = true;
    r.diagnostics.clear();
    Q_EMIT runLoaded(document);
    return r;
}

bool Workspace::seek(double seconds)
{
    player::Player *p = m_playback->player();
    if (!p || !m_playing) return false;
    const double step = p->options().step > 0 ? p->options().step : 1.0 / 60;
    const auto steps = quint64(std::llround(std::max(0.0, seconds) / step));
    m_seeking = true;
    if (steps >= p->steps()) { // forward: it steps on
        m_playback->seek(steps);
    } else {
        Q_EMIT aboutToPlay(m_playing);
        m_playback->seek(steps);
        Q_EMIT runLoaded(m_playing);
    }
    m_seeking = false;
    return true;
}

void Workspace::stop()
{
    cancelPendingPlay();
    m_playback->stop();
}

} // namespace mpml3d::studio
