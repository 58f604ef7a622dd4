/* Prepares the sheared states for the convergence harness: a settled
 * packing (rcdPacking_Create) sheared with the public lab API to a target
 * strain, then saved with rcdWorld_SaveState.
 *
 *   prep OUT.state N MU_S MU_R INERTIAL STRAIN [SEED]
 *
 * The settled packing is cached in OUT.settled (reused when present). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

static double now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int save(const rcdWorld *w, const char *path) {
    uint8_t *img = NULL;
    size_t size = 0;
    if (rcdWorld_SaveState(w, &img, &size) != RCD_OK) return 1;
    FILE *f = fopen(path, "wb");
    if (!f) return 1;
    fwrite(img, 1, size, f);
    fclose(f);
    free(img);
    return 0;
}

static rcdWorld *load(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    uint8_t *img = malloc((size_t)n);
    if (fread(img, 1, (size_t)n, f) != (size_t)n) { fclose(f); free(img); return NULL; }
    fclose(f);
    rcdWorld *w = NULL;
    rcdWorld_CreateFromState(img, (size_t)n, &w);
    free(img);
    return w;
}

static double t_start;
static int observer(const rcdWorld *w, const rcdShearProgress *p, void *user) {
    (void)w; (void)user;
    if (p->step % 1000 == 0)
        fprintf(stderr, "step %lld strain %.4f ratio %.3f sweeps %d res %.2e  %.0fs\n", (long long)p->step,
                p->strain, p->wall_ratio, p->stats.sweeps, p->stats.residual, now() - t_start);
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 7) {
        fprintf(stderr, "usage: prep OUT.state N MU_S MU_R INERTIAL STRAIN [SEED]\n");
        return 2;
    }
    const char *out = argv[1];
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = atoi(argv[2]);
    pdef.seed = argc > 7 ? (uint64_t)atoll(argv[7]) : 1;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = atof(argv[3]);
    wdef.mu_r = atof(argv[4]);
    const double inertial = atof(argv[5]), strain = atof(argv[6]);
    char settled_path[4096];
    snprintf(settled_path, sizeof settled_path, "%s.settled", out);
    t_start = now();
    rcdWorld *w = load(settled_path);
    double mean_d = 0.0;
    char meta_path[4096];
    snprintf(meta_path, sizeof meta_path, "%s.settled.meta", out);
    if (w) {
        FILE *f = fopen(meta_path, "r");
        if (!f || fscanf(f, "%lf", &mean_d) != 1) { fprintf(stderr, "no meta\n"); return 1; }
        fclose(f);
        fprintf(stderr, "loaded settled packing %s\n", settled_path);
    } else {
        rcdPackingReport rep;
        rcdStatus s = rcdPacking_Create(&pdef, wdef, &w, &rep);
        if (s != RCD_OK) { fprintf(stderr, "packing: %s\n", rcdStatus_String(s)); return 1; }
        mean_d = rep.mean_diameter;
        fprintf(stderr, "settled: %d steps, settled=%d, nu=%.4f, L=%.3f, <d>=%.4f (%.0fs)\n", rep.settle_steps,
                rep.settled, rep.solid_fraction, rep.box_width, rep.mean_diameter, now() - t_start);
        save(w, settled_path);
        FILE *f = fopen(meta_path, "w");
        fprintf(f, "%.17g\n", mean_d);
        fclose(f);
    }
    rcdShearDef sdef = rcdDefaultShearDef();
    sdef.inertial_number = inertial;
    sdef.strain = strain;
    sdef.mean_diameter = mean_d;
    sdef.observe_interval = 1000;
    rcdShearSummary sum;
    rcdStatus s = rcdShear_Run(w, &sdef, observer, NULL, &sum);
    if (s != RCD_OK) { fprintf(stderr, "shear: %s\n", rcdStatus_String(s)); return 1; }
    printf("sheared: %lld steps, strain %.4f, wall ratio (last 60%%) %.4f, sweeps/step %.1f, nonconverged %lld, "
           "max overlap %.2e (%.0fs)\n",
           (long long)sum.steps, sum.strain, sum.wall_ratio_mean, sum.sweeps_mean, (long long)sum.nonconverged_steps,
           sum.max_overlap, now() - t_start);
    if (save(w, out)) { fprintf(stderr, "save failed\n"); return 1; }
    rcdWorld_Destroy(w);
    return 0;
}
