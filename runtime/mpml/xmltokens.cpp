#include "worker_p.h"
#include "xmltokens_p.h"

#include <QIODevice>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <system_error>

namespace mpml3d::detail {

namespace {

// Tokens are handed over in chunks: small ones first, so that the builder starts soon,
// then larger ones, so that handing over costs little.
constexpr size_t kFirstChunkTokens = 64;
constexpr size_t kChunkTokens = 512;
constexpr size_t kMaxQueued = 128; ///< chunks the reader may run ahead

/// Two byte ranges read one after the other, neither copied: the open start tags in
/// front of the second part of a text, and that part.
class JoinedBytes final : public QIODevice
{
public:
    JoinedBytes(QByteArrayView first, QByteArrayView second) : m_first(first), m_second(second) {}
    qint64 size() const override { return std::min(m_first.size() + m_second.size(), m_end); }
    /// Reads no further than `end` bytes.
    void setEnd(qint64 end) { m_end = end; }
    bool seek(qint64 pos) override
    {
        if (!QIODevice::seek(pos)) return false;
        m_pos = pos;
        return true;
    }

protected:
    qint64 readData(char *data, qint64 maxSize) override
    {
        qint64 n = 0;
        while (n < maxSize && m_pos < size()) {
            const QByteArrayView from = m_pos < m_first.size()
                                            ? m_first.sliced(m_pos)
                                            : m_second.sliced(m_pos - m_first.size());
            const qint64 k = std::min({maxSize - n, qint64(from.size()), size() - m_pos});
            std::memcpy(data + n, from.data(), size_t(k));
            n += k;
            m_pos += k;
        }
        return n;
    }
    qint64 writeData(const char *, qint64) override { return -1; }

private:
    QByteArrayView m_first, m_second;
    qint64 m_pos = 0;
    qint64 m_end = std::numeric_limits<qint64>::max();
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
/// token (which costs time and memory, most of it for nothing when only the first part of
/// a cut text is read).
struct XmlReader
{
    XmlReader(const QString &text, QByteArrayView utf8, QByteArrayView prefix,
              int entityExpansionLimit, int maxAttributes, qsizetype shift)
        : bytes(prefix, utf8) // no copy: both outlive the reader
    {
        // A start tag with too many attributes is never given to the reader: its checks of
        // a tag take time in the square of the attributes.
        if (utf8.isEmpty()) {
            attributeFlood = findAttributeFlood(text, maxAttributes);
            if (attributeFlood < 0)
                xml.addData(text);
            else
                xml.addData(text.left(attributeFlood));
        } else {
            // The prefix holds whole start tags, the rest starts after one: no tag spans both.
            qsizetype at = findAttributeFlood(prefix, maxAttributes);
            if (at < 0) {
                at = findAttributeFlood(utf8, maxAttributes);
                if (at >= 0) at += prefix.size();
            }
            if (at >= 0) {
                bytes.setEnd(at);
                attributeFlood =
                    shift + utf16Units(prefix.data(), std::min(at, prefix.size())) +
                    (at > prefix.size() ? utf16Units(utf8.data(), at - prefix.size()) : 0);
            }
            bytes.open(QIODevice::ReadOnly | QIODevice::Unbuffered);
            xml.setDevice(&bytes);
        }
        xml.setNamespaceProcessing(true);
        xml.setEntityExpansionLimit(entityExpansionLimit);
    }

