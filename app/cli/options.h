#pragma once

#include <QList>
#include <QString>
#include <QStringView>

#include <optional>

/// The one way the command line tool reads numbers from its arguments (`run --step`,
/// `render --fps`, `anim sample --at`, ...), so that every option refuses the same things
/// with the same kind of message.
namespace mpml3d::cli {

/// What a numeric option accepts: a finite number in [min, max], or (min, max] when
/// `minExclusive`; whole numbers only when `integer`. `what` says it in words for the
/// message, e.g. "the step in seconds".
struct NumberRange
{
    double min = 0;
    double max = 0;
    bool minExclusive = false;
    bool integer = false;
    const char *what = "a number";
};

/// Reads the value `text` of the option `option` (such as "--step"): ASCII digits with an
/// optional sign, fraction and exponent, and nothing else (no spaces, hex, "inf" or "nan",
/// no other scripts' digits), inside `range`. On anything else returns nullopt and sets
/// `error` to a message that names the option, what it takes and what was given, e.g.
/// "--step takes the step in seconds, a number greater than 0 and at most 1, not 'inf'".
std::optional<double> parseNumberOption(QStringView option, QStringView text,
                                        const NumberRange &range, QString &error);

/// A comma-separated list of such numbers (empty items are skipped); nullopt and `error`
/// on the first bad one or when the list is empty.
std::optional<QList<double>> parseNumberListOption(QStringView option, QStringView text,
                                                   const NumberRange &range, QString &error);

} // namespace mpml3d::cli
