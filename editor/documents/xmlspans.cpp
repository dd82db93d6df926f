#include "xmlspans.h"

#include <QXmlStreamReader>

#include <cmath>

namespace mpml3d::studio {

const XmlAttributeSpan *XmlElementSpan::attribute(QStringView attributeName) const
{
    for (const XmlAttributeSpan &a : attributes)
        if (a.name == attributeName) return &a;
    return nullptr;
}

std::vector<int> XmlSpans::children(int element, QStringView childName) const
{
    std::vector<int> out;
    if (element < 0 || element >= int(elements.size())) return out;
    for (int c : elements[size_t(element)].children)
        if (elements[size_t(c)].name == childName) out.push_back(c);
    return out;
}

namespace {

bool isSpace(QChar c)
{
    return c == u' ' || c == u'\t' || c == u'\n' || c == u'\r';
}

/// Lexes the start tag that opens at `lt` (well-formed, as the reader has checked).
bool lexStartTag(const QString &text, qsizetype lt, XmlElementSpan &e)
{
    const qsizetype n = text.size();
    qsizetype i = lt + 1;
    while (i < n && !isSpace(text[i]) && text[i] != u'/' && text[i] != u'>')
        ++i;
    e.begin = lt;
    e.name = text.mid(lt + 1, i - lt - 1);
    e.attributesEnd = i;
    for (;;) {
        const qsizetype before = i;
        while (i < n && isSpace(text[i]))
            ++i;
        if (i >= n) return false;
        if (text[i] == u'>') {
            e.tagEnd = i + 1;
            return true;
        }
        if (text[i] == u'/') {
            if (i + 1 >= n || text[i + 1] != u'>') return false;
            e.empty = true;
            e.tagEnd = i + 2;
            return true;
        }
        XmlAttributeSpan a;
        a.begin = before;
        const qsizetype nameBegin = i;
        while (i < n && !isSpace(text[i]) && text[i] != u'=')
            ++i;
        a.name = text.mid(nameBegin, i - nameBegin);
        while (i < n && isSpace(text[i]))
            ++i;
        if (i >= n || text[i] != u'=') return false;
        ++i;
        while (i < n && isSpace(text[i]))
            ++i;
        if (i >= n || (text[i] != u'"' && text[i] != u'\'')) return false;
        a.quote = text[i];
        a.valueBegin = ++i;
        const qsizetype close = text.indexOf(a.quote, i);
        if (close < 0) return false;
        a.valueEnd = close;
        a.end = i = close + 1;
        e.attributesEnd = a.end;
        e.attributes.push_back(std::move(a));
    }
}

} // namespace

bool scanXml(const QString &text, XmlSpans &out)
{
    out = {};
    QXmlStreamReader reader(text);
    std::vector<int> open;
    while (!reader.atEnd()) {
        const QXmlStreamReader::TokenType t = reader.readNext();
        if (reader.hasError()) break;
        if (t == QXmlStreamReader::StartElement) {
            const qsizetype end = qsizetype(reader.characterOffset());
            // '<' cannot occur raw inside a start tag, so the last one before its end opens it.
            const qsizetype lt = text.lastIndexOf(u'<', std::max<qsizetype>(end - 1, 0));
            XmlElementSpan e;
            if (lt < 0 || !lexStartTag(text, lt, e)) break;
            e.parent = open.empty() ? -1 : open.back();
            const int index = int(out.elements.size());
            if (e.parent >= 0) out.elements[size_t(e.parent)].children.push_back(index);
            if (e.empty) e.end = e.tagEnd;
            out.elements.push_back(std::move(e));
            open.push_back(index);
        } else if (t == QXmlStreamReader::EndElement) {
            if (open.empty()) break;
            XmlElementSpan &e = out.elements[size_t(open.back())];
            open.pop_back();
            if (!e.empty) e.end = qsizetype(reader.characterOffset());
        }
    }
    if (reader.hasError() || !open.empty() || out.elements.empty()) {
        out = {};
        return false;
    }
    return true;
}

QString escapeAttribute(const QString &value, QChar quote)
{
    QString out;
    out.reserve(value.size());
    for (QChar c : value) {
        switch (c.unicode()) {
        case u'&':
            out += QLatin1String("&amp;");
            break;
        case u'<':
            out += QLatin1String("&lt;");
            break;
        case u'\t':
            out += QLatin1String("&#9;");
            break;
        case u'\n':
            out += QLatin1String("&#10;");
            break;
        case u'\r':
            out += QLatin1String("&#13;");
            break;
        case u'"':
            out += quote == u'"' ? QLatin1String("&quot;") : QLatin1String("\"");
            break;
        case u'\'':
            out += quote == u'\'' ? QLatin1String("&apos;") : QLatin1String("'");
            break;
        default:
            out += c;
        }
    }
    return out;
}

QString formatNumber(float v)
{
    if (v == 0 && std::signbit(v)) return QStringLiteral("-0");
    for (int precision = 1; precision < 9; ++precision) {
        const QString s = QString::number(double(v), 'g', precision);
        if (s.toFloat() == v) return s;
    }
    return QString::number(double(v), 'g', 9);
}

qsizetype lineStart(const QString &text, qsizetype position, bool *onlyIndent)
{
    qsizetype i = position;
    while (i > 0 && text[i - 1] != u'\n' && text[i - 1] != u'\r')
        --i;
    if (onlyIndent) {
        *onlyIndent = true;
        for (qsizetype j = i; j < position; ++j)
            if (text[j] != u' ' && text[j] != u'\t') *onlyIndent = false;
    }
    return i;
}

} // namespace mpml3d::studio
