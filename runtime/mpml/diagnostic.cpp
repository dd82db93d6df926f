#include "diagnostic.h"

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QStringList>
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

void OmittedDiagnostics::add(Severity severity, const SourceRange &range)
{
    if (count() == 0 || range.start.offset < first.start.offset) first = range;
    (severity == Severity::Error ? errors : severity == Severity::Warning ? warnings : notes) += 1;
}

void OmittedDiagnostics::add(const OmittedDiagnostics &other)
{
    if (other.count() == 0) return;
    if (count() == 0 || other.first.start.offset < first.start.offset) first = other.first;
    errors += other.errors;
    warnings += other.warnings;
    notes += other.notes;
}

DiagnosticCollector::DiagnosticCollector(qsizetype limit) : m_limit(std::max<qsizetype>(limit, 1))
{
}

Diagnostic &DiagnosticCollector::add(Diagnostic d)
{
    if (omits(d.range.start.offset)) {
        m_omitted.add(d.severity, d.range);
        m_scratch = std::move(d);
        return m_scratch;
    }
    if (m_kept.size() >= 2 * m_limit) cut();
    m_kept.append(std::move(d));
    return m_kept.last();
}

void DiagnosticCollector::addAll(const Diagnostics &list, const OmittedDiagnostics &omitted)
{
    const qsizetype n = list.size() - (omitted.count() > 0 && !list.isEmpty() &&
                                       list.last().code == kMoreDiagnosticsCode);
    for (qsizetype i = 0; i < n; ++i)
        add(list[i]);
    m_omitted.add(omitted);
}

void DiagnosticCollector::add(DiagnosticCollector &&other)
{
    for (Diagnostic &d : other.m_kept)
        add(std::move(d));
    m_omitted.add(other.m_omitted);
    other.m_kept.clear();
    other.m_omitted = {};
}

void DiagnosticCollector::cut()
{
    sortDiagnostics(m_kept);
    if (m_kept.size() <= m_limit) return;
    for (qsizetype i = m_limit; i < m_kept.size(); ++i)
        m_omitted.add(m_kept[i].severity, m_kept[i].range);
    m_kept.resize(m_limit);
    m_after = std::min(m_after, m_kept.last().range.start.offset);
}

Diagnostics DiagnosticCollector::take(OmittedDiagnostics *omitted)
{
    cut();
    Diagnostics out = std::move(m_kept);
    m_kept = {};
    if (m_omitted.count() > 0) {
        Diagnostic d;
        d.range = {m_omitted.first.start, m_omitted.first.start};
        d.severity = m_omitted.errors     ? Severity::Error
                     : m_omitted.warnings ? Severity::Warning
                                          : Severity::Note;
        d.code = kMoreDiagnosticsCode;
        auto counted = [](qsizetype n, const char *what) {
            return QStringLiteral("%1 %2%3").arg(n).arg(QLatin1StringView(what), n == 1 ? "" : "s");
        };
        QStringList parts;
        if (m_omitted.errors) parts << counted(m_omitted.errors, "error");
        if (m_omitted.warnings) parts << counted(m_omitted.warnings, "warning");
        if (m_omitted.notes) parts << counted(m_omitted.notes, "note");
        d.message = QStringLiteral("%1 more problem%2 from here on (%3) not shown: only the "
                                   "first %4 of a file are reported; fix these and check again")
                        .arg(m_omitted.count())
                        .arg(m_omitted.count() == 1 ? "" : "s", parts.join(QStringLiteral(", ")))
                        .arg(m_limit);
        out.append(std::move(d));
    }
    if (omitted) *omitted = m_omitted;
    m_omitted = {};
    m_after = std::numeric_limits<qsizetype>::max();
    return out;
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
