#include "xmltokens_p.h"

#include "xmlplain_p.h"

#include <QIODevice>
#include <QStringEncoder>

#include <algorithm>
#include <cstdint>
#include <cstring>

namespace mpml3d::detail {

namespace {

/// A view of bytes as a device, not copied: the reader reads it a buffer at a time.
class ByteView final : public QIODevice
{
public:
    explicit ByteView(QByteArrayView bytes) : m_bytes(bytes) {}
    qint64 size() const override { return m_bytes.size(); }
    bool seek(qint64 pos) override
    {
        if (!QIODevice::seek(pos)) return false;
        m_pos = pos;
        return true;
    }

protected:
    qint64 readData(char *data, qint64 maxSize) override
    {
        const qint64 n = std::clamp<qint64>(m_bytes.size() - m_pos, 0, maxSize);
        std::memcpy(data, m_bytes.data() + m_pos, size_t(n));
        m_pos += n;
        return n;
    }
    qint64 writeData(const char *, qint64) override { return -1; }

private:
    QByteArrayView m_bytes;
    qint64 m_pos = 0;
};

/// A text as UTF-8, encoded a buffer at a time as the reader reads it: the bytes of
/// QString::toUtf8() without ever holding them all.
class EncodedText final : public QIODevice
{
public:
    explicit EncodedText(QStringView text) : m_text(text) {}
    bool isSequential() const override { return true; }

protected:
    qint64 readData(char *data, qint64 maxSize) override
    {
        qint64 n = 0;
        while (n < maxSize) {
            if (m_pendingAt < m_pendingSize) {
                const qint64 k = std::min<qint64>(m_pendingSize - m_pendingAt, maxSize - n);
                std::memcpy(data + n, m_pending + m_pendingAt, size_t(k));
                m_pendingAt += int(k);
                n += k;
                continue;
            }
            const qsizetype left = m_text.size() - m_at;
            if (left == 0) break;
            // At most 3 bytes per UTF-16 unit (a surrogate pair: 4 for 2), and a pair is
            // never cut in two, so that each piece encodes on its own as the whole would.
            qsizetype count = std::min<qsizetype>((maxSize - n) / 3, left);
            if (count > 0 && count < left && m_text[m_at + count - 1].isHighSurrogate()) --count;
            if (count == 0) {
                // Too little room left for the next character: encode it aside.
                count = left > 1 && m_text[m_at].isHighSurrogate() ? 2 : 1;
                m_pendingSize = int(
                    m_encoder.appendToBuffer(m_pending, m_text.sliced(m_at, count)) - m_pending);
                m_pendingAt = 0;
                m_at += count;
                continue;
            }
            n = m_encoder.appendToBuffer(data + n, m_text.sliced(m_at, count)) - data;
            m_at += count;
        }
        return n;
    }
    qint64 writeData(const char *, qint64) override { return -1; }

private:
    QStringView m_text;
    qsizetype m_at = 0; ///< the units encoded so far
    QStringEncoder m_encoder{QStringEncoder::Utf8, QStringEncoder::Flag::Stateless};
    char m_pending[8];
    int m_pendingAt = 0, m_pendingSize = 0;
};

/// UTF-16 units of the UTF-8 bytes `b[0, n)`: one per byte that starts a character, two
/// for a character beyond the BMP.
qsizetype utf16Units(const char *b, qsizetype n)
{
    // Eight bytes at a time: the top bit of each byte says whether it counts.
    constexpr uint64_t top = 0x8080808080808080u, ones = 0x0101010101010101u;
    auto sum = [&](uint64_t bits) { return qsizetype((((bits & top) >> 7) * ones) >> 56); };
    qsizetype units = 0, at = 0;
    for (; at + 8 <= n; at += 8) {
        uint64_t w;
        std::memcpy(&w, b + at, 8);
        const uint64_t continuation = w & ~(w << 1);                   // 10xxxxxx
        const uint64_t fourBytes = w & (w << 1) & (w << 2) & (w << 3); // 1111xxxx
        units += 8 - sum(continuation) + sum(fourBytes);
    }
    for (; at < n; ++at) {
        const auto byte = uchar(b[at]);
        units += ((byte & 0xC0) != 0x80) + (byte >= 0xF0);
    }
    return units;
}

template<typename Char> bool isTagSpace(Char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

/// Whether `c` may be part of a name in a tag, as far as counting attributes goes.
template<typename Char> bool isTagNameChar(Char c)
{
    return !isTagSpace(c) && c != '>' && c != '/' && c != '<' && c != '=' && c != '"' && c != '\'';
}

/// Whether the markup at `s[lt]` is a start tag with more than `max` attributes, read as
/// the XML reader would up to there; anything that is not such a tag is left to the reader.
template<typename Char> bool hasMoreAttributes(const Char *s, qsizetype n, qsizetype lt, int max)
{
    qsizetype i = lt + 1;
    if (i >= n || !isTagNameChar(s[i]) || s[i] == '!' || s[i] == '?') return false;
    while (i < n && isTagNameChar(s[i]))
        ++i;
    auto skipSpace = [&] {
        while (i < n && isTagSpace(s[i]))
            ++i;
    };
    for (int count = 0;;) {
        const qsizetype before = i;
        skipSpace();
        if (i == before || i >= n || !isTagNameChar(s[i])) return false; // the tag ends here
        while (i < n && isTagNameChar(s[i]))
            ++i;
        skipSpace();
        if (i >= n || s[i] != '=') return false;
        ++i;
        skipSpace();
        if (i >= n || (s[i] != '"' && s[i] != '\'')) return false;
        const Char quote = s[i];
        for (++i; i < n && s[i] != quote; ++i)
            if (s[i] == '<') return false;
        if (i >= n) return false;
        ++i;
        if (++count > max) return true;
    }
}

template<typename Char> qsizetype findFlood(const Char *s, qsizetype n, int max)
{
    // Such a tag is at least 5 * (max + 1) + 2 characters long (`<a`, then ` b=""` per
    // attribute), and it holds no '<': it covers a whole block of half that length in
    // which there is no '<'. In a script, the first '<' of a block comes within a few
    // dozen characters.
    const qsizetype block = std::max<qsizetype>(1, (5 * (qsizetype(max) + 1) + 2) / 2);
    bool previousEmpty = false;
    for (qsizetype b = 0; b < n; b += block) {
        const qsizetype end = std::min(n, b + block);
        qsizetype i = b;
        while (i < end && s[i] != '<')
            ++i;
        const bool empty = i == end;
        if (empty && !previousEmpty) {
            // The run without '<' began after the last '<' before this block (at most one
            // block back): the tag, if it is one, starts there.
            qsizetype lt = b - 1;
            while (lt >= 0 && s[lt] != '<')
                --lt;
            if (lt >= 0 && hasMoreAttributes(s, n, lt, max)) return lt;
        }
        previousEmpty = empty;
    }
    return -1;
}

} // namespace

/// The XML reader and what it reads. UTF-8 bytes are read through a device: the reader
/// then decodes them 8 KB at a time as it goes, rather than all of them before the first
/// token (which costs time and memory).
struct XmlReader
{
    XmlReader(const QString &text, QByteArrayView utf8, bool encodeText, int entityExpansionLimit,
              int maxAttributes)
        : attributeFlood(utf8.isEmpty() ? findAttributeFlood(text, maxAttributes)
                                        : findAttributeFlood(utf8, maxAttributes)),
          // A start tag with too many attributes is never given to the reader: its checks
          // of a tag take time in the square of the attributes. No copy: the bytes outlive
          // the reader.
          bytes(attributeFlood < 0 ? utf8 : utf8.first(std::min(attributeFlood, utf8.size()))),
          encoded(attributeFlood < 0 ? QStringView(text) : QStringView(text).first(attributeFlood))
    {
        if (utf8.isEmpty() && encodeText) {
            encoded.open(QIODevice::ReadOnly | QIODevice::Unbuffered);
            xml.setDevice(&encoded);
        } else if (utf8.isEmpty()) {
            if (attributeFlood < 0)
                xml.addData(text);
            else
                xml.addData(text.left(attributeFlood));
        } else {
            // From a byte position to the text's.
            if (attributeFlood >= 0) attributeFlood = utf16Units(utf8.data(), attributeFlood);
            bytes.open(QIODevice::ReadOnly | QIODevice::Unbuffered);
            xml.setDevice(&bytes);
        }
        xml.setNamespaceProcessing(true);
        xml.setEntityExpansionLimit(entityExpansionLimit);
    }

