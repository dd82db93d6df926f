#include "documents/catalogcommands.h"
#include "documents/catalogdocument.h"
#include "documents/livevalidator.h"
#include "documents/xmlspans.h"

#include "formats/nativeformats.h"

#include <QDir>
#include <QDirIterator>
#include <QFile>
#include <QRegularExpression>
#include <QSignalSpy>
#include <QTemporaryDir>
#include <QTest>
#include <QXmlStreamReader>

#include <cstring>
#include <functional>
#include <set>

using namespace mpml3d;
using mpml3d::studio::CatalogDocument;
using mpml3d::studio::TextDocument;

namespace {

const QString kCharacter = QStringLiteral(MPML3D_SOURCE_DIR "/resources/characters/mannequin");

QString readText(const QString &path)
{
    QFile f(path);
    if (!f.open(QIODevice::ReadOnly)) qFatal("cannot read %s", qPrintable(path));
    return QString::fromUtf8(f.readAll());
}

/// The shipped gestures file with comments, odd spacing and quoting the document must keep.
QString decoratedCatalog()
{
    QString text = readText(kCharacter + QStringLiteral("/gestures.xml"));
    auto insertBefore = [&](const QString &anchor, const QString &what) {
        const qsizetype at = text.indexOf(anchor);
        if (at < 0) qFatal("anchor %s missing", qPrintable(anchor));
        text.insert(at, what);
    };
    insertBefore(QStringLiteral("<Gestures"),
                 QStringLiteral("<!-- the mannequin's gestures -->\n"));
    insertBefore(QStringLiteral("<Sample animation=\"animations/beat_slow_large"),
                 QStringLiteral("<!-- slow and large: <Sample position=\"9 9\"/> -->\n        "));
    text.replace(
        QStringLiteral("<Adverb name=\"height\" min=\"0\" max=\"1\" default=\"0.5\"/>"),
        QStringLiteral("<Adverb  name = 'height'\tmin=\"0\"  max='1' default=\"0.50\" />"));
    text.replace(QStringLiteral("animations/wave_fast_large.anim.xml\" position=\"1 1\""),
                 QStringLiteral("animations/wave_fast_large.anim.xml\" position='1  1'"));
    text += QStringLiteral("\n<!-- end -->\n");
    return text;
}

/// The catalog `text` reads as (parseCatalog): what a reader of the saved file gets.
anim::GestureCatalog parsed(const QString &text)
{
    anim::GestureCatalog c;
    formats::FormatErrors errors;
    if (!formats::parseCatalog(text.toUtf8(), QStringLiteral("test"), c, errors))
        qWarning() << "does not read:" << errors.constLast().toString();
    return c;
}

/// Catalogs compared field by field through the writer's canonical form.
QByteArray canonical(const anim::GestureCatalog &c)
{
    return formats::serializeCatalog(c);
}

/// The value span of attribute `attribute` of the element that contains `anchor`.
std::pair<qsizetype, qsizetype> valueSpan(const QString &text, const QString &anchor,
                                          const QString &attribute)
{
    const qsizetype at = text.indexOf(anchor);
    const qsizetype lt = text.lastIndexOf(u'<', at);
    const qsizetype gt = text.indexOf(u'>', at);
    QRegularExpression re(QStringLiteral("\\s%1\\s*=\\s*(['\"])").arg(attribute));
    const QRegularExpressionMatch m = re.match(text.mid(lt, gt - lt));
    if (at < 0 || !m.hasMatch()) qFatal("no %s near %s", qPrintable(attribute), qPrintable(anchor));
    const qsizetype begin = lt + m.capturedEnd(0);
    return {begin, text.indexOf(m.captured(1), begin)};
}

QString withValue(const QString &text, const QString &anchor, const QString &attribute,
                  const QString &value)
{
    const auto [begin, end] = valueSpan(text, anchor, attribute);
    return text.left(begin) + value + text.mid(end);
}

int gestureIndex(const CatalogDocument &doc, const char *name)
{
    return doc.catalog().find(name);
}

} // namespace

class TestCatalogDocument : public QObject
{
    Q_OBJECT

private Q_SLOTS:
    void scansElementAndAttributeSpans();
    void readsTheStructure();
    void everyCommandUndoRedoAndChangesOnlyItsValue();
    void escapesWhatItWrites();
    void numbersReadBackExactly();
    void dragIsOneUndoStep();
    void textAndStructuredEditsShareOneHistory();
    void textEditsReachTheStructure();
    void aViewOfATextItDoesNotOwn();
    void malformedTextKeepsTheLastStructure_data();
    void malformedTextKeepsTheLastStructure();
    void editsThatWouldNotReadAreRefused();
    void readsBackWithReadCatalog();
    void phasesAndFlags();
    void theLiveCheckOfAGesturesFileChecksTheCatalog();
};

