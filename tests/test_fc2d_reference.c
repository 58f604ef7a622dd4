/* Every stored Siconos 2D problem is read, solved by rollcd's NLGS to a
 * Siconos error of 1e-6, and the solution is checked here independently of
 * the solver: u = W r + q recomputed from the blocks, the contact laws
 * checked contact by contact, and Siconos's error recomputed from its
 * definition (fc2d_compute_error of Siconos 4.4).
 *
 * The problems come from ../shared/reference/siconos-fc2d next to the
 * source tree and from the copies in tests/data/fc2d (docs/PROBLEMS.md);
 * with neither present the test is skipped (exit 77). */
#include "check.h"
#include "rollcd/problem.h"

#include <dirent.h>
#include <float.h>
#include <string.h>

enum { SKIP = 77, MAX_FILES = 64 };
#define TOLERANCE 1e-6

typedef struct FileList {
    int count;
    char *paths[MAX_FILES];
    char *names[MAX_FILES];
} FileList;

static bool has_suffix(const char *s, const char *suffix) {
    const size_t n = strlen(s), m = strlen(suffix);
    return n >= m && strcmp(s + n - m, suffix) == 0;
}

/* Adds the .dat files of dir whose names are not listed yet. */
static void add_directory(FileList *list, const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return;
    struct dirent *e;
    while ((e = readdir(d)) && list->count < MAX_FILES) {
        if (!has_suffix(e->d_name, ".dat")) continue;
        bool known = false;
        for (int k = 0; k < list->count; k++) known = known || strcmp(list->names[k], e->d_name) == 0;
        if (known) continue;
        const size_t size = strlen(dir) + strlen(e->d_name) + 2;
        list->paths[list->count] = malloc(size);
        snprintf(list->paths[list->count], size, "%s/%s", dir, e->d_name);
        list->names[list->count] = strdup(e->d_name);
        list->count++;
    }
    closedir(d);
}

static double norm(const double *x, int64_t n) {
    double s = 0.0;
    for (int64_t i = 0; i < n; i++) s += x[i] * x[i];
    return sqrt(s);
}

/* Siconos's fc2d error from its definition, written out again here. */
static double siconos_error(const rcdFrictionProblem *p, const double *r, const double *u) {
    double sum = 0.0;
    for (int c = 0; c < p->contact_count; c++) {
        const double mu = p->mu[c];
        double x0 = r[2 * c] - u[2 * c] - mu * fabs(u[2 * c + 1]);
        double x1 = r[2 * c + 1] - u[2 * c + 1];
        const double at = fabs(x1);
        if (mu * at <= -x0) {
            x0 = x1 = 0.0;
        } else if (at > mu * x0) {
            x0 = (mu * at + x0) / (mu * mu + 1.0);
            x1 = (x1 > 0 ? 1.0 : -1.0) * mu * x0;
        }
        sum += (r[2 * c] - x0) * (r[2 * c] - x0) + (r[2 * c + 1] - x1) * (r[2 * c + 1] - x1);
    }
    const int64_t n = 2 * (int64_t)p->contact_count;
    const double scale = fmax(norm(r, n), fmax(norm(u, n), norm(p->q, n)));
    return scale > DBL_EPSILON ? sqrt(sum) / scale : sqrt(sum);
}

/* The largest violation of the laws over the contacts, relative to the
 * problem's scale max(|r|, |u|, |q|) (as Siconos's error): Signorini, then for t (and m) either
 * stuck (no velocity) or at the bound with the velocity not along the
 * impulse. */
static double law_violation(const rcdFrictionProblem *p, const double *r, const double *u) {
    const int d = p->dimension;
    const int64_t n = (int64_t)d * p->contact_count;
    /* Absolute below DBL_EPSILON, like Siconos's error: a problem whose q is
     * round-off (fc2d_granularflowonwall_00667) is solved by r = 0. */
    double S = fmax(fmax(norm(r, n), norm(u, n)), norm(p->q, n));
    if (!(S > DBL_EPSILON)) S = 1.0;
    double v = 0.0;
    for (int c = 0; c < p->contact_count; c++) {
        const double rn = r[d * c], un = u[d * c];
        v = fmax(v, -rn / S);
        v = fmax(v, -un / S);
        v = fmax(v, fmin(rn, un) / S);
        for (int k = 1; k < d; k++) {
            const double mu = k == 1 ? p->mu[c] : p->mu_r[c];
            const double rk = r[d * c + k], uk = u[d * c + k];
            v = fmax(v, (fabs(rk) - mu * fmax(rn, 0.0)) / S);
            const double stuck = fabs(uk) / S;
            const double along = rk > 0.0 ? uk : rk < 0.0 ? -uk : 0.0;
            const double sliding = fmax(mu * fmax(rn, 0.0) - fabs(rk), fmax(along, 0.0)) / S;
            v = fmax(v, fmin(stuck, sliding));
        }
    }
    return v;
}

static int compare_names(const void *a, const void *b) {
    return strcmp(*(char *const *)a, *(char *const *)b);
}

