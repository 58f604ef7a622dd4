/* Convergence research harness for rollcd's NLGS (bench/convergence/README.md).
 *
 *   harness curve STATE OUT.csv STEPS CANDIDATES [--max N] [--floor R]
 *       STEPS: comma list of step numbers after STATE (the state is advanced
 *       by the engine's own rcdWorld_Step to each); for every such problem a
 *       reference is solved very tightly, then every candidate solves it from
 *       the same warm start and logs, per sweep, the change, natural-map
 *       residual and errors against the reference.
 *   harness traj STATE OUT.csv K CANDIDATES [--stop change|residual] [--tol T]
 *       [--max N] [--ref-every E]
 *       K steps from STATE with each candidate; per step sweeps, time,
 *       residual, wall forces (and every E steps the error of the top wall
 *       forces against a tight reference solve of that same step's problem).
 *   harness diag STATE STEP SWEEPS CANDIDATE
 *       after STEP engine steps, solves that step's problem with SWEEPS sweeps of
 *       CANDIDATE and lists the contacts that carry the natural-map residual.
 *   CANDIDATES: comma list of names (harness list prints them).
 * Residuals are the corrected natural-map residual (conv_residual); the
 * engine's rcdContacts_Residual is recorded beside it in traj mode. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "conv_solver.h"
#include "engine/world_internal.h"
#include "rollcd/rollcd.h"

void proposed_solve(rcdWorld *w, rcdStepStats *stats); /* proposed_solver.c */
extern double proposed_residual_factor;

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---- candidates ---------------------------------------------------- */
#define C(nm, ...) {.name = nm, .order = ORDER_LIST, .aa_memory = 5, .aa_guard = true, .wall = WALL_COUPLED, \
                    .wall_every = 1, __VA_ARGS__}
static convOptions candidates[] = {
    C("gs_list", .accel = ACCEL_NONE),
    C("gs_up", .order = ORDER_UP),
    C("gs_down", .order = ORDER_DOWN),
    C("gs_sym", .order = ORDER_SYM),
    C("gs_list_sym", .order = ORDER_LIST_SYM),
    C("gs_up_topfirst", .order = ORDER_UP_TOPFIRST),
    C("gs_shuffle", .order = ORDER_SHUFFLE),
    C("wall_secant1", .wall = WALL_SECANT, .wall_every = 1),
    C("wall_secant5", .wall = WALL_SECANT, .wall_every = 5),
    C("wall_secant20", .wall = WALL_SECANT, .wall_every = 20),
    C("wall_oracle", .wall = WALL_ORACLE),
    C("aa3", .accel = ACCEL_ANDERSON, .aa_memory = 3),
    C("aa5", .accel = ACCEL_ANDERSON, .aa_memory = 5),
    C("aa8", .accel = ACCEL_ANDERSON, .aa_memory = 8),
    C("aa5_noguard", .accel = ACCEL_ANDERSON, .aa_memory = 5, .aa_guard = false),
    C("aa5_sym", .accel = ACCEL_ANDERSON, .aa_memory = 5, .order = ORDER_SYM),
    C("aa5_up", .accel = ACCEL_ANDERSON, .aa_memory = 5, .order = ORDER_UP),
    C("aa5_secant1", .accel = ACCEL_ANDERSON, .aa_memory = 5, .wall = WALL_SECANT),
    C("nesterov", .accel = ACCEL_NESTEROV),
    C("nesterov_sym", .accel = ACCEL_NESTEROV, .order = ORDER_SYM),
    C("nesterov_up", .accel = ACCEL_NESTEROV, .order = ORDER_UP),
    C("nesterov_down", .accel = ACCEL_NESTEROV, .order = ORDER_DOWN),
    C("nesterov_rres", .accel = ACCEL_NESTEROV, .restart_residual = true),
    C("nesterov_secant5", .accel = ACCEL_NESTEROV, .wall = WALL_SECANT, .wall_every = 5),
    C("heavyball0.8", .accel = ACCEL_HEAVYBALL, .beta = 0.8),
    C("heavyball0.9", .accel = ACCEL_HEAVYBALL, .beta = 0.9),
    C("heavyball0.95", .accel = ACCEL_HEAVYBALL, .beta = 0.95),
    C("heavyball0.98", .accel = ACCEL_HEAVYBALL, .beta = 0.98),
    C("heavyball0.95_up", .accel = ACCEL_HEAVYBALL, .beta = 0.95, .order = ORDER_UP),
    C("heavyball0.95_sym", .accel = ACCEL_HEAVYBALL, .beta = 0.95, .order = ORDER_SYM),
    C("engine", .accel = ACCEL_NONE),   /* rcdContacts_Solve itself */
    C("proposed", .accel = ACCEL_NONE), /* proposed_solver.c */
    C("proposed_nocheck", .accel = ACCEL_NONE), /* proposed_solver.c without the residual check */
    C("gs_list_residual_check", .accel = ACCEL_NONE, .residual_check = true),
    C("nesterov_up_residual_check", .accel = ACCEL_NESTEROV, .order = ORDER_UP, .residual_check = true),
};
enum { CANDIDATE_COUNT = sizeof candidates / sizeof candidates[0] };