void TestCatalogDocument::scansElementAndAttributeSpans()
{
    // Every shipped character file, and markup that moves offsets: comments, CDATA, entity
    // references, single quotes, spaces around '=', text outside the basic plane.
    QStringList texts{decoratedCatalog(),
                      QStringLiteral("<?xml version=\"1.0\"?>\n<!-- <a b='c'/> -->\n"
                                     "<r x = '1' y=\"&lt;&quot;\U0001F600\"><![CDATA[<q z='2'/>]]>"
                                     "<e\n  f='&amp;'\t/><g></g ><h>t&amp;<i/></h></r>")};
    QDirIterator it(kCharacter, {QStringLiteral("*.xml")}, QDir::Files,
                    QDirIterator::Subdirectories);
    while (it.hasNext())
        texts << readText(it.next());
    for (const QString &text : texts) {
        studio::XmlSpans spans;
        QVERIFY(studio::scanXml(text, spans));
        QXmlStreamReader reader(text);
        size_t index = 0;
        while (!reader.atEnd()) {
            if (reader.readNext() != QXmlStreamReader::StartElement) continue;
            QVERIFY(index < spans.elements.size());
            const studio::XmlElementSpan &e = spans.elements[index++];
            QCOMPARE(e.name, reader.name().toString());
            const QString element = text.mid(e.begin, e.end - e.begin);
            QVERIFY(element.startsWith(u'<' + e.name));
            if (e.empty)
                QVERIFY(element.endsWith(QStringLiteral("/>")));
            else
                QVERIFY2(QRegularExpression(QStringLiteral("</%1\\s*>$").arg(e.name))
                             .match(element)
                             .hasMatch(),
                         qPrintable(element.right(40)));
            const QXmlStreamAttributes attributes = reader.attributes();
            QCOMPARE(e.attributes.size(), size_t(attributes.size()));
            for (qsizetype a = 0; a < attributes.size(); ++a) {
                const studio::XmlAttributeSpan &span = e.attributes[size_t(a)];
                QCOMPARE(span.name, attributes[a].qualifiedName().toString());
                const QString raw = text.mid(span.valueBegin, span.valueEnd - span.valueBegin);
                if (!raw.contains(u'&')) QCOMPARE(raw, attributes[a].value().toString());
                QCOMPARE(text[span.valueBegin - 1], span.quote);
                QCOMPARE(text[span.valueEnd], span.quote);
            }
        }
        QCOMPARE(index, spans.elements.size());
    }
    studio::XmlSpans spans;
    QVERIFY(!studio::scanXml(QStringLiteral("<a><b></a>"), spans));
    QVERIFY(spans.elements.empty());
}

void TestCatalogDocument::readsTheStructure()
{
    CatalogDocument doc;
    QSignalSpy structure(&doc, &CatalogDocument::structureChanged);
    const QString text = decoratedCatalog();
    doc.load(text, QStringLiteral("gestures.xml"));
    QVERIFY(doc.isValid());
    QVERIFY(doc.error().message.isEmpty());
    QCOMPARE(structure.size(), 1);
    QCOMPARE(canonical(doc.catalog()), canonical(parsed(text)));
    QCOMPARE(doc.catalog().gestures.size(), size_t(10));
    QCOMPARE(doc.text(), text);
    QCOMPARE(doc.undoStack()->count(), 0);
}

