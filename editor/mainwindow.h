#pragma once

#include "documents/languageservice.h"
#include "documents/recovery.h"
#include "workspace/debugger.h"
#include "workspace/workspace.h"

#include <QMainWindow>

#include <functional>
#include <memory>

class QAction;
class QComboBox;
class QLabel;
class QMenu;
class QTabWidget;
class QTreeWidget;
class QListWidget;

namespace mpml3d::player {
class Playback;
class PlayerObserver;
} // namespace mpml3d::player
namespace mpml3d::viewport {
class ViewportWidget;
}

namespace mpml3d::editor {

class EventLog;
class FindBar;
class GestureTrigger;
class InputPanel;
class StateInspector;
class ProblemsPane;
class ScriptEditor;

/// The IDE's main window: documents in tabs in the centre; docks for the viewport, the
/// problems, the event log (the graph, adverb space and curve plots dock here later); File,
/// Edit, View, Run and Help menus. Layout and recent files are kept in QSettings.
class MainWindow : public QMainWindow
{
    Q_OBJECT

public:
    /// `recoveryFolder` empty: the per-user one.
    explicit MainWindow(const QString &recoveryFolder = {}, QWidget *parent = nullptr);
    ~MainWindow() override;

    /// Opens a file in a new tab (or shows its tab); false with a message on failure.
    bool open(const QString &path);
    /// Opens a shipped example (the first start's) as the user's own copy, so that saving
    /// never changes the shipped file: a copy in `folder` (empty: the user's documents,
    /// QStandardPaths::DocumentsLocation/MPML3D Studio), made once and from then on opened
    /// as the user left it. Where no copy can be made, the example's text opens as an
    /// untitled document (Save asks where). Returns its editor, null if the example is
    /// unreadable.
    ScriptEditor *openExampleCopy(const QString &example, QString folder = {});
    ScriptEditor *newDocument();
    ScriptEditor *currentEditor() const;
    int documentCount() const;
    ScriptEditor *editorAt(int i) const;

    /// Unsaved text that IDEs no longer running left behind (never another live
    /// instance's), newest first, and taking one back into a tab: the file's tab if it has
    /// no unsaved edits, else a tab of its own, so two recoveries of a file open side by side.
    QList<RecoveryStore::Entry> pendingRecoveries() { return m_workspace->recovery().entries(); }
    ScriptEditor *recover(const RecoveryStore::Entry &entry);
    /// Asks about each entry (at start): Recover opens it, Discard deletes it, Decide Later
    /// (also Escape) leaves it for the next start.
    void offerRecovery();

    bool save(ScriptEditor *e);
    bool saveAs(ScriptEditor *e, const QString &path);

    /// What to do when a file changed on disk: true reloads, false keeps the editor's
    /// text. By default the user is asked (askReload()).
    void setExternalChangeHandler(std::function<bool(ScriptEditor *)> handler)
    {
        m_externalChange = std::move(handler);
    }

    /// The model the views listen to: documents, selection, playback, resources.
    studio::Workspace *workspace() const { return m_workspace; }
    player::Playback *playback() const { return m_playback; }
    viewport::ViewportWidget *viewport() const { return m_viewport; }
    ProblemsPane *problems() const { return m_problems; }
    EventLog *eventLog() const { return m_eventLog; }
    StateInspector *inspector() const { return m_inspector; }
    InputPanel *inputPanel() const { return m_input; }
    GestureTrigger *gestureTrigger() const { return m_trigger; }
    FindBar *findBar() const { return m_find; }
    QTreeWidget *outline() const { return m_outline; }
    QListWidget *references() const { return m_references; }
    QStringList recentFiles() const;

    /// Plays the current document's text as it is now, unsaved edits included; false
    /// (and the problems shown) if it has errors. True when the run started, or when it
    /// waits for the check of the text (Workspace::pendingPlay(); the GUI goes on meanwhile
    /// and the run starts, or its errors show, when the check arrives).
    bool play(const QString &inputFile = {});
    /// Shows what became of a play (waiting, or the errors that keep it from starting);
    /// true when it started or waits.
    bool showPlayResult(const studio::Workspace::PlayResult &result);
    /// A breakpoint paused the run: the plot graph shows its node, the status bar says why.
    void showBreakpointHit(const studio::Debugger::Hit &hit);
    /// The graph view's debugger actions in the Run menu; the debugger's and the graph
    /// view's messages go to the status bar.
    void addDebugging(QMenu *run);

    /// Applies the preferences kept in QSettings (editor/fontSize, editor/validationDelay
    /// in ms, editor/autosaveDelay in ms) to every open document.
    void applyPreferences();
    void editPreferences();

protected:
    void closeEvent(QCloseEvent *e) override;
    /// S (in the viewport, or wherever a key is not taken) stops the agent's gesture.
    void keyPressEvent(QKeyEvent *e) override;

private:
    void buildMenus();
    void buildDocks();
    /// The view of a document the workspace took in: a tab of its own.
    void addEditor(studio::Document *document);
    ScriptEditor *editorOf(const studio::Document *document) const;
    bool closeTab(int index);
    void currentChanged();
    void showValidation();
    void updateRecent(const QString &path);
    void refreshRecentMenu();
    void updatePlaybackUi();
    void showScene();
    void showStill();
    void updateOutline();
    void showReferences(const QList<Occurrence> &found);
    /// The prompt for a file changed on disk: Reload or Keep, each said what it does; the
    /// default (Return) is Reload without unsaved edits, Keep with them.
    bool askReload(ScriptEditor *e);
    /// The playing document in the toolbar and the viewport's title.
    void showPlaying();
    /// F5 on a tab other than the playing one: asks whether to play that tab instead
    /// (and does); true if F5 goes on acting on the playing document.
    bool askSwitchRun();

    studio::Workspace *m_workspace;
    QTabWidget *m_tabs;
    viewport::ViewportWidget *m_viewport = nullptr;
    ProblemsPane *m_problems = nullptr;
    EventLog *m_eventLog = nullptr;
    StateInspector *m_inspector = nullptr;
    InputPanel *m_input = nullptr;
    GestureTrigger *m_trigger = nullptr;
    FindBar *m_find = nullptr;
    QTreeWidget *m_outline = nullptr;
    QListWidget *m_references = nullptr;
    player::Playback *m_playback = nullptr;
    studio::Document *m_referencesOf = nullptr; ///< the document the References pane lists
    QMenu *m_recentMenu = nullptr, *m_viewMenu = nullptr;
    QAction *m_playAction = nullptr, *m_stopAction = nullptr;
    bool m_stepOnLoad = false; ///< Step waits for its run: one step once it is loaded
    QComboBox *m_speed = nullptr;
    QLabel *m_clock = nullptr;
    QLabel *m_playingLabel = nullptr;
    std::function<bool(ScriptEditor *)> m_externalChange;
    QList<ScriptEditor *> m_askingReload; ///< a prompt is open (a second change waits for it)
};

} // namespace mpml3d::editor
