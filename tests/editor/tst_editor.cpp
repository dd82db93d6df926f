// The IDE: live validation, completion, documents that never lose work, playback. Under
// Xvfb. The crash test runs this binary a second time as the IDE that gets killed.
#include "anim/channel.h"
#include "documents/languageservice.h"
#include "documents/scriptdocument.h"
#include "editor/eventlog.h"
#include "editor/findbar.h"
#include "editor/gesturetrigger.h"
#include "editor/inputpanel.h"
#include "editor/mainwindow.h"
#include "editor/problemspane.h"
#include "editor/scripteditor.h"
#include "editor/stateinspector.h"
#include "mpml/validator.h"
#include "player/playback.h"
#include "viewport/viewportwidget.h"
#include "waits.h"

#include <QApplication>
#include <QDockWidget>
#include <QFileSystemWatcher>
#include <QJsonDocument>
#include <QJsonObject>
#include <QListWidget>
#include <QProcess>
#include <QScreen>
#include <QSettings>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QStatusBar>
#include <QTemporaryDir>
#include <QTimer>
#include <QTreeWidget>
#include <QtTest>

#include <csignal>
#include <cstdio>
#include <sys/resource.h>

using namespace mpml3d;
using namespace mpml3d::editor;
using mpml3d::test::kEventTimeoutMs;

namespace {

const QString kExample = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");

QString readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? QString::fromUtf8(f.readAll()) : QString();
}

bool writeAll(const QString &path, const QByteArray &bytes)
{
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

/// A copy of an example in a temporary folder (the tests edit and save it).
QString copyOf(const QTemporaryDir &dir, const QString &example = kExample)
{
    const QString path = dir.filePath(QFileInfo(example).fileName());
    QFile::copy(example, path);
    QFile(path).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    return path;
}

/// The byte offset in the editor of the first occurrence of `needle`.
qsizetype byteOffsetOf(const QString &text, const QString &needle)
{
    const qsizetype i = text.indexOf(needle);
    return i < 0 ? -1 : text.left(i).toUtf8().size();
}

/// Lets the work a test's last step posted (layouts, the raised dock's resize) run before a
/// screenshot: grab() paints at once, without what still waits in the event queue.
void settle()
{
    QCoreApplication::sendPostedEvents();
    QCoreApplication::processEvents();
}

QStringList labels(const Completion &c)
{
    QStringList out;
    for (const CompletionItem &i : c.items)
        out << i.label;
    return out;
}

/// The child process of the crash test: opens FILE and types TEXT at its end, one key
/// every 50 ms, over and over without a pause, until it is killed.
int childEdit(int argc, char **argv)
{
    QApplication app(argc, argv);
    QStandardPaths::setTestModeEnabled(true);
    MainWindow w(QString::fromLocal8Bit(argv[3]));
    w.show();
    if (!w.open(QString::fromLocal8Bit(argv[2]))) return 3;
    ScriptEditor *e = w.currentEditor();
    e->setPreferences(10, 250, 1000); // the recovery file at most 1 s after the first key
    e->SendScintilla(QsciScintilla::SCI_DOCUMENTEND);
    const QString typed = QString::fromUtf8(argv[4]);
    qsizetype next = 0;
    QTimer keys;
    QObject::connect(&keys, &QTimer::timeout, e,
                     [&] { QTest::keyClicks(e, typed.mid(next++ % typed.size(), 1)); });
    keys.start(50);
    return app.exec();
}

} // namespace

