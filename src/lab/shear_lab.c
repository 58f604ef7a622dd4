/* A whole shear test in memory: packing, shear, measurements and summary,
 * with no file written. `rollcd shear` runs the same protocol and
 * measurements, and adds its files, snapshots and checkpoints. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/experiment.h"

struct rcdShearLab {
    rcdShearLabDef def;
    rcdWorld *world;
    rcdShearTest test;
    bool measurement_ready;
    rcdFrameBuffer frames;
    int64_t sweeps_at_last, steps_at_last;
    double next_sample_strain; /* the measurements' schedule: every sample_strain */
    rcdShearSampleCallback callback;
    void *user;
    bool ran, finished;
    rcdShearSummary summary;
    rcdShearResults results;
    char message[256];
};

rcdShearLabDef rcdDefaultShearLabDef(void) {
    return (rcdShearLabDef){
        .packing = rcdDefaultPackingDef(),
        .world = rcdDefaultWorldDef(),
        .shear = rcdDefaultShearDef(),
        .sample_strain = 0.01,
        .pdf_strain = 0.05,
    };
}

void rcdShearLab_Destroy(rcdShearLab *lab) {
    if (!lab) return;
    rcdShearResults_Free(&lab->results);
    if (lab->measurement_ready) rcdShearMeasurement_Destroy(&lab->test.measurement);
    rcdFrameBuffer_Free(&lab->frames);
    rcdWorld_Destroy(lab->world);
    free(lab);
}

rcdStatus rcdShearLab_Create(const rcdShearLabDef *def, rcdShearLab **out) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    *out = NULL;
    if (!def || !(def->sample_strain > 0.0) || !isfinite(def->sample_strain) || !(def->pdf_strain >= 0.0))
        return RCD_ERR_INVALID_ARGUMENT;
    rcdShearLab *lab = calloc(1, sizeof *lab);
    if (!lab) return RCD_ERR_OUT_OF_MEMORY;
    lab->def = *def;
    rcdStatus status = rcdPacking_Create(&def->packing, def->world, &lab->world, &lab->test.packing);
    if (status == RCD_OK) {
        const rcdShearMeasurementDef mdef = {
            .analysis = rcdAnalysisDef_FromWorldDef(&def->world),
            .steady_start = (1.0 - def->shear.steady_fraction) * def->shear.strain,
            .pdf_strain = def->pdf_strain,
            .mean_diameter = lab->test.packing.mean_diameter,
        };
        status = rcdShearMeasurement_Init(&lab->test.measurement, &mdef);
        lab->measurement_ready = status == RCD_OK;
    }
    if (status != RCD_OK) {
        rcdShearLab_Destroy(lab);
        return status;
    }
    *out = lab;
    return RCD_OK;
}

/* Called after every step: a measurement at the step that crosses each
 * multiple of sample_strain and at the last, a PDF frame on the
 * measurement's own schedule. */
static int observe(const rcdWorld *world, const rcdShearProgress *progress, void *user) {
    rcdShearLab *lab = user;
    const bool measure = progress->last || progress->strain >= lab->next_sample_strain;
    const bool pool = rcdShearMeasurement_WantsFrame(&lab->test.measurement, progress->strain);
    if (!measure && !pool) return 0;
    rcdFrame frame;
    if (rcdFrame_FromWorld(world, &lab->frames, &frame) != RCD_OK) {
        snprintf(lab->message, sizeof lab->message, "out of memory reading contacts");
        return 1;
    }
    if (pool && rcdShearMeasurement_PoolFrame(&lab->test.measurement, &frame, progress->strain) != RCD_OK) {
        snprintf(lab->message, sizeof lab->message, "out of memory pooling forces");
        return 1;
    }
    if (!measure) return 0;
    double row[RCD_SERIES_COLUMN_COUNT];
    if (rcdShearMeasurement_Sample(&lab->test.measurement, world, &frame, progress, &lab->steps_at_last,
                                   &lab->sweeps_at_last, row, lab->message, sizeof lab->message) != RCD_OK)
        return 1;
    lab->next_sample_strain = rcdStrainSchedule_Next(progress->strain, lab->def.sample_strain);
    if (lab->callback && lab->callback(world, row, lab->user) != 0) {
        snprintf(lab->message, sizeof lab->message, "stopped by the sample callback at strain %.4f", progress->strain);
        return 1;
    }
    return 0;
}

rcdStatus rcdShearLab_Run(rcdShearLab *lab, rcdShearSampleCallback callback, void *user) {
    if (!lab) return RCD_ERR_INVALID_ARGUMENT;
    if (lab->ran) return RCD_ERR_STATE;
    lab->ran = true;
    rcdShearDef sdef = lab->def.shear;
    sdef.mean_diameter = lab->test.packing.mean_diameter;
    rcdStatus status = rcdShear_Start(lab->world, &sdef, &lab->test.state);
    if (status != RCD_OK) return status;
    const rcdCounters start = rcdWorld_GetCounters(lab->world);
    lab->steps_at_last = start.steps;
    lab->sweeps_at_last = start.sweeps;
    sdef.observe_every_step = true;
    lab->next_sample_strain = lab->def.sample_strain;
    lab->callback = callback;
    lab->user = user;
    status = rcdShear_Continue(lab->world, &sdef, &lab->test.state, observe, lab, &lab->summary);
    const rcdShearState *state = &lab->test.state;
    if (status != RCD_OK && state->fault != RCD_SHEAR_FAULT_NONE)
        rcdShearState_DescribeFault(state, lab->message, sizeof lab->message);
    if (status != RCD_OK) return status;
    status = rcdShearMeasurement_Finish(&lab->test.measurement, &lab->results);
    lab->finished = status == RCD_OK;
    return status;
}

rcdWorld *rcdShearLab_GetWorld(rcdShearLab *lab) { return lab ? lab->world : NULL; }

const rcdShearTest *rcdShearLab_GetTest(const rcdShearLab *lab) { return lab ? &lab->test : NULL; }

const rcdShearResults *rcdShearLab_GetResults(const rcdShearLab *lab) {
    return lab && lab->finished ? &lab->results : NULL;
}

int rcdShearLab_GetSummary(const rcdShearLab *lab, rcdSummaryValue *out, int capacity) {
    if (!lab || !lab->finished) return 0;
    return rcdShearTest_Summarize(&lab->test, &lab->def.shear, &lab->summary, &lab->results, out, capacity);
}

const char *rcdShearLab_GetMessage(const rcdShearLab *lab) { return lab ? lab->message : ""; }
