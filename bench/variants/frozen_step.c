/* One step from the same state, solved by each NLGS variant at several
 * tolerances: does a variant's stopping point bias what a run measures?
 *
 *   rollcd_frozen_step CHECKPOINT.h5 OUT.csv [--states K] [--interval S]
 *       [--variants A,B,...] [--tolerances T1,T2,...] [--max-sweeps N]
 *       [--trajectory-variant V] [--trajectory-tolerance T]
 *
 * CHECKPOINT.h5 is a `rollcd shear` run's checkpoint (its "world" image).
 * From it the trajectory goes on S steps at a time (default 200) with the
 * trajectory's variant and tolerance (default: those of the image), and at
 * each of K states (default 20) every variant (default accelerated and
 * coloured-accelerated) takes the next step at every tolerance (default
 * 1e-4, 2e-5 and 1e-8, at most --max-sweeps sweeps, default 100,000) from a
 * copy of that state: the same bodies, the same warm start. Each such step
 * is a row of OUT.csv with the measures a run averages (the stress ratio
 * mu*, the top wall's ratio, the fabric's anisotropy, z, the sliding and
 * rolling fractions) and the step's sweeps,
 * so the measures of a tolerance and variant can be set against those of
 * the tightest tolerance from the same state. The copy is dropped after its
 * step: the trajectory is never steered by the variants it compares.
 * Results: docs/VALIDATION.md, "The tolerance test at 1,000 disks". */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/analysis.h"
#include "rollcd/checkpoint.h"

enum { MAX_LIST = 8 };

typedef struct Options {
    const char *checkpoint, *out;
    int states, interval, max_sweeps;
    rcdSolverVariant variants[MAX_LIST];
    int variant_count;
    double tolerances[MAX_LIST];
    int tolerance_count;
    int trajectory_variant; /* -1: the image's */
    double trajectory_tolerance; /* 0: the image's */
} Options;

static int parse_variant(const char *name) {
    rcdSolverVariant variant;
    return rcdSolverVariant_FromString(name, &variant) ? (int)variant : -1;
}

static bool parse_positive(const char *text, double *out) {
    char *end;
    errno = 0;
    const double x = strtod(text, &end);
    if (errno != 0 || end == text || *end != '\0' || !(x > 0.0) || !isfinite(x)) return false;
    *out = x;
    return true;
}

/* A comma-separated list of variants (as_variants) or of positive numbers. */
static bool parse_list(const char *text, bool as_variants, Options *o) {
    char buffer[512];
    if (strlen(text) >= sizeof buffer) return false;
    strcpy(buffer, text);
    int count = 0;
    for (char *item = strtok(buffer, ","); item; item = strtok(NULL, ",")) {
        if (count == MAX_LIST) return false;
        if (as_variants) {
            const int v = parse_variant(item);
            if (v < 0) return false;
            o->variants[count++] = (rcdSolverVariant)v;
        } else if (!parse_positive(item, &o->tolerances[count++])) {
            return false;
        }
    }
    if (count == 0) return false;
    if (as_variants) o->variant_count = count;
    else o->tolerance_count = count;
    return true;
}

/* A whole number in [1, limit), converted only once it is known to fit. */
static bool parse_count(const char *text, double limit, int *out) {
    double x = 0.0;
    if (!parse_positive(text, &x) || x != floor(x) || x >= limit) return false;
    *out = (int)x;
    return true;
}

static int usage(void) {
    fprintf(stderr, "usage: rollcd_frozen_step CHECKPOINT.h5 OUT.csv [--states K] [--interval S] "
                    "[--variants A,B] [--tolerances T1,T2] [--max-sweeps N] [--trajectory-variant V] "
                    "[--trajectory-tolerance T]\n");
    return 2;
}

