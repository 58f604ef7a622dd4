/* Broad phase: a Verlet list of disk pairs built on a cell grid.
 *
 * The list holds every pair whose gap is below the alert distance when it is
 * built. It stays valid while no pair outside it can reach an anticipated
 * gap of zero: a pair outside had a gap of at least alert, and since then its
 * gap shrank by at most twice the largest displacement; the anticipation adds
 * at most (1 - theta) dt |u_n| <= 2 (1 - theta) dt v_max. So the list is
 * rebuilt when 2 d_max + 2 (1 - theta) dt v_max reaches the alert distance,
 * which amortises the O(N) build over many steps in slow flows. Speculative
 * contacts reach further: the prediction dt |u_n| <= 2 dt v_max and their
 * margin (speculative_margin in contact_solver.c, also 2 dt v_max) are
 * added. The list covers them only while that reach, (2 (1 - theta) + 4)
 * dt v_max, is below the alert distance (v_max < 2 for the defaults, shear
 * speeds are a tenth of that);
 * beyond it the list is rebuilt every step, and a speculative pair outside
 * it is not enforced before it closes (the plain rule's set is always
 * covered). */
#include <stdlib.h>
#include <string.h>

#include "engine/world_internal.h"

void rcdBroadPhase_Free(rcdBroadPhase *broad) {
    free(broad->pairs);
    free(broad->scratch);
    free(broad->x_built);
    free(broad->y_built);
    free(broad->cell_start);
    free(broad->cell_items);
    memset(broad, 0, sizeof *broad);
}

static uint64_t pair_key(const rcdPair *p) { return ((uint64_t)(uint32_t)p->i << 32) | (uint32_t)p->j; }

static int compare_pairs(const void *a, const void *b) {
    const uint64_t ka = pair_key(a), kb = pair_key(b);
    return (ka > kb) - (ka < kb);
}

static rcdStatus ensure_pairs(rcdBroadPhase *broad, int needed) {
    if (needed <= broad->pair_capacity) return RCD_OK;
    int capacity = broad->pair_capacity ? broad->pair_capacity : 1024;
    while (capacity < needed) capacity *= 2;
    rcdPair *p = realloc(broad->pairs, (size_t)capacity * sizeof *p);
    if (!p) return RCD_ERR_OUT_OF_MEMORY;
    broad->pairs = p;
    broad->pair_capacity = capacity;
    return RCD_OK;
}

static bool needs_rebuild(const rcdWorld *w) {
    const rcdBroadPhase *broad = &w->broad;
    if (!broad->valid) return true;
    const double L = w->def.box_width;
    double max_disp2 = 0.0, max_speed2 = 0.0;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        const double dx = rcd_minimum_image(w->x[b] - broad->x_built[b], L);
        const double dy = w->y[b] - broad->y_built[b];
        const double d2 = dx * dx + dy * dy;
        if (d2 > max_disp2) max_disp2 = d2;
        const rcdVelocity v = w->velocity[b];
        const double s2 = v.vx * v.vx + v.vy * v.vy;
        if (s2 > max_speed2) max_speed2 = s2;
    }
    double reach = 2.0 * sqrt(max_disp2) + 2.0 * (1.0 - w->def.theta) * w->def.time_step * sqrt(max_speed2);
    /* The prediction (2 dt v_max) and the margin (2 dt v_max too). */
    if (w->def.contact_rule == RCD_CONTACT_RULE_SPECULATIVE) reach += 4.0 * w->def.time_step * sqrt(max_speed2);
    return reach >= w->def.alert_distance;
}

/* Appends the pair (a, b) when its gap is below the alert distance. */
static rcdStatus consider_pair(rcdWorld *w, int a, int b) {
    const double dx = rcd_minimum_image(w->x[b] - w->x[a], w->def.box_width);
    const double dy = w->y[b] - w->y[a];
    const double reach = w->radius[a] + w->radius[b] + w->def.alert_distance;
    if (dx * dx + dy * dy >= reach * reach) return RCD_OK;
    rcdBroadPhase *broad = &w->broad;
    rcdStatus status = ensure_pairs(broad, broad->pair_count + 1);
    if (status != RCD_OK) return status;
    rcdPair *p = &broad->pairs[broad->pair_count++];
    p->i = a < b ? a : b;
    p->j = a < b ? b : a;
    p->impulse = (rcdImpulse){0};
    p->gap = INFINITY;
    p->active = 0;
    return RCD_OK;
}