void TestCatalogDocument::everyCommandUndoRedoAndChangesOnlyItsValue()
{
    struct Case
    {
        const char *name;
        std::function<bool(CatalogDocument &)> edit;
        std::function<QString(const QString &)> expectedText;
        std::function<void(anim::GestureCatalog &)> expectedCatalog;
    };
    const QString beatLarge = QStringLiteral("animations/beat_slow_large.anim.xml");
    const QString waveFastLarge = QStringLiteral("animations/wave_fast_large.anim.xml");
    const QString height = QStringLiteral("name = 'height'");
    const std::vector<Case> cases = {
        {"move sample",
         [](CatalogDocument &d) {
             return d.moveSample(gestureIndex(d, "beat"), 1, {0.25f, 0.75f});
         },
         [&](const QString &t) { return withValue(t, beatLarge, "position", "0.25 0.75"); },
         [](anim::GestureCatalog &c) {
             c.gestures[1].samples[1].position = {0.25f, 0.75f};
         }},
        {"move a single-quoted sample",
         [](CatalogDocument &d) {
             return d.moveSample(gestureIndex(d, "wave"), 3, {0.5f, 1});
         },
         [&](const QString &t) { return withValue(t, waveFastLarge, "position", "0.5 1"); },
         [](anim::GestureCatalog &c) {
             c.gestures[2].samples[3].position = {0.5f, 1};
         }},
        {"set animation",
         [](CatalogDocument &d) {
             return d.setSampleAnimation(gestureIndex(d, "beat"), 1,
                                         "animations/nod_large.anim.xml");
         },
         [&](const QString &t) {
             return withValue(t, beatLarge, "animation", "animations/nod_large.anim.xml");
         },
         [](anim::GestureCatalog &c) {
             c.gestures[1].samples[1].animation = "animations/nod_large.anim.xml";
         }},
        {"add sample",
         [](CatalogDocument &d) {
             return d.addSample(gestureIndex(d, "beat"), "animations/nod_small.anim.xml",
                                {0.5f, 0.5f});
         },
         [](const QString &t) {
             const QString last = QStringLiteral(
                 "<Sample animation=\"animations/beat_fast_large.anim.xml\" position=\"1 1\"/>");
             const qsizetype at = t.indexOf(last) + last.size();
             return t.left(at) +
                    "\n        <Sample animation=\"animations/nod_small.anim.xml\" "
                    "position=\"0.5 0.5\"/>" +
                    t.mid(at);
         },
         [](anim::GestureCatalog &c) {
             c.gestures[1].samples.push_back({"animations/nod_small.anim.xml", {0.5f, 0.5f}, -1});
         }},
        {"remove sample",
         [](CatalogDocument &d) { return d.removeSample(gestureIndex(d, "beat"), 2); },
         [](const QString &t) {
             const QString line = QStringLiteral("        <Sample animation=\"animations/"
                                                 "beat_fast_small.anim.xml\" position=\"1 0\"/>\n");
             QString out = t;
             return out.remove(t.indexOf(line), line.size());
         },
         [](anim::GestureCatalog &c) {
             c.gestures[1].samples.erase(c.gestures[1].samples.begin() + 2);
         }},
        {"rename adverb",
         [](CatalogDocument &d) {
             return d.renameAdverb(gestureIndex(d, "point"), 1, "elevation");
         },
         [&](const QString &t) { return withValue(t, height, "name", "elevation"); },
         [](anim::GestureCatalog &c) { c.gestures[3].adverbs[1].name = "elevation"; }},
        {"set adverb range",
         [](CatalogDocument &d) { return d.setAdverbRange(gestureIndex(d, "point"), 1, -1, 2.5f); },
         [&](const QString &t) {
             return withValue(withValue(t, height, "max", "2.5"), height, "min", "-1");
         },
         [](anim::GestureCatalog &c) {
             c.gestures[3].adverbs[1].min = -1;
             c.gestures[3].adverbs[1].max = 2.5f;
         }},
        {"set adverb range, one end",
         [](CatalogDocument &d) { return d.setAdverbRange(gestureIndex(d, "nod"), 0, 0, 1.5f); },
         [&](const QString &t) {
             return withValue(t,
                              "<Adverb name=\"amplitude\" min=\"0\" max=\"1\" default=\"0.5\"/>\n"
                              "        <Sample animation=\"animations/nod_small",
                              "max", "1.5");
         },
         [](anim::GestureCatalog &c) { c.gestures[6].adverbs[0].max = 1.5f; }},
        {"set adverb default",
         [](CatalogDocument &d) { return d.setAdverbDefault(gestureIndex(d, "point"), 1, 0.3f); },
         [&](const QString &t) { return withValue(t, height, "default", "0.3"); },
         [](anim::GestureCatalog &c) { c.gestures[3].adverbs[1].defaultValue = 0.3f; }},
    };

    const QString original = decoratedCatalog();
    const anim::GestureCatalog originalCatalog = parsed(original);
    for (const Case &c : cases) {
        CatalogDocument doc;
        doc.load(original);
        QVERIFY2(c.edit(doc), qPrintable(QStringLiteral("%1: %2").arg(c.name, doc.refusal())));
        QCOMPARE(doc.undoStack()->count(), 1);
        const QString edited = doc.text();
        QCOMPARE(edited, c.expectedText(original)); // byte for byte outside the edit
        anim::GestureCatalog expected = originalCatalog;
        c.expectedCatalog(expected);
        QCOMPARE(canonical(doc.catalog()), canonical(expected));
        QCOMPARE(canonical(parsed(edited)), canonical(expected));
        doc.undoStack()->undo();
        QCOMPARE(doc.text(), original);
        QCOMPARE(canonical(doc.catalog()), canonical(originalCatalog));
        doc.undoStack()->redo();
        QCOMPARE(doc.text(), edited);
        QCOMPARE(canonical(doc.catalog()), canonical(expected));
    }
}

void TestCatalogDocument::escapesWhatItWrites()
{
    const QString original = decoratedCatalog();
    for (const QString &name :
         {QStringLiteral("a&b.anim.xml"), QStringLiteral("say \"hi\".anim.xml"),
          QStringLiteral("it's.anim.xml"), QStringLiteral("<tag>\t\n.anim.xml"),
          QStringLiteral("grüße \U0001F600.anim.xml")}) {
        CatalogDocument doc;
        doc.load(original);
        // One double-quoted attribute and one single-quoted one.
        QVERIFY2(doc.setSampleAnimation(1, 0, name), qPrintable(doc.refusal()));
        QVERIFY2(doc.setSampleAnimation(2, 3, name), qPrintable(doc.refusal()));
        QCOMPARE(QString::fromStdString(parsed(doc.text()).gestures[1].samples[0].animation), name);
        QCOMPARE(QString::fromStdString(parsed(doc.text()).gestures[2].samples[3].animation), name);
        QCOMPARE(QString::fromStdString(doc.catalog().gestures[2].samples[3].animation), name);
    }
}