static int parse_options(int argc, char **argv, Options *o) {
    if (argc < 3) return usage();
    *o = (Options){argv[1], argv[2], 20, 200, 100000, {RCD_SOLVER_ACCELERATED, RCD_SOLVER_COLOURED_ACCELERATED},
                   2, {1e-4, 2e-5, 1e-8}, 3, -1, 0.0};
    for (int a = 3; a < argc; a += 2) {
        const char *opt = argv[a], *val = a + 1 < argc ? argv[a + 1] : NULL;
        bool ok = val != NULL;
        if (ok && strcmp(opt, "--states") == 0) ok = parse_count(val, 1e6, &o->states);
        else if (ok && strcmp(opt, "--interval") == 0) ok = parse_count(val, 1e9, &o->interval);
        else if (ok && strcmp(opt, "--max-sweeps") == 0) ok = parse_count(val, 1e9, &o->max_sweeps);
        else if (ok && strcmp(opt, "--variants") == 0) ok = parse_list(val, true, o);
        else if (ok && strcmp(opt, "--tolerances") == 0) ok = parse_list(val, false, o);
        else if (ok && strcmp(opt, "--trajectory-variant") == 0) ok = (o->trajectory_variant = parse_variant(val)) >= 0;
        else if (ok && strcmp(opt, "--trajectory-tolerance") == 0) ok = parse_positive(val, &o->trajectory_tolerance);
        else {
            fprintf(stderr, "rollcd_frozen_step: unknown option or missing value: %s\n", opt);
            return 2;
        }
        if (!ok) {
            fprintf(stderr, "rollcd_frozen_step: option %s: bad value '%s'\n", opt, val);
            return 2;
        }
    }
    return 0;
}

typedef struct Scratch {
    rcdDiskState *disks;
    rcdContactData *contacts;
    int contact_capacity;
} Scratch;

static rcdStatus measure(const rcdWorld *world, const rcdAnalysisDef *def, Scratch *s, rcdSnapshotMeasures *m) {
    const int n = rcdWorld_GetDiskCount(world);
    if (rcdWorld_GetDisks(world, 0, n, s->disks) != n) return RCD_ERR_STATE;
    const int count = rcdWorld_GetContactCount(world);
    if (count > s->contact_capacity) {
        rcdContactData *grown = realloc(s->contacts, (size_t)count * 2 * sizeof *grown);
        if (!grown) return RCD_ERR_OUT_OF_MEMORY;
        s->contacts = grown;
        s->contact_capacity = 2 * count;
    }
    if (rcdWorld_GetContacts(world, 0, s->contact_capacity, s->contacts) != count) return RCD_ERR_STATE;
    const rcdWallState walls = rcdWorld_GetWallState(world);
    const rcdFrame frame = {s->disks, n, s->contacts, count, rcdWorld_GetDef(world)->box_width, walls.bottom_y,
                            walls.top_y};
    return rcdAnalysis_MeasureSnapshot(&frame, def, m);
}

/* The step from image under each variant and tolerance, one row each. */
static rcdStatus compare_at(const uint8_t *image, size_t size, int state, const Options *o,
                            const rcdAnalysisDef *def, Scratch *s, FILE *out) {
    for (int v = 0; v < o->variant_count; v++)
        for (int t = 0; t < o->tolerance_count; t++) {
            rcdWorld *copy = NULL;
            rcdStatus status = rcdWorld_CreateFromState(image, size, &copy);
            if (status == RCD_OK) status = rcdWorld_SetSolverVariant(copy, o->variants[v], 1);
            if (status == RCD_OK)
                status = rcdWorld_SetSolverSettings(copy, o->tolerances[t], o->max_sweeps,
                                                    rcdWorld_GetDef(copy)->warm_start);
            rcdStepStats stats;
            if (status == RCD_OK) status = rcdWorld_Step(copy, &stats);
            rcdSnapshotMeasures m;
            if (status == RCD_OK) status = measure(copy, def, s, &m);
            if (status == RCD_OK) {
                const rcdWallState walls = rcdWorld_GetWallState(copy);
                const double wall_ratio = walls.top_force_y != 0.0 ? -walls.top_force_x / walls.top_force_y : 0.0;
                fprintf(out, "%d,%.6f,%s,%g,%d,%d,%.3e,%.9f,%.9f,%.9f,%.6f,%.6f,%.6f,%.6f,%.6f\n", state,
                        rcdWorld_GetTime(copy), rcdSolverVariant_String(o->variants[v]), o->tolerances[t],
                        stats.sweeps, stats.converged, stats.residual, m.mu_star, wall_ratio, m.fabric.anisotropy,
                        m.network.coordination, m.sliding_fraction, m.rolling_fraction, m.network.solid_fraction,
                        stats.max_overlap);
            }
            rcdWorld_Destroy(copy);
            if (status != RCD_OK) return status;
        }
    return RCD_OK;
}

