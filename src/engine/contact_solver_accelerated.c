/* The accelerated NLGS variant: Gauss-Seidel sweeps over the contacts in
 * order of height (bottom wall first, top wall last), with Nesterov momentum
 * on the impulse vector between sweeps and an adaptive restart.
 *
 * Why (bench/convergence/README.md): in a sheared packing the plain sweep
 * converges slowly along collective modes of the whole column, and neither
 * the sweep order alone nor a special treatment of the top wall's velocity
 * helps; momentum across sweeps does, 3-4 times fewer sweeps to the same
 * natural-map residual on the stored shear problems, and no steps at the
 * sweep limit where the plain sweep had many.
 *
 * One iteration: a full sweep with the shared per-contact update
 * (contact_kernel.h), giving r_k; unless restarting, the extrapolation
 * y = r_k + beta_k (r_k - r_{k-1}), beta_k = (t_k - 1) / t_{k+1},
 * t_{k+1} = (1 + sqrt(1 + 4 t_k^2)) / 2, projected onto each contact's
 * admissible set and applied to the bodies; a restart (t = 1, no
 * extrapolation) whenever a sweep changed the impulses more than
 * RCD_RESTART_GROWTH (momentum.h) times the one before it (O'Donoghue and
 * Candes' gradient restart, the change per sweep as the monitor). The margin matters: while
 * a whole force network unloads along a slow mode the change per sweep
 * creeps up by well under 1 % a sweep, and restarting on any growth kept
 * t = 1, so no momentum at all, for hundreds of sweeps of such steps (a
 * per-sweep trace of a 300-disk step at (0.8, 0.6) ending at the sweep
 * limit; docs/MODEL.md, "Restarts"). The stop is tested right after a
 * sweep, so the final impulses are a Gauss-Seidel sweep's output and the
 * sliding and rolling statuses are those of its local solves. Because momentum can make the
 * change per sweep small while the impulses still move together, a sweep
 * that passes the change test stops the solve only if the natural-map
 * residual is below the tolerance as well (one extra pass, only then).
 *
 * The fallback: a step that has not converged after half of its sweeps
 * goes on with under-relaxed sweeps (each contact moves half-way to its
 * local solution), momentum kept. Where the wall drags stuck disks into a
 * jammed neighbour (high wall friction), the plain sweep, with or without
 * momentum, can go round a limit cycle forever: 60,000 sweeps at residual
 * 2e-3 to 1e-2 on a step of the frictionless quick test, while half-way
 * sweeps from the same state converge to 1e-6 in 1,700 (docs/MODEL.md,
 * "Rough walls"). Relaxation slows the sweeps that do converge, so it is
 * only the fallback. Without momentum the relaxed sweeps crawl along the
 * slow modes (the change halved in 500 sweeps on the traced step); with
 * it, the restart still resets t whenever a cycle makes the change grow.
 * With relaxation the final impulses lie half-way between the last two
 * local solutions; at the stop they differ by less than the tolerance. */
#include <stdlib.h>

#include "engine/contact_solver_accelerated.h"

#include "engine/contact_kernel.h"
#include "engine/momentum.h"

/* The accelerated variant's working set (contact_solver_accelerated.c): the
 * height keys that sort the rows into the sweep order (the rows and their
 * infos are permuted in place) and the impulses of the sweep before, for
 * the extrapolation. */
typedef struct rcdHeightKey {
    double height;
    int row;
} rcdHeightKey;

typedef struct rcdAcceleratedSweep {
    rcdHeightKey *keys;
    rcdImpulse *previous;
    int capacity;
} rcdAcceleratedSweep;


rcdStatus rcdAcceleratedSweep_Reserve(void **workspace, int contacts, int bodies) {
    (void)bodies;
    if (!*workspace) {
        *workspace = calloc(1, sizeof(rcdAcceleratedSweep));
        if (!*workspace) return RCD_ERR_OUT_OF_MEMORY;
    }
    rcdAcceleratedSweep *s = *workspace;
    if (contacts <= s->capacity) return RCD_OK;
    int capacity = s->capacity ? s->capacity : 1024;
    while (capacity < contacts) capacity *= 2;
    void *p = realloc(s->keys, (size_t)capacity * sizeof *s->keys);
    if (!p) return RCD_ERR_OUT_OF_MEMORY;
    s->keys = p;
    p = realloc(s->previous, (size_t)capacity * sizeof *s->previous);
    if (!p) return RCD_ERR_OUT_OF_MEMORY;
    s->previous = p;
    s->capacity = capacity;
    return RCD_OK;
}

