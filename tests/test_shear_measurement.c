/* The experiment's measurement accumulator (rollcd/experiment.h) on a
 * sheared 60-disk packing, observed every 50 steps:
 * - the series holds every observation, the averages only those from the
 *   steady start, and forces are pooled every pdf_strain of strain at the
 *   observation that crosses each multiple (WantsFrame, PoolFrame), every
 *   steady frame with 0;
 * - saved half-way and loaded into a fresh measurement, it ends with the
 *   uninterrupted one's averages, curves and PDF fits, bit for bit;
 * - a corrupted image is refused;
 * - the whole test (packing report, protocol state, measurements) comes
 *   back from its image as it was (rcdShearTest);
 * - Finish gives force levels with increasing xi, P(theta) normalised, and
 *   PDFs from the pooled forces. */
#include <string.h>

#include "check.h"
#include "rollcd/experiment.h"
#include "rollcd/lab.h"

enum { MAX_DISKS = 64, MAX_CONTACTS = 512, OBSERVATIONS = 24 };

typedef struct Recorder {
    rcdShearMeasurement *measurements[2]; /* observed alike; the second may be NULL */
    int observations;
    int save_at; /* the observation after which measurements[0] is saved */
    int skip;    /* observations not fed to the measurements (already in a loaded image) */
    uint8_t *image;
    size_t image_size;
    int failures;
} Recorder;

static int observe(const rcdWorld *world, const rcdShearProgress *p, void *user) {
    Recorder *r = user;
    static rcdDiskState disks[MAX_DISKS];
    static rcdContactData contacts[MAX_CONTACTS];
    const int n = rcdWorld_GetDisks(world, 0, MAX_DISKS, disks);
    const int nc = rcdWorld_GetContacts(world, 0, MAX_CONTACTS, contacts);
    const rcdWallState walls = rcdWorld_GetWallState(world);
    const rcdWorldDef *def = rcdWorld_GetDef(world);
    const rcdFrame frame = {disks, n, contacts, nc < MAX_CONTACTS ? nc : MAX_CONTACTS, def->box_width,
                            def->bottom_wall_y, walls.top_y};
    for (int k = 0; k < 2 && r->observations >= r->skip; k++) {
        if (!r->measurements[k]) continue;
        rcdSnapshotMeasures m;
        if (rcdShearMeasurement_WantsFrame(r->measurements[k], p->strain))
            r->failures += rcdShearMeasurement_PoolFrame(r->measurements[k], &frame, p->strain) != RCD_OK;
        r->failures += rcdShearMeasurement_Observe(r->measurements[k], &frame, p->strain, p->wall_ratio, &m) != RCD_OK;
    }
    r->observations++;
    if (r->observations == r->save_at)
        r->failures += rcdShearMeasurement_Save(r->measurements[0], &r->image, &r->image_size) != RCD_OK;
    return 0;
}

