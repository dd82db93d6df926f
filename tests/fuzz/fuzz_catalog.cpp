// libFuzzer target: random sequences of edits on a CatalogDocument holding the shipped
// gestures file and one animation: structured edits (moves and drags, animations, added and
// removed samples, adverbs, phases and flags), text edits of random markup at random places,
// undo and redo. After every step the structured view is the catalog the text reads as (or
// the text does not read and the error has a place), a refused edit changes nothing, an
// accepted one leaves text that reads; undoing everything gives the original texts byte for
// byte and redoing up to where it was the final ones. The catalog checks run on every text
// (each issue placed, coded). Never a crash, a leak or undefined behaviour.
#include "documents/catalogdocument.h"

#include "formats/catalogcheck.h"
#include "formats/nativeformats.h"

#include <QFile>

#include <cstdint>
#include <cstdio>
#include <cstdlib>

using namespace mpml3d;
using mpml3d::studio::CatalogDocument;

namespace {

QString readText(const char *path)
{
    QFile f(QString::fromUtf8(path));
    if (!f.open(QIODevice::ReadOnly)) std::abort();
    return QString::fromUtf8(f.readAll());
}

const QString kAnimation = QStringLiteral("animations/armsFolded.anim.xml");

const QString &catalogText()
{
    static const QString text =
        readText(MPML3D_SOURCE_DIR "/resources/characters/mannequin/gestures.xml");
    return text;
}

const QString &animationText()
{
    static const QString text =
        readText(MPML3D_SOURCE_DIR "/resources/characters/mannequin/animations/"
                                   "armsFolded.anim.xml");
    return text;
}

struct Input
{
    const uint8_t *data;
    size_t size, at = 0;
    bool more() const { return at < size; }
    unsigned next() { return at < size ? data[at++] : 0u; }
    /// Mostly inside [min, max], sometimes a little outside.
    float in(float min, float max) { return min + (float(next()) - 16.f) / 223.f * (max - min); }
};

/// Aborts (the fuzzer keeps the input) with the invariant that failed.
#define REQUIRE(condition)                                                                         \
    do {                                                                                           \
        if (!(condition)) {                                                                        \
            std::fprintf(stderr, "fuzz_catalog.cpp:%d: %s does not hold\n", __LINE__, #condition); \
            std::abort();                                                                          \
        }                                                                                          \
    } while (false)

/// The catalog checks of the document's texts (the animation held, every other file
/// missing): each issue has a place, a message and a catalog code, and a text that reads as a
/// catalog is checked in full (never refused as unreadable).
void checkChecks(const CatalogDocument &doc, bool reads)
{
    const formats::CatalogFileReader files = [&doc](const QString &name, QByteArray &bytes,
                                                    QString *why, bool *missing) {
        *missing = name != kAnimation;
        if (*missing) {
            *why = QStringLiteral("does not exist");
            return false;
        }
        bytes = doc.animationText(kAnimation).toUtf8();
        return true;
    };
    const formats::CatalogIssues issues =
        formats::checkCatalog(doc.text().toUtf8(), doc.fileName(), files);
    for (const formats::CatalogIssue &issue : issues) {
        REQUIRE(issue.at.line > 0 && issue.at.column >= 0 && !issue.at.message.isEmpty());
        REQUIRE(issue.code.startsWith(QLatin1StringView("catalog-")));
        // A text that does not read is that one error, alone.
        if (issue.code == QLatin1StringView("catalog-format"))
            REQUIRE(!reads && issues.size() == 1);
    }
}

void checkInSync(const CatalogDocument &doc)
{
    anim::GestureCatalog read;
    formats::FormatErrors errors;
    const bool reads = formats::parseCatalog(doc.text().toUtf8(), doc.fileName(), read, errors);
    REQUIRE(reads == doc.isValid());
    checkChecks(doc, reads);
    if (reads)
        REQUIRE(formats::serializeCatalog(read) == formats::serializeCatalog(doc.catalog()));
    else
        REQUIRE(doc.error().line > 0 && !doc.error().message.isEmpty());
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    Input in{data, size};
    CatalogDocument doc;
    doc.load(catalogText(), QStringLiteral("gestures.xml"));
    doc.setAnimationText(kAnimation, animationText());
    static const char *const names[] = {
        "a.anim.xml", "x&y\"'<.anim.xml", "speed", "amplitude", "", " ", "\t\n", "gr\u00fc\u00dfe"};
    static const QString markup = QStringLiteral("<>/=\"' &;#a1.\n-Sample position");
    for (int step = 0; in.more() && step < 64; ++step) {
        const anim::GestureCatalog &c = doc.catalog();
        const int g = c.gestures.empty() ? 0 : int(in.next() % c.gestures.size());
        const anim::GestureDefinition *gesture =
            c.gestures.empty() ? nullptr : &c.gestures[size_t(g)];
        const int s = gesture ? int(in.next() % (gesture->samples.size() + 1)) : 0;
        const int a = gesture ? int(in.next() % (gesture->adverbs.size() + 1)) : 0;
        const QString name = QString::fromUtf8(names[in.next() % std::size(names)]);
        std::vector<float> position;
        if (gesture)
            for (const anim::AdverbDimension &d : gesture->adverbs)
                position.push_back(in.in(d.min, d.max));
        const QString before = doc.text();
        const QString animationBefore = doc.animationText(kAnimation);
        bool structured = true, accepted = false;
        switch (in.next() % 12) {
        case 0:
        case 1:
            accepted = doc.moveSample(g, s, position, in.next() % 4 == 0);
            break;
        case 2:
            accepted = doc.setSampleAnimation(g, s, name);
            break;
        case 3:
            accepted = doc.addSample(g, name, position);
            break;
        case 4:
            accepted = doc.removeSample(g, s);
            break;
        case 5:
            accepted = doc.renameAdverb(g, a, name);
            break;
        case 6:
            accepted = doc.setAdverbRange(g, a, in.in(-1, 1), in.in(0, 2));
            break;
        case 7:
            accepted = doc.setAdverbDefault(g, a, in.in(0, 1));
            break;
        case 8: {
            const unsigned flags = in.next();
            accepted =
                doc.setPhaseFlags(kAnimation, int(in.next() % 6), flags & 1, flags & 2, flags & 4);
            break;
        }
        case 9: {
            structured = false;
            const qsizetype at = qsizetype((in.next() << 8 | in.next()) % (before.size() + 1));
            const qsizetype removed = qsizetype(in.next() % 8);
            QString inserted;
            for (unsigned n = in.next() % 6; n > 0; --n)
                inserted += markup[qsizetype(in.next() % markup.size())];
            doc.textDocument()->replace(at, std::min(removed, before.size() - at), inserted);
            break;
        }
        case 10:
            structured = false;
            doc.undoStack()->undo();
            break;
        default:
            structured = false;
            doc.undoStack()->redo();
            break;
        }
        if (structured && !accepted) {
            REQUIRE(doc.text() == before && doc.animationText(kAnimation) == animationBefore);
            REQUIRE(!doc.refusal().isEmpty());
        }
        if (structured && accepted) REQUIRE(doc.isValid());
        checkInSync(doc);
    }
    const QString final = doc.text(), finalAnimation = doc.animationText(kAnimation);
    const int finalIndex = doc.undoStack()->index();
    while (doc.undoStack()->canUndo())
        doc.undoStack()->undo();
    REQUIRE(doc.text() == catalogText() && doc.animationText(kAnimation) == animationText());
    checkInSync(doc);
    while (doc.undoStack()->index() < finalIndex)
        doc.undoStack()->redo();
    REQUIRE(doc.text() == final && doc.animationText(kAnimation) == finalAnimation);
    checkInSync(doc);
    return 0;
}
