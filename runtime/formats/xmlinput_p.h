#pragma once

// Private to the format readers: a QXmlStreamReader wrapper that knows where each element and
// attribute starts, checks attributes against the allowed ones, converts numbers, vectors and
// booleans, and reads the bulk number text of mesh and animation files. The first problem
// is recorded as a FormatError and every later call fails, so readers simply return false.
//
// Bulk number text is read from the file's UTF-8 bytes with std::from_chars. In a file of
// ASCII text without comments, CDATA sections, DTDs or processing instructions (what the
// writers write), each long run of number text between two tags is handed to the
// QXmlStreamReader as a one-character placeholder, so that the reader does not scan it;
// offsets and errors are those of the file as it is.

#include "formats/nativeformats.h"

#include <QString>
#include <QStringView>
#include <QXmlStreamReader>

#include <charconv>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace mpml3d::formats::detail {

/// Limits on hostile input: a file holding more than these is refused.
inline constexpr qsizetype kMaxNumbers = 10'000'000; ///< numbers in one file
inline constexpr qsizetype kMaxElements = 1'000'000; ///< elements in one file
inline constexpr qint64 kMaxFileSize = 128ll << 20;  ///< bytes of one file

/// The XML text of a file, read with positions.
class XmlInput
{
public:
    XmlInput(const QByteArray &xml, const QString &fileName, FormatErrors &errors);

    const QString &fileName() const { return m_fileName; }
    bool failed() const { return m_failed; }

    /// Reads up to the root element and checks its name and `version="1"`.
    bool readRoot(QLatin1StringView name);
    /// After the root element ended: the rest of the document must be well-formed.
    bool finish();

    /// Advances to the next child element of the current element. Returns false when the
    /// current element ends, or on an error (see failed()). Text other than whitespace is
    /// an error.
    bool nextChild();
    /// The current element must end without children or text.
    bool endEmpty();
    /// Reads the text of the current element up to its end (a <Doc>). Child elements are
    /// errors.
    bool readText(std::string &out);
    /// Reads the text of the current element as whitespace-separated tokens; `onToken` gets
    /// each token's index, text (ASCII bytes; other characters read as 0x80) and document
    /// offset and returns false after reporting an error. `count` is the number of tokens.
    template<class OnToken> bool readTokens(OnToken &&onToken, qsizetype &count);
    /// Skips the current element with everything in it.
    bool skipElement();

    QStringView name() const { return m_reader.qualifiedName(); }
    /// Document offset of the current element's '<'.
    qint64 elementOffset() const { return m_elementOffset; }
    /// Document offset of attribute `attr` of the current element, the element's when absent.
    qint64 attributeOffset(QStringView attr) const;

    /// Every attribute of the current element must be one of `names`.
    bool allowAttributes(std::initializer_list<QLatin1StringView> names);
    bool has(QLatin1StringView attr) const { return m_reader.attributes().hasAttribute(attr); }
    /// Reads attribute `attr`. When it is absent, `out` is left alone and the result is
    /// true unless `required`.
    bool string(QLatin1StringView attr, std::string &out, bool required);
    bool number(QLatin1StringView attr, float &out, bool required);
    /// A vector of exactly `n` numbers (`n` < 0: any count, at most 1000); `what` names the
    /// components for the message ("x y z").
    bool vector(QLatin1StringView attr, float *out, int n, const char *what, bool required);
    bool vector(QLatin1StringView attr, std::vector<float> &out, bool required);
    /// "true" or "false".
    bool boolean(QLatin1StringView attr, bool &out);

    /// Records an error at a document offset (-1: no place) and fails.
    bool error(qint64 offset, const QString &message);
    bool errorAtElement(const QString &message) { return error(m_elementOffset, message); }
    bool errorAtAttribute(QStringView attr, const QString &message)
    {
        return error(attributeOffset(attr), message);
    }
    bool errorAtAttribute(QLatin1StringView attr, const QString &message)
    {
        return error(attributeOffset(QString(attr)), message);
    }
    /// "unknown element <X> in <Y>; allowed: ..." at the current element.
    bool unknownElement(QLatin1StringView parent, const char *allowed);