    JoinedBytes bytes;
    QXmlStreamReader xml;
    qsizetype attributeFlood = -1; ///< XmlEnd::attributeFlood
};

namespace {

/// Copies what the builder needs of the reader's current token; strings go to `strings`.
void takeToken(const QXmlStreamReader &r, qsizetype shift, qsizetype prevEnd, XmlToken &t,
               std::vector<QString> &strings)
{
    t.type = r.tokenType();
    t.end = int32_t(r.characterOffset() + shift);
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

/// One reader thread kept for the whole process: starting a thread for every script
/// costs more than reading a script of 100 KB takes on the second core. A parse that
/// finds it busy (another parse on another thread) starts a thread of its own.
class ReaderThread
{
public:
    /// Runs `job` on the thread, unless it is busy or could not be started.
    static bool tryRun(std::function<void()> job)
    {
        ReaderThread *t = instance();
        if (!t) return false;
        std::lock_guard lock(t->m_mutex);
        if (t->m_busy) return false;
        t->m_busy = true;
        t->m_job = std::move(job);
        t->m_pending.store(true, std::memory_order_release);
        t->m_wake.notify_one();
        return true;
    }

private:
    ReaderThread()
    {
        std::thread([this] { loop(); }).detach();
    }

    static ReaderThread *instance()
    {
        // Never destroyed: the thread waits on it until the process ends.
        static ReaderThread *const thread = []() -> ReaderThread * {
            try {
                return new ReaderThread;
            } catch (const std::system_error &) {
                return nullptr;
            }
        }();
        return thread;
    }

    void loop()
    {
        std::unique_lock lock(m_mutex);
        for (;;) {
            if (!m_job) {
                // One job often follows another within a millisecond (a parse's second
                // part, then halves of its validation, then of its freeing): spinning that
                // long saves being put to sleep and woken, which takes 30 to 100
                // microseconds in a virtual machine.
                lock.unlock();
                spinUntil(m_pending, std::chrono::microseconds(1000));
                lock.lock();
            }
            m_wake.wait(lock, [this] { return bool(m_job); });
            std::function<void()> job = std::move(m_job);
            m_job = nullptr;
            m_pending.store(false, std::memory_order_relaxed);
            lock.unlock();
            job();
            lock.lock();
            m_busy = false;
        }
    }

    std::mutex m_mutex;
    std::condition_variable m_wake;
    std::function<void()> m_job;
    std::atomic<bool> m_pending{false}; ///< a job is waiting: for spinning without the mutex
    bool m_busy = false;
};

XmlEnd endOf(const XmlReader &reader, qsizetype shift)
{
    const QXmlStreamReader &r = reader.xml;
    XmlEnd e;
    e.attributeFlood = reader.attributeFlood;
    e.hasError = r.hasError();
    e.error = r.error();
    e.errorString = r.errorString();
    e.offset = qsizetype(r.characterOffset()) + shift;
    return e;
}

} // namespace

XmlTokenStream::XmlTokenStream(const QString &text, QByteArrayView utf8, int entityExpansionLimit,
                               int maxAttributes, bool threaded, qsizetype shift,
                               QByteArrayView prefix)
    : m_text(text), m_utf8(utf8), m_prefix(prefix), m_entityExpansionLimit(entityExpansionLimit),
      m_maxAttributes(maxAttributes), m_shift(shift), m_threaded(threaded), m_prevEnd(shift)
{
    if (m_threaded && !ReaderThread::tryRun([this] { produce(); })) {
        try {
            m_thread = std::thread([this] { produce(); });
        } catch (const std::system_error &) {
            m_threaded = false; // no thread to be had: read on this one
        }
    }
    if (!m_threaded)
        m_reader = std::make_unique<XmlReader>(m_text, m_utf8, m_prefix, m_entityExpansionLimit,
                                               m_maxAttributes, m_shift);
}

XmlTokenStream::~XmlTokenStream()
{
    stop();
    if (m_threaded) {
        // The reader is done with this stream once it says so.
        std::unique_lock lock(m_mutex);
        m_ready.wait(lock, [this] { return m_done; });
    }
    if (m_thread.joinable()) m_thread.join();
}

void XmlTokenStream::stop()
{
    m_stop = true;
    m_finished = true;
    if (m_threaded) {
        std::lock_guard lock(m_mutex);
        m_room.notify_all();
    }
}

const XmlToken *XmlTokenStream::next()
{
    if (m_finished) return nullptr;
    if (!m_threaded) {
        QXmlStreamReader &r = m_reader->xml;
        if (r.atEnd()) {
            m_end = endOf(*m_reader, m_shift);
            m_finished = true;
            return nullptr;
        }
        r.readNext();
        m_strings.clear();
        takeToken(r, m_shift, m_prevEnd, m_token, m_strings);
        m_prevEnd = m_token.end;
        return &m_token;
    }
    if (m_next < m_chunk.tokens.size()) return &m_chunk.tokens[m_next++];
    std::unique_lock lock(m_mutex);
    if (!m_chunk.tokens.empty()) {
        m_spare.push_back(std::move(m_chunk));
        m_chunk = {};
    }
    m_ready.wait(lock, [this] { return !m_queue.empty() || m_done; });
    if (m_queue.empty()) {
        m_finished = true;
        return nullptr; // m_end was set by the reader before m_done
    }
    m_chunk = std::move(m_queue.front());
    m_queue.pop_front();
    m_room.notify_one();
    m_next = 0;
    return &m_chunk.tokens[m_next++];
}

void XmlTokenStream::produce()
{
    auto reader = std::make_unique<XmlReader>(m_text, m_utf8, m_prefix, m_entityExpansionLimit,
                                              m_maxAttributes, m_shift);
    QXmlStreamReader *r = &reader->xml;
    qsizetype prevEnd = m_shift;
    Chunk chunk;
    size_t chunkTokens = kFirstChunkTokens;
    chunk.tokens.resize(chunkTokens);
    size_t filled = 0;
    auto publish = [&] {
        chunk.tokens.resize(filled);
        std::unique_lock lock(m_mutex);
        m_room.wait(lock, [this] { return m_queue.size() < kMaxQueued || m_stop; });
        m_queue.push_back(std::move(chunk));
        if (!m_spare.empty()) {
            chunk = std::move(m_spare.back());
            m_spare.pop_back();
        } else {
            chunk = {};
        }
        lock.unlock();
        m_ready.notify_one();
        // Larger chunks while much is left, smaller ones towards the end, so that the
        // builder has little left to do once the reader is done (a token is some 30
        // characters).
        const size_t remaining = size_t(std::max<qsizetype>(0, m_text.size() - prevEnd));
        chunkTokens =
            std::clamp(remaining / 128, kFirstChunkTokens, std::min(2 * chunkTokens, kChunkTokens));
        chunk.tokens.resize(chunkTokens);
        chunk.strings.clear();
        filled = 0;
    };
    while (!r->atEnd() && !m_stop) {
        r->readNext();
        takeToken(*r, m_shift, prevEnd, chunk.tokens[filled], chunk.strings);
        prevEnd = chunk.tokens[filled].end;
        if (++filled == chunkTokens) publish();
    }
    if (filled > 0 && !m_stop) publish();
    const XmlEnd end = endOf(*reader, m_shift);
    reader.reset();
    chunk = {};
    // The last touch of the stream: its owner may destroy it once m_done is seen.
    std::lock_guard lock(m_mutex);
    m_end = end;
    m_done = true;
    m_ready.notify_all();
}

qsizetype findAttributeFlood(QByteArrayView text, int max)
{
    return findFlood(text.data(), text.size(), max);
}

qsizetype findAttributeFlood(QStringView text, int max)
{
    return findFlood(text.utf16(), text.size(), max);
}

bool runElsewhere(std::function<void()> job)
{
    if (ReaderThread::tryRun(job)) return true;
    try {
        std::thread(std::move(job)).detach();
        return true;
    } catch (const std::system_error &) {
        return false;
    }
}

std::optional<XmlSplit> findSplit(QByteArrayView utf8, qsizetype target)
{
    const char *const b = utf8.data();
    const qsizetype n = utf8.size();
    auto find = [&](QByteArrayView what, qsizetype from) { return utf8.indexOf(what, from); };
    auto findChar = [&](char c, qsizetype from) -> qsizetype {
        if (from >= n) return -1;
        const void *p = std::memchr(b + from, c, size_t(n - from));
        return p ? static_cast<const char *>(p) - b : -1;
    };
    struct Tag
    {
        qsizetype begin, end;
    };
    std::vector<Tag> open;
    qsizetype i = 0;
    for (;;) {
        const qsizetype lt = findChar('<', i);
        if (lt < 0 || lt + 1 >= n) return std::nullopt;
        const char c = b[lt + 1];
        if (c == '!') {
            const QByteArrayView rest = utf8.sliced(lt);
            qsizetype close = -1;
            if (rest.startsWith("<!--"))
                close = find("-->", lt + 4) + 3;
            else if (rest.startsWith("<![CDATA["))
                close = find("]]>", lt + 9) + 3;
            else
                return std::nullopt; // a DOCTYPE, or markup the reader will reject
            if (close < 3) return std::nullopt;
            i = close;
            continue;
        }
        if (c == '?') {
            const qsizetype close = find("?>", lt + 2);
            if (close < 0) return std::nullopt;
            i = close + 2;
            continue;
        }
        if (c == '/') {
            const qsizetype gt = findChar('>', lt);
            if (gt < 0 || open.empty()) return std::nullopt;
            open.pop_back();
            i = gt + 1;
        } else {
            qsizetype j = lt + 1;
            while (j < n && b[j] != '>') {
                if (b[j] == '"' || b[j] == '\'') {
                    j = findChar(b[j], j + 1);
                    if (j < 0) return std::nullopt;
                }
                ++j;
            }
            if (j >= n) return std::nullopt;
            i = j + 1;
            if (b[j - 1] == '/') continue; // <empty/>: nothing stays open
            open.push_back({lt, i});
        }
        if (i >= target && !open.empty()) break;
    }
    // Byte positions to text indices, counted on from the last one.
    qsizetype units = 0, at = 0;
    auto unitsTo = [&](qsizetype to) {
        units += utf16Units(b + at, to - at);
        at = to;
        return units;
    };
    XmlSplit split;
    split.byteAt = i;
    qsizetype prefixBytes = 0, prefixChars = 0;
    for (const Tag &t : open) {
        const qsizetype begin = unitsTo(t.begin), end = unitsTo(t.end);
        split.openTags.push_back({begin, end});
        prefixBytes += t.end - t.begin;
        prefixChars += end - begin;
    }
    split.charAt = unitsTo(i);
    split.shift = split.charAt - prefixChars;
    split.prefix.reserve(prefixBytes);
    for (const Tag &t : open)
        split.prefix.append(b + t.begin, t.end - t.begin);
    split.rest = utf8.sliced(i);
    return split;
}

} // namespace mpml3d::detail