void TestCatalogDocument::numbersReadBackExactly()
{
    CatalogDocument doc;
    doc.load(decoratedCatalog());
    const int invite = gestureIndex(doc, "invite");
    QVERIFY(doc.setAdverbRange(invite, 0, -3e38f, 3e38f));
    QCOMPARE(doc.catalog().gestures[size_t(invite)].adverbs[0].min, -3e38f);
    QVERIFY(doc.removeSample(invite, 0)); // one sample: no other to collide with
    // Values of every magnitude, with and without short decimal forms, -0 and the extremes.
    std::vector<float> values{
        -0.f,   0.1f,        0.3f,   1.f / 3, 2.f / 3,     1e-7f, 1.17549435e-38f,
        1e-45f, 123456789.f, -3e38f, 3e38f,   0.560000002f};
    for (quint32 bits = 0x00800000u; bits < 0x7f000000u; bits += 0x00f12345u) {
        float v;
        std::memcpy(&v, &bits, sizeof v);
        values.push_back(v);
        values.push_back(-v);
    }
    for (float v : values) {
        QVERIFY2(doc.moveSample(invite, 0, {v}), qPrintable(doc.refusal()));
        const float read = parsed(doc.text()).gestures[size_t(invite)].samples[0].position[0];
        QVERIFY2(std::memcmp(&read, &v, sizeof v) == 0, qPrintable(QString::number(v, 'g', 9)));
    }
}

void TestCatalogDocument::dragIsOneUndoStep()
{
    const QString original = decoratedCatalog();
    CatalogDocument doc;
    doc.load(original);
    QSignalSpy moved(&doc, &CatalogDocument::sampleMoved);
    QSignalSpy structure(&doc, &CatalogDocument::structureChanged);
    const int beat = gestureIndex(doc, "beat");
    for (int i = 1; i <= 50; ++i)
        QVERIFY2(doc.moveSample(beat, 1, {i / 100.f, 0.5f}, i == 50), qPrintable(doc.refusal()));
    QCOMPARE(doc.undoStack()->count(), 1);
    QCOMPARE(moved.size(), 50);
    QCOMPARE(moved.constLast().at(0).toInt(), beat);
    QCOMPARE(moved.constLast().at(1).toInt(), 1);
    QCOMPARE(structure.size(), 0);
    QCOMPARE(doc.catalog().gestures[size_t(beat)].samples[1].position,
             (std::vector<float>{0.5f, 0.5f}));
    const QString afterFirst = doc.text();
    QCOMPARE(afterFirst, withValue(original, "beat_slow_large", "position", "0.5 0.5"));

    // A second drag of the same sample is a step of its own, and so is one that ends where
    // the last move already put it.
    for (int i = 1; i <= 10; ++i)
        QVERIFY(doc.moveSample(beat, 1, {0.5f, i / 10.f}, false));
    QVERIFY(doc.moveSample(beat, 1, {0.5f, 1}, true));
    QCOMPARE(doc.undoStack()->count(), 2);
    QVERIFY(doc.moveSample(beat, 1, {0.5f, 0.9f}, true));
    QCOMPARE(doc.undoStack()->count(), 3);

    doc.undoStack()->undo();
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), afterFirst);
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), original);
    QCOMPARE(moved.constLast().at(1).toInt(), 1);

    // A drag that ends where it began leaves nothing to undo.
    doc.undoStack()->clear();
    QVERIFY(doc.moveSample(beat, 2, {0.9f, 0}, false));
    QVERIFY(doc.moveSample(beat, 2, {1, 0}, true));
    QCOMPARE(doc.text(), original);
    QCOMPARE(doc.undoStack()->count(), 0);

    // Moves of another sample do not merge into an open drag.
    QVERIFY(doc.moveSample(beat, 2, {0.9f, 0}, false));
    QVERIFY(doc.moveSample(beat, 3, {0.9f, 1}, false));
    QCOMPARE(doc.undoStack()->count(), 2);
}

void TestCatalogDocument::textAndStructuredEditsShareOneHistory()
{
    const QString original = decoratedCatalog();
    CatalogDocument doc;
    doc.load(original);
    const int beat = gestureIndex(doc, "beat");
    // Typing in the text view: a word into the <Doc> of "beat".
    const qsizetype at = original.indexOf(QStringLiteral("A baton")) + 1;
    const QString word = QStringLiteral("_quick");
    for (qsizetype i = 0; i < word.size(); ++i)
        doc.textDocument()->replace(at + i, 0, word.mid(i, 1));
    QCOMPARE(doc.undoStack()->count(), 1);
    QVERIFY(doc.catalog().gestures[size_t(beat)].doc.starts_with("A_quick baton"));
    const QString typed = doc.text();
    QVERIFY(doc.moveSample(beat, 0, {0.1f, 0.1f}));
    QCOMPARE(doc.undoStack()->count(), 2);
    QVERIFY(doc.text().contains(QStringLiteral("A_quick baton")));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), typed);
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), original);
    QCOMPARE(canonical(doc.catalog()), canonical(parsed(original)));
    // And in the other order: structured, then text, undone text first.
    QVERIFY(doc.renameAdverb(beat, 0, QStringLiteral("tempo")));
    const QString renamed = doc.text();
    const qsizetype docAt = renamed.indexOf(QStringLiteral("Nods in"));
    doc.textDocument()->replace(docAt, 4, QStringLiteral("Bows"));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), renamed);
    QCOMPARE(doc.catalog().gestures[size_t(beat)].adverbs[0].name, std::string("tempo"));
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), original);
}