static const convOptions *find_candidate(const char *name) {
    for (int k = 0; k < CANDIDATE_COUNT; k++)
        if (strcmp(candidates[k].name, name) == 0) return &candidates[k];
    return NULL;
}

/* ---- world state ----------------------------------------------------- */
static uint8_t *read_file(const char *path, size_t *size) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *img = malloc((size_t)n);
    if (fread(img, 1, (size_t)n, f) != (size_t)n) { free(img); fclose(f); return NULL; }
    fclose(f);
    *size = (size_t)n;
    return img;
}

static rcdWorld *world_from(const uint8_t *img, size_t size) {
    rcdWorld *w = NULL;
    if (rcdWorld_CreateFromState(img, size, &w) != RCD_OK) { fprintf(stderr, "bad state\n"); exit(1); }
    return w;
}

static rcdWorld *clone_world(const rcdWorld *w) {
    uint8_t *img;
    size_t size;
    if (rcdWorld_SaveState(w, &img, &size) != RCD_OK) exit(1);
    rcdWorld *c = world_from(img, size);
    free(img);
    return c;
}

/* ---- the step, as src/engine/solver.c, with a pluggable solve -------- */
static void apply_external_impulses(rcdWorld *w) {
    const double dt = w->def.time_step;
    const double gx = w->def.gravity_x * dt, gy = w->def.gravity_y * dt;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        w->velocity[b].vx += gx;
        w->velocity[b].vy += gy;
    }
    if (w->def.top_wall_enabled) {
        w->velocity[BODY_TOP_WALL].vx = w->def.top_wall_velocity_x;
        w->velocity[BODY_TOP_WALL].vy += dt * w->def.top_wall_force_y * w->top_inv_mass;
    }
}

static void integrate_positions(rcdWorld *w) {
    const double dt = w->def.time_step, theta = w->def.theta, L = w->def.box_width;
    const double a = dt * (1.0 - theta), b = dt * theta;
    for (int k = BODY_FIRST_DISK; k < w->body_count; k++) {
        const rcdVelocity v0 = w->velocity_start[k], v1 = w->velocity[k];
        w->x[k] = rcd_wrap_periodic(w->x[k] + a * v0.vx + b * v1.vx, L);
        w->y[k] += a * v0.vy + b * v1.vy;
        w->angle[k] += a * v0.w + b * v1.w;
    }
    if (w->def.top_wall_enabled) {
        const rcdVelocity v0 = w->velocity_start[BODY_TOP_WALL], v1 = w->velocity[BODY_TOP_WALL];
        w->y[BODY_TOP_WALL] += a * v0.vy + b * v1.vy;
        w->top_x_displacement += a * v0.vx + b * v1.vx;
    }
}

