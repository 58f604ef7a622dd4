/* A shear test with a line per step of interest: every step that ends at
 * the sweep limit, and every step that raises the largest overlap of the
 * run by more than 20 % (or by 1e-6 <d>).
 *
 *   rollcd_step_log CONFIG.ini LOG [key=value]...
 *
 * The run is the one `rollcd shear CONFIG.ini --set key=value...` makes
 * (same packing, same shear), without its files. LOG columns: shear step,
 * world step, strain, sweeps, converged (0/1), relative change of the last
 * sweep, residual, largest overlap now (in length units), enforced
 * contacts; the last line is a summary with the largest overlap in <d>.
 * This is how the unconverged streaks of docs/MODEL.md ("Rough walls")
 * were found. */
#include <stdio.h>
#include <stdlib.h>

#include "rollcd/config.h"

typedef struct Log {
    FILE *file;
    double largest_overlap;
} Log;

static int observe(const rcdWorld *world, const rcdShearProgress *progress, void *user) {
    Log *log = user;
    const rcdStepStats *s = &progress->stats;
    if (!s->converged || s->max_overlap > 1.2 * log->largest_overlap + 1e-6)
        fprintf(log->file, "%lld %lld %.6f %d %d %.3e %.3e %.3e %d\n", (long long)progress->step,
                (long long)rcdWorld_GetCounters(world).steps - 1, progress->strain, s->sweeps, s->converged, s->change,
                s->residual, s->max_overlap, s->contact_count);
    if (s->max_overlap > log->largest_overlap) log->largest_overlap = s->max_overlap;
    return 0;
}

int main(int argc, char **argv) {
    if (argc < 3) {
        fprintf(stderr, "usage: rollcd_step_log CONFIG.ini LOG [key=value]...\n");
        return 2;
    }
    rcdConfig config = rcdDefaultConfig();
    char message[512];
    if (rcdConfig_LoadFile(&config, argv[1], message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd_step_log: %s\n", message);
        return 2;
    }
    for (int a = 3; a < argc; a++)
        if (rcdConfig_Set(&config, argv[a], message, sizeof message) != RCD_OK) {
            fprintf(stderr, "rollcd_step_log: %s\n", message);
            return 2;
        }
    if (rcdConfig_Validate(&config, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd_step_log: %s\n", message);
        return 2;
    }
    rcdWorld *world = NULL;
    rcdPackingReport packing;
    rcdStatus status = rcdPacking_Create(&config.packing, config.world, &world, &packing);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd_step_log: building the packing failed: %s\n", rcdStatus_String(status));
        return 1;
    }
    Log log = {fopen(argv[2], "w"), 0.0};
    if (!log.file) {
        fprintf(stderr, "rollcd_step_log: cannot write %s\n", argv[2]);
        rcdWorld_Destroy(world);
        return 2;
    }
    rcdShearDef shear = config.shear;
    shear.mean_diameter = packing.mean_diameter;
    shear.observe_interval = 1;
    rcdShearSummary summary;
    status = rcdShear_Run(world, &shear, observe, &log, &summary);
    fprintf(log.file, "# %s: %lld steps, %lld at the sweep limit, %.1f sweeps per step, largest overlap %.3e <d>\n",
            rcdStatus_String(status), (long long)summary.steps, (long long)summary.nonconverged_steps,
            summary.sweeps_mean, summary.max_overlap / packing.mean_diameter);
    fclose(log.file);
    rcdWorld_Destroy(world);
    return status == RCD_OK ? 0 : 1;
}
