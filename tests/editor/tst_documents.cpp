// The IDE's documents and their files: what opens as text and what read-only, the autosave
// while typing, recovery files of several IDEs sharing a folder, the first start's example,
// the prompt for a file changed by another program. Under Xvfb. Tests that need a second
// process (a recovery file's owner) run this binary again as that process.
#include "documents/recovery.h"
#include "editor/mainwindow.h"
#include "editor/problemspane.h"
#include "editor/scripteditor.h"
#include "waits.h"

#include <QApplication>
#include <QJsonDocument>
#include <QJsonObject>
#include <QLabel>
#include <QMessageBox>
#include <QProcess>
#include <QPushButton>
#include <QRandomGenerator>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QTimer>
#include <QtTest>

#include <cstdio>
#include <functional>

using namespace mpml3d;
using namespace mpml3d::editor;
using mpml3d::test::kEventTimeoutMs;
using mpml3d::test::kProcessTimeoutMs;

namespace {

const QString kExample = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");

QByteArray bytesOf(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray("(unreadable)");
}

bool writeAll(const QString &path, const QByteArray &bytes)
{
    QFile f(path);
    return f.open(QIODevice::WriteOnly) && f.write(bytes) == bytes.size();
}

QStringList entryFiles(const QString &folder)
{
    return QDir(folder).entryList({QStringLiteral("*.recovery.json")}, QDir::Files);
}

/// A copy of the example in `dir` (the tests edit and save it).
QString copyOf(const QTemporaryDir &dir)
{
    const QString path = dir.filePath(QFileInfo(kExample).fileName());
    QFile::copy(kExample, path);
    QFile(path).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    return path;
}

/// Answers the message boxes that open while it lives: `answer` gets each one once, from
/// inside the box's own event loop, and presses a key or clicks a button (always: the
/// checks come after, outside the box's loop).
class Answerer : public QObject
{
public:
    explicit Answerer(std::function<void(QMessageBox *)> answer) : m_answer(std::move(answer))
    {
        connect(&m_poll, &QTimer::timeout, this, [this] {
            auto *box = qobject_cast<QMessageBox *>(QApplication::activeModalWidget());
            // (a mark on the box: the next box may have the same address)
            if (!box || box->property("answered").toBool() || !box->isVisible()) return;
            box->setProperty("answered", true);
            ++asked;
            m_answer(box);
        });
        m_poll.start(20);
    }
    int asked = 0;

private:
    std::function<void(QMessageBox *)> m_answer;
    QTimer m_poll;
};

/// Presses a key where the user's key goes: the box's focused button (or the box).
void press(QMessageBox *box, Qt::Key key)
{
    QTest::keyClick(box->focusWidget() ? box->focusWidget() : box, key);
}

QStringList buttonTexts(const QMessageBox *box)
{
    QStringList out;
    for (QAbstractButton *b : box->buttons())
        out << b->text().remove(u'&');
    return out;
}

QString defaultText(const QMessageBox *box)
{
    return box->defaultButton() ? box->defaultButton()->text().remove(u'&') : QString();
}

/// The child that owns a recovery entry: writes TEXT for PATH into DIR, says "ready" and
/// waits (for its stdin to close or to be killed).
int childStore(char **argv)
{
    RecoveryStore store(QString::fromLocal8Bit(argv[2]));
    QString error;
    if (!store.write(RecoveryStore::newId(), QString::fromLocal8Bit(argv[3]),
                     QString::fromUtf8(argv[4]), &error)) {
        std::fprintf(stderr, "%s\n", qPrintable(error));
        return 3;
    }
    std::printf("ready\n");
    std::fflush(stdout);
    while (std::getchar() != EOF) {
    }
    return 0;
}

/// A live owner of an entry (see childStore), started and waited for.
struct Owner
{
    QProcess process;
    bool start(const QString &folder, const QString &path, const QString &text)
    {
        process.setProcessChannelMode(QProcess::ForwardedErrorChannel);
        process.start(QCoreApplication::applicationFilePath(),
                      {QStringLiteral("--child-store"), folder, path, text});
        QByteArray said;
        while (!said.contains('\n') && process.waitForReadyRead(kProcessTimeoutMs))
            said += process.readAllStandardOutput();
        return said.startsWith("ready");
    }
    /// SIGKILL, as a crash: its lock stays behind with its PID.
    bool kill()
    {
        process.kill();
        return process.waitForFinished(kProcessTimeoutMs) &&
               process.exitStatus() == QProcess::CrashExit;
    }
    ~Owner()
    {
        if (process.state() != QProcess::NotRunning) kill();
    }
};

} // namespace

