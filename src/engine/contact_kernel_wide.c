/* The per-contact update of contact_kernel.h, four contacts at a time, for
 * the coloured sweeps: the contacts of a colour share no body that is
 * written (the bottom wall, body i of its contacts, never is), so four
 * consecutive ones can be updated at once.
 *
 * Why: in the serial-order sweep an update is about 240 instructions with
 * 1.5 mispredicted branches, most in the local solver's state tests, whose
 * outcomes follow the contacts' states (docs/PERFORMANCE.md, "What cachegrind says").
 * Here the local problem is solved four lanes at a time and the answers are
 * selected lane by lane, so the local solve has no branch that follows one
 * contact's state, and the arithmetic runs four wide. The rows come in
 * groups of four stored field by field (rcdRowGroup), so that a field of
 * four contacts is one load. A body's velocity is one 32-byte vector
 * (rcdVelocity), so the four contacts' bodies are read with a load each and
 * a transpose, and a body is updated with one load, add and store:
 * gathering and scattering them component by component made a step up to
 * 1.12 times as long (commit b6ec69d). Only the box
 * problem's candidates are skipped for the contacts that do not need them:
 * those lanes are packed together first (rcdWide_SweepGroups).
 *
 * The result is the scalar update's, bit for bit: every lane does the same
 * IEEE operations in the same order as update_contact_inlined and
 * rcdLocal_Solve (no contraction into fused multiply-adds: ISO C mode, and
 * the AVX2 clone is not given FMA), the candidates of the box problem are
 * taken in the scalar order with the same strict comparison, and the sums
 * of the stopping rule are added lane after lane. tests/test_solver_wide.c
 * checks this against the scalar kernel with memcmp. */
#include "engine/contact_kernel_wide.h"

#include <string.h>

#include "engine/contact_kernel.h"
#include "engine/contact_law_lanes.h"

static inline RCD_ALWAYS_INLINE d4 load4(const double *p) {
    d4 x;
    memcpy(&x, p, sizeof x);
    return x;
}

static inline RCD_ALWAYS_INLINE void store4(double *p, d4 x) { memcpy(p, &x, sizeof x); }

static inline RCD_ALWAYS_INLINE void store_mask4(long long *p, m4 x) { memcpy(p, &x, sizeof x); }

#define LANES(field) load4(group->field)

_Static_assert(sizeof(rcdVelocity) == 4 * sizeof(double), "a velocity is one vector");

static inline RCD_ALWAYS_INLINE d4 load_velocity(const rcdVelocity *v) { return load4(&v->vx); }

/* The velocities of four bodies (vx, vy, w, unused each) as three vectors of
 * four: vx, vy and w. */
static inline RCD_ALWAYS_INLINE void transpose_in(const d4 body[4], d4 *vx, d4 *vy, d4 *w) {
    const m4 low = {0, 4, 2, 6}, high = {1, 5, 3, 7}, front = {0, 1, 4, 5}, back = {2, 3, 6, 7};
    const d4 t0 = __builtin_shuffle(body[0], body[1], low), t1 = __builtin_shuffle(body[0], body[1], high);
    const d4 t2 = __builtin_shuffle(body[2], body[3], low), t3 = __builtin_shuffle(body[2], body[3], high);
    *vx = __builtin_shuffle(t0, t2, front);
    *vy = __builtin_shuffle(t1, t3, front);
    *w = __builtin_shuffle(t0, t2, back);
}

/* The inverse: four lanes' (x, y, w) as one vector a lane, unused 0. */
static inline RCD_ALWAYS_INLINE void transpose_out(d4 x, d4 y, d4 w, d4 lane[4]) {
    const m4 low = {0, 4, 2, 6}, high = {1, 5, 3, 7}, front = {0, 1, 4, 5}, back = {2, 3, 6, 7};
    const d4 zero = {0.0, 0.0, 0.0, 0.0};
    const d4 t0 = __builtin_shuffle(x, y, low), t1 = __builtin_shuffle(x, y, high);
    const d4 t2 = __builtin_shuffle(w, zero, low), t3 = __builtin_shuffle(w, zero, high);
    lane[0] = __builtin_shuffle(t0, t2, front);
    lane[1] = __builtin_shuffle(t1, t3, front);
    lane[2] = __builtin_shuffle(t0, t2, back);
    lane[3] = __builtin_shuffle(t1, t3, back);
}

