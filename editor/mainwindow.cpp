#include "mainwindow.h"

#include "audio/speechaudio.h"
#include "editor/adverbs/catalogpane.h"
#include "editor/adverbs/gesturepreview.h"
#include "editor/curves/curvesview.h"
#include "editor/curves/posedscene.h"
#include "editor/eventlog.h"
#include "editor/findbar.h"
#include "editor/gesturetrigger.h"
#include "editor/graph/breakpointgutter.h"
#include "editor/graph/graphview.h"
#include "editor/graph/sourcelink.h"
#include "editor/help/helpcontroller.h"
#include "editor/inputpanel.h"
#include "editor/problemspane.h"
#include "editor/scripteditor.h"
#include "editor/stateinspector.h"
#include "mpml/validator.h"
#include "player/inputscript.h"
#include "player/playback.h"
#include "viewport/playerscene.h"
#include "viewport/selection.h"
#include "viewport/viewportwidget.h"

#include <QApplication>
#include <QCloseEvent>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QDockWidget>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QKeyEvent>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QSettings>
#include <QSpinBox>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTabWidget>
#include <QTimer>
#include <QToolBar>
#include <QTreeWidget>
#include <QUrl>
#include <QVBoxLayout>

namespace mpml3d::editor {

namespace {

constexpr int kMaxRecent = 10;

} // namespace

MainWindow::MainWindow(const QString &recoveryFolder, QWidget *parent)
    : QMainWindow(parent), m_workspace(new studio::Workspace(recoveryFolder, this)),
      m_tabs(new QTabWidget)
{
    setWindowTitle(tr("MPML3D Studio"));
    m_tabs->setDocumentMode(true);
    m_tabs->setTabsClosable(true);
    m_tabs->setMovable(true);
    auto *centre = new QWidget;
    auto *column = new QVBoxLayout(centre);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(0);
    column->addWidget(m_tabs);
    m_find = new FindBar;
    column->addWidget(m_find);
    setCentralWidget(centre);
    connect(m_tabs, &QTabWidget::tabCloseRequested, this, &MainWindow::closeTab);
    connect(m_tabs, &QTabWidget::currentChanged, this, [this] {
        m_workspace->setFront(currentEditor() ? currentEditor()->document() : nullptr);
    });
    // The status bar from the start: made by its first message, it would push every dock
    // up under the pointer.
    statusBar();
    m_playback = m_workspace->playback();
    buildDocks();
    buildMenus();
    m_playback->addObserver(m_eventLog->observer());
    m_playback->addObserver(m_inspector->observer());
    // Speech is heard and paces the playback; what happens to the sound (no device, muted
    // at another speed) stays in a label at the right of the status bar.
    auto *sound = new audio::SpeechAudio(m_playback, this);
    auto *soundState = new QLabel;
    soundState->setObjectName(QStringLiteral("soundState"));
    statusBar()->addPermanentWidget(soundState);
    connect(sound, &audio::SpeechAudio::message, soundState, [soundState](const QString &text) {
        soundState->setText(text.section(u':', 0, 0));
        soundState->setToolTip(text);
    });
    connect(m_trigger, &GestureTrigger::message, this,
            [this](const QString &text) { statusBar()->showMessage(text, 8000); });
    connect(m_workspace, &studio::Workspace::documentAdded, this, &MainWindow::addEditor);
    connect(m_workspace, &studio::Workspace::documentClosing, this, [this](studio::Document *d) {
        if (d == m_referencesOf) {
            m_references->clear();
            m_referencesOf = nullptr;
        }
        if (ScriptEditor *e = editorOf(d)) {
            m_tabs->removeTab(m_tabs->indexOf(e));
            e->deleteLater();
        }
    });
    connect(m_workspace, &studio::Workspace::frontChanged, this, [this](studio::Document *d) {
        if (ScriptEditor *e = editorOf(d)) m_tabs->setCurrentWidget(e);
        currentChanged();
    });
    connect(m_workspace, &studio::Workspace::aboutToPlay, m_eventLog, &EventLog::clear);
    connect(m_workspace, &studio::Workspace::runLoaded, this, [this] {
        m_inspector->setPlayer(m_playback->player());
        m_input->setPresentation(m_workspace->playingCheck()->result.document, m_playback->player(),
                                 !m_workspace->seeking());
        m_trigger->setPlayer(m_playback->player());
        showPlaying();
        if (std::exchange(m_stepOnLoad, false)) m_playback->stepOnce();
    });
    connect(m_workspace, &studio::Workspace::playPendingChanged, this,
            &MainWindow::updatePlaybackUi);
    connect(m_workspace, &studio::Workspace::playAnswered, this,
            [this](const studio::Workspace::PlayResult &r) { showPlayResult(r); });
    connect(m_playback, &player::Playback::stepped, this, &MainWindow::showScene);
    connect(m_playback, &player::Playback::runningChanged, this, &MainWindow::updatePlaybackUi);
    connect(m_playback, &player::Playback::stopped, this, &MainWindow::updatePlaybackUi);
    connect(m_playback, &player::Playback::stopped, this, [this] {
        showPlaying();
        m_inspector->setPlayer(nullptr);
        if (!m_workspace->seeking()) m_input->setPresentation(nullptr, nullptr);
        m_trigger->setPlayer(nullptr);
    });
    connect(m_playback, &player::Playback::finished, this,
            [this] { statusBar()->showMessage(tr("The presentation has ended."), 5000); });
    QSettings settings;
    restoreGeometry(settings.value(QStringLiteral("window/geometry")).toByteArray());
    restoreState(settings.value(QStringLiteral("window/state")).toByteArray());
    if (!settings.contains(QStringLiteral("window/geometry"))) {
        resize(1400, 900);
        // The first layout, once the window has its size: a large viewport at the right
        // over the panels, the problems under the text, in proportion to the window.
        QTimer::singleShot(0, this, [this] {
            const int w = width(), h = height();
            resizeDocks({findChild<QDockWidget *>(QStringLiteral("viewport"))},
                        {std::max(360, w * 2 / 5)}, Qt::Horizontal);
            resizeDocks({findChild<QDockWidget *>(QStringLiteral("problems"))},
                        {std::clamp(h / 5, 120, 220)}, Qt::Vertical);
            resizeDocks({findChild<QDockWidget *>(QStringLiteral("viewport")),
                         findChild<QDockWidget *>(QStringLiteral("input"))},
                        {h * 11 / 20, h * 9 / 20}, Qt::Vertical);
        });
    }
    refreshRecentMenu();
    updatePlaybackUi();
    showPlaying();
}

MainWindow::~MainWindow()
{
    // The tabs and the workspace outlive this object's members while the children go:
    // what they would still report (a tab removed, a run stopped) finds nobody. The views
    // go before the documents they show.
    m_tabs->disconnect(this);
    m_playback->disconnect(this);
    m_workspace->disconnect(this);
    qDeleteAll(findChildren<ScriptEditor *>()); // closed ones waiting for deleteLater too
}

void MainWindow::buildDocks()
{
    // The right column (viewport over the panels) goes down to the status bar; the
    // problems and the log sit under the text only.
    setCorner(Qt::BottomRightCorner, Qt::RightDockWidgetArea);
    auto dock = [this](const QString &title, const QString &name, QWidget *w,
                       Qt::DockWidgetArea area) {
        auto *d = new QDockWidget(title, this);
        d->setObjectName(name);
        d->setWidget(w);
        addDockWidget(area, d);
        return d;
    };
    m_viewport = new viewport::ViewportWidget;
    QDockWidget *view =
        dock(tr("Viewport"), QStringLiteral("viewport"), m_viewport, Qt::RightDockWidgetArea);
    // S stops the gesture wherever the viewport is, docked or floating (a floating dock is
    // a window of its own: its keys never reach this one's keyPressEvent).
    auto *stopGesture = new QAction(tr("Stop the gesture"), view);
    stopGesture->setShortcut(Qt::Key_S);
    stopGesture->setShortcutContext(Qt::WidgetWithChildrenShortcut);
    connect(stopGesture, &QAction::triggered, this, [this] {
        if (m_playback->loaded()) m_trigger->stop();
    });
    view->addAction(stopGesture);
    connect(view, &QDockWidget::visibilityChanged, this, [this](bool shown) {
        if (shown && !m_playback->loaded()) showStill();
    });
    m_problems = new ProblemsPane;
    QDockWidget *problems =
        dock(tr("Problems"), QStringLiteral("problems"), m_problems, Qt::BottomDockWidgetArea);
    m_eventLog = new EventLog;
    QDockWidget *events =
        dock(tr("Event log"), QStringLiteral("events"), m_eventLog, Qt::BottomDockWidgetArea);
    tabifyDockWidget(problems, events);
    problems->raise();
    m_inspector = new StateInspector;
    QDockWidget *inspector =
        dock(tr("States"), QStringLiteral("states"), m_inspector, Qt::RightDockWidgetArea);
    m_input = new InputPanel;
    QDockWidget *input =
        dock(tr("User input"), QStringLiteral("input"), m_input, Qt::RightDockWidgetArea);
    m_trigger = new GestureTrigger(m_playback);
    QDockWidget *trigger =
        dock(tr("Gesture Trigger"), QStringLiteral("trigger"), m_trigger, Qt::RightDockWidgetArea);
    tabifyDockWidget(inspector, input);
    tabifyDockWidget(input, trigger);
    input->raise();
    m_outline = new QTreeWidget;
    m_outline->setHeaderHidden(true);
    QDockWidget *outline =
        dock(tr("Outline"), QStringLiteral("outline"), m_outline, Qt::LeftDockWidgetArea);
    m_references = new QListWidget;
    QDockWidget *refs = dock(tr("References"), QStringLiteral("references"), m_references,
                             Qt::BottomDockWidgetArea);
    tabifyDockWidget(events, refs);
    tabifyDockWidget(refs, dock(tr("Plot graph"), QStringLiteral("graph"),
                                new graph::GraphView(m_workspace), Qt::BottomDockWidgetArea));
    // Transition curves (issue 20): the cursor poses the agent while nothing runs.
    auto *curves = new curves::CurvesView(m_workspace);
    tabifyDockWidget(refs, dock(tr("Transition curves"), QStringLiteral("curves"), curves,
                                Qt::BottomDockWidgetArea));
    connect(curves, &curves::CurvesView::poseAt, this,
            [this](const QString &entity, const anim::Pose &pose) {
                if (!m_playback->running())
                    m_viewport->setScene(curves::posedScene(m_viewport->scene(), entity, pose));
            });
    problems->raise();
    outline->hide(); // View > Outline shows it
    // Beside the text of a gestures file: its gestures and adverb spaces (issue 19).
    auto *catalogPane = new CatalogPane(m_workspace);
    QDockWidget *adverbs =
        dock(tr("Adverb space"), QStringLiteral("adverbs"), catalogPane, Qt::LeftDockWidgetArea);
    adverbs->hide();
    connect(catalogPane, &CatalogPane::catalogShown, adverbs, &QDockWidget::setVisible);
    connect(catalogPane, &CatalogPane::message, this,
            [this](const QString &text) { statusBar()->showMessage(text, 6000); });
    // Its preview plays in the viewport while no presentation does.
    GesturePreview *preview = catalogPane->preview();
    connect(preview, &GesturePreview::sceneChanged, this, [this, preview] {
        if (!m_playback->loaded()) m_viewport->setScene(preview->scene());
    });
    connect(preview, &GesturePreview::activeChanged, this, [this, preview](bool on) {
        if (m_playback->loaded()) return;
        if (on) { // framed: the view may have been made for an empty scene
            m_viewport->setScene(preview->scene());
            m_viewport->frameAll();
            return;
        }
        m_viewport->setScene(viewport::PlayerScene{}); // until the front document's still
        showStill();
    });
    connect(m_playback, &player::Playback::started, preview, &GesturePreview::stop);
    // The views reach each other through the workspace only.
    connect(m_outline, &QTreeWidget::itemClicked, this, [this](QTreeWidgetItem *i) {
        m_workspace->reveal(m_workspace->front(), i->data(0, Qt::UserRole).toLongLong());
    });
    connect(m_references, &QListWidget::itemClicked, this, [this](QListWidgetItem *i) {
        // The references belong to the document they were found in, whichever tab is shown.
        m_workspace->reveal(m_referencesOf, i->data(Qt::UserRole).toLongLong());
    });
    connect(m_workspace, &studio::Workspace::revealRequested, this,
            [this](studio::Document *d, qsizetype offset) {
                if (ScriptEditor *e = editorOf(d)) e->goToOffset(offset);
            });
    connect(m_workspace, &studio::Workspace::revealLineRequested, this,
            [this](studio::Document *d, int line) {
                ScriptEditor *e = editorOf(d);
                if (!e) return;
                e->setCursorPosition(line - 1, 0);
                e->ensureLineVisible(line - 1);
                e->setFocus();
            });
    connect(m_inspector, &StateInspector::edited, m_workspace, &studio::Workspace::noteInput);
    connect(m_workspace, &studio::Workspace::inputNoted, m_input, &InputPanel::note);
    connect(m_input, &InputPanel::replayRequested, this,
            [this](const QString &file) { play(file); });
    connect(m_viewport->selection(), &viewport::Selection::changed, m_workspace,
            [this](const viewport::JointRef &r) {
                m_workspace->selectJoint(r.agent, QString::fromStdString(r.joint));
            });
    connect(m_workspace, &studio::Workspace::selectionChanged, this,
            [this](const studio::Selection &s) {
                m_viewport->selection()->select({s.entity, s.joint.toStdString()});
                if (!s.entity.isEmpty()) m_trigger->selectAgent(s.entity);
            });
    connect(m_problems, &ProblemsPane::jumpTo, this,
            [this](qsizetype offset) { m_workspace->reveal(m_workspace->front(), offset); });
    connect(m_problems, &ProblemsPane::fixRequested, this, [this](const Fix &fix) {
        ScriptEditor *e = currentEditor();
        if (!e) return;
        if (!e->document()->applyFix(fix))
            statusBar()->showMessage(
                tr("The text changed since it was checked; try again in a moment."), 4000);
        e->setFocus(); // typing (and Ctrl+Z) goes on in the text
    });
    connect(m_eventLog, &EventLog::jumpToLine, this, [this](int line) {
        m_workspace->revealLine(
            m_workspace->playing() ? m_workspace->playing() : m_workspace->front(), line);
    });
}

void MainWindow::buildMenus()
{
    QMenu *file = menuBar()->addMenu(tr("&File"));
    file->addAction(tr("&New"), QKeySequence::New, this, [this] { newDocument(); });
    file->addAction(tr("&Open..."), QKeySequence::Open, this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("Open"), QString(), tr("MPML3D files (*.mpml3d *.xml);;All files (*)"));
        if (!path.isEmpty()) open(path);
    });
    m_recentMenu = file->addMenu(tr("Open &Recent"));
    file->addAction(tr("&Save"), QKeySequence::Save, this, [this] { save(currentEditor()); });
    file->addAction(tr("Save &As..."), QKeySequence::SaveAs, this, [this] {
        if (ScriptEditor *e = currentEditor()) {
            const QString path = QFileDialog::getSaveFileName(this, tr("Save As"), e->path());
            if (!path.isEmpty()) saveAs(e, path);
        }
    });
    file->addAction(tr("&Close"), QKeySequence::Close, this,
                    [this] { closeTab(m_tabs->currentIndex()); });
    file->addSeparator();
    file->addAction(tr("&Quit"), QKeySequence::Quit, this, &QWidget::close);

    QMenu *edit = menuBar()->addMenu(tr("&Edit"));
    auto forward = [this](void (QsciScintilla::*fn)()) {
        return [this, fn] {
            if (ScriptEditor *e = currentEditor()) (e->*fn)();
        };
    };
    // The front document's undo stack, whichever widget has the focus.
    QAction *undo = m_workspace->undoGroup()->createUndoAction(this, tr("&Undo"));
    undo->setShortcuts(QKeySequence::Undo);
    edit->addAction(undo);
    QAction *redo = m_workspace->undoGroup()->createRedoAction(this, tr("&Redo"));
    redo->setShortcuts(QKeySequence::Redo);
    edit->addAction(redo);
    edit->addSeparator();
    edit->addAction(tr("Cu&t"), QKeySequence::Cut, this, forward(&QsciScintilla::cut));
    edit->addAction(tr("&Copy"), QKeySequence::Copy, this, forward(&QsciScintilla::copy));
    edit->addAction(tr("&Paste"), QKeySequence::Paste, this, forward(&QsciScintilla::paste));
    edit->addAction(tr("Select &All"), QKeySequence::SelectAll, this, [this] {
        if (ScriptEditor *e = currentEditor()) e->selectAll();
    });
    edit->addSeparator();
    edit->addAction(tr("Complete"), QKeySequence(Qt::CTRL | Qt::Key_Space), this, [this] {
        if (ScriptEditor *e = currentEditor()) e->complete();
    });
    edit->addAction(tr("Go to &Definition"), QKeySequence(Qt::Key_F12), this, [this] {
        if (ScriptEditor *e = currentEditor(); e && !e->goToDefinition())
            statusBar()->showMessage(tr("No name with a definition at the cursor."), 3000);
    });
    edit->addAction(tr("Find &References"), QKeySequence(Qt::SHIFT | Qt::Key_F12), this, [this] {
        if (ScriptEditor *e = currentEditor()) e->findReferences();
    });
    edit->addSeparator();
    edit->addAction(tr("&Find / Replace..."), QKeySequence::Find, this, [this] {
        m_find->setEditor(currentEditor());
        m_find->open();
    });
    edit->addAction(tr("Find &Next"), QKeySequence::FindNext, this, [this] {
        m_find->setEditor(currentEditor());
        m_find->findNext(true);
    });
    edit->addAction(tr("Find Pre&vious"), QKeySequence::FindPrevious, this, [this] {
        m_find->setEditor(currentEditor());
        m_find->findNext(false);
    });
    edit->addSeparator();
    QAction *preferences =
        edit->addAction(tr("Pr&eferences..."), this, &MainWindow::editPreferences);
    QList<QKeySequence> preferenceKeys = QKeySequence::keyBindings(QKeySequence::Preferences);
    if (!preferenceKeys.contains(QKeySequence(Qt::CTRL | Qt::Key_Comma)))
        preferenceKeys << QKeySequence(Qt::CTRL | Qt::Key_Comma);
    preferences->setShortcuts(preferenceKeys);

    m_viewMenu = menuBar()->addMenu(tr("&View"));
    for (QDockWidget *d : findChildren<QDockWidget *>())
        m_viewMenu->addAction(d->toggleViewAction());

    QMenu *run = menuBar()->addMenu(tr("&Run"));
    QToolBar *bar = addToolBar(tr("Run"));
    bar->setObjectName(QStringLiteral("run"));
    m_playAction = run->addAction(tr("&Play"), QKeySequence(Qt::Key_F5), this, [this] {
        if (m_workspace->pendingPlay()) return; // a second Play goes on waiting for the check
        if (m_playback->loaded() && m_workspace->playing() && m_workspace->front() &&
            m_workspace->front() != m_workspace->playing() && !askSwitchRun())
            return;
        if (m_playback->loaded() && !m_playback->running())
            m_playback->play();
        else if (m_playback->running())
            m_playback->pause();
        else
            play();
    });
    m_stopAction = run->addAction(tr("&Stop"), QKeySequence(Qt::SHIFT | Qt::Key_F5), this, [this] {
        m_stepOnLoad = false;
        m_workspace->stop(); // a play that waits too
    });
    QAction *step = run->addAction(tr("S&tep"), QKeySequence(Qt::Key_F10), this, [this] {
        if (m_playback->loaded()) return m_playback->stepOnce();
        m_stepOnLoad = true; // once the run is loaded (now or when its check arrives)
        if (!play()) m_stepOnLoad = false;
    });
    QAction *restart = run->addAction(tr("&Restart"), QKeySequence(Qt::CTRL | Qt::Key_F5), this,
                                      [this] { play(); });
    bar->addAction(m_playAction);
    bar->addAction(m_stopAction);
    bar->addAction(step);
    bar->addAction(restart);
    addDebugging(run); // breakpoints, Fire Now
    m_speed = new QComboBox;
    for (double s : player::kPlaybackSpeeds)
        m_speed->addItem(QStringLiteral("%1\u00d7").arg(s), s);
    m_speed->setCurrentIndex(m_speed->findData(1.0));
    m_speed->setToolTip(tr("Playback speed (0.1\u00d7 is slow motion)"));
    connect(m_speed, &QComboBox::currentIndexChanged, this,
            [this](int i) { m_playback->setSpeed(m_speed->itemData(i).toDouble()); });
    bar->addWidget(m_speed);
    m_clock = new QLabel;
    m_clock->setMinimumWidth(90);
    bar->addWidget(m_clock);
    m_playingLabel = new QLabel;
    m_playingLabel->setObjectName(QStringLiteral("playing"));
    m_playingLabel->setContentsMargins(8, 0, 8, 0);
    bar->addWidget(m_playingLabel);

    // Help (editor/help): the reference dock under F1, examples, templates in File, About.
    new HelpController(this, file);
}

