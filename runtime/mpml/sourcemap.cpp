#include "sourcemap.h"

#include <algorithm>

namespace mpml3d {

namespace {

int utf8Length(char16_t c, bool highSurrogateFollowedByLow)
{
    if (c < 0x80) return 1;
    if (c < 0x800) return 2;
    if (QChar::isHighSurrogate(c) && highSurrogateFollowedByLow)
        return 4; // the pair encodes as 4 bytes; the low surrogate then counts 0
    return 3;
}

} // namespace

SourceMap::SourceMap(QStringView text) : m_text(text)
{
    const char16_t *d = text.utf16();
    const qsizetype n = text.size();
    m_lineStarts.reserve(size_t(n / 32 + 1));
    m_lineStarts.push_back(0);
    char16_t orAll = 0;
    for (qsizetype i = 0; i < n; ++i) {
        const char16_t c = d[i];
        orAll |= c;
        if (c == u'\n') {
            m_lineStarts.push_back(i + 1);
        } else if (c == u'\r') {
            if (i + 1 < n && d[i + 1] == u'\n') continue; // "\r\n": the '\n' ends the line
            m_lineStarts.push_back(i + 1);
        }
    }
    m_ascii = orAll < 0x80;
    if (!m_ascii) {
        m_lineByteStarts.reserve(m_lineStarts.size());
        qsizetype bytes = 0;
        size_t line = 0;
        for (qsizetype i = 0; i <= n; ++i) {
            while (line < m_lineStarts.size() && m_lineStarts[line] == i) {
                m_lineByteStarts.push_back(bytes);
                ++line;
            }
            if (i == n) break;
            const char16_t c = d[i];
            if (QChar::isLowSurrogate(c) && i > 0 && QChar::isHighSurrogate(d[i - 1])) continue;
            bytes += utf8Length(c, i + 1 < n && QChar::isLowSurrogate(d[i + 1]));
        }
    }
}

SourcePos SourceMap::pos(qsizetype index) const
{
    if (m_lineStarts.empty()) return {1, 1, 0};
    index = std::clamp<qsizetype>(index, 0, m_text.size());
    auto it = std::upper_bound(m_lineStarts.begin(), m_lineStarts.end(), index);
    const size_t line = size_t(it - m_lineStarts.begin()) - 1;
    const qsizetype lineStart = m_lineStarts[line];
    if (m_ascii) return {int(line + 1), int(index - lineStart + 1), index};

    const char16_t *d = m_text.utf16();
    qsizetype bytes = m_lineByteStarts[line];
    int column = 1;
    for (qsizetype i = lineStart; i < index; ++i) {
        const char16_t c = d[i];
        if (QChar::isLowSurrogate(c) && i > lineStart && QChar::isHighSurrogate(d[i - 1])) continue;
        bytes += utf8Length(c, i + 1 < m_text.size() && QChar::isLowSurrogate(d[i + 1]));
        ++column;
    }
    return {int(line + 1), column, bytes};
}

qsizetype SourceMap::indexOf(int line, int column) const
{
    if (line < 1 || size_t(line) > m_lineStarts.size() || column < 1) return -1;
    const qsizetype start = m_lineStarts[size_t(line - 1)];
    const qsizetype lineEnd =
        size_t(line) < m_lineStarts.size() ? m_lineStarts[size_t(line)] : m_text.size();
    qsizetype i = start;
    const char16_t *d = m_text.utf16();
    for (int c = 1; c < column && i < lineEnd; ++c) {
        if (QChar::isHighSurrogate(d[i]) && i + 1 < lineEnd && QChar::isLowSurrogate(d[i + 1])) ++i;
        ++i;
    }
    return i;
}

} // namespace mpml3d