/* Up to the solve: returns the free velocities (caller frees). */
static rcdVelocity *prepare_step(rcdWorld *w) {
    bool rebuilt = false;
    if (!w->detection_valid && rcdContacts_Detect(w, &rebuilt) != RCD_OK) exit(1);
    if (rcdContacts_Build(w) != RCD_OK) exit(1);
    memcpy(w->velocity_start, w->velocity, (size_t)w->body_count * sizeof(rcdVelocity));
    apply_external_impulses(w);
    rcdVelocity *v_free = malloc((size_t)w->body_count * sizeof(rcdVelocity));
    memcpy(v_free, w->velocity, (size_t)w->body_count * sizeof(rcdVelocity));
    rcdContacts_WarmStart(w);
    return v_free;
}

static void finish_step(rcdWorld *w, rcdStepStats *stats) {
    stats->residual = rcdContacts_Residual(w);
    rcdContacts_StoreImpulses(w);
    integrate_positions(w);
    w->detection_valid = false;
    w->time += w->def.time_step;
    w->counters.steps++;
    if (!stats->converged) w->counters.nonconverged_steps++;
    bool rebuilt = false;
    if (rcdContacts_Detect(w, &rebuilt) != RCD_OK) exit(1);
    stats->max_overlap = w->max_overlap;
}

static void run_solve(rcdWorld *w, const rcdVelocity *v_free, const convOptions *o, convSolveInfo *info,
                      convSweepObserver obs, void *user) {
    if (strcmp(o->name, "engine") == 0 || strncmp(o->name, "proposed", 8) == 0) {
        rcdStepStats st;
        memset(&st, 0, sizeof st);
        const double save_tol = w->def.tolerance;
        const int save_max = w->def.max_sweeps;
        w->def.tolerance = o->tolerance;
        w->def.max_sweeps = o->max_sweeps;
        if (o->name[0] == 'e') rcdContacts_Solve(w, &st);
        else {
            proposed_residual_factor = strcmp(o->name, "proposed_nocheck") == 0 ? 0.0 : 1.0;
            proposed_solve(w, &st);
        }
        w->def.tolerance = save_tol;
        w->def.max_sweeps = save_max;
        memset(info, 0, sizeof *info);
        info->sweeps = st.sweeps;
        info->passes = st.sweeps; /* proposed: see proposed_solver.c, passes counted in sweeps */
        info->change = st.change;
        info->converged = st.converged;
        info->residual = NAN;
        return;
    }
    conv_solve(w, v_free, o, info, obs, user);
}

/* ---- reference --------------------------------------------------------- */
typedef struct Reference {
    int n;
    double *imp;      /* 3 per row (torque / lever) */
    double *vel;      /* 3 per body */
    int bodies;
    double P, T, vy;  /* top wall sum of normal and tangential impulses, wall vy */
    double residual;
    int sweeps;
} Reference;

static void top_sums(const rcdWorld *w, double *P, double *T) {
    double p = 0.0, t = 0.0;
    for (int c = 0; c < w->contact_count; c++)
        if (w->rows[c].j == BODY_TOP_WALL) {
            p += w->rows[c].impulse.normal;
            t += w->rows[c].impulse.tangential;
        }
    *P = p;
    *T = t;
}

/* Solves a prepared clone very tightly: Anderson-accelerated GS to a
 * natural-map residual of 1e-13 (then plain sweeps down to the floor). */
static void solve_reference(const rcdWorld *prepared_src, const rcdVelocity *v_free, Reference *ref, int max_sweeps) {
    (void)prepared_src;
    rcdWorld *w = (rcdWorld *)prepared_src;
    convOptions o = *find_candidate("nesterov");
    o.stop = STOP_RESIDUAL;
    o.tolerance = 1e-13;
    o.max_sweeps = max_sweeps;
    convSolveInfo info;
    conv_solve(w, v_free, &o, &info, NULL, NULL);
    int sweeps = info.sweeps;
    double res = conv_residual(w);
    if (!(res <= 1e-13)) { /* finish with plain sweeps */
        convOptions p = *find_candidate("gs_list");
        p.stop = STOP_RESIDUAL;
        p.tolerance = 1e-13;
        p.max_sweeps = 2000;
        conv_solve(w, v_free, &p, &info, NULL, NULL);
        sweeps += info.sweeps;
        res = conv_residual(w);
    }
    ref->n = w->contact_count;
    ref->bodies = w->body_count;
    ref->imp = malloc((size_t)ref->n * 3 * sizeof(double));
    ref->vel = malloc((size_t)ref->bodies * 3 * sizeof(double));
    for (int c = 0; c < ref->n; c++) {
        ref->imp[3 * c] = w->rows[c].impulse.normal;
        ref->imp[3 * c + 1] = w->rows[c].impulse.tangential;
        ref->imp[3 * c + 2] = w->rows[c].impulse.rolling / w->rows[c].lever;
    }
    for (int b = 0; b < ref->bodies; b++) {
        ref->vel[3 * b] = w->velocity[b].vx;
        ref->vel[3 * b + 1] = w->velocity[b].vy;
        ref->vel[3 * b + 2] = w->velocity[b].w * w->radius[b];
    }
    top_sums(w, &ref->P, &ref->T);
    ref->vy = w->velocity[BODY_TOP_WALL].vy;
    ref->residual = res;
    ref->sweeps = sweeps;
}