ScriptEditor *MainWindow::newDocument()
{
    return editorOf(m_workspace->newScript());
}

void MainWindow::applyPreferences()
{
    const QSettings s;
    for (int i = 0; i < m_tabs->count(); ++i)
        editorAt(i)->setPreferences(s.value(QStringLiteral("editor/fontSize"), 10).toInt(),
                                    s.value(QStringLiteral("editor/validationDelay"), 250).toInt(),
                                    s.value(QStringLiteral("editor/autosaveDelay"), 2000).toInt());
}

void MainWindow::editPreferences()
{
    QDialog dialog(this);
    dialog.setWindowTitle(tr("Preferences"));
    QSettings s;
    auto *font = new QSpinBox;
    font->setRange(6, 48);
    font->setValue(s.value(QStringLiteral("editor/fontSize"), 10).toInt());
    auto *check = new QSpinBox;
    check->setRange(0, 5000);
    check->setSuffix(tr(" ms"));
    check->setValue(s.value(QStringLiteral("editor/validationDelay"), 250).toInt());
    auto *autosave = new QDoubleSpinBox;
    autosave->setRange(0.5, 15);
    autosave->setSuffix(tr(" s"));
    autosave->setValue(s.value(QStringLiteral("editor/autosaveDelay"), 2000).toInt() / 1000.0);
    auto *form = new QFormLayout(&dialog);
    form->addRow(tr("Editor font size"), font);
    form->addRow(tr("Check after typing pauses for"), check);
    autosave->setToolTip(tr("At most this long after the first unsaved edit, even while you "
                            "type, the text is kept where a crash cannot take it."));
    form->addRow(tr("Keep unsaved text for recovery within"), autosave);
    auto *buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    if (dialog.exec() != QDialog::Accepted) return;
    s.setValue(QStringLiteral("editor/fontSize"), font->value());
    s.setValue(QStringLiteral("editor/validationDelay"), check->value());
    s.setValue(QStringLiteral("editor/autosaveDelay"), int(autosave->value() * 1000));
    applyPreferences();
}