void TestCatalogDocument::textEditsReachTheStructure()
{
    const QString original = decoratedCatalog();
    CatalogDocument doc;
    doc.load(original);
    QSignalSpy moved(&doc, &CatalogDocument::sampleMoved);
    QSignalSpy changed(&doc, &CatalogDocument::sampleChanged);
    QSignalSpy adverb(&doc, &CatalogDocument::adverbChanged);
    QSignalSpy structure(&doc, &CatalogDocument::structureChanged);
    QSignalSpy catalog(&doc, &CatalogDocument::catalogChanged);
    // Typing a coordinate in the text moves the sample in the structured view.
    const auto [begin, end] = valueSpan(original, "point_ahead_high", "position");
    doc.textDocument()->replace(begin, end - begin, QStringLiteral("0.6 1"));
    QCOMPARE(moved.size(), 1);
    QCOMPARE(moved.at(0).at(0).toInt(), gestureIndex(doc, "point"));
    QCOMPARE(moved.at(0).at(1).toInt(), 3);
    QCOMPARE(doc.catalog().gestures[3].samples[3].position, (std::vector<float>{0.6f, 1}));
    QCOMPARE(changed.size(), 0);
    QCOMPARE(catalog.size(), 1);
    // A text edit that adds an element changes the structure.
    const qsizetype sampleLine =
        doc.text().indexOf(QStringLiteral("<Sample animation=\"animations/nod_large"));
    doc.textDocument()->replace(
        sampleLine, 0, QStringLiteral("<Sample animation=\"x.anim.xml\" position=\"0.5\"/>"));
    QCOMPARE(structure.size(), 1);
    QCOMPARE(doc.catalog().gestures[6].samples.size(), size_t(3));
    // A range typed in the text.
    const auto [minBegin, minEnd] = valueSpan(doc.text(),
                                              "name=\"amplitude\" min=\"0\" max=\"1\" "
                                              "default=\"0.5\"/>\n        <Sample "
                                              "animation=\"animations/shrug_small",
                                              "max");
    doc.textDocument()->replace(minBegin, minEnd - minBegin, QStringLiteral("2"));
    QCOMPARE(adverb.size(), 1);
    QCOMPARE(adverb.at(0).at(0).toInt(), gestureIndex(doc, "shrug"));
    // Comments and whitespace changes change nothing in the structure.
    const int catalogs = int(catalog.size());
    doc.textDocument()->replace(0, 0, QStringLiteral("<!-- x -->\n"));
    QCOMPARE(int(catalog.size()), catalogs);
    for (int i = 0; i < 4; ++i)
        doc.undoStack()->undo();
    QCOMPARE(doc.text(), original);
}

void TestCatalogDocument::aViewOfATextItDoesNotOwn()
{
    const QString original = decoratedCatalog();
    TextDocument text; // what the script editor shows: the catalog is a view of it
    text.resetText(original);
    QSignalSpy contents(&text, &TextDocument::contentsChanged);
    {
        CatalogDocument doc(&text);
        QCOMPARE(doc.textDocument(), &text);
        QCOMPARE(doc.undoStack(), text.undoStack());
        QVERIFY(doc.document() == nullptr); // a plain text: no file behind it
        QVERIFY(doc.isValid());             // read from the text as it was given
        QCOMPARE(canonical(doc.catalog()), canonical(parsed(original)));
        QSignalSpy moved(&doc, &CatalogDocument::sampleMoved);
        QSignalSpy structure(&doc, &CatalogDocument::structureChanged);

        // A structured edit is a command on the text's stack and a change of its text, told to
        // the text's other views once.
        const int point = gestureIndex(doc, "point");
        QVERIFY(doc.moveSample(point, 3, {0.25f, 1}));
        QCOMPARE(text.undoStack()->count(), 1);
        QCOMPARE(contents.size(), 1);
        QCOMPARE(text.text(), withValue(original, "point_ahead_high", "position", "0.25 1"));
        QCOMPARE(moved.size(), 1);

        // Typing in the text, undo and a new text all read the catalog again.
        const auto [begin, end] = valueSpan(text.text(), "point_ahead_high", "position");
        text.replace(begin, end - begin, QStringLiteral("0.75 1"));
        QCOMPARE(moved.size(), 2);
        QCOMPARE(doc.catalog().gestures[size_t(point)].samples[3].position,
                 (std::vector<float>{0.75f, 1}));
        text.undoStack()->undo();
        text.undoStack()->undo();
        QCOMPARE(text.text(), original);
        QCOMPARE(moved.size(), 4);
        QCOMPARE(canonical(doc.catalog()), canonical(parsed(original)));
        QString fewer = original;
        const qsizetype nod =
            fewer.indexOf(QStringLiteral("<Sample animation=\"animations/nod_large"));
        QVERIFY(nod >= 0);
        fewer.remove(nod, fewer.indexOf(u'>', nod) + 1 - nod);
        text.resetText(fewer);
        QCOMPARE(structure.size(), 1);
        QCOMPARE(canonical(doc.catalog()), canonical(parsed(fewer)));
        QVERIFY(doc.moveSample(point, 0, {0.5f, 0.5f}));
        text.replace(0, 0, QStringLiteral("<!-- typed -->\n"));
        QCOMPARE(text.undoStack()->count(), 2);
    }
    // Gone, the view takes its commands with it (they would edit through it); the text stays
    // as it is and takes typing.
    QVERIFY(text.text().contains(QStringLiteral("<!-- typed -->")));
    QCOMPARE(text.undoStack()->count(), 0);
    text.replace(0, 0, QStringLiteral("x"));
    QCOMPARE(text.undoStack()->count(), 1);
    // A view that pushed nothing leaves the text's history alone.
    {
        CatalogDocument idle(&text);
    }
    QCOMPARE(text.undoStack()->count(), 1);
    text.undoStack()->undo();
    QVERIFY(text.text().startsWith(QStringLiteral("<!-- typed -->")));
}

