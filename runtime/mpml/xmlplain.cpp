#include "xmlplain_p.h"

namespace mpml3d::detail {

namespace {

bool isSpace(char16_t c)
{
    return c == u' ' || c == u'\n' || c == u'\t' || c == u'\r';
}

bool isNameStart(char16_t c)
{
    return (c >= u'a' && c <= u'z') || (c >= u'A' && c <= u'Z') || c == u'_';
}

bool isNameChar(char16_t c)
{
    return isNameStart(c) || (c >= u'0' && c <= u'9') || c == u'-' || c == u'.';
}

/// Whether the code point is an XML character (the Char production).
bool isXmlChar(char32_t v)
{
    return v == 0x9 || v == 0xA || v == 0xD || (v >= 0x20 && v <= 0xD7FF) ||
           (v >= 0xE000 && v <= 0xFFFD) || (v >= 0x10000 && v <= 0x10FFFF);
}

/// The length of the XML character at s[i] in UTF-16 units (2 for a surrogate pair), or
/// 0 when there is none there.
qsizetype charLength(QStringView s, qsizetype i)
{
    const char16_t c = s[i].unicode();
    if (c >= 0x20 && c < 0xD800) return 1;
    if (c < 0x20) return c == 0x9 || c == 0xA || c == 0xD ? 1 : 0;
    if (c >= 0xE000) return c <= 0xFFFD ? 1 : 0;
    if (c < 0xDC00 && i + 1 < s.size() && s[i + 1].unicode() >= 0xDC00 &&
        s[i + 1].unicode() < 0xE000)
        return 2;
    return 0; // a lone surrogate
}

bool isWhiteCodePoint(char32_t v)
{
    return v == 0x20 || v == 0x9 || v == 0xA || v == 0xD;
}

} // namespace

bool PlainXml::accepts(QStringView text, int maxAttributes)
{
    PlainXml x(text, maxAttributes, false);
    XmlToken t;
    std::vector<QString> strings;
    while (x.next(t, strings))
        strings.clear();
    return !x.failed();
}

qsizetype PlainXml::skipSpace(qsizetype i) const
{
    while (i < m_s.size() && isSpace(m_s[i].unicode()))
        ++i;
    return i;
}

qsizetype PlainXml::name(qsizetype i) const
{
    if (i >= m_s.size() || !isNameStart(m_s[i].unicode())) return 0;
    qsizetype j = i + 1;
    while (j < m_s.size() && isNameChar(m_s[j].unicode()))
        ++j;
    return j - i;
}

qsizetype PlainXml::reference(qsizetype i, char32_t &cp) const
{
    const QStringView s = m_s.sliced(i);
    struct Entity
    {
        const char16_t *text;
        qsizetype size;
        char32_t cp;
    };
    static constexpr Entity entities[] = {{u"&lt;", 4, '<'},
                                          {u"&gt;", 4, '>'},
                                          {u"&amp;", 5, '&'},
                                          {u"&quot;", 6, '"'},
                                          {u"&apos;", 6, '\''}};
    for (const Entity &e : entities)
        if (s.startsWith(QStringView(e.text, e.size))) {
            cp = e.cp;
            return e.size;
        }
    if (s.size() < 4 || s[1] != u'#') return 0;
    qsizetype j = 2;
    const bool hex = s[j] == u'x';
    if (hex) ++j;
    const qsizetype digits = j;
    char32_t v = 0;
    for (; j < s.size(); ++j) {
        const char16_t c = s[j].unicode();
        int d = -1;
        if (c >= u'0' && c <= u'9')
            d = c - u'0';
        else if (hex && c >= u'a' && c <= u'f')
            d = c - u'a' + 10;
        else if (hex && c >= u'A' && c <= u'F')
            d = c - u'A' + 10;
        if (d < 0) break;
        v = std::min<char32_t>(v * (hex ? 16 : 10) + char32_t(d), 0x110000);
    }
    if (j == digits || j >= s.size() || s[j] != u';' || !isXmlChar(v)) return 0;
    cp = v;
    return j + 1;
}

bool PlainXml::next(XmlToken &t, std::vector<QString> &strings)
{
    if (m_failed) return false;
    t.string = -1;
    t.strings = 0;
    t.whitespace = false;
    t.cdata = false;
    if (m_pendingEnd) { // <empty/>: its end comes at the same offset
        m_pendingEnd = false;
        t.type = QXmlStreamReader::EndElement;
        t.end = int32_t(m_i);
        m_open.pop_back();
        if (m_open.empty()) m_phase = Phase::Epilog;
        return true;
    }
    switch (m_phase) {
    case Phase::Start:
        return declaration(t, strings);
    case Phase::Prolog:
    case Phase::Epilog: {
        const qsizetype i = skipSpace(m_i);
        if (i >= m_s.size()) {
            if (m_phase == Phase::Prolog) return fail(); // no element
            m_i = i;
            m_phase = Phase::Done;
            t.type = QXmlStreamReader::EndDocument;
            t.end = int32_t(i);
            return true;
        }
        if (m_s[i] != u'<') return fail();
        m_i = i;
        if (m_s.sliced(i).startsWith(u"<!--")) return comment(t);
        if (m_phase == Phase::Prolog && i + 1 < m_s.size() && isNameStart(m_s[i + 1].unicode()))
            return startTag(t);
        return fail();
    }
    case Phase::Content:
        if (m_i >= m_s.size()) return fail(); // the text ends inside an element
        return m_s[m_i] == u'<' ? markup(t) : characters(t, strings);
    case Phase::Done:
        return false;
    }
    return false;
}

bool PlainXml::declaration(XmlToken &t, std::vector<QString> &strings)
{
    m_phase = Phase::Prolog;
    t.type = QXmlStreamReader::StartDocument;
    t.string = int32_t(strings.size());
    if (!m_s.startsWith(u"<?xml")) {
        t.end = 0;
        strings.emplace_back();
        return true;
    }
    const qsizetype n = m_s.size();
    qsizetype i = 5;
    // A pseudo-attribute after white space: `name = 'value'`; its value, or a null view.
    auto pseudo = [&](QStringView key) -> QStringView {
        const qsizetype at = skipSpace(i);
        if (at == i || !m_s.sliced(at).startsWith(key)) return {};
        qsizetype j = skipSpace(at + key.size());
        if (j >= n || m_s[j] != u'=') return {};
        j = skipSpace(j + 1);
        if (j >= n || (m_s[j] != u'"' && m_s[j] != u'\'')) return {};
        const qsizetype close = m_s.indexOf(m_s[j], j + 1);
        if (close < 0) return {};
        i = close + 1;
        return m_s.sliced(j + 1, close - j - 1);
    };
    if (pseudo(u"version") != u"1.0") return fail();
    QString encoding;
    if (const QStringView e = pseudo(u"encoding"); !e.isNull()) {
        if (e.compare(u"UTF-8", Qt::CaseInsensitive) != 0 &&
            e.compare(u"UTF8", Qt::CaseInsensitive) != 0)
            return fail();
        encoding = e.toString();
    }
    if (const QStringView s = pseudo(u"standalone"); !s.isNull() && s != u"yes" && s != u"no")
        return fail();
    i = skipSpace(i);
    if (!m_s.sliced(i).startsWith(u"?>")) return fail();
    m_i = i + 2;
    t.end = int32_t(m_i);
    strings.push_back(std::move(encoding));
    return true;
}

bool PlainXml::markup(XmlToken &t)
{
    const qsizetype n = m_s.size();
    if (m_i + 1 >= n) return fail();
    const char16_t c = m_s[m_i + 1].unicode();
    if (c == u'/') return endTag(t);
    if (c == u'!') return m_s.sliced(m_i).startsWith(u"<!--") ? comment(t) : fail();
    return startTag(t); // fails on '?' and other characters, as on anything but a name
}

bool PlainXml::comment(XmlToken &t)
{
    const qsizetype n = m_s.size();
    qsizetype i = m_i + 4;
    for (;;) {
        if (i + 1 >= n) return fail();
        if (m_s[i] == u'-' && m_s[i + 1] == u'-') {
            if (i + 2 < n && m_s[i + 2] == u'>') break;
            return fail(); // "--" inside a comment
        }
        const qsizetype length = charLength(m_s, i);
        if (!length) return fail();
        i += length;
    }
    m_i = i + 3;
    t.type = QXmlStreamReader::Comment;
    t.end = int32_t(m_i);
    return true;
}

bool PlainXml::startTag(XmlToken &t)
{
    const qsizetype n = m_s.size();
    qsizetype i = m_i + 1;
    const qsizetype length = name(i);
    if (!length) return fail();
    const QStringView element = m_s.sliced(i, length);
    i += length;
    m_names.clear();
    bool empty = false;
    for (;;) {
        const qsizetype at = skipSpace(i);
        if (at >= n) return fail();
        const char16_t c = m_s[at].unicode();
        if (c == u'>') {
            i = at + 1;
            break;
        }
        if (c == u'/') {
            if (at + 1 >= n || m_s[at + 1] != u'>') return fail();
            i = at + 2;
            empty = true;
            break;
        }
        if (at == i) return fail(); // no white space before the attribute
        i = at;
        const qsizetype attributeLength = name(i);
        if (!attributeLength) return fail();
        const QStringView attribute = m_s.sliced(i, attributeLength);
        if (attribute.startsWith(u"xmlns")) return fail(); // a namespace declaration
        i = skipSpace(i + attributeLength);
        if (i >= n || m_s[i] != u'=') return fail();
        i = skipSpace(i + 1);
        if (i >= n || (m_s[i] != u'"' && m_s[i] != u'\'')) return fail();
        const char16_t quote = m_s[i].unicode();
        ++i;
        for (;;) {
            if (i >= n) return fail();
            const char16_t v = m_s[i].unicode();
            if (v == quote) break;
            if (v == u'<') return fail();
            if (v == u'&') {
                char32_t cp = 0;
                const qsizetype r = reference(i, cp);
                if (!r) return fail();
                i += r;
                continue;
            }
            const qsizetype cl = charLength(m_s, i);
            if (!cl) return fail();
            i += cl;
        }
        ++i;
        for (QStringView other : m_names)
            if (other == attribute) return fail(); // a repeated attribute
        if (qsizetype(m_names.size()) >= m_maxAttributes) return fail();
        m_names.push_back(attribute);
    }
    m_open.push_back(element);
    m_i = i;
    m_pendingEnd = empty;
    m_phase = Phase::Content;
    t.type = QXmlStreamReader::StartElement;
    t.end = int32_t(i);
    t.nameSize = int32_t(length);
    return true;
}

bool PlainXml::endTag(XmlToken &t)
{
    qsizetype i = m_i + 2;
    const qsizetype length = name(i);
    if (!length || m_open.empty() || m_s.sliced(i, length) != m_open.back()) return fail();
    i = skipSpace(i + length);
    if (i >= m_s.size() || m_s[i] != u'>') return fail();
    m_i = i + 1;
    m_open.pop_back();
    if (m_open.empty()) m_phase = Phase::Epilog;
    t.type = QXmlStreamReader::EndElement;
    t.end = int32_t(m_i);
    return true;
}

bool PlainXml::characters(XmlToken &t, std::vector<QString> &strings)
{
    const qsizetype begin = m_i, n = m_s.size();
    qsizetype i = begin;
    // `white`: only white space outside references; `whiteReferences`: every reference
    // stands for white space.
    bool plain = true, white = true, references = false, whiteReferences = true;
    while (i < n) {
        const char16_t c = m_s[i].unicode();
        if (c > 0x20 && c < 0xD800 && c != u'&' && c != u'<' && c != u']') {
            white = false;
            ++i;
            continue;
        }
        if (c == u'<') break;
        if (c == u' ' || c == u'\n' || c == u'\t') {
            ++i;
            continue;
        }
        if (c == u'\r') {
            plain = false;
            ++i;
            continue;
        }
        if (c == u'&') {
            char32_t cp = 0;
            const qsizetype r = reference(i, cp);
            if (!r) return fail();
            plain = false;
            references = true;
            whiteReferences = whiteReferences && isWhiteCodePoint(cp);
            i += r;
            continue;
        }
        if (c == u']') {
            if (i + 2 < n && m_s[i + 1] == u']' && m_s[i + 2] == u'>') return fail();
            white = false;
            ++i;
            continue;
        }
        const qsizetype length = charLength(m_s, i);
        if (!length) return fail();
        white = false;
        i += length;
    }
    if (i >= n) return fail(); // the text ends inside an element
    // Whether the reader calls text with references white space is left to it.
    if (references && white && whiteReferences) return fail();
    t.type = QXmlStreamReader::Characters;
    t.end = int32_t(i + 1); // the reader has consumed the '<' that ends the text
    t.whitespace = white && !references;
    t.textSize = int32_t(i - begin);
    if (!plain && m_decode) {
        const QStringView raw = m_s.sliced(begin, i - begin);
        // The references as read above (forEachDecoded() leaves the longest ones alone).
        QString decoded(raw.size(), Qt::Uninitialized); // decoding never lengthens it
        QChar *out = decoded.data();
        qsizetype size = 0;
        for (qsizetype k = begin; k < i;) {
            const QChar ch = m_s[k];
            if (ch == u'&') {
                char32_t cp = 0;
                k += reference(k, cp);
                if (QChar::requiresSurrogates(cp)) {
                    out[size++] = QChar(QChar::highSurrogate(cp));
                    out[size++] = QChar(QChar::lowSurrogate(cp));
                } else {
                    out[size++] = QChar(cp);
                }
            } else if (ch == u'\r') {
                out[size++] = QChar(u'\n');
                k += k + 1 < i && m_s[k + 1] == u'\n' ? 2 : 1;
            } else {
                out[size++] = ch;
                ++k;
            }
        }
        decoded.truncate(size);
        t.textSize = int32_t(size);
        if (size != raw.size()) {
            t.string = int32_t(strings.size());
            strings.push_back(std::move(decoded));
        }
    }
    m_i = i;
    return true;
}

} // namespace mpml3d::detail
