#include "helptopic.h"

namespace mpml3d::editor {

namespace {

bool isNameChar(QChar c)
{
    return c.isLetterOrNumber() || c == u'_' || c == u'-' || c == u':';
}

} // namespace

HelpTopic helpTopicAt(const QString &text, qsizetype offset)
{
    HelpTopic topic;
    offset = std::clamp<qsizetype>(offset, 0, text.size());
    qsizetype begin = offset, end = offset;
    while (begin > 0 && isNameChar(text[begin - 1]))
        --begin;
    while (end < text.size() && isNameChar(text[end]))
        ++end;
    if (begin == end) return topic;
    topic.name = text.mid(begin, end - begin);
    // Inside a tag: after a '<' that no '>' closed.
    const qsizetype open = text.lastIndexOf(u'<', begin > 0 ? begin - 1 : 0);
    const qsizetype close = begin > 0 ? text.lastIndexOf(u'>', begin - 1) : -1;
    const bool inTag = open >= 0 && open > close;
    if (inTag) {
        qsizetype nameBegin = open + 1;
        if (nameBegin < text.size() && (text[nameBegin] == u'/' || text[nameBegin] == u'?'))
            ++nameBegin;
        qsizetype nameEnd = nameBegin;
        while (nameEnd < text.size() && isNameChar(text[nameEnd]))
            ++nameEnd;
        const QString element = text.mid(nameBegin, nameEnd - nameBegin);
        if (begin == nameBegin) {
            topic.kind = HelpTopic::Kind::Element;
            return topic;
        }
        // In an attribute's value when an odd number of quotes lies between the tag's
        // start and the word.
        const QStringView before = QStringView(text).mid(open, begin - open);
        const bool inValue = (before.count(u'"') % 2) == 1 || (before.count(u'\'') % 2) == 1;
        if (!inValue) {
            qsizetype after = end;
            while (after < text.size() && text[after].isSpace())
                ++after;
            if (after < text.size() && text[after] == u'=') {
                topic.kind = HelpTopic::Kind::Attribute;
                topic.element = element;
                return topic;
            }
        }
    }
    // A command: NAME.command( ... ; the dot is not a name character, so the word is the
    // command alone.
    qsizetype after = end;
    while (after < text.size() && text[after].isSpace())
        ++after;
    if (begin > 0 && text[begin - 1] == u'.' && after < text.size() && text[after] == u'(') {
        qsizetype ownerBegin = begin - 1;
        while (ownerBegin > 0 && isNameChar(text[ownerBegin - 1]))
            --ownerBegin;
        topic.kind = HelpTopic::Kind::Command;
        topic.element = text.mid(ownerBegin, begin - 1 - ownerBegin);
        return topic;
    }
    topic.kind = HelpTopic::Kind::Word;
    return topic;
}

} // namespace mpml3d::editor