/* The box problem's candidates with component t (hold_t) or m held at +
 * and then - its bound, as in rcdLocal_SolveBox, each kept where its
 * violation is strictly below the best so far. Where the held bound is not
 * finite the candidates are skipped there (violation +inf never wins, as
 * the scalar loop's continue). */
static inline RCD_ALWAYS_INLINE void box_candidates(bool hold_t, d4 a, d4 c, d4 d, d4 bt, d4 bm, d4 Bt, d4 Bm,
                                                    d4 *best_violation, d4 *best_t, d4 *best_m) {
    const d4 infinity = splat4(INFINITY);
    const m4 finite = abs4(hold_t ? Bt : Bm) < infinity;
    for (int sign = 1; sign >= -1; sign -= 2) {
        d4 xt, xm;
        const d4 violation = law4_box_candidate(hold_t, splat4((double)sign), a, c, d, bt, bm, Bt, Bm, &xt, &xm);
        const d4 candidate = select4(finite, violation, infinity);
        const m4 better = candidate < *best_violation;
        *best_violation = select4(better, candidate, *best_violation);
        *best_t = select4(better, xt, *best_t);
        *best_m = select4(better, xm, *best_m);
    }
}

/* Adds four impulse changes (dn, dt, dm) to their contacts' bodies as
 * apply_impulse does, body i left alone where it is the fixed bottom wall,
 * and only in the group's lanes where `where` is set. */
static inline RCD_ALWAYS_INLINE void apply_to_lanes_where(rcdVelocity *restrict v, const rcdRowGroup *group,
                                                          m4 where, d4 dn, d4 dt, d4 dm) {
    const d4 nx = LANES(nx), ny = LANES(ny), tx = -ny, ty = nx;
    const d4 mnj = LANES(inv_mass_n_j), mtj = LANES(inv_mass_t_j), ij = LANES(inv_inertia_j);
    const d4 mni = LANES(inv_mass_n_i), mti = LANES(inv_mass_t_i), ii = LANES(inv_inertia_i);
    const d4 dvjx = mnj * dn * nx + mtj * dt * tx, dvjy = mnj * dn * ny + mtj * dt * ty;
    const d4 dvjw = ij * (-LANES(radius_j) * dt - dm);
    const d4 dvix = mni * dn * nx + mti * dt * tx, dviy = mni * dn * ny + mti * dt * ty;
    const d4 dviw = ii * (-LANES(radius_i) * dt + dm);
    /* Body i's x and y are decreased: x - y is x + (-y) in IEEE arithmetic,
     * so adding the negated changes gives the scalar update's bits. */
    d4 to_j[4], to_i[4];
    transpose_out(dvjx, dvjy, dvjw, to_j);
    transpose_out(-dvix, -dviy, dviw, to_i);
    for (int l = 0; l < group->lanes; l++) {
        if (!where[l]) continue;
        rcdVelocity *pj = &v[group->j[l]];
        store4(&pj->vx, load_velocity(pj) + to_j[l]);
        if (group->i[l] != BODY_BOTTOM_WALL) {
            rcdVelocity *pi = &v[group->i[l]];
            store4(&pi->vx, load_velocity(pi) + to_i[l]);
        }
    }
}

/* Groups solved per pass of the sweep below: the coloured sweeps' block
 * size, so that a block is one chunk. */
enum { CHUNK_GROUPS = RCD_WIDE_BLOCK_GROUPS, CHUNK = 4 * CHUNK_GROUPS };

/* What the first pass over a chunk leaves for the box problem and for the
 * last pass, lane by lane (lane k of a chunk is lane k % 4 of its group
 * k / 4); the Delassus entries are read from the groups. */
typedef struct ChunkLanes {
    double bt[CHUNK], bm[CHUNK], Bt[CHUNK], Bm[CHUNK];
    double rn_trial[CHUNK], box_t[CHUNK], box_m[CHUNK];
    long long needs_box[CHUNK];
    /* Fused momentum step only: the projected impulse z each lane's update
     * starts from, and z - y, which the bodies still have to receive. */
    double base_n[CHUNK], base_t[CHUNK], base_m[CHUNK];
    double correction_n[CHUNK], correction_t[CHUNK], correction_m[CHUNK];
} ChunkLanes;

