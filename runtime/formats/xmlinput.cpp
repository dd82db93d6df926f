#include "xmlinput_p.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>

namespace mpml3d::formats::detail {

XmlInput::XmlInput(const QByteArray &xml, const QString &fileName, FormatErrors &errors)
    : m_bytes(xml), m_fileName(fileName), m_errors(errors)
{
    collapseNumberRuns();
    m_reader.addData(m_runs.empty() ? text() : m_readerText);
    m_reader.setNamespaceProcessing(false);
}

const QString &XmlInput::text() const
{
    if (!m_haveText) {
        m_text = QString::fromUtf8(m_bytes);
        if (m_text.startsWith(QChar(0xFEFF))) m_text[0] = u' '; // keep offsets, drop the BOM
        m_haveText = true;
    }
    return m_text;
}

namespace {

/// Byte classes for the scan of collapseNumberRuns.
enum : std::uint8_t { kNumber = 1, kSpace = 2, kHigh = 4, kOther = 8 };

constexpr std::array<std::uint8_t, 256> byteClasses()
{
    std::array<std::uint8_t, 256> t{};
    t.fill(kOther);
    for (int c = '0'; c <= '9'; ++c)
        t[size_t(c)] = kNumber;
    for (char c : {'-', '+', '.', 'e', 'E'})
        t[size_t(c)] = kNumber;
    for (char c : {' ', '\n', '\t', '\r'})
        t[size_t(c)] = kSpace;
    for (int c = 0x80; c < 256; ++c)
        t[size_t(c)] = kHigh;
    return t;
}
constexpr std::array<std::uint8_t, 256> kByteClass = byteClasses();

/// Runs shorter than this stay with the reader: not worth a placeholder.
constexpr qsizetype kMinRun = 32;

bool isAscii(const char *data, qsizetype n)
{
    std::uint64_t any = 0;
    qsizetype i = 0;
    for (; i + 8 <= n; i += 8) {
        std::uint64_t w;
        std::memcpy(&w, data + i, 8);
        any |= w;
    }
    for (; i < n; ++i)
        any |= std::uint8_t(data[i]);
    return (any & 0x8080808080808080ull) == 0;
}

} // namespace

void XmlInput::collapseNumberRuns()
{
    const char *const data = m_bytes.constData();
    const qsizetype n = m_bytes.size();
    qsizetype i = 0;
    if (n >= 3 && std::memcmp(data, "\xEF\xBB\xBF", 3) == 0) {
        m_byteShift = 3; // QString::fromUtf8 drops the BOM
        i = 3;
    }
    // ASCII only: then document offsets are byte offsets (past a BOM).
    m_ascii = isAscii(data + i, n - i);
    if (!m_ascii) return;
    // Tags and the text between them; a comment, CDATA section, DTD or a processing
    // instruction other than the XML declaration at the start leaves the file as it is.
    std::vector<Run> runs;
    const qsizetype begin = i;
    while (i < n) {
        const char *lt = static_cast<const char *>(std::memchr(data + i, '<', size_t(n - i)));
        if (!lt) break;
        const qsizetype tag = lt - data;
        if (tag - i >= kMinRun) {
            std::uint8_t seen = 0;
            for (qsizetype k = i; k < tag; ++k)
                seen |= kByteClass[std::uint8_t(data[k])];
            if (seen == (kNumber | kSpace) || seen == kNumber)
                runs.push_back({0, i - m_byteShift, tag - i, 0});
        }
        if (tag + 1 < n && (data[tag + 1] == '!' || (data[tag + 1] == '?' && tag != begin))) return;
        // To the '>' that ends the tag, outside attribute values.
        qsizetype k = tag + 1;
        char quote = 0;
        for (; k < n; ++k) {
            const char c = data[k];
            if (quote) {
                if (c == quote) quote = 0;
            } else if (c == '"' || c == '\'') {
                quote = c;
            } else if (c == '>') {
                break;
            } else if (c == '<') {
                return; // not well-formed: the reader reports it in the file as it is
            }
        }
        if (k >= n) return;
        i = k + 1;
    }
    if (runs.empty()) return;
    // The document's text from `from` to `to`, from the bytes.
    auto append = [&](qint64 from, qint64 to) {
        m_readerText += QLatin1StringView(data + from + m_byteShift, qsizetype(to - from));
    };
    m_readerText.reserve(n);
    qint64 from = 0, shift = 0;
    for (Run &r : runs) {
        append(from, r.documentAt);
        r.readerAt = r.documentAt - shift;
        m_readerText += u'0';
        shift += r.length - 1;
        r.shiftAfter = shift;
        from = r.documentAt + r.length;
    }
    append(from, n - m_byteShift);
    m_runs = std::move(runs);
}

qint64 XmlInput::toDocument(qint64 readerOffset) const
{
    if (m_runs.empty()) return readerOffset;
    // The runs whose placeholder lies wholly before the offset.
    const auto after =
        std::upper_bound(m_runs.begin(), m_runs.end(), readerOffset,
                         [](qint64 offset, const Run &r) { return offset < r.readerAt + 1; });
    return after == m_runs.begin() ? readerOffset : readerOffset + (after - 1)->shiftAfter;
}

void XmlInput::currentText(std::string_view &chars, qint64 &start, bool &exact)
{
    start = m_prevEnd;
    const QStringView text = m_reader.text();
    if (!m_runs.empty()) {
        // A placeholder: the run's bytes, as they are in the file.
        const auto it =
            std::lower_bound(m_runs.begin(), m_runs.end(), start,
                             [](const Run &r, qint64 offset) { return r.documentAt < offset; });
        if (it != m_runs.end() && it->documentAt == start && text == u"0" && !m_reader.isCDATA()) {
            chars = std::string_view(m_bytes.constData() + start + m_byteShift, size_t(it->length));
            exact = true;
            return;
        }
    }
    if (m_ascii) {
        exact = start + m_byteShift + text.size() <= m_bytes.size() &&
                QLatin1StringView(m_bytes.constData() + start + m_byteShift, text.size()) == text;
    } else {
        exact = start + text.size() <= this->text().size() &&
                QStringView(this->text()).mid(qsizetype(start), text.size()) == text;
    }
    m_narrowSource = text.toString();
    m_narrow.resize(size_t(text.size()));
    for (qsizetype i = 0; i < text.size(); ++i) {
        const char16_t c = text[i].unicode();
        m_narrow[size_t(i)] = c < 0x80 ? char(c) : text[i].isSpace() ? ' ' : char(0x80);
    }
    chars = m_narrow;
}

QString XmlInput::tokenText(std::string_view token) const
{
    const char *narrow = m_narrow.data();
    if (token.data() >= narrow && token.data() <= narrow + m_narrow.size())
        return m_narrowSource.mid(token.data() - narrow, qsizetype(token.size()));
    return QString::fromLatin1(token.data(), qsizetype(token.size()));
}

void XmlInput::place(qint64 offset, int &line, int &column) const
{
    const QString &doc = text();
    if (m_lineStarts.empty()) {
        m_lineStarts.push_back(0);
        for (qsizetype i = 0; i < doc.size(); ++i)
            if (doc[i] == u'\n') m_lineStarts.push_back(i + 1);
    }
    offset = std::clamp<qint64>(offset, 0, doc.size());
    const auto it = std::upper_bound(m_lineStarts.begin(), m_lineStarts.end(), offset) - 1;
    line = int(it - m_lineStarts.begin()) + 1;
    column = int(offset - *it) + 1;
}

bool XmlInput::error(qint64 offset, const QString &message)
{
    if (m_failed) return false;
    m_failed = true;
    FormatError e{m_fileName, 0, 0, message};
    if (offset >= 0) place(offset, e.line, e.column);
    m_errors.append(e);
    return false;
}

bool XmlInput::readerError()
{
    if (m_failed) return false;
    m_failed = true;
    if (!m_runs.empty()) {
        // The reader read the collapsed text: the same error, where the file has it, comes
        // from a reader of the file as it is.
        QXmlStreamReader whole(text());
        whole.setNamespaceProcessing(false);
        while (!whole.atEnd() && !whole.hasError())
            whole.readNext();
        if (whole.hasError()) {
            m_errors.append(
                {m_fileName, int(whole.lineNumber()), int(whole.columnNumber()) + 1,
                 QStringLiteral("the file is not well-formed XML: %1").arg(whole.errorString())});
            return false;
        }
    }
    m_errors.append(
        {m_fileName, int(m_reader.lineNumber()), int(m_reader.columnNumber()) + 1,
         QStringLiteral("the file is not well-formed XML: %1").arg(m_reader.errorString())});
    return false;
}

bool XmlInput::readNext()
{
    if (m_failed) return false;
    m_prevEnd = toDocument(m_reader.characterOffset());
    const QXmlStreamReader::TokenType t = m_reader.readNext();
    if (t == QXmlStreamReader::Invalid || m_reader.hasError()) return readerError();
    if (t == QXmlStreamReader::StartElement) {
        const qint64 end = toDocument(m_reader.characterOffset());
        // '<' cannot occur raw inside a start tag, so the last one before its end opens it.
        qsizetype lt = -1;
        if (m_ascii) {
            const qint64 last = std::max<qint64>(end - 1, 0) + m_byteShift;
            const void *at = last < m_bytes.size()
                                 ? memrchr(m_bytes.constData(), '<', size_t(last + 1))
                                 : nullptr;
            if (at) lt = static_cast<const char *>(at) - m_bytes.constData() - m_byteShift;
        } else {
            lt = text().lastIndexOf(u'<', qsizetype(std::max<qint64>(end - 1, 0)));
        }
        m_elementOffset = lt >= 0 ? lt : m_prevEnd;
        if (++m_elements > kMaxElements)
            return error(m_elementOffset,
                         QStringLiteral("the file has more than %1 elements; split it or "
                                        "remove what is not needed")
                             .arg(kMaxElements));
    }
    if (t == QXmlStreamReader::EntityReference)
        return error(m_prevEnd, QStringLiteral("unknown entity '&%1;'; write the character "
                                               "itself or a character reference")
                                    .arg(m_reader.name()));
    return true;
}

bool XmlInput::readRoot(QLatin1StringView rootName)
{
    while (readNext()) {
        const auto t = m_reader.tokenType();
        if (t == QXmlStreamReader::StartElement) {
            if (name() != rootName)
                return errorAtElement(QStringLiteral("the root element is <%1>; this file "
                                                     "type starts with <%2 version=\"1\">")
                                          .arg(name(), rootName));
            QString version = m_reader.attributes().value(QLatin1StringView("version")).toString();
            if (!has(QLatin1StringView("version")))
                return errorAtElement(
                    QStringLiteral("<%1> needs the attribute version=\"1\"").arg(rootName));
            if (version != u"1")
                return errorAtAttribute(u"version",
                                        QStringLiteral("version \"%1\" is not supported; this "
                                                       "build reads version=\"1\"")
                                            .arg(version));
            return true;
        }
        if (t == QXmlStreamReader::EndDocument) break;
    }
    if (m_failed) return false;
    return error(0, QStringLiteral("the file holds no <%1> element").arg(rootName));
}

bool XmlInput::finish()
{
    while (!m_reader.atEnd())
        if (!readNext()) return false;
    return !m_failed;
}

bool XmlInput::nextChild()
{
    while (readNext()) {
        switch (m_reader.tokenType()) {
        case QXmlStreamReader::StartElement:
            return true;
        case QXmlStreamReader::EndElement:
            return false;
        case QXmlStreamReader::Characters:
            if (!m_reader.isWhitespace()) {
                const QString &doc = text();
                qint64 at = m_prevEnd;
                while (at < doc.size() && doc[at].isSpace())
                    ++at;
                return error(at, QStringLiteral("unexpected text here; only elements "
                                                "belong in this place"));
            }
            break;
        case QXmlStreamReader::EndDocument:
            return error(text().size(), QStringLiteral("the file ends inside an element"));
        default: // comments, processing instructions, DTD
            break;
        }
    }
    return false;
}

bool XmlInput::endEmpty()
{
    const QString element = name().toString();
    if (nextChild())
        return errorAtElement(
            QStringLiteral("<%1> takes no child elements; remove <%2> or move it out")
                .arg(element, name()));
    return !m_failed;
}

bool XmlInput::readText(std::string &out)
{
    const QString element = name().toString();
    QString text;
    while (readNext()) {
        const auto t = m_reader.tokenType();
        if (t == QXmlStreamReader::Characters) {
            std::string_view chars;
            qint64 start = 0;
            bool exact = false;
            currentText(chars, start, exact);
            text += tokenText(chars);
        } else if (t == QXmlStreamReader::StartElement)
            return errorAtElement(
                QStringLiteral("<%1> holds text only; remove <%2>").arg(element, name()));
        else if (t == QXmlStreamReader::EndElement)
            break;
    }
    if (m_failed) return false;
    out = text.toStdString();
    return true;
}

bool XmlInput::skipElement()
{
    for (int depth = 1; depth > 0 && readNext();) {
        if (m_reader.tokenType() == QXmlStreamReader::StartElement) ++depth;
        if (m_reader.tokenType() == QXmlStreamReader::EndElement) --depth;
    }
    return !m_failed;
}

qint64 XmlInput::attributeOffset(QStringView attr) const
{
    // Walks the start tag: '<' name (ws attr ws? '=' ws? quote ... quote)*
    const QString &doc = text();
    const qsizetype end = doc.size();
    qsizetype i = qsizetype(m_elementOffset) + 1;
    while (i < end && !doc[i].isSpace() && doc[i] != u'>' && doc[i] != u'/')
        ++i;
    while (i < end) {
        while (i < end && doc[i].isSpace())
            ++i;
        if (i >= end || doc[i] == u'>' || doc[i] == u'/') break;
        const qsizetype nameStart = i;
        while (i < end && !doc[i].isSpace() && doc[i] != u'=')
            ++i;
        const QStringView attrName = QStringView(doc).mid(nameStart, i - nameStart);
        while (i < end && doc[i] != u'"' && doc[i] != u'\'')
            ++i;
        if (i >= end) break;
        const QChar quote = doc[i++];
        while (i < end && doc[i] != quote)
            ++i;
        ++i;
        if (attrName == attr) return nameStart;
    }
    return m_elementOffset;
}

bool XmlInput::allowAttributes(std::initializer_list<QLatin1StringView> names)
{
    for (const QXmlStreamAttribute &a : m_reader.attributes()) {
        if (std::find(names.begin(), names.end(), a.qualifiedName()) != names.end()) continue;
        QStringList allowed;
        for (QLatin1StringView n : names)
            allowed << n;
        return errorAtAttribute(a.qualifiedName(),
                                QStringLiteral("<%1> has no attribute '%2'; it takes %3")
                                    .arg(name(), a.qualifiedName(),
                                         allowed.isEmpty() ? QStringLiteral("none")
                                                           : allowed.join(QStringLiteral(", "))));
    }
    return true;
}

bool XmlInput::unknownElement(QLatin1StringView parent, const char *allowed)
{
    return errorAtElement(QStringLiteral("unknown element <%1> in <%2>; it holds %3")
                              .arg(name(), parent, QLatin1StringView(allowed)));
}

bool XmlInput::string(QLatin1StringView attr, std::string &out, bool required)
{
    if (!has(attr)) {
        if (!required) return true;
        return errorAtElement(QStringLiteral("<%1> needs the attribute '%2'").arg(name(), attr));
    }
    out = m_reader.attributes().value(attr).toString().toStdString();
    return true;
}

bool XmlInput::parseFloat(std::string_view token, float &out)
{
    const char *p = token.data(), *const end = p + token.size();
    if (p < end && *p == '+') {
        ++p;
        if (p < end && (*p == '+' || *p == '-')) return false;
    }
    // As QString::toFloat: read as a double, then narrowed; out of the float range (or a
    // value that vanishes in it) is no number.
    double d = 0;
    const auto [last, ec] = std::from_chars(p, end, d);
    if (ec != std::errc() || last != end || p == end || !std::isfinite(d)) return false;
    if (std::abs(d) > double(std::numeric_limits<float>::max())) return false;
    const float f = float(d);
    if (f == 0 && d != 0) return false;
    out = f;
    return true;
}

bool XmlInput::parseIndex(std::string_view token, std::uint32_t &out)
{
    const char *p = token.data(), *const end = p + token.size();
    if (p < end && *p == '+') ++p;
    std::uint64_t v = 0;
    const auto [last, ec] = std::from_chars(p, end, v);
    if (ec != std::errc() || last != end || p == end || v > 0xffffffffull) return false;
    out = std::uint32_t(v);
    return true;
}

bool XmlInput::badFloat(std::string_view token, qint64 offset, const char *what)
{
    return error(offset, QStringLiteral("'%1' is not a finite number (%2); write a decimal "
                                        "number such as 0.25 or -1.5e-3")
                             .arg(tokenText(token).left(40), QLatin1StringView(what)));
}

bool XmlInput::badIndex(std::string_view token, qint64 offset, const char *what)
{
    return error(offset, QStringLiteral("'%1' is not an index (%2); write a whole number "
                                        "from 0")
                             .arg(tokenText(token).left(40), QLatin1StringView(what)));
}

bool XmlInput::number(QLatin1StringView attr, float &out, bool required)
{
    if (!has(attr)) {
        if (!required) return true;
        return errorAtElement(QStringLiteral("<%1> needs the attribute '%2'").arg(name(), attr));
    }
    const QStringView v = m_reader.attributes().value(attr);
    bool ok = false;
    const float f = v.trimmed().toFloat(&ok);
    if (!ok || !std::isfinite(f))
        return errorAtAttribute(attr, QStringLiteral("%1=\"%2\" is not a finite number; write "
                                                     "a decimal number such as 0.25")
                                          .arg(attr, v.left(40)));
    out = f;
    return true;
}

bool XmlInput::vector(QLatin1StringView attr, std::vector<float> &out, bool required)
{
    if (!has(attr)) {
        if (!required) return true;
        return errorAtElement(QStringLiteral("<%1> needs the attribute '%2'").arg(name(), attr));
    }
    const QStringView v = m_reader.attributes().value(attr);
    const auto parts = v.split(u' ', Qt::SkipEmptyParts);
    if (parts.size() > 1000)
        return errorAtAttribute(attr, QStringLiteral("%1 has more than 1000 numbers").arg(attr));
    out.clear();
    for (QStringView p : parts) {
        bool ok = false;
        const float f = p.toFloat(&ok);
        if (!ok || !std::isfinite(f))
            return errorAtAttribute(attr, QStringLiteral("%1=\"%2\": '%3' is not a finite number")
                                              .arg(attr, v.left(80), p.left(40)));
        out.push_back(f);
    }
    return true;
}

bool XmlInput::vector(QLatin1StringView attr, float *out, int n, const char *what, bool required)
{
    std::vector<float> v;
    if (!has(attr)) return vector(attr, v, required);
    if (!vector(attr, v, true)) return false;
    if (int(v.size()) != n)
        return errorAtAttribute(attr, QStringLiteral("%1 needs %2 numbers (%3), not %4")
                                          .arg(attr)
                                          .arg(n)
                                          .arg(QLatin1StringView(what))
                                          .arg(v.size()));
    std::copy(v.begin(), v.end(), out);
    return true;
}

bool XmlInput::boolean(QLatin1StringView attr, bool &out)
{
    if (!has(attr)) return true;
    const QStringView v = m_reader.attributes().value(attr);
    if (v == u"true")
        out = true;
    else if (v == u"false")
        out = false;
    else
        return errorAtAttribute(attr, QStringLiteral("%1=\"%2\" is not a boolean; write "
                                                     "\"true\" or \"false\"")
                                          .arg(attr, v.left(40)));
    return true;
}

} // namespace mpml3d::formats::detail