class TestDocuments : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void filesThatAreNotUtf8TextOpenReadOnly_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::addColumn<qsizetype>("badAt"); ///< the first offending byte; -1: anywhere
        const QByteArray head = "<MPML3D>\n  <Head/>\n  x";
        const QByteArray tail = "y\n  <Body/>\n</MPML3D>\n";
        const qsizetype at = head.size();
        auto bad = [&](const char *name, const QByteArray &b) {
            QTest::newRow(name) << head + b + tail << at;
        };
        bad("NUL byte", QByteArray(1, '\0'));
        bad("NUL bytes in a row", QByteArray(40, '\0'));
        bad("a lone continuation byte", "\x80");
        bad("0xFF", "\xff");
        bad("0xFE", "\xfe");
        bad("a lead byte without its continuation", "\xc3(");
        bad("a three-byte sequence cut short", "\xe2\x82");
        bad("a cut sequence that starts like the replacement character", "\xef\xbf");
        bad("an overlong slash", "\xc0\xaf");
        bad("an overlong three-byte NUL", "\xe0\x80\x80");
        bad("an encoded surrogate", "\xed\xa0\x80");
        bad("beyond U+10FFFF", "\xf4\x90\x80\x80");
        bad("Latin-1 text", "\xe9t\xe9");
        QTest::newRow("NUL at the start") << QByteArray("\0<MPML3D/>\n", 11) << qsizetype(0);
        QTest::newRow("a sequence cut short at the end")
            << QByteArray("<MPML3D/>\n\xe2\x82") << qsizetype(10);
        QTest::newRow("after a byte order mark")
            << QByteArray("\xef\xbb\xbf<MPML3D/>\n\xff") << qsizetype(13);
        QString utf16 = QStringLiteral("<MPML3D/>\n");
        QByteArray le("\xff\xfe");
        le.append(reinterpret_cast<const char *>(utf16.utf16()), utf16.size() * 2);
        QTest::newRow("UTF-16 with its byte order mark") << le << qsizetype(0);
        QList<quint32> words(300 * 1024 / 4);
        QRandomGenerator(16).fillRange(words.data(), words.size());
        const QByteArray noise(reinterpret_cast<const char *>(words.constData()),
                               words.size() * qsizetype(sizeof(quint32)));
        QTest::newRow("300 KB of random bytes") << noise << qsizetype(-1);
        QTest::newRow("a PNG image")
            << bytesOf(QStringLiteral(MPML3D_SOURCE_DIR "/resources/doc/ide.png")) << qsizetype(0);
    }

    void filesThatAreNotUtf8TextOpenReadOnly()
    {
        // Shown as far as it goes, read-only with a banner that says why; never written
        // back, neither by Save nor Save As nor the autosave.
        QFETCH(QByteArray, bytes);
        QFETCH(qsizetype, badAt);
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("not-text.mpml3d"));
        QVERIFY(writeAll(path, bytes));
        const QString recovery = dir.filePath(QStringLiteral("recovery"));
        MainWindow w(recovery);
        w.setExternalChangeHandler([](ScriptEditor *) { return true; }); // the test reloads
        w.resize(1024, 768);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.open(path));
        ScriptEditor *e = w.currentEditor();
        const QString reason = e->readOnlyReason();
        QVERIFY(!reason.isEmpty());
        QVERIFY2(reason.contains(path), qPrintable(reason));
        if (badAt >= 0) {
            const QString where = QStringLiteral("byte %1 (line %2,")
                                      .arg(badAt)
                                      .arg(bytes.left(badAt).count('\n') + 1);
            QVERIFY2(reason.contains(where), qPrintable(reason + QStringLiteral(" / ") + where));
        }
        QVERIFY(e->isReadOnly());
        QVERIFY(e->banner()->isVisible());
        QVERIFY(e->banner()->text().contains(reason));
        // Nothing was checked, and the Problems pane does not claim "No problems".
        QTRY_VERIFY_WITH_TIMEOUT(w.problems()->summary().startsWith(QStringLiteral("Not checked")),
                                 kEventTimeoutMs);
        QVERIFY(e->banner()->geometry().bottom() < e->viewport()->geometry().top() + 1);
        if (bytes.endsWith("</MPML3D>\n")) // what follows the bad byte is shown too
            QVERIFY(e->text().endsWith(QStringLiteral("</MPML3D>\n")));
        // Keys do nothing; saving refuses and says why; the file is as it was.
        const QString shown = e->text();
        e->setFocus();
        QTest::keyClicks(e, QStringLiteral("typed"));
        QTest::keyClick(e, Qt::Key_Delete);
        QTest::keyClick(e, Qt::Key_Backspace);
        QCOMPARE(e->text(), shown);
        QVERIFY(!e->hasUnsavedChanges());
        QString error;
        QVERIFY(!e->save(&error));
        QVERIFY2(error.contains(QStringLiteral("read-only")), qPrintable(error));
        QVERIFY(!e->saveAs(dir.filePath(QStringLiteral("copy.mpml3d")), &error));
        e->markUnsaved(); // as "Keep" after a change on disk would
        e->autosaveNow();
        QVERIFY(!e->hasUnsavedChanges());
        QCOMPARE(bytesOf(path), bytes);
        QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("copy.mpml3d"))));
        QCOMPARE(entryFiles(recovery), QStringList());
        if (QByteArray(QTest::currentDataTag()) == "NUL byte")
            w.grab().save(QStringLiteral(MPML3D_BUILD_DIR "/read-only-banner.png"));
        // Once the file is text, a reload makes the document editable again.
        QVERIFY(writeAll(path, "<MPML3D/>\n"));
        QVERIFY2(e->reload(&error), qPrintable(error));
        QCOMPARE(e->readOnlyReason(), QString());
        QVERIFY(!e->isReadOnly());
        QVERIFY(!e->banner()->isVisible());
    }

    void utf8TextRoundTripsByteForByte_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::newRow("ASCII") << QByteArray("<MPML3D/>\n");
        QTest::newRow("two-, three- and four-byte characters")
            << QByteArray("<MPML3D><!-- caf\xc3\xa9 \xe3\x81\x93\xe3\x82\x93 \xf0\x9f\x98\x80 "
                          "--></MPML3D>\n");
        QTest::newRow("a replacement character that is in the file")
            << QByteArray("<MPML3D><!-- \xef\xbf\xbd --></MPML3D>\n");
        QTest::newRow("a byte order mark") << QByteArray("\xef\xbb\xbf<MPML3D/>\n");
        QTest::newRow("CRLF line ends") << QByteArray("<MPML3D>\r\n<Head/>\r\n</MPML3D>\r\n");
        QTest::newRow("CR line ends") << QByteArray("<MPML3D>\r<Head/>\r</MPML3D>\r");
        QTest::newRow("no final line end") << QByteArray("<MPML3D/>");
        QTest::newRow("tabs and control characters") << QByteArray("<MPML3D>\t\x01\x1f</MPML3D>");
        QTest::newRow("empty") << QByteArray();
        QTest::newRow("the example") << bytesOf(kExample);
    }

    void utf8TextRoundTripsByteForByte()
    {
        QFETCH(QByteArray, bytes);
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("text.mpml3d"));
        QVERIFY(writeAll(path, bytes));
        RecoveryStore recovery(dir.filePath(QStringLiteral("recovery")));
        ScriptEditor e(&recovery);
        QString error;
        QVERIFY2(e.load(path, &error), qPrintable(error));
        QCOMPARE(e.readOnlyReason(), QString());
        QVERIFY(!e.isReadOnly());
        QVERIFY(!e.banner()->isVisible());
        QVERIFY(e.save(&error));
        QCOMPARE(bytesOf(path), bytes);
        // An edit at the end: the file is the old bytes and the edit.
        e.SendScintilla(QsciScintilla::SCI_DOCUMENTEND);
        QTest::keyClicks(&e, QStringLiteral("z"));
        QVERIFY(e.save(&error));
        QCOMPARE(bytesOf(path), bytes + "z");
    }

    void autosaveWritesWhileTheUserKeepsTyping()
    {
        // A key every 50 ms and a delay of 1 s: the recovery file comes while the typing
        // goes on (the delay runs from the first unsaved edit, not from the last), and
        // again, with the newer text, while it still goes on.
        QTemporaryDir dir;
        const QString folder = dir.filePath(QStringLiteral("recovery"));
        RecoveryStore recovery(folder);
        ScriptEditor e(&recovery);
        QString error;
        QVERIFY(e.load(copyOf(dir), &error));
        const QString original = e.text();
        e.setPreferences(10, 250, 1000);
        e.SendScintilla(QsciScintilla::SCI_DOCUMENTEND);
        int keys = 0;
        QTimer typing;
        connect(&typing, &QTimer::timeout, &e, [&] {
            QTest::keyClicks(&e, QStringLiteral("k"));
            ++keys;
        });
        typing.start(50);
        const QString entry = QDir(folder).filePath(e.recoveryId() + ".recovery.json");
        // How many of the keys the recovery file holds (-1: not the file with keys typed).
        const auto kept = [&] {
            const QString t =
                QJsonDocument::fromJson(bytesOf(entry)).object().value(u"text").toString();
            const QString typed = t.mid(original.size());
            return t.startsWith(original) && !typed.isEmpty() &&
                           typed == QString(typed.size(), u'k')
                       ? int(typed.size())
                       : -1;
        };
        QTRY_VERIFY_WITH_TIMEOUT(QFile::exists(entry), kEventTimeoutMs);
        QVERIFY(typing.isActive());
        const int first = kept();
        QVERIFY(first >= 1);
        QVERIFY(first <= keys);
        // A newer recovery file with more of the keys, typing all the while.
        QTRY_VERIFY_WITH_TIMEOUT(kept() > first, kEventTimeoutMs);
        QVERIFY(typing.isActive());
        typing.stop();
        QVERIFY(kept() <= keys);
        e.discardRecovery();
    }

    void recoveryFilesBelongToTheirProcess()
    {
        // Another IDE's live work is not "ended without saving": not offered, not deleted.
        // Once its process is gone, it is offered.
        QTemporaryDir dir;
        const QString folder = dir.filePath(QStringLiteral("recovery"));
        const QString file = dir.filePath(QStringLiteral("a.mpml3d"));
        Owner other;
        QVERIFY(other.start(folder, file, QStringLiteral("the other IDE's text")));
        QCOMPARE(entryFiles(folder).size(), qsizetype(1));
        // This process's own live work (another store here) is not offered either.
        RecoveryStore mine(folder);
        QVERIFY(mine.write(RecoveryStore::newId(), file, QStringLiteral("this one's text")));
        {
            MainWindow w(folder);
            QVERIFY(w.pendingRecoveries().isEmpty());
            Answerer discard([](QMessageBox *box) {
                for (QAbstractButton *b : box->buttons())
                    if (b->text().remove(u'&') == u"Discard") b->click();
            });
            w.offerRecovery();
            QCOMPARE(discard.asked, 0);
            QCOMPARE(w.documentCount(), 0);
        }
        QCOMPARE(entryFiles(folder).size(), qsizetype(2));
        QVERIFY(other.kill());
        MainWindow w(folder);
        const QList<RecoveryStore::Entry> pending = w.pendingRecoveries();
        QCOMPARE(pending.size(), qsizetype(1));
        QCOMPARE(pending.front().text, QStringLiteral("the other IDE's text"));
        // Offered to one IDE at a time: a third one does not see it meanwhile.
        MainWindow third(folder);
        QVERIFY(third.pendingRecoveries().isEmpty());
        ScriptEditor *e = w.recover(pending.front());
        QCOMPARE(e->text(), QStringLiteral("the other IDE's text"));
        QVERIFY(e->hasUnsavedChanges());
        QVERIFY(third.pendingRecoveries().isEmpty()); // now w's live work
        e->discardRecovery();
        e->setModified(false);
    }

    void twoRecoveriesOfOneFileOpenSideBySideNewestFirst()
    {
        QTemporaryDir dir;
        const QString folder = dir.filePath(QStringLiteral("recovery"));
        const QString file = copyOf(dir);
        Owner older, newer;
        QVERIFY(older.start(folder, file, QStringLiteral("<!-- older -->")));
        QVERIFY(newer.start(folder, file, QStringLiteral("<!-- newer -->")));
        QVERIFY(older.kill());
        QVERIFY(newer.kill());
        MainWindow w(folder);
        QVERIFY(w.open(file)); // the file is open already, without edits
        QStringList prompts, defaults;
        Answerer recover([&](QMessageBox *box) {
            prompts << box->text() + u'\n' + box->informativeText();
            defaults << defaultText(box);
            if (prompts.size() == 1)
                box->grab().save(QStringLiteral(MPML3D_BUILD_DIR "/recovery-prompt.png"));
            press(box, Qt::Key_Return);
        });
        w.offerRecovery();
        QCOMPARE(recover.asked, 2);
        QCOMPARE(defaults, (QStringList{QStringLiteral("Recover"), QStringLiteral("Recover")}));
        QVERIFY2(prompts[0].contains(QStringLiteral("recovery 1 of 2")), qPrintable(prompts[0]));
        QVERIFY2(prompts[1].contains(QStringLiteral("recovery 2 of 2")), qPrintable(prompts[1]));
        // The newest into the file's tab, the older beside it; neither over the other.
        QCOMPARE(w.documentCount(), 2);
        QCOMPARE(w.editorAt(0)->text(), QStringLiteral("<!-- newer -->"));
        QCOMPARE(w.editorAt(1)->text(), QStringLiteral("<!-- older -->"));
        for (int i = 0; i < 2; ++i) {
            QCOMPARE(w.editorAt(i)->path(), QFileInfo(file).absoluteFilePath());
            QVERIFY(w.editorAt(i)->hasUnsavedChanges());
        }
        QCOMPARE(bytesOf(file), bytesOf(kExample)); // the file itself unchanged
        QVERIFY(w.pendingRecoveries().isEmpty());   // both are w's live work now
        QCOMPARE(entryFiles(folder).size(), qsizetype(2));
        for (int i = 0; i < 2; ++i) {
            w.editorAt(i)->discardRecovery();
            w.editorAt(i)->setModified(false);
        }
    }

    void decideLaterKeepsTheRecoveryForTheNextStart()
    {
        QTemporaryDir dir;
        const QString folder = dir.filePath(QStringLiteral("recovery"));
        Owner gone;
        QVERIFY(gone.start(folder, QString(), QStringLiteral("untitled work")));
        QVERIFY(gone.kill());
        {
            MainWindow w(folder);
            QStringList buttons;
            Answerer later([&](QMessageBox *box) {
                buttons = buttonTexts(box);
                press(box, Qt::Key_Escape);
            });
            w.offerRecovery();
            QCOMPARE(later.asked, 1);
            QVERIFY2(buttons.contains(QStringLiteral("Decide Later")),
                     qPrintable(buttons.join(u'|')));
            QCOMPARE(w.documentCount(), 0);
            // Given back at once: another IDE may take it.
            MainWindow other(folder);
            QCOMPARE(other.pendingRecoveries().size(), qsizetype(1));
        }
        MainWindow next(folder);
        QCOMPARE(next.pendingRecoveries().size(), qsizetype(1));
        Answerer discard([](QMessageBox *box) {
            for (QAbstractButton *b : box->buttons())
                if (b->text().remove(u'&') == u"Discard") b->click();
        });
        next.offerRecovery();
        QCOMPARE(discard.asked, 1);
        QCOMPARE(QDir(folder).entryList(QDir::Files), QStringList()); // entry and lock gone
    }

    void theFirstStartOpensACopyNotTheShippedExample()
    {
        QTemporaryDir dir;
        const QString documents = dir.filePath(QStringLiteral("Documents/MPML3D Studio"));
        const QByteArray shipped = bytesOf(kExample);
        const QString copy = QDir(documents).filePath(QFileInfo(kExample).fileName());
        {
            MainWindow w(dir.filePath(QStringLiteral("recovery")));
            ScriptEditor *e = w.openExampleCopy(kExample, documents);
            QVERIFY(e);
            QCOMPARE(e->path(), copy);
            QCOMPARE(e->readOnlyReason(), QString());
            e->SendScintilla(QsciScintilla::SCI_DOCUMENTEND);
            QTest::keyClicks(e, QStringLiteral("<!-- mine -->"));
            QVERIFY(w.save(e));
            QCOMPARE(bytesOf(kExample), shipped);
            QCOMPARE(bytesOf(copy), shipped + "<!-- mine -->");
        }
        {
            // Again (settings lost, say): the user's copy as they left it, not a new one.
            MainWindow w(dir.filePath(QStringLiteral("recovery")));
            ScriptEditor *e = w.openExampleCopy(kExample, documents);
            QVERIFY(e);
            QCOMPARE(e->path(), copy);
            QVERIFY(e->text().endsWith(QStringLiteral("<!-- mine -->")));
        }
        // Where no copy can be made: the example untitled, so that Save asks where.
        QVERIFY(writeAll(dir.filePath(QStringLiteral("a-file")), "x"));
        MainWindow w(dir.filePath(QStringLiteral("recovery")));
        ScriptEditor *e = w.openExampleCopy(kExample, dir.filePath(QStringLiteral("a-file/sub")));
        QVERIFY(e);
        QCOMPARE(e->path(), QString());
        QCOMPARE(e->text().toUtf8(), shipped);
        QString error;
        QVERIFY(!e->save(&error));
        QCOMPARE(bytesOf(kExample), shipped);
    }

    void theReloadPromptSaysWhatEachButtonDoesAndDefaultsToTheSafeOne()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        MainWindow w(dir.filePath(QStringLiteral("recovery")));
        w.resize(1024, 768);
        w.show();
        QVERIFY(QTest::qWaitForWindowExposed(&w));
        QVERIFY(w.open(path));
        ScriptEditor *e = w.currentEditor();
        QString text, buttons, byDefault;
        int shots = 0;
        Answerer answer([&](QMessageBox *box) {
            text = box->text() + u'\n' + box->informativeText();
            buttons = buttonTexts(box).join(u'|');
            byDefault = defaultText(box);
            box->grab().save(QStringLiteral(MPML3D_BUILD_DIR "/reload-prompt-%1.png").arg(++shots));
            press(box, Qt::Key_Return);
        });
        // No edits: Return reloads, and the prompt does not warn about edits to lose.
        QVERIFY(writeAll(path, bytesOf(kExample).replace("Yuki and Ken", "Changed once")));
        QTRY_COMPARE_WITH_TIMEOUT(answer.asked, 1, kEventTimeoutMs);
        QVERIFY2(buttons.contains(QStringLiteral("Reload")) && buttons.contains(u"Keep"),
                 qPrintable(buttons));
        QVERIFY(!buttons.contains(QStringLiteral("Yes")) && !buttons.contains(u"No"));
        QCOMPARE(byDefault, QStringLiteral("Reload"));
        QVERIFY2(text.contains(QStringLiteral("no unsaved edits")), qPrintable(text));
        QVERIFY(!text.contains(QStringLiteral("edits here are lost")));
        QTRY_VERIFY_WITH_TIMEOUT(e->text().contains(QStringLiteral("Changed once")),
                                 kEventTimeoutMs);
        QVERIFY(!e->hasUnsavedChanges());
        // With edits: Return keeps them; the prompt says that Reload would lose them.
        e->SendScintilla(QsciScintilla::SCI_DOCUMENTEND);
        QTest::keyClicks(e, QStringLiteral("<!-- my edit -->"));
        QVERIFY(writeAll(path, bytesOf(kExample).replace("Yuki and Ken", "Changed twice")));
        QTRY_COMPARE_WITH_TIMEOUT(answer.asked, 2, kEventTimeoutMs);
        QCOMPARE(byDefault, QStringLiteral("Keep My Edits"));
        QVERIFY2(text.contains(QStringLiteral("Your edits here are lost")), qPrintable(text));
        QVERIFY(e->text().contains(QStringLiteral("<!-- my edit -->")));
        QVERIFY(e->text().contains(QStringLiteral("Changed once")));
        QVERIFY(e->hasUnsavedChanges());
        e->discardRecovery();
        e->setModified(false);
    }
};

int main(int argc, char **argv)
{
    if (argc == 5 && qstrcmp(argv[1], "--child-store") == 0) return childStore(argv);
    QApplication app(argc, argv);
    TestDocuments t;
    return QTest::qExec(&t, argc, argv);
}
#include "tst_documents.moc"
