#pragma once

// Internal to the parser: QXmlStreamReader's tokens, copied into plain records (so that
// the reader can run ahead of the document builder on a second core), and the cut of a
// large script into two parts that are read and built on two cores. The reader is the
// larger half of parsing; read in two parts, a large script is parsed in about the time
// the reader alone takes to read it.

#include "script.h"

#include <QString>
#include <QStringList>
#include <QXmlStreamReader>

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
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

/// The tokens of a text, read in order: on the calling thread, or on a thread of its own
/// that keeps a few thousand tokens ahead. Either way the tokens are the same.
class XmlTokenStream
{
public:
    /// `text` (and `utf8`) must outlive the stream. `utf8`, when not empty, is what the
    /// reader reads: the text's UTF-8 source, which it then need not make again. For the
    /// second part of a text, the reader reads `prefix` (XmlSplit::prefix) first, and
    /// `shift` is added to its offsets (XmlSplit::shift). The reader reads no start tag
    /// with more than `maxAttributes` attributes (XmlEnd::attributeFlood).
    XmlTokenStream(const QString &text, QByteArrayView utf8, int entityExpansionLimit,
                   int maxAttributes, bool threaded, qsizetype shift = 0,
                   QByteArrayView prefix = {});
    ~XmlTokenStream();
    XmlTokenStream(const XmlTokenStream &) = delete;
    XmlTokenStream &operator=(const XmlTokenStream &) = delete;

    /// The next token, or null after the last one; valid until the next call.
    const XmlToken *next();
    /// A string of the token last returned (XmlToken::string).
    const QString &string(int index) const
    {
        return (m_threaded ? m_chunk.strings : m_strings)[size_t(index)];
    }
    /// Reads no further: next() returns null from now on.
    void stop();
    /// The reader's state once next() has returned null.
    const XmlEnd &end() const { return m_end; }

private:
    struct Chunk
    {
        std::vector<XmlToken> tokens;
        std::vector<QString> strings;
    };

    void produce();

    const QString &m_text;
    const QByteArrayView m_utf8, m_prefix;
    const int m_entityExpansionLimit, m_maxAttributes;
    const qsizetype m_shift;
    bool m_threaded;

    // Read on the calling thread.
    std::unique_ptr<XmlReader> m_reader;
    qsizetype m_prevEnd = 0;
    XmlToken m_token;
    std::vector<QString> m_strings;

    // Read on a thread of its own.
    std::thread m_thread;
    std::mutex m_mutex;
    std::condition_variable m_ready; ///< a chunk was queued, or the reader finished
    std::condition_variable m_room;  ///< the queue has room again
    std::deque<Chunk> m_queue;
    std::vector<Chunk> m_spare; ///< chunks read, for the reader to fill again
    bool m_done = false;
    std::atomic<bool> m_stop{false};
    Chunk m_chunk;
    size_t m_next = 0;

    XmlEnd m_end;
    bool m_finished = false;
};

/// Where a UTF-8 script may be cut in two, so that each part is read and built on a core
/// of its own: right after the '>' of a start tag or an end tag, inside the root element.
/// A quick scan for tags (it knows comments, CDATA sections, processing instructions and
/// quoted attribute values) finds it; the scan only guesses, and the reader of the first
/// part confirms the guess (the same elements open, a tag ending right there) before the
/// second part counts.
struct XmlSplit
{
    qsizetype byteAt = 0; ///< the second part starts at this byte of the UTF-8 source
    qsizetype charAt = 0; ///< ... which is this index of the text
    /// The start tags of the elements open there, outermost first (text indices).
    std::vector<script::Span> openTags;
    /// What the second part's reader reads: those start tags (`prefix`), then the rest of
    /// the file (`rest`, a view of the UTF-8 source).
    QByteArray prefix;
    QByteArrayView rest;
    /// Added to that reader's offsets, they are indices of the text.
    qsizetype shift = 0;
};

/// The index of the '<' of the first start tag in `text` with more than `max` attributes,
/// or -1. It looks closer only at runs of text without a '<' long enough to hold such a
/// tag: on a script it reads one character in a few hundred.
qsizetype findAttributeFlood(QByteArrayView text, int max);
qsizetype findAttributeFlood(QStringView text, int max);

/// The first place from byte `target` on where `utf8` may be cut, or none (no such place,
/// or a DOCTYPE, whose declarations could change how the rest reads).
std::optional<XmlSplit> findSplit(QByteArrayView utf8, qsizetype target);

} // namespace mpml3d::detail