static bool same_results(const rcdShearMeasurement *a, const rcdShearMeasurement *b) {
    rcdShearResults ra, rb;
    const bool finished =
        rcdShearMeasurement_Finish(a, &ra) == RCD_OK && rcdShearMeasurement_Finish(b, &rb) == RCD_OK;
    bool same = finished && ra.level_count == rb.level_count &&
                memcmp(ra.xi, rb.xi, sizeof ra.xi) == 0 &&
                memcmp(ra.signed_anisotropy, rb.signed_anisotropy, sizeof ra.signed_anisotropy) == 0 &&
                memcmp(ra.strong, rb.strong, sizeof ra.strong) == 0 &&
                memcmp(&ra.xi0, &rb.xi0, sizeof ra.xi0) == 0;
    for (int q = 0; same && q < RCD_QUANTITY_COUNT; q++)
        same = ra.pdf_ok[q] == rb.pdf_ok[q] && memcmp(&ra.alpha[q], &rb.alpha[q], sizeof(double)) == 0 &&
               memcmp(&ra.beta[q], &rb.beta[q], sizeof(double)) == 0 &&
               memcmp(ra.pdf_density[q], rb.pdf_density[q], (size_t)ra.pdf_bins * sizeof(double)) == 0;
    for (int k = 0; same && k < RCD_MEASURE_COUNT; k++) {
        const rcdMeanEstimate ea = rcdMeasureAverages_Get(&a->averages, (rcdMeasureId)k);
        const rcdMeanEstimate eb = rcdMeasureAverages_Get(&b->averages, (rcdMeasureId)k);
        /* Field by field: the struct's padding is not part of the value. */
        same = ea.count == eb.count && memcmp(&ea.mean, &eb.mean, sizeof ea.mean) == 0 &&
               memcmp(&ea.standard_error, &eb.standard_error, sizeof ea.standard_error) == 0 &&
               ea.error_defined == eb.error_defined && ea.batch_count == eb.batch_count &&
               ea.batch_size == eb.batch_size;
    }
    same = same && a->series_count == b->series_count && a->pooled_frames == b->pooled_frames &&
           memcmp(a->series_mu_star, b->series_mu_star, (size_t)a->series_count * sizeof(double)) == 0 &&
           a->pool.count == b->pool.count &&
           memcmp(a->pool.values[0], b->pool.values[0], (size_t)a->pool.count * sizeof(double)) == 0;
    rcdShearResults_Free(&ra);
    rcdShearResults_Free(&rb);
    return same;
}

static rcdWorld *sheared_packing(const rcdWorldDef *wdef, rcdPackingReport *rep) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = 60;
    pdef.seed = 3;
    rcdWorld *world = NULL;
    CHECK_OK(rcdPacking_Create(&pdef, *wdef, &world, rep));
    return world;
}

