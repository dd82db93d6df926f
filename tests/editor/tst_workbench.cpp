// The IDE as a user works in it: shortcuts from every widget, fixes that leave nothing
// half-done, which document plays, a layout that stays put. Under Xvfb; keys go through the
// window (as the window system delivers them), so that shortcuts and focus count.
#include "anim/channel.h"
#include "editor/eventlog.h"
#include "editor/findbar.h"
#include "editor/gesturetrigger.h"
#include "editor/mainwindow.h"
#include "editor/problemspane.h"
#include "editor/scripteditor.h"
#include "mpml/validator.h"
#include "player/playback.h"
#include "player/player.h"
#include "viewport/viewportwidget.h"
#include "waits.h"

#include <Qsci/qscicommandset.h>

#include <QAbstractButton>
#include <QApplication>
#include <QDialog>
#include <QDir>
#include <QDirIterator>
#include <QDockWidget>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QPushButton>
#include <QScreen>
#include <QScrollArea>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTableView>
#include <QTemporaryDir>
#include <QTreeWidget>
#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::editor;

namespace {

constexpr int kWait = mpml3d::test::kEventTimeoutMs;

const QString kExample = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");

QString copyOf(const QTemporaryDir &dir, const QString &name = QStringLiteral("copy.mpml3d"))
{
    const QString path = dir.filePath(name);
    QFile::copy(kExample, path);
    QFile(path).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    return path;
}

bool writeAll(const QString &path, const QByteArray &bytes)
{
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

/// Replaces the first `needle` of the editor's text (as typing or pasting would).
void replaceInEditor(ScriptEditor *e, const QString &needle, const QString &by)
{
    const QString t = e->text();
    const qsizetype i = t.indexOf(needle);
    QVERIFY2(i >= 0, qPrintable(needle));
    const qsizetype at = t.left(i).toUtf8().size();
    const QByteArray bytes = by.toUtf8();
    e->SendScintilla(QsciScintilla::SCI_SETTARGETRANGE, at, at + needle.toUtf8().size());
    e->SendScintilla(QsciScintilla::SCI_REPLACETARGET, bytes.size(), bytes.constData());
}

/// Answers the modal dialogs that open while it lives: records their text and clicks the
/// button whose text starts with `button` (empty: closes the dialog as Escape would).
class DialogAnswerer : public QObject
{
public:
    explicit DialogAnswerer(QString button) : m_button(std::move(button))
    {
        connect(&m_timer, &QTimer::timeout, this, [this] {
            QWidget *modal = QApplication::activeModalWidget();
            if (!modal) return;
            if (auto *box = qobject_cast<QMessageBox *>(modal)) {
                texts << box->text() + u'\n' + box->informativeText();
                buttons.clear();
                for (QAbstractButton *b : box->buttons())
                    buttons << b->text();
                for (QAbstractButton *b : box->buttons())
                    if (!m_button.isEmpty() && b->text().startsWith(m_button)) {
                        b->click();
                        return;
                    }
                box->reject();
            } else if (auto *dialog = qobject_cast<QDialog *>(modal)) {
                texts << dialog->windowTitle();
                dialog->reject();
            }
        });
        m_timer.start(50);
    }
    QStringList texts, buttons;

private:
    QString m_button;
    QTimer m_timer;
};

/// Lets every pending layout happen (what the next paint would show), without waiting.
void settle()
{
    for (int i = 0; i < 4; ++i) {
        QCoreApplication::sendPostedEvents(nullptr, QEvent::LayoutRequest);
        QCoreApplication::processEvents();
    }
}

/// Gives the window the focus back after a dialog (what a window manager does).
bool activate(QWidget &w)
{
    w.activateWindow();
    return QTest::qWaitForWindowActive(&w, kWait);
}

/// The place of a widget in its window (where the pointer finds it).
QRect placeInWindow(const QWidget *w)
{
    return QRect(w->mapTo(w->window(), QPoint(0, 0)), w->size());
}

} // namespace

class TestWorkbench : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase()
    {
        QStandardPaths::setTestModeEnabled(true);
        QSettings().clear(); // the first layout, as on a fresh start
    }
    void cleanup() { QSettings().remove(QStringLiteral("window")); }

