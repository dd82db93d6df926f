// A gesture catalog's animation files, whose phases its structured view edits, without a
// display: they are read from disk with the gestures file, written by its save (atomically,
// changed only in the edited attributes, undone back byte for byte), kept by recovery,
// followed when another program changes them, and a failed write keeps the edit and says
// why. Saved phases reach the resource cache and so a running player.
#include "documents/catalogdocument.h"
#include "documents/recovery.h"
#include "documents/scriptdocument.h"
#include "formats/resourcecache.h"
#include "player/playback.h"
#include "player/player.h"
#include "waits.h"
#include "workspace/workspace.h"

#include "anim/channel.h"
#include "anim/character.h"

#include <QDir>
#include <QSignalSpy>
#include <QStandardPaths>
#include <QTemporaryDir>
#include <QtTest>

using namespace mpml3d;
using namespace mpml3d::studio;
using mpml3d::test::kEventTimeoutMs;

namespace {

const QString kMannequin = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");
const QString kSlowSmall = QStringLiteral("animations/beat_slow_small.anim.xml");

bool copyFolder(const QString &from, const QString &to)
{
    if (!QDir().mkpath(to)) return false;
    for (const QFileInfo &f :
         QDir(from).entryInfoList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot)) {
        const QString target = QDir(to).filePath(f.fileName());
        if (f.isDir() ? !copyFolder(f.filePath(), target) : !QFile::copy(f.filePath(), target))
            return false;
        if (!f.isDir())
            QFile(target).setPermissions(QFileDevice::ReadOwner | QFileDevice::WriteOwner);
    }
    return true;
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

/// `bytes` with `from` replaced by `to` inside the <Phases> list only (the channels hold
/// the same numbers as keytimes).
QByteArray inPhases(const QByteArray &bytes, const QByteArray &from, const QByteArray &to)
{
    const qsizetype end = bytes.indexOf("</Phases>");
    if (end < 0) qFatal("no phases");
    return QByteArray(bytes.left(end)).replace(from, to) + bytes.mid(end);
}

/// A copy of the mannequin in `dir`, with a script beside it that shows it.
struct Character
{
    explicit Character(const QTemporaryDir &dir)
        : folder(dir.filePath(QStringLiteral("mannequin"))),
          gestures(folder + QStringLiteral("/gestures.xml")), slowSmall(folder + u'/' + kSlowSmall),
          script(dir.filePath(QStringLiteral("show.mpml3d")))
    {
        ok = copyFolder(kMannequin, folder) &&
             writeAll(script, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                              "<MPML3D version=\"1.0\">\n"
                              "  <Head>\n"
                              "    <Entities>\n"
                              "      <Entity type=\"human\" name=\"yuki\" "
                              "resourcePath=\"mannequin\"/>\n"
                              "    </Entities>\n"
                              "  </Head>\n"
                              "  <Body startImmediately=\"talk\">\n"
                              "    <Task name=\"talk\" manager=\"yuki\">\n"
                              "      <Action> yuki.wait(1000) </Action>\n"
                              "    </Task>\n"
                              "  </Body>\n"
                              "</MPML3D>\n");
    }
    QString folder, gestures, slowSmall, script;
    bool ok = false;
};

/// The phases the catalog document's edits below give beat_slow_small: the preparation ends,
/// and the stroke begins, at 0.5 instead of 0.56.
bool shortenPreparation(CatalogDocument *c)
{
    const std::vector<anim::Phase> *phases = c->phases(kSlowSmall);
    if (!phases || phases->size() != 3) return false;
    anim::Phase preparation = (*phases)[0], stroke = (*phases)[1];
    preparation.end = 0.5f;
    stroke.begin = 0.5f;
    return c->setPhase(kSlowSmall, 0, preparation) && c->setPhase(kSlowSmall, 1, stroke);
}

} // namespace