ScriptEditor *MainWindow::editorOf(const studio::Document *document) const
{
    for (int i = 0; i < m_tabs->count(); ++i)
        if (editorAt(i) && editorAt(i)->document() == document) return editorAt(i);
    return nullptr;
}

void MainWindow::addEditor(studio::Document *document)
{
    auto *script = qobject_cast<studio::ScriptDocument *>(document);
    if (!script) return;
    auto *e = new ScriptEditor(script);
    new SourceLink(e, m_workspace); // the caret and the selected activity follow each other
    new graph::BreakpointGutter(e, m_workspace);
    const int i = m_tabs->addTab(e, e->title());
    const QSettings s;
    e->setPreferences(s.value(QStringLiteral("editor/fontSize"), 10).toInt(),
                      s.value(QStringLiteral("editor/validationDelay"), 250).toInt(),
                      s.value(QStringLiteral("editor/autosaveDelay"), 2000).toInt());
    m_tabs->setCurrentIndex(i);
    // Every shortcut of the window works in the text too: QScintilla's own bindings of
    // those keys are taken away.
    QList<QKeySequence> keys;
    for (const QAction *a : findChildren<QAction *>())
        keys << a->shortcuts();
    e->releaseKeys(keys);
    connect(e, &ScriptEditor::titleChanged, this, [this, e] {
        const int k = m_tabs->indexOf(e);
        if (k >= 0) {
            m_tabs->setTabText(k, e->title());
            m_tabs->setTabToolTip(k, e->path());
        }
        showPlaying();
    });
    connect(e, &ScriptEditor::referencesFound, this, &MainWindow::showReferences);
    connect(script, &studio::Document::checked, this, [this, e] {
        if (e != currentEditor()) return;
        showValidation();
        updateOutline();
        if (!m_playback->loaded()) showStill();
    });
    connect(e, &ScriptEditor::changedOnDisk, this, [this, e] {
        if (m_askingReload.contains(e)) return; // the open prompt reloads the newest
        m_askingReload << e;
        const bool reload = m_externalChange ? m_externalChange(e) : askReload(e);
        m_askingReload.removeAll(e);
        QString error;
        if (reload && !e->reload(&error)) QMessageBox::warning(this, tr("Reload"), error);
        if (!reload) e->markUnsaved(); // the text here differs from the file now
    });
    e->setFocus();
}

