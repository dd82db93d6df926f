// The documents that own their files and the workspace that holds them, without a display:
// open, edit, undo and save; atomic saves; files that are not text; a change by another
// program; the front document's undo; the selection; Play from the document's own check,
// waiting for it without blocking;
// the run's start, stop and runtime diagnostics; a catalog's structured view over its document.
#include "documents/catalogdocument.h"
#include "documents/recovery.h"
#include "documents/scriptdocument.h"
#include "formats/characterloader.h"
#include "formats/resourcecache.h"
#include "player/playback.h"
#include "player/trace.h"
#include "waits.h"
#include "workspace/workspace.h"

#include <QDir>
#include <QPointer>
#include <QSemaphore>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

#include <csignal>
#include <sys/resource.h>

using namespace mpml3d;
using namespace mpml3d::studio;
using mpml3d::test::kEventTimeoutMs;

namespace {

const QString kExample = QStringLiteral(MPML3D_SOURCE_DIR "/examples/yuki-and-ken.mpml3d");
const QString kMannequin = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");

/// Copies a folder and what it holds into `to` (writable).
bool copyFolder(const QString &from, const QString &to)
{
    QDir source(from);
    if (!QDir().mkpath(to)) return false;
    for (const QFileInfo &f :
         source.entryInfoList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot)) {
        const QString target = QDir(to).filePath(f.fileName());
        if (f.isDir() ? !copyFolder(f.filePath(), target) : !QFile::copy(f.filePath(), target))
            return false;
        if (!f.isDir())
            QFile(target).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    }
    return true;
}

/// `bytes` with the value of attribute `attribute` of the element that names `anchor`
/// replaced: the file a structured edit of that one value should give.
QByteArray withValue(const QByteArray &bytes, const QByteArray &anchor, const QByteArray &attribute,
                     const QByteArray &value)
{
    const qsizetype at = bytes.indexOf(anchor);
    const qsizetype begin = bytes.indexOf(attribute + "=\"", at) + attribute.size() + 2;
    const qsizetype end = bytes.indexOf('"', begin);
    if (at < 0 || begin < at || end < 0) qFatal("no %s near %s", attribute.data(), anchor.data());
    return bytes.left(begin) + value + bytes.mid(end);
}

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

/// A copy of the example in `dir` (the tests edit and save it).
QString copyOf(const QTemporaryDir &dir, const QString &example = kExample)
{
    const QString path = dir.filePath(QFileInfo(example).fileName());
    QFile::copy(example, path);
    QFile(path).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    return path;
}

/// Replaces the first `needle` of the document's text.
void replaceIn(studio::Document *d, const QString &needle, const QString &by)
{
    const qsizetype at = d->text().indexOf(needle);
    QVERIFY2(at >= 0, qPrintable(needle));
    d->replace(at, needle.size(), by);
}

/// Plays and, when the play waits for its check, waits for its answer (the event loop
/// runs meanwhile).
Workspace::PlayResult playAndWait(Workspace &ws, ScriptDocument *d)
{
    QSignalSpy answered(&ws, &Workspace::playAnswered);
    const Workspace::PlayResult r = ws.play(d);
    if (!r.pending) return r;
    if (!answered.wait(kEventTimeoutMs)) return {};
    return answered.takeFirst().at(0).value<Workspace::PlayResult>();
}

/// Holds the checks back: the global thread pool (where the checks run) gets one thread,
/// which waits until release() (or 30 s) before it takes the next job.
class HeldChecks
{
public:
    HeldChecks()
        : m_threads(QThreadPool::globalInstance()->maxThreadCount()),
          m_gate(std::make_shared<QSemaphore>())
    {
        QThreadPool::globalInstance()->waitForDone();
        QThreadPool::globalInstance()->setMaxThreadCount(1);
        QThreadPool::globalInstance()->start(
            [gate = m_gate] { gate->tryAcquire(1, kEventTimeoutMs); });
    }
    ~HeldChecks()
    {
        release();
        QThreadPool::globalInstance()->waitForDone();
        QThreadPool::globalInstance()->setMaxThreadCount(m_threads);
    }
    void release()
    {
        if (!std::exchange(m_released, true)) m_gate->release();
    }

private:
    int m_threads;
    std::shared_ptr<QSemaphore> m_gate;
    bool m_released = false;
};

} // namespace

