/* The coloured NLGS variant: the same per-contact update as the serial sweep
 * (contact_kernel.h, run four contacts at a time within a colour by
 * contact_kernel_wide.c, with the same bits), with the contacts of a step
 * reordered so that the update can run on several threads.
 *
 * Each step the contacts are coloured greedily in row order so that no two
 * contacts of a colour share a disk. A colour's contacts then touch disjoint
 * velocities and can be updated at once, in any order, with the same result:
 * a sweep is the colours one after the other, each split among the threads.
 * The bottom wall is fixed (inverse masses 0): its contacts conflict only
 * through their disk, and the update does not write its velocity at all.
 * The colouring copies each colour's rows into groups of four stored field
 * by field (rcdRowGroup), the colour's last group padded, for the wide
 * kernel; the impulses go back into the world's rows after the solve.
 * Within each block the rows that start the step without an impulse come
 * first: a group of four of them that stays open is left alone by the wide
 * kernel at the cost of a test (contact_kernel_wide.c, group_stays_open).
 *
 * The top wall's vertical velocity is one unknown shared by all of its
 * contacts (about L / <d>). Coloured, each of them would need a colour of
 * its own, one contact per colour and a barrier each; accumulating per-thread
 * wall increments instead would make the wall a Jacobi unknown whose iterates
 * depend on the thread count. So its contacts are solved one after the other
 * on one thread at the end of every sweep, where the serial sweep also puts
 * them: they see the wall velocity exactly as Gauss-Seidel does, and at 1-3 %
 * of the contacts (L / <d> against 1.1-1.5 N) they are a small serial
 * fraction.
 *
 * The stopping rule is the serial one (relative change of impulses over a
 * sweep). Its sums are added in a fixed order: each block of consecutive
 * contacts by the one thread that sweeps it, then the blocks in order, then
 * the serial phase. Colours, blocks and that order do not depend on the
 * number of threads, and neither do the iterates: every thread count gives
 * the same bits.
 *
 * The coloured-accelerated variant adds the accelerated variant's scheme
 * (contact_solver_accelerated.c, where the reasons are) to these sweeps:
 * Nesterov momentum on the impulses between sweeps with the restart margin
 * of momentum.h, the natural-map residual as a second stop test, and
 * half-relaxed sweeps after half of the sweep limit. The extrapolation is
 * done in two parts (contact_kernel.h, extrapolate_body and
 * update_contact_extrapolated): after the sweep each body moves by beta
 * times its change over the sweep, which is where the bodies would be if
 * every contact took its extrapolated impulse y; then, in the next sweep,
 * each contact projects its y onto its cone at its turn and updates from
 * there, its bodies receiving the projection's correction with the update's
 * change. Fused so, the projection costs no pass over the contacts of its
 * own and no scatter of its corrections to the bodies, which together took
 * about 27 % of the solve at 10^4 disks (measured in commit b757ce4). The contacts updated before a clipped one in the
 * same sweep see its y instead of its projection: so the iterates are not
 * the accelerated variant's one-pass step's, only its bodies' net change
 * is. The order differs from the accelerated variant anyway (colours, not
 * height), and the bits again do not depend on the thread count. */
#include <stdlib.h>
#include <string.h>

#include "engine/contact_solver_coloured.h"

#include "engine/contact_kernel.h"
#include "engine/contact_kernel_wide.h"
#include "engine/momentum.h"

#ifdef _OPENMP
#include <omp.h>
#define OMP(directive) _Pragma(#directive)
#else
#define OMP(directive)
#endif

/* The colour of a contact solved in the serial phase. */
enum { SERIAL_PHASE = RCD_COLOUR_LIMIT };

/* Groups of four, each colour's last one padded: at most one more group
 * than a quarter of the rows per colour. */
static int groups_needed(int rows) { return rows / 4 + RCD_COLOUR_LIMIT; }

/* Blocks of RCD_WIDE_BLOCK_GROUPS groups, each colour's last one short. */
static int blocks_needed(int groups) { return groups / RCD_WIDE_BLOCK_GROUPS + RCD_COLOUR_LIMIT; }