bool MainWindow::askReload(ScriptEditor *e)
{
    const bool edits = e->hasUnsavedChanges();
    // The file that changed: the document's own, or a gestures file's animation files.
    QStringList files = e->document()->changedOnDiskFiles();
    if (files.isEmpty()) files << e->path();
    QString what =
        files.size() == 1
            ? tr("%1 was changed by another program.").arg(files.front())
            : tr("%1 were changed by another program.").arg(files.join(QStringLiteral(", ")));
    if (!files.contains(e->path()))
        what += u' ' + tr("It is an animation file of %1, whose phases you edit with it.")
                           .arg(QFileInfo(e->path()).fileName());
    QMessageBox box(QMessageBox::Question, tr("File changed on disk"), what, QMessageBox::NoButton,
                    this);
    box.setInformativeText(
        edits ? tr("You have unsaved edits here.\n\n"
                   "Reload: show the file as it is now. Your edits here are lost.\n"
                   "Keep: leave your text here, unsaved. Saving it replaces the other "
                   "program's change.")
              : tr("You have no unsaved edits here: reloading loses nothing.\n\n"
                   "Reload: show the file as it is now.\n"
                   "Keep: leave the old text here; it then counts as unsaved, and saving it "
                   "replaces the other program's change."));
    QPushButton *reload = box.addButton(tr("&Reload"), QMessageBox::AcceptRole);
    QPushButton *keep =
        box.addButton(edits ? tr("&Keep My Edits") : tr("&Keep Old Text"), QMessageBox::RejectRole);
    box.setDefaultButton(edits ? keep : reload); // Return never loses work
    box.setEscapeButton(keep);
    box.exec();
    return box.clickedButton() == reload;
}