static rcdStatus rebuild(rcdWorld *w) {
    rcdBroadPhase *broad = &w->broad;
    const double L = w->def.box_width;
    const int first = BODY_FIRST_DISK, last = w->body_count;
    const int disk_count = last - first;
    /* Until the rebuild completes the list is not to be trusted. */
    broad->valid = false;

    /* Keep the old list to carry its impulses over. */
    if (broad->scratch_capacity < broad->pair_count) {
        rcdPair *s = realloc(broad->scratch, (size_t)broad->pair_count * sizeof *s);
        if (!s) return RCD_ERR_OUT_OF_MEMORY;
        broad->scratch = s;
        broad->scratch_capacity = broad->pair_count;
    }
    const int old_count = broad->pair_count;
    if (old_count > 0) memcpy(broad->scratch, broad->pairs, (size_t)old_count * sizeof(rcdPair));
    broad->pair_count = 0;

    if (disk_count > 0) {
        /* Cells at least as wide as the largest possible interaction range, so
         * that the 3x3 neighbourhood sees every candidate even for the largest
         * disks of a polydisperse sample. */
        double cell = 2.0 * w->max_radius + w->def.alert_distance;
        double ymin = INFINITY, ymax = -INFINITY;
        for (int b = first; b < last; b++) {
            if (w->y[b] < ymin) ymin = w->y[b];
            if (w->y[b] > ymax) ymax = w->y[b];
        }
        if (!isfinite(ymin) || !isfinite(ymax)) return RCD_ERR_NUMERICAL;
        /* A sparse gas spread over a huge height would need more cells than
         * disks: widen the cells so that the grid never exceeds a few cells
         * per disk (and never overflows an int). */
        const double max_cells = 4.0 * disk_count + 16.0;
        const double rows_at_cell = floor((ymax - ymin) / cell) + 1.0;
        const double cols_at_cell = fmax(1.0, floor(L / cell));
        if (rows_at_cell * cols_at_cell > max_cells) cell = fmax(cell, sqrt(L * (ymax - ymin) / max_cells) * 1.01);
        int ncx = (int)fmin(floor(L / cell), max_cells);
        if (ncx < 3) ncx = 1; /* with 2 columns a neighbour would be seen twice */
        int ncy = (int)fmin(floor((ymax - ymin) / cell) + 1.0, max_cells);
        while ((double)ncx * ncy > max_cells) {
            cell *= 1.5;
            ncx = (int)floor(L / cell);
            if (ncx < 3) ncx = 1;
            ncy = (int)floor((ymax - ymin) / cell) + 1;
        }
        const double inv_cell_x = ncx / L, inv_cell_y = 1.0 / cell;
        const int cell_count = ncx * ncy;
        if (broad->cell_capacity < cell_count) {
            int *cs = realloc(broad->cell_start, (size_t)(cell_count + 1) * sizeof *cs);
            if (!cs) return RCD_ERR_OUT_OF_MEMORY;
            broad->cell_start = cs;
            broad->cell_capacity = cell_count;
        }
        if (broad->item_capacity < 2 * disk_count) {
            int *items = realloc(broad->cell_items, (size_t)(2 * disk_count) * sizeof *items);
            if (!items) return RCD_ERR_OUT_OF_MEMORY;
            broad->cell_items = items;
            broad->item_capacity = 2 * disk_count;
        }
        /* Counting sort of the disks by cell; the second half of cell_items
         * holds each disk's cell. */
        int *cell_of = broad->cell_items + disk_count;
        int *start = broad->cell_start;
        memset(start, 0, (size_t)(cell_count + 1) * sizeof *start);
        for (int b = first; b < last; b++) {
            int cx = (int)(w->x[b] * inv_cell_x);
            if (cx >= ncx) cx = ncx - 1;
            int cy = (int)((w->y[b] - ymin) * inv_cell_y);
            if (cy >= ncy) cy = ncy - 1;
            const int c = cy * ncx + cx;
            cell_of[b - first] = c;
            start[c + 1]++;
        }
        for (int c = 0; c < cell_count; c++) start[c + 1] += start[c];
        /* Fill, then shift start back: start[c] ends as the first slot of c. */
        for (int b = first; b < last; b++) broad->cell_items[start[cell_of[b - first]]++] = b;
        for (int c = cell_count; c > 0; c--) start[c] = start[c - 1];
        start[0] = 0;

        /* Half stencil: each neighbouring cell pair is visited once. */
        static const int stencil[4][2] = {{1, 0}, {-1, 1}, {0, 1}, {1, 1}};
        const int stencil_count = ncx == 1 ? 0 : 4;
        for (int cy = 0; cy < ncy; cy++) {
            for (int cx = 0; cx < ncx; cx++) {
                const int c = cy * ncx + cx;
                for (int s = start[c]; s < start[c + 1]; s++) {
                    const int a = broad->cell_items[s];
                    for (int t = s + 1; t < start[c + 1]; t++) {
                        rcdStatus status = consider_pair(w, a, broad->cell_items[t]);
                        if (status != RCD_OK) return status;
                    }
                    if (ncx == 1 && cy + 1 < ncy) {
                        const int up = (cy + 1) * ncx;
                        for (int t = start[up]; t < start[up + 1]; t++) {
                            rcdStatus status = consider_pair(w, a, broad->cell_items[t]);
                            if (status != RCD_OK) return status;
                        }
                    }
                    for (int k = 0; k < stencil_count; k++) {
                        const int ny = cy + stencil[k][1];
                        if (ny >= ncy) continue;
                        const int nx = (cx + stencil[k][0] + ncx) % ncx;
                        const int n = ny * ncx + nx;
                        for (int t = start[n]; t < start[n + 1]; t++) {
                            rcdStatus status = consider_pair(w, a, broad->cell_items[t]);
                            if (status != RCD_OK) return status;
                        }
                    }
                }
            }
        }
    }

    /* A stable order: by body pair, which follows the disk numbering. */
    if (broad->pair_count > 1) qsort(broad->pairs, (size_t)broad->pair_count, sizeof(rcdPair), compare_pairs);
    int o = 0;
    for (int p = 0; p < broad->pair_count && o < old_count; p++) {
        const uint64_t key = pair_key(&broad->pairs[p]);
        while (o < old_count && pair_key(&broad->scratch[o]) < key) o++;
        if (o < old_count && pair_key(&broad->scratch[o]) == key) broad->pairs[p].impulse = broad->scratch[o].impulse;
    }

    for (int b = first; b < last; b++) {
        broad->x_built[b] = w->x[b];
        broad->y_built[b] = w->y[b];
    }
    broad->valid = true;
    return RCD_OK;
}

rcdStatus rcdBroadPhase_Update(rcdWorld *w, bool *rebuilt) {
    *rebuilt = false;
    if (!needs_rebuild(w)) return RCD_OK;
    *rebuilt = true;
    w->counters.broad_phase_rebuilds++;
    return rebuild(w);
}
