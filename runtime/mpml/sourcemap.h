#pragma once

#include <QString>
#include <QStringView>
#include <vector>

namespace mpml3d {

/// A position in a source text. Lines and columns are 1-based; the column counts
/// Unicode code points from the start of the line. `offset` is the 0-based byte offset
/// in the UTF-8 encoding of the text (what editors such as QScintilla address).
struct SourcePos
{
    int line = 0;
    int column = 0;
    qsizetype offset = -1;

    bool isValid() const { return line > 0; }
    friend bool operator==(const SourcePos &, const SourcePos &) = default;
};

/// A half-open range [start, end) in a source text.
struct SourceRange
{
    SourcePos start;
    SourcePos end;

    bool isValid() const { return start.isValid(); }
    friend bool operator==(const SourceRange &, const SourceRange &) = default;
};

/// Maps positions in a decoded text (UTF-16 code unit indices into a QString) to
/// SourcePos. Built once per text in O(n); each lookup is a binary search over lines
/// plus, for lines holding non-ASCII characters, a scan of that line.
/// Line breaks follow XML: "\n", "\r\n" and a lone "\r" each end a line.
class SourceMap
{
public:
    SourceMap() = default;
    explicit SourceMap(QStringView text);

    /// Position of UTF-16 index `index`, clamped to [0, text length].
    SourcePos pos(qsizetype index) const;
    SourceRange range(qsizetype begin, qsizetype end) const { return {pos(begin), pos(end)}; }

    /// The UTF-16 index of a 1-based line/column (clamped to the line's end), or -1.
    qsizetype indexOf(int line, int column) const;

    int lineCount() const { return int(m_lineStarts.size()); }
    bool isAscii() const { return m_ascii; }

private:
    QStringView m_text;
    std::vector<qsizetype> m_lineStarts;     // UTF-16 index of each line start
    std::vector<qsizetype> m_lineByteStarts; // byte offset of each line start (non-ASCII texts)
    bool m_ascii = true;
};

} // namespace mpml3d
