#include "catalogdiagnostics.h"

namespace mpml3d {

namespace {

/// The word at `line`, `column` of the document (an element or attribute name, a value):
/// what the diagnostic underlines.
SourceRange wordAt(const Document &doc, int line, int column)
{
    const SourceMap &map = doc.sourceMap();
    qsizetype at = line > 0 ? map.indexOf(line, std::max(1, column)) : 0;
    at = std::clamp<qsizetype>(at, 0, doc.text.size());
    qsizetype end = at;
    if (end < doc.text.size() && doc.text[end] == u'<') ++end;
    while (end < doc.text.size()) {
        const QChar c = doc.text[end];
        if (c.isSpace() || c == u'"' || c == u'\'' || c == u'>' || c == u'/' || c == u'=') break;
        ++end;
    }
    if (end == at && end < doc.text.size()) ++end;
    return map.range(at, end);
}

} // namespace

CatalogCheck checkCatalogText(const QString &text, const QString &fileName,
                              const formats::CatalogFileReader &read)
{
    auto doc = std::make_shared<Document>();
    doc->fileName = fileName;
    doc->text = text;
    CatalogCheck out;
    const formats::CatalogIssues issues = formats::checkCatalog(text.toUtf8(), fileName, read);
    DiagnosticCollector kept; // at most kDiagnosticLimit, as for a script
    for (const formats::CatalogIssue &issue : issues) {
        Diagnostic d;
        d.severity = issue.severity == formats::CatalogIssue::Severity::Warning ? Severity::Warning
                                                                                : Severity::Error;
        d.code = issue.code;
        d.message = issue.at.message;
        d.range = wordAt(*doc, issue.at.line, issue.at.column);
        for (const formats::FormatError &r : issue.related)
            if (r.file == fileName && r.line > 0)
                d.related.append({wordAt(*doc, r.line, r.column), r.message});
        kept.add(std::move(d));
    }
    out.diagnostics = kept.take(&out.omitted);
    out.document = std::move(doc);
    return out;
}

} // namespace mpml3d