/* A row is written for every sweep up to 50, every 10th sweep, and every
 * sweep at which one of the logged measures first falls below one of these
 * thresholds, so that "first sweep below a threshold" is exact for them. */
static const double thresholds[] = {1e-1, 5e-2, 2e-2, 1e-2, 5e-3, 2e-3, 1e-3, 5e-4, 2e-4, 1e-4, 5e-5, 2e-5, 1e-5,
                                    5e-6, 2e-6, 1e-6, 5e-7, 2e-7, 1e-7, 1e-8, 1e-9, 1e-10, 1e-11, 1e-12};
enum { THRESHOLD_COUNT = sizeof thresholds / sizeof thresholds[0], MEASURE_COUNT = 5 };

typedef struct CurveCtx {
    FILE *out;
    const Reference *ref;
    const char *cand;
    int problem;
    double ref_vnorm;
    int crossed[MEASURE_COUNT]; /* thresholds already passed, per measure */
} CurveCtx;

static void curve_observer(rcdWorld *w, int sweep, double change, double residual, double seconds, int passes,
                           void *user) {
    CurveCtx *c = user;
    const Reference *ref = c->ref;
    double e2 = 0.0, n2 = 0.0;
    for (int k = 0; k < w->contact_count; k++) {
        const rcdContactRow *row = &w->rows[k];
        const double r[3] = {row->impulse.normal, row->impulse.tangential, row->impulse.rolling / row->lever};
        for (int a = 0; a < 3; a++) {
            const double d = r[a] - ref->imp[3 * k + a];
            e2 += d * d;
            n2 += ref->imp[3 * k + a] * ref->imp[3 * k + a];
        }
    }
    double ve2 = 0.0;
    for (int b = BODY_FIRST_DISK; b < w->body_count; b++) {
        const double v[3] = {w->velocity[b].vx, w->velocity[b].vy, w->velocity[b].w * w->radius[b]};
        for (int a = 0; a < 3; a++) {
            const double d = v[a] - ref->vel[3 * b + a];
            ve2 += d * d;
        }
    }
    double P, T;
    top_sums(w, &P, &T);
    if (isnan(residual)) residual = conv_residual(w);
    const double measures[MEASURE_COUNT] = {change, residual, fabs(P - ref->P) / ref->P, fabs(T - ref->T) / ref->P,
                                            sqrt(ve2) / c->ref_vnorm};
    bool write = sweep <= 50 || sweep % 10 == 0;
    for (int m = 0; m < MEASURE_COUNT; m++)
        while (c->crossed[m] < THRESHOLD_COUNT && measures[m] <= thresholds[c->crossed[m]]) {
            c->crossed[m]++;
            write = true;
        }
    if (!write) return;
    fprintf(c->out, "%d,%s,%d,%d,%.6f,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.6e,%.8f\n", c->problem, c->cand, sweep, passes,
            seconds, change, residual, sqrt(e2 / n2), sqrt(ve2) / c->ref_vnorm, fabs(P - ref->P) / ref->P,
            fabs(T - ref->T) / ref->P, fabs(w->velocity[BODY_TOP_WALL].vy - ref->vy) / c->ref_vnorm, T / P);
}

