#pragma once

#include "documents/catalogdocument.h"
#include "documents/recovery.h"
#include "documents/scriptdocument.h"
#include "mpml/diagnostic.h"

#include <QHash>
#include <QObject>
#include <QUndoGroup>

#include <memory>

namespace mpml3d {
class ResourceLocator;
}
namespace mpml3d::formats {
class ResourceCache;
}
namespace mpml3d::player {
class Playback;
class PlayerObserver;
} // namespace mpml3d::player

namespace mpml3d::studio {

class Debugger;

/// What the user selected, shared by every view (the viewport, the inspector, the graph,
/// the curves, the adverb space).
struct Selection
{
    QString entity;         ///< an entity's name; empty: none
    QString joint;          ///< a joint of the entity's body; empty: the entity as a whole
    int activity = -1;      ///< an activity's id: its element's index in the checked document
    int gestureSample = -1; ///< a sample of the front catalog, by index; -1: none
    friend bool operator==(const Selection &, const Selection &) = default;
};

/// The IDE's model, GUI-free: the open documents and the front one, the selection, the
/// player and its playback, the resources. Views listen to it and to the documents, never to
/// each other; the main window only assembles them.
///
/// Play runs the check the front document already has: when the text changed since, the
/// play waits for the pending check (started at once) rather than parsing again, so what
/// plays is always the text as it is now, parsed once. It waits without blocking: the play
/// is remembered (pendingPlay()) and the run starts when the check arrives.
class Workspace : public QObject
{
    Q_OBJECT

public:
    /// `recoveryFolder` empty: the per-user one.
    explicit Workspace(const QString &recoveryFolder = {}, QObject *parent = nullptr);
    ~Workspace() override;

    editor::RecoveryStore &recovery() { return m_recovery; }

    // --- Documents ---------------------------------------------------------------------
    const QList<Document *> &documents() const { return m_documents; }
    /// A new untitled script, owned by the workspace.
    ScriptDocument *newScript();
    /// The open document of `path`, or the file read into a new one; null with the reason in
    /// `error`.
    ScriptDocument *open(const QString &path, QString *error);
    /// The open document of a file (by its absolute path), or null.
    Document *documentOf(const QString &path) const;
    /// Takes unsaved text back from the recovery store: into the file's document if it has
    /// no unsaved edits, else into a new one; the entry is then this document's. The unsaved
    /// animation files of a catalog (Entry::files) go back into its structured view
    /// (catalogOf()); one it does not name opens as a document of its own.
    ScriptDocument *recover(const editor::RecoveryStore::Entry &entry);
    /// Closes a document (a run of it stops; its recovery entry goes; it is deleted later).
    void close(Document *document);
    /// The document the user works on (the tab shown); its undo stack is undoGroup()'s
    /// active one.
    Document *front() const { return m_front; }
    void setFront(Document *document);
    /// The undo stacks of every document, the front one active: what Edit > Undo acts on.
    QUndoGroup *undoGroup() { return &m_undo; }

    // --- Catalogs ----------------------------------------------------------------------
    /// The structured view of a gesture catalog's document (what the adverb-space view
    /// edits): made on first use, for an editable document of this workspace whose text is
    /// a gestures file (a <Gestures> root), with catalogAdded(); the same one after that,
    /// whatever the text becomes. Null for any other document. The workspace owns it; it is
    /// deleted when its document closes (after documentClosing()).
    ///
    /// It sits on the document: its edits are commands on the document's undo stack, beside
    /// typing in the script editor; the document's text changes with each, and each change
    /// of the text (typing, undo, reload) reads the catalog again. Saving is the document's
    /// (Document::save, atomic): it writes the samples' animation files whose phases were
    /// edited too (the catalog document is its companion), and every file written reaches
    /// the resource cache and so the validator and a running player.
    CatalogDocument *catalogOf(Document *document);
    /// The structured view catalogOf() made for `document`, or null; makes none.
    CatalogDocument *existingCatalogOf(const Document *document) const;

    // --- Selection ---------------------------------------------------------------------
    const Selection &selection() const { return m_selection; }
    void select(const Selection &selection);
    /// An entity (and a joint of it; empty: the whole entity); an empty entity clears both.
    void selectJoint(const QString &entity, const QString &joint = {});
    void selectActivity(int activity);
    void selectGestureSample(int sample);

    // --- Navigation --------------------------------------------------------------------
    /// Asks the views to show a place of a document (a UTF-8 byte offset, or a 1-based
    /// line): it becomes the front document.
    void reveal(Document *document, qsizetype byteOffset);
    void revealLine(Document *document, int line);
    /// A value given to the running presentation as user input (the inspector's edits): the
    /// input recorder notes it.
    void noteInput(const QString &entity, const QString &state, const QString &valueText);

