// The resource cache (formats::ResourceCache): lookups share what they load, a changed file
// or invalidate() loads again and says so, entries nobody holds are given back, two caches
// know nothing of each other, the catalog outline reads no mesh or keyframe, and a catalog
// saved while a player runs reaches the validator and the running player.

#include "formats/nativeformats.h"
#include "formats/resourcecache.h"
#include "mpml/resources.h"
#include "mpml/validator.h"
#include "player/player.h"
#include "player/trace.h"
#include "waits.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QSaveFile>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QtTest>

using namespace mpml3d;

namespace {

const QString kShipped = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");

QString joined(const formats::FormatErrors &errors)
{
    QStringList lines;
    for (const formats::FormatError &e : errors)
        lines << e.toString();
    return lines.join(u'\n');
}

/// Copies the shipped character into `to` (created), files and subfolders.
bool copyCharacter(const QString &to)
{
    const QDir from(kShipped);
    QDirIterator it(kShipped, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString file = it.next();
        const QString target = to + u'/' + from.relativeFilePath(file);
        if (!QDir().mkpath(QFileInfo(target).absolutePath()) || !QFile::copy(file, target))
            return false;
    }
    return true;
}

QByteArray readAll(const QString &path)
{
    QFile f(path);
    return f.open(QIODevice::ReadOnly) ? f.readAll() : QByteArray();
}

/// Writes `bytes` to `path` as the IDE saves (QSaveFile: a new file renamed over the old),
/// and moves its modification time a few seconds on, so that the change shows whatever the
/// file system's time resolution.
bool save(const QString &path, const QByteArray &bytes)
{
    QSaveFile f(path);
    if (!f.open(QIODevice::WriteOnly) || f.write(bytes) != bytes.size() || !f.commit())
        return false;
    QFile touched(path);
    return touched.open(QIODevice::ReadWrite) &&
           touched.setFileTime(QDateTime::currentDateTime().addSecs(5),
                               QFileDevice::FileModificationTime);
}

/// The shipped gestures file with nod's amplitude defaulting to 0.25, a gesture `greet`
/// (wave's samples) and without `shrug`.
QByteArray changedCatalog(const QByteArray &shipped)
{
    QByteArray xml = shipped;
    const qsizetype nod = xml.indexOf("<Gesture name=\"nod\"");
    const qsizetype amplitude = xml.indexOf("default=\"0.5\"", nod);
    xml.replace(amplitude, 13, "default=\"0.25\"");
    const qsizetype shrug = xml.indexOf("    <Gesture name=\"shrug\"");
    const qsizetype shrugEnd = xml.indexOf("</Gesture>", shrug) + 11;
    xml.remove(shrug, shrugEnd - shrug);
    const qsizetype wave = xml.indexOf("    <Gesture name=\"wave\"");
    const qsizetype waveEnd = xml.indexOf("</Gesture>", wave) + 11;
    QByteArray greet = xml.mid(wave, waveEnd - wave);
    greet.replace("name=\"wave\"", "name=\"greet\"");
    xml.insert(waveEnd, greet);
    return xml;
}

QStringList gestureNames(const anim::GestureCatalog &c)
{
    QStringList names;
    for (const anim::GestureDefinition &g : c.gestures)
        names << QString::fromStdString(g.name);
    return names;
}

QStringList codes(const Diagnostics &diagnostics)
{
    QStringList out;
    for (const Diagnostic &d : diagnostics)
        out << d.code;
    return out;
}

QString scriptWith(const QString &body)
{
    return QStringLiteral("<MPML3D version=\"1.0\"><Head><Entities>"
                          "<Entity type=\"human\" name=\"yuki\" resourcePath=\"char\"/>"
                          "</Entities></Head><Body startImmediately=\"t\"><Task name=\"t\">"
                          "%1</Task></Body></MPML3D>")
        .arg(body);
}

} // namespace