    /// Token conversions used with readTokens(); they report at `offset`. They accept what
    /// QString::toFloat and toULongLong accept (a leading '+' too) and give the same values.
    bool toFloat(std::string_view token, qint64 offset, float &out, const char *what)
    {
        if (parseFloat(token, out)) [[likely]]
            return true;
        return badFloat(token, offset, what);
    }
    bool toIndex(std::string_view token, qint64 offset, std::uint32_t &out, const char *what)
    {
        if (parseIndex(token, out)) [[likely]]
            return true;
        return badIndex(token, offset, what);
    }
    /// The conversions themselves: false when `token` is not a finite float (in range) or
    /// an index below 2^32.
    static bool parseFloat(std::string_view token, float &out);
    static bool parseIndex(std::string_view token, std::uint32_t &out);

    /// 1-based line and column of a document offset.
    void place(qint64 offset, int &line, int &column) const;

private:
    bool readNext();
    bool readerError();
    /// The text of the current Characters token: ASCII bytes (characters beyond ASCII as
    /// 0x80, one byte per UTF-16 unit), where it starts in the document and whether its
    /// offsets are exact (no entity or CDATA changed it).
    void currentText(std::string_view &chars, qint64 &start, bool &exact);
    /// The document's text at a token that currentText() gave, for messages.
    QString tokenText(std::string_view token) const;
    bool badFloat(std::string_view token, qint64 offset, const char *what);
    bool badIndex(std::string_view token, qint64 offset, const char *what);
    /// Finds the runs of number text and builds m_readerText (see the header comment).
    void collapseNumberRuns();
    /// A document offset from one of the reader's (which reads m_readerText).
    qint64 toDocument(qint64 readerOffset) const;

    /// A run of number text between two tags, given to the reader as one character.
    struct Run
    {
        qint64 readerAt = 0;   ///< the placeholder's offset in m_readerText
        qint64 documentAt = 0; ///< where the run starts in the document
        qint64 length = 0;     ///< in characters (bytes: the file is ASCII)
        qint64 shiftAfter = 0; ///< document offset minus reader offset after the placeholder
    };
    std::vector<Run> m_runs;
    size_t m_nextRun = 0;   ///< runs before it lie before the reader's position
    QByteArray m_bytes;     ///< the file as given
    qint64 m_byteShift = 0; ///< byte offset minus document offset (3 after a BOM)
    QString m_readerText;   ///< what the reader reads: the text with the runs collapsed
    std::string m_narrow;   ///< the current token's text as bytes, when not from m_bytes
    QString m_narrowSource; ///< the text m_narrow was made from
    /// The document as text, converted from the bytes when first needed (a reader of
    /// collapsed text needs it only for messages).
    const QString &text() const;
    mutable QString m_text;
    mutable bool m_haveText = false;
    bool m_ascii = false; ///< the file is ASCII (after a BOM)
    QString m_fileName;
    FormatErrors &m_errors;
    QXmlStreamReader m_reader;
    qint64 m_prevEnd = 0;       ///< offset where the last token ended
    qint64 m_elementOffset = 0; ///< '<' of the current element
    qsizetype m_elements = 0;
    qsizetype m_numbers = 0;
    bool m_failed = false;
    mutable std::vector<qint64> m_lineStarts;
};

template<class OnToken> bool XmlInput::readTokens(OnToken &&onToken, qsizetype &count)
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
        std::string_view text;
        qint64 start = 0;
        bool exact = false;
        currentText(text, start, exact);
        const char *p = text.data(), *const end = p + text.size();
        auto space = [](char c) { return c == ' ' || c == '\n' || c == '\t' || c == '\r'; };
        for (;;) {
            while (p < end && space(*p))
                ++p;
            if (p >= end) break;
            const char *q = p;
            while (q < end && !space(*q))
                ++q;
            const qint64 at = exact ? start + (p - text.data()) : start;
            if (++m_numbers > kMaxNumbers)
                return error(at, QStringLiteral("the file holds more than %1 numbers; split it")
                                     .arg(kMaxNumbers));
            if (!onToken(count, std::string_view(p, size_t(q - p)), at)) {
                m_failed = true; // onToken reported it
                return false;
            }
            ++count;
            p = q;
        }
    }
    return !m_failed;
}

} // namespace mpml3d::formats::detail
