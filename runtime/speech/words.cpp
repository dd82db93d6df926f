#include "speech/words.h"

#include <QString>

namespace mpml3d::speech {

namespace {

// The word rules of utteranceWords(), with ASCII fast paths.
inline bool isWordSpace(QChar c)
{
    const char16_t u = c.unicode();
    return u < 128 ? (u == ' ' || (u >= '\t' && u <= '\r')) : c.isSpace();
}

inline bool isWordLetter(QChar c)
{
    const char16_t u = c.unicode();
    return u < 128 ? (((u | 0x20) >= 'a' && (u | 0x20) <= 'z') || (u >= '0' && u <= '9'))
                   : c.isLetterOrNumber();
}

template<typename F> inline void forEachWord(QStringView text, F &&f)
{
    qsizetype i = 0;
    const qsizetype n = text.size();
    while (i < n) {
        while (i < n && isWordSpace(text[i]))
            ++i;
        const qsizetype begin = i;
        bool hasLetter = false;
        while (i < n && !isWordSpace(text[i])) {
            hasLetter = hasLetter || isWordLetter(text[i]);
            ++i;
        }
        if (hasLetter) f(begin, i);
    }
}

} // namespace

qsizetype utteranceWordCount(QStringView text)
{
    qsizetype count = 0;
    forEachWord(text, [&](qsizetype, qsizetype) { ++count; });
    return count;
}

QList<std::pair<qsizetype, qsizetype>> utteranceWords(QStringView text)
{
    QList<std::pair<qsizetype, qsizetype>> words;
    forEachWord(text, [&](qsizetype begin, qsizetype end) { words.append({begin, end}); });
    return words;
}

} // namespace mpml3d::speech
