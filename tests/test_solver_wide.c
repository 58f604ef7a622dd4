/* The coloured sweeps' four-wide update and momentum step
 * (contact_kernel_wide.c) against the scalar ones they stand in for
 * (contact_kernel.h), bit for bit: on random
 * "colours" of contacts (no two share a disk; some against the fixed bottom
 * wall, which many share) whose impulses, velocities and coefficients put
 * the contacts in every state (opening, sticking, sliding either way,
 * rolling, both, mu = 0 and mu = inf, speculative contacts with a normal
 * bias), at full and half relaxation and at counts that are not multiples
 * of four. Velocities, impulses, statuses, the previous impulses and the two
 * sums of the stopping rule must all be the same doubles, for the plain
 * sweep and for the sweep with the momentum step fused in. The fused sweep
 * (bodies extrapolated, then each contact projecting at its turn) must also
 * give, on a colour, the impulses and velocities of the one-pass momentum
 * step followed by a plain sweep, to rounding. Both shortcuts for contacts
 * that start without an impulse and stay open (the wide kernel's for whole
 * groups, sweep_rows' for single rows) are held to the same doubles. */
#include <string.h>

#include "check.h"
#include "engine/contact_kernel.h"
#include "engine/contact_kernel_wide.h"
#include "lab/random.h"

static double uniform(rcdRandom *rng, double lo, double hi) { return lo + (hi - lo) * rcdRandom_Uniform(rng); }

typedef struct Disk {
    double inv_mass, inv_inertia, radius;
} Disk;

static Disk random_disk(rcdRandom *rng) {
    const double radius = uniform(rng, 0.3, 1.2);
    const double mass = M_PI * radius * radius;
    return (Disk){1.0 / mass, 2.0 / (mass * radius * radius), radius};
}

static double random_coefficient(rcdRandom *rng) {
    const double u = rcdRandom_Uniform(rng);
    if (u < 0.1) return 0.0;
    if (u < 0.25) return INFINITY;
    return uniform(rng, 0.01, 1.0);
}

/* Contact k joins disk 2k+2 (or the bottom wall, body 0) and disk 2k+3, with
 * the Delassus entries rcdContacts_Build would give it. */
static void random_colour(rcdRandom *rng, rcdContactRow *rows, int count, rcdVelocity *v, int bodies) {
    v[0] = (rcdVelocity){0.0, 0.0, 0.0, 0.0};
    for (int b = 1; b < bodies; b++)
        v[b] = (rcdVelocity){uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -2, 2), 0.0};
    for (int k = 0; k < count; k++) {
        const bool wall = rcdRandom_Uniform(rng) < 0.25;
        const Disk di = random_disk(rng), dj = random_disk(rng);
        const double angle = uniform(rng, 0, 2 * M_PI);
        rcdContactRow *row = &rows[k];
        *row = (rcdContactRow){0};
        row->i = wall ? 0 : 2 * k + 2;
        row->j = 2 * k + 3;
        row->nx = wall ? 0.0 : cos(angle);
        row->ny = wall ? 1.0 : sin(angle);
        row->radius_i = wall ? 0.0 : di.radius;
        row->radius_j = dj.radius;
        row->inv_mass_n_i = row->inv_mass_t_i = wall ? 0.0 : di.inv_mass;
        row->inv_inertia_i = wall ? 0.0 : di.inv_inertia;
        row->inv_mass_n_j = row->inv_mass_t_j = dj.inv_mass;
        row->inv_inertia_j = dj.inv_inertia;
        const double ri = row->radius_i, rj = row->radius_j, Ii = row->inv_inertia_i, Ij = row->inv_inertia_j;
        row->w_nn = row->inv_mass_n_i + row->inv_mass_n_j;
        row->w_tt = row->inv_mass_t_i + row->inv_mass_t_j + ri * ri * Ii + rj * rj * Ij;
        row->w_tm = rj * Ij - ri * Ii;
        row->w_mm = Ii + Ij;
        row->mu_s = random_coefficient(rng);
        row->mu_r = random_coefficient(rng);
        row->lever = ri + rj;
        row->normal_bias = rcdRandom_Uniform(rng) < 0.2 ? uniform(rng, 0.0, 0.5) : 0.0;
        /* Impulses on both sides of their bounds, so that the local solves
         * land in every state. */
        const double rn = rcdRandom_Uniform(rng) < 0.15 ? 0.0 : uniform(rng, 0.0, 1.0);
        row->impulse = (rcdImpulse){rn, uniform(rng, -1, 1) * rn, uniform(rng, -1, 1) * rn * row->lever};
    }
}

