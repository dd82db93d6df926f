// libFuzzer target: any bytes through the parser and the validator must give diagnostics
// (never a crash, a leak, a hang or undefined behaviour), and every range must lie inside
// the text. Read in two parts (cut at a tag, one part per core), the bytes must give the
// same elements and the same diagnostics as read in one piece.
#include "mpml/diagnostic.h"
#include "mpml/parser.h"
#include "mpml/validator.h"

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
    const Diagnostics diagnostics = Validator().validate(*doc);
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

    ParseLimits limits;
    limits.splitThreshold = 0;
    limits.splitAt = double(size % 7 + 1) / 8; // cuts from an eighth to seven eighths in
    const auto cut =
        Parser(lang::Registry::builtin(), limits).parse(bytes, QStringLiteral("fuzz.mpml3d"));
    if (cut->elements.size() != doc->elements.size() || cut->wellFormed != doc->wellFormed)
        std::abort();
    for (size_t i = 0; i < doc->elements.size(); ++i) {
        const Element &a = doc->elements[i], &b = cut->elements[i];
        if (a.parent != b.parent || a.span != b.span || a.startTag != b.startTag ||
            a.endTag != b.endTag || a.text != b.text || a.children.size() != b.children.size() ||
            a.attributes.size() != b.attributes.size() || !a.command != !b.command)
            std::abort();
    }
    if (formatDiagnosticsText(QStringLiteral("fuzz.mpml3d"), Validator().validate(*cut)) != text)
        std::abort();
    return 0;
}
