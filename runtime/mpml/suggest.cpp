#include "suggest.h"

#include <algorithm>
#include <vector>

namespace mpml3d {

int editDistance(QStringView a, QStringView b)
{
    // Costs doubled: a case-only difference costs 1, anything else 2.
    const qsizetype n = a.size(), m = b.size();
    std::vector<int> prev2(size_t(m + 1)), prev(size_t(m + 1)), cur(size_t(m + 1));
    for (qsizetype j = 0; j <= m; ++j)
        prev[size_t(j)] = int(2 * j);
    for (qsizetype i = 1; i <= n; ++i) {
        cur[0] = int(2 * i);
        for (qsizetype j = 1; j <= m; ++j) {
            const QChar x = a[i - 1], y = b[j - 1];
            const int sub = x == y ? 0 : (x.toLower() == y.toLower() ? 1 : 2);
            int v =
                std::min({prev[size_t(j)] + 2, cur[size_t(j - 1)] + 2, prev[size_t(j - 1)] + sub});
            if (i > 1 && j > 1 && x == b[j - 2] && a[i - 2] == y)
                v = std::min(v, prev2[size_t(j - 2)] + 2);
            cur[size_t(j)] = v;
        }
        std::swap(prev2, prev);
        std::swap(prev, cur);
    }
    return prev[size_t(m)];
}

QString closestMatch(QStringView word, const QStringList &candidates)
{
    QString best;
    int bestDistance = INT_MAX;
    for (const QString &c : candidates) {
        const int d = editDistance(word, c);
        if (d < bestDistance) {
            bestDistance = d;
            best = c;
        }
    }
    if (best.isEmpty() || bestDistance == 0) return {};
    // bestDistance is doubled; allow up to a third of the length, at least one edit.
    const int allowed = std::max<int>(2, int(2 * std::max(word.size(), best.size()) / 3));
    return bestDistance <= allowed ? best : QString();
}

QString didYouMean(QStringView word, const QStringList &candidates)
{
    const QString m = closestMatch(word, candidates);
    return m.isEmpty() ? QString() : QStringLiteral(" (did you mean '%1'?)").arg(m);
}

} // namespace mpml3d
