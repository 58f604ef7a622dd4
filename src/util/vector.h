/* Small dense-vector helpers shared by the problem module and the CLI's
 * error breakdown, so that both report the very same norms. */
#ifndef ROLLCD_UTIL_VECTOR_H
#define ROLLCD_UTIL_VECTOR_H

#include <math.h>
#include <stdint.h>

/* Euclidean norm, summed in index order (the order Siconos's error uses). */
static inline double rcdVector_Norm(const double *x, int64_t n) {
    double sum = 0.0;
    for (int64_t i = 0; i < n; i++) sum += x[i] * x[i];
    return sqrt(sum);
}

#endif