static int split_list(char *s, char **items, int cap) {
    int n = 0;
    for (char *tok = strtok(s, ","); tok && n < cap; tok = strtok(NULL, ",")) items[n++] = tok;
    return n;
}

static int mode_curve(int argc, char **argv) {
    if (argc < 6) return 2;
    size_t size;
    uint8_t *img = read_file(argv[2], &size);
    if (!img) { fprintf(stderr, "cannot read %s\n", argv[2]); return 1; }
    FILE *out = fopen(argv[3], "w");
    char *steps_s = strdup(argv[4]), *cands_s = strdup(argv[5]);
    char *step_items[64], *cand_items[64];
    const int ns = split_list(steps_s, step_items, 64), nc = split_list(cands_s, cand_items, 64);
    int max_sweeps = 3000, ref_max = 20000;
    double floor_res = 1e-11;
    for (int a = 6; a + 1 < argc; a += 2) {
        if (!strcmp(argv[a], "--max")) max_sweeps = atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--floor")) floor_res = atof(argv[a + 1]);
        else if (!strcmp(argv[a], "--ref-max")) ref_max = atoi(argv[a + 1]);
    }
    fprintf(out, "problem,candidate,sweep,passes,seconds,change,residual,impulse_err,velocity_err,P_err,T_err,"
                 "wall_vy_err,ratio\n");
    rcdWorld *w = world_from(img, size);
    int at = 0;
    for (int p = 0; p < ns; p++) {
        const int target = atoi(step_items[p]);
        while (at < target) { rcdWorld_Step(w, NULL); at++; }
        /* reference */
        rcdWorld *r = clone_world(w);
        rcdVelocity *vf = prepare_step(r);
        Reference ref;
        const double t0 = now_s();
        solve_reference(r, vf, &ref, ref_max);
        fprintf(stderr, "problem %d: %d contacts, reference residual %.2e after %d sweeps (%.1fs), P %.6g T %.6g "
                        "ratio %.5f\n", target, ref.n, ref.residual, ref.sweeps, now_s() - t0, ref.P, ref.T,
                ref.T / ref.P);
        double vn2 = 0.0;
        for (int b = BODY_FIRST_DISK; b < ref.bodies; b++)
            for (int a = 0; a < 3; a++) vn2 += ref.vel[3 * b + a] * ref.vel[3 * b + a];
        free(vf);
        rcdWorld_Destroy(r);
        for (int k = 0; k < nc; k++) {
            const convOptions *base = find_candidate(cand_items[k]);
            if (!base) { fprintf(stderr, "unknown candidate %s\n", cand_items[k]); return 2; }
            convOptions o = *base;
            o.stop = STOP_RESIDUAL;
            o.tolerance = floor_res;
            o.max_sweeps = max_sweeps;
            o.oracle_vy = ref.vy;
            rcdWorld *c = clone_world(w);
            rcdVelocity *v = prepare_step(c);
            CurveCtx ctx = {out, &ref, o.name, target, sqrt(vn2), {0}};
            convSolveInfo info;
            conv_solve(c, v, &o, &info, curve_observer, &ctx); /* the last sweep's row is written: a
                                                                   multiple of 10 or a floor crossing */
            fprintf(stderr, "  %-14s sweeps %5d passes %5d residual %.2e accepted %d rejected %d\n", o.name,
                    info.sweeps, info.passes, info.residual, info.accepted, info.rejected);
            free(v);
            rcdWorld_Destroy(c);
        }
        free(ref.imp);
        free(ref.vel);
        fflush(out);
    }
    fclose(out);
    rcdWorld_Destroy(w);
    free(img);
    return 0;
}