int main(int argc, char **argv) {
    Options o;
    const int bad = parse_options(argc, argv, &o);
    if (bad) return bad;
    char message[512];
    rcdCheckpointPart part = {"world", NULL, 0};
    if (rcdCheckpoint_Read(o.checkpoint, &part, 1, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd_frozen_step: %s\n", message);
        return 2;
    }
    rcdWorld *world = NULL;
    if (rcdWorld_CreateFromState(part.data, part.size, &world) != RCD_OK) {
        fprintf(stderr, "rollcd_frozen_step: %s: the world state is corrupt or of another rollcd\n", o.checkpoint);
        free(part.data);
        return 2;
    }
    free(part.data);
    const rcdWorldDef *wdef = rcdWorld_GetDef(world);
    rcdStatus status = RCD_OK;
    if (o.trajectory_variant >= 0)
        status = rcdWorld_SetSolverVariant(world, (rcdSolverVariant)o.trajectory_variant, 1);
    if (status == RCD_OK && o.trajectory_tolerance > 0.0)
        status = rcdWorld_SetSolverSettings(world, o.trajectory_tolerance, wdef->max_sweeps, wdef->warm_start);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd_frozen_step: %s\n", rcdStatus_String(status));
        rcdWorld_Destroy(world);
        return 1;
    }
    FILE *out = fopen(o.out, "w");
    if (!out) {
        fprintf(stderr, "rollcd_frozen_step: cannot write %s: %s\n", o.out, strerror(errno));
        rcdWorld_Destroy(world);
        return 2;
    }
    fprintf(out, "# %s: trajectory %s at tolerance %.3e (%d sweeps at most), %d steps between states\n",
            o.checkpoint, rcdSolverVariant_String(wdef->solver_variant), wdef->tolerance, wdef->max_sweeps,
            o.interval);
    fprintf(out, "state,time,variant,tolerance,sweeps,converged,residual,mu_star,wall_ratio,anisotropy,"
                 "coordination,sliding_fraction,rolling_fraction,solid_fraction,max_overlap\n");
    const rcdAnalysisDef def = rcdAnalysisDef_FromWorldDef(wdef);
    const int disk_count = rcdWorld_GetDiskCount(world);
    Scratch scratch = {malloc((size_t)(disk_count > 0 ? disk_count : 1) * sizeof(rcdDiskState)), NULL, 0};
    if (!scratch.disks) status = RCD_ERR_OUT_OF_MEMORY;
    for (int k = 0; k < o.states && status == RCD_OK; k++) {
        for (int step = 0; step < o.interval && status == RCD_OK; step++) status = rcdWorld_Step(world, NULL);
        uint8_t *image = NULL;
        size_t size = 0;
        if (status == RCD_OK) status = rcdWorld_SaveState(world, &image, &size);
        if (status == RCD_OK) status = compare_at(image, size, k, &o, &def, &scratch, out);
        free(image);
        fflush(out);
    }
    free(scratch.disks);
    free(scratch.contacts);
    rcdWorld_Destroy(world);
    const bool write_error = ferror(out) != 0;
    const bool written = fclose(out) == 0 && !write_error;
    if (status != RCD_OK || !written) {
        fprintf(stderr, "rollcd_frozen_step: %s\n", status != RCD_OK ? rcdStatus_String(status) : "write failed");
        remove(o.out);
        return 1;
    }
    return 0;
}
