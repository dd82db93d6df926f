#pragma once

// Internal: XML character data and attribute values decoded as the reader decodes them
// (predefined and character entities, line ends), with the raw index of each character.

#include <QChar>
#include <QStringView>

namespace mpml3d::detail {

/// The entity or character reference starting at raw[i] ('&'): its length in the raw
/// text and the code point it stands for, or 0 when it is none this parser decodes.
qsizetype entityAt(QStringView raw, qsizetype i, char32_t *cp);

/// Decodes XML text as decodeXmlText() does, calling put(character, raw index) for each
/// decoded character.
template<typename Put> void forEachDecoded(QStringView raw, bool attribute, Put &&put)
{
    qsizetype i = 0;
    while (i < raw.size()) {
        const QChar c = raw[i];
        if (c == u'&') {
            char32_t cp = 0;
            if (const qsizetype length = entityAt(raw, i, &cp)) {
                if (QChar::requiresSurrogates(cp)) {
                    put(QChar(QChar::highSurrogate(cp)), i);
                    put(QChar(QChar::lowSurrogate(cp)), i);
                } else {
                    put(QChar(cp), i);
                }
                i += length;
                continue;
            }
        }
        if (c == u'\r') {
            put(attribute ? QChar(u' ') : QChar(u'\n'), i);
            i += (i + 1 < raw.size() && raw[i + 1] == u'\n') ? 2 : 1;
            continue;
        }
        put((attribute && (c == u'\n' || c == u'\t')) ? QChar(u' ') : c, i);
        ++i;
    }
}

} // namespace mpml3d::detail