/* With previous, the fused sweep (update_contact_extrapolated). */
static void scalar_sweep(rcdVelocity *v, rcdContactRow *rows, rcdImpulse *previous, double beta, uint8_t *status,
                         int count, double relaxation, double *change, double *impulse) {
    *change = *impulse = 0.0;
    for (int k = 0; k < count; k++) {
        const bool fixed = rows[k].i == BODY_BOTTOM_WALL;
        const rcdContactUpdate u =
            previous ? update_contact_extrapolated(v, &rows[k], &previous[k], beta, fixed, relaxation)
                     : update_contact_relaxed(v, &rows[k], fixed, relaxation);
        status[k] = (uint8_t)(u.sliding | u.rolling << 1);
        *change += u.change;
        *impulse += u.impulse;
    }
}

enum { MAX_CONTACTS = 203, BODIES = 2 * MAX_CONTACTS + 4, MAX_GROUPS = (MAX_CONTACTS + 3) / 4 };

/* The rows into groups of four as the coloured sweep lays out one colour,
 * the last group padded; the number of groups. */
static int pack_rows(const rcdContactRow *rows, int count, rcdRowGroup *groups) {
    const int group_count = (count + 3) / 4;
    for (int slot = 0; slot < 4 * group_count; slot++) {
        if (slot < count) rcdWide_PutRow(&groups[slot / 4], slot % 4, &rows[slot]);
        else rcdWide_PutPad(&groups[slot / 4], slot % 4);
    }
    for (int g = 0; g < group_count; g++) groups[g].lanes = count - 4 * g < 4 ? count - 4 * g : 4;
    return group_count;
}

/* Whether the contacts of group g (as pack_rows lays them out) all carry
 * the impulse +0: where an update leaves them so, the wide sweep may skip
 * the group (contact_kernel_wide.c, group_stays_open). */
static bool impulse_unloaded(rcdImpulse r) {
    static const rcdImpulse none = {0.0, 0.0, 0.0};
    return memcmp(&r, &none, sizeof none) == 0;
}

static bool group_unloaded(const rcdContactRow *rows, int count, int g) {
    for (int k = 4 * g; k < 4 * g + 4 && k < count; k++)
        if (!impulse_unloaded(rows[k].impulse)) return false;
    return true;
}

/* The same for the momentum step's previous impulses. */
static bool group_previous_unloaded(const rcdImpulse *previous, int count, int g) {
    for (int k = 4 * g; k < 4 * g + 4 && k < count; k++)
        if (!impulse_unloaded(previous[k])) return false;
    return true;
}

static void unpack_impulses(const rcdRowGroup *groups, int count, rcdContactRow *rows) {
    for (int k = 0; k < count; k++) rows[k].impulse = rcdWide_LaneImpulse(&groups[k / 4], k % 4);
}

static void pack_impulses(const rcdImpulse *impulses, int count, rcdImpulseGroup *groups) {
    for (int slot = 0; slot < 4 * ((count + 3) / 4); slot++) {
        const rcdImpulse r = slot < count ? impulses[slot] : (rcdImpulse){0.0, 0.0, 0.0};
        groups[slot / 4].n[slot % 4] = r.normal;
        groups[slot / 4].t[slot % 4] = r.tangential;
        groups[slot / 4].m[slot % 4] = r.rolling;
    }
}

static void unpack_previous(const rcdImpulseGroup *groups, int count, rcdImpulse *impulses) {
    for (int k = 0; k < count; k++)
        impulses[k] = (rcdImpulse){groups[k / 4].n[k % 4], groups[k / 4].t[k % 4], groups[k / 4].m[k % 4]};
}