static int mode_traj(int argc, char **argv) {
    if (argc < 6) return 2;
    size_t size;
    uint8_t *img = read_file(argv[2], &size);
    if (!img) { fprintf(stderr, "cannot read %s\n", argv[2]); return 1; }
    FILE *out = fopen(argv[3], "a");
    const int K = atoi(argv[4]);
    char *cands_s = strdup(argv[5]);
    char *cand_items[64];
    const int nc = split_list(cands_s, cand_items, 64);
    convStop stop = STOP_CHANGE;
    double tol = 1e-4;
    int max_sweeps = 1000, ref_every = 0;
    const char *label = "";
    for (int a = 6; a + 1 < argc; a += 2) {
        if (!strcmp(argv[a], "--stop")) stop = !strcmp(argv[a + 1], "residual") ? STOP_RESIDUAL : STOP_CHANGE;
        else if (!strcmp(argv[a], "--tol")) tol = atof(argv[a + 1]);
        else if (!strcmp(argv[a], "--max")) max_sweeps = atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--ref-every")) ref_every = atoi(argv[a + 1]);
        else if (!strcmp(argv[a], "--label")) label = argv[a + 1];
    }
    if (ftell(out) == 0)
        fprintf(out, "label,candidate,stop,tol,step,sweeps,passes,seconds,change,residual,converged,contacts,top_fx,"
                     "top_fy,ratio,wall_vy,y_top,max_overlap,ref_P_err,ref_T_err,ref_ratio,engine_residual,bottom_fy\n");
    for (int k = 0; k < nc; k++) {
        const convOptions *base = find_candidate(cand_items[k]);
        if (!base) { fprintf(stderr, "unknown candidate %s\n", cand_items[k]); return 2; }
        convOptions o = *base;
        o.stop = stop;
        o.tolerance = tol;
        o.max_sweeps = max_sweeps;
        rcdWorld *w = world_from(img, size);
        double sum_sweeps = 0, sum_time = 0, sum_ratio = 0, max_res = 0, sum_res = 0, sum_passes = 0;
        int nonconv = 0;
        const double t_all = now_s();
        for (int s = 0; s < K; s++) {
            double refP = NAN, refT = NAN;
            if (ref_every > 0 && s % ref_every == 0) {
                rcdWorld *r = clone_world(w);
                rcdVelocity *vf = prepare_step(r);
                Reference ref;
                solve_reference(r, vf, &ref, 8000);
                refP = ref.P;
                refT = ref.T;
                free(ref.imp);
                free(ref.vel);
                free(vf);
                rcdWorld_Destroy(r);
            }
            rcdVelocity *vf = prepare_step(w);
            convSolveInfo info;
            const double t0 = now_s();
            run_solve(w, vf, &o, &info, NULL, NULL);
            const double secs = now_s() - t0;
            double P, T;
            top_sums(w, &P, &T);
            const double corrected = conv_residual(w);
            rcdStepStats st = {.sweeps = info.sweeps, .converged = info.converged};
            finish_step(w, &st);
            const double engine_residual = st.residual;
            st.residual = corrected;
            free(vf);
            const rcdWallState ws = rcdWorld_GetWallState(w);
            const double ratio = ws.top_force_y != 0.0 ? -ws.top_force_x / ws.top_force_y : 0.0;
            fprintf(out, "%s,%s,%s,%g,%d,%d,%d,%.6f,%.4e,%.4e,%d,%d,%.8e,%.8e,%.8f,%.8e,%.10f,%.4e,%.4e,%.4e,%.8f,%.4e,%.8e\n",
                    label, o.name, stop == STOP_CHANGE ? "change" : "residual", tol, s, info.sweeps, info.passes,
                    secs, info.change, st.residual, info.converged, w->contact_count, ws.top_force_x, ws.top_force_y,
                    ratio, ws.top_velocity_y, ws.top_y, st.max_overlap,
                    isnan(refP) ? NAN : fabs(P - refP) / refP, isnan(refP) ? NAN : fabs(T - refT) / refP,
                    isnan(refP) ? NAN : refT / refP, engine_residual, ws.bottom_force_y);
            sum_sweeps += info.sweeps;
            sum_passes += info.passes;
            sum_time += secs;
            sum_ratio += ratio;
            sum_res += st.residual;
            if (st.residual > max_res) max_res = st.residual;
            if (!info.converged) nonconv++;
        }
        fflush(out);
        printf("%-10s %-14s stop=%-8s tol=%-7g K=%d sweeps/step %7.1f passes/step %7.1f solver s/step %.4f "
               "residual mean %.2e max %.2e nonconv %d ratio mean %.4f (%.0fs)\n",
               label, o.name, stop == STOP_CHANGE ? "change" : "residual", tol, K, sum_sweeps / K, sum_passes / K,
               sum_time / K, sum_res / K, max_res, nonconv, sum_ratio / K, now_s() - t_all);
        fflush(stdout);
        rcdWorld_Destroy(w);
    }
    fclose(out);
    free(img);
    return 0;
}

