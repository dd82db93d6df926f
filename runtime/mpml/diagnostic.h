#pragma once

#include "sourcemap.h"

#include <QList>
#include <QString>
#include <limits>
#include <optional>

namespace mpml3d {

enum class Severity { Error, Warning, Note };

/// Replace the text in `range` by `newText`.
struct TextEdit
{
    SourceRange range;
    QString newText;
};

/// A fix an editor can apply in one click.
struct Fix
{
    QString title;
    QList<TextEdit> edits;
};

/// A second place that explains a diagnostic ("first defined here").
struct RelatedInfo
{
    SourceRange range;
    QString message;
};

/// A diagnostic is a plain value: the problems pane, the editor's squiggles, the
/// command line and the tests all consume the same data.
struct Diagnostic
{
    SourceRange range;
    Severity severity = Severity::Error;
    QString code;    ///< stable identifier, e.g. "unknown-element"
    QString message; ///< what is wrong and, where possible, how to fix it
    QList<RelatedInfo> related;
    std::optional<Fix> fix;
};

using Diagnostics = QList<Diagnostic>;

QString severityName(Severity s);
bool hasErrors(const Diagnostics &diagnostics);

/// Sorts by position, then severity, then code (stable for equal keys).
void sortDiagnostics(Diagnostics &diagnostics);

/// How many diagnostics one file reports at most (ParseLimits, ValidatorOptions): a broken
/// or generated file can hold millions of problems, and the first thousand say what is wrong.
inline constexpr qsizetype kDiagnosticLimit = 1000;

/// The code of the diagnostic that ends a list held to a limit and says how many were left out.
inline constexpr QLatin1StringView kMoreDiagnosticsCode{"more-diagnostics"};

/// The diagnostics left out of a list held to a limit (DiagnosticCollector): how many of
/// each severity, and where the earliest of them is.
struct OmittedDiagnostics
{
    qsizetype errors = 0, warnings = 0, notes = 0;
    SourceRange first; ///< of the earliest one left out (by position)

    qsizetype count() const { return errors + warnings + notes; }
    qsizetype count(Severity s) const
    {
        return s == Severity::Error ? errors : s == Severity::Warning ? warnings : notes;
    }
    void add(Severity severity, const SourceRange &range);
    void add(const OmittedDiagnostics &other);
};

/// Collects the diagnostics of one file and keeps at most `limit` of them: the first in
/// sortDiagnostics() order. The others are only counted, as they come, so that memory stays
/// bounded however many problems a file has (the kept ones are at most twice the limit
/// before they are cut back).
class DiagnosticCollector
{
public:
    explicit DiagnosticCollector(qsizetype limit = kDiagnosticLimit);

    /// Whether a diagnostic that starts at `offset` would be left out: its caller may count
    /// it with omit() rather than build it.
    bool omits(qsizetype offset) const { return offset > m_after; }
    void omit(Severity severity, const SourceRange &range) { m_omitted.add(severity, range); }

    /// Adds `d` and returns it for the caller to complete (related places, a fix); valid
    /// until the next call. When `d` is left out, what is returned is a scratch copy.
    Diagnostic &add(Diagnostic d);
    /// Adds a finished list (Document::diagnostics and its `omitted`), without the
    /// diagnostic that ends it when some were left out.
    void addAll(const Diagnostics &list, const OmittedDiagnostics &omitted);
    /// Takes over what another collector (of another part of the same file) holds.
    void add(DiagnosticCollector &&other);

    /// The kept diagnostics, sorted; when some were left out, followed by one diagnostic
    /// (kMoreDiagnosticsCode, as severe as the worst left out) that says how many.
    /// `omitted`, when given, receives their counts. Leaves the collector empty.
    Diagnostics take(OmittedDiagnostics *omitted = nullptr);
    /// How many diagnostics it holds now (at most twice the limit).
    qsizetype held() const { return m_kept.size(); }

private:
    void cut();

    Diagnostics m_kept;
    OmittedDiagnostics m_omitted;
    qsizetype m_limit;
    /// Once the kept ones were cut back to the limit: the position of the last of them
    /// (anything starting after it is left out).
    qsizetype m_after = std::numeric_limits<qsizetype>::max();
    Diagnostic m_scratch;
};

/// "FILE:LINE:COL: error: message [code]", one line per diagnostic, followed by
/// "FILE:LINE:COL: note: ..." lines for related information.
QString formatDiagnosticsText(const QString &fileName, const Diagnostics &diagnostics);

/// The same as a JSON array of objects (file, range, severity, code, message, related, fix).
QByteArray formatDiagnosticsJson(const QString &fileName, const Diagnostics &diagnostics);

} // namespace mpml3d