void TestCatalogDocument::malformedTextKeepsTheLastStructure_data()
{
    QTest::addColumn<QString>("find");
    QTest::addColumn<QString>("replaceWith");
    QTest::addColumn<QString>("errorAt"); // the text at the reported line and column
    QTest::addColumn<QString>("message");
    QTest::addColumn<bool>("exactColumn"); // the XML reader says where it noticed, not more

    QTest::newRow("not well-formed") << "<Gesture name=\"nod\" type=\"culmination\">"
                                     << "<Gesture name=\"nod\" type=\"culmination\""
                                     << "<Doc>Nods"
                                     << "well-formed" << false;
    QTest::newRow("unknown element") << "<Doc>Nods"
                                     << "<Docs>Nods"
                                     << "<Docs>Nods"
                                     << "<Docs>" << true;
    QTest::newRow("outside the range") << "nod_large.anim.xml\" position=\"1\""
                                       << "nod_large.anim.xml\" position=\"3\""
                                       << "position=\"3\""
                                       << "outside" << true;
    QTest::newRow("no samples") << "<Sample animation=\"animations/think.anim.xml\"/>"
                                << ""
                                << "<Gesture name=\"think\""
                                << "no samples" << true;
}

void TestCatalogDocument::malformedTextKeepsTheLastStructure()
{
    QFETCH(QString, find);
    QFETCH(QString, replaceWith);
    QFETCH(QString, errorAt);
    QFETCH(QString, message);
    QFETCH(bool, exactColumn);
    const QString original = decoratedCatalog();
    CatalogDocument doc;
    doc.load(original, QStringLiteral("gestures.xml"));
    QVERIFY(doc.moveSample(1, 0, {0.1f, 0}));
    const anim::GestureCatalog good = doc.catalog();
    QSignalSpy validity(&doc, &CatalogDocument::validityChanged);
    QSignalSpy catalog(&doc, &CatalogDocument::catalogChanged);
    const qsizetype at = doc.text().indexOf(find);
    QVERIFY(at >= 0);
    doc.textDocument()->replace(at, find.size(), replaceWith);
    QVERIFY(!doc.isValid());
    QCOMPARE(validity.size(), 1);
    QCOMPARE(validity.at(0).at(0).toBool(), false);
    QCOMPARE(catalog.size(), 0);
    QCOMPARE(canonical(doc.catalog()), canonical(good));
    QVERIFY2(doc.error().message.contains(message), qPrintable(doc.error().toString()));
    QCOMPARE(doc.error().file, QStringLiteral("gestures.xml"));
    // The line and column point at the place at fault.
    const QString text = doc.text();
    const qsizetype expected = text.indexOf(errorAt);
    const QString before = text.left(expected);
    QCOMPARE(doc.error().line, int(before.count(u'\n')) + 1);
    const int column = int(expected - (before.lastIndexOf(u'\n') + 1)) + 1;
    if (exactColumn)
        QCOMPARE(doc.error().column, column);
    else
        QVERIFY(doc.error().column >= column);
    // Structured edits wait for the text to read again, and say where it does not.
    QVERIFY(!doc.moveSample(1, 0, {0.2f, 0}));
    QVERIFY2(doc.refusal().contains(QStringLiteral("line %1").arg(doc.error().line)),
             qPrintable(doc.refusal()));
    QCOMPARE(doc.undoStack()->count(), 2);
    doc.undoStack()->undo();
    QVERIFY(doc.isValid());
    QCOMPARE(validity.size(), 2);
    QCOMPARE(validity.at(1).at(0).toBool(), true);
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), original);
}