bool MainWindow::open(const QString &path)
{
    const QString absolute = QFileInfo(path).absoluteFilePath();
    for (int i = 0; i < m_tabs->count(); ++i)
        if (editorAt(i)->path() == absolute) {
            m_tabs->setCurrentIndex(i);
            return true;
        }
    QString error;
    studio::ScriptDocument *d = m_workspace->open(absolute, &error);
    if (!d) {
        statusBar()->showMessage(error, 8000);
        QMessageBox::warning(this, tr("Open"), error);
        return false;
    }
    m_workspace->setFront(d);
    updateRecent(absolute);
    if (d->isReadOnly()) statusBar()->showMessage(d->readOnlyReason(), 8000);
    return true;
}

ScriptEditor *MainWindow::openExampleCopy(const QString &example, QString folder)
{
    if (folder.isEmpty()) {
        const QString docs = QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation);
        if (!docs.isEmpty()) folder = docs + QStringLiteral("/MPML3D Studio");
    }
    if (!folder.isEmpty()) {
        const QString copy = QDir(folder).filePath(QFileInfo(example).fileName());
        // A copy already there is the user's, edited or not: never copied over.
        const bool there =
            QFileInfo(copy).isFile() ||
            (QDir().mkpath(folder) && QFile::copy(example, copy) &&
             QFile::setPermissions(copy, QFileDevice::ReadOwner | QFileDevice::WriteOwner |
                                             QFileDevice::ReadGroup | QFileDevice::ReadOther));
        if (there && open(copy)) return currentEditor();
    }
    QFile f(example);
    if (!f.open(QIODevice::ReadOnly)) {
        QMessageBox::warning(this, tr("Open"),
                             QStringLiteral("%1: %2").arg(example, f.errorString()));
        return nullptr;
    }
    studio::ScriptDocument *d = m_workspace->newScript();
    d->resetText(QString::fromUtf8(f.readAll())); // the example as it ships: Save asks where
    statusBar()->showMessage(tr("%1 opened as an untitled copy.").arg(example), 8000);
    return editorOf(d);
}