class TestEditor : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void inspectorAndLogObserveThePlayer()
    {
        // Both listen to the player itself: a step taken without any playback (no stepped
        // signal, nobody calls refresh) shows in the inspector and the log at once.
        const CheckResult r = checkText(
            QStringLiteral("<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\">"
                           "<StateParameter name=\"x\" type=\"int\" value=\"0\"/>"
                           "<StateParameter name=\"mood\" type=\"string\" value=\"calm\"/>"
                           "</Entity></Entities></Head><Body startImmediately=\"t\">"
                           "<Task name=\"t\"><Action>yuki.wait(0.25)</Action>"
                           "<Action name=\"set\">yuki.setStateParameter(\"x\", 3)</Action>"
                           "<Action>yuki.setStateParameter(\"mood\", \"glad\")</Action>"
                           "</Task></Body></MPML3D>"),
            QStringLiteral("o.mpml3d"));
        QVERIFY2(!hasErrors(r.diagnostics),
                 qPrintable(formatDiagnosticsText(QStringLiteral("o"), r.diagnostics)));
        player::Player p(r.document, player::Player::Options{});
        StateInspector inspector;
        EventLog log;
        p.addObserver(inspector.observer());
        p.addObserver(log.observer());
        p.start();
        inspector.setPlayer(&p);
        QCOMPARE(inspector.shown(QStringLiteral("yuki"), QStringLiteral("x")), QStringLiteral("0"));
        QCOMPARE(inspector.shown(QStringLiteral("yuki"), QStringLiteral("mood")),
                 QStringLiteral("\"calm\""));
        while (p.time() < 0.5)
            p.step();
        QCOMPARE(inspector.shown(QStringLiteral("yuki"), QStringLiteral("x")), QStringLiteral("3"));
        QCOMPARE(inspector.shown(QStringLiteral("yuki"), QStringLiteral("mood")),
                 QStringLiteral("\"glad\""));
        // The log's rows: names and values as text, the activity each is about.
        const EventModel *m = log.model();
        int setRow = -1, moodRow = -1;
        for (int i = 0; i < m->rowCount(); ++i) {
            if (m->at(i).kind == u"action.begin" &&
                m->data(m->index(i, 2), Qt::DisplayRole).toString() == u"set")
                setRow = i;
            if (m->at(i).kind == u"state.change" && m->at(i).value(u"state") == u"mood")
                moodRow = i;
        }
        QVERIFY(setRow >= 0 && moodRow >= 0);
        QCOMPARE(m->data(m->index(setRow, 3), Qt::DisplayRole).toString(), QStringLiteral("yuki"));
        QCOMPARE(m->data(m->index(setRow, 4), Qt::DisplayRole).toString(),
                 QStringLiteral("command=setStateParameter  line=1"));
        const int setElement = m->at(setRow).activity;
        QVERIFY(setElement >= 0);
        QCOMPARE(r.document->element(setElement).attributeValue(u"name"), QStringLiteral("set"));
        QCOMPARE(m->data(m->index(moodRow, 4), Qt::DisplayRole).toString(),
                 QStringLiteral("state=mood  value=glad"));
        QCOMPARE(EventModel::lineOf(m->at(setRow)), 1);
    }

    void typingAnErrorShowsItsDiagnostic()
    {
        RecoveryStore recovery(m_dir.filePath(QStringLiteral("r1")));
        ScriptEditor e(&recovery);
        QString error;
        QVERIFY2(e.load(kExample, &error), qPrintable(error));
        QTRY_VERIFY_WITH_TIMEOUT(e.validationCurrent(), kEventTimeoutMs);
        QVERIFY(!hasErrors(e.validation()->result.diagnostics));
        // Type a typo into a command name: "speak" becomes "speek".
        const qsizetype at = byteOffsetOf(e.text(), QStringLiteral("speak(\"Now"));
        QVERIFY(at > 0);
        e.SendScintilla(QsciScintilla::SCI_GOTOPOS, static_cast<unsigned long>(at + 3));
        QTest::keyClick(&e, Qt::Key_Delete);
        QTest::keyClicks(&e, QStringLiteral("e"));
        QVERIFY(e.text().contains(QStringLiteral("yuki.speek(")));
        QTRY_VERIFY_WITH_TIMEOUT(e.validationCurrent(), kEventTimeoutMs);
        const Diagnostics &d = e.validation()->result.diagnostics;
        const auto it = std::find_if(
            d.begin(), d.end(), [](const Diagnostic &x) { return x.code == u"unknown-command"; });
        QVERIFY2(it != d.end(), qPrintable(formatDiagnosticsText({}, d)));
        QCOMPARE(it->range.start.offset, at);
        QCOMPARE(it->range.end.offset, at + 5);
        QVERIFY(it->message.contains(QStringLiteral("speak")));
        // A squiggle over the word, a marker in the gutter, the message on hover.
        constexpr int kErrorIndicator = 8;
        QCOMPARE(e.SendScintilla(QsciScintilla::SCI_INDICATORVALUEAT, kErrorIndicator, at + 2), 1L);
        QCOMPARE(e.SendScintilla(QsciScintilla::SCI_INDICATORVALUEAT, kErrorIndicator, at + 6), 0L);
        QVERIFY(e.markersAtLine(it->range.start.line - 1) & (1 << 1));
        QVERIFY(e.hoverText(at + 1).contains(QStringLiteral("unknown-command")));
        // Undo takes the error away again.
        e.undo();
        e.undo();
        QTRY_VERIFY_WITH_TIMEOUT(e.validationCurrent() &&
                                     !hasErrors(e.validation()->result.diagnostics),
                                 kEventTimeoutMs);
        QCOMPARE(e.SendScintilla(QsciScintilla::SCI_INDICATORVALUEAT, kErrorIndicator, at + 2), 0L);
    }

    void typingAndDocumentEditsShareOneUndoHistory()
    {
        // The editor is a view of its document: typed text goes to the document's undo stack
        // (QScintilla keeps none), the document's own edits show in the widget, and undo
        // takes both back in the order they were made.
        RecoveryStore recovery(m_dir.filePath(QStringLiteral("r15")));
        ScriptEditor e(&recovery);
        QTemporaryDir dir;
        QString error;
        QVERIFY(e.load(copyOf(dir), &error));
        studio::ScriptDocument *d = e.document();
        const QString original = e.text();
        QCOMPARE(d->text(), original);
        const qsizetype at = byteOffsetOf(original, QStringLiteral("Yuki and Ken"));
        e.SendScintilla(QsciScintilla::SCI_GOTOPOS, static_cast<unsigned long>(at));
        QTest::keyClicks(&e, QStringLiteral("Dear "));
        QCOMPARE(d->text(), e.text());
        QVERIFY(d->text().contains(QStringLiteral("Dear Yuki and Ken")));
        QCOMPARE(e.SendScintilla(QsciScintilla::SCI_CANUNDO), 0L);
        QVERIFY(e.isModified());
        const QString typed = e.text();
        // A structured edit (as a catalog view or a fix makes): the widget follows.
        d->replace(0, 0, QStringLiteral("<!-- note -->\n"));
        QCOMPARE(e.text(), d->text());
        QVERIFY(e.text().startsWith(QStringLiteral("<!-- note -->")));
        e.undo();
        QCOMPARE(e.text(), typed);
        // Ctrl+Z in the widget (no window shortcut here) acts on the document too.
        const int steps = d->undoStack()->index();
        QTest::keyClick(&e, Qt::Key_Z, Qt::ControlModifier);
        QCOMPARE(d->undoStack()->index(), steps - 1);
        while (d->undoStack()->canUndo())
            e.undo();
        QCOMPARE(e.text(), original);
        QCOMPARE(d->text(), original);
        QVERIFY(!e.isModified()); // back at the file's text: the clean index
        while (d->undoStack()->canRedo())
            e.redo();
        QVERIFY(e.text().startsWith(QStringLiteral("<!-- note -->")));
        QVERIFY(e.text().contains(QStringLiteral("Dear Yuki and Ken")));
        QCOMPARE(e.text(), d->text());
        // Typing over a selection is one step; characters of every width count right.
        e.setText(QStringLiteral("caf\u00e9 \U0001F600 x\n"));
        QCOMPARE(d->text(), e.text());
        const int before = d->undoStack()->index();
        e.SendScintilla(QsciScintilla::SCI_SETSEL, 0L, long(QByteArray("caf\xc3\xa9").size()));
        QTest::keyClicks(&e, QStringLiteral("t"));
        e.SendScintilla(QsciScintilla::SCI_DOCUMENTEND);
        QTest::sendKeyEvent(QTest::Click, &e, Qt::Key_Udiaeresis, QStringLiteral("\u00fc"),
                            Qt::NoModifier);
        QCOMPARE(e.text(), QStringLiteral("t \U0001F600 x\n\u00fc"));
        QCOMPARE(d->text(), e.text());
        e.undo();
        QCOMPARE(d->text(), QStringLiteral("t \U0001F600 x\n"));
        e.undo();
        QCOMPARE(e.text(), QStringLiteral("caf\u00e9 \U0001F600 x\n"));
        QCOMPARE(d->undoStack()->index(), before);
        // A reload is no undo step, and the widget shows the file again.
        QVERIFY(e.reload(&error));
        QCOMPARE(e.text(), original);
        QVERIFY(!d->undoStack()->canUndo());
        e.discardRecovery();
    }

    void problemsPaneJumpsAndFixes()
    {
        MainWindow w(m_dir.filePath(QStringLiteral("r2")));
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        QVERIFY(w.open(path));
        ScriptEditor *e = w.currentEditor();
        // Typographic quotes pasted from the web: the fix replaces them.
        const qsizetype at = byteOffsetOf(e->text(), QStringLiteral("\"Hmm."));
        e->SendScintilla(QsciScintilla::SCI_SETTARGETRANGE, at, at + 1);
        e->SendScintilla(QsciScintilla::SCI_REPLACETARGET, 3, "\xe2\x80\x9c");
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent() && w.problems()->count() > 0,
                                 kEventTimeoutMs);
        e->SendScintilla(QsciScintilla::SCI_GOTOPOS, 0UL);
        w.problems()->activate(0);
        QCOMPARE(e->SendScintilla(QsciScintilla::SCI_GETCURRENTPOS), long(at));
        const auto &d = e->validation()->result.diagnostics.front();
        QVERIFY2(d.fix.has_value(), qPrintable(d.message));
        QVERIFY(e->applyFix(*d.fix));
        QVERIFY(!e->text().contains(QChar(0x201c)));
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent() && w.problems()->count() == 0,
                                 kEventTimeoutMs);
        e->discardRecovery();
        e->setModified(false);
    }

    void completionOffersWhatTheLanguageAllows()
    {
        const QString text = readAll(kExample);
        const CheckResult r = checkText(text, kExample);
        const LanguageService service;
        auto at = [&](const QString &marker, const QString &insert) {
            // The text with `insert` typed right after `marker`, completed at its end.
            QString t = text;
            const qsizetype i = t.indexOf(marker) + marker.size();
            t.insert(i, insert);
            return service.complete(t, i + insert.size(), r.document);
        };
        // The commands of a human, with signatures; the scene's are its own.
        const Completion human = at(QStringLiteral("<Action>"), QStringLiteral(" yuki."));
        for (const char *c : {"speak", "gesture", "posture", "gaze", "stopGaze", "write",
                              "stopGesture", "setStateParameter", "wait"})
            QVERIFY2(labels(human).contains(QLatin1String(c)), c);
        QVERIFY(!labels(human).contains(QStringLiteral("startTask")));
        QCOMPARE(human.items.front().kind, CompletionItem::Kind::Command);
        QVERIFY(human.items.front().detail.contains(u'('));
        QVERIFY(labels(at(QStringLiteral("<Action>"), QStringLiteral(" scene.")))
                    .contains(QStringLiteral("startTask")));
        // espeak-ng's voices in a voice property, then a language's variants.
        const QStringList voices =
            labels(at(QStringLiteral("<Property name=\"voice\">"), QStringLiteral("en-")));
        QVERIFY2(voices.contains(QStringLiteral("en-us")), qPrintable(voices.join(u' ')));
        QVERIFY(!voices.contains(QStringLiteral("de")));
        const QStringList variants =
            labels(at(QStringLiteral("<Property name=\"voice\">"), QStringLiteral(" de+f")));
        QVERIFY2(variants.contains(QStringLiteral("de+f3")), qPrintable(variants.join(u' ')));
        QVERIFY(!variants.contains(QStringLiteral("de+m1")));
        // A prefix filters: "ge" offers gesture only.
        QCOMPARE(labels(at(QStringLiteral("<Action>"), QStringLiteral(" yuki.ge"))),
                 QStringList{QStringLiteral("gesture")});
        // Entity names at the start of command text.
        const Completion entities = at(QStringLiteral("<Action>"), QStringLiteral(" k"));
        QCOMPARE(labels(entities), QStringList{QStringLiteral("ken")});
        QCOMPARE(entities.items.front().insert, QStringLiteral("ken."));
        // Gesture names from the character's catalog, then its adverbs.
        const QStringList gestures =
            labels(at(QStringLiteral("<Action>"), QStringLiteral(" yuki.gesture(\"")));
        for (const char *g : {"beat", "wave", "point", "invite", "shrug", "nod"})
            QVERIFY2(gestures.contains(QLatin1String(g)), g);
        const QStringList adverbs =
            labels(at(QStringLiteral("<Action>"), QStringLiteral(" yuki.gesture(\"point\", ")));
        QVERIFY(adverbs.contains(QStringLiteral("direction")) &&
                adverbs.contains(QStringLiteral("height")));
        QVERIFY(adverbs.contains(QStringLiteral("variant")) &&
                adverbs.contains(QStringLiteral("interrupt")));
        // Gaze targets: the other entities and the viewer.
        const QStringList targets =
            labels(at(QStringLiteral("<Action>"), QStringLiteral(" yuki.gaze(")));
        QVERIFY(targets.contains(QStringLiteral("ken")) &&
                targets.contains(QStringLiteral("camera")));
        // Elements the enclosing element allows; attributes not yet given; values.
        const QStringList inBody =
            labels(at(QStringLiteral("<Body startImmediately=\"intro\">"), QStringLiteral("<")));
        QVERIFY(inBody.contains(QStringLiteral("Task")) &&
                inBody.contains(QStringLiteral("Perception")));
        QVERIFY(!inBody.contains(QStringLiteral("Entity")));
        const QStringList taskAttributes =
            labels(at(QStringLiteral("<Body startImmediately=\"intro\">"),
                      QStringLiteral("<Task name=\"x\" ")));
        QVERIFY(taskAttributes.contains(QStringLiteral("priority")) &&
                taskAttributes.contains(QStringLiteral("startOn")));
        QVERIFY(!taskAttributes.contains(QStringLiteral("name")));
        const QStringList startOn = labels(at(QStringLiteral("<Body startImmediately=\"intro\">"),
                                              QStringLiteral("<Task name=\"x\" startOn=\"")));
        QVERIFY(startOn.contains(QStringLiteral("yukiSaysTomorrow")));
        QVERIFY(startOn.contains(QStringLiteral("intro.end")));
        QVERIFY(startOn.contains(QStringLiteral("yukisQuestion.begin")));
        // Inside brackets: the words of a speech act, the phases of a gesture.
        const Completion words = at(QStringLiteral("<Body startImmediately=\"intro\">"),
                                    QStringLiteral("<Task name=\"x\" startOn=\"yukisQuestion["));
        QVERIFY(labels(words).contains(QStringLiteral("4")));
        QCOMPARE(words.items[3].detail, QStringLiteral("word: you"));
        QCOMPARE(words.items[3].insert, QStringLiteral("4]."));
        const QStringList phases =
            labels(at(QStringLiteral("<Body startImmediately=\"intro\">"),
                      QStringLiteral("<Task name=\"x\" startOn=\"yukiBeat[")));
        QVERIFY2(phases.contains(QStringLiteral("stroke")), qPrintable(phases.join(u' ')));
        QVERIFY(labels(at(QStringLiteral("<Body startImmediately=\"intro\">"),
                          QStringLiteral("<Task name=\"x\" resume=\"")))
                    .contains(QStringLiteral("restart")));
        // Hover docs for a command.
        const qsizetype speak = text.indexOf(QStringLiteral("speak(")) + 2;
        QVERIFY(service.docsAt(text, speak, r.document).startsWith(QStringLiteral("speak(")));

        // In the editor: the list opens after the dot and the chosen item is inserted.
        RecoveryStore recovery(m_dir.filePath(QStringLiteral("r3")));
        ScriptEditor e(&recovery);
        e.resize(900, 600);
        e.show();
        QVERIFY(QTest::qWaitForWindowExposed(&e, kEventTimeoutMs));
        e.setText(text);
        QTRY_VERIFY_WITH_TIMEOUT(e.validationCurrent(), kEventTimeoutMs);
        const qsizetype line = byteOffsetOf(e.text(), QStringLiteral("<Action> ken.gaze(yuki)"));
        e.SendScintilla(QsciScintilla::SCI_GOTOPOS, static_cast<unsigned long>(line + 9));
        QTest::keyClicks(&e, QStringLiteral("yuki."));
        QVERIFY(e.completionLabels().contains(QStringLiteral("speak")));
        QVERIFY(e.isListActive()); // the list is on screen
        settle();
        e.window()->grab().save(QStringLiteral(MPML3D_BUILD_DIR "/completion.png"));
        QScreen *screen = e.screen();
        if (screen)
            screen->grabWindow(0).save(QStringLiteral(MPML3D_BUILD_DIR "/completion-screen.png"));
        e.chooseCompletion(QStringLiteral("speak"));
        QVERIFY(e.text().contains(QStringLiteral("<Action> yuki.speak(ken.gaze(yuki)")));
        e.discardRecovery();
    }

    void theLanguageServiceTakesAnyTextAndOffset()
    {
        // Completion and hover run on text as it is being typed: at every place of an
        // example, of the example with every seventh character gone, and of a truncated one,
        // they answer without crashing and propose only replacements inside the text.
        const QString text = readAll(kExample);
        QString mangled = text;
        for (qsizetype i = mangled.size() - 1; i >= 0; i -= 7)
            mangled.remove(i, 1);
        const LanguageService service;
        const auto doc = checkText(text, kExample).document;
        int proposals = 0;
        for (const QString &t : {text, mangled, text.left(text.size() / 2)}) {
            for (qsizetype at = 0; at <= t.size(); at += 3) {
                const Completion c = service.complete(t, at, doc);
                QVERIFY(c.empty() || (c.begin >= 0 && c.begin <= at));
                proposals += int(c.items.size());
                service.docsAt(t, at, doc);
            }
        }
        QVERIFY(proposals > 1000);
    }

    void aFailingSaveLeavesTheOldFileIntact()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        const QString before = readAll(path);
        RecoveryStore recovery(m_dir.filePath(QStringLiteral("r4")));
        ScriptEditor e(&recovery);
        QString error;
        QVERIFY(e.load(path, &error));
        // A long edit, and a file size limit the new text exceeds: the write fails midway
        // (this works for root too, who may write into read-only folders).
        e.append(QString(64 * 1024, u' ') + QStringLiteral("<!-- edit -->\n"));
        QVERIFY(e.isModified());
        const QString edited = e.text();
        rlimit old{};
        getrlimit(RLIMIT_FSIZE, &old);
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit small = old;
        small.rlim_cur = 16 * 1024;
        QCOMPARE(setrlimit(RLIMIT_FSIZE, &small), 0);
        const bool saved = e.save(&error);
        setrlimit(RLIMIT_FSIZE, &old);
        QVERIFY(!saved);
        QVERIFY2(error.contains(QStringLiteral("cannot save")), qPrintable(error));
        QCOMPARE(readAll(path), before); // the old file, untouched
        QCOMPARE(e.text(), edited);      // the edit, still there
        QVERIFY(e.isModified());
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files).size(), qsizetype(1)); // no temporary left
        // Without the limit the same save goes through.
        QVERIFY2(e.save(&error), qPrintable(error));
        QCOMPARE(readAll(path), edited);
        QVERIFY(!e.isModified());
    }

    void killedWithUnsavedTextTheNextStartRecoversIt()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        const QString before = readAll(path);
        const QString recoveryDir = dir.filePath(QStringLiteral("recovery"));
        const QString typed = QStringLiteral("typed but never saved ");
        // The child types without a pause from its start to its end, so the autosave has to
        // write while the typing goes on (it used to wait for a pause that never came).
        QProcess child;
        child.setProcessChannelMode(QProcess::ForwardedChannels);
        child.start(QCoreApplication::applicationFilePath(),
                    {QStringLiteral("--child-edit"), path, recoveryDir, typed});
        QVERIFY(child.waitForStarted());
        const auto written = [&] {
            return !QDir(recoveryDir)
                        .entryList({QStringLiteral("*.recovery.json")}, QDir::Files)
                        .isEmpty();
        };
        QTRY_VERIFY_WITH_TIMEOUT(written() || child.state() != QProcess::Running, 60000);
        QCOMPARE(child.state(), QProcess::Running); // still typing when the file came
        QVERIFY(written());
        child.kill(); // SIGKILL: nothing gets to clean up
        QVERIFY(child.waitForFinished());
        QCOMPARE(child.exitStatus(), QProcess::CrashExit);
        QCOMPARE(readAll(path), before); // never saved

        MainWindow w(recoveryDir);
        const QList<RecoveryStore::Entry> pending = w.pendingRecoveries();
        QCOMPARE(pending.size(), qsizetype(1));
        QCOMPARE(pending.front().path, QFileInfo(path).absoluteFilePath());
        ScriptEditor *e = w.recover(pending.front());
        // The file with what was typed up to the last autosave: keys of `typed`, repeated.
        QVERIFY(e->text().startsWith(before));
        const QString kept = e->text().mid(before.size());
        QVERIFY(!kept.isEmpty());
        QVERIFY2(typed.repeated(kept.size() / typed.size() + 1).startsWith(kept), qPrintable(kept));
        QVERIFY(e->hasUnsavedChanges());
        QCOMPARE(e->path(), QFileInfo(path).absoluteFilePath());
        // Saving it ends the recovery, and nothing of it is left (no entry, no lock).
        QString error;
        QVERIFY(e->save(&error));
        QCOMPARE(readAll(path), before + kept);
        QVERIFY(w.pendingRecoveries().isEmpty());
        QCOMPARE(QDir(recoveryDir).entryList(QDir::Files), QStringList());
    }

    void aFileChangedOnDiskIsNoticed()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        MainWindow w(m_dir.filePath(QStringLiteral("r5")));
        int asked = 0;
        bool reload = true;
        w.setExternalChangeHandler([&](ScriptEditor *) {
            ++asked;
            return reload;
        });
        QVERIFY(w.open(path));
        ScriptEditor *e = w.currentEditor();
        const QByteArray changed =
            readAll(path)
                .replace(QStringLiteral("Yuki and Ken"), QStringLiteral("Changed"))
                .toUtf8();
        QVERIFY(writeAll(path, changed));
        QTRY_COMPARE_WITH_TIMEOUT(asked, 1, kEventTimeoutMs);
        QVERIFY(e->text().contains(QStringLiteral("<Title>Changed</Title>")));
        QVERIFY(!e->isModified());
        // Keep: the editor's text stays and counts as unsaved.
        reload = false;
        QVERIFY(writeAll(path, QByteArray(changed).replace("Changed", "Again")));
        QTRY_COMPARE_WITH_TIMEOUT(asked, 2, kEventTimeoutMs);
        QVERIFY(e->text().contains(QStringLiteral("<Title>Changed</Title>")));
        QVERIFY(e->hasUnsavedChanges());
        // Our own save is not a change by another program: once a watcher of our own has
        // seen the save, the editor's notice of it (if any) is due, and none came.
        QFileSystemWatcher saved({path});
        QSignalSpy seen(&saved, &QFileSystemWatcher::fileChanged);
        QString error;
        QVERIFY(e->save(&error));
        QVERIFY(seen.count() > 0 || seen.wait(kEventTimeoutMs));
        QCoreApplication::processEvents();
        QCoreApplication::processEvents();
        QCOMPARE(asked, 2);
    }

    void playingAnExampleReachesItsEnd()
    {
        QTemporaryDir dir;
        MainWindow w(m_dir.filePath(QStringLiteral("r6")));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w, kEventTimeoutMs));
        QVERIFY(w.open(copyOf(dir)));
        ScriptEditor *e = w.currentEditor();
        // An unsaved edit plays too: ken says something else.
        e->setText(e->text().replace(QStringLiteral("Hmm. I am not sure yet."),
                                     QStringLiteral("Perhaps tomorrow then.")));
        QSignalSpy finished(w.playback(), &player::Playback::finished);
        QVERIFY(w.play());
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(),
                                 kEventTimeoutMs); // its check may still run
        w.playback()->pause();                     // the test drives the clock
        for (int i = 0; i < 400 && finished.isEmpty(); ++i)
            w.playback()->advance(0.25);
        QCOMPARE(finished.size(), 1);
        QVERIFY(w.playback()->time() > 5);
        const EventModel *log = w.eventLog()->model();
        QVERIFY(log->rowCount() > 50);
        bool said = false, ended = false;
        for (int i = 0; i < log->rowCount(); ++i) {
            const player::TraceEvent &ev = log->at(i);
            said = said || ev.toJsonLine().contains(QStringLiteral("\"word\":\"Perhaps\""));
            ended = ended || (ev.kind == u"task.end" &&
                              ev.toJsonLine().contains(QStringLiteral("\"intro\"")));
        }
        QVERIFY(said);
        QVERIFY(ended);
        // The viewport shows both agents; the log filters and jumps to the source line.
        QCOMPARE(w.viewport()->scene().agents.size(), size_t(2));
        w.eventLog()->setFilter(QStringLiteral("Perhaps"));
        QVERIFY(w.eventLog()->shownCount() >= 1);
        // A click on an event with a source line (the word's subaction) shows the line.
        bool jumped = false;
        for (int row = 0; row < w.eventLog()->shownCount() && !jumped; ++row) {
            e->setCursorPosition(0, 0);
            w.eventLog()->activate(row);
            int line = 0, index = 0;
            e->getCursorPosition(&line, &index);
            jumped = e->text(line).contains(QStringLiteral("Perhaps tomorrow then."));
        }
        QVERIFY(jumped);
        w.grab().save(QStringLiteral(MPML3D_BUILD_DIR "/ide-played.png"));
        e->discardRecovery();
        e->setModified(false);
    }

    void simulatedInputFiresThePerception()
    {
        // The museum guide explains the vase when the visitor asks how old it is.
        MainWindow w(m_dir.filePath(QStringLiteral("r8")));
        QVERIFY(w.open(QStringLiteral(MPML3D_SOURCE_DIR "/examples/museum-guide.mpml3d")));
        QVERIFY(w.play());
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(),
                                 kEventTimeoutMs); // its check may still run
        player::Playback *p = w.playback();
        p->pause();
        p->advance(1.0);
        auto fired = [&](const QString &perception) {
            const EventModel *log = w.eventLog()->model();
            for (int i = 0; i < log->rowCount(); ++i)
                if (log->at(i).kind == u"perception.fire" &&
                    log->at(i).toJsonLine().contains(u'"' + perception + u'"'))
                    return log->at(i).time;
            return -1.0;
        };
        QCOMPARE(fired(QStringLiteral("visitorAsks")), -1.0);
        // A typed sentence arrives word by word: "old", the second word, one gap later.
        const double said = p->time();
        w.inputPanel()->say(QStringLiteral("visitor"), QStringLiteral("How old is it?"));
        p->advance(1.5);
        const double asked = fired(QStringLiteral("visitorAsks"));
        QVERIFY2(std::abs(asked - (said + InputPanel::kWordGap)) < 1.0 / 60 + 1e-9,
                 qPrintable(QStringLiteral("%1 %2").arg(asked).arg(said)));
        // The inspector shows the states live, and an edit there is input too.
        QCOMPARE(w.inspector()->shown(QStringLiteral("visitor"), QStringLiteral("saysWord")),
                 QStringLiteral("\"it\""));
        QVERIFY(w.inspector()->edit(QStringLiteral("visitor"), QStringLiteral("gazeAt"),
                                    QStringLiteral("vase")));
        QVERIFY(!w.inspector()->edit(QStringLiteral("visitor"), QStringLiteral("attention"),
                                     QStringLiteral("very")));
        p->advance(0.1);
        QVERIFY(fired(QStringLiteral("visitorLooksAtVase")) > 0);
        QCOMPARE(w.inspector()->shown(QStringLiteral("visitor"), QStringLiteral("gazeAt")),
                 QStringLiteral("\"vase\""));
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w, kEventTimeoutMs));
        w.findChild<QDockWidget *>(QStringLiteral("states"))->raise();
        w.findChild<QDockWidget *>(QStringLiteral("events"))->raise();
        settle();
        w.grab().save(QStringLiteral(MPML3D_BUILD_DIR "/ide-states.png"));
        // The fire button fires a perception at once.
        QVERIFY(w.inputPanel()->fire(QStringLiteral("visitorLooksAtVase")));
        QVERIFY(!w.inputPanel()->fire(QStringLiteral("nobodyLooks")));
        // The session's input, as an input file, replays to the same reaction.
        const QString recorded = w.inputPanel()->recorded();
        QVERIFY2(recorded.contains(QStringLiteral("visitor.saysWord \"old\"")),
                 qPrintable(recorded));
        QVERIFY(recorded.contains(QStringLiteral("visitor.gazeAt \"vase\"")));
        QTemporaryDir dir;
        const QString file = dir.filePath(QStringLiteral("session.input"));
        QVERIFY(writeAll(file, recorded.toUtf8()));
        QVERIFY(w.play(file));
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(),
                                 kEventTimeoutMs); // its check may still run
        p->pause();
        p->advance(3.0);
        // (the file keeps milliseconds)
        QVERIFY2(std::abs(fired(QStringLiteral("visitorAsks")) - asked) < 1e-3,
                 qPrintable(QString::number(fired(QStringLiteral("visitorAsks")))));
    }

    void gestureTriggerInterruptsARunningGesture()
    {
        MainWindow w(m_dir.filePath(QStringLiteral("r9")));
        QVERIFY(w.open(kExample));
        QVERIFY(w.play());
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(),
                                 kEventTimeoutMs); // its check may still run
        player::Playback *p = w.playback();
        p->pause();
        GestureTrigger *t = w.gestureTrigger();
        t->selectAgent(QStringLiteral("ken"));
        QVERIFY(t->gestureButtons().contains(QStringLiteral("wave")));
        QVERIFY(t->gestureButtons().contains(QStringLiteral("point")));
        anim::GestureChannel *ken = p->player()->body(QStringLiteral("ken"));
        t->setRepeat(true);
        QVERIFY(t->trigger(QStringLiteral("wave")));
        p->advance(0.8);
        const std::uint64_t wave = ken->current();
        QVERIFY(wave != 0);
        QCOMPARE(ken->state(), anim::GestureChannel::State::Gesture);
        // Anytime interruption: pointing cuts into the wave with a transition at once.
        t->setRepeat(false);
        t->setAdverb(QStringLiteral("direction"), 1.0f);
        QVERIFY(t->trigger(QStringLiteral("point")));
        p->stepOnce();
        QCOMPARE(ken->state(), anim::GestureChannel::State::Transition);
        QVERIFY(ken->current() != wave);
        QVERIFY(!t->trigger(QStringLiteral("moonwalk")));
        // Stop (S, here pressed in the viewport) returns to rest gracefully.
        p->advance(1.0);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w, kEventTimeoutMs));
        QCOMPARE(ken->state(), anim::GestureChannel::State::Gesture); // pointing
        QTest::keyClick(w.viewport(), Qt::Key_S);
        p->stepOnce();
        QCOMPARE(ken->state(), anim::GestureChannel::State::Transition);
        for (int i = 0; i < 20 && ken->state() != anim::GestureChannel::State::Rest; ++i)
            p->advance(0.25);
        QCOMPARE(ken->state(), anim::GestureChannel::State::Rest);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w, kEventTimeoutMs));
        w.findChild<QDockWidget *>(QStringLiteral("trigger"))->raise();
        settle();
        w.grab().save(QStringLiteral(MPML3D_BUILD_DIR "/ide-gesture-trigger.png"));
    }

    void gestureCatalogsAreDocumentsToo()
    {
        // A gestures file is checked by the catalog reader, not as a presentation.
        RecoveryStore recovery(m_dir.filePath(QStringLiteral("r10")));
        ScriptEditor e(&recovery);
        QString error;
        QVERIFY(
            e.load(QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin/gestures.xml"),
                   &error));
        QVERIFY(e.isCatalog());
        QTRY_VERIFY_WITH_TIMEOUT(e.validationCurrent(), kEventTimeoutMs);
        QVERIFY2(e.validation()->result.diagnostics.isEmpty(),
                 qPrintable(formatDiagnosticsText({}, e.validation()->result.diagnostics)));
        const int line =
            int(e.text().left(e.text().indexOf(QStringLiteral("type=\"posture\""))).count(u'\n'));
        e.setText(e.text().replace(QStringLiteral("type=\"posture\""),
                                   QStringLiteral("type=\"postur\"")));
        QTRY_VERIFY_WITH_TIMEOUT(e.validationCurrent(), kEventTimeoutMs);
        const Diagnostics &d = e.validation()->result.diagnostics;
        QVERIFY(!d.isEmpty());
        QCOMPARE(d.front().range.start.line, line + 1);
        QVERIFY2(d.front().message.contains(QStringLiteral("postur")),
                 qPrintable(d.front().message));
        e.discardRecovery();
    }

    /// The occurrences are the plot's references: every use of a name groups with what it
    /// resolves to (a task's manager with its entity), and a use that resolves to nothing
    /// (a typo) groups with nothing, so renaming ken leaves kenn alone.
    void occurrencesAreWhatNamesResolveTo()
    {
        const CheckResult r = checkText(QStringLiteral(R"(<MPML3D>
  <Head><Entities>
    <Entity type="human" name="ken"><StateParameter name="mood" type="float" value="0"/></Entity>
  </Entities></Head>
  <Body startImmediately="intro">
    <Perception name="calm" condition="ken.mood &lt; 0.5"/>
    <Task name="intro" manager="ken" startOn="calm">
      <Action> ken.speak("Hi") </Action>
      <Action> kenn.speak("Typo") </Action>
    </Task>
  </Body>
</MPML3D>)"),
                                        QStringLiteral("o.mpml3d"));
        const QString &text = r.document->text;
        const QList<Occurrence> all = occurrences(*r.plot);
        auto keyAt = [&](const QString &needle, int offset) {
            const Occurrence *o = occurrenceAt(all, text.indexOf(needle) + offset);
            return o ? o->key : QString();
        };
        QCOMPARE(keyAt(QStringLiteral("kenn."), 1), QString());
        QStringList ken;
        for (const Occurrence &o : all)
            if (o.key == u"entity:ken") ken << text.mid(o.begin - 9, 9);
        // Its definition, the condition, the manager and the command; not the typo.
        QCOMPARE(ken, (QStringList{QStringLiteral("n\" name=\""), QStringLiteral("ndition=\""),
                                   QStringLiteral("manager=\""), QStringLiteral("<Action> ")}));
        QCOMPARE(keyAt(QStringLiteral("ken.mood"), 5), QStringLiteral("state:ken.mood"));
        QStringList definitions;
        for (const Occurrence &o : all)
            if (o.definition) definitions << o.label;
        QCOMPARE(definitions,
                 (QStringList{QStringLiteral("entity ken"), QStringLiteral("state ken.mood"),
                              QStringLiteral("perception calm"), QStringLiteral("task intro")}));
        QCOMPARE(keyAt(QStringLiteral("startOn=\"calm"), 10), QStringLiteral("name:calm"));
    }

    void goToDefinitionFindReferencesOutline()
    {
        MainWindow w(m_dir.filePath(QStringLiteral("r11")));
        QVERIFY(w.open(kExample));
        ScriptEditor *e = w.currentEditor();
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent(), kEventTimeoutMs);
        const QString text = e->text();
        // From a use of ken (the gaze target) to the Entity that declares him.
        const qsizetype use = byteOffsetOf(text, QStringLiteral("yuki.gaze(ken)")) + 11;
        e->SendScintilla(QsciScintilla::SCI_GOTOPOS, static_cast<unsigned long>(use));
        QVERIFY(e->goToDefinition());
        QCOMPARE(e->SendScintilla(QsciScintilla::SCI_GETCURRENTPOS),
                 long(byteOffsetOf(text, QStringLiteral("ken\" resourcePath"))));
        // Every use of a perception: its definition and the task that starts on it.
        const qsizetype perception = byteOffsetOf(text, QStringLiteral("yukiSaysTomorrow")) + 2;
        e->SendScintilla(QsciScintilla::SCI_GOTOPOS, static_cast<unsigned long>(perception));
        const QList<Occurrence> refs = e->findReferences();
        QCOMPARE(refs.size(), qsizetype(2));
        QVERIFY(refs.front().definition);
        QVERIFY(text.mid(refs.back().begin - 9, 9) == QStringLiteral("startOn=\""));
        QCOMPARE(w.references()->count(), 2);
        // A state: its StateParameter, the binding and the setStateParameter that sets it.
        const qsizetype state = byteOffsetOf(text, QStringLiteral("\"arousal\", 0.9")) + 2;
        e->SendScintilla(QsciScintilla::SCI_GOTOPOS, static_cast<unsigned long>(state));
        QVERIFY(e->findReferences().size() >= 3);
        // The outline lists the entities with their states, the tasks and perceptions.
        QTreeWidget *outline = w.outline();
        QCOMPARE(outline->topLevelItemCount(), 3);
        QStringList entities, tasks;
        for (int i = 0; i < outline->topLevelItem(0)->childCount(); ++i)
            entities << outline->topLevelItem(0)->child(i)->text(0);
        for (int i = 0; i < outline->topLevelItem(1)->childCount(); ++i)
            tasks << outline->topLevelItem(1)->child(i)->text(0);
        QCOMPARE(entities, (QStringList{QStringLiteral("yuki"), QStringLiteral("ken"),
                                        QStringLiteral("user")}));
        QVERIFY(tasks.contains(QStringLiteral("intro")) && tasks.contains(QStringLiteral("reply")));
        QCOMPARE(outline->topLevelItem(0)->child(0)->childCount(), 2); // arousal, extraversion
    }

    void findAndReplace()
    {
        MainWindow w(m_dir.filePath(QStringLiteral("r12")));
        QTemporaryDir dir;
        QVERIFY(w.open(copyOf(dir)));
        ScriptEditor *e = w.currentEditor();
        FindBar *find = w.findBar();
        find->setEditor(e);
        find->setFindText(QStringLiteral("ken"));
        QVERIFY(find->findNext());
        QCOMPARE(e->selectedText().toLower(), QStringLiteral("ken")); // "Ken" in the comment too
        find->setOptions(true, true, false);
        const QRegularExpression word(QStringLiteral("\\bken\\b"));
        const int before = int(e->text().count(word));
        QVERIFY(before >= 5);
        find->setReplaceText(QStringLiteral("kenji"));
        QCOMPARE(find->replaceAll(), before);
        QCOMPARE(int(e->text().count(QStringLiteral("kenji"))), before);
        QVERIFY(!e->text().contains(word));
        QVERIFY(e->text().contains(QStringLiteral("Ken"))); // case kept apart
        e->undo();                                          // one step undoes them all
        QCOMPARE(int(e->text().count(QStringLiteral("kenji"))), 0);
        find->setFindText(QStringLiteral("no such text"));
        QVERIFY(!find->findNext());
        e->discardRecovery();
        e->setModified(false);
    }

    void aRunawayLoopShowsOnItsScriptLine()
    {
        // Each task's state change starts the other in the same instant, forever: the
        // player stops the cascade and the editor marks the line it names.
        MainWindow w(m_dir.filePath(QStringLiteral("r13")));
        ScriptEditor *e = w.newDocument();
        e->setText(QStringLiteral(
            "<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\">\n"
            "<StateParameter name=\"x\" type=\"int\" value=\"0\"/>\n"
            "<StateParameter name=\"y\" type=\"int\" value=\"0\"/></Entity></Entities></Head>\n"
            "<Body startImmediately=\"tb\">\n"
            "<Perception name=\"px\"> onChange(yuki, \"x\") </Perception>\n"
            "<Perception name=\"py\"> onChange(yuki, \"y\") </Perception>\n"
            "<Task name=\"ta\" startOn=\"px\"><Action>yuki.setStateParameter(\"y\", 1)</Action>\n"
            "<Action>yuki.setStateParameter(\"y\", 0)</Action></Task>\n"
            "<Task name=\"tb\" startOn=\"py\"><Action>yuki.setStateParameter(\"x\", 1)</Action>\n"
            "<Action>yuki.setStateParameter(\"x\", 0)</Action></Task>\n"
            "</Body></MPML3D>\n"));
        QVERIFY(w.play());
        QTRY_VERIFY_WITH_TIMEOUT(w.playback()->loaded(),
                                 kEventTimeoutMs); // its check may still run
        w.playback()->pause();
        w.playback()->advance(0.1);
        // The player names the start tag of the element whose event was one too many: one of
        // the loop's perceptions or tasks (lines 5, 6, 7 and 9).
        const EventModel *log = w.eventLog()->model();
        int named = 0;
        for (int i = 0; i < log->rowCount() && named == 0; ++i)
            if (log->at(i).kind == u"diag")
                named = QJsonDocument::fromJson(log->at(i).toJsonLine().toUtf8())
                            .object()
                            .value(QStringLiteral("line"))
                            .toInt();
        QVERIFY2(QList<int>({5, 6, 7, 9}).contains(named), qPrintable(QString::number(named)));
        // That line, and no other, carries the marker and the message (lines count from 0).
        QList<int> marked;
        for (int line = 0; line < e->lines(); ++line)
            if (e->markersAtLine(line) & (1 << 3)) marked << line;
        QCOMPARE(marked, QList<int>{named - 1});
        QVERIFY2(e->annotation(named - 1).contains(QStringLiteral("while playing: runaway loop")),
                 qPrintable(e->annotation(named - 1)));
        e->discardRecovery();
        e->setModified(false);
    }

    void preferencesAndRecentFilesAreKept()
    {
        QSettings().setValue(QStringLiteral("editor/autosaveDelay"), 5000);
        {
            MainWindow w(m_dir.filePath(QStringLiteral("r14")));
            QVERIFY(w.open(kExample));
            QCOMPARE(w.currentEditor()->autosaveDelay(), 5000);
            QCOMPARE(w.recentFiles().front(), QFileInfo(kExample).absoluteFilePath());
            QSettings().setValue(QStringLiteral("editor/autosaveDelay"), 60000); // capped at 15 s
            w.applyPreferences();
            QCOMPARE(w.currentEditor()->autosaveDelay(), 15000);
        }
        QSettings().remove(QStringLiteral("editor/autosaveDelay"));
        MainWindow again(m_dir.filePath(QStringLiteral("r14")));
        QCOMPARE(again.recentFiles().front(), QFileInfo(kExample).absoluteFilePath());
    }

    void aScriptWithErrorsDoesNotPlay()
    {
        MainWindow w(m_dir.filePath(QStringLiteral("r7")));
        ScriptEditor *e = w.newDocument();
        e->setText(QStringLiteral(
            "<MPML3D><Head><Entities><Entity type=\"human\" name=\"a\"/></Entities></Head>"
            "<Body><Task name=\"t\"><Action>a.speek(\"x\")</Action></Task></Body></MPML3D>"));
        // Play waits for the check of the text just set, without blocking: Play says so,
        // Stop may cancel it; when the check arrives its errors keep the run from starting.
        auto action = [&w](const QString &prefix) -> QAction * {
            for (QAction *a : w.findChildren<QAction *>())
                if (a->text().startsWith(prefix)) return a;
            return nullptr;
        };
        if (w.play() && w.workspace()->pendingPlay()) {
            QVERIFY(action(QStringLiteral("Waiting for the check")));
            QVERIFY(action(QStringLiteral("&Stop"))->isEnabled());
        }
        QTRY_VERIFY_WITH_TIMEOUT(!w.workspace()->pendingPlay(), kEventTimeoutMs);
        QVERIFY(!w.playback()->loaded());
        QVERIFY(w.problems()->count() >= 1);
        QCOMPARE(w.statusBar()->currentMessage(),
                 QStringLiteral("Fix the errors first: the presentation cannot play."));
        QVERIFY(action(QStringLiteral("&Play")));
        QVERIFY(!action(QStringLiteral("&Stop"))->isEnabled());
        // Stop while it waits: no run, no message about the errors.
        e->setText(e->text().replace(QStringLiteral("speek"), QStringLiteral("speak")));
        w.statusBar()->clearMessage();
        QVERIFY(w.play());
        QVERIFY(w.workspace()->pendingPlay());
        action(QStringLiteral("&Stop"))->trigger();
        QVERIFY(!w.workspace()->pendingPlay());
        QVERIFY(action(QStringLiteral("&Play")));
        QTRY_VERIFY_WITH_TIMEOUT(e->validationCurrent(), kEventTimeoutMs);
        QTest::qWait(0);
        QVERIFY(!w.playback()->loaded());
        e->discardRecovery();
        e->setModified(false);
    }

private:
    QTemporaryDir m_dir;
};

int main(int argc, char **argv)
{
    if (argc == 5 && qstrcmp(argv[1], "--child-edit") == 0) return childEdit(argc, argv);
    QApplication app(argc, argv);
    TestEditor t;
    return QTest::qExec(&t, argc, argv);
}
#include "tst_editor.moc"
