#include "xmlinput_p.h"

#include <algorithm>
#include <cmath>

namespace mpml3d::formats::detail {

XmlInput::XmlInput(const QByteArray &xml, const QString &fileName, FormatErrors &errors)
    : m_text(QString::fromUtf8(xml)), m_fileName(fileName), m_errors(errors)
{
    if (m_text.startsWith(QChar(0xFEFF))) m_text[0] = u' '; // keep offsets, drop the BOM
    m_reader.addData(m_text);
    m_reader.setNamespaceProcessing(false);
}

void XmlInput::place(qint64 offset, int &line, int &column) const
{
    if (m_lineStarts.empty()) {
        m_lineStarts.push_back(0);
        for (qsizetype i = 0; i < m_text.size(); ++i)
            if (m_text[i] == u'\n') m_lineStarts.push_back(i + 1);
    }
    offset = std::clamp<qint64>(offset, 0, m_text.size());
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
    m_errors.append(
        {m_fileName, int(m_reader.lineNumber()), int(m_reader.columnNumber()) + 1,
         QStringLiteral("the file is not well-formed XML: %1").arg(m_reader.errorString())});
    return false;
}

bool XmlInput::readNext()
{
    if (m_failed) return false;
    m_prevEnd = m_reader.characterOffset();
    const QXmlStreamReader::TokenType t = m_reader.readNext();
    if (t == QXmlStreamReader::Invalid || m_reader.hasError()) return readerError();
    if (t == QXmlStreamReader::StartElement) {
        const qint64 end = m_reader.characterOffset();
        // '<' cannot occur raw inside a start tag, so the last one before its end opens it.
        const qsizetype lt = m_text.lastIndexOf(u'<', qsizetype(std::max<qint64>(end - 1, 0)));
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
                qint64 at = m_prevEnd;
                while (at < m_text.size() && m_text[at].isSpace())
                    ++at;
                return error(at, QStringLiteral("unexpected text here; only elements "
                                                "belong in this place"));
            }
            break;
        case QXmlStreamReader::EndDocument:
            return error(m_text.size(), QStringLiteral("the file ends inside an element"));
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
        if (t == QXmlStreamReader::Characters)
            text += m_reader.text();
        else if (t == QXmlStreamReader::StartElement)
            return errorAtElement(
                QStringLiteral("<%1> holds text only; remove <%2>").arg(element, name()));
        else if (t == QXmlStreamReader::EndElement)
            break;
    }
    if (m_failed) return false;
    out = text.toStdString();
    return true;
}

bool XmlInput::readTokens(const std::function<bool(qsizetype, QStringView, qint64)> &onToken,
                          qsizetype &count)
{
    const QString element = name().toString();
    count = 0;
    while (readNext()) {
        const auto t = m_reader.tokenType();
        if (t == QXmlStreamReader::StartElement)
            return errorAtElement(
                QStringLiteral("<%1> holds numbers only; remove <%2>").arg(element, name()));
        if (t == QXmlStreamReader::EndElement) break;
        if (t != QXmlStreamReader::Characters) continue;
        const QStringView text = m_reader.text();
        // Where the text starts in the document; exact unless entities or CDATA changed it.
        const qint64 start = m_prevEnd;
        const bool exact = start + text.size() <= m_text.size() &&
                           QStringView(m_text).mid(qsizetype(start), text.size()) == text;
        qsizetype i = 0;
        const qsizetype n = text.size();
        while (i < n) {
            while (i < n && text[i].isSpace())
                ++i;
            if (i >= n) break;
            qsizetype j = i;
            while (j < n && !text[j].isSpace())
                ++j;
            if (++m_numbers > kMaxNumbers)
                return error(exact ? start + i : start,
                             QStringLiteral("the file holds more than %1 numbers; split it")
                                 .arg(kMaxNumbers));
            if (!onToken(count, text.mid(i, j - i), exact ? start + i : start)) {
                m_failed = true; // onToken reported it
                return false;
            }
            ++count;
            i = j;
        }
    }
    return !m_failed;
}

qint64 XmlInput::attributeOffset(QStringView attr) const
{
    // Walks the start tag: '<' name (ws attr ws? '=' ws? quote ... quote)*
    const qsizetype end = m_text.size();
    qsizetype i = qsizetype(m_elementOffset) + 1;
    while (i < end && !m_text[i].isSpace() && m_text[i] != u'>' && m_text[i] != u'/')
        ++i;
    while (i < end) {
        while (i < end && m_text[i].isSpace())
            ++i;
        if (i >= end || m_text[i] == u'>' || m_text[i] == u'/') break;
        const qsizetype nameStart = i;
        while (i < end && !m_text[i].isSpace() && m_text[i] != u'=')
            ++i;
        const QStringView attrName = QStringView(m_text).mid(nameStart, i - nameStart);
        while (i < end && m_text[i] != u'"' && m_text[i] != u'\'')
            ++i;
        if (i >= end) break;
        const QChar quote = m_text[i++];
        while (i < end && m_text[i] != quote)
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

bool XmlInput::toFloat(QStringView token, qint64 offset, float &out, const char *what)
{
    bool ok = false;
    const float v = token.toFloat(&ok);
    if (!ok || !std::isfinite(v))
        return error(offset, QStringLiteral("'%1' is not a finite number (%2); write a decimal "
                                            "number such as 0.25 or -1.5e-3")
                                 .arg(token.left(40), QLatin1StringView(what)));
    out = v;
    return true;
}

bool XmlInput::toIndex(QStringView token, qint64 offset, std::uint32_t &out, const char *what)
{
    bool ok = false;
    const qulonglong v = token.toULongLong(&ok);
    if (!ok || v > 0xffffffffull)
        return error(offset, QStringLiteral("'%1' is not an index (%2); write a whole number "
                                            "from 0")
                                 .arg(token.left(40), QLatin1StringView(what)));
    out = std::uint32_t(v);
    return true;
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
