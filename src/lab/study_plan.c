/* The study's plan: axes, cases, names and the order they run in. */
#include <assert.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/study.h"

/* Grid values are decimal numbers: from + k step lands a few ulps off them
 * (0.15000000000000002), which would show in case names and configs. */
static double snap_decimal(double value) {
    if (fabs(value) >= 1e4) return value;
    return nearbyint(value * 1e12) / 1e12;
}

static int compare_doubles(const void *a, const void *b) {
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int axis_decimals(const rcdStudyAxis *axis) {
    for (int d = 2; d <= 9; d++) {
        const double scale = pow(10.0, d);
        bool exact = true;
        for (int k = 0; k < axis->count && exact; k++) {
            const double scaled = axis->values[k] * scale;
            exact = fabs(scaled - nearbyint(scaled)) < 1e-6 * fmax(1.0, fabs(scaled) * 1e-9);
        }
        if (exact) return d;
    }
    return 9;
}

void rcdStudyAxis_Free(rcdStudyAxis *axis) {
    if (!axis) return;
    free(axis->values);
    *axis = (rcdStudyAxis){0};
}

rcdStatus rcdStudyAxis_FromRange(double from, double to, double step, rcdStudyAxis *axis) {
    if (!axis) return RCD_ERR_INVALID_ARGUMENT;
    *axis = (rcdStudyAxis){0};
    if (!(step > 0.0) || !isfinite(from) || !isfinite(to) || !isfinite(step) || to < from)
        return RCD_ERR_INVALID_ARGUMENT;
    /* The guard keeps 'to' itself when (to - from) / step is a whole number
     * up to rounding. */
    const double span = (to - from) / step;
    if (!(span <= RCD_STUDY_VALUE_LIMIT)) return RCD_ERR_INVALID_ARGUMENT;
    const int count = (int)floor(span + 1e-9) + 1;
    double *values = malloc((size_t)count * sizeof *values);
    if (!values) return RCD_ERR_OUT_OF_MEMORY;
    for (int k = 0; k < count; k++) values[k] = fmin(snap_decimal(from + k * step), fmax(to, from));
    *axis = (rcdStudyAxis){values, count, 0};
    axis->decimals = axis_decimals(axis);
    return RCD_OK;
}

rcdStatus rcdStudyAxis_FromList(const double *given, int count, rcdStudyAxis *axis, double *repeated) {
    if (!axis) return RCD_ERR_INVALID_ARGUMENT;
    *axis = (rcdStudyAxis){0};
    if (!given || count < 1 || count > RCD_STUDY_VALUE_LIMIT) return RCD_ERR_INVALID_ARGUMENT;
    double *values = malloc((size_t)count * sizeof *values);
    if (!values) return RCD_ERR_OUT_OF_MEMORY;
    for (int k = 0; k < count; k++) {
        if (!isfinite(given[k])) {
            free(values);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        values[k] = snap_decimal(given[k]);
    }
    qsort(values, (size_t)count, sizeof *values, compare_doubles);
    for (int k = 1; k < count; k++) {
        if (values[k] != values[k - 1]) continue;
        if (repeated) *repeated = values[k];
        free(values);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    *axis = (rcdStudyAxis){values, count, 0};
    axis->decimals = axis_decimals(axis);
    return RCD_OK;
}

/* Names are folder names: two cases in one folder would share results. */
static bool names_apart(const rcdStudyAxis *axis, const char *name, rcdStudyClash *clash) {
    for (int k = 1; k < axis->count; k++) {
        char a[48], b[48];
        snprintf(a, sizeof a, "%.*f", axis->decimals, axis->values[k - 1]);
        snprintf(b, sizeof b, "%.*f", axis->decimals, axis->values[k]);
        if (strcmp(a, b) != 0) continue;
        if (clash) *clash = (rcdStudyClash){name, axis->values[k - 1], axis->values[k]};
        return false;
    }
    return true;
}

/* How coarse a grid index is: the number of times 2 divides it. 0 is
 * divisible any number of times; 31 is more than any int index reaches. A
 * case's level is the lower of its two axes', so level L holds the grid of
 * every 2^L-th value on both axes. */
#define GRID_LEVEL_TOP 31
static int grid_level(int index) {
    if (index == 0) return GRID_LEVEL_TOP;
    int level = 0;
    for (; index % 2 == 0; index /= 2) level++;
    return level;
}

static void build_run_order(rcdStudyPlan *grid) {
    int placed = 0;
    for (int level = GRID_LEVEL_TOP; level >= 0; level--)
        for (int rep = 0; rep < grid->replicas; rep++)
            for (int k = 0; k < grid->case_count; k++) {
                const rcdStudyCase *c = &grid->cases[k];
                const int s = grid_level(c->mu_s_index), r = grid_level(c->mu_r_index);
                if ((s < r ? s : r) == level && c->replica == rep) grid->run_order[placed++] = k;
            }
}

void rcdStudyPlan_Free(rcdStudyPlan *grid) {
    if (!grid) return;
    rcdStudyAxis_Free(&grid->mu_s);
    rcdStudyAxis_Free(&grid->mu_r);
    free(grid->cases);
    free(grid->run_order);
    *grid = (rcdStudyPlan){0};
}

/* The index of value on the axis, which holds it: the axes are built from
 * the very values looked up. */
static int axis_index(const rcdStudyAxis *axis, double value) {
    int k = 0;
    while (k < axis->count - 1 && axis->values[k] != value) k++;
    assert(axis->values[k] == value);
    return k;
}

/* The cases of the whole grid or, with pairs (each of them on the axes),
 * of those points alone, in grid order; run_order from the grid's levels,
 * or the pairs' order replica by replica. */
static rcdStatus build(rcdStudyPlan *grid, rcdStudyAxis mu_s, rcdStudyAxis mu_r, int replicas, uint64_t first_seed,
                       uint64_t seed_stride, rcdStudyClash *clash, const double *pairs, int pair_count) {
    if (clash) *clash = (rcdStudyClash){NULL, 0.0, 0.0};
    if (!grid) {
        rcdStudyAxis_Free(&mu_s);
        rcdStudyAxis_Free(&mu_r);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    *grid = (rcdStudyPlan){.mu_s = mu_s, .mu_r = mu_r, .replicas = replicas, .first_seed = first_seed,
                           .seed_stride = seed_stride};
    const double points = pairs ? (double)pair_count : (double)mu_s.count * mu_r.count;
    const double cases = points * replicas;
    if (replicas < 1 || mu_s.count < 1 || mu_r.count < 1 || points < 1 || cases > RCD_STUDY_CASE_LIMIT) {
        rcdStudyPlan_Free(grid);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!names_apart(&mu_s, "mu_s", clash) || !names_apart(&mu_r, "mu_r", clash)) {
        rcdStudyPlan_Free(grid);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    grid->case_count = (int)cases;
    grid->cases = calloc((size_t)grid->case_count, sizeof *grid->cases);
    grid->run_order = calloc((size_t)grid->case_count, sizeof *grid->run_order);
    /* With pairs: each grid point's place in the pairs' list, or -1. */
    int *pair_of = pairs ? malloc((size_t)mu_s.count * (size_t)mu_r.count * sizeof *pair_of) : NULL;
    if (!grid->cases || !grid->run_order || (pairs && !pair_of)) {
        free(pair_of);
        rcdStudyPlan_Free(grid);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    if (pairs) {
        for (int p = 0; p < mu_s.count * mu_r.count; p++) pair_of[p] = -1;
        for (int k = 0; k < pair_count; k++)
            pair_of[axis_index(&mu_s, snap_decimal(pairs[2 * k])) * mu_r.count +
                    axis_index(&mu_r, snap_decimal(pairs[2 * k + 1]))] = k;
    }
    int index = 0;
    for (int s = 0; s < mu_s.count; s++)
        for (int r = 0; r < mu_r.count; r++) {
            if (pairs && pair_of[s * mu_r.count + r] < 0) continue;
            for (int rep = 0; rep < replicas; rep++) {
                rcdStudyCase *c = &grid->cases[index];
                c->index = index++;
                c->mu_s_index = s;
                c->mu_r_index = r;
                c->replica = rep;
                c->mu_s = mu_s.values[s];
                c->mu_r = mu_r.values[r];
                c->seed = first_seed + (uint64_t)rep * seed_stride;
                snprintf(c->name, sizeof c->name, "mus%.*f_mur%.*f_r%d", mu_s.decimals, c->mu_s, mu_r.decimals, c->mu_r,
                         rep);
                if (pairs) grid->run_order[rep * pair_count + pair_of[s * mu_r.count + r]] = c->index;
            }
        }
    free(pair_of);
    if (!pairs) build_run_order(grid);
    return RCD_OK;
}

rcdStatus rcdStudyPlan_Build(rcdStudyPlan *grid, rcdStudyAxis mu_s, rcdStudyAxis mu_r, int replicas,
                             uint64_t first_seed, uint64_t seed_stride, rcdStudyClash *clash) {
    return build(grid, mu_s, mu_r, replicas, first_seed, seed_stride, clash, NULL, 0);
}

rcdStatus rcdStudyPlan_BuildPairs(rcdStudyPlan *plan, const double *pairs, int pair_count, int replicas,
                                  uint64_t first_seed, uint64_t seed_stride, rcdStudyClash *clash, int *repeated) {
    if (repeated) *repeated = -1;
    if (clash) *clash = (rcdStudyClash){NULL, 0.0, 0.0};
    if (!plan) return RCD_ERR_INVALID_ARGUMENT;
    *plan = (rcdStudyPlan){0};
    if (!pairs || pair_count < 1 || pair_count > RCD_STUDY_VALUE_LIMIT) return RCD_ERR_INVALID_ARGUMENT;
    for (int k = 0; k < 2 * pair_count; k++)
        if (!isfinite(pairs[k])) return RCD_ERR_INVALID_ARGUMENT;
    for (int k = 1; k < pair_count; k++)
        for (int j = 0; j < k; j++)
            if (snap_decimal(pairs[2 * j]) == snap_decimal(pairs[2 * k]) &&
                snap_decimal(pairs[2 * j + 1]) == snap_decimal(pairs[2 * k + 1])) {
                if (repeated) *repeated = k;
                return RCD_ERR_INVALID_ARGUMENT;
            }
    /* The axes: each coefficient's distinct values. */
    double *values[2] = {malloc((size_t)pair_count * sizeof(double)), malloc((size_t)pair_count * sizeof(double))};
    int counts[2] = {0, 0};
    rcdStudyAxis axes[2] = {{0}, {0}};
    rcdStatus status = values[0] && values[1] ? RCD_OK : RCD_ERR_OUT_OF_MEMORY;
    for (int a = 0; a < 2 && status == RCD_OK; a++) {
        for (int k = 0; k < pair_count; k++) {
            const double v = snap_decimal(pairs[2 * k + a]);
            int j = 0;
            while (j < counts[a] && values[a][j] != v) j++;
            if (j == counts[a]) values[a][counts[a]++] = v;
        }
        status = rcdStudyAxis_FromList(values[a], counts[a], &axes[a], NULL);
    }
    free(values[0]);
    free(values[1]);
    if (status != RCD_OK) {
        rcdStudyAxis_Free(&axes[0]);
        rcdStudyAxis_Free(&axes[1]);
        return status;
    }
    return build(plan, axes[0], axes[1], replicas, first_seed, seed_stride, clash, pairs, pair_count);
}