void TestCatalogDocument::editsThatWouldNotReadAreRefused()
{
    const QString original = decoratedCatalog();
    CatalogDocument doc;
    doc.load(original);
    const int beat = gestureIndex(doc, "beat"), think = gestureIndex(doc, "think");
    const std::vector<std::pair<const char *, std::function<bool()>>> refused = {
        {"outside the range",
         [&] {
             return doc.moveSample(beat, 0, {1.5f, 0});
         }},
        {"on another sample",
         [&] {
             return doc.moveSample(beat, 0, {1, 1});
         }},
        {"too few coordinates", [&] { return doc.moveSample(beat, 0, {0.5f}); }},
        {"not finite",
         [&] {
             return doc.moveSample(beat, 0, {float(qQNaN()), 0});
         }},
        {"no such sample",
         [&] {
             return doc.moveSample(beat, 4, {0.5f, 0.5f});
         }},
        {"no such gesture",
         [&] {
             return doc.moveSample(99, 0, {0.5f, 0.5f});
         }},
        {"added on another",
         [&] {
             return doc.addSample(beat, "x.anim.xml", {0, 0});
         }},
        {"empty animation", [&] { return doc.setSampleAnimation(beat, 0, QString()); }},
        {"last sample", [&] { return doc.removeSample(think, 0); }},
        {"second sample without adverbs", [&] { return doc.addSample(think, "x.anim.xml", {}); }},
        {"empty adverb", [&] { return doc.renameAdverb(beat, 0, QString()); }},
        {"adverb twice", [&] { return doc.renameAdverb(beat, 0, "amplitude"); }},
        {"range excludes samples", [&] { return doc.setAdverbRange(beat, 0, 0, 0.5f); }},
        {"empty range", [&] { return doc.setAdverbRange(beat, 0, 1, 1); }},
        {"default outside", [&] { return doc.setAdverbDefault(beat, 0, 2); }},
        {"no such adverb", [&] { return doc.renameAdverb(think, 0, "x"); }},
    };
    for (const auto &[name, edit] : refused) {
        QVERIFY2(!edit(), name);
        QVERIFY2(!doc.refusal().isEmpty(), name);
        QCOMPARE(doc.text(), original);
        QCOMPARE(doc.undoStack()->count(), 0);
    }
    QVERIFY(doc.refusal().contains(QStringLiteral("no adverb")));
}

void TestCatalogDocument::readsBackWithReadCatalog()
{
    // The edited file, saved beside the character's animations, reads with readCatalog (which
    // loads every animation and validates) to the catalog before, but for the edits.
    QTemporaryDir dir;
    QVERIFY(dir.isValid());
    QVERIFY(QDir().mkpath(dir.filePath(QStringLiteral("animations"))));
    const QDir animations(kCharacter + QStringLiteral("/animations"));
    for (const QString &name : animations.entryList(QDir::Files))
        QVERIFY(QFile::copy(animations.filePath(name),
                            dir.filePath(QStringLiteral("animations/") + name)));
    const QString original = decoratedCatalog();
    CatalogDocument doc;
    doc.load(original);
    QVERIFY(doc.moveSample(1, 1, {0.3f, 0.8f}));
    QVERIFY(doc.setSampleAnimation(5, 0, QStringLiteral("animations/nod_small.anim.xml")));
    QVERIFY(doc.renameAdverb(3, 0, QStringLiteral("side")));
    QVERIFY(doc.setAdverbRange(3, 0, -1, 1));
    QVERIFY(doc.addSample(4, QStringLiteral("animations/invite_small.anim.xml"), {0.5f}));
    QVERIFY(doc.removeSample(2, 0));
    const QString path = dir.filePath(QStringLiteral("gestures.xml"));
    QFile f(path);
    QVERIFY(f.open(QIODevice::WriteOnly));
    f.write(doc.text().toUtf8());
    f.close();
    anim::GestureCatalog read;
    formats::FormatErrors errors;
    QVERIFY2(formats::readCatalog(path, read, errors),
             qPrintable(errors.isEmpty() ? QString() : errors.constLast().toString()));
    anim::GestureCatalog expected = parsed(original);
    expected.gestures[1].samples[1].position = {0.3f, 0.8f};
    expected.gestures[5].samples[0].animation = "animations/nod_small.anim.xml";
    expected.gestures[3].adverbs[0].name = "side";
    expected.gestures[3].adverbs[0].min = -1;
    expected.gestures[4].samples.push_back({"animations/invite_small.anim.xml", {0.5f}, -1});
    expected.gestures[2].samples.erase(expected.gestures[2].samples.begin());
    QCOMPARE(canonical(read), canonical(expected));
    QCOMPARE(canonical(doc.catalog()), canonical(expected));
    std::set<std::string> files{expected.secondary}; // every animation is loaded once
    for (const anim::GestureDefinition &g : expected.gestures)
        for (const anim::GestureSample &sample : g.samples)
            files.insert(sample.animation);
    QCOMPARE(read.clips.size(), files.size());
}