/* The fused momentum step's impulses of one group, as extrapolate_impulse
 * gives them lane by lane: y = r + beta (r - previous) into *y and its
 * projection onto the cone into *z; previous becomes r. */
static inline RCD_ALWAYS_INLINE void extrapolate_lanes(const rcdRowGroup *group, rcdImpulseGroup *previous,
                                                       d4 beta, d4 y[3], d4 z[3]) {
    const d4 r_n = LANES(impulse_n), r_t = LANES(impulse_t), r_m = LANES(impulse_m);
    const d4 p_n = load4(previous->n), p_t = load4(previous->t), p_m = load4(previous->m);
    y[0] = r_n + beta * (r_n - p_n);
    y[1] = r_t + beta * (r_t - p_t);
    y[2] = r_m + beta * (r_m - p_m);
    z[0] = y[0];
    z[1] = y[1];
    z[2] = y[2];
    law4_project(LANES(mu_s), LANES(mu_r), LANES(lever), &z[0], &z[1], &z[2]);
    store4(previous->n, r_n);
    store4(previous->t, r_t);
    store4(previous->m, r_m);
}

/* First pass, one group into lanes [first, first + 4) of the chunk: the
 * local velocity, Signorini's trial impulse and the box problem's free
 * solution. A pad lane reads the bottom wall's velocity and opens. With
 * fused, the momentum step first (update_contact_extrapolated): the free
 * velocity removes y, which the bodies carry, and z is kept for the last
 * pass. */
static inline RCD_ALWAYS_INLINE void solve_free_lanes(const rcdVelocity *restrict v, const rcdRowGroup *group,
                                                      ChunkLanes *lanes, int first, bool fused,
                                                      rcdImpulseGroup *previous, d4 beta) {
    const d4 zero = splat4(0.0);
    d4 body_i[4], body_j[4];
    for (int l = 0; l < 4; l++) {
        body_i[l] = load_velocity(&v[group->i[l]]);
        body_j[l] = load_velocity(&v[group->j[l]]);
    }
    d4 vix, viy, viw, vjx, vjy, vjw;
    transpose_in(body_i, &vix, &viy, &viw);
    transpose_in(body_j, &vjx, &vjy, &vjw);
    const d4 nx = LANES(nx), ny = LANES(ny), radius_i = LANES(radius_i), radius_j = LANES(radius_j);

    /* local_velocity */
    const d4 dvx = vjx - vix, dvy = vjy - viy;
    const d4 un = dvx * nx + dvy * ny;
    const d4 ut = -dvx * ny + dvy * nx - viw * radius_i - vjw * radius_j;
    const d4 wr = viw - vjw;

    d4 held_n = LANES(impulse_n), held_t = LANES(impulse_t), held_m = LANES(impulse_m);
    if (fused) {
        d4 y[3], z[3];
        extrapolate_lanes(group, previous, beta, y, z);
        held_n = y[0];
        held_t = y[1];
        held_m = y[2];
        store4(&lanes->base_n[first], z[0]);
        store4(&lanes->base_t[first], z[1]);
        store4(&lanes->base_m[first], z[2]);
        store4(&lanes->correction_n[first], z[0] - y[0]);
        store4(&lanes->correction_t[first], z[1] - y[1]);
        store4(&lanes->correction_m[first], z[2] - y[2]);
    }
    const d4 w_nn = LANES(w_nn), a = LANES(w_tt), c = LANES(w_tm), d = LANES(w_mm);
    const d4 free_n = un + LANES(normal_bias) - w_nn * held_n;
    const d4 bt = ut - a * held_t - c * held_m;
    const d4 bm = wr - c * held_t - d * held_m;

    /* rcdLocal_Solve: Signorini, then the box problem's free solution. */
    const d4 rn_trial = law4_signorini_impulse(w_nn, free_n);
    const m4 closed = rn_trial > zero;
    const d4 Bt = law4_sliding_threshold(LANES(mu_s), rn_trial);
    const d4 Bm = law4_rolling_threshold(LANES(mu_r), LANES(lever), rn_trial);
    d4 xt_free, xm_free;
    law4_box_free(a, c, d, bt, bm, &xt_free, &xm_free);
    const m4 inside = (abs4(xt_free) <= Bt) & (abs4(xm_free) <= Bm);

    store4(&lanes->bt[first], bt);
    store4(&lanes->bm[first], bm);
    store4(&lanes->Bt[first], Bt);
    store4(&lanes->Bm[first], Bm);
    store4(&lanes->rn_trial[first], rn_trial);
    store4(&lanes->box_t[first], xt_free);
    store4(&lanes->box_m[first], xm_free);
    /* An opening contact's box solution is never used. */
    store_mask4(&lanes->needs_box[first], closed & ~inside);
}

