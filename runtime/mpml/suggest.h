#pragma once

#include <QString>
#include <QStringList>

namespace mpml3d {

/// Damerau-Levenshtein distance (adjacent transpositions count 1), case-insensitive
/// for letters whose case differs only (which costs 0.5, rounded down via doubling).
int editDistance(QStringView a, QStringView b);

/// The candidate closest to `word`, if it is close enough to be what the author meant
/// (a case-only difference, or a distance of at most a third of the word's length, and
/// at least 1); otherwise an empty string.
QString closestMatch(QStringView word, const QStringList &candidates);

/// " (did you mean 'x'?)" or an empty string.
QString didYouMean(QStringView word, const QStringList &candidates);

} // namespace mpml3d