class TestCatalogFiles : public QObject
{
    Q_OBJECT

private slots:
    void initTestCase() { QStandardPaths::setTestModeEnabled(true); }

    void phaseEditsAreSavedWithTheGesturesFile()
    {
        QTemporaryDir dir;
        Character ch(dir);
        QVERIFY(ch.ok);
        const QByteArray gestures = bytesOf(ch.gestures), original = bytesOf(ch.slowSmall);
        const QStringList files = QDir(ch.folder + QStringLiteral("/animations")).entryList();
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(ch.gestures, &error);
        QVERIFY2(d, qPrintable(error));
        CatalogDocument *c = ws.catalogOf(d);
        QVERIFY(c);
        // Every sample's animation file is read with the gestures file.
        for (const anim::GestureDefinition &g : c->catalog().gestures)
            for (const anim::GestureSample &s : g.samples)
                QVERIFY2(c->phases(QString::fromStdString(s.animation)), s.animation.c_str());
        QCOMPARE(c->animationPath(kSlowSmall), QFileInfo(ch.slowSmall).absoluteFilePath());
        QVERIFY(!d->hasUnsavedChanges());

        // A player runs the script with the character, from the workspace's cache.
        ScriptDocument *script = ws.open(ch.script, &error);
        QVERIFY2(script, qPrintable(error));
        QSignalSpy answered(&ws, &Workspace::playAnswered);
        Workspace::PlayResult played = ws.play(script);
        if (played.pending) { // the script's check is still running: the play waits for it
            QVERIFY(answered.wait(kEventTimeoutMs));
            played = answered.takeFirst().at(0).value<Workspace::PlayResult>();
        }
        QVERIFY2(played.started, qPrintable(played.message));
        const player::Player *p = ws.playback()->player();
        QVERIFY(p && p->body(QStringLiteral("yuki")));
        auto playedPreparationEnd = [&] {
            const anim::GestureCatalog &held =
                p->body(QStringLiteral("yuki"))->character().catalog();
            const int clip = held.findClip(kSlowSmall.toStdString());
            return clip < 0 ? -1.0f : held.clips[size_t(clip)].phases[0].end;
        };
        QCOMPARE(playedPreparationEnd(), 0.560000002f);

        // Edited: the document has unsaved changes (title, save) though its own text is as it was.
        QVERIFY2(shortenPreparation(c), qPrintable(c->refusal()));
        QVERIFY(c->isAnimationModified(kSlowSmall));
        QVERIFY(d->hasUnsavedChanges());
        QVERIFY(d->title().endsWith(u'*'));
        QCOMPARE(bytesOf(ch.slowSmall), original); // nothing written yet

        QSignalSpy written(c, &CatalogDocument::animationSaved);
        QVERIFY2(d->save(&error), qPrintable(error));
        const QByteArray edited = inPhases(original, "0.560000002", "0.5");
        QVERIFY(edited != original);
        QCOMPARE(bytesOf(ch.slowSmall), edited); // only the two attributes
        QCOMPARE(bytesOf(ch.gestures), gestures);
        QCOMPARE(QDir(ch.folder + QStringLiteral("/animations")).entryList(), files); // atomic
        QCOMPARE(written.size(), 1);
        QCOMPARE(written.front().front().toString(), QFileInfo(ch.slowSmall).absoluteFilePath());
        QVERIFY(!c->isAnimationModified(kSlowSmall));
        QVERIFY(!d->hasUnsavedChanges());
        // The validator's and the player's catalog (through the cache) has the new phases.
        formats::FormatErrors errors;
        const auto cached = ws.resourceCache()->catalog(ch.folder, errors);
        QVERIFY(cached);
        const int clip = cached->findClip(kSlowSmall.toStdString());
        QVERIFY(clip >= 0);
        QCOMPARE(cached->clips[size_t(clip)].phases[0].end, 0.5f);
        QTRY_COMPARE_WITH_TIMEOUT(playedPreparationEnd(), 0.5f, kEventTimeoutMs);

        // Undone and saved again: the file as it was, byte for byte.
        d->undoStack()->undo();
        d->undoStack()->undo();
        QVERIFY(c->isAnimationModified(kSlowSmall));
        QVERIFY(d->hasUnsavedChanges());
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(ch.slowSmall), original);
        QCOMPARE(bytesOf(ch.gestures), gestures);
        QTRY_COMPARE_WITH_TIMEOUT(playedPreparationEnd(), 0.560000002f, kEventTimeoutMs);
        ws.stop();
    }

    void theGesturesFilesCheckFollowsItsAnimationFiles()
    {
        QTemporaryDir dir;
        Character ch(dir);
        QVERIFY(ch.ok);
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(ch.gestures, &error);
        QVERIFY2(d, qPrintable(error));
        CatalogDocument *c = ws.catalogOf(d);
        QVERIFY(c);
        auto codes = [d] {
            QStringList out;
            if (d->validationCurrent())
                for (const Diagnostic &x : d->validation()->result.diagnostics)
                    out << x.code;
            return out;
        };
        QTRY_COMPARE_WITH_TIMEOUT(codes(), QStringList(), kEventTimeoutMs);
        // A phase renamed in one sample and saved: the samples no longer align.
        anim::Phase stroke = (*c->phases(kSlowSmall))[1];
        stroke.name = "strike";
        QVERIFY2(c->setPhase(kSlowSmall, 1, stroke), qPrintable(c->refusal()));
        QVERIFY2(d->save(&error), qPrintable(error));
        QTRY_COMPARE_WITH_TIMEOUT(codes(), QStringList{QStringLiteral("catalog-phase-names")},
                                  kEventTimeoutMs);
        // Fixed by another program: the check follows the file.
        QByteArray fixed = bytesOf(ch.slowSmall);
        fixed.replace("name=\"strike\"", "name=\"stroke\"");
        QVERIFY(writeAll(ch.slowSmall, fixed));
        QTRY_COMPARE_WITH_TIMEOUT(codes(), QStringList(), kEventTimeoutMs);
    }

    void afterSaveAsTheAnimationFilesAreThoseBesideTheNewFile()
    {
        QTemporaryDir dir;
        Character ch(dir);
        QVERIFY(ch.ok);
        const QByteArray original = bytesOf(ch.slowSmall);
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(ch.gestures, &error);
        QVERIFY2(d, qPrintable(error));
        CatalogDocument *c = ws.catalogOf(d);
        QVERIFY(c);
        // Renamed in its folder: the same animation files, saved and watched as before.
        QVERIFY2(d->saveAs(ch.folder + QStringLiteral("/renamed.xml"), &error), qPrintable(error));
        QVERIFY(shortenPreparation(c));
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(ch.slowSmall), inPhases(original, "0.560000002", "0.5"));
        // Into a folder without them: the old files stay; a phase edit goes where the new
        // gestures file names it, here a folder that is not there: the save says so and the
        // edit stays.
        const QString elsewhere = dir.filePath(QStringLiteral("elsewhere"));
        QVERIFY(QDir().mkpath(elsewhere));
        QVERIFY2(d->saveAs(elsewhere + QStringLiteral("/gestures.xml"), &error), qPrintable(error));
        anim::Phase retraction = (*c->phases(kSlowSmall))[2];
        retraction.vital = true;
        QVERIFY(c->setPhase(kSlowSmall, 2, retraction));
        QVERIFY(!d->save(&error));
        QVERIFY2(error.contains(elsewhere + u'/' + kSlowSmall), qPrintable(error));
        QVERIFY(c->isAnimationModified(kSlowSmall));
        QVERIFY(d->hasUnsavedChanges());
        QCOMPARE(QDir(elsewhere).entryList(QDir::Files | QDir::Dirs | QDir::NoDotAndDotDot),
                 QStringList{QStringLiteral("gestures.xml")});
        QCOMPARE(bytesOf(ch.slowSmall), inPhases(original, "0.560000002", "0.5"));
        // Given the folder, the next save writes the file there.
        QVERIFY(QDir().mkpath(elsewhere + QStringLiteral("/animations")));
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(elsewhere + u'/' + kSlowSmall), c->animationText(kSlowSmall).toUtf8());
        QVERIFY(!d->hasUnsavedChanges());
    }

    void anExternalChangeReachesTheCatalog()
    {
        QTemporaryDir dir;
        Character ch(dir);
        QVERIFY(ch.ok);
        const QByteArray original = bytesOf(ch.slowSmall);
        Workspace ws(dir.filePath(QStringLiteral("recovery")));
        QString error;
        ScriptDocument *d = ws.open(ch.gestures, &error);
        QVERIFY2(d, qPrintable(error));
        CatalogDocument *c = ws.catalogOf(d);
        QVERIFY(c && c->phases(kSlowSmall));
        // Unmodified here: read again at once, and a move in the gestures file stays undoable.
        QVERIFY(c->moveSample(c->catalog().find("beat"), 1, {0.25f, 1}));
        QSignalSpy onDisk(d, &studio::Document::changedOnDisk);
        const QByteArray external = inPhases(original, "0.560000002", "0.55");
        QVERIFY(writeAll(ch.slowSmall, external));
        QTRY_COMPARE_WITH_TIMEOUT((*c->phases(kSlowSmall))[0].end, 0.55f, kEventTimeoutMs);
        QCOMPARE(c->animationText(kSlowSmall).toUtf8(), external);
        QVERIFY(!c->isAnimationModified(kSlowSmall));
        QVERIFY(onDisk.isEmpty()); // nothing to ask
        QCOMPARE(d->undoStack()->count(), 1);

        // Modified here: the document asks, as for its own file. Kept, the text here stays and
        // a save writes it over the other program's.
        QVERIFY(shortenPreparation(c));
        const QString mine = c->animationText(kSlowSmall);
        const QByteArray second = inPhases(original, "0.560000002", "0.54");
        QVERIFY(writeAll(ch.slowSmall, second));
        QVERIFY(onDisk.wait(kEventTimeoutMs));
        QCOMPARE(c->animationText(kSlowSmall), mine);
        d->markUnsaved();
        QVERIFY(c->isAnimationModified(kSlowSmall));
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(ch.slowSmall), mine.toUtf8());

        // Reloaded instead, the file's text comes in and the edits of it can no longer be undone.
        anim::Phase retraction = (*c->phases(kSlowSmall))[2];
        retraction.vital = true;
        QVERIFY(c->setPhase(kSlowSmall, 2, retraction));
        // An edit of a file that does not change on disk is no part of the reload.
        const QString fastSmall = QStringLiteral("animations/beat_fast_small.anim.xml");
        anim::Phase fastRetraction = (*c->phases(fastSmall))[2];
        fastRetraction.vital = true;
        QVERIFY(c->setPhase(fastSmall, 2, fastRetraction));
        const QString kept = c->animationText(fastSmall);
        onDisk.clear();
        QVERIFY(writeAll(ch.slowSmall, second));
        QVERIFY(onDisk.wait(kEventTimeoutMs));
        QVERIFY2(d->reload(&error), qPrintable(error));
        QCOMPARE(c->animationText(kSlowSmall).toUtf8(), second);
        QCOMPARE((*c->phases(kSlowSmall))[0].end, 0.54f);
        QVERIFY(!c->isAnimationModified(kSlowSmall));
        QCOMPARE(c->animationText(fastSmall), kept);
        QVERIFY(c->isAnimationModified(fastSmall));
        QVERIFY(d->hasUnsavedChanges());
        const QByteArray fastOriginal = bytesOf(ch.folder + u'/' + fastSmall);
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(
            bytesOf(ch.folder + u'/' + fastSmall),
            QByteArray(fastOriginal)
                .replace("<Phase name=\"retraction\" begin=\"0.620000005\" end=\"1.03999996\"/>",
                         "<Phase name=\"retraction\" begin=\"0.620000005\" end=\"1.03999996\" "
                         "vital=\"true\"/>"));
        QCOMPARE(bytesOf(ch.slowSmall), second);
        QVERIFY(!d->hasUnsavedChanges());
    }

    void aFailedSaveKeepsThePhaseEditsAndSaysWhy()
    {
        QTemporaryDir dir;
        Character ch(dir);
        QVERIFY(ch.ok);
        const QByteArray original = bytesOf(ch.slowSmall), gestures = bytesOf(ch.gestures);
        const QString recovery = dir.filePath(QStringLiteral("recovery"));
        QString mine;
        {
            Workspace ws(recovery);
            QString error;
            ScriptDocument *d = ws.open(ch.gestures, &error);
            QVERIFY2(d, qPrintable(error));
            CatalogDocument *c = ws.catalogOf(d);
            QVERIFY(c);
            QVERIFY(shortenPreparation(c));
            QVERIFY(c->moveSample(c->catalog().find("beat"), 1, {0.25f, 1}));
            mine = c->animationText(kSlowSmall);
            // The animations folder cannot take the file: it is no folder now (a read-only
            // folder does not stop root, who may run the tests).
            const QString animations = ch.folder + QStringLiteral("/animations");
            QVERIFY(QDir().rename(animations, animations + QStringLiteral(".away")));
            QVERIFY(writeAll(animations, "not a folder"));
            QVERIFY(!d->save(&error));
            QVERIFY2(error.contains(QFileInfo(ch.slowSmall).absoluteFilePath()), qPrintable(error));
            QVERIFY2(error.contains(QStringLiteral("cannot save")), qPrintable(error));
            // The edit is all here, the document still unsaved; the gestures file was written.
            QCOMPARE(c->animationText(kSlowSmall), mine);
            QVERIFY(c->isAnimationModified(kSlowSmall));
            QVERIFY(d->hasUnsavedChanges());
            QVERIFY(d->title().endsWith(u'*'));
            QVERIFY(bytesOf(ch.gestures) != gestures);
            // What could not be written is in the recovery entry.
            const QString entry =
                QDir(recovery).filePath(d->recoveryId() + QStringLiteral(".recovery.json"));
            QVERIFY(QFile::exists(entry));
            QVERIFY(bytesOf(entry).contains("beat_slow_small.anim.xml"));
            QVERIFY(QFile::remove(animations));
            QVERIFY(QDir().rename(animations + QStringLiteral(".away"), animations));
            QCOMPARE(bytesOf(ch.slowSmall), original);
            // The workspace goes without a save (a crash, say): the entry stays.
        }
        QCOMPARE(bytesOf(ch.slowSmall), original);
        Workspace ws(recovery);
        const QList<editor::RecoveryStore::Entry> entries = ws.recovery().entries();
        QCOMPARE(entries.size(), qsizetype(1));
        QCOMPARE(entries.front().files.keys(),
                 QStringList{QFileInfo(ch.slowSmall).absoluteFilePath()});
        ScriptDocument *d = ws.recover(entries.front());
        QVERIFY(d);
        CatalogDocument *c = ws.existingCatalogOf(d);
        QVERIFY(c);
        QCOMPARE(c->animationText(kSlowSmall), mine);
        QVERIFY(c->isAnimationModified(kSlowSmall));
        QVERIFY(d->hasUnsavedChanges());
        QString error;
        QVERIFY2(d->save(&error), qPrintable(error));
        QCOMPARE(bytesOf(ch.slowSmall), mine.toUtf8());
        QCOMPARE(bytesOf(ch.slowSmall), inPhases(original, "0.560000002", "0.5"));
    }
};

QTEST_GUILESS_MAIN(TestCatalogFiles)
#include "tst_catalogfiles.moc"