ScriptEditor *MainWindow::recover(const RecoveryStore::Entry &entry)
{
    return editorOf(m_workspace->recover(entry));
}

void MainWindow::offerRecovery()
{
    const QList<RecoveryStore::Entry> entries = m_workspace->recovery().entries(); // newest first
    for (const RecoveryStore::Entry &entry : entries) {
        const QString name = entry.path.isEmpty() ? tr("an untitled document") : entry.path;
        int ofFile = 0, nth = 0;
        for (const RecoveryStore::Entry &other : entries)
            if (!entry.path.isEmpty() && other.path == entry.path) {
                ++ofFile;
                if (other.id == entry.id) nth = ofFile;
            }
        QMessageBox box(
            QMessageBox::Question, tr("Recover unsaved work"),
            tr("MPML3D Studio ended without saving %1 (last autosave %2).")
                .arg(name, QLocale().toString(entry.written.toLocalTime(), QLocale::ShortFormat)),
            QMessageBox::NoButton, this);
        box.setInformativeText(
            (ofFile > 1 ? tr("This is recovery %1 of %2 of this file, newest first; each opens "
                             "in a tab of its own.\n\n")
                              .arg(nth)
                              .arg(ofFile)
                        : QString()) +
            tr("Recover: open the unsaved text as a modified document; the file itself is "
               "unchanged.\nDecide Later: keep it for the next start.\nDiscard: delete it."));
        QPushButton *yes = box.addButton(tr("&Recover"), QMessageBox::AcceptRole);
        QPushButton *later = box.addButton(tr("Decide &Later"), QMessageBox::RejectRole);
        QPushButton *discard = box.addButton(tr("&Discard"), QMessageBox::DestructiveRole);
        box.setDefaultButton(yes);
        box.setEscapeButton(later);
        box.exec();
        if (box.clickedButton() == yes)
            recover(entry);
        else if (box.clickedButton() == discard)
            m_workspace->recovery().remove(entry.id);
        else
            m_workspace->recovery().release(entry.id);
    }
}