class TestResources : public QObject
{
    Q_OBJECT

private slots:
    void lookupsShareWhatTheyLoad();
    void changedFileLoadsAgain_data();
    void changedFileLoadsAgain();
    void invalidateForgetsAndSignals();
    void externalChangeSignals();
    void idleEntriesAreGivenBack();
    void cachesAreIndependent();
    void outlineReadsNoMeshOrKeyframe();
    void outlineReadsPastAMisleadingHead_data();
    void outlineReadsPastAMisleadingHead();
    void savedCatalogReachesValidatorAndRunningPlayer();
    void aBackgroundReloadIsDeterministicGivenItsStep();
};

void TestResources::lookupsShareWhatTheyLoad()
{
    formats::ResourceCache cache;
    formats::FormatErrors errors;
    const auto a = cache.catalog(kShipped, errors);
    QVERIFY2(a, qPrintable(joined(errors)));
    QCOMPARE(cache.catalog(kShipped + QStringLiteral("/"), errors).get(), a.get()); // one key
    const auto c = cache.character(kShipped, errors);
    QVERIFY2(c, qPrintable(joined(errors)));
    QCOMPARE(cache.character(kShipped, errors).get(), c.get());
    QCOMPARE(cache.entryCount(), 2);
    // The outline names what the character plays, phases included.
    QCOMPARE(gestureNames(*a), gestureNames(c->character->catalog()));
    for (int g = 0; g < c->character->gestureCount(); ++g) {
        const anim::GestureDefinition &def = a->gestures[size_t(g)];
        const auto &phases = a->clips[size_t(def.samples.front().clip)].phases;
        const auto &played = c->character->verb(g)->phases();
        QCOMPARE(phases.size(), played.size());
        for (size_t p = 0; p < phases.size(); ++p)
            QCOMPARE(phases[p].name, played[p].name);
        // ...and it holds no keyframes.
        for (const anim::GestureSample &s : def.samples)
            QVERIFY(a->clips[size_t(s.clip)].rotations.empty());
    }
}

void TestResources::changedFileLoadsAgain_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<QString>("what"); // "rename": of the first gesture/phase, "remove"
    QTest::newRow("gestures file") << QStringLiteral("gestures.xml") << QStringLiteral("rename");
    QTest::newRow("animation") << QStringLiteral("animations/beat_slow_small.anim.xml")
                               << QStringLiteral("rename");
    QTest::newRow("animation removed")
        << QStringLiteral("animations/beat_slow_small.anim.xml") << QStringLiteral("remove");
}

void TestResources::changedFileLoadsAgain()
{
    QFETCH(QString, file);
    QFETCH(QString, what);
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    formats::ResourceCache cache;
    cache.setWatching(false); // the lookup itself must see it
    QSignalSpy changed(&cache, &formats::ResourceCache::changed);
    formats::FormatErrors errors;
    const auto before = cache.catalog(folder, errors);
    QVERIFY2(before, qPrintable(joined(errors)));
    const quint64 generation = cache.generation();
    const QString path = folder + u'/' + file;
    if (what == u"remove") {
        QVERIFY(QFile::remove(path));
        QVERIFY(!cache.catalog(folder, errors));
        QVERIFY(joined(errors).contains(QStringLiteral("beat_slow_small.anim.xml")));
    } else {
        QByteArray xml = readAll(path);
        if (file == u"gestures.xml")
            xml.replace("name=\"restPose\"", "name=\"standing\"");
        else // the preparation ends, and the stroke begins, earlier
            xml.replace("0.560000002", "0.5");
        QVERIFY(save(path, xml));
        const auto after = cache.catalog(folder, errors);
        QVERIFY2(after, qPrintable(joined(errors)));
        QVERIFY(after != before);
        if (file == u"gestures.xml") {
            QCOMPARE(after->gestures.front().name, std::string("standing"));
        } else {
            const int clip = after->findClip("animations/beat_slow_small.anim.xml");
            QVERIFY(clip >= 0);
            QCOMPARE(after->clips[size_t(clip)].phases[0].end, 0.5f);
        }
    }
    QVERIFY(cache.generation() > generation);
    QCOMPARE(changed.count(), 1);
    QCOMPARE(changed.front().front().toString(), QDir::cleanPath(folder));
    // The holder keeps what it had.
    QCOMPARE(before->gestures.front().name, std::string("restPose"));
}

