#include "document.h"
#include "parser.h"

#include <algorithm>

namespace mpml3d {

Document::~Document()
{
    // The parsed scripts in the arena are not destroyed (store()); these strings are all
    // they hold outside it.
    for (QString *s : m_ownedStrings)
        *s = QString();
}

const Attribute *Element::attribute(QStringView n) const
{
    for (const Attribute &a : attributes)
        if (a.isNamed(n)) return &a;
    return nullptr;
}

QString Element::attributeValue(QStringView n, const QString &fallback) const
{
    const Attribute *a = attribute(n);
    return a ? a->value.toString() : fallback;
}

bool Element::hasNonBlankText() const
{
    return std::any_of(text.begin(), text.end(), [](QChar c) { return !c.isSpace(); });
}

qsizetype Document::textToSource(const Element &e, qsizetype i) const
{
    if (e.textSegments.empty()) return e.startTag.end;
    auto it =
        std::upper_bound(e.textSegments.begin(), e.textSegments.end(), i,
                         [](qsizetype v, const TextSegment &s) { return v < s.decodedBegin; });
    const TextSegment &seg = it == e.textSegments.begin() ? e.textSegments.front() : *(it - 1);
    const qsizetype offset = std::max<qsizetype>(0, i - seg.decodedBegin);
    if (seg.verbatim) return std::min<qsizetype>(seg.raw.begin + offset, seg.raw.end);
    std::vector<qsizetype> map;
    decodeXmlText(QStringView(text).sliced(seg.raw.begin, seg.raw.end - seg.raw.begin), false,
                  &map);
    return seg.raw.begin + map[size_t(std::min<qsizetype>(offset, qsizetype(map.size()) - 1))];
}

qsizetype Document::valueToSource(const Attribute &a, qsizetype i) const
{
    const QStringView raw =
        QStringView(text).sliced(a.valueSpan.begin, a.valueSpan.end - a.valueSpan.begin);
    if (raw.size() == a.value.size() && !raw.contains(u'&'))
        return a.valueSpan.begin + std::clamp<qsizetype>(i, 0, raw.size());
    std::vector<qsizetype> map;
    decodeXmlText(raw, true, &map);
    return a.valueSpan.begin + map[size_t(std::clamp<qsizetype>(i, 0, qsizetype(map.size()) - 1))];
}

Span Document::textSpan(const Element &e, Span d) const
{
    if (!d.isValid()) return {};
    return {textToSource(e, d.begin), textToSource(e, d.end)};
}

Span Document::valueSpan(const Attribute &a, Span d) const
{
    if (!d.isValid()) return {};
    return {valueToSource(a, d.begin), valueToSource(a, d.end)};
}

std::vector<int> Document::elementsNamed(QStringView n) const
{
    std::vector<int> out;
    for (size_t i = 0; i < elements.size(); ++i)
        if (elements[i].name == n) out.push_back(int(i));
    return out;
}

} // namespace mpml3d