ScriptEditor *MainWindow::currentEditor() const
{
    return qobject_cast<ScriptEditor *>(m_tabs->currentWidget());
}

int MainWindow::documentCount() const
{
    return m_tabs->count();
}

ScriptEditor *MainWindow::editorAt(int i) const
{
    return qobject_cast<ScriptEditor *>(m_tabs->widget(i));
}

bool MainWindow::save(ScriptEditor *e)
{
    if (!e) return false;
    if (e->path().isEmpty()) {
        const QString path =
            QFileDialog::getSaveFileName(this, tr("Save As"), QStringLiteral("untitled.mpml3d"));
        return !path.isEmpty() && saveAs(e, path);
    }
    QString error;
    if (!e->save(&error)) {
        QMessageBox::warning(this, tr("Save"),
                             error +
                                 tr("\n\nThe file on disk is unchanged; your text is still here."));
        return false;
    }
    statusBar()->showMessage(tr("Saved %1").arg(e->path()), 3000);
    return true;
}

bool MainWindow::saveAs(ScriptEditor *e, const QString &path)
{
    QString error;
    if (!e->saveAs(path, &error)) {
        QMessageBox::warning(this, tr("Save As"), error + tr("\n\nYour text is still here."));
        return false;
    }
    updateRecent(e->path());
    return true;
}

bool MainWindow::closeTab(int index)
{
    ScriptEditor *e = editorAt(index);
    if (!e) return false;
    if (e->hasUnsavedChanges()) {
        const auto answer = QMessageBox::question(
            this, tr("Close"), tr("Save the changes to %1?").arg(e->displayName()),
            QMessageBox::StandardButtons(QMessageBox::Save | QMessageBox::Discard |
                                         QMessageBox::Cancel),
            QMessageBox::Save);
        if (answer == QMessageBox::Cancel) return false;
        if (answer == QMessageBox::Save && !save(e)) return false;
    }
    m_workspace->close(e->document()); // its tab goes with it
    return true;
}

void MainWindow::closeEvent(QCloseEvent *ev)
{
    while (m_tabs->count() > 0)
        if (!closeTab(0)) {
            ev->ignore();
            return;
        }
    QSettings settings;
    settings.setValue(QStringLiteral("window/geometry"), saveGeometry());
    settings.setValue(QStringLiteral("window/state"), saveState());
    ev->accept();
}

void MainWindow::keyPressEvent(QKeyEvent *e)
{
    if (e->key() == Qt::Key_S && e->modifiers() == Qt::NoModifier && m_playback->loaded()) {
        m_trigger->stop();
        return;
    }
    QMainWindow::keyPressEvent(e);
}

void MainWindow::currentChanged()
{
    showValidation();
    updateOutline();
    m_find->setEditor(currentEditor());
    if (!m_playback->loaded()) showStill();
    if (ScriptEditor *e = currentEditor()) setWindowTitle(tr("%1 - MPML3D Studio").arg(e->title()));
    showPlaying();
}

void MainWindow::showPlaying()
{
    // Which document the viewport, F5 and the docks act on: the playing one while a run
    // is loaded, whichever tab is shown; otherwise the current tab, as a still.
    QDockWidget *view = findChild<QDockWidget *>(QStringLiteral("viewport"));
    if (!m_playingLabel || !view) return;
    auto title = [view](const QString &text) {
        view->setWindowTitle(text);
        view->toggleViewAction()->setText(tr("Viewport")); // the View menu keeps its name
    };
    ScriptEditor *current = currentEditor();
    studio::ScriptDocument *playing = m_workspace->playing();
    if (m_playback->loaded() && playing) {
        m_playingLabel->setText(tr("Playing: %1").arg(playing->displayName()));
        m_playingLabel->setToolTip(playing->path());
        const bool elsewhere = current && current->document() != playing;
        title(elsewhere
                  ? tr("Viewport: %1 playing (not the file shown)").arg(playing->displayName())
                  : tr("Viewport: %1 playing").arg(playing->displayName()));
        return;
    }
    m_playingLabel->setText(tr("Not playing"));
    m_playingLabel->setToolTip(QString());
    if (!current) {
        title(tr("Viewport"));
        return;
    }
    const auto v = current->validation();
    title(v && hasErrors(v->result.diagnostics)
              ? tr("Viewport: %1 has errors, nothing to show").arg(current->displayName())
              : tr("Viewport: %1 (not playing)").arg(current->displayName()));
}

bool MainWindow::askSwitchRun()
{
    const QString playing = m_workspace->playing()->displayName(),
                  shown = currentEditor()->displayName();
    QMessageBox box(QMessageBox::Question, tr("Another document is playing"),
                    tr("%1 is playing, not %2 (the tab shown).").arg(playing, shown), {}, this);
    box.setInformativeText(tr("Play %1 stops %2 and plays the tab shown from its start; Go on "
                              "with %2 pauses or resumes it as F5 does.")
                               .arg(shown, playing));
    QPushButton *switchTo = box.addButton(tr("Play %1").arg(shown), QMessageBox::AcceptRole);
    QPushButton *goOn = box.addButton(tr("Go on with %1").arg(playing), QMessageBox::RejectRole);
    box.addButton(QMessageBox::Cancel);
    box.setDefaultButton(goOn);
    box.exec();
    if (box.clickedButton() == switchTo) {
        play();
        return false;
    }
    return box.clickedButton() == goOn;
}

