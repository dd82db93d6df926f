#pragma once

#include "sourcemap.h"

#include <QList>
#include <QString>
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

/// "FILE:LINE:COL: error: message [code]", one line per diagnostic, followed by
/// "FILE:LINE:COL: note: ..." lines for related information.
QString formatDiagnosticsText(const QString &fileName, const Diagnostics &diagnostics);

/// The same as a JSON array of objects (file, range, severity, code, message, related, fix).
QByteArray formatDiagnosticsJson(const QString &fileName, const Diagnostics &diagnostics);

} // namespace mpml3d