void TestCatalogDocument::phasesAndFlags()
{
    const QString name = QStringLiteral("animations/armsFolded.anim.xml");
    const QString original = readText(kCharacter + u'/' + name);
    CatalogDocument doc;
    doc.load(decoratedCatalog());
    QCOMPARE(doc.phases(name), nullptr);
    QVERIFY(!doc.setPhaseFlags(name, 0, false, true, false));
    doc.setAnimationText(name, original);
    QVERIFY(doc.phases(name));
    QCOMPARE(doc.phases(name)->size(), size_t(5));
    QSignalSpy phases(&doc, &CatalogDocument::phasesChanged);

    // Flags: set is an attribute added after the last one, cleared is the attribute removed.
    QVERIFY2(doc.setPhaseFlags(name, 0, false, true, false), qPrintable(doc.refusal()));
    const QString prep =
        QStringLiteral("<Phase name=\"preparation\" begin=\"0\" end=\"0.349999994\"");
    QString expected = original;
    expected.insert(original.indexOf(prep) + prep.size(), QStringLiteral(" vital=\"true\""));
    QCOMPARE(doc.animationText(name), expected);
    QVERIFY(doc.isAnimationModified(name));
    QCOMPARE(doc.samplePhases(doc.catalog().find("armsFolded"), 0), doc.phases(name));
    QCOMPARE(phases.size(), 1);
    QVERIFY((*doc.phases(name))[0].vital);
    QVERIFY(doc.setPhaseFlags(name, 2, false, true, true));
    const QString hold = QStringLiteral(" end=\"2.6500001\" performing=\"true\" vital=\"true\"");
    QVERIFY(doc.animationText(name).contains(
        QStringLiteral(" end=\"2.6500001\" vital=\"true\" vitalHold=\"true\"")));
    // Times and names.
    anim::Phase fold = (*doc.phases(name))[1];
    fold.name = "fold in";
    fold.end = 1.0f;
    QVERIFY2(doc.setPhase(name, 1, fold), qPrintable(doc.refusal()));
    QVERIFY(doc.animationText(name).contains(QStringLiteral(
        "<Phase name=\"fold in\" begin=\"0.349999994\" end=\"1\" vital=\"true\"/>")));
    QCOMPARE(doc.undoStack()->count(), 3);
    // A sample move in between: one history over the gestures file and the animation.
    QVERIFY(doc.moveSample(1, 0, {0.2f, 0}));
    QVERIFY(doc.setPhaseFlags(name, 4, true, false, false));
    doc.undoStack()->undo();
    QVERIFY(!(*doc.phases(name))[4].performing);
    QVERIFY(doc.text() != decoratedCatalog());
    doc.undoStack()->undo();
    QCOMPARE(doc.text(), decoratedCatalog());
    while (doc.undoStack()->canUndo())
        doc.undoStack()->undo();
    QCOMPARE(doc.animationText(name), original);
    QVERIFY(!doc.isAnimationModified(name));
    QVERIFY(original.contains(hold));
    // Refused: a phase that ends before it begins, and no such phase.
    anim::Phase bad = (*doc.phases(name))[0];
    bad.end = -1;
    QVERIFY(!doc.setPhase(name, 0, bad));
    QVERIFY(!doc.setPhase(name, 5, bad));
    QCOMPARE(doc.animationText(name), original);
}

void TestCatalogDocument::theLiveCheckOfAGesturesFileChecksTheCatalog()
{
    // What the editor shows for an open gestures file: the catalog checks, with the files it
    // names read beside it (a file of its own), or the gestures file alone (untitled).
    QTemporaryDir dir;
    const QString folder = dir.filePath(QStringLiteral("mannequin"));
    QVERIFY(QDir().mkpath(folder + QStringLiteral("/animations")));
    QDirIterator it(kCharacter, QDir::Files, QDirIterator::Subdirectories);
    while (it.hasNext()) {
        const QString from = it.next();
        QVERIFY(QFile::copy(from, folder + u'/' + QDir(kCharacter).relativeFilePath(from)));
    }
    const QString path = folder + QStringLiteral("/gestures.xml");
    const QString clean = readText(path);
    auto codes = [](const editor::Validation &v) {
        QStringList out;
        for (const Diagnostic &d : v.result.diagnostics)
            out << QStringLiteral("%1:%2").arg(d.code).arg(d.range.start.line);
        return out;
    };
    QCOMPARE(codes(editor::LiveValidator::run(1, clean, path, nullptr)), QStringList());
    QString broken = clean;
    broken.replace(QStringLiteral("animations/beat_fast_small.anim.xml\" position=\"1 0\""),
                   QStringLiteral("animations/beat_fast_small.anim.xml\" position=\"2 0\""));
    broken.replace(QStringLiteral("animations/invite_small.anim.xml"),
                   QStringLiteral("animations/gone.anim.xml"));
    const int outside =
        int(broken.left(broken.indexOf(QStringLiteral("\"2 0\""))).count(u'\n')) + 1;
    const int gone = int(broken.left(broken.indexOf(QStringLiteral("gone.anim"))).count(u'\n')) + 1;
    QCOMPARE(codes(editor::LiveValidator::run(1, broken, path, nullptr)),
             (QStringList{QStringLiteral("catalog-sample-outside:%1").arg(outside),
                          QStringLiteral("catalog-missing-animation:%1").arg(gone)}));
    QCOMPARE(codes(editor::LiveValidator::run(1, broken, QStringLiteral("untitled.xml"), nullptr)),
             QStringList{QStringLiteral("catalog-sample-outside:%1").arg(outside)});
}

QTEST_GUILESS_MAIN(TestCatalogDocument)
#include "tst_catalogdocument.moc"