static rcdStatus grow_rows(rcdColouredSweep *cs, int needed) {
    /* The first call allocates even for no contacts: the colouring writes
     * the end of the block list whatever the count. */
    if (cs->row_capacity > 0 && needed <= cs->row_capacity) return RCD_OK;
    int capacity = cs->row_capacity ? cs->row_capacity : 1024;
    while (capacity < needed) capacity *= 2;
    const int groups = groups_needed(capacity), slots = 4 * groups, blocks = blocks_needed(groups);
    void *p;
#define GROW(field, count)                                              \
    p = realloc(cs->field, (size_t)(count) * sizeof *cs->field);        \
    if (!p) return RCD_ERR_OUT_OF_MEMORY;                               \
    cs->field = p;
    GROW(groups, groups) GROW(previous, groups) GROW(source_row, slots) GROW(status, slots)
    GROW(row_colour, capacity) GROW(serial_rows, capacity) GROW(serial_previous, capacity)
    GROW(block_first, blocks + 1) GROW(block_change, blocks) GROW(block_impulse, blocks)
#undef GROW
    cs->row_capacity = capacity;
    return RCD_OK;
}

static rcdStatus grow_bodies(rcdColouredSweep *cs, int needed) {
    if (needed <= cs->body_capacity) return RCD_OK;
    int capacity = cs->body_capacity ? cs->body_capacity : 64;
    while (capacity < needed) capacity *= 2;
    uint64_t *colours = realloc(cs->body_colours, (size_t)capacity * sizeof *colours);
    if (!colours) return RCD_ERR_OUT_OF_MEMORY;
    cs->body_colours = colours;
    rcdVelocity *before = realloc(cs->velocity_before, (size_t)capacity * sizeof *before);
    if (!before) return RCD_ERR_OUT_OF_MEMORY;
    cs->velocity_before = before;
    cs->body_capacity = capacity;
    return RCD_OK;
}

rcdStatus rcdColouredSweep_Reserve(void **workspace, int contacts, int bodies) {
    if (!*workspace) {
        *workspace = calloc(1, sizeof(rcdColouredSweep));
        if (!*workspace) return RCD_ERR_OUT_OF_MEMORY;
    }
    rcdColouredSweep *cs = *workspace;
    const rcdStatus status = grow_rows(cs, contacts);
    return status == RCD_OK ? grow_bodies(cs, bodies) : status;
}