int main(void) {
    const char *source = getenv("ROLLCD_SOURCE_DIR");
    if (!source) source = ".";
    FileList list = {0};
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/../shared/reference/siconos-fc2d", source);
    add_directory(&list, dir);
    snprintf(dir, sizeof dir, "%s/tests/data/fc2d", source);
    add_directory(&list, dir);
    if (list.count == 0) {
        printf("test_fc2d_reference: SKIP: no stored problems under %s/../shared/reference/siconos-fc2d or "
               "tests/data/fc2d\n",
               source);
        return SKIP;
    }
    /* The same order every run, whatever the directory's. */
    qsort(list.paths, (size_t)list.count, sizeof list.paths[0], compare_names);
    for (int k = 0; k < list.count; k++) {
        const char *slash = strrchr(list.paths[k], '/');
        free(list.names[k]);
        list.names[k] = strdup(slash ? slash + 1 : list.paths[k]);
    }
    int solved = 0;
    for (int k = 0; k < list.count; k++) {
        rcdFrictionProblem p;
        char message[512];
        const rcdStatus status = rcdFrictionProblem_Read(list.paths[k], &p, message, sizeof message);
        CHECK_OK(status);
        if (status != RCD_OK) {
            fprintf(stderr, "%s\n", message);
            continue;
        }
        CHECK_OK(rcdFrictionProblem_Validate(&p));
        const int64_t n = (int64_t)p.dimension * p.contact_count;
        double *r = calloc((size_t)n + 1, sizeof *r), *u = calloc((size_t)n + 1, sizeof *u);
        double *u_check = calloc((size_t)n + 1, sizeof *u_check);
        rcdProblemSolverOptions options = rcdDefaultProblemSolverOptions();
        options.tolerance = TOLERANCE;
        options.max_sweeps = 20000;
        rcdProblemSolveReport report;
        CHECK_OK(rcdFrictionProblem_Solve(&p, &options, r, u, &report));
        CHECK(report.converged);
        CHECK(report.inexact_local_solves == 0);

        /* u = W r + q from the blocks, here. */
        const int d = p.dimension;
        for (int c = 0; c < p.contact_count; c++) {
            for (int i = 0; i < d; i++) u_check[c * d + i] = p.q[c * d + i];
            for (int64_t b = p.W.row_start[c]; b < p.W.row_start[c + 1]; b++)
                for (int i = 0; i < d; i++)
                    for (int j = 0; j < d; j++)
                        u_check[c * d + i] += p.W.values[b * d * d + i * d + j] * r[p.W.block_column[b] * d + j];
        }
        const double u_scale = fmax(norm(u_check, n), norm(p.q, n));
        double u_diff = 0.0;
        for (int64_t i = 0; i < n; i++) u_diff = fmax(u_diff, fabs(u[i] - u_check[i]));
        CHECK(u_diff <= 1e-12 * fmax(u_scale, DBL_MIN));

        /* The rolling error's projection has more cases; there the library's
         * value is checked through the laws alone. */
        const double error = d == 2 ? siconos_error(&p, r, u_check) : rcdFrictionProblem_SiconosError(&p, r, u_check);
        CHECK(error <= TOLERANCE);
        /* Below 1e-7 both are round-off of a cancellation: compared to 1e-16. */
        CHECK_REL(rcdFrictionProblem_SiconosError(&p, r, u_check), error, 1e-9, 1e-7);
        const double violation = law_violation(&p, r, u_check);
        CHECK(violation <= 10 * TOLERANCE);
        printf("%-44s %5d contacts, storage %d: %6d sweeps, %.3f s, Siconos error %.2e (here %.2e), natural map "
               "%.2e, laws %.1e\n",
               list.names[k], p.contact_count, (int)p.storage, report.sweeps, report.seconds, report.siconos_error,
               error, report.natural_map, violation);
        solved += report.converged;

        /* With momentum: the same accuracy, never more sweeps on these
         * problems (3-6 times fewer on the large ones). */
        options.momentum = true;
        rcdProblemSolveReport accelerated;
        CHECK_OK(rcdFrictionProblem_Solve(&p, &options, r, u, &accelerated));
        CHECK(accelerated.converged);
        CHECK(accelerated.siconos_error <= TOLERANCE);
        CHECK(law_violation(&p, r, u) <= 10 * TOLERANCE);
        CHECK(accelerated.sweeps <= report.sweeps);
        printf("%-44s with momentum: %6d sweeps, Siconos error %.2e\n", list.names[k], accelerated.sweeps,
               accelerated.siconos_error);
        free(r);
        free(u);
        free(u_check);
        rcdFrictionProblem_Free(&p);
    }
    printf("%d of %d stored problems solved to a Siconos error of %g\n", solved, list.count, TOLERANCE);
    for (int k = 0; k < list.count; k++) {
        free(list.paths[k]);
        free(list.names[k]);
    }
    return check_report("test_fc2d_reference");
}