/* diag STATE STEP SWEEPS CAND: the contacts that carry the residual after SWEEPS sweeps. */
static int mode_diag(int argc, char **argv) {
    if (argc < 6) return 2;
    size_t size;
    uint8_t *img = read_file(argv[2], &size);
    rcdWorld *w = world_from(img, size);
    const int target = atoi(argv[3]);
    for (int s = 0; s < target; s++) rcdWorld_Step(w, NULL);
    rcdVelocity *vf = prepare_step(w);
    convOptions o = *find_candidate(argv[5]);
    o.stop = STOP_NONE;
    o.max_sweeps = atoi(argv[4]);
    convSolveInfo info;
    conv_solve(w, vf, &o, &info, NULL, NULL);
    printf("engine residual %.3e corrected residual %.3e change %.3e\n", rcdContacts_Residual(w), conv_residual(w), info.change);
    double total = 0.0, imp = 0.0;
    for (int c = 0; c < w->contact_count; c++) {
        const rcdContactRow *row = &w->rows[c];
        const rcdVelocity vi = w->velocity[row->i], vj = w->velocity[row->j];
        const double dvx = vj.vx - vi.vx, dvy = vj.vy - vi.vy;
        const double un = dvx * row->nx + dvy * row->ny;
        const double ut = -dvx * row->ny + dvy * row->nx - vi.w * row->radius_i - vj.w * row->radius_j;
        const double wr = vi.w - vj.w;
        const rcdImpulse r = row->impulse;
        const double en = r.normal - fmax(0.0, r.normal - un / row->w_nn);
        const double rn = fmax(r.normal, 0.0);
        const double bt = isinf(row->mu_s) ? INFINITY : row->mu_s * rn, bm = isinf(row->mu_r) ? INFINITY : row->mu_r * row->lever * rn;
        double xt = r.tangential - ut / row->w_tt; xt = xt > bt ? bt : (xt < -bt ? -bt : xt);
        double xm = r.rolling - wr / row->w_mm; xm = xm > bm ? bm : (xm < -bm ? -bm : xm);
        const double et = r.tangential - xt, em = (r.rolling - xm) / row->lever;
        const double e2 = en * en + et * et + em * em;
        total += e2;
        imp += r.normal * r.normal + r.tangential * r.tangential + r.rolling * r.rolling / (row->lever * row->lever);
        if (e2 > 1e-16)
            printf("c %4d i %4d j %4d kind %d rn %.4e rt %.4e m %.4e un %.3e ut %.3e wr %.3e en %.2e et %.2e em %.2e wtm %.3e mu %g %g\n",
                   c, row->i, row->j, w->infos[c].kind, r.normal, r.tangential, r.rolling, un, ut, wr, en, et, em,
                   row->w_tm, row->mu_s, row->mu_r);
    }
    printf("sum e2 %.3e sum imp %.3e\n", total, imp);
    return 0;
}

int main(int argc, char **argv) {
    if (argc >= 2 && !strcmp(argv[1], "diag")) return mode_diag(argc, argv);
    if (argc >= 2 && !strcmp(argv[1], "list")) {
        for (int k = 0; k < CANDIDATE_COUNT; k++) printf("%s\n", candidates[k].name);
        return 0;
    }
    if (argc >= 2 && !strcmp(argv[1], "curve")) return mode_curve(argc, argv);
    if (argc >= 2 && !strcmp(argv[1], "traj")) return mode_traj(argc, argv);
    fprintf(stderr, "usage: harness list | curve STATE OUT.csv STEPS CANDS [...] | traj STATE OUT.csv K CANDS [...]\n");
    return 2;
}