/* Whether a group's update would leave it as it is: every lane without an
 * impulse (and, fused, without one in the sweep before, so that y = z = 0)
 * and opening, Signorini's free normal velocity not negative. Without an
 * impulse means +0 in every component: the update would turn a -0 into +0.
 * Then the full update gives every lane the impulse +0, adds changes of 0
 * to the bodies and 0 to the sums, and sets no status: the group can be
 * left alone. (Adding +0 may turn a velocity component of exactly -0
 * into +0; left alone it stays -0: the same zero, not the same bits.) The
 * test reads a third of what the update does (no angular
 * velocities, no Delassus block, no division) and writes nothing. */
static inline RCD_ALWAYS_INLINE bool group_stays_open(const rcdVelocity *restrict v, const rcdRowGroup *group,
                                                      bool fused, const rcdImpulseGroup *previous) {
    const m4 none = {0, 0, 0, 0};
    m4 unloaded = ((m4)LANES(impulse_n) | (m4)LANES(impulse_t) | (m4)LANES(impulse_m)) == none;
    if (fused) unloaded &= ((m4)load4(previous->n) | (m4)load4(previous->t) | (m4)load4(previous->m)) == none;
    if (!(unloaded[0] & unloaded[1] & unloaded[2] & unloaded[3])) return false;
    d4 relative[4], dvx, dvy, dvw;
    for (int l = 0; l < 4; l++) relative[l] = load_velocity(&v[group->j[l]]) - load_velocity(&v[group->i[l]]);
    transpose_in(relative, &dvx, &dvy, &dvw);
    (void)dvw;
    const m4 opens = dvx * LANES(nx) + dvy * LANES(ny) + LANES(normal_bias) >= splat4(0.0);
    return opens[0] & opens[1] & opens[2] & opens[3];
}

#define PICK(field) (d4){lanes->field[pick[0]], lanes->field[pick[1]], lanes->field[pick[2]], lanes->field[pick[3]]}
#define PICK_GROUP(field)                                                                                       \
    (d4) {                                                                                                      \
        groups[pick[0] / 4].field[pick[0] % 4], groups[pick[1] / 4].field[pick[1] % 4],                         \
            groups[pick[2] / 4].field[pick[2] % 4], groups[pick[3] / 4].field[pick[3] % 4]                      \
    }

/* Second pass: the four candidates with a component at a bound, for four of
 * the chunk's lanes whose free solution left the box (pick may repeat a
 * lane). */
static inline RCD_ALWAYS_INLINE void solve_box_lanes(const rcdRowGroup *groups, ChunkLanes *lanes, const int pick[4]) {
    const d4 a = PICK_GROUP(w_tt), c = PICK_GROUP(w_tm), d = PICK_GROUP(w_mm);
    const d4 bt = PICK(bt), bm = PICK(bm), Bt = PICK(Bt), Bm = PICK(Bm);
    d4 best_violation = splat4(INFINITY), best_t = splat4(0.0), best_m = splat4(0.0);
    box_candidates(true, a, c, d, bt, bm, Bt, Bm, &best_violation, &best_t, &best_m);
    box_candidates(false, a, c, d, bt, bm, Bt, Bm, &best_violation, &best_t, &best_m);
    for (int l = 0; l < 4; l++) {
        lanes->box_t[pick[l]] = best_t[l];
        lanes->box_m[pick[l]] = best_m[l];
    }
}

