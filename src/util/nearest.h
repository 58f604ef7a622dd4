/* The nearest of a list of names to a mistyped one, for "did you mean"
 * hints: Damerau-Levenshtein distance (insertions, deletions,
 * substitutions and swaps of neighbours, each 1). */
#ifndef ROLLCD_UTIL_NEAREST_H
#define ROLLCD_UTIL_NEAREST_H

#include <string.h>

/* Edit distance of a and b, capped at 9 (longer names than 63 characters
 * count as far). */
static inline int rcdNearest_Distance(const char *a, const char *b) {
    enum { MAX = 64, FAR = 9 };
    const size_t n = strlen(a), m = strlen(b);
    if (n >= MAX || m >= MAX) return FAR;
    int d[MAX][MAX];
    for (size_t i = 0; i <= n; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= m; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= n; i++)
        for (size_t j = 1; j <= m; j++) {
            const int cost = a[i - 1] != b[j - 1];
            int best = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < best) best = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + cost < best) best = d[i - 1][j - 1] + cost;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && d[i - 2][j - 2] + 1 < best)
                best = d[i - 2][j - 2] + 1;
            d[i][j] = best;
        }
    return d[n][m] < FAR ? d[n][m] : FAR;
}

/* A hint is worth giving within this distance: a third of the name, at
 * least 1 and at most 3. */
static inline int rcdNearest_Reach(const char *name) {
    const int third = (int)(strlen(name) / 3);
    return third < 1 ? 1 : third > 3 ? 3 : third;
}

#endif