void TestResources::invalidateForgetsAndSignals()
{
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    formats::ResourceCache cache;
    QSignalSpy changed(&cache, &formats::ResourceCache::changed);
    formats::FormatErrors errors;
    const auto first = cache.catalog(folder, errors);
    QVERIFY2(first, qPrintable(joined(errors)));
    // By a file the entry read (what a save through the IDE passes) and by the key.
    for (const QString &path : {folder + QStringLiteral("/gestures.xml"), folder}) {
        const auto held = cache.catalog(folder, errors);
        const int before = changed.count();
        cache.invalidate(path);
        QCOMPARE(changed.count(), before + 1);
        QCOMPARE(changed.last().front().toString(), QDir::cleanPath(folder));
        QCOMPARE(cache.entryCount(), 0);
        const auto again = cache.catalog(folder, errors);
        QVERIFY(again && again != held);
    }
    // A file no entry read changes nothing.
    const int before = changed.count();
    cache.invalidate(tmp.filePath(QStringLiteral("elsewhere.xml")));
    QCOMPARE(changed.count(), before);
    QCOMPARE(cache.entryCount(), 1);
}

void TestResources::externalChangeSignals()
{
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    formats::ResourceCache cache;
    QSignalSpy changed(&cache, &formats::ResourceCache::changed);
    formats::FormatErrors errors;
    QVERIFY(cache.catalog(folder, errors));
    const QString gestures = QDir::cleanPath(folder + QStringLiteral("/gestures.xml"));
    QTRY_VERIFY_WITH_TIMEOUT(cache.watchedFiles().contains(gestures), test::kEventTimeoutMs);
    QVERIFY(save(gestures, changedCatalog(readAll(gestures))));
    QTRY_VERIFY_WITH_TIMEOUT(!changed.isEmpty(), test::kEventTimeoutMs);
    QCOMPARE(changed.front().front().toString(), QDir::cleanPath(folder));
    // Without a lookup: the watcher found out and the entry is gone.
    QCOMPARE(cache.entryCount(), 0);
    const auto now = cache.catalog(folder, errors);
    QVERIFY(gestureNames(*now).contains(QStringLiteral("greet")));
}

void TestResources::idleEntriesAreGivenBack()
{
    formats::ResourceCache cache;
    cache.setIdleTimeout(0);
    formats::FormatErrors errors;
    auto held = cache.catalog(kShipped, errors);
    QVERIFY(held);
    cache.releaseIdle();
    QCOMPARE(cache.entryCount(), 1); // someone holds it
    held.reset();
    cache.releaseIdle();
    QCOMPARE(cache.entryCount(), 0);
    // Within the idle time an entry nobody holds stays for the next lookup.
    cache.setIdleTimeout(600000);
    const auto *first = cache.catalog(kShipped, errors).get();
    cache.releaseIdle();
    QCOMPARE(cache.entryCount(), 1);
    QCOMPARE(cache.catalog(kShipped, errors).get(), first);
}

void TestResources::cachesAreIndependent()
{
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    formats::ResourceCache a, b;
    QSignalSpy changedA(&a, &formats::ResourceCache::changed);
    QSignalSpy changedB(&b, &formats::ResourceCache::changed);
    formats::FormatErrors errors;
    const auto inA = a.catalog(folder, errors);
    QVERIFY(inA);
    QCOMPARE(b.entryCount(), 0); // nothing loaded into b
    const auto inB = b.catalog(folder, errors);
    QVERIFY(inB && inB != inA); // b read it itself
    a.invalidate(folder);
    QCOMPARE(changedA.count(), 1);
    QCOMPARE(changedB.count(), 0);
    QCOMPARE(b.catalog(folder, errors).get(), inB.get()); // b still holds its own
    QCOMPARE(b.entryCount(), 1);
    QCOMPARE(a.entryCount(), 0);
}