void MainWindow::showValidation()
{
    ScriptEditor *e = currentEditor();
    if (e && !e->readOnlyReason().isEmpty()) {
        m_problems->setNotChecked(
            tr("Not checked: the file is not UTF-8 text (the banner above it says why)"));
        return;
    }
    const auto v = e ? e->validation() : nullptr;
    m_problems->setDiagnostics(e ? e->path() : QString(),
                               v ? v->result.diagnostics : Diagnostics{});
}

QStringList MainWindow::recentFiles() const
{
    return QSettings().value(QStringLiteral("recentFiles")).toStringList();
}

void MainWindow::updateRecent(const QString &path)
{
    QStringList recent = recentFiles();
    recent.removeAll(path);
    recent.prepend(path);
    while (recent.size() > kMaxRecent)
        recent.removeLast();
    QSettings().setValue(QStringLiteral("recentFiles"), recent);
    refreshRecentMenu();
}

void MainWindow::refreshRecentMenu()
{
    m_recentMenu->clear();
    for (const QString &path : recentFiles())
        m_recentMenu->addAction(path, this, [this, path] { open(path); });
    m_recentMenu->setEnabled(!m_recentMenu->isEmpty());
}

void MainWindow::showStill()
{
    // While nothing plays, the viewport shows the scene as the current text sets it up
    // (a player built, not started: 3.5 ms for 5,000 lines, so only while it is seen).
    if (!m_viewport->isVisible()) return;
    if (const auto *pane = findChild<CatalogPane *>(); pane && pane->preview()->active()) {
        m_viewport->setScene(pane->preview()->scene()); // a gesture previewed
        return;
    }
    ScriptEditor *e = currentEditor();
    const auto v = e ? e->validation() : nullptr;
    showPlaying();
    if (!v || hasErrors(v->result.diagnostics) || !v->result.plot) {
        // Not the previous document's scene: an empty one, and the title says why.
        if (v) m_viewport->setScene(viewport::PlayerScene{});
        return;
    }
    player::Player::Options options;
    options.cache = m_workspace->resourceCache();
    const player::Player still(v->result.plot, options);
    m_viewport->setScene(viewport::PlayerScene::of(still));
}

void MainWindow::showScene()
{
    player::Player *p = m_playback->player();
    if (!p) return;
    m_viewport->setScene(viewport::PlayerScene::of(*p));
    m_clock->setText(QStringLiteral(" %1 s").arg(p->time(), 0, 'f', 2));
}

void MainWindow::updateOutline()
{
    m_outline->clear();
    ScriptEditor *e = currentEditor();
    const auto v = e ? e->validation() : nullptr;
    if (!v) return;
    // Entities (with their state parameters), tasks and perceptions, where they are defined.
    auto *entities = new QTreeWidgetItem(m_outline, {tr("Entities")});
    auto *tasks = new QTreeWidgetItem(m_outline, {tr("Tasks")});
    auto *perceptions = new QTreeWidgetItem(m_outline, {tr("Perceptions")});
    QHash<QString, QTreeWidgetItem *> entityItems;
    for (const Occurrence &o : v->names) {
        if (!o.definition) continue;
        QTreeWidgetItem *parent = nullptr;
        QString text = o.label.section(u' ', 1);
        if (o.key.startsWith(u"entity:")) {
            parent = entities;
        } else if (o.key.startsWith(u"state:")) {
            parent = entityItems.value(text.section(u'.', 0, 0), entities);
            text = text.section(u'.', 1);
        } else if (o.label.startsWith(u"task ")) {
            parent = tasks;
        } else if (o.label.startsWith(u"perception ")) {
            parent = perceptions;
        }
        if (!parent) continue;
        auto *item = new QTreeWidgetItem(parent, {text});
        item->setData(0, Qt::UserRole, qlonglong(v->byteOffset(o.begin)));
        if (parent == entities) entityItems.insert(text, item);
    }
    m_outline->expandAll();
}

void MainWindow::showReferences(const QList<Occurrence> &found)
{
    m_references->clear();
    ScriptEditor *e = qobject_cast<ScriptEditor *>(sender());
    if (!e) e = currentEditor();
    m_referencesOf = e ? e->document() : nullptr;
    const auto v = e ? e->validation() : nullptr;
    if (!v) return;
    for (const Occurrence &o : found) {
        const SourcePos at = v->result.document->sourceMap().pos(o.begin);
        const QString line = v->text.mid(o.begin - (at.column - 1)).section(u'\n', 0, 0).trimmed();
        auto *item =
            new QListWidgetItem(QStringLiteral("%1:%2  %3%4")
                                    .arg(at.line)
                                    .arg(at.column)
                                    .arg(o.definition ? tr("(definition) ") : QString(), line));
        item->setData(Qt::UserRole, qlonglong(at.offset));
        m_references->addItem(item);
    }
    if (auto *d = findChild<QDockWidget *>(QStringLiteral("references"))) d->raise();
    statusBar()->showMessage(tr("%n occurrences of %1", nullptr, int(found.size()))
                                 .arg(found.isEmpty() ? QString() : found.front().label),
                             4000);
}

} // namespace mpml3d::editor