/* Last pass, one group from lanes [first, first + 4): the new impulses,
 * applied to the bodies and stored, with their statuses and their terms of
 * the sums. With fused they start from z, and the bodies also receive
 * z - y. */
static inline RCD_ALWAYS_INLINE void finish_lanes(rcdVelocity *restrict v, rcdRowGroup *group,
                                                  const ChunkLanes *lanes, int first, uint8_t *restrict status,
                                                  double relaxation, double *change, double *impulse, bool fused) {
    const d4 zero = splat4(0.0);
    const d4 rn_trial = load4(&lanes->rn_trial[first]);
    const m4 closed = rn_trial > zero;
    const d4 Bt = load4(&lanes->Bt[first]), Bm = load4(&lanes->Bm[first]);
    const d4 box_t = load4(&lanes->box_t[first]), box_m = load4(&lanes->box_m[first]);
    const d4 new_n = select4(closed, rn_trial, zero);
    const d4 new_t = select4(closed, box_t, zero), new_m = select4(closed, box_m, zero);
    const m4 sliding = closed & law4_at_threshold(box_t, Bt);
    const m4 rolling = closed & law4_at_threshold(box_m, Bm);

    const d4 old_n = fused ? load4(&lanes->base_n[first]) : LANES(impulse_n);
    const d4 old_t = fused ? load4(&lanes->base_t[first]) : LANES(impulse_t);
    const d4 old_m = fused ? load4(&lanes->base_m[first]) : LANES(impulse_m);
    const d4 dn = new_n - old_n, dt = new_t - old_t, dm = new_m - old_m;
    const d4 relax = splat4(relaxation);
    const d4 rdn = relax * dn, rdt = relax * dt, rdm = relax * dm;
    const m4 all = {-1, -1, -1, -1};
    if (fused)
        apply_to_lanes_where(v, group, all, load4(&lanes->correction_n[first]) + rdn,
                             load4(&lanes->correction_t[first]) + rdt, load4(&lanes->correction_m[first]) + rdm);
    else apply_to_lanes_where(v, group, all, rdn, rdt, rdm);
    const bool full = relaxation == 1.0;
    store4(group->impulse_n, full ? new_n : old_n + rdn);
    store4(group->impulse_t, full ? new_t : old_t + rdt);
    store4(group->impulse_m, full ? new_m : old_m + rdm);

    const d4 inv_lever = splat4(1.0) / LANES(lever);
    const d4 lane_change = law4_impulse_norm2(dn, dt, dm, inv_lever);
    const d4 lane_impulse = law4_impulse_norm2(new_n, new_t, new_m, inv_lever);
    for (int l = 0; l < group->lanes; l++) {
        status[l] = (uint8_t)((sliding[l] != 0) | (rolling[l] != 0) << 1);
        *change += lane_change[l];
        *impulse += lane_impulse[l];
    }
}

/* The groups go by chunks in three passes: the free solutions of all the
 * chunk's lanes, then the box problem only for the lanes that need it,
 * packed four at a time, then the impulses applied. In a quasi-static
 * packing most contacts stick, and the box problem's four candidates were
 * over a third of the one-pass kernel's time (a perf profile). The passes
 * may be reordered because a colour's rows write disjoint bodies: no lane's
 * velocities change before its own update applies. */
