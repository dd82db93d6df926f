// libFuzzer target: any bytes through the parser and the validator must give diagnostics
// (never a crash, a leak, a hang or undefined behaviour), and every range must lie inside
// the text; the plot graph of what was checked is well formed. Three differentials: the decoded
// text given to the parser as text (the editor's way) must give the same elements and diagnostics
// as the bytes (a file's way); and where the parser calls a file well-formed, QXmlStreamReader must
// agree, and the other way round unless the parser stopped reading on a limit of its own; and plain
// XML, read by the parser's own reader, gives the document that QXmlStreamReader's tokens give.
#include "mpml/diagnostic.h"
#include "mpml/parser.h"
#include "mpml/validator.h"
#include "plot/graph.h"

#include <QStringDecoder>
#include <QXmlStreamReader>

#include <algorithm>
#include <cstdint>
#include <cstdlib>

using namespace mpml3d;

static void checkRange(const Document &doc, const SourceRange &r, qsizetype bytes)
{
    if (!r.start.isValid()) return;
    if (r.start.offset < 0 || r.end.offset < r.start.offset || r.end.offset > bytes) std::abort();
    if (r.start.line < 1 || r.start.column < 1 || r.start.line > doc.sourceMap().lineCount())
        std::abort();
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    const QByteArray bytes(reinterpret_cast<const char *>(data), qsizetype(size));
    const auto doc = Parser().parse(bytes, QStringLiteral("fuzz.mpml3d"));
    const CheckResult checked = Validator().check(doc);
    const Diagnostics &diagnostics = checked.diagnostics;
    // The plot graph of whatever was checked: edges between nodes that exist, a broken
    // one with exactly one end, every parent before its child.
    if (checked.plot) {
        const plot::Graph g = plot::buildGraph(*checked.plot);
        const int nodes = int(g.nodes.size());
        for (int i = 0; i < nodes; ++i)
            if (g.nodes[size_t(i)].parent >= i) std::abort();
        for (const plot::GraphEdge &e : g.edges) {
            if (e.from >= nodes || e.to >= nodes || e.from < -1 || e.to < -1) std::abort();
            if (e.broken ? (e.from < 0) == (e.to < 0) : (e.from < 0 || e.to < 0)) std::abort();
        }
        if (plot::toDot(g, *checked.plot).isEmpty() || plot::toJson(g, *checked.plot).isEmpty())
            std::abort();
    }
    const qsizetype textBytes = doc->text.toUtf8().size();
    for (const Diagnostic &d : diagnostics) {
        if (d.message.isEmpty() || d.code.isEmpty()) std::abort();
        checkRange(*doc, d.range, textBytes);
        for (const RelatedInfo &r : d.related)
            checkRange(*doc, r.range, textBytes);
        if (d.fix)
            for (const TextEdit &e : d.fix->edits)
                checkRange(*doc, e.range, textBytes);
    }
    const QString text = formatDiagnosticsText(QStringLiteral("fuzz.mpml3d"), diagnostics);

    // The same text, as the editor hands it over.
    QByteArrayView body(bytes);
    if (body.startsWith("\xEF\xBB\xBF")) body = body.sliced(3);
    QStringDecoder decoder(QStringDecoder::Utf8, QStringDecoder::Flag::Stateless);
    const QString decoded = decoder(body);
    const bool utf16 = body.startsWith("\xFF\xFE") || body.startsWith("\xFE\xFF");
    if (decoder.hasError() || utf16) return 0; // refused before any reading
    const auto fromText = Parser().parseText(decoded, QStringLiteral("fuzz.mpml3d"));
    if (fromText->elements.size() != doc->elements.size() ||
        fromText->wellFormed != doc->wellFormed)
        std::abort();
    for (size_t i = 0; i < doc->elements.size(); ++i) {
        const Element &a = doc->elements[i], &b = fromText->elements[i];
        if (a.parent != b.parent || a.span != b.span || a.startTag != b.startTag ||
            a.endTag != b.endTag || a.text != b.text || a.children.size() != b.children.size() ||
            a.attributes.size() != b.attributes.size() || !a.command != !b.command)
            std::abort();
    }
    if (formatDiagnosticsText(QStringLiteral("fuzz.mpml3d"), Validator().validate(*fromText)) !=
        text)
        std::abort();

    // The well-formedness verdict, against QXmlStreamReader reading the text alone.
    QXmlStreamReader reference(decoded);
    reference.setNamespaceProcessing(true);
    reference.setEntityExpansionLimit(ParseLimits().maxEntityExpansion);
    while (!reference.atEnd())
        reference.readNext();
    const bool referenceWellFormed = !reference.hasError();
    // The parser stops on limits of its own (nesting, attributes of one tag); the reader
    // never saw the rest then.
    const bool stopped =
        std::any_of(doc->diagnostics.begin(), doc->diagnostics.end(), [](const Diagnostic &d) {
            return d.code == u"too-deep" || d.code == u"too-many-attributes" ||
                   d.code == u"too-large";
        });
    if (doc->wellFormed && !referenceWellFormed) std::abort();
    if (!doc->wellFormed && referenceWellFormed && !stopped) std::abort();

    // Plain XML is read by the parser's own reader (ParseLimits::plainXml): read through
    // QXmlStreamReader instead, the bytes give the same document.
    ParseLimits readerOnly;
    readerOnly.plainXml = false;
    const auto viaReader =
        Parser(lang::Registry::builtin(), readerOnly).parse(bytes, QStringLiteral("fuzz.mpml3d"));
    if (viaReader->elements.size() != doc->elements.size() ||
        viaReader->wellFormed != doc->wellFormed ||
        formatDiagnosticsText(QStringLiteral("fuzz.mpml3d"), viaReader->diagnostics) !=
            formatDiagnosticsText(QStringLiteral("fuzz.mpml3d"), doc->diagnostics))
        std::abort();
    for (size_t i = 0; i < doc->elements.size(); ++i) {
        const Element &a = doc->elements[i], &b = viaReader->elements[i];
        if (a.parent != b.parent || a.span != b.span || a.startTag != b.startTag ||
            a.endTag != b.endTag || a.text != b.text || a.children.size() != b.children.size() ||
            a.attributes.size() != b.attributes.size() ||
            a.textSegments.size() != b.textSegments.size() || !a.command != !b.command)
            std::abort();
    }
    return 0;
}