void rcdContacts_Colour(rcdWorld *w) {
    rcdColouredSweep *cs = w->solver_workspace;
    const int count = w->contact_count;
    memset(cs->body_colours, 0, (size_t)w->body_count * sizeof *cs->body_colours);

    int colour_size[RCD_COLOUR_LIMIT] = {0};
    int colour_count = 0, serial_count = 0;
    for (int c = 0; c < count; c++) {
        const rcdContactRow *row = &w->rows[c];
        if (row->i == BODY_TOP_WALL || row->j == BODY_TOP_WALL) {
            cs->row_colour[c] = SERIAL_PHASE;
            continue;
        }
        /* The bottom wall takes no colours: nothing writes its velocity. */
        const bool i_is_disk = row->i != BODY_BOTTOM_WALL;
        const uint64_t taken = cs->body_colours[row->j] | (i_is_disk ? cs->body_colours[row->i] : 0);
        if (taken == UINT64_MAX) {
            cs->row_colour[c] = SERIAL_PHASE;
            continue;
        }
        const int colour = __builtin_ctzll(~taken);
        const uint64_t bit = UINT64_C(1) << colour;
        cs->body_colours[row->j] |= bit;
        if (i_is_disk) cs->body_colours[row->i] |= bit;
        cs->row_colour[c] = (uint8_t)colour;
        colour_size[colour]++;
        if (colour >= colour_count) colour_count = colour + 1;
    }

    /* Colour k's copies start at slot next[k], the first of a group; its
     * blocks follow colour k - 1's. */
    int next[RCD_COLOUR_LIMIT];
    int first = 0, block = 0;
    for (int k = 0; k < colour_count; k++) {
        const int groups = (colour_size[k] + 3) / 4;
        next[k] = 4 * first;
        cs->colour_first_block[k] = block;
        /* Greedy colouring leaves no colour below colour_count empty (a
         * contact takes colour k only where 0..k-1 are taken); an empty one
         * would have no last group to pad. */
        if (groups == 0) continue;
        for (int start = first; start < first + groups; start += RCD_WIDE_BLOCK_GROUPS)
            cs->block_first[block++] = start;
        for (int g = first; g < first + groups; g++) cs->groups[g].lanes = 4;
        /* The pads of the colour's last group. */
        const int last = first + groups - 1, used = colour_size[k] - 4 * (groups - 1);
        cs->groups[last].lanes = used;
        for (int lane = used; lane < 4; lane++) {
            rcdWide_PutPad(&cs->groups[last], lane);
            cs->source_row[4 * last + lane] = -1;
        }
        first += groups;
    }
    cs->colour_first_block[colour_count] = block;
    cs->block_first[block] = first;
    for (int c = 0; c < count; c++) {
        const int colour = cs->row_colour[c];
        if (colour == SERIAL_PHASE) {
            cs->serial_rows[serial_count++] = c;
            continue;
        }
        cs->source_row[next[colour]++] = c;
    }
    /* Within a colour the order of the rows does not change the iterates
     * (they share no body), only the order in which the stopping rule's
     * sums are added. So within each block the rows that start the step
     * without an impulse go first: most of them stay open through the
     * solve, and gathered so, whole groups of them are left alone by the
     * sweeps (contact_kernel_wide.c, group_stays_open). Block by block, not
     * across the whole colour: a thread's share of a colour is then still
     * a run of neighbouring rows, and of both kinds. Gathered over the
     * whole colour, two threads shared every region of the packing, and
     * the shear workload at 10^4 disks ran at half the speed
     * (commit 0b7deda). */
    for (int b = 0; b < block; b++) {
        /* A stable partition in place: the unloaded rows move down as they
         * come (never past the slot being read), the others wait in loaded.
         * Pads lie only at the end of a colour's last block. */
        const int start = 4 * cs->block_first[b], end = 4 * cs->block_first[b + 1];
        int loaded[4 * RCD_WIDE_BLOCK_GROUPS], loaded_count = 0, placed = start;
        for (int slot = start; slot < end && cs->source_row[slot] >= 0; slot++) {
            const int c = cs->source_row[slot];
            if (impulse_is_plus_zero(w->rows[c].impulse)) cs->source_row[placed++] = c;
            else loaded[loaded_count++] = c;
        }
        memcpy(&cs->source_row[placed], loaded, (size_t)loaded_count * sizeof loaded[0]);
        for (int slot = start; slot < placed + loaded_count; slot++)
            rcdWide_PutRow(&cs->groups[slot / 4], slot % 4, &w->rows[cs->source_row[slot]]);
    }
    cs->colour_count = colour_count;
    cs->group_count = first;
    cs->serial_count = serial_count;
    cs->block_count = block;
}

/* A block lies within one colour, so its groups write disjoint bodies. */
static void sweep_block(rcdColouredSweep *cs, rcdVelocity *v, int block, double relaxation, bool extrapolating,
                        double beta) {
    const int first = cs->block_first[block], count = cs->block_first[block + 1] - first;
    if (extrapolating)
        rcdWide_SweepGroupsExtrapolated(v, &cs->groups[first], &cs->previous[first], beta, &cs->status[4 * first],
                                        count, relaxation, &cs->block_change[block], &cs->block_impulse[block]);
    else
        rcdWide_SweepGroups(v, &cs->groups[first], &cs->status[4 * first], count, relaxation,
                            &cs->block_change[block], &cs->block_impulse[block]);
}

/* The coloured copies' impulses back into the world's rows, which the
 * residual and everything after the solve read. */