class TestWorkspace : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void openEditUndoAndSave()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QSignalSpy added(&ws, &Workspace::documentAdded);
        QString error;
        ScriptDocument *d = ws.open(path, &error);
        QVERIFY2(d, qPrintable(error));
        QCOMPARE(ws.open(path, &error), d); // a file opens once
        QCOMPARE(added.size(), 1);
        QCOMPARE(ws.documentOf(path), d);
        const QString original = d->text();
        QCOMPARE(original.toUtf8(), bytesOf(path));
        QVERIFY(!d->isModified());
        QVERIFY(!d->undoStack()->canUndo()); // opening is no undo step
        QSignalSpy title(d, &studio::Document::titleChanged);
        replaceIn(d, QStringLiteral("Yuki and Ken"), QStringLiteral("Aiko and Ken"));
        QVERIFY(d->isModified());
        QCOMPARE(d->title(), QStringLiteral("yuki-and-ken.mpml3d*"));
        QVERIFY(!title.isEmpty());
        // Undone back to the file: not modified (the undo stack's clean index).
        d->undoStack()->undo();
        QCOMPARE(d->text(), original);
        QVERIFY(!d->isModified());
        d->undoStack()->redo();
        QVERIFY(d->text().contains(QStringLiteral("Aiko and Ken")));
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(path), d->text().toUtf8());
        QVERIFY(!d->isModified());
        QCOMPARE(d->title(), QStringLiteral("yuki-and-ken.mpml3d"));
        QCOMPARE(QDir(dir.path()).entryList(QDir::Files),
                 QStringList{QFileInfo(path).fileName()}); // no temporary file left
        // Undo after the save leaves the saved state; redo comes back to it.
        d->undoStack()->undo();
        QVERIFY(d->isModified());
        d->undoStack()->redo();
        QVERIFY(!d->isModified());
    }

    void aFailingSaveLeavesTheFileAndTheTextAsTheyWere()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        const QByteArray before = bytesOf(path);
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(path, &error);
        QVERIFY(d);
        // A long edit, and a file size limit the new text exceeds: the write fails midway
        // (this works for root too, who may write into read-only folders).
        d->replace(d->text().size(), 0, QString(64 * 1024, u' ') + QStringLiteral("<!-- e -->"));
        const QString edited = d->text();
        rlimit old{};
        getrlimit(RLIMIT_FSIZE, &old);
        std::signal(SIGXFSZ, SIG_IGN);
        rlimit small = old;
        small.rlim_cur = 16 * 1024;
        QCOMPARE(setrlimit(RLIMIT_FSIZE, &small), 0);
        const bool saved = d->save(&error);
        setrlimit(RLIMIT_FSIZE, &old);
        QVERIFY(!saved);
        QVERIFY2(error.contains(QStringLiteral("cannot save")), qPrintable(error));
        QCOMPARE(bytesOf(path), before);
        QCOMPARE(d->text(), edited);
        QVERIFY(d->isModified());
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(path), edited.toUtf8());
    }

    void aFileThatIsNotTextIsNeverWrittenBack_data()
    {
        QTest::addColumn<QByteArray>("bytes");
        QTest::newRow("a NUL byte") << QByteArray("<MPML3D>\0</MPML3D>\n", 20);
        QTest::newRow("a byte that starts no character") << QByteArray("<MPML3D>\xff</MPML3D>\n");
        QTest::newRow("Latin-1 text") << QByteArray("<MPML3D>caf\xe9</MPML3D>\n");
        QTest::newRow("an overlong sequence") << QByteArray("<MPML3D>\xc0\xaf</MPML3D>\n");
        QTest::newRow("after a byte order mark") << QByteArray("\xef\xbb\xbf<MPML3D/>\xfe");
    }

    void aFileThatIsNotTextIsNeverWrittenBack()
    {
        QFETCH(QByteArray, bytes);
        QTemporaryDir dir;
        const QString path = dir.filePath(QStringLiteral("not-text.mpml3d"));
        QVERIFY(writeAll(path, bytes));
        const QString recovery = dir.filePath(QStringLiteral("recovery"));
        Workspace ws(recovery);
        QString error;
        ScriptDocument *d = ws.open(path, &error);
        QVERIFY2(d, qPrintable(error));
        QVERIFY(d->isReadOnly());
        QVERIFY2(d->readOnlyReason().contains(path), qPrintable(d->readOnlyReason()));
        QVERIFY(!d->text().contains(QChar(0))); // shown as the symbol for NUL
        QCOMPARE(d->checkNow(), nullptr);       // not checked
        QVERIFY(!d->save(&error));
        QVERIFY2(error.contains(QStringLiteral("read-only")), qPrintable(error));
        QVERIFY(!d->saveAs(dir.filePath(QStringLiteral("copy.mpml3d")), &error));
        d->markUnsaved(); // as "Keep" after a change on disk would
        d->autosaveNow();
        QVERIFY(!d->hasUnsavedChanges());
        QCOMPARE(bytesOf(path), bytes);
        QVERIFY(!QFile::exists(dir.filePath(QStringLiteral("copy.mpml3d"))));
        QCOMPARE(QDir(recovery).entryList({QStringLiteral("*.recovery.json")}, QDir::Files),
                 QStringList());
        // Once the file is text, a reload makes it editable (and checked).
        QSignalSpy readOnly(d, &studio::Document::readOnlyChanged);
        QVERIFY(writeAll(path, "<MPML3D/>\n"));
        QVERIFY2(d->reload(&error), qPrintable(error));
        QVERIFY(!d->isReadOnly());
        QCOMPARE(readOnly.size(), 1);
        QVERIFY(d->checkNow());
    }

    void anExternalChangeReachesTheWorkspace()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(path, &error);
        QVERIFY(d);
        const QString before = d->text();
        QSignalSpy onDisk(&ws, &Workspace::documentChangedOnDisk);
        const QByteArray changed = bytesOf(kExample).replace("Yuki and Ken", "Changed");
        QVERIFY(writeAll(path, changed));
        QVERIFY(onDisk.wait(kEventTimeoutMs));
        QCOMPARE(onDisk.front().front().value<studio::Document *>(), d);
        QCOMPARE(d->text(), before); // reloading is the user's choice
        QVERIFY2(d->reload(&error), qPrintable(error));
        QCOMPARE(d->text().toUtf8(), changed);
        QVERIFY(!d->isModified());
        QVERIFY(!d->undoStack()->canUndo());
        // This document's own save is no change by another program: the next notice is the
        // next write from outside.
        d->replace(0, 0, QStringLiteral("<!-- mine -->"));
        QVERIFY(d->save(&error));
        onDisk.clear();
        QVERIFY(writeAll(path, changed));
        QVERIFY(onDisk.wait(kEventTimeoutMs));
        QCOMPARE(onDisk.size(), 1);
    }

    void undoActsOnTheFrontDocument()
    {
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        ScriptDocument *a = ws.newScript();
        ScriptDocument *b = ws.newScript();
        a->replace(0, 0, QStringLiteral("a"));
        b->replace(0, 0, QStringLiteral("b"));
        QSignalSpy front(&ws, &Workspace::frontChanged);
        ws.setFront(b);
        ws.setFront(b);
        QCOMPARE(front.size(), 1);
        QCOMPARE(ws.front(), b);
        QCOMPARE(ws.undoGroup()->activeStack(), b->undoStack());
        ws.undoGroup()->undo();
        QCOMPARE(b->text(), QString());
        QCOMPARE(a->text(), QStringLiteral("a"));
        ws.setFront(a);
        ws.undoGroup()->undo();
        QCOMPARE(a->text(), QString());
        ws.undoGroup()->redo();
        QCOMPARE(a->text(), QStringLiteral("a"));
        QCOMPARE(b->text(), QString());
    }

    void selectionChangesAreSignalledOnce()
    {
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QSignalSpy changed(&ws, &Workspace::selectionChanged);
        ws.selectJoint(QStringLiteral("ken"), QStringLiteral("r_wrist"));
        ws.selectJoint(QStringLiteral("ken"), QStringLiteral("r_wrist")); // the same: no signal
        QCOMPARE(changed.size(), 1);
        Selection s = changed.last().front().value<Selection>();
        QCOMPARE(s.entity, QStringLiteral("ken"));
        QCOMPARE(s.joint, QStringLiteral("r_wrist"));
        ws.selectActivity(7);
        ws.selectGestureSample(2);
        QCOMPARE(changed.size(), 3);
        s = ws.selection();
        QCOMPARE(s.entity, QStringLiteral("ken"));
        QCOMPARE(s.activity, 7);
        QCOMPARE(s.gestureSample, 2);
        // No entity: no joint either; the rest stays.
        ws.selectJoint({}, QStringLiteral("r_wrist"));
        QCOMPARE(ws.selection().entity, QString());
        QCOMPARE(ws.selection().joint, QString());
        QCOMPARE(ws.selection().activity, 7);
        ws.selectActivity(-5);
        QCOMPARE(ws.selection().activity, -1);
        QCOMPARE(changed.size(), 5);
        QCOMPARE(changed.last().front().value<Selection>(), ws.selection());
    }

    void playRunsTheDocumentsCheck()
    {
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(copyOf(dir), &error);
        QVERIFY(d);
        QTRY_VERIFY_WITH_TIMEOUT(d->validationCurrent(), kEventTimeoutMs);
        const auto check = d->lastCheck();
        ws.selectJoint(QStringLiteral("ken"));
        ws.selectActivity(3);
        QSignalSpy about(&ws, &Workspace::aboutToPlay), loaded(&ws, &Workspace::runLoaded);
        const Workspace::PlayResult r = ws.play(d);
        QVERIFY2(r.started, qPrintable(r.message));
        QCOMPARE(about.size(), 1);
        QCOMPARE(loaded.size(), 1);
        QCOMPARE(ws.playingCheck(), check); // the result the document had: parsed once
        QCOMPARE(ws.playing(), d);
        QVERIFY(ws.playback()->loaded());
        QVERIFY(ws.playback()->running());
        // A new run's entities and activities: nothing selected.
        QCOMPARE(ws.selection().entity, QString());
        QCOMPARE(ws.selection().activity, -1);
        ws.playback()->pause();
        ws.playback()->advance(1.0);
        QVERIFY(ws.playback()->time() > 0.9);
        QSignalSpy stopped(ws.playback(), &player::Playback::stopped);
        ws.stop();
        QCOMPARE(stopped.size(), 1);
        QVERIFY(!ws.playback()->loaded());
    }

    void playWaitsForTheCheckOfAnUncheckedEdit()
    {
        // An edit whose check has not started (the delay is long): Play takes the check of
        // the text as it is now, not the older one, and that check becomes the document's.
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(copyOf(dir), &error);
        QVERIFY(d);
        QTRY_VERIFY_WITH_TIMEOUT(d->validationCurrent(), kEventTimeoutMs);
        const auto clean = d->lastCheck();
        d->setValidationDelay(5000);
        replaceIn(d, QStringLiteral("yuki.speak(\"Now"), QStringLiteral("yuki.speek(\"Now"));
        QVERIFY(!d->validationCurrent());
        Workspace::PlayResult r = playAndWait(ws, d);
        QVERIFY(!r.started);
        QVERIFY(!ws.playback()->loaded());
        QVERIFY(std::any_of(r.diagnostics.begin(), r.diagnostics.end(),
                            [](const Diagnostic &x) { return x.code == u"unknown-command"; }));
        QCOMPARE(r.message, QStringLiteral("Fix the errors first: the presentation cannot play."));
        QVERIFY(d->validationCurrent());
        QVERIFY(d->lastCheck() != clean);
        // Fixed again, unchecked again: it plays, from the check of this text.
        d->undoStack()->undo();
        QVERIFY(!d->validationCurrent());
        r = playAndWait(ws, d);
        QVERIFY2(r.started, qPrintable(r.message));
        QCOMPARE(ws.playingCheck()->text, d->text());
        QCOMPARE(ws.playingCheck(), d->lastCheck());
        QVERIFY(d->validationCurrent());
        ws.stop();
    }

    /// Play while the check runs returns at once: the GUI thread goes on processing events
    /// (a zero timer fires before the run starts), the play is pending, and the run starts
    /// from the check it waited for when that arrives; a second Play meanwhile starts no
    /// second run; the same holds for a script that had never been checked.
    void playDoesNotBlockWhileItsCheckRuns_data()
    {
        QTest::addColumn<bool>("checkedBefore");
        QTest::newRow("an edit since the last check") << true;
        QTest::newRow("the first check still in its delay") << false;
    }
    void playDoesNotBlockWhileItsCheckRuns()
    {
        QFETCH(bool, checkedBefore);
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        ScriptDocument *d = ws.newScript();
        std::vector<std::shared_ptr<const editor::Validation>> checks;
        connect(d, &studio::Document::checked, this,
                [&](const std::shared_ptr<const editor::Validation> &v) { checks.push_back(v); });
        const QString script = QString::fromUtf8(bytesOf(kExample));
        if (checkedBefore) {
            d->replace(0, 0, script);
            QTRY_VERIFY_WITH_TIMEOUT(d->validationCurrent(), kEventTimeoutMs);
            replaceIn(d, QStringLiteral("Hmm. I am not sure yet."), QStringLiteral("Perhaps."));
        } else {
            d->setValidationDelay(5000);
            d->replace(0, 0, script);
        }
        checks.clear();
        HeldChecks held;
        QSignalSpy pending(&ws, &Workspace::playPendingChanged),
            answered(&ws, &Workspace::playAnswered), loaded(&ws, &Workspace::runLoaded);
        const Workspace::PlayResult r = ws.play(d);
        QVERIFY(r.pending);
        QVERIFY(!r.started);
        QVERIFY(r.message.contains(QStringLiteral("Waiting for the check")));
        QCOMPARE(ws.pendingPlay(), d);
        QCOMPARE(pending.size(), 1);
        QCOMPARE(pending.front().front().value<ScriptDocument *>(), d);
        QVERIFY(!ws.playback()->loaded());
        bool fired = false, loadedWhenFired = true;
        QTimer::singleShot(0, &ws, [&] {
            fired = true;
            loadedWhenFired = ws.playback()->loaded();
            held.release(); // now the check may run
        });
        QVERIFY(ws.play(d).pending); // a second Play goes on waiting
        QCOMPARE(pending.size(), 1);
        QTRY_COMPARE_WITH_TIMEOUT(answered.size(), 1, kEventTimeoutMs);
        QVERIFY(fired);
        QVERIFY(!loadedWhenFired);
        const auto result = answered.front().front().value<Workspace::PlayResult>();
        QVERIFY2(result.started, qPrintable(result.message));
        QCOMPARE(loaded.size(), 1);
        QCOMPARE(ws.pendingPlay(), nullptr);
        QCOMPARE(pending.size(), 2);
        QCOMPARE(pending.back().front().value<ScriptDocument *>(), nullptr);
        // The run plays the check it waited for: the one the document received.
        QCOMPARE(checks.size(), size_t(1));
        const auto check = checks.front();
        QCOMPARE(ws.playingCheck(), check);
        QCOMPARE(check->text, d->text());
        QVERIFY(ws.playback()->running());
        QTest::qWait(0);
        QCOMPARE(answered.size(), 1);
        QCOMPARE(loaded.size(), 1);
        ws.stop();
        d->discardRecovery();
    }

    /// Stop while a play waits cancels it: the check still arrives, no run starts; closing
    /// the document cancels it too.
    void stopCancelsAPendingPlay_data()
    {
        QTest::addColumn<bool>("closing");
        QTest::newRow("stop") << false;
        QTest::newRow("close the document") << true;
    }
    void stopCancelsAPendingPlay()
    {
        QFETCH(bool, closing);
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(copyOf(dir), &error);
        QVERIFY(d);
        QTRY_VERIFY_WITH_TIMEOUT(d->validationCurrent(), kEventTimeoutMs);
        replaceIn(d, QStringLiteral("Hmm. I am not sure yet."), QStringLiteral("Perhaps."));
        QSignalSpy answered(&ws, &Workspace::playAnswered), loaded(&ws, &Workspace::runLoaded),
            pending(&ws, &Workspace::playPendingChanged);
        {
            HeldChecks held;
            QVERIFY(ws.play(d).pending);
            if (closing)
                ws.close(d);
            else
                ws.stop();
            QCOMPARE(ws.pendingPlay(), nullptr);
            QCOMPARE(pending.size(), 2);
            QCOMPARE(pending.back().front().value<ScriptDocument *>(), nullptr);
        } // the check runs now
        if (!closing) QTRY_VERIFY_WITH_TIMEOUT(d->validationCurrent(), kEventTimeoutMs);
        QTest::qWait(0); // what the worker posted
        QCOMPARE(answered.size(), 0);
        QCOMPARE(loaded.size(), 0);
        QVERIFY(!ws.playback()->loaded());
    }

    /// A catalog saved while a presentation plays reaches the player without stalling the
    /// GUI thread: the character loads on a worker while the GUI goes on (a zero timer fires
    /// between the save and the swap), the body plays on with its old character meanwhile,
    /// and at a step after the load it plays the saved catalog's gestures.
    void aCatalogSavedWhilePlayingLoadsOffTheGuiThread()
    {
        QTemporaryDir dir;
        QVERIFY(copyFolder(kMannequin, dir.filePath(QStringLiteral("char"))));
        const QString scriptPath = dir.filePath(QStringLiteral("s.mpml3d"));
        QVERIFY(writeAll(scriptPath,
                         "<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\" "
                         "resourcePath=\"char\"/></Entities></Head><Body startImmediately=\"t\">"
                         "<Task name=\"t\"><Action>yuki.wait(600)</Action></Task></Body>"
                         "</MPML3D>\n"));
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *script = ws.open(scriptPath, &error);
        QVERIFY2(script, qPrintable(error));
        const Workspace::PlayResult r = playAndWait(ws, script);
        QVERIFY2(r.started, qPrintable(r.message));
        player::Playback *playback = ws.playback();
        playback->pause(); // the test steps it
        player::Player *p = playback->player();
        const double step = p->options().step;
        playback->advance(step);
        const auto before = p->character(QStringLiteral("yuki"));
        QVERIFY(before);
        QVERIFY(before->character->findGesture("wave") >= 0);
        QCOMPARE(before->character->findGesture("greet"), -1);

        ScriptDocument *catalog =
            ws.open(dir.filePath(QStringLiteral("char/gestures.xml")), &error);
        QVERIFY2(catalog, qPrintable(error));
        replaceIn(catalog, QStringLiteral("name=\"wave\""), QStringLiteral("name=\"greet\""));
        QVERIFY2(catalog->save(&error), qPrintable(error));
        playback->advance(step); // this step sees the change: the load starts, off this thread
        QVERIFY(p->reloading());
        QCOMPARE(p->character(QStringLiteral("yuki")), before);
        bool fired = false;
        std::shared_ptr<const formats::LoadedCharacter> whenFired;
        QTimer::singleShot(0, &ws, [&] {
            fired = true;
            whenFired = p->character(QStringLiteral("yuki"));
        });
        QTRY_VERIFY_WITH_TIMEOUT(fired, kEventTimeoutMs);
        QCOMPARE(whenFired, before); // processed between the save and the swap
        // Steps go on (the body plays its old character) until the load is complete.
        QTRY_VERIFY_WITH_TIMEOUT((playback->advance(step), !p->reloading()), kEventTimeoutMs);
        const auto after = p->character(QStringLiteral("yuki"));
        QVERIFY(after != before);
        anim::GestureRequest greet;
        greet.gesture = after->character->findGesture("greet");
        QVERIFY(greet.gesture >= 0);
        QCOMPARE(after->character->findGesture("wave"), -1);
        QVERIFY(p->playGesture(QStringLiteral("yuki"), greet) != 0);
        QString begun;
        player::FunctionObserver observer([&](const player::TraceEvent &e) {
            const QString line = e.toJsonLine();
            if (line.contains(QStringLiteral("\"gesture.begin\""))) begun = line;
        });
        p->addObserver(&observer);
        for (int k = 0; k < 1000 && begun.isEmpty(); ++k)
            playback->advance(step);
        p->removeObserver(&observer);
        QVERIFY2(begun.contains(QStringLiteral("\"gesture\":\"greet\"")), qPrintable(begun));
        ws.stop();
    }

    void aCatalogIsNoPresentationToPlay()
    {
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(
            QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin/gestures.xml"),
            &error);
        QVERIFY(d);
        QVERIFY(d->isCatalog());
        const Workspace::PlayResult r = playAndWait(ws, d);
        QVERIFY(!r.started);
        QCOMPARE(r.diagnostics.size(), qsizetype(1));
        QCOMPARE(r.diagnostics.front().code, QStringLiteral("not-a-presentation"));
        QCOMPARE(r.diagnostics.front().range.start.line, 2);
        QVERIFY(!ws.playback()->loaded());
    }

    void aCatalogsStructuredViewSitsOnItsDocument()
    {
        QTemporaryDir dir;
        const QString folder = dir.filePath(QStringLiteral("mannequin"));
        QVERIFY(copyFolder(kMannequin, folder));
        const QString path = folder + QStringLiteral("/gestures.xml");
        const QByteArray original = bytesOf(path);
        const QStringList files = QDir(folder).entryList(QDir::Files);
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(path, &error);
        QVERIFY2(d, qPrintable(error));
        ScriptDocument *script = ws.open(copyOf(dir), &error);
        QVERIFY2(script, qPrintable(error));
        // Only a catalog's document has a structured view.
        QSignalSpy added(&ws, &Workspace::catalogAdded);
        QVERIFY(!ws.catalogOf(script));
        QVERIFY(!ws.catalogOf(nullptr));
        QVERIFY(!ws.existingCatalogOf(d));
        CatalogDocument *c = ws.catalogOf(d);
        QVERIFY(c);
        QCOMPARE(ws.catalogOf(d), c); // made once
        QCOMPARE(ws.existingCatalogOf(d), c);
        QCOMPARE(added.size(), 1);
        QCOMPARE(added.front().at(0).value<studio::Document *>(), d);
        QCOMPARE(added.front().at(1).value<CatalogDocument *>(), c);
        QCOMPARE(c->document(), d);
        QCOMPARE(c->undoStack(), d->undoStack());
        QCOMPARE(c->fileName(), d->path());
        QVERIFY(c->isValid());
        const int beat = c->catalog().find("beat");
        QVERIFY(beat >= 0);
        // What the validator and a player hold of the character (as a check of a script
        // with it looks it up).
        formats::FormatErrors errors;
        const auto held = ws.resourceCache()->catalog(folder, errors);
        QVERIFY(held);
        QCOMPARE(held->gestures[size_t(beat)].samples[1].position, (std::vector<float>{0, 1}));

        // A structured edit changes the document's text in that value only, as one step of
        // the document's history.
        QSignalSpy edited(d, &TextDocument::contentsChanged);
        QVERIFY2(c->moveSample(beat, 1, {0.25f, 0.75f}), qPrintable(c->refusal()));
        const QByteArray moved =
            withValue(original, "animations/beat_slow_large.anim.xml", "position", "0.25 0.75");
        QCOMPARE(d->text().toUtf8(), moved);
        QCOMPARE(edited.size(), 1); // the script editor mirrors it
        QCOMPARE(d->undoStack()->count(), 1);
        QVERIFY(d->isModified());
        d->undoStack()->undo();
        QCOMPARE(d->text().toUtf8(), original);
        QCOMPARE(c->catalog().gestures[size_t(beat)].samples[1].position,
                 (std::vector<float>{0, 1}));
        QVERIFY(!d->isModified());
        d->undoStack()->redo();
        QCOMPARE(d->text().toUtf8(), moved);

        // Typing in the document reads the catalog again; undone, the move alone is left.
        QSignalSpy sampleMoved(c, &CatalogDocument::sampleMoved);
        const QByteArray typed =
            withValue(moved, "animations/beat_fast_small.anim.xml", "position", "1 0.5");
        const qsizetype at = QString::fromUtf8(moved).indexOf(QStringLiteral("1 0\"/>"));
        QVERIFY(at >= 0);
        d->replace(at, 3, QStringLiteral("1 0.5"));
        QCOMPARE(d->text().toUtf8(), typed);
        QCOMPARE(sampleMoved.size(), 1);
        QCOMPARE(sampleMoved.front().at(0).toInt(), beat);
        QCOMPARE(sampleMoved.front().at(1).toInt(), 2);
        QCOMPARE(c->catalog().gestures[size_t(beat)].samples[2].position,
                 (std::vector<float>{1, 0.5f}));
        QCOMPARE(d->undoStack()->count(), 2); // text and structured edits, one history
        d->undoStack()->undo();
        QCOMPARE(d->text().toUtf8(), moved);
        QCOMPARE(sampleMoved.size(), 2);
        // A text that does not read is told with the document's file, and edits wait for it.
        d->replace(0, 0, QStringLiteral("<"));
        QVERIFY(!c->isValid());
        QCOMPARE(c->error().file, d->path());
        QCOMPARE(c->error().line, 1);
        QVERIFY(!c->moveSample(beat, 1, {0, 0}));
        d->undoStack()->undo();
        QVERIFY(c->isValid());
        QCOMPARE(d->undoStack()->count(), 2);

        // Saved through the document: atomic, the edit only, and the resource cache (so the
        // validator of every script and a running player) hears it.
        QSignalSpy cacheChanged(ws.resourceCache(), &formats::ResourceCache::changed);
        QSignalSpy rechecked(script, &studio::Document::checked);
        const quint64 generation = ws.resourceCache()->generation();
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(path), moved);
        QCOMPARE(QDir(folder).entryList(QDir::Files), files); // no temporary file left
        QVERIFY(!d->isModified());
        QTRY_VERIFY_WITH_TIMEOUT(!cacheChanged.isEmpty(), kEventTimeoutMs);
        QCOMPARE(cacheChanged.front().front().toString(), QFileInfo(folder).absoluteFilePath());
        QVERIFY(ws.resourceCache()->generation() > generation);
        QTRY_VERIFY_WITH_TIMEOUT(!rechecked.isEmpty(), kEventTimeoutMs);
        const auto reloaded = ws.resourceCache()->catalog(folder, errors);
        QVERIFY(reloaded);
        QCOMPARE(reloaded->gestures[size_t(beat)].samples[1].position,
                 (std::vector<float>{0.25f, 0.75f}));

        // A change by another program, reloaded, reaches the structured view.
        const QByteArray external =
            withValue(moved, "animations/beat_fast_large.anim.xml", "position", "0.5 1");
        QVERIFY(writeAll(path, external));
        QVERIFY2(d->reload(&error), qPrintable(error));
        QCOMPARE(c->catalog().gestures[size_t(beat)].samples[3].position,
                 (std::vector<float>{0.5f, 1}));
        QVERIFY(c->moveSample(beat, 3, {1, 1})); // back where the save left it
        QCOMPARE(d->text().toUtf8(), moved);
        // Reloaded as a file that is no UTF-8 text, the document is read-only: so is its view.
        QVERIFY(writeAll(path, QByteArray(moved).replace("Stands relaxed", "Stands \xe9")));
        QVERIFY2(d->reload(&error), qPrintable(error));
        QVERIFY(d->isReadOnly());
        QVERIFY(!c->moveSample(beat, 1, {1, 1}));
        QVERIFY2(c->refusal().contains(QStringLiteral("read-only")), qPrintable(c->refusal()));
        QCOMPARE(d->undoStack()->count(), 0);

        // The view goes with its document, after the views heard documentClosing().
        QPointer<CatalogDocument> view(c);
        bool viewAtClosing = false;
        connect(&ws, &Workspace::documentClosing, this,
                [&](studio::Document *closing) { viewAtClosing = ws.existingCatalogOf(closing); });
        ws.close(d);
        QVERIFY(viewAtClosing);
        QVERIFY(view.isNull());
        QVERIFY(!ws.existingCatalogOf(d));
    }

    void closingThePlayingDocumentStopsItsRun()
    {
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(copyOf(dir), &error);
        QVERIFY(d);
        ws.setFront(d);
        QVERIFY(playAndWait(ws, d).started);
        QSignalSpy closing(&ws, &Workspace::documentClosing);
        QPointer<ScriptDocument> alive(d);
        ws.close(d);
        QCOMPARE(closing.size(), 1);
        QVERIFY(!ws.playback()->loaded());
        QCOMPARE(ws.playing(), nullptr);
        QCOMPARE(ws.playingCheck(), nullptr);
        QCOMPARE(ws.front(), nullptr);
        QVERIFY(ws.documents().isEmpty());
        QTRY_VERIFY_WITH_TIMEOUT(alive.isNull(), kEventTimeoutMs); // deleted later
    }

    void aRunawayLoopIsNotedOnItsLine()
    {
        QTemporaryDir dir;
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        ScriptDocument *d = ws.newScript();
        d->replace(
            0, 0,
            QStringLiteral(
                "<MPML3D><Head><Entities><Entity type=\"human\" name=\"yuki\">\n"
                "<StateParameter name=\"x\" type=\"int\" value=\"0\"/>\n"
                "<StateParameter name=\"y\" type=\"int\" value=\"0\"/></Entity></Entities></Head>\n"
                "<Body startImmediately=\"tb\">\n"
                "<Perception name=\"px\"> onChange(yuki, \"x\") </Perception>\n"
                "<Perception name=\"py\"> onChange(yuki, \"y\") </Perception>\n"
                "<Task name=\"ta\" startOn=\"px\"><Action>yuki.setStateParameter(\"y\", "
                "1)</Action>\n"
                "<Action>yuki.setStateParameter(\"y\", 0)</Action></Task>\n"
                "<Task name=\"tb\" startOn=\"py\"><Action>yuki.setStateParameter(\"x\", "
                "1)</Action>\n"
                "<Action>yuki.setStateParameter(\"x\", 0)</Action></Task>\n"
                "</Body></MPML3D>\n"));
        QSignalSpy noted(d, &ScriptDocument::runtimeDiagnosticsChanged);
        QVERIFY(playAndWait(ws, d).started);
        ws.playback()->pause();
        ws.playback()->advance(0.1);
        QVERIFY(!d->runtimeDiagnostics().isEmpty());
        const auto [line, message] = d->runtimeDiagnostics().front();
        QVERIFY2(QList<int>({5, 6, 7, 9}).contains(line), qPrintable(QString::number(line)));
        QVERIFY2(message.startsWith(QStringLiteral("runaway loop")), qPrintable(message));
        QVERIFY(noted.size() >= 2); // cleared at the start, then the loop
        // The next run starts without the old run's diagnostics: the same run, the same ones.
        const auto first = d->runtimeDiagnostics();
        QVERIFY(ws.play(d).started);
        ws.playback()->pause();
        ws.playback()->advance(0.1);
        QCOMPARE(d->runtimeDiagnostics(), first);
        ws.stop();
    }

    void recoveredTextGoesIntoTheFilesDocumentOnce()
    {
        QTemporaryDir dir;
        const QString path = copyOf(dir);
        const QString folder = dir.filePath(QStringLiteral("recovery"));
        Workspace ws(folder);
        QString error;
        ScriptDocument *d = ws.open(path, &error);
        QVERIFY(d);
        editor::RecoveryStore::Entry entry;
        entry.id = editor::RecoveryStore::newId();
        entry.path = path;
        entry.text = QStringLiteral("<!-- recovered -->");
        QCOMPARE(ws.recover(entry), d); // the file's document, which had no edits
        QCOMPARE(d->text(), entry.text);
        QVERIFY(d->hasUnsavedChanges());
        QCOMPARE(ws.front(), d);
        QVERIFY(QFile::exists(QDir(folder).filePath(d->recoveryId() + ".recovery.json")));
        QCOMPARE(bytesOf(path), bytesOf(kExample)); // the file itself unchanged
        // A second recovery of the file never goes over the first one's unsaved text.
        entry.id = editor::RecoveryStore::newId();
        entry.text = QStringLiteral("<!-- another -->");
        ScriptDocument *other = ws.recover(entry);
        QVERIFY(other != d);
        QCOMPARE(d->text(), QStringLiteral("<!-- recovered -->"));
        QCOMPARE(other->path(), d->path());
        QCOMPARE(ws.documents().size(), qsizetype(2));
        ws.close(d);
        ws.close(other);
        QCOMPARE(QDir(folder).entryList({QStringLiteral("*.recovery.json")}, QDir::Files),
                 QStringList());
    }
};

QTEST_GUILESS_MAIN(TestWorkspace)
#include "tst_workspace.moc"