    void menuShortcutsWorkFromEveryWidget()
    {
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r1")));
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w, kWait));
        QVERIFY(w.open(copyOf(dir)));
        ScriptEditor *e = w.currentEditor();
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent(), kWait);
        const QString original = e->text();
        QList<QWidget *> places = {e, w.viewport(), w.problems()->findChild<QTreeWidget *>(),
                                   w.eventLog()->findChild<QTableView *>(), w.references()};
        for (QWidget *place : places) {
            const QString name = QString::fromUtf8(place->metaObject()->className());
            for (QWidget *up = place; up; up = up->parentWidget())
                if (auto *d = qobject_cast<QDockWidget *>(up)) d->raise();
            place->setFocus();
            QTRY_VERIFY2_WITH_TIMEOUT(
                QApplication::focusWidget() == place,
                qPrintable(name +
                           QStringLiteral(" visible %1 focus %2 active %3")
                               .arg(place->isVisible())
                               .arg(QApplication::focusWidget()
                                        ? QApplication::focusWidget()->metaObject()->className()
                                        : "none")
                               .arg(w.isActiveWindow())),
                kWait);
            // Ctrl+F opens the find bar with the focus in its field: what is typed next
            // is the text to find, not an edit of the document.
            w.findBar()->hide();
            QTest::keyClick(w.windowHandle(), Qt::Key_F, Qt::ControlModifier);
            QTRY_VERIFY2_WITH_TIMEOUT(w.findBar()->isVisible(), qPrintable(name), kWait);
            QLineEdit *field = w.findBar()->findChild<QLineEdit *>();
            QTRY_COMPARE_WITH_TIMEOUT(QApplication::focusWidget(), field, kWait);
            QTest::keyClicks(QApplication::focusWidget(), QStringLiteral("yuki"));
            QCOMPARE(e->text(), original);
            QCOMPARE(field->text(), QStringLiteral("yuki"));
            // F3 finds the next match from anywhere.
            place->setFocus();
            QTRY_VERIFY_WITH_TIMEOUT(QApplication::focusWidget() == place, kWait);
            e->setCursorPosition(0, 0);
            QTest::keyClick(w.windowHandle(), Qt::Key_F3);
            QTRY_COMPARE_WITH_TIMEOUT(e->selectedText().toLower(), QStringLiteral("yuki"), kWait);
            // Ctrl+, opens the preferences (and types no comma).
            {
                DialogAnswerer close({});
                QTest::keyClick(w.windowHandle(), Qt::Key_Comma, Qt::ControlModifier);
                QTRY_VERIFY2_WITH_TIMEOUT(close.texts.contains(QStringLiteral("Preferences")),
                                          qPrintable(name), kWait);
            }
            QVERIFY(activate(w));
            QCOMPARE(e->text(), original);
        }
        QVERIFY(!e->isModified());
    }

    void theEditorGivesUpNoWindowShortcutAndTypesNoCommandKey()
    {
        MainWindow w(m_dir.filePath(QStringLiteral("r2")));
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w, kWait));
        ScriptEditor *e = w.newDocument();
        e->setFocus();
        QTRY_COMPARE_WITH_TIMEOUT(QApplication::focusWidget(), e, kWait);
        // Every shortcut of the window: one action each (two would cancel each other out),
        // and QScintilla's key map leaves it to the window unless it does the same thing.
        const QList<QsciCommand::Command> same = {
            QsciCommand::Undo,          QsciCommand::Redo,  QsciCommand::SelectionCut,
            QsciCommand::SelectionCopy, QsciCommand::Paste, QsciCommand::SelectAll};
        QHash<QKeySequence, QString> owner;
        for (const QAction *a : w.findChildren<QAction *>())
            for (const QKeySequence &k : a->shortcuts()) {
                QVERIFY2(!owner.contains(k) || owner[k] == a->text(),
                         qPrintable(k.toString() + u' ' + a->text() + u' ' + owner[k]));
                owner.insert(k, a->text());
                const QsciCommand *c = e->standardCommands()->boundTo(k[0].toCombined());
                QVERIFY2(!c || same.contains(c->command()),
                         qPrintable(k.toString() + u' ' + a->text() + u' ' +
                                    (c ? c->description() : QString())));
            }
        QVERIFY(owner.contains(QKeySequence(Qt::CTRL | Qt::Key_Comma)));
        // A key with Ctrl, Alt or Meta that nothing binds edits nothing.
        const QString keys = QStringLiteral(",.;'/[]\\-=`0123456789abcdefghijklmnopqrstuvwxyz");
        const QList<Qt::KeyboardModifiers> mods = {Qt::ControlModifier, Qt::AltModifier,
                                                   Qt::MetaModifier,
                                                   Qt::ControlModifier | Qt::ShiftModifier};
        e->setText(QStringLiteral("<MPML3D version=\"1.0\"/>"));
        e->setCursorPosition(0, 5);
        const QString before = e->text();
        int tried = 0;
        for (Qt::KeyboardModifiers m : mods)
            for (QChar c : keys) {
                const Qt::Key key = Qt::Key(c.toUpper().unicode());
                const int combined = int(key) | int(m);
                if (e->standardCommands()->boundTo(combined) ||
                    owner.contains(QKeySequence(combined)))
                    continue;
                QTest::keyClick(e, c.toLatin1(), m);
                QVERIFY2(e->text() == before, qPrintable(QKeySequence(combined).toString() +
                                                         QStringLiteral(" typed into the text")));
                ++tried;
            }
        QVERIFY(tried > 100);
        QTest::keyClicks(e, QStringLiteral("ab"));
        QVERIFY(e->text() != before); // plain keys still type
        e->discardRecovery();
        e->setModified(false);
    }

    void applyFixGivesTheFocusBackAndCtrlZUndoesIt()
    {
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r3")));
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w, kWait));
        QVERIFY(w.open(copyOf(dir)));
        ScriptEditor *e = w.currentEditor();
        replaceInEditor(e, QStringLiteral("\"Hmm. I am not sure yet.\""),
                        QStringLiteral("“Hmm. I am not sure yet.”"));
        const QString quoted = e->text();
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent() && w.problems()->count() > 0, kWait);
        w.problems()->activate(0);
        auto *fix = w.problems()->findChild<QPushButton *>();
        QVERIFY(fix && fix->isEnabled());
        QTest::mouseClick(fix, Qt::LeftButton);
        QVERIFY(!e->text().contains(QChar(0x201c)) && !e->text().contains(QChar(0x201d)));
        QTRY_COMPARE_WITH_TIMEOUT(QApplication::focusWidget(), static_cast<QWidget *>(e), kWait);
        QTest::keyClick(w.windowHandle(), Qt::Key_Z, Qt::ControlModifier);
        QTRY_COMPARE_WITH_TIMEOUT(e->text(), quoted, kWait);
        // From the problems list too: Edit > Undo acts on the document.
        QTest::keyClick(w.windowHandle(), Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
        QTRY_VERIFY_WITH_TIMEOUT(!e->text().contains(QChar(0x201c)), kWait);
        w.problems()->findChild<QTreeWidget *>()->setFocus();
        QTRY_VERIFY_WITH_TIMEOUT(QApplication::focusWidget() != e, kWait);
        QTest::keyClick(w.windowHandle(), Qt::Key_Z, Qt::ControlModifier);
        QTRY_COMPARE_WITH_TIMEOUT(e->text(), quoted, kWait);
        e->discardRecovery();
        e->setModified(false);
    }

    void editUndoActsOnTheDocumentShown()
    {
        // Each document has its own history; Ctrl+Z and Edit > Undo act on the tab shown.
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r10")));
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w, kWait));
        const QString first = copyOf(dir, QStringLiteral("first.mpml3d"));
        QVERIFY(w.open(first));
        ScriptEditor *a = w.currentEditor();
        QVERIFY(w.open(copyOf(dir, QStringLiteral("second.mpml3d"))));
        ScriptEditor *b = w.currentEditor();
        const QString original = a->text();
        const auto typeWord = [](ScriptEditor *e, const QString &word) {
            const qsizetype at = e->text().indexOf(QStringLiteral("Yuki and Ken"));
            e->SendScintilla(QsciScintilla::SCI_GOTOPOS,
                             static_cast<unsigned long>(e->text().left(at).toUtf8().size()));
            QTest::keyClicks(e, word);
        };
        typeWord(a, QStringLiteral("Dear"));
        typeWord(b, QStringLiteral("Hello"));
        QVERIFY(a->text() != original && b->text() != original);
        b->setFocus();
        QTRY_COMPARE_WITH_TIMEOUT(QApplication::focusWidget(), static_cast<QWidget *>(b), kWait);
        QTest::keyClick(w.windowHandle(), Qt::Key_Z, Qt::ControlModifier);
        QTRY_COMPARE_WITH_TIMEOUT(b->text(), original, kWait);
        QVERIFY(a->text().contains(QStringLiteral("DearYuki")));
        QVERIFY(!b->isModified());
        QAction *undo = nullptr;
        for (QAction *x : w.findChildren<QAction *>())
            if (x->shortcuts().contains(QKeySequence(QKeySequence::Undo))) undo = x;
        QVERIFY(undo);
        QVERIFY(!undo->isEnabled()); // nothing left to undo in the tab shown
        QVERIFY(w.open(first));      // its tab again
        QCOMPARE(w.currentEditor(), a);
        QVERIFY(undo->isEnabled());
        QVERIFY2(undo->text().contains(QStringLiteral("Typing")), qPrintable(undo->text()));
        undo->trigger();
        QCOMPARE(a->text(), original);
        QVERIFY(!a->isModified());
    }

    void typographicQuotesAreFixedInPairsAndAllAtOnce()
    {
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r4")));
        QVERIFY(w.open(copyOf(dir)));
        ScriptEditor *e = w.currentEditor();
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent(), kWait);
        const QString clean = e->text();
        // Three strings pasted from a word processor, each in another pair of quotes.
        replaceInEditor(e, QStringLiteral("\"Hmm. I am not sure yet.\""),
                        QStringLiteral("“Hmm. I am not sure yet.”"));
        replaceInEditor(e, QStringLiteral("\"Tomorrow, then.\""),
                        QStringLiteral("‘Tomorrow, then.’"));
        replaceInEditor(e, QStringLiteral("\"All right.\""), QStringLiteral("«All right.»"));
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent(), kWait);
        const Diagnostics d = e->validation()->result.diagnostics;
        int quotes = 0;
        for (const Diagnostic &x : d)
            quotes += x.code == u"typographic-quote";
        QCOMPARE(quotes, 6);
        // Fix all: one step, and the file is as it was.
        w.problems()->activate(0);
        auto *all = w.problems()->findChild<QPushButton *>(QStringLiteral("fixAll"));
        QVERIFY(all && all->isEnabled());
        QVERIFY2(all->text().contains(u'6'), qPrintable(all->text()));
        QTest::mouseClick(all, Qt::LeftButton);
        QCOMPARE(e->text(), clean);
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent() && w.problems()->count() == 0, kWait);
        e->undo();
        QVERIFY(e->text().contains(QStringLiteral("“Hmm.")) && e->text().contains(u'’'));
        e->discardRecovery();
        e->setModified(false);
    }

    void theToolbarAndTheViewportNameThePlayingDocument()
    {
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r5")));
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w, kWait));
        const QString first = copyOf(dir, QStringLiteral("first.mpml3d"));
        const QString second = copyOf(dir, QStringLiteral("second.mpml3d"));
        const QString broken = dir.filePath(QStringLiteral("broken.mpml3d"));
        QVERIFY(writeAll(broken, "<MPML3D version=\"1.0\"><Body><Oops></MPML3D>"));
        QVERIFY(w.open(first));
        ScriptEditor *a = w.currentEditor();
        QTRY_VERIFY_WITH_TIMEOUT(a->validationCurrent(), kWait);
        QTRY_VERIFY_WITH_TIMEOUT(!w.viewport()->scene().agents.empty(), kWait); // the still
        auto *playing = w.findChild<QLabel *>(QStringLiteral("playing"));
        QDockWidget *view = w.findChild<QDockWidget *>(QStringLiteral("viewport"));
        QVERIFY(playing && view);
        QVERIFY(!playing->text().contains(QStringLiteral("first.mpml3d")));
        QVERIFY(w.play());
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(), kWait); // its check may still run
        w.playback()->pause();
        QVERIFY(playing->text().contains(QStringLiteral("first.mpml3d")));
        QVERIFY(view->windowTitle().contains(QStringLiteral("first.mpml3d")));
        // Another tab: the toolbar and the viewport still say which one plays.
        QVERIFY(w.open(second));
        ScriptEditor *b = w.currentEditor();
        QVERIFY(b != a);
        QVERIFY(playing->text().contains(QStringLiteral("first.mpml3d")));
        QVERIFY(view->windowTitle().contains(QStringLiteral("first.mpml3d")));
        QVERIFY(!view->windowTitle().contains(QStringLiteral("second.mpml3d")));
        QCOMPARE(view->toggleViewAction()->text(), QStringLiteral("Viewport"));
        // F5 here asks; going on with the playing one resumes it.
        {
            DialogAnswerer goOn(QStringLiteral("Go on"));
            QTest::keyClick(w.windowHandle(), Qt::Key_F5);
            QTRY_COMPARE_WITH_TIMEOUT(goOn.texts.size(), 1, kWait);
            QVERIFY(goOn.texts[0].contains(QStringLiteral("first.mpml3d")));
            QVERIFY(goOn.texts[0].contains(QStringLiteral("second.mpml3d")));
            QTRY_VERIFY_WITH_TIMEOUT(w.playback()->running(), kWait);
        }
        QVERIFY(activate(w));
        w.playback()->pause();
        // Asked again, playing the tab shown: the second one plays from its start.
        {
            DialogAnswerer switchTo(QStringLiteral("Play second"));
            QTest::keyClick(w.windowHandle(), Qt::Key_F5);
            QTRY_VERIFY_WITH_TIMEOUT(playing->text().contains(QStringLiteral("second.mpml3d")),
                                     kWait);
        }
        w.playback()->pause();
        QVERIFY(view->windowTitle().contains(QStringLiteral("second.mpml3d")));
        // A tab whose file does not check shows nothing, not the other file's characters.
        w.playback()->stop();
        QVERIFY(w.open(broken));
        ScriptEditor *c = w.currentEditor();
        QTRY_VERIFY_WITH_TIMEOUT(c->validationCurrent(), kWait);
        QTRY_VERIFY_WITH_TIMEOUT(w.viewport()->scene().agents.empty(), kWait);
        QVERIFY2(view->windowTitle().contains(QStringLiteral("broken.mpml3d")),
                 qPrintable(view->windowTitle()));
        QVERIFY(view->windowTitle().contains(QStringLiteral("error")));
        w.grab().save(QStringLiteral(MPML3D_BUILD_DIR "/workbench-broken-tab.png"));
    }

    void theWindowIsUsableAt1024x768AndDocksStayPut_data()
    {
        QTest::addColumn<QSize>("size");
        QTest::newRow("1024x700") << QSize(1024, 700);
        QTest::newRow("1024x768") << QSize(1024, 768);
        QTest::newRow("1600x1000") << QSize(1600, 1000);
    }
    void theWindowIsUsableAt1024x768AndDocksStayPut()
    {
        QFETCH(QSize, size);
        MainWindow w(m_dir.filePath(QStringLiteral("r6")));
        w.resize(size);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w, kWait));
        QVERIFY(w.open(kExample));
        ScriptEditor *e = w.currentEditor();
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent(), kWait);
        // The window takes the size it is given; the viewport and the text have room.
        QTRY_COMPARE_WITH_TIMEOUT(w.size(), size, kWait);
        QVERIFY2(w.minimumSizeHint().height() <= 600,
                 qPrintable(QString::number(w.minimumSizeHint().height())));
        settle();
        const int tall = size.height() >= 768 ? 300 : 250;
        QTRY_VERIFY2_WITH_TIMEOUT(w.viewport()->height() >= tall,
                                  qPrintable(QString::number(w.viewport()->height())), kWait);
        QVERIFY2(e->height() >= 250, qPrintable(QString::number(e->height())));
        // Starting a run and choosing gestures with two, one and no adverbs move nothing.
        auto docks = [&w] {
            QList<QRect> out;
            for (const QDockWidget *d : w.findChildren<QDockWidget *>())
                if (d->isVisible()) out << placeInWindow(d);
            return out;
        };
        w.findChild<QDockWidget *>(QStringLiteral("trigger"))->raise();
        QTRY_VERIFY_WITH_TIMEOUT(w.gestureTrigger()->isVisible(), kWait);
        settle();
        const QList<QRect> before = docks();
        QVERIFY(w.play());
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(), kWait); // its check may still run
        w.playback()->pause();
        GestureTrigger *t = w.gestureTrigger();
        t->selectAgent(QStringLiteral("ken"));
        QTRY_VERIFY_WITH_TIMEOUT(t->isVisible() && !t->gestureButtons().isEmpty(), kWait);
        settle();
        QCOMPARE(docks(), before);
        auto buttons = [t] {
            QList<QRect> out;
            for (const QPushButton *b : t->findChildren<QPushButton *>())
                out << placeInWindow(b);
            return out;
        };
        const QList<QRect> placed = buttons();
        for (const QString &g : {QStringLiteral("point"), QStringLiteral("nod"),
                                 QStringLiteral("restPose"), QStringLiteral("beat")}) {
            auto *b = t->findChild<QPushButton *>();
            for (QPushButton *x : t->findChildren<QPushButton *>())
                if (x->text() == g) b = x;
            QCOMPARE(b->text(), g);
            QTest::mouseClick(b, Qt::LeftButton);
            QCOMPARE(t->adverbRows().size(), g == u"restPose" ? 0 : g == u"nod" ? 1 : 2);
            settle();
            QCOMPARE(buttons(), placed);
            QCOMPARE(docks(), before);
        }
        w.playback()->advance(1.0);
        settle();
        QCOMPARE(docks(), before);
        const QString shot = QStringLiteral(MPML3D_BUILD_DIR "/workbench-%1x%2.png")
                                 .arg(size.width())
                                 .arg(size.height());
        w.grab().save(shot);
    }

    void theLineNumbersFitTheLargestLine()
    {
        RecoveryStore recovery(m_dir.filePath(QStringLiteral("r7")));
        ScriptEditor e(&recovery);
        for (const int lines : {9, 9999, 120000, 1200000}) {
            QString text;
            for (int i = 1; i < lines; ++i)
                text += u'\n';
            e.setText(text);
            QCOMPARE(e.lines(), lines);
            const QByteArray largest = QByteArray::number(lines);
            const long needed = e.SendScintilla(
                QsciScintilla::SCI_TEXTWIDTH, QsciScintilla::STYLE_LINENUMBER, largest.constData());
            QVERIFY2(e.marginWidth(0) > needed,
                     qPrintable(QStringLiteral("%1 lines: margin %2 px, %3 px needed")
                                    .arg(lines)
                                    .arg(e.marginWidth(0))
                                    .arg(needed)));
        }
        e.setModified(false);
    }

    void smallThingsSayWhatTheyMean()
    {
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r8")));
        w.resize(1024, 768);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w, kWait));
        const QString path = copyOf(dir);
        QVERIFY(w.open(path));
        ScriptEditor *e = w.currentEditor();
        // The Problems pane shows the whole place: file, line and column.
        replaceInEditor(e, QStringLiteral("yuki.speak("), QStringLiteral("yuki.speek("));
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent() && w.problems()->count() > 0, kWait);
        auto *tree = w.problems()->findChild<QTreeWidget *>();
        QTRY_VERIFY_WITH_TIMEOUT(tree->isVisible(), kWait);
        for (int i = 0; i < tree->topLevelItemCount(); ++i)
            for (int column : {1, 2}) {
                const QString text = tree->topLevelItem(i)->text(column);
                QTRY_VERIFY2_WITH_TIMEOUT(tree->columnWidth(column) >=
                                              tree->fontMetrics().horizontalAdvance(text),
                                          qPrintable(text), kWait);
            }
        // No translation context or code name in any text the user reads.
        const QRegularExpression scoped(QStringLiteral("\\w::\\w"));
        for (const QWidget *x : w.findChildren<QWidget *>())
            QVERIFY2(!x->toolTip().contains(scoped), qPrintable(x->toolTip()));
        for (const QAction *a : w.findChildren<QAction *>())
            QVERIFY2(!a->toolTip().contains(scoped) && !a->text().contains(scoped),
                     qPrintable(a->toolTip()));
        // The References pane forgets a closed file's references.
        const QString text = e->text();
        const qsizetype ken = text.indexOf(QStringLiteral("yuki.gaze(ken)")) + 11;
        e->SendScintilla(QsciScintilla::SCI_GOTOPOS,
                         static_cast<unsigned long>(text.left(ken).toUtf8().size()));
        QVERIFY(!e->findReferences().isEmpty());
        QVERIFY(w.references()->count() > 0);
        // Closing asks about the document by its name, without the modified marker.
        {
            DialogAnswerer discard(QStringLiteral("Discard"));
            QVERIFY(w.close());
            QCOMPARE(discard.texts.size(), 1);
            QVERIFY2(discard.texts[0].contains(QStringLiteral("copy.mpml3d?")),
                     qPrintable(discard.texts[0]));
            QVERIFY(!discard.texts[0].contains(u'*'));
        }
        QCOMPARE(w.documentCount(), 0);
        QCOMPARE(w.references()->count(), 0);
    }

    void triggeredGesturesAreNamedAndWorkAfterTheEnd()
    {
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r9")));
        w.show();
        w.activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(&w, kWait));
        QVERIFY(w.open(kExample));
        QVERIFY(w.play());
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(), kWait); // its check may still run
        player::Playback *p = w.playback();
        p->pause();
        GestureTrigger *t = w.gestureTrigger();
        t->selectAgent(QStringLiteral("ken"));
        QVERIFY(t->trigger(QStringLiteral("nod")));
        p->advance(0.5);
        // The event log names what the trigger played.
        const EventModel *log = w.eventLog()->model();
        bool named = false;
        for (int i = 0; i < log->rowCount(); ++i) {
            const player::TraceEvent &ev = log->at(i);
            if (ev.kind != u"gesture.begin" || !ev.toJsonLine().contains(u"\"ken\"")) continue;
            QVERIFY2(!ev.toJsonLine().contains(QStringLiteral("\"gesture\":\"\"")),
                     qPrintable(ev.toJsonLine()));
            named = named || ev.toJsonLine().contains(QStringLiteral("\"gesture\":\"nod\""));
        }
        QVERIFY(named);
        for (int i = 0; i < log->rowCount(); ++i)
            QVERIFY2(!log->data(log->index(i, 4), Qt::DisplayRole)
                          .toString()
                          .contains(QRegularExpression(QStringLiteral("\\bgesture=(\\s|$)"))),
                     qPrintable(log->at(i).toJsonLine()));
        // S in the viewport (the focus there, the key from the window) stops it.
        QVERIFY(t->trigger(QStringLiteral("point")));
        p->advance(1.0);
        anim::GestureChannel *ken = p->player()->body(QStringLiteral("ken"));
        QCOMPARE(ken->state(), anim::GestureChannel::State::Gesture);
        w.viewport()->setFocus();
        QTRY_COMPARE_WITH_TIMEOUT(QApplication::focusWidget(), static_cast<QWidget *>(w.viewport()),
                                  kWait);
        QTest::keyClick(w.windowHandle(), Qt::Key_S);
        p->stepOnce();
        QCOMPARE(ken->state(), anim::GestureChannel::State::Transition);
        // The same in a floating viewport: a window of its own.
        QVERIFY(t->trigger(QStringLiteral("point")));
        p->advance(1.0);
        QCOMPARE(ken->state(), anim::GestureChannel::State::Gesture);
        QDockWidget *view = w.findChild<QDockWidget *>(QStringLiteral("viewport"));
        view->setFloating(true);
        QTRY_VERIFY_WITH_TIMEOUT(
            view->isWindow() && view->windowHandle() && view->windowHandle()->isExposed(), kWait);
        view->activateWindow();
        QVERIFY(QTest::qWaitForWindowActive(view, kWait));
        w.viewport()->setFocus();
        QTRY_COMPARE_WITH_TIMEOUT(QApplication::focusWidget(), static_cast<QWidget *>(w.viewport()),
                                  kWait);
        QTest::keyClick(view->windowHandle(), Qt::Key_S);
        p->stepOnce();
        QCOMPARE(ken->state(), anim::GestureChannel::State::Transition);
        view->setFloating(false);
        QVERIFY(activate(w));
        // After the end, a click still plays the gesture, and the status bar says so.
        QSignalSpy finished(p, &player::Playback::finished);
        for (int i = 0; i < 800 && finished.isEmpty(); ++i)
            p->advance(0.25);
        QCOMPARE(finished.size(), 1);
        QVERIFY(!p->running());
        const double end = p->time();
        QVERIFY(t->trigger(QStringLiteral("wave")));
        QVERIFY2(w.statusBar()->currentMessage().contains(QStringLiteral("ended")),
                 qPrintable(w.statusBar()->currentMessage()));
        QVERIFY(p->running());
        QTRY_VERIFY_WITH_TIMEOUT(p->time() > end + 0.3, kWait);
        QVERIFY(ken->state() != anim::GestureChannel::State::Rest);
        p->stop();
    }

    void aCatalogSavedHereReachesTheCheckOfEveryScript()
    {
        // A script names a gesture its character lacks; the character's gestures file,
        // opened in a second tab, gets it and is saved: the script's check takes it up.
        QTemporaryDir dir;
        const QDir shipped(QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin"));
        QDirIterator files(shipped.path(), QDir::Files, QDirIterator::Subdirectories);
        while (files.hasNext()) {
            const QString from = files.next();
            const QString to =
                dir.filePath(QStringLiteral("char/") + shipped.relativeFilePath(from));
            QVERIFY(QDir().mkpath(QFileInfo(to).absolutePath()) && QFile::copy(from, to));
        }
        const QString script = dir.filePath(QStringLiteral("s.mpml3d"));
        QVERIFY(writeAll(script,
                         "<MPML3D version=\"1.0\"><Head><Entities>"
                         "<Entity type=\"human\" name=\"yuki\" resourcePath=\"char\"/>"
                         "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">"
                         "<Action>yuki.gesture(\"greet\")</Action></Task></Body></MPML3D>\n"));
        MainWindow w(m_dir.filePath(QStringLiteral("r10")));
        w.show();
        QVERIFY(w.open(script));
        ScriptEditor *s = w.currentEditor();
        auto unknownGesture = [s] {
            if (!s->validationCurrent()) return -1;
            int n = 0;
            for (const Diagnostic &d : s->validation()->result.diagnostics)
                n += d.code == u"unknown-gesture";
            return n;
        };
        QTRY_COMPARE_WITH_TIMEOUT(unknownGesture(), 1, kWait);
        const QString catalogPath = dir.filePath(QStringLiteral("char/gestures.xml"));
        QVERIFY(w.open(catalogPath));
        ScriptEditor *catalog = w.currentEditor();
        QVERIFY(catalog != s);
        replaceInEditor(catalog, QStringLiteral("name=\"wave\""), QStringLiteral("name=\"greet\""));
        QVERIFY(w.save(catalog));
        QTRY_COMPARE_WITH_TIMEOUT(unknownGesture(), 0, kWait);
    }

private:
    QTemporaryDir m_dir;
};

int main(int argc, char **argv)
{
    QApplication app(argc, argv);
    TestWorkbench t;
    return QTest::qExec(&t, argc, argv);
}
#include "tst_workbench.moc"