int main(void) {
    rcdRandom rng;
    rcdRandom_Seed(&rng, 7);
    static rcdContactRow rows_scalar[MAX_CONTACTS], rows_wide[MAX_CONTACTS];
    static rcdVelocity v_scalar[BODIES], v_wide[BODIES];
    static uint8_t status_scalar[MAX_CONTACTS], status_wide[4 * MAX_GROUPS];
    static rcdRowGroup groups[MAX_GROUPS];
    static uint8_t status_reference[MAX_CONTACTS];
    static rcdImpulseGroup previous_groups[MAX_GROUPS];
    static rcdImpulse previous_scalar[MAX_CONTACTS], previous_wide[MAX_CONTACTS];
    static rcdVelocity before_scalar[BODIES], before_wide[BODIES], v_reference[BODIES];
    static rcdContactRow rows_reference[MAX_CONTACTS], rows_serial[MAX_CONTACTS];
    static rcdVelocity v_serial[BODIES];
    static rcdContactInfo infos_serial[MAX_CONTACTS];
    static rcdImpulse previous_reference[MAX_CONTACTS];
    double worst_velocity_difference = 0.0, worst_impulse_difference = 0.0;
    const int counts[] = {1, 3, 4, 5, 32, 37, MAX_CONTACTS};
    int states[4] = {0}, opening = 0, clipped = 0, mismatched_trials = 0, groups_left_as_they_were = 0,
        fused_groups_left_as_they_were = 0;
    for (int trial = 0; trial < 400; trial++) {
        const int count = counts[trial % (int)(sizeof counts / sizeof counts[0])];
        const double relaxation = trial % 3 == 2 ? 0.5 : 1.0;
        random_colour(&rng, rows_scalar, count, v_scalar, BODIES);
        memcpy(rows_wide, rows_scalar, sizeof rows_scalar);
        memcpy(v_wide, v_scalar, sizeof v_scalar);
        /* Several sweeps, so that later ones start from solved impulses. */
        for (int sweep = 0; sweep < 3; sweep++) {
            double change_s, impulse_s, change_w, impulse_w;
            bool unloaded_before[MAX_GROUPS];
            for (int g = 0; g < (count + 3) / 4; g++) unloaded_before[g] = group_unloaded(rows_scalar, count, g);
            /* The serial-order sweep (sweep_rows, with its shortcut for the
             * rows that stay open) on a copy, against the plain updates. */
            memcpy(rows_serial, rows_scalar, sizeof rows_scalar);
            memcpy(v_serial, v_scalar, sizeof v_scalar);
            rcdWorld serial_world = {.velocity = v_serial, .rows = rows_serial, .infos = infos_serial,
                                     .contact_count = count};
            double change_serial, impulse_serial;
            sweep_rows(&serial_world, relaxation, &change_serial, &impulse_serial);
            scalar_sweep(v_scalar, rows_scalar, NULL, 0.0, status_scalar, count, relaxation, &change_s, &impulse_s);
            bool same_serial = memcmp(&change_s, &change_serial, sizeof change_s) == 0 &&
                               memcmp(&impulse_s, &impulse_serial, sizeof impulse_s) == 0 &&
                               memcmp(v_scalar, v_serial, sizeof v_scalar) == 0 &&
                               memcmp(rows_scalar, rows_serial, (size_t)count * sizeof *rows_scalar) == 0;
            for (int k = 0; k < count; k++)
                same_serial &= status_scalar[k] == (uint8_t)(infos_serial[k].sliding | infos_serial[k].rolling << 1);
            CHECK(same_serial);
            for (int g = 0; g < (count + 3) / 4; g++)
                groups_left_as_they_were += unloaded_before[g] && group_unloaded(rows_scalar, count, g);
            const int group_count = pack_rows(rows_wide, count, groups);
            rcdWide_SweepGroups(v_wide, groups, status_wide, group_count, relaxation, &change_w, &impulse_w);
            unpack_impulses(groups, count, rows_wide);
            const bool same = memcmp(&change_s, &change_w, sizeof change_s) == 0 &&
                              memcmp(&impulse_s, &impulse_w, sizeof impulse_s) == 0 &&
                              memcmp(v_scalar, v_wide, sizeof v_scalar) == 0 &&
                              memcmp(rows_scalar, rows_wide, (size_t)count * sizeof *rows_scalar) == 0 &&
                              memcmp(status_scalar, status_wide, (size_t)count) == 0;
            CHECK(same);
            if (!same) mismatched_trials++;
            if (sweep == 2)
                for (int k = 0; k < count; k++) {
                    if (status_scalar[k] == 0 && rows_scalar[k].impulse.normal == 0.0) opening++;
                    else states[status_scalar[k]]++;
                }
            /* The momentum step between sweeps, with a factor that pushes
             * some impulses out of their cones, so that the projection acts. */
            const double beta = 0.3 + 0.6 * rcdRandom_Uniform(&rng);
            for (int k = 0; k < count; k++) {
                const rcdImpulse r = rows_scalar[k].impulse;
                previous_scalar[k] = (rcdImpulse){r.normal * uniform(&rng, 0.0, 4.0) + uniform(&rng, 0.0, 0.2),
                                                  uniform(&rng, -1, 1), uniform(&rng, -1, 1)};
                /* Most contacts open in both sweeps, as in a packing, so that
                 * the fused sweep's shortcut for them is compared too. */
                if (impulse_unloaded(r) && rcdRandom_Uniform(&rng) < 0.8) previous_scalar[k] = r;
            }
            memcpy(previous_wide, previous_scalar, sizeof previous_scalar);
            /* Where the bodies were with the impulses previous: v + W (previous
             * - r), contact by contact (a colour's contacts share no disk). */
            memcpy(before_scalar, v_scalar, sizeof v_scalar);
            for (int k = 0; k < count; k++) {
                const rcdImpulse r = rows_scalar[k].impulse, q = previous_scalar[k];
                apply_impulse_to_j(&before_scalar[rows_scalar[k].j], &rows_scalar[k], q.normal - r.normal,
                                   q.tangential - r.tangential, q.rolling - r.rolling);
                if (rows_scalar[k].i != BODY_BOTTOM_WALL)
                    apply_impulse_to_i(&before_scalar[rows_scalar[k].i], &rows_scalar[k], q.normal - r.normal,
                                       q.tangential - r.tangential, q.rolling - r.rolling);
            }
            memcpy(before_wide, before_scalar, sizeof before_scalar);
            for (int k = 0; k < count; k++) {
                const rcdExtrapolatedImpulse e = extrapolate_impulse(&rows_scalar[k], previous_scalar[k], beta);
                if (e.projected.normal == 0.0 && e.extrapolated.normal < 0.0) clipped++;
            }
            /* The one-pass step of the other variants and a plain sweep, for
             * reference. */
            memcpy(v_reference, v_scalar, sizeof v_scalar);
            memcpy(rows_reference, rows_scalar, sizeof rows_scalar);
            memcpy(previous_reference, previous_scalar, sizeof previous_scalar);
            for (int k = 0; k < count; k++)
                extrapolate_row(v_reference, &rows_reference[k], &previous_reference[k], beta,
                                rows_reference[k].i == BODY_BOTTOM_WALL);
            double change_r, impulse_r;
            scalar_sweep(v_reference, rows_reference, NULL, 0.0, status_reference, count, relaxation, &change_r,
                         &impulse_r);
            /* The fused sweep, scalar and wide. */
            for (int b = 0; b < BODIES; b++) {
                extrapolate_body(&v_scalar[b], &before_scalar[b], beta);
                extrapolate_body(&v_wide[b], &before_wide[b], beta);
            }
            scalar_sweep(v_scalar, rows_scalar, previous_scalar, beta, status_scalar, count, relaxation, &change_s,
                         &impulse_s);
            bool fused_unloaded_before[MAX_GROUPS];
            for (int g = 0; g < group_count; g++)
                fused_unloaded_before[g] = group_unloaded(rows_scalar, count, g) &&
                                           group_previous_unloaded(previous_scalar, count, g);
            pack_rows(rows_wide, count, groups);
            pack_impulses(previous_wide, count, previous_groups);
            rcdWide_SweepGroupsExtrapolated(v_wide, groups, previous_groups, beta, status_wide, group_count,
                                            relaxation, &change_w, &impulse_w);
            unpack_impulses(groups, count, rows_wide);
            unpack_previous(previous_groups, count, previous_wide);
            for (int g = 0; g < group_count; g++)
                fused_groups_left_as_they_were += fused_unloaded_before[g] && group_unloaded(rows_scalar, count, g);
            const bool same_fused = memcmp(&change_s, &change_w, sizeof change_s) == 0 &&
                                    memcmp(&impulse_s, &impulse_w, sizeof impulse_s) == 0 &&
                                    memcmp(v_scalar, v_wide, sizeof v_scalar) == 0 &&
                                    memcmp(rows_scalar, rows_wide, (size_t)count * sizeof *rows_scalar) == 0 &&
                                    memcmp(status_scalar, status_wide, (size_t)count) == 0 &&
                                    memcmp(previous_scalar, previous_wide, (size_t)count * sizeof *previous_scalar) == 0;
            CHECK(same_fused);
            if (!same_fused) mismatched_trials++;
            /* Fused, the step gives the one-pass step's previous impulses to
             * the bit, and its new impulses and velocities to rounding
             * (velocities and impulses of order 1, the largest inverse inertia
             * about 80): on a colour no contact sees another's projection. */
            double velocity_difference = 0.0, impulse_difference = 0.0;
            for (int b = 0; b < BODIES; b++) {
                const rcdVelocity x = v_scalar[b], y = v_reference[b];
                velocity_difference = fmax(velocity_difference, fabs(x.vx - y.vx));
                velocity_difference = fmax(velocity_difference, fabs(x.vy - y.vy));
                velocity_difference = fmax(velocity_difference, fabs(x.w - y.w));
            }
            for (int k = 0; k < count; k++) {
                const rcdImpulse x = rows_scalar[k].impulse, y = rows_reference[k].impulse;
                impulse_difference = fmax(impulse_difference, fabs(x.normal - y.normal));
                impulse_difference = fmax(impulse_difference, fabs(x.tangential - y.tangential));
                impulse_difference = fmax(impulse_difference, fabs(x.rolling - y.rolling));
            }
            const bool as_one_pass =
                memcmp(previous_scalar, previous_reference, (size_t)count * sizeof *previous_scalar) == 0 &&
                velocity_difference <= 1e-10 && impulse_difference <= 1e-10 &&
                fabs(change_s - change_r) <= 1e-9 * (1.0 + change_r) && fabs(impulse_s - impulse_r) <= 1e-9 * impulse_r;
            CHECK(as_one_pass);
            if (!as_one_pass) mismatched_trials++;
            worst_velocity_difference = fmax(worst_velocity_difference, velocity_difference);
            worst_impulse_difference = fmax(worst_impulse_difference, impulse_difference);
        }
    }
    /* The random colours must reach every state, or the test proves less
     * than it says. */
    CHECK(states[0] > 100 && states[1] > 100 && states[2] > 100 && states[3] > 100);
    CHECK(opening > 100);
    /* ...and the momentum step must clip some normal impulses to 0, so that
     * the fused projection acts. */
    CHECK(clipped > 100);
    /* ...and some whole groups must stay open without an impulse, so that
     * the wide sweep's shortcut for them is compared too. */
    CHECK(groups_left_as_they_were > 20 && fused_groups_left_as_they_were > 20);
    printf("states after the last sweep (stick, slide, roll, both): %d %d %d %d; opening %d; normals clipped by "
           "the momentum step %d; groups left without an impulse by a plain sweep %d, by a fused one %d; trials "
           "with a mismatch %d; fused momentum step against one pass and a sweep: velocities within %.2g, impulses "
           "within %.2g\n",
           states[0], states[1], states[2], states[3], opening, clipped, groups_left_as_they_were,
           fused_groups_left_as_they_were, mismatched_trials, worst_velocity_difference, worst_impulse_difference);
    return check_report("test_solver_wide");
}
