#include "xmltext_p.h"

#include "parser.h"

namespace mpml3d {

namespace detail {

qsizetype entityAt(QStringView raw, qsizetype i, char32_t *cp)
{
    const qsizetype semi = raw.indexOf(u';', i);
    if (semi <= i || semi - i > 12) return 0;
    const QStringView name = raw.sliced(i + 1, semi - i - 1);
    char32_t v = 0;
    if (name == u"lt")
        v = '<';
    else if (name == u"gt")
        v = '>';
    else if (name == u"amp")
        v = '&';
    else if (name == u"quot")
        v = '"';
    else if (name == u"apos")
        v = '\'';
    else if (name.startsWith(u'#')) {
        bool ok = false;
        const uint n = name.startsWith(u"#x") ? name.sliced(2).toUInt(&ok, 16)
                                              : name.sliced(1).toUInt(&ok, 10);
        if (ok && n > 0 && n <= 0x10FFFF) v = n;
    }
    if (!v) return 0;
    *cp = v;
    return semi - i + 1;
}

} // namespace detail

QString decodeXmlText(QStringView raw, bool attribute, std::vector<qsizetype> *map)
{
    QString out(raw.size(), Qt::Uninitialized); // decoding never lengthens the text
    QChar *o = out.data();
    qsizetype n = 0;
    if (map) {
        map->clear();
        map->reserve(size_t(raw.size() + 1));
    }
    detail::forEachDecoded(raw, attribute, [&](QChar c, qsizetype from) {
        o[n++] = c;
        if (map) map->push_back(from);
    });
    if (map) map->push_back(raw.size());
    out.truncate(n);
    return out;
}

} // namespace mpml3d
