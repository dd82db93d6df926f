#include "diagnostic.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <algorithm>

namespace mpml3d {

QString severityName(Severity s)
{
    switch (s) {
    case Severity::Error:
        return QStringLiteral("error");
    case Severity::Warning:
        return QStringLiteral("warning");
    case Severity::Note:
        return QStringLiteral("note");
    }
    return {};
}

bool hasErrors(const Diagnostics &diagnostics)
{
    return std::any_of(diagnostics.begin(), diagnostics.end(),
                       [](const Diagnostic &d) { return d.severity == Severity::Error; });
}

void sortDiagnostics(Diagnostics &diagnostics)
{
    std::stable_sort(diagnostics.begin(), diagnostics.end(),
                     [](const Diagnostic &a, const Diagnostic &b) {
                         if (a.range.start.offset != b.range.start.offset)
                             return a.range.start.offset < b.range.start.offset;
                         if (a.severity != b.severity) return a.severity < b.severity;
                         return a.code < b.code;
                     });
}

static QString location(const QString &file, const SourcePos &p)
{
    return QStringLiteral("%1:%2:%3").arg(file).arg(p.line).arg(p.column);
}

QString formatDiagnosticsText(const QString &fileName, const Diagnostics &diagnostics)
{
    QString out;
    for (const Diagnostic &d : diagnostics) {
        out += QStringLiteral("%1: %2: %3 [%4]\n")
                   .arg(location(fileName, d.range.start), severityName(d.severity), d.message,
                        d.code);
        for (const RelatedInfo &r : d.related)
            out +=
                QStringLiteral("%1: note: %2\n").arg(location(fileName, r.range.start), r.message);
        if (d.fix)
            out += QStringLiteral("%1: note: fix: %2\n")
                       .arg(location(fileName, d.range.start), d.fix->title);
    }
    return out;
}

static QJsonObject posJson(const SourcePos &p)
{
    return {{"line", p.line}, {"column", p.column}, {"offset", double(p.offset)}};
}

static QJsonObject rangeJson(const SourceRange &r)
{
    return {{"start", posJson(r.start)}, {"end", posJson(r.end)}};
}

QByteArray formatDiagnosticsJson(const QString &fileName, const Diagnostics &diagnostics)
{
    QJsonArray all;
    for (const Diagnostic &d : diagnostics) {
        QJsonObject o{{"file", fileName},
                      {"range", rangeJson(d.range)},
                      {"severity", severityName(d.severity)},
                      {"code", d.code},
                      {"message", d.message}};
        if (!d.related.isEmpty()) {
            QJsonArray rel;
            for (const RelatedInfo &r : d.related)
                rel.append(QJsonObject{{"range", rangeJson(r.range)}, {"message", r.message}});
            o.insert("related", rel);
        }
        if (d.fix) {
            QJsonArray edits;
            for (const TextEdit &e : d.fix->edits)
                edits.append(QJsonObject{{"range", rangeJson(e.range)}, {"newText", e.newText}});
            o.insert("fix", QJsonObject{{"title", d.fix->title}, {"edits", edits}});
        }
        all.append(o);
    }
    return QJsonDocument(all).toJson(QJsonDocument::Indented);
}

} // namespace mpml3d