static void copy_impulses_back(rcdWorld *w) {
    const rcdColouredSweep *cs = w->solver_workspace;
    for (int g = 0; g < cs->group_count; g++)
        for (int lane = 0; lane < cs->groups[g].lanes; lane++)
            w->rows[cs->source_row[4 * g + lane]].impulse = rcdWide_LaneImpulse(&cs->groups[g], lane);
}

#ifdef _OPENMP
static int thread_count(const rcdWorld *w) {
    return w->def.solver_threads > 0 ? w->def.solver_threads : omp_get_max_threads();
}
#endif

/* What the sweeps of one solve share between the threads: written and read
 * by the one thread of each sweep's serial phase only. */
typedef struct SolveState {
    int sweep;
    double change;
    bool converged;
    rcdMomentum momentum;
} SolveState;

/* The sweeps of one solve, run by every thread of the team, or by the
 * calling thread alone outside any parallel region: there the worksharing
 * constructs below are orphaned, and libgomp's barriers return at once,
 * where a team of one thread still makes a futex system call at each of
 * them: one a colour and one or two more a sweep (commit b9627f8). */
static void run_sweeps(rcdWorld *w, SolveState *shared, bool momentum) {
    rcdColouredSweep *cs = w->solver_workspace;
    rcdVelocity *v = w->velocity;
    const double tol2 = w->def.tolerance * w->def.tolerance;
    /* Each thread's own copy of the loop condition and of the momentum
     * factor, handed out by copyprivate: a shared one could be rewritten
     * by the next serial phase before a slow thread had read it (with no
     * colours there is no barrier in between). Every thread goes round
     * the loop as often, so each can count the sweeps itself. */
    bool done = w->contact_count == 0, extrapolate = false;
    double beta = 0.0;
    int sweeps_here = 0;
    while (!done) {
        const double relaxation = rcdMomentum_Relaxation(sweeps_here++, w->def.max_sweeps, momentum);
        /* The momentum step decided after the sweep before, whose bodies
         * moved below; its contacts take it at their turn. */
        const bool extrapolating = extrapolate;
        for (int k = 0; k < cs->colour_count; k++) {
            OMP(omp for schedule(static))
            for (int b = cs->colour_first_block[k]; b < cs->colour_first_block[k + 1]; b++)
                sweep_block(cs, v, b, relaxation, extrapolating, beta);
        }
        OMP(omp single copyprivate(done, extrapolate, beta))
        {
            double sum_change = 0.0, sum_impulse = 0.0;
            for (int b = 0; b < cs->block_count; b++) {
                sum_change += cs->block_change[b];
                sum_impulse += cs->block_impulse[b];
            }
            for (int s = 0; s < cs->serial_count; s++) {
                const int c = cs->serial_rows[s];
                rcdContactRow *row = &w->rows[c];
                const bool fixed = row->i == BODY_BOTTOM_WALL;
                const rcdContactUpdate u =
                    extrapolating
                        ? update_contact_extrapolated(v, row, &cs->serial_previous[s], beta, fixed, relaxation)
                        : update_contact_relaxed(v, row, fixed, relaxation);
                w->infos[c].sliding = u.sliding;
                w->infos[c].rolling = u.rolling;
                sum_change += u.change;
                sum_impulse += u.impulse;
            }
            shared->sweep++;
            shared->converged = sum_change <= tol2 * sum_impulse;
            shared->change = sweep_relative_change(sum_change, sum_impulse);
            if (momentum && shared->converged) {
                copy_impulses_back(w);
                shared->converged = rcdContacts_ResidualStops(w, w->def.tolerance);
            }
            done = shared->converged || shared->sweep >= w->def.max_sweeps;
            extrapolate = false;
            if (momentum && !done) {
                /* beta is 0 on the first sweep after a restart, and the
                 * extrapolation then only moves previous on. */
                extrapolate = rcdMomentum_Next(&shared->momentum, shared->change, &beta);
                if (!extrapolate) {
                    for (int g = 0; g < cs->group_count; g++) {
                        const rcdRowGroup *group = &cs->groups[g];
                        rcdImpulseGroup *p = &cs->previous[g];
                        memcpy(p->n, group->impulse_n, sizeof p->n);
                        memcpy(p->t, group->impulse_t, sizeof p->t);
                        memcpy(p->m, group->impulse_m, sizeof p->m);
                    }
                    for (int s = 0; s < cs->serial_count; s++)
                        cs->serial_previous[s] = w->rows[cs->serial_rows[s]].impulse;
                    memcpy(cs->velocity_before, v, (size_t)w->body_count * sizeof *v);
                }
            }
        }
        if (extrapolate) {
            OMP(omp for schedule(static))
            for (int b = 0; b < w->body_count; b++) extrapolate_body(&v[b], &cs->velocity_before[b], beta);
        }
    }
}

