#include <math.h>
#include <stddef.h>

#include "lab/random.h"
#include "rollcd/lab.h"

rcdStatus rcdSample_Diameters(uint64_t seed, int count, double d_min, double d_max,
                              double *diameters) {
    if (diameters == NULL || count < 1 || !isfinite(d_min) || !isfinite(d_max) ||
        !(d_min > 0.0) || !(d_min <= d_max)) {
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdRandom random;
    rcdRandom_Seed(&random, seed);
    /* Inverse of CDF(d) = (1/d_min - 1/d) / (1/d_min - 1/d_max): the
     * reciprocal diameter is uniform between 1/d_max and 1/d_min. */
    const double inverse_min = 1.0 / d_min;
    const double inverse_span = inverse_min - 1.0 / d_max;
    for (int k = 0; k < count; k++) {
        const double u = rcdRandom_Uniform(&random);
        const double d = 1.0 / (inverse_min - u * inverse_span);
        /* Rounding may step a hair outside; callers rely on the bounds. */
        diameters[k] = fmin(fmax(d, d_min), d_max);
    }
    return RCD_OK;
}
