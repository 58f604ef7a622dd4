/* The shear protocol on a small packing: the strain is reached and counted
 * as x_wall / h within one step, the achieved inertial number follows from
 * the target and the dilation of the sample, and the top wall is dragged
 * harder by a frictional sample than by a frictionless one. (The overlap is
 * printed; its 1e-3 d bound is part of the shear laboratory's validation.) */
#include "check.h"
#include "rollcd/lab.h"

typedef struct Trace {
    int calls;
    double last_strain;
    int64_t closing_rounds; /* every step's, when observed every step */
} Trace;

static int observe(const rcdWorld *world, const rcdShearProgress *p, void *user) {
    (void)world;
    Trace *t = user;
    t->calls++;
    CHECK(p->strain >= t->last_strain);
    t->last_strain = p->strain;
    t->closing_rounds += p->stats.contact_rounds;
    return 0;
}

static rcdShearSummary shear(double mu_s, double mu_r, double *x_over_h) {
    rcdPackingDef pdef = rcdDefaultPackingDef();
    pdef.disk_count = 100;
    pdef.seed = 5;
    rcdWorldDef wdef = rcdDefaultWorldDef();
    wdef.mu_s = mu_s;
    wdef.mu_r = mu_r;
    rcdWorld *world = NULL;
    rcdPackingReport rep;
    rcdShearSummary sum = {0};
    CHECK_OK(rcdPacking_Create(&pdef, wdef, &world, &rep));
    if (!world) return sum;
    rcdShearDef sdef = rcdDefaultShearDef();
    sdef.inertial_number = 1e-2;
    sdef.strain = 0.2;
    sdef.mean_diameter = rep.mean_diameter;
    sdef.observe_interval = 1;
    Trace trace = {0, 0.0, 0};
    CHECK_OK(rcdShear_Run(world, &sdef, observe, &trace, &sum));
    const rcdWallState walls = rcdWorld_GetWallState(world);
    *x_over_h = walls.top_x_displacement / sum.height_mean;
    CHECK(sum.strain >= sdef.strain);
    const double per_step = sdef.inertial_number / rep.mean_diameter * wdef.time_step;
    CHECK(sum.strain < sdef.strain + 1.5 * per_step);
    CHECK(trace.calls == (int)(sum.steps / sdef.observe_interval) + (sum.steps % sdef.observe_interval != 0));
    /* The summary's closing rounds are the steps' own, averaged. */
    CHECK_REL(sum.closing_rounds_mean * (double)sum.steps, (double)trace.closing_rounds, 1e-12, 1e-12);
    /* The wall velocity is fixed from h0, so the rate follows 1/h (to the
     * difference between <1/h> and 1/<h>), and a dilating sample is sheared
     * a little slower than the target. */
    CHECK_REL(sum.inertial_number_mean, sdef.inertial_number * sum.initial_height / sum.height_mean, 1e-2, 0.0);
    CHECK(sum.inertial_number_mean <= sdef.inertial_number * 1.01);
    CHECK(sum.inertial_number_mean > 0.8 * sdef.inertial_number);
    printf("mu_s=%g mu_r=%g: %lld steps, strain %.4f (x/h %.4f), tau/sigma %.3f, I %.4g, sweeps %.1f, "
           "closing rounds %lld, nonconverged %lld, overlap %.2e\n",
           mu_s, mu_r, (long long)sum.steps, sum.strain, *x_over_h, sum.wall_ratio_mean, sum.inertial_number_mean,
           sum.sweeps_mean, (long long)trace.closing_rounds, (long long)sum.nonconverged_steps, sum.max_overlap);
    rcdWorld_Destroy(world);
    return sum;
}

int main(void) {
    double x_over_h;
    const rcdShearSummary rough = shear(0.5, 0.3, &x_over_h);
    /* The wall moved by v t; with h fluctuating a few percent, x / <h> is the strain. */
    CHECK_REL(x_over_h, rough.strain, 0.05, 0.0);
    CHECK(rough.wall_ratio_mean > 0.1);
    const rcdShearSummary smooth = shear(0.0, 0.0, &x_over_h);
    CHECK(smooth.wall_ratio_mean < rough.wall_ratio_mean);
    return check_report("test_shear_protocol");
}