void TestResources::outlineReadsNoMeshOrKeyframe()
{
    // Every mesh file broken and every animation's keyframes garbage: the outline is whole,
    // the character does not load, and check reports gesture names and phases.
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    QDirIterator it(folder, {QStringLiteral("*.xml")}, QDir::Files, QDirIterator::Subdirectories);
    int meshes = 0, animations = 0;
    while (it.hasNext()) {
        const QString file = it.next();
        if (file.endsWith(QStringLiteral(".mesh.xml"))) {
            QVERIFY(save(file, "<Mesh version=\"1\"> not a mesh"));
            ++meshes;
        } else if (file.endsWith(QStringLiteral(".anim.xml"))) {
            QByteArray xml = readAll(file);
            const qsizetype channel = xml.indexOf("<Channel");
            QVERIFY(channel > 0);
            const qsizetype tagEnd = xml.indexOf('>', channel) + 1;
            xml.truncate(tagEnd);
            xml += "\n this is no keyframe <<<";
            QVERIFY(save(file, xml));
            ++animations;
        }
    }
    QVERIFY(meshes > 0 && animations > 0);
    formats::ResourceCache cache;
    formats::FormatErrors errors;
    const auto outline = cache.catalog(folder, errors);
    QVERIFY2(outline, qPrintable(joined(errors)));
    formats::ResourceCache shippedCache;
    const auto shipped = shippedCache.catalog(kShipped, errors);
    QCOMPARE(gestureNames(*outline), gestureNames(*shipped));
    QCOMPARE(outline->clips.size(), shipped->clips.size());
    for (size_t c = 0; c < outline->clips.size(); ++c)
        QCOMPARE(outline->clips[c].phases.size(), shipped->clips[c].phases.size());
    errors.clear();
    QVERIFY(!cache.character(folder, errors));
    QVERIFY(joined(errors).contains(QStringLiteral(".mesh.xml")));

    // The validator needs nothing more.
    const ResourceLocator resources;
    const QString fileName = tmp.filePath(QStringLiteral("script.mpml3d"));
    const CheckResult r = checkText(
        scriptWith(QStringLiteral("<Parallel><Action name=\"g\">yuki.gesture(\"beat\", speed=2, "
                                  "size=1)</Action><Action>yuki.gesture(\"beet\")</Action>"
                                  "<Action startOn=\"g[strok].begin\">yuki.wait(1)</Action>"
                                  "</Parallel>")),
        fileName, &resources, &cache);
    const QStringList found = codes(r.diagnostics);
    QVERIFY2(found.contains(QStringLiteral("unknown-gesture")), qPrintable(found.join(u' ')));
    QVERIFY(found.contains(QStringLiteral("unknown-adverb")));
    QVERIFY(found.contains(QStringLiteral("adverb-range")));
    QVERIFY(found.contains(QStringLiteral("invalid-subaction")));
    QVERIFY(!found.contains(QStringLiteral("character-load")));
}

void TestResources::outlineReadsPastAMisleadingHead_data()
{
    QTest::addColumn<QByteArray>("before"); // what comes before <Phases>
    QTest::newRow("a channel in a comment") << QByteArray("<!-- <Channel joint=\"x\"> -->");
    QTest::newRow("a channel in a long comment")
        << QByteArray("<!-- <Channel> ") + QByteArray(100000, 'x') + QByteArray(" -->");
    QTest::newRow("a long comment") << QByteArray("<!-- ") + QByteArray(100000, 'x') + " -->";
}