void rcdAcceleratedSweep_Destroy(void *workspace) {
    rcdAcceleratedSweep *s = workspace;
    if (!s) return;
    free(s->keys);
    free(s->previous);
    free(s);
}

size_t rcdAcceleratedSweep_MemoryBytes(const void *workspace) {
    const rcdAcceleratedSweep *s = workspace;
    return s ? sizeof *s + (size_t)s->capacity * (sizeof *s->keys + sizeof *s->previous) : 0;
}

/* Ties (the wall contacts) keep row order, so the sort is deterministic. */
static int compare_height(const void *a, const void *b) {
    const rcdHeightKey *x = a, *y = b;
    if (x->height < y->height) return -1;
    if (x->height > y->height) return 1;
    return (x->row > y->row) - (x->row < y->row);
}

/* Puts row keys[k].row (and its info) at k for every k, in place, one
 * cycle of the permutation at a time: a copy into a second array and back
 * cost a row's worth of memory per contact and twice the traffic. Each
 * key's row is set to its own place once that place is filled, which marks
 * the cycles already done. */
static void permute_rows(rcdWorld *w, rcdHeightKey *keys, int count) {
    for (int start = 0; start < count; start++) {
        if (keys[start].row == start) continue;
        const rcdContactRow held_row = w->rows[start];
        const rcdContactInfo held_info = w->infos[start];
        int place = start;
        for (;;) {
            const int source = keys[place].row;
            keys[place].row = place;
            if (source == start) {
                w->rows[place] = held_row;
                w->infos[place] = held_info;
                break;
            }
            w->rows[place] = w->rows[source];
            w->infos[place] = w->infos[source];
            place = source;
        }
    }
}

void rcdContacts_SolveAccelerated(rcdWorld *w, rcdStepStats *stats) {
    rcdAcceleratedSweep *s = w->solver_workspace;
    const int count = w->contact_count;
    for (int c = 0; c < count; c++) {
        const rcdContactRow *row = &w->rows[c];
        double height;
        if (row->i == BODY_BOTTOM_WALL) height = -INFINITY;
        else if (row->j == BODY_TOP_WALL) height = INFINITY;
        else height = 0.5 * (w->y[row->i] + w->y[row->j]);
        s->keys[c] = (rcdHeightKey){height, c};
    }
    /* The rows themselves are put in sweep order, not visited through the
     * keys: each sweep then streams through them (and, since disks are
     * numbered roughly by height after deposition, mostly through nearby
     * bodies), where visiting 160-byte rows in an order unrelated to their
     * storage missed the cache on large packings. Every later reader of the
     * rows (residual, impulse store, contact queries) goes by the infos,
     * which move with them. */
    if (count > 1) {
        qsort(s->keys, (size_t)count, sizeof *s->keys, compare_height);
        permute_rows(w, s->keys, count);
    }

    rcdVelocity *v = w->velocity;
    const double tol2 = w->def.tolerance * w->def.tolerance;
    int sweep = 0;
    double change = 0.0;
    bool converged = count == 0;
    rcdMomentum momentum = rcdMomentum_Start();
    while (!converged && sweep < w->def.max_sweeps) {
        double sum_change, sum_impulse;
        sweep_rows(w, rcdMomentum_Relaxation(sweep, w->def.max_sweeps, true), &sum_change, &sum_impulse);
        sweep++;
        change = sweep_relative_change(sum_change, sum_impulse);
        converged = sum_change <= tol2 * sum_impulse && rcdContacts_ResidualStops(w, w->def.tolerance);
        if (converged || sweep >= w->def.max_sweeps) break;

        double beta;
        if (rcdMomentum_Next(&momentum, change, &beta))
            for (int c = 0; c < count; c++) extrapolate_row(v, &w->rows[c], &s->previous[c], beta, false);
        else
            for (int c = 0; c < count; c++) s->previous[c] = w->rows[c].impulse;
    }
    record_solve(w, stats, sweep, converged, change);
}
