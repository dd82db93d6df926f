#include "visemes.h"

namespace mpml3d::speech {

Viseme visemeOf(const QString &ipa)
{
    const QString p = ipa.trimmed();
    if (p.isEmpty()) return {QStringLiteral("mouthOpen"), 0};
    const QChar c = p.front();
    auto in = [&c](const char16_t *set) { return QStringView(set).contains(c); };
    if (in(u"mbp")) return {QStringLiteral("viseme_MBP"), 1};
    if (in(u"fv")) return {QStringLiteral("viseme_FV"), 1};
    if (p.startsWith(u"aʊ") || p.startsWith(u"əʊ") || p.startsWith(u"oʊ") || in(u"oɔɒ"))
        return {QStringLiteral("viseme_O"), 1};
    if (in(u"uʊw")) return {QStringLiteral("viseme_U"), 1};
    if (in(u"aɑæʌɐ")) return {QStringLiteral("viseme_A"), 1};
    if (in(u"eɛəɜ")) return {QStringLiteral("viseme_E"), 0.8f};
    if (in(u"iɪj")) return {QStringLiteral("viseme_I"), 0.8f};
    return {QStringLiteral("mouthOpen"), 0.25f};
}

} // namespace mpml3d::speech
