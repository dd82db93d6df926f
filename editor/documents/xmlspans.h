#pragma once

// Where the elements and attributes of an XML text are, in UTF-16 offsets into the text, so
// that an edit can replace exactly one attribute value or one element and leave every other
// character (comments, order, indentation, quotes, entity references) as it was.

#include <QString>
#include <QStringView>

#include <vector>

namespace mpml3d::studio {

/// One attribute of a start tag.
struct XmlAttributeSpan
{
    QString name;
    qsizetype begin = 0;      ///< the whitespace before the name (removing [begin, end) is clean)
    qsizetype valueBegin = 0; ///< just inside the opening quote
    qsizetype valueEnd = 0;   ///< at the closing quote
    qsizetype end = 0;        ///< after the closing quote
    QChar quote = u'"';
};

/// One element.
struct XmlElementSpan
{
    QString name;
    qsizetype begin = 0;         ///< its '<'
    qsizetype attributesEnd = 0; ///< after the last attribute (or the name): where one is added
    qsizetype tagEnd = 0;        ///< after the start tag's '>' (or "/>")
    qsizetype end = 0;           ///< after the element: its end tag, or the start tag if empty
    bool empty = false;          ///< written as <Name .../>
    int parent = -1;             ///< index in XmlSpans::elements, -1 for the root
    std::vector<int> children;   ///< indices in XmlSpans::elements, in document order
    std::vector<XmlAttributeSpan> attributes; ///< in document order

    /// The attribute named `name`, nullptr when the element has none.
    const XmlAttributeSpan *attribute(QStringView name) const;
};

/// The elements of a text in document order (the root first).
struct XmlSpans
{
    std::vector<XmlElementSpan> elements;

    /// The children of `element` named `name`, in order.
    std::vector<int> children(int element, QStringView name) const;
};

/// Scans `text`. Returns false (and leaves `out` empty) when the text is not well-formed
/// XML; the format readers say why.
bool scanXml(const QString &text, XmlSpans &out);

/// `value` escaped for an attribute quoted with `quote`: &, <, the quote and the characters
/// that attribute value normalisation would turn into spaces (tab, newline, return).
QString escapeAttribute(const QString &value, QChar quote = u'"');

/// The shortest text that reads back (QString::toFloat) as exactly `v`: "0.3" rather than
/// "0.300000012"; "-0" keeps its sign. `v` must be finite.
QString formatNumber(float v);

/// The start of the line `position` is on, and whether only spaces and tabs lie between
/// it and `position`.
qsizetype lineStart(const QString &text, qsizetype position, bool *onlyIndent = nullptr);

} // namespace mpml3d::studio