    // --- Playback ----------------------------------------------------------------------
    player::Playback *playback() const { return m_playback; }
    /// The document the last run came from (null if none or closed).
    ScriptDocument *playing() const { return m_playing; }
    /// The check that run plays: its document, plot and diagnostics.
    std::shared_ptr<const editor::Validation> playingCheck() const { return m_playingCheck; }
    struct PlayResult
    {
        bool started = false;
        bool pending = false;    ///< it waits for the check of the text (playAnswered() follows)
        QString file;            ///< what the diagnostics are about
        Diagnostics diagnostics; ///< why it did not start (errors of the script or input)
        QString message;         ///< a sentence for the status bar
    };
    /// Plays a script from its start (with the user input of `inputFile` if not empty),
    /// from its check of the text as it is now; refuses with the reason if it has errors.
    /// When that check has not arrived yet, the call returns at once with `pending` (and
    /// playPendingChanged()): the check is started now if its delay still runs, and when it
    /// arrives the run starts or is refused exactly as a play then would, announced by
    /// playAnswered(). Should the text change meanwhile, the play waits for the check of
    /// the newer text. One play waits at most: a later play() replaces it (a second Play
    /// of the same document just goes on waiting), a play that need not wait drops it.
    PlayResult play(ScriptDocument *document, const QString &inputFile = {});
    /// The document whose play waits for its check; null: none.
    ScriptDocument *pendingPlay() const { return m_pendingPlay; }
    /// Forgets the play that waits (playPendingChanged(nullptr)); no run starts for it.
    void cancelPendingPlay();
    /// Ends the run, and cancels a play that waits.
    void stop();
    /// The breakpoints and what they hit (issue 18).
    Debugger *debugger() const { return m_debugger; }
    /// Shows the run as it was (or will be) at `seconds`: the step at that time, reached by
    /// playing the run again from its start without pacing (Playback::seek) when it lies
    /// before the present, paused there. A rewind is announced like a new run
    /// (aboutToPlay(), runLoaded()) with seeking() true, so that the views take up the
    /// player played again; the selection stays. False when nothing plays.
    bool seek(double seconds);
    /// Within seek() (its steps, forward or played again).
    bool seeking() const { return m_seeking; }

    // --- Resources ---------------------------------------------------------------------
    /// Where characters are looked up for the workspace's documents.
    const std::shared_ptr<const ResourceLocator> &resources() const { return m_resources; }
    /// The characters and their catalogs that the validator, the player and the views read:
    /// a save here (Document::saved) or a change on disk makes every one of them use the
    /// new version. Every script is checked again when one changes (ResourceCache::changed).
    formats::ResourceCache *resourceCache() const { return m_cache.get(); }
    const std::shared_ptr<formats::ResourceCache> &sharedResourceCache() const { return m_cache; }

Q_SIGNALS:
    void documentAdded(mpml3d::studio::Document *document);
    /// Before a document goes: views of it close.
    void documentClosing(mpml3d::studio::Document *document);
    void frontChanged(mpml3d::studio::Document *document);
    /// catalogOf() made the structured view of a catalog's document.
    void catalogAdded(mpml3d::studio::Document *document, mpml3d::studio::CatalogDocument *catalog);
    /// A document's file was changed by another program (Document::changedOnDisk()).
    void documentChangedOnDisk(mpml3d::studio::Document *document);
    void selectionChanged(const mpml3d::studio::Selection &selection);
    void revealRequested(mpml3d::studio::Document *document, qsizetype byteOffset);
    void revealLineRequested(mpml3d::studio::Document *document, int line);
    void inputNoted(const QString &entity, const QString &state, const QString &valueText);
    /// A run of `document` is about to load: its first events come next.
    void aboutToPlay(mpml3d::studio::ScriptDocument *document);
    /// A run was loaded (playing() and playingCheck() are its).
    void runLoaded(mpml3d::studio::ScriptDocument *document);
    /// A play now waits for the check of `document`'s text; null: none waits any more (it
    /// was answered or cancelled).
    void playPendingChanged(mpml3d::studio::ScriptDocument *document);
    /// What became of a play that waited, once its check arrived (started, or why not).
    void playAnswered(const mpml3d::studio::Workspace::PlayResult &result);

private:
    void add(Document *document);
    void useResources(ScriptDocument *script);
    /// Plays `check` (of `document`'s text as it is now), or says why it cannot.
    PlayResult startRun(ScriptDocument *document,
                        const std::shared_ptr<const editor::Validation> &check,
                        const QString &inputFile);
    void setPendingPlay(ScriptDocument *document, const QString &inputFile);
    /// A check of `script` arrived: the play that waits for it starts now.
    void answerPendingPlay(ScriptDocument *script);

    editor::RecoveryStore m_recovery;
    std::shared_ptr<const ResourceLocator> m_resources;
    std::shared_ptr<formats::ResourceCache> m_cache;
    QList<Document *> m_documents;
    QHash<const Document *, CatalogDocument *> m_catalogs; ///< owned; by the document they view
    Document *m_front = nullptr;
    QUndoGroup m_undo;
    Selection m_selection;
    player::Playback *m_playback;
    ScriptDocument *m_playing = nullptr;
    std::shared_ptr<const editor::Validation> m_playingCheck;
    ScriptDocument *m_pendingPlay = nullptr;               ///< waits for its check
    QString m_pendingInput;                                ///< the input file of that play
    std::unique_ptr<player::PlayerObserver> m_diagnostics; ///< runtime diagnostics to lines
    Debugger *m_debugger = nullptr;
    bool m_seeking = false;
};

} // namespace mpml3d::studio

Q_DECLARE_METATYPE(mpml3d::studio::Selection)
Q_DECLARE_METATYPE(mpml3d::studio::Workspace::PlayResult)
