/* A shear test's own state (rollcd/experiment.h, rcdShearTest): the
 * packing report, the protocol's state and the measurements, as one byte
 * image for a checkpoint. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/experiment.h"
#include "util/byte_image.h"

static const char TEST_MAGIC[8] = {'R', 'C', 'D', 'S', 'T', 'E', 'S', 'T'};
enum { TEST_VERSION = 1 };

static void put_state(rcdByteWriter *w, const rcdShearState *s) {
    const double values[] = {s->wall_velocity, s->initial_height, s->strain, s->ratio_sum,
                             s->rate_sum,      s->height_sum,     s->max_overlap, s->max_residual,
                             s->max_disk_speed};
    rcdBytes_PutDoubles(w, values, 9);
    const int64_t counts[] = {s->steps,           s->steady_steps,        s->sweeps_at_start,
                              s->nonconverged_at_start, s->nonconverged_streak, s->detached_streak,
                              s->closing_rounds};
    for (int k = 0; k < 7; k++) rcdBytes_PutInt(w, counts[k]);
}

static bool get_state(rcdByteReader *r, rcdShearState *s) {
    double v[9];
    rcdBytes_GetDoubles(r, v, 9);
    int64_t c[7];
    for (int k = 0; k < 7; k++) c[k] = rcdBytes_GetInt(r);
    *s = (rcdShearState){.wall_velocity = v[0], .initial_height = v[1], .strain = v[2], .ratio_sum = v[3],
                         .rate_sum = v[4], .height_sum = v[5], .max_overlap = v[6], .max_residual = v[7], .max_disk_speed = v[8],
                         .steps = c[0], .steady_steps = c[1], .sweeps_at_start = c[2], .nonconverged_at_start = c[3],
                         .nonconverged_streak = c[4], .detached_streak = c[5], .closing_rounds = c[6]};
    bool ok = true;
    for (int k = 0; k < 9; k++) ok = ok && isfinite(v[k]);
    for (int k = 0; k < 7; k++) ok = ok && c[k] >= 0;
    return ok && v[1] > 0.0;
}

static void put_packing(rcdByteWriter *w, const rcdPackingReport *p) {
    const double values[] = {p->mean_diameter, p->box_width, p->deposited_height, p->initial_solid_fraction,
                             p->solid_fraction};
    rcdBytes_PutDoubles(w, values, 5);
    rcdBytes_PutInt(w, p->disk_count);
    rcdBytes_PutInt(w, p->settle_steps);
    rcdBytes_PutInt(w, p->settle_nonconverged_steps);
    rcdBytes_PutInt(w, p->settled);
}

static bool get_packing(rcdByteReader *r, rcdPackingReport *p) {
    double v[5];
    rcdBytes_GetDoubles(r, v, 5);
    const int64_t disks = rcdBytes_GetInt(r), steps = rcdBytes_GetInt(r), nonconverged = rcdBytes_GetInt(r),
                  settled = rcdBytes_GetInt(r);
    *p = (rcdPackingReport){.disk_count = (int)(disks >= 0 && disks <= INT32_MAX ? disks : 0),
                            .mean_diameter = v[0], .box_width = v[1], .deposited_height = v[2],
                            .initial_solid_fraction = v[3], .solid_fraction = v[4],
                            .settle_steps = (int)(steps >= 0 && steps <= INT32_MAX ? steps : 0),
                            .settle_nonconverged_steps = nonconverged, .settled = settled == 1};
    bool ok = disks >= 1 && disks <= INT32_MAX && steps >= 0 && steps <= INT32_MAX && nonconverged >= 0 &&
              (settled == 0 || settled == 1);
    for (int k = 0; k < 5; k++) ok = ok && isfinite(v[k]);
    return ok && v[0] > 0.0 && v[1] > 0.0;
}

rcdStatus rcdShearTest_Save(const rcdShearTest *test, uint8_t **image, size_t *size) {
    if (!test || !image || !size) return RCD_ERR_INVALID_ARGUMENT;
    uint8_t *measurement = NULL;
    size_t measurement_size = 0;
    const rcdStatus status = rcdShearMeasurement_Save(&test->measurement, &measurement, &measurement_size);
    if (status != RCD_OK) return status;
    rcdByteWriter w = {0};
    rcdBytes_Put(&w, TEST_MAGIC, sizeof TEST_MAGIC);
    rcdBytes_PutInt(&w, TEST_VERSION);
    put_packing(&w, &test->packing);
    put_state(&w, &test->state);
    rcdBytes_PutInt(&w, (int64_t)measurement_size);
    rcdBytes_Put(&w, measurement, measurement_size);
    free(measurement);
    rcdBytes_Seal(&w);
    if (w.failed) {
        rcdBytes_Free(&w);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    *image = w.data;
    *size = w.size;
    return RCD_OK;
}

bool rcdShearTest_Load(rcdShearTest *test, const rcdShearMeasurementDef *def, const uint8_t *image, size_t size) {
    rcdByteReader r;
    if (!test || !def || !rcdBytes_Open(&r, image, size)) return false;
    char magic[sizeof TEST_MAGIC];
    rcdBytes_Get(&r, magic, sizeof magic);
    if (r.failed || memcmp(magic, TEST_MAGIC, sizeof magic) != 0 || rcdBytes_GetInt(&r) != TEST_VERSION) return false;
    if (!get_packing(&r, &test->packing) || !get_state(&r, &test->state)) return false;
    rcdShearMeasurementDef measured = *def;
    measured.mean_diameter = test->packing.mean_diameter;
    const int64_t measurement_size = rcdBytes_GetInt(&r);
    if (r.failed || measurement_size <= 0 || (uint64_t)measurement_size != rcdBytes_Remaining(&r)) return false;
    return rcdShearMeasurement_Init(&test->measurement, &measured) == RCD_OK &&
           rcdShearMeasurement_Load(&test->measurement, r.data + r.offset, (size_t)measurement_size);
}