void TestResources::outlineReadsPastAMisleadingHead()
{
    // The head is read up to the first "<Channel"; where that text is no element, or the
    // phases come late, the phases are found all the same.
    QFETCH(QByteArray, before);
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    const QString file = folder + QStringLiteral("/animations/beat_slow_small.anim.xml");
    QByteArray xml = readAll(file);
    xml.insert(xml.indexOf("<Phases>"), before + '\n');
    QVERIFY(save(file, xml));
    formats::ResourceCache cache;
    formats::FormatErrors errors;
    const auto outline = cache.catalog(folder, errors);
    QVERIFY2(outline, qPrintable(joined(errors)));
    const int clip = outline->findClip("animations/beat_slow_small.anim.xml");
    QVERIFY(clip >= 0);
    QCOMPARE(outline->clips[size_t(clip)].phases.size(), size_t(3));
    QCOMPARE(outline->clips[size_t(clip)].phases[1].name, std::string("stroke"));
    // A broken head is still an error, with its place.
    xml.replace("<Phases>", "<Phases oops=\"1\">");
    QVERIFY(save(file, xml));
    errors.clear();
    QVERIFY(!cache.catalog(folder, errors));
    QVERIFY2(joined(errors).contains(QStringLiteral("beat_slow_small.anim.xml:")),
             qPrintable(joined(errors)));
}

void TestResources::savedCatalogReachesValidatorAndRunningPlayer()
{
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    const QString fileName = tmp.filePath(QStringLiteral("script.mpml3d"));
    const ResourceLocator resources;
    formats::ResourceCache cache;
    QSignalSpy changed(&cache, &formats::ResourceCache::changed);

    const CheckResult r =
        checkText(scriptWith(QStringLiteral("<Sequential>"
                                            "<Action>yuki.gesture(\"nod\")</Action>"
                                            "<Action>yuki.wait(1)</Action>"
                                            "<Action>yuki.gesture(\"nod\")</Action>"
                                            "</Sequential>")),
                  fileName, &resources, &cache);
    QVERIFY2(!hasErrors(r.diagnostics), qPrintable(codes(r.diagnostics).join(u' ')));
    player::Player::Options options;
    options.resources = &resources;
    options.cache = &cache;
    player::Player p(r.document, options);
    QStringList begun;
    player::FunctionObserver observer([&](const player::TraceEvent &e) {
        const QString line = e.toJsonLine();
        if (line.contains(QStringLiteral("\"gesture.begin\""))) begun << line;
    });
    p.addObserver(&observer);
    p.start();
    for (int k = 0; k < 100000 && begun.isEmpty() && !p.finished(); ++k)
        p.step();
    QCOMPARE(begun.size(), 1);
    QVERIFY2(begun[0].contains(QStringLiteral("\"amplitude\":0.5")), qPrintable(begun[0]));

    // The first nod plays; the catalog is saved.
    const QString gestures = QDir::cleanPath(folder + QStringLiteral("/gestures.xml"));
    QTRY_VERIFY_WITH_TIMEOUT(cache.watchedFiles().contains(gestures), test::kEventTimeoutMs);
    QVERIFY(save(gestures, changedCatalog(readAll(gestures))));
    QTRY_VERIFY_WITH_TIMEOUT(!changed.isEmpty(), test::kEventTimeoutMs);

    // The validator reports the new names.
    const CheckResult again =
        checkText(scriptWith(QStringLiteral("<Parallel><Action>yuki.gesture(\"greet\")</Action>"
                                            "<Action>yuki.gesture(\"shrug\")</Action></Parallel>")),
                  fileName, &resources, &cache);
    QStringList unknown;
    for (const Diagnostic &d : again.diagnostics)
        if (d.code == u"unknown-gesture") unknown << d.message;
    QCOMPARE(unknown.size(), 1);
    QVERIFY2(unknown[0].contains(QStringLiteral("no gesture 'shrug'")), qPrintable(unknown[0]));
    QVERIFY(unknown[0].contains(QStringLiteral("greet")));

    // The running player: the second nod, started after the save, has the new default.
    for (int k = 0; k < 100000 && begun.size() < 2 && !p.finished(); ++k)
        p.step();
    QCOMPARE(begun.size(), 2);
    QVERIFY2(begun[1].contains(QStringLiteral("\"amplitude\":0.25")), qPrintable(begun[1]));
    // ...and plays a gesture the old catalog did not have.
    const auto character = p.character(QStringLiteral("yuki"));
    QVERIFY(character);
    anim::GestureRequest greet;
    greet.gesture = character->character->findGesture("greet");
    QVERIFY(greet.gesture >= 0);
    greet.interrupt = true;
    QVERIFY(p.playGesture(QStringLiteral("yuki"), greet) != 0);
    for (int k = 0; k < 100000 && begun.size() < 3 && !p.finished(); ++k)
        p.step();
    QCOMPARE(begun.size(), 3);
    QVERIFY2(begun[2].contains(QStringLiteral("\"gesture\":\"greet\"")), qPrintable(begun[2]));
}

