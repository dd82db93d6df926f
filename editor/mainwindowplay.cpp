// The main window's side of Play: what a play became (it waits for its check, it started, or
// its errors keep it from starting), and the Run controls that say so.
#include "editor/adverbs/catalogpane.h"
#include "editor/graph/graphview.h"
#include "editor/problemspane.h"
#include "editor/scripteditor.h"
#include "mainwindow.h"
#include "player/playback.h"
#include "workspace/debugger.h"

#include <QAction>
#include <QDockWidget>
#include <QLabel>
#include <QMenu>
#include <QStatusBar>

namespace mpml3d::editor {

bool MainWindow::play(const QString &inputFile)
{
    ScriptEditor *e = currentEditor();
    if (!e) return false;
    if (e->isCatalog()) {
        // A gestures file is no presentation: F5 previews the gesture shown in the Adverb
        // space pane on its character, for the pane's probe.
        if (auto *d = findChild<QDockWidget *>(QStringLiteral("adverbs"))) d->raise();
        auto *pane = findChild<CatalogPane *>();
        if (!pane || !pane->catalog()) return false;
        const bool started = pane->startPreview(); // its message says what plays, or why not
        statusBar()->showMessage(pane->lastMessage(), 10000);
        return started;
    }
    // The text as it is now, unsaved edits included: the workspace plays its check.
    return showPlayResult(m_workspace->play(e->document(), inputFile));
}

bool MainWindow::showPlayResult(const studio::Workspace::PlayResult &r)
{
    if (r.pending) statusBar()->showMessage(r.message);
    if (r.started || r.pending) return true;
    m_stepOnLoad = false;
    ScriptEditor *e = currentEditor();
    if (!r.diagnostics.isEmpty()) {
        m_problems->setDiagnostics(r.file, r.diagnostics);
        if (auto *d = findChild<QDockWidget *>(QStringLiteral("problems"));
            d && e && r.file == e->path())
            d->raise();
    }
    statusBar()->showMessage(r.message, 6000);
    return false;
}

void MainWindow::showBreakpointHit(const studio::Debugger::Hit &hit)
{
    if (auto *d = findChild<QDockWidget *>(QStringLiteral("graph"))) d->raise();
    statusBar()->showMessage(hit.message());
}

void MainWindow::addDebugging(QMenu *run)
{
    auto show = [this](const QString &text) { statusBar()->showMessage(text, 10000); };
    connect(m_workspace->debugger(), &studio::Debugger::hit, this, &MainWindow::showBreakpointHit);
    connect(m_workspace->debugger(), &studio::Debugger::message, this, show);
    auto *graphView = findChild<graph::GraphView *>();
    if (!graphView) return;
    run->addSeparator();
    run->addActions(graphView->debugActions());
    connect(graphView, &graph::GraphView::message, this, show);
}

void MainWindow::updatePlaybackUi()
{
    const bool waiting = m_workspace->pendingPlay();
    m_playAction->setText(waiting                 ? tr("Waiting for the check\u2026")
                          : m_playback->running() ? tr("&Pause")
                                                  : tr("&Play"));
    m_stopAction->setEnabled(m_playback->loaded() || waiting); // Stop cancels the waiting play
    if (!waiting && statusBar()->currentMessage().startsWith(tr("Waiting for the check")))
        statusBar()->clearMessage();
    if (!m_playback->loaded()) m_clock->setText(tr(" stopped"));
}

} // namespace mpml3d::editor