static inline RCD_ALWAYS_INLINE void sweep_chunks(rcdVelocity *restrict v, rcdRowGroup *restrict groups,
                                                  uint8_t *restrict status, int group_count, double relaxation,
                                                  double *sum_change, double *sum_impulse, bool fused,
                                                  rcdImpulseGroup *restrict previous, double beta) {
    double change = 0.0, impulse = 0.0;
    const d4 b = splat4(beta);
    ChunkLanes lanes;
    for (int chunk = 0; chunk < group_count; chunk += CHUNK_GROUPS) {
        const int size = group_count - chunk < CHUNK_GROUPS ? group_count - chunk : CHUNK_GROUPS;
        rcdRowGroup *chunk_groups = &groups[chunk];
        bool left_alone[CHUNK_GROUPS];
        for (int g = 0; g < size; g++) {
            rcdImpulseGroup *group_previous = fused ? &previous[chunk + g] : NULL;
            left_alone[g] = group_stays_open(v, &chunk_groups[g], fused, group_previous);
            if (left_alone[g]) memset(&lanes.needs_box[4 * g], 0, 4 * sizeof lanes.needs_box[0]);
            else solve_free_lanes(v, &chunk_groups[g], &lanes, 4 * g, fused, group_previous, b);
        }
        int picked[CHUNK], picked_count = 0;
        for (int k = 0; k < 4 * size; k++) {
            picked[picked_count] = k;
            picked_count += lanes.needs_box[k] != 0;
        }
        for (int p = 0; p < picked_count; p += 4) {
            int pick[4];
            for (int l = 0; l < 4; l++) pick[l] = picked[p + l < picked_count ? p + l : picked_count - 1];
            solve_box_lanes(chunk_groups, &lanes, pick);
        }
        for (int g = 0; g < size; g++) {
            uint8_t *group_status = &status[4 * (chunk + g)];
            if (left_alone[g]) memset(group_status, 0, (size_t)chunk_groups[g].lanes);
            else finish_lanes(v, &chunk_groups[g], &lanes, 4 * g, group_status, relaxation, &change, &impulse, fused);
        }
    }
    *sum_change = change;
    *sum_impulse = impulse;
}

__attribute__((target_clones("avx2", "default"))) void rcdWide_SweepGroups(rcdVelocity *restrict v,
                                                                           rcdRowGroup *restrict groups,
                                                                           uint8_t *restrict status,
                                                                           int group_count, double relaxation,
                                                                           double *sum_change, double *sum_impulse) {
    sweep_chunks(v, groups, status, group_count, relaxation, sum_change, sum_impulse, false, NULL, 0.0);
}

__attribute__((target_clones("avx2", "default"))) void rcdWide_SweepGroupsExtrapolated(
    rcdVelocity *restrict v, rcdRowGroup *restrict groups, rcdImpulseGroup *restrict previous, double beta,
    uint8_t *restrict status, int group_count, double relaxation, double *sum_change, double *sum_impulse) {
    sweep_chunks(v, groups, status, group_count, relaxation, sum_change, sum_impulse, true, previous, beta);
}

void rcdWide_PutRow(rcdRowGroup *group, int lane, const rcdContactRow *row) {
    group->i[lane] = row->i;
    group->j[lane] = row->j;
    group->nx[lane] = row->nx;
    group->ny[lane] = row->ny;
    group->radius_i[lane] = row->radius_i;
    group->radius_j[lane] = row->radius_j;
    group->inv_mass_n_i[lane] = row->inv_mass_n_i;
    group->inv_mass_t_i[lane] = row->inv_mass_t_i;
    group->inv_inertia_i[lane] = row->inv_inertia_i;
    group->inv_mass_n_j[lane] = row->inv_mass_n_j;
    group->inv_mass_t_j[lane] = row->inv_mass_t_j;
    group->inv_inertia_j[lane] = row->inv_inertia_j;
    group->w_nn[lane] = row->w_nn;
    group->w_tt[lane] = row->w_tt;
    group->w_tm[lane] = row->w_tm;
    group->w_mm[lane] = row->w_mm;
    group->mu_s[lane] = row->mu_s;
    group->mu_r[lane] = row->mu_r;
    group->lever[lane] = row->lever;
    group->normal_bias[lane] = row->normal_bias;
    group->impulse_n[lane] = row->impulse.normal;
    group->impulse_t[lane] = row->impulse.tangential;
    group->impulse_m[lane] = row->impulse.rolling;
}

void rcdWide_PutPad(rcdRowGroup *group, int lane) {
    const rcdContactRow pad = {
        .i = BODY_BOTTOM_WALL, .j = BODY_BOTTOM_WALL, .nx = 0.0, .ny = 1.0,
        .w_nn = 1.0, .w_tt = 1.0, .w_tm = 0.0, .w_mm = 1.0, .lever = 1.0,
    };
    rcdWide_PutRow(group, lane, &pad);
}

rcdImpulse rcdWide_LaneImpulse(const rcdRowGroup *group, int lane) {
    return (rcdImpulse){group->impulse_n[lane], group->impulse_t[lane], group->impulse_m[lane]};
}
