#include "options.h"

#include <charconv>
#include <cmath>
#include <string>

namespace mpml3d::cli {

namespace {

QString number(double v)
{
    return QString::number(v, 'g', 12);
}

QString rangeText(const NumberRange &r)
{
    const QString kind = r.integer ? QStringLiteral("a whole number") : QStringLiteral("a number");
    const QString low = r.minExclusive ? QStringLiteral("greater than %1").arg(number(r.min))
                                       : QStringLiteral("of %1 or more").arg(number(r.min));
    return QStringLiteral("%1, %2 %3 and at most %4")
        .arg(QString::fromUtf8(r.what), kind, low, number(r.max));
}

} // namespace

std::optional<double> parseNumberOption(QStringView option, QStringView text,
                                        const NumberRange &range, QString &error)
{
    const auto fail = [&](const QString &why) -> std::optional<double> {
        error = QStringLiteral("%1 takes %2, not '%3'%4").arg(option, rangeText(range), text, why);
        return std::nullopt;
    };
    // The grammar: [+-] digits [. digits] [(e|E) [+-] digits], or with digits after the
    // point only; from_chars checks it once the text is known to be plain ASCII.
    std::string ascii;
    ascii.reserve(size_t(text.size()));
    bool digit = false;
    for (const QChar c : text) {
        if (c.unicode() > 127)
            return fail(c.isDigit() ? QStringLiteral(" (write the digits 0-9)") : QString());
        const char a = char(c.unicode());
        if (!((a >= '0' && a <= '9') || a == '.' || a == 'e' || a == 'E' || a == '+' || a == '-'))
            return fail({});
        digit = digit || (a >= '0' && a <= '9');
        ascii += a;
    }
    if (!digit) return fail({});
    const char *b = ascii.data(), *e = b + ascii.size();
    if (*b == '+' && b + 1 != e && b[1] != '-') ++b;
    double v = 0;
    const auto [end, ec] = std::from_chars(b, e, v);
    if (ec == std::errc::result_out_of_range) return fail(QStringLiteral(" (out of range)"));
    if (ec != std::errc() || end != e || !std::isfinite(v)) return fail({});
    if (range.integer && v != std::floor(v)) return fail({});
    if (v < range.min || (range.minExclusive && v == range.min) || v > range.max) return fail({});
    return v;
}

std::optional<QList<double>> parseNumberListOption(QStringView option, QStringView text,
                                                   const NumberRange &range, QString &error)
{
    QList<double> out;
    for (const QStringView item : text.split(u',', Qt::SkipEmptyParts)) {
        const auto v = parseNumberOption(option, item, range, error);
        if (!v) return std::nullopt;
        out << *v;
    }
    if (out.isEmpty()) {
        parseNumberOption(option, text, range, error); // the message for what was given
        return std::nullopt;
    }
    return out;
}

} // namespace mpml3d::cli
