/* rcdStrainSchedule_Next: the first multiple of the step strictly above
 * the strain, also where the quotient rounds to a whole number either way. */
#include <math.h>

#include "check.h"
#include "rollcd/lab.h"

int main(void) {
    CHECK(rcdStrainSchedule_Next(0.0, 0.01) == 0.01);
    CHECK(rcdStrainSchedule_Next(0.029992, 0.01) == 0.03);
    CHECK(rcdStrainSchedule_Next(0.03, 0.01) > 0.03 && rcdStrainSchedule_Next(0.03, 0.01) < 0.0400001);
    CHECK(rcdStrainSchedule_Next(0.0300000001, 0.01) > 0.0300000001);
    /* Just below a multiple: 0.03 / 0.01 may round up to 3, the next is still 0.03's. */
    const double below = nextafter(0.03, 0.0);
    const double next = rcdStrainSchedule_Next(below, 0.01);
    CHECK(next > below && next - 0.01 <= below);
    /* Every multiple in turn, from a walk of uneven steps. */
    double strain = 0.0, target = rcdStrainSchedule_Next(0.0, 0.005);
    int crossed = 0;
    for (int k = 0; k < 100000; k++) {
        strain += 1.3e-6 * (1.0 + 0.5 * sin(k));
        if (strain >= target) {
            crossed++;
            CHECK(strain - target < 2e-6);
            target = rcdStrainSchedule_Next(strain, 0.005);
        }
    }
    CHECK(crossed == (int)floor(strain / 0.005));
    CHECK(isinf(rcdStrainSchedule_Next(0.1, 0.0)) && isinf(rcdStrainSchedule_Next(0.1, -1.0)));
    return check_report("test_strain_schedule");
}