/// A character loaded in the background is taken up at a step boundary: a run whose body
/// takes it up at step N (the load waited for) has the trace of a run that loads it inside
/// step N, and the body never plays a half-loaded one.
void TestResources::aBackgroundReloadIsDeterministicGivenItsStep()
{
    QTemporaryDir tmp;
    const QString folder = tmp.filePath(QStringLiteral("char"));
    QVERIFY(copyCharacter(folder));
    const QString fileName = tmp.filePath(QStringLiteral("script.mpml3d"));
    const ResourceLocator resources;
    const QString script =
        scriptWith(QStringLiteral("<Sequential><Action>yuki.gesture(\"nod\")</Action>"
                                  "<Action>yuki.wait(0.5)</Action>"
                                  "<Action>yuki.gesture(\"nod\")</Action>"
                                  "<Action>yuki.gesture(\"nod\", amplitude=0.75)</Action>"
                                  "</Sequential>"));
    formats::ResourceCache cacheA, cacheB; // one per run: each loads the saved files itself
    cacheA.setWatching(false);
    cacheB.setWatching(false);
    auto player = [&](formats::ResourceCache &cache, bool background) {
        const CheckResult r = checkText(script, fileName, &resources, &cache);
        player::Player::Options options;
        options.resources = &resources;
        options.cache = &cache;
        options.reloadInBackground = background;
        return std::make_unique<player::Player>(r.plot, options);
    };
    auto inStep = player(cacheA, false), fromBackground = player(cacheB, true);
    player::TraceRecorder traceA, traceB;
    inStep->addObserver(&traceA);
    fromBackground->addObserver(&traceB);
    inStep->start();
    fromBackground->start();
    for (int k = 0; k < 40; ++k) { // into the first nod
        inStep->step();
        fromBackground->step();
    }
    const QString gestures = QDir::cleanPath(folder + QStringLiteral("/gestures.xml"));
    QVERIFY(save(gestures, changedCatalog(readAll(gestures))));
    const auto old = fromBackground->character(QStringLiteral("yuki"));
    // Step N-1: the background run sees the change and starts the load; the other does not
    // know of it yet.
    cacheB.invalidate(folder);
    fromBackground->step();
    inStep->step();
    QVERIFY(fromBackground->reloading());
    QCOMPARE(fromBackground->character(QStringLiteral("yuki")), old); // plays on with it
    fromBackground->waitForReloads();
    QVERIFY(fromBackground->reloading()); // loaded, not yet taken up
    QCOMPARE(fromBackground->character(QStringLiteral("yuki")), old);
    // Step N: both take up the saved catalog.
    cacheA.invalidate(folder);
    inStep->step();
    fromBackground->step();
    QVERIFY(!fromBackground->reloading());
    QVERIFY(fromBackground->character(QStringLiteral("yuki")) != old);
    QVERIFY(fromBackground->character(QStringLiteral("yuki"))->character->findGesture("greet") >=
            0);
    for (int k = 0; k < 100000 && !(inStep->finished() && fromBackground->finished()); ++k) {
        inStep->step();
        fromBackground->step();
    }
    QVERIFY(inStep->finished() && fromBackground->finished());
    QVERIFY2(traceA.lines().contains(QStringLiteral("\"amplitude\":0.25")),
             qPrintable(traceA.lines())); // the second nod has the saved default
    QCOMPARE(traceB.lines(), traceA.lines());
}

QTEST_GUILESS_MAIN(TestResources)
#include "tst_resources.moc"
