/* The state of a shear run in the rollcd command: what the observer
 * accumulates between measurements, and what a checkpoint saves of it. */
#ifndef ROLLCD_CLI_SHEAR_RUN_H
#define ROLLCD_CLI_SHEAR_RUN_H

#include <signal.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>

#include "rollcd/analysis.h"
#include "rollcd/config.h"
#include "rollcd/experiment.h"
#include "rollcd/lab.h"

typedef struct ShearRun {
    const rcdConfig *config;
    FILE *series; /* DIR/timeseries.csv.partial until the run ends */
    /* The shear test itself: packing report, protocol state and the
     * article's measurements (rcdShearTest, src/lab); the rest of this
     * state is the command's: files, snapshots, checkpoints, progress. */
    rcdShearTest test;
    int disk_count;
    rcdFrameBuffer frames; /* the world's frame at each measurement */
    double *previous_x, *displacement_x;
    int64_t sweeps_at_last, steps_at_last;
    double next_sample_strain;  /* the next measurement's strain (rcdStrainSchedule_Next) */
    /* Stored snapshots: HDF5 and VTK, with the ParaView time index. */
    const char *dir;
    double next_snapshot_strain;
    int snapshot_count;
    char (*particle_files)[48], (*contact_files)[48];
    double *snapshot_times;
    int snapshot_capacity;
    /* Checkpoints (DIR/checkpoint.h5). */
    uint64_t config_checksum;   /* of DIR/config.ini: a resume must use the same */
    uint64_t extend_from_checksum; /* not 0: a checkpoint of this config.ini is accepted too (resume --strain) */
    double next_checkpoint_strain;
    double last_checkpoint_clock;
    double elapsed_before;      /* wall seconds spent before this process resumed the run */
    double settle_seconds;      /* wall seconds of building the packing (deposition and settling) */
    double started_clock;       /* when this process started */
    double shear_clock;         /* when this process began to shear (after settling, or resumed) */
    double last_progress_clock; /* of the last progress line; 0 before the first */
    double last_settle_clock;   /* of the last settling line, or the start */
    int settle_lines;           /* settling lines printed */
    bool quiet;                 /* no progress at all (rollcd shear --quiet) */
    double resumed_strain;      /* strain when this process started */
    const volatile sig_atomic_t *stop_signal; /* set by SIGINT / SIGTERM */
    bool tty;
    char message[9000]; /* holds two paths */
} ShearRun;

/* The measurement of a run of that configuration on a packing of that
 * mean diameter. */
static inline rcdShearMeasurementDef rcdShearRun_MeasurementDef(const rcdConfig *config, double mean_diameter) {
    return (rcdShearMeasurementDef){
        .analysis = rcdAnalysisDef_FromWorldDef(&config->world),
        .steady_start = (1.0 - config->shear.steady_fraction) * config->shear.strain,
        .pdf_strain = config->pdf_strain,
        .mean_diameter = mean_diameter,
    };
}

/* Makes the series file durable, then writes DIR/checkpoint.h5 atomically,
 * and as DIR/checkpoint_transient.h5 too while nothing steady has been
 * accumulated (the start `rollcd resume --strain` extends a run from).
 * Non-zero (with run->message set) on failure. */
int rcdShearRun_WriteCheckpoint(ShearRun *run, const rcdWorld *world);
/* Restores a run from DIR/checkpoint.h5: the world, the protocol state and
 * the run state (arrays allocated here, sized for the world's disks), and
 * reopens the series file at the checkpoint's length. Non-zero (with
 * run->message set) when the checkpoint is missing, corrupt or belongs to
 * another configuration. */
int rcdShearRun_ReadCheckpoint(ShearRun *run, rcdWorld **world);
/* The checksum rcdShearRun_* compare: of a file's bytes, 0 when unreadable. */
uint64_t rcdShearRun_FileChecksum(const char *path);

#endif
