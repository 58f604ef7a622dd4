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
#include "rollcd/lab.h"

enum { LEVEL_COUNT = 17 };      /* force levels xi = 0, 0.25, ..., 4 */
enum { ORIENTATION_BINS = 18 }; /* 10 degree bins over [0, pi) */

typedef struct ShearRun {
    const rcdConfig *config;
    rcdAnalysisDef analysis;
    double mean_diameter;
    double steady_start;
    double next_pdf_strain;
    FILE *series; /* DIR/timeseries.csv.partial until the run ends */
    rcdMeasureAverages averages;
    rcdForcePool pool;
    int64_t pooled_frames;
    int disk_count;
    rcdDiskState *disks;
    double *previous_x, *displacement_x;
    rcdContactData *contacts;
    int contact_capacity;
    double level_xi_sum[LEVEL_COUNT], level_ap_sum[LEVEL_COUNT], level_mu_sum[LEVEL_COUNT];
    int level_samples[LEVEL_COUNT];
    int64_t sweeps_at_last, steps_at_last;
    /* The time series kept for the figures. */
    double *series_strain, *series_wall_ratio, *series_mu_star, *series_volume;
    int series_count, series_capacity;
    double strong_sum[ORIENTATION_BINS], weak_sum[ORIENTATION_BINS];
    int orientation_samples;
    /* Stored snapshots: HDF5 and VTK, with the ParaView time index. */
    const char *dir;
    double next_snapshot_strain;
    int snapshot_count;
    char (*particle_files)[48], (*contact_files)[48];
    double *snapshot_times;
    int snapshot_capacity;
    /* Checkpoints (DIR/checkpoint.h5). */
    rcdShearState *shear_state;
    rcdPackingReport packing;
    uint64_t config_checksum;   /* of DIR/config.ini: a resume must use the same */
    double next_checkpoint_strain;
    double last_checkpoint_clock;
    double elapsed_before;      /* wall seconds spent before this process resumed the run */
    double settle_seconds;      /* wall seconds of building the packing (deposition and settling) */
    double started_clock;       /* when this process started */
    double shear_clock;         /* when this process began to shear (after settling, or resumed) */
    double last_progress_clock; /* of the last progress line; 0 before the first */
    bool quiet;                 /* no progress at all (rollcd shear --quiet) */
    double resumed_strain;      /* strain when this process started */
    const volatile sig_atomic_t *stop_signal; /* set by SIGINT / SIGTERM */
    bool tty;
    char message[9000]; /* holds two paths */
} ShearRun;

/* Makes the series file durable, then writes DIR/checkpoint.h5 atomically.
 * Non-zero (with run->message set) on failure. */
int rcdShearRun_WriteCheckpoint(ShearRun *run, const rcdWorld *world);
/* Restores a run from DIR/checkpoint.h5: the world, the protocol state and
 * the run state (arrays allocated here, sized for the world's disks), and
 * reopens the series file at the checkpoint's length. Non-zero (with
 * run->message set) when the checkpoint is missing, corrupt or belongs to
 * another configuration. */
int rcdShearRun_ReadCheckpoint(ShearRun *run, rcdWorld **world, rcdShearState *state);
/* The checksum rcdShearRun_* compare: of a file's bytes, 0 when unreadable. */
uint64_t rcdShearRun_FileChecksum(const char *path);

#endif