static void solve_coloured(rcdWorld *w, rcdStepStats *stats, bool momentum) {
    rcdContacts_Colour(w);
    rcdColouredSweep *cs = w->solver_workspace;
    SolveState shared = {.converged = w->contact_count == 0, .momentum = rcdMomentum_Start()};
#ifdef _OPENMP
    /* Inside a caller's parallel region (one world a thread, say) orphaned
     * constructs would bind to the caller's team: there even one thread
     * gets a team of its own. */
    const int threads = thread_count(w);
    if (threads > 1 || omp_in_parallel()) {
        OMP(omp parallel num_threads(threads))
        run_sweeps(w, &shared, momentum);
    } else run_sweeps(w, &shared, momentum);
#else
    run_sweeps(w, &shared, momentum);
#endif
    /* A step that stopped on the residual test has just copied them, and
     * nothing has moved since. */
    if (!(momentum && shared.converged)) copy_impulses_back(w);
    for (int g = 0; g < cs->group_count; g++)
        for (int lane = 0; lane < cs->groups[g].lanes; lane++) {
            const int slot = 4 * g + lane, c = cs->source_row[slot];
            w->infos[c].sliding = cs->status[slot] & 1;
            w->infos[c].rolling = (cs->status[slot] >> 1) & 1;
        }
    record_solve(w, stats, shared.sweep, shared.converged, shared.change);
}

void rcdContacts_SolveColoured(rcdWorld *w, rcdStepStats *stats) { solve_coloured(w, stats, false); }

void rcdContacts_SolveColouredAccelerated(rcdWorld *w, rcdStepStats *stats) { solve_coloured(w, stats, true); }

void rcdColouredSweep_Destroy(void *workspace) {
    rcdColouredSweep *cs = workspace;
    if (!cs) return;
    free(cs->groups);
    free(cs->source_row);
    free(cs->status);
    free(cs->row_colour);
    free(cs->serial_rows);
    free(cs->previous);
    free(cs->serial_previous);
    free(cs->block_first);
    free(cs->block_change);
    free(cs->block_impulse);
    free(cs->body_colours);
    free(cs->velocity_before);
    free(cs);
}

size_t rcdColouredSweep_MemoryBytes(const void *workspace) {
    const rcdColouredSweep *cs = workspace;
    if (!cs) return 0;
    const size_t per_group = sizeof *cs->groups + sizeof *cs->previous + 4 * (sizeof *cs->source_row + sizeof *cs->status);
    const size_t per_row = sizeof *cs->row_colour + sizeof *cs->serial_rows + sizeof *cs->serial_previous;
    const size_t groups = cs->row_capacity ? (size_t)groups_needed(cs->row_capacity) : 0;
    const size_t blocks = cs->row_capacity ? (size_t)blocks_needed((int)groups) : 0;
    return sizeof *cs + groups * per_group + (size_t)cs->row_capacity * per_row + blocks * (sizeof(int) + 2 * sizeof(double)) +
           (cs->row_capacity ? sizeof(int) : 0) +
           (size_t)cs->body_capacity * (sizeof *cs->body_colours + sizeof *cs->velocity_before);
}