int main(void) {
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = 0.4;
    wdef.mu_r = 0.1;
    rcdPackingReport rep;
    rcdWorld *world = sheared_packing(&wdef, &rep);
    if (!world) return check_report("test_shear_measurement");
    rcdShearDef sdef = rcdDefaultShearDef();
    sdef.inertial_number = 1e-2;
    sdef.mean_diameter = rep.mean_diameter;
    sdef.observe_interval = 50;
    sdef.strain = 0.1;

    /* whole: steady from the start, every frame pooled; spaced: steady from
     * half-way, pooled every tenth of the strain. */
    const rcdShearMeasurementDef whole_def = {rcdAnalysisDef_FromWorldDef(&wdef), 0.0, 0.0, rep.mean_diameter};
    rcdShearMeasurementDef spaced_def = whole_def;
    spaced_def.steady_start = 0.5 * sdef.strain;
    spaced_def.pdf_strain = 0.1 * sdef.strain;
    rcdShearMeasurement whole, spaced;
    CHECK_OK(rcdShearMeasurement_Init(&whole, &whole_def));
    CHECK_OK(rcdShearMeasurement_Init(&spaced, &spaced_def));
    rcdShearState state;
    rcdShearSummary summary;
    CHECK_OK(rcdShear_Start(world, &sdef, &state));
    Recorder recorder = {{&whole, &spaced}, 0, OBSERVATIONS / 2, 0, NULL, 0, 0};
    CHECK_OK(rcdShear_Continue(world, &sdef, &state, observe, &recorder, &summary));
    rcdWorld_Destroy(world);
    CHECK(recorder.failures == 0);
    CHECK(recorder.observations > OBSERVATIONS / 2 + 4);
    CHECK(whole.series_count == recorder.observations && spaced.series_count == recorder.observations);
    CHECK(whole.averages.snapshot_count == recorder.observations);
    CHECK(whole.pooled_frames == recorder.observations);
    int steady = 0;
    for (int k = 0; k < spaced.series_count; k++) steady += spaced.series_strain[k] >= spaced_def.steady_start;
    CHECK(spaced.averages.snapshot_count == steady && steady > 0 && steady < recorder.observations);
    CHECK(spaced.pooled_frames >= 1 && spaced.pooled_frames < steady);
    /* On the schedule: the first at the steady start, then one for each
     * multiple of pdf_strain crossed, however the observations fall. */
    int crossings = 0;
    double next = spaced_def.steady_start;
    for (int k = 0; k < spaced.series_count; k++)
        if (spaced.series_strain[k] >= next) {
            crossings++;
            next = rcdStrainSchedule_Next(spaced.series_strain[k], spaced_def.pdf_strain);
        }
    CHECK(spaced.pooled_frames == crossings);

    /* The same run again (it is deterministic), its second half fed to a
     * measurement loaded from the image saved half-way. */
    rcdShearMeasurement resumed;
    CHECK_OK(rcdShearMeasurement_Init(&resumed, &whole_def));
    CHECK(recorder.image != NULL && rcdShearMeasurement_Load(&resumed, recorder.image, recorder.image_size));
    CHECK(resumed.series_count == OBSERVATIONS / 2);
    world = sheared_packing(&wdef, &rep);
    if (world) {
        CHECK_OK(rcdShear_Start(world, &sdef, &state));
        Recorder second_half = {{&resumed, NULL}, 0, -1, OBSERVATIONS / 2, NULL, 0, 0};
        CHECK_OK(rcdShear_Continue(world, &sdef, &state, observe, &second_half, &summary));
        CHECK(second_half.failures == 0);
        CHECK(same_results(&resumed, &whole));
        rcdWorld_Destroy(world);
    }
    /* Corruption: a flipped byte anywhere is refused by the checksum. */
    if (recorder.image) {
        recorder.image[recorder.image_size / 2] ^= 0x40;
        rcdShearMeasurement corrupt;
        CHECK_OK(rcdShearMeasurement_Init(&corrupt, &whole_def));
        CHECK(!rcdShearMeasurement_Load(&corrupt, recorder.image, recorder.image_size));
        rcdShearMeasurement_Destroy(&corrupt);
    }

    /* The whole test through its image. */
    rcdShearTest test = {rep, state, whole}, back;
    uint8_t *image = NULL;
    size_t image_size = 0;
    CHECK_OK(rcdShearTest_Save(&test, &image, &image_size));
    memset(&back, 0, sizeof back);
    CHECK(image && rcdShearTest_Load(&back, &whole_def, image, image_size));
    CHECK(back.packing.disk_count == rep.disk_count && back.packing.mean_diameter == rep.mean_diameter &&
          back.packing.box_width == rep.box_width && back.packing.settle_steps == rep.settle_steps &&
          back.packing.settled == rep.settled);
    CHECK(back.state.strain == state.strain && back.state.steps == state.steps &&
          back.state.wall_velocity == state.wall_velocity && back.state.ratio_sum == state.ratio_sum &&
          back.state.max_overlap == state.max_overlap && back.state.closing_rounds == state.closing_rounds &&
          back.state.max_disk_speed == state.max_disk_speed);
    CHECK(same_results(&back.measurement, &whole));
    rcdShearMeasurement_Destroy(&back.measurement);
    if (image) {
        image[image_size / 3] ^= 0x01;
        memset(&back, 0, sizeof back);
        CHECK(!rcdShearTest_Load(&back, &whole_def, image, image_size));
        rcdShearMeasurement_Destroy(&back.measurement);
    }
    free(image);

    rcdShearResults results;
    CHECK_OK(rcdShearMeasurement_Finish(&whole, &results));
    CHECK(results.level_count >= 2);
    for (int l = 1; l < results.level_count; l++) CHECK(results.xi[l] > results.xi[l - 1]);
    double total = 0.0;
    for (int k = 0; k < RCD_ORIENTATION_BINS; k++) total += results.strong[k] + results.weak[k];
    CHECK(results.have_orientation && total > 0.0);
    CHECK(results.pdf_ok[RCD_QUANTITY_NORMAL]);
    rcdShearResults_Free(&results);
    free(recorder.image);
    rcdShearMeasurement_Destroy(&resumed);
    rcdShearMeasurement_Destroy(&whole);
    rcdShearMeasurement_Destroy(&spaced);
    return check_report("test_shear_measurement");
}
