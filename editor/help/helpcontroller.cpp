#include "helpcontroller.h"

#include "helpdock.h"
#include "helptopic.h"
#include "templates.h"

#include "editor/mainwindow.h"
#include "editor/scripteditor.h"
#include "mpml/datadirs.h"

#include <Qsci/qsciglobal.h>

#include <QApplication>
#include <QDir>
#include <QDockWidget>
#include <QMenu>
#include <QMenuBar>
#include <QMessageBox>
#include <QStatusBar>
#include <QTextBrowser>

namespace mpml3d::editor {

HelpController::HelpController(MainWindow *window, QMenu *fileMenu)
    : QObject(window), m_window(window), m_dock(new HelpDock(window))
{
    window->addDockWidget(Qt::RightDockWidgetArea, m_dock);
    m_dock->hide();
    connect(m_dock, &HelpDock::insertExample, this, &HelpController::insertIntoEditor);

    // File > New from Template, after New.
    auto *templates = new QMenu(tr("New from &Template"), fileMenu);
    templates->setObjectName(QStringLiteral("templates"));
    for (const DocumentTemplate &t : documentTemplates())
        templates->addAction(t.title, this, [this, text = t.text] {
            if (ScriptEditor *e = m_window->newDocument()) e->document()->resetText(text);
        });
    const QList<QAction *> fileActions = fileMenu->actions();
    fileMenu->insertMenu(fileActions.value(1), templates);

    QMenu *help = window->menuBar()->addMenu(tr("&Help"));
    QAction *reference = help->addAction(tr("&Language Reference"), QKeySequence::HelpContents,
                                         this, &HelpController::helpAtCursor);
    reference->setObjectName(QStringLiteral("helpReference"));
    auto *examples = help->addMenu(tr("&Examples"));
    examples->setObjectName(QStringLiteral("examples"));
    connect(examples, &QMenu::aboutToShow, this, [this, examples] {
        // Listed when opened: the data folder can be chosen after the window exists.
        examples->clear();
        const QDir dir(DataDirs::path(DataDirs::Kind::Examples));
        const QStringList files =
            dir.entryList({QStringLiteral("*.mpml3d")}, QDir::Files, QDir::Name);
        for (const QString &f : files)
            examples->addAction(
                f, this, [this, path = dir.filePath(f)] { m_window->openExampleCopy(path); });
        if (files.isEmpty())
            examples->addAction(tr("No examples in %1").arg(dir.path()))->setEnabled(false);
    });
    help->addSeparator();
    help->addAction(tr("&About MPML3D Studio"), this, [this] {
        QMessageBox::about(m_window, tr("About MPML3D Studio"), aboutText());
    });
    help->addAction(tr("About &Qt"), qApp, &QApplication::aboutQt);
}

bool HelpController::ensureLoaded()
{
    if (!m_loaded)
        m_loaded = m_dock->load(DataDirs::path(DataDirs::Kind::Documentation) +
                                QStringLiteral("/language-reference.md"));
    return m_loaded;
}

void HelpController::helpAtCursor()
{
    const bool loaded = ensureLoaded();
    if (!m_dock->isVisible()) {
        // Room to read: a tab beside the user input's pane (under the viewport), where
        // the dock was not moved elsewhere.
        auto *input = m_window->findChild<QDockWidget *>(QStringLiteral("input"));
        if (input && !m_placed && !m_dock->isFloating() && input->isVisible())
            m_window->tabifyDockWidget(input, m_dock);
        m_placed = true;
        m_dock->show();
    }
    m_dock->raise();
    if (!loaded) return;
    ScriptEditor *e = m_window->currentEditor();
    if (!e) return;
    const QByteArray bytes = e->text().toUtf8();
    const qsizetype byte = qsizetype(e->SendScintilla(QsciScintilla::SCI_GETCURRENTPOS));
    const QString text = QString::fromUtf8(bytes);
    const qsizetype offset = QString::fromUtf8(bytes.left(byte)).size();
    const HelpTopic topic = helpTopicAt(text, offset);
    if (topic.kind != HelpTopic::Kind::None && !m_dock->showTopic(topic))
        m_window->statusBar()->showMessage(
            tr("The language reference has nothing on '%1'.").arg(topic.name), 6000);
}

void HelpController::insertIntoEditor(const QString &text)
{
    ScriptEditor *e = m_window->currentEditor();
    if (!e) e = m_window->newDocument();
    if (!e) return;
    const QByteArray bytes = e->document()->text().toUtf8();
    const qsizetype byte = qsizetype(e->SendScintilla(QsciScintilla::SCI_GETCURRENTPOS));
    const qsizetype at = QString::fromUtf8(bytes.left(byte)).size();
    e->document()->replace(at, 0, text);
    e->setFocus();
}

QString HelpController::aboutText()
{
    return tr("<h3>MPML3D Studio %1</h3>"
              "<p>Write, play and debug MPML3D presentations and the gesture catalogs of "
              "their agents.</p>"
              "<p>Free software under the GNU General Public License, version 3 or (at your "
              "option) any later version (GPL-3.0-or-later), with no warranty.</p>"
              "<p>Parts: Qt %2 (LGPL-3.0), QScintilla %3 (GPL-3.0), eSpeak NG (GPL-3.0-or-later), "
              "assimp (BSD-3-Clause), Graphviz (EPL-1.0), GLM (MIT), Mesa (MIT). The "
              "mannequin character is generated by this project (GPL-3.0-or-later). The "
              "licences are listed in THIRD-PARTY.md beside the LICENSE "
              "(share/doc/mpml3d-studio when installed).</p>")
        .arg(QApplication::applicationVersion().isEmpty() ? QStringLiteral("(development)")
                                                          : QApplication::applicationVersion(),
             QString::fromLatin1(qVersion()), QStringLiteral(QSCINTILLA_VERSION_STR));
}

} // namespace mpml3d::editor
