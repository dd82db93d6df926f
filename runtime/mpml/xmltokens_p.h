#pragma once

// Internal to the parser: QXmlStreamReader's tokens as plain records, read on the
// caller's thread, and the scan for start tags with too many attributes.

#include "script.h"

#include <QString>
#include <QStringList>
#include <QXmlStreamReader>

#include <memory>
#include <vector>

namespace mpml3d::detail {

/// What the document builder needs of one token: a few numbers (the builder finds the
/// rest in the source text), and now and then a string.
struct XmlToken
{
    QXmlStreamReader::TokenType type = QXmlStreamReader::NoToken;
    int32_t end = 0;      ///< the reader's character offset after the token
    int32_t nameSize = 0; ///< StartElement: the length of the qualified name
    // Characters:
    int32_t textSize = 0; ///< the length of the decoded text
    bool whitespace = false;
    bool cdata = false;
    /// Index of the token's string (XmlTokenStream::string), or -1. Characters: the decoded
    /// text, when it is not the source run up to the '<' that ends it, and always for
    /// CDATA. StartDocument: the declared encoding. EntityReference: the entity's name.
    /// DTD: the first of `strings` names and system ids of external entities, in pairs.
    int32_t string = -1;
    int32_t strings = 0;
};

/// The reader's state after its last token.
struct XmlEnd
{
    bool hasError = false;
    QXmlStreamReader::Error error = QXmlStreamReader::NoError;
    QString errorString;
    qsizetype offset = 0;
    /// The text index of the '<' of a start tag with more attributes than the stream's
    /// limit, or -1. The reader was given the text only up to there: whatever it said
    /// about the end of the text does not count.
    qsizetype attributeFlood = -1;
};

struct XmlReader;
class PlainXml;

/// The tokens of a text, read in order on the calling thread.
class XmlTokenStream
{
public:
    /// `text` (and `utf8`) must outlive the stream. `utf8`, when not empty, is what the
    /// reader reads: the text's UTF-8 source, which it then need not make again. Without
    /// it, `encodeText` has the reader read the text as UTF-8 encoded a buffer at a time
    /// as it goes (for a text known to be read as UTF-8, see Parser), and otherwise the
    /// reader is given the text itself (which it encodes whole before its first token).
    /// The reader reads no start tag with more than `maxAttributes` attributes
    /// (XmlEnd::attributeFlood).
    /// With `plain`, a text in the subset that PlainXml reads is read by it rather than
    /// by the reader: the same tokens, sooner.
    XmlTokenStream(const QString &text, QByteArrayView utf8, bool encodeText,
                   int entityExpansionLimit, int maxAttributes, bool plain = true);
    ~XmlTokenStream();
    XmlTokenStream(const XmlTokenStream &) = delete;
    XmlTokenStream &operator=(const XmlTokenStream &) = delete;

    /// The next token, or null after the last one; valid until the next call.
    const XmlToken *next();
    /// A string of the token last returned (XmlToken::string).
    const QString &string(int index) const { return m_strings[size_t(index)]; }
    /// Reads no further: next() returns null from now on.
    void stop() { m_finished = true; }
    /// The reader's state once next() has returned null.
    const XmlEnd &end() const { return m_end; }

    /// Whether the text is read by PlainXml (see the constructor).
    bool readsPlain() const { return m_plain != nullptr; }

private:
    std::unique_ptr<XmlReader> m_reader;
    std::unique_ptr<PlainXml> m_plain;
    qsizetype m_prevEnd = 0;
    XmlToken m_token;
    std::vector<QString> m_strings;
    XmlEnd m_end;
    bool m_finished = false;
};

/// The index of the '<' of the first start tag in `text` with more than `max` attributes,
/// or -1. It looks closer only at runs of text without a '<' long enough to hold such a
/// tag: on a script it reads one character in a few hundred.
qsizetype findAttributeFlood(QByteArrayView text, int max);
qsizetype findAttributeFlood(QStringView text, int max);

} // namespace mpml3d::detail