    qsizetype attributeFlood = -1; ///< XmlEnd::attributeFlood
    ByteView bytes;
    EncodedText encoded;
    QXmlStreamReader xml;
};

namespace {

/// Copies what the builder needs of the reader's current token; strings go to `strings`.
void takeToken(const QXmlStreamReader &r, qsizetype prevEnd, XmlToken &t,
               std::vector<QString> &strings)
{
    t.type = r.tokenType();
    t.end = int32_t(r.characterOffset());
    t.string = -1;
    auto keep = [&](QString s) {
        if (t.string < 0) t.string = int32_t(strings.size());
        strings.push_back(std::move(s));
    };
    switch (t.type) {
    case QXmlStreamReader::StartDocument:
        keep(r.documentEncoding().toString());
        break;
    case QXmlStreamReader::StartElement:
        t.nameSize = int32_t(r.qualifiedName().size());
        break;
    case QXmlStreamReader::Characters: {
        t.cdata = r.isCDATA();
        t.whitespace = r.isWhitespace();
        if (t.whitespace && !t.cdata) break; // white space between elements: ignored
        const QStringView decoded = r.text();
        t.textSize = int32_t(decoded.size());
        // The builder compares the source run with the decoded text; it needs the text
        // only where their lengths differ (entities, CR LF), and for CDATA sections.
        if (t.cdata || decoded.size() != t.end - 1 - prevEnd) keep(decoded.toString());
        break;
    }
    case QXmlStreamReader::DTD:
        t.strings = 0;
        for (const QXmlStreamEntityDeclaration &decl : r.entityDeclarations())
            if (!decl.systemId().isEmpty() || !decl.publicId().isEmpty()) {
                keep(decl.name().toString());
                keep(decl.systemId().toString());
                t.strings += 2;
            }
        break;
    case QXmlStreamReader::EntityReference:
        keep(r.name().toString());
        break;
    default:
        break;
    }
}

XmlEnd endOf(const XmlReader &reader)
{
    const QXmlStreamReader &r = reader.xml;
    XmlEnd e;
    e.attributeFlood = reader.attributeFlood;
    e.hasError = r.hasError();
    e.error = r.error();
    e.errorString = r.errorString();
    e.offset = qsizetype(r.characterOffset());
    return e;
}

} // namespace

XmlTokenStream::XmlTokenStream(const QString &text, QByteArrayView utf8, bool encodeText,
                               int entityExpansionLimit, int maxAttributes, bool plain)
{
    // Reading the text twice, first to see that it is plain, costs a fraction of what the
    // reader would take; a text that is not plain is left at its first token outside.
    if (plain && PlainXml::accepts(text, maxAttributes))
        m_plain = std::make_unique<PlainXml>(text, maxAttributes);
    else
        m_reader = std::make_unique<XmlReader>(text, utf8, encodeText, entityExpansionLimit,
                                               maxAttributes);
}

XmlTokenStream::~XmlTokenStream() = default;

const XmlToken *XmlTokenStream::next()
{
    if (m_finished) return nullptr;
    if (m_plain) {
        m_strings.clear();
        if (!m_plain->next(m_token, m_strings)) {
            // accepts() has read the same text to its end: the tokens end there.
            m_end = XmlEnd{};
            m_end.offset = m_token.end;
            m_finished = true;
            return nullptr;
        }
        m_prevEnd = m_token.end;
        return &m_token;
    }
    QXmlStreamReader &r = m_reader->xml;
    if (r.atEnd()) {
        m_end = endOf(*m_reader);
        m_finished = true;
        return nullptr;
    }
    r.readNext();
    m_strings.clear();
    takeToken(r, m_prevEnd, m_token, m_strings);
    m_prevEnd = m_token.end;
    return &m_token;
}

qsizetype findAttributeFlood(QByteArrayView text, int max)
{
    return findFlood(text.data(), text.size(), max);
}

qsizetype findAttributeFlood(QStringView text, int max)
{
    return findFlood(text.utf16(), text.size(), max);
}

} // namespace mpml3d::detail
