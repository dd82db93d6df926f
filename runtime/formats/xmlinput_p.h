#pragma once

// Private to the format readers: a QXmlStreamReader wrapper that knows where each element and
// attribute starts, checks attributes against the allowed ones, converts numbers, vectors and
// booleans, and reads the bulk number text of mesh and animation files. The first problem
// is recorded as a FormatError and every later call fails, so readers simply return false.

#include "formats/nativeformats.h"

#include <QString>
#include <QStringView>
#include <QXmlStreamReader>

#include <cstdint>
#include <functional>
#include <initializer_list>
#include <string>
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
    /// each token's index, text and document offset and returns false after reporting an
    /// error. `count` is the number of tokens.
    bool readTokens(const std::function<bool(qsizetype, QStringView, qint64)> &onToken,
                    qsizetype &count);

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

    /// Token conversions used with readTokens(); they report at `offset`.
    bool toFloat(QStringView token, qint64 offset, float &out, const char *what);
    bool toIndex(QStringView token, qint64 offset, std::uint32_t &out, const char *what);

    /// 1-based line and column of a document offset.
    void place(qint64 offset, int &line, int &column) const;

private:
    bool readNext();
    bool readerError();

    QString m_text;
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

} // namespace mpml3d::formats::detail
