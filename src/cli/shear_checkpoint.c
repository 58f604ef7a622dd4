/* Checkpoints of a shear run: the engine's image of the world and an image
 * of everything the protocol and the observer carry (sums, pooled forces,
 * the figures' series, the snapshot index), so that a resumed run computes
 * exactly what the uninterrupted one would have. The time series on disk is
 * cut back to its length at the checkpoint. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/shear_run.h"
#include "rollcd/checkpoint.h"
#include "util/byte_image.h"

static const char RUN_MAGIC[8] = {'R', 'C', 'D', 'S', 'H', 'E', 'A', 'R'};
/* RUN_VERSION 3 added the shear's closing-round count; a version 2 run is
 * refused (with the versions named) rather than resumed with a count that
 * would leave out its first part. Version 4 added the wall time of the
 * packing's settling, so that a resumed run still reports the shear's own
 * time apart from it. Version 5 added the largest disk speed, which
 * summary.json reports. Version 6 held the measurements as their own image
 * (rcdShearMeasurement_Save); version 7 holds the whole shear test so
 * (rcdShearTest_Save: packing, protocol state, measurements), and after it
 * only the command's state. Version 8 keeps the measurements' strain
 * schedule (the next measurement's strain), as snapshots and PDF frames. */
enum { RUN_VERSION = 8 };

static double clock_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

uint64_t rcdShearRun_FileChecksum(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    uint64_t hash = RCD_CHECKSUM_START;
    uint8_t block[4096];
    size_t got;
    while ((got = fread(block, 1, sizeof block, f)) > 0) hash = rcdBytes_ChecksumMore(hash, block, got);
    const bool ok = !ferror(f);
    fclose(f);
    return ok ? hash : 0;
}

static void series_path(const ShearRun *run, char *path, size_t capacity) {
    snprintf(path, capacity, "%s/timeseries.csv.partial", run->dir);
}

static rcdStatus save_run(const ShearRun *run, int64_t series_bytes, uint8_t **image, size_t *size) {
    rcdByteWriter w = {0};
    rcdBytes_Put(&w, RUN_MAGIC, sizeof RUN_MAGIC);
    rcdBytes_PutInt(&w, RUN_VERSION);
    rcdBytes_Put(&w, &run->config_checksum, sizeof run->config_checksum);
    uint8_t *test = NULL;
    size_t test_size = 0;
    if (rcdShearTest_Save(&run->test, &test, &test_size) != RCD_OK) w.failed = true;
    rcdBytes_PutInt(&w, (int64_t)test_size);
    rcdBytes_Put(&w, test, test_size);
    free(test);
    const double elapsed = run->elapsed_before + (clock_seconds() - run->started_clock);
    const double scalars[] = {run->next_snapshot_strain, run->next_checkpoint_strain, elapsed, run->settle_seconds,
                              run->next_sample_strain};
    rcdBytes_PutDoubles(&w, scalars, 5);
    rcdBytes_PutInt(&w, series_bytes);
    rcdBytes_PutInt(&w, run->sweeps_at_last);
    rcdBytes_PutInt(&w, run->steps_at_last);
    rcdBytes_PutInt(&w, run->disk_count);
    rcdBytes_PutDoubles(&w, run->previous_x, (size_t)run->disk_count);
    rcdBytes_PutDoubles(&w, run->displacement_x, (size_t)run->disk_count);
    rcdBytes_PutInt(&w, run->snapshot_count);
    rcdBytes_PutDoubles(&w, run->snapshot_times, (size_t)run->snapshot_count);
    rcdBytes_Seal(&w);
    if (w.failed) {
        rcdBytes_Free(&w);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    *image = w.data;
    *size = w.size;
    return RCD_OK;
}

int rcdShearRun_WriteCheckpoint(ShearRun *run, const rcdWorld *world) {
    /* The series first: the checkpoint records its length, so the rows it
     * counts must be on disk before it is. */
    if (fflush(run->series) != 0 || fsync(fileno(run->series)) != 0) {
        snprintf(run->message, sizeof run->message, "cannot write %s/timeseries.csv.partial: %s", run->dir,
                 strerror(errno));
        return 1;
    }
    const long series_bytes = ftell(run->series);
    rcdCheckpointPart parts[2] = {{"world", NULL, 0}, {"run", NULL, 0}};
    rcdStatus status = rcdWorld_SaveState(world, &parts[0].data, &parts[0].size);
    if (status == RCD_OK) status = save_run(run, series_bytes, &parts[1].data, &parts[1].size);
    if (status != RCD_OK) {
        snprintf(run->message, sizeof run->message, "cannot build the checkpoint: %s", rcdStatus_String(status));
    } else {
        char path[4300];
        snprintf(path, sizeof path, "%s/checkpoint.h5", run->dir);
        status = rcdCheckpoint_Write(path, parts, 2, run->test.state.strain, run->test.state.steps,
                                     run->message, sizeof run->message);
        /* Before the steady window nothing depends on the target strain:
         * a run to a larger one goes on from here with the same bits. */
        const bool transient = run->test.state.steady_steps == 0 &&
                               run->test.measurement.averages.snapshot_count == 0 &&
                               run->test.measurement.pooled_frames == 0;
        if (status == RCD_OK && transient) {
            snprintf(path, sizeof path, "%s/checkpoint_transient.h5", run->dir);
            status = rcdCheckpoint_Write(path, parts, 2, run->test.state.strain, run->test.state.steps,
                                         run->message, sizeof run->message);
        }
    }
    free(parts[0].data);
    free(parts[1].data);
    run->last_checkpoint_clock = clock_seconds();
    return status == RCD_OK ? 0 : 1;
}

static bool load_run(ShearRun *run, const uint8_t *image, size_t size, int disk_count,
                     int64_t *series_bytes) {
    rcdByteReader r;
    if (!rcdBytes_Open(&r, image, size)) return false;
    char magic[sizeof RUN_MAGIC];
    rcdBytes_Get(&r, magic, sizeof magic);
    if (r.failed || memcmp(magic, RUN_MAGIC, sizeof magic) != 0 || rcdBytes_GetInt(&r) != RUN_VERSION) return false;
    uint64_t checksum;
    rcdBytes_Get(&r, &checksum, sizeof checksum);
    if (checksum != run->config_checksum && (run->extend_from_checksum == 0 || checksum != run->extend_from_checksum)) {
        snprintf(run->message, sizeof run->message,
                 "%s/checkpoint.h5 was written with another config.ini than the one in the folder", run->dir);
        return false;
    }
    /* The shear test, in a run of this configuration. */
    const rcdShearMeasurementDef mdef = rcdShearRun_MeasurementDef(run->config, 1.0);
    const int64_t test_size = rcdBytes_GetInt(&r);
    bool ok = !r.failed && test_size > 0 && (uint64_t)test_size <= rcdBytes_Remaining(&r) &&
              rcdShearTest_Load(&run->test, &mdef, r.data + r.offset, (size_t)test_size);
    if (!ok) return false;
    r.offset += (size_t)test_size;
    double scalars[5];
    rcdBytes_GetDoubles(&r, scalars, 5);
    run->next_snapshot_strain = scalars[0]; /* +inf when snapshots are off */
    run->next_checkpoint_strain = scalars[1];
    run->elapsed_before = scalars[2];
    run->settle_seconds = scalars[3];
    run->next_sample_strain = scalars[4];
    ok = ok && !isnan(scalars[0]) && !isnan(scalars[1]) && isfinite(scalars[2]) && isfinite(scalars[3]) &&
         scalars[3] >= 0.0 && isfinite(scalars[4]);
    *series_bytes = rcdBytes_GetInt(&r);
    run->sweeps_at_last = rcdBytes_GetInt(&r);
    run->steps_at_last = rcdBytes_GetInt(&r);
    ok = ok && *series_bytes > 0 && run->sweeps_at_last >= 0 && run->steps_at_last >= 0;
    ok = ok && rcdBytes_GetInt(&r) == disk_count && run->test.packing.disk_count == disk_count;
    if (!ok) return false;
    rcdBytes_GetDoubles(&r, run->previous_x, (size_t)disk_count);
    rcdBytes_GetDoubles(&r, run->displacement_x, (size_t)disk_count);
    ok = rcdBytes_AllFinite(run->previous_x, disk_count) && rcdBytes_AllFinite(run->displacement_x, disk_count);
    const int64_t snapshots = rcdBytes_GetCount(&r, 1, 1 << 24);
    if (r.failed) return false;
    run->snapshot_capacity = (int)(snapshots > 0 ? snapshots : 1);
    run->snapshot_count = (int)snapshots;
    run->snapshot_times = rcdBytes_TakeDoubles(&r, snapshots);
    run->particle_files = malloc((size_t)run->snapshot_capacity * sizeof *run->particle_files);
    run->contact_files = malloc((size_t)run->snapshot_capacity * sizeof *run->contact_files);
    if (!run->snapshot_times || !run->particle_files || !run->contact_files) return false;
    for (int k = 0; k < run->snapshot_count; k++) {
        snprintf(run->particle_files[k], sizeof run->particle_files[k], "vtk/particles_%05d.vtp", k);
        snprintf(run->contact_files[k], sizeof run->contact_files[k], "vtk/contacts_%05d.vtp", k);
    }
    return rcdBytes_Done(&r) && rcdBytes_AllFinite(run->snapshot_times, snapshots);
}

int rcdShearRun_ReadCheckpoint(ShearRun *run, rcdWorld **world) {
    *world = NULL;
    char path[4300];
    snprintf(path, sizeof path, "%s/checkpoint.h5", run->dir);
    rcdCheckpointPart parts[2] = {{"world", NULL, 0}, {"run", NULL, 0}};
    if (rcdCheckpoint_Read(path, parts, 2, run->message, sizeof run->message) != RCD_OK) return 1;
    int failed = 1;
    const int world_version = rcdWorld_GetStateVersion(parts[0].data, parts[0].size);
    const int64_t run_version = rcdBytes_PeekVersion(parts[1].data, parts[1].size, RUN_MAGIC);
    /* Another rollcd's checkpoint is not corrupt: say which one can read it. */
    if ((world_version >= 0 &&
         (world_version < RCD_WORLD_STATE_OLDEST_VERSION || world_version > RCD_WORLD_STATE_VERSION)) ||
        (run_version >= 0 && run_version != RUN_VERSION)) {
        snprintf(run->message, sizeof run->message,
                 "%s was written by another rollcd (world state format %d, run state format %lld; this "
                 "rollcd, %s, reads world state formats %d to %d and run state format %d): resume it with the "
                 "rollcd that wrote it (a study case's "
                 "log.txt names it), or remove it to start again",
                 path, world_version, (long long)run_version, rcdCli_Version(), RCD_WORLD_STATE_OLDEST_VERSION, RCD_WORLD_STATE_VERSION,
                 RUN_VERSION);
        goto done;
    }
    if (rcdWorld_CreateFromState(parts[0].data, parts[0].size, world) != RCD_OK) {
        snprintf(run->message, sizeof run->message, "%s: the world state is corrupt or inconsistent", path);
        goto done;
    }
    const int n = rcdWorld_GetDiskCount(*world);
    run->disk_count = n;
    run->previous_x = malloc((size_t)(n > 0 ? n : 1) * sizeof(double));
    run->displacement_x = calloc((size_t)(n > 0 ? n : 1), sizeof(double));
    if (!run->previous_x || !run->displacement_x) {
        snprintf(run->message, sizeof run->message, "out of memory restoring %s", path);
        goto done;
    }
    int64_t series_bytes = 0;
    run->message[0] = '\0';
    if (!load_run(run, parts[1].data, parts[1].size, n, &series_bytes)) {
        if (!run->message[0])
            snprintf(run->message, sizeof run->message, "%s: the run state is corrupt or inconsistent", path);
        goto done;
    }
    /* The rows written after the checkpoint are written again. A run killed
     * just before writing summary.json (what marks it finished) has already
     * renamed the series to its final name: that file
     * holds every row the checkpoint records, so it becomes the partial
     * series again. */
    char series[4300], final_series[4300];
    series_path(run, series, sizeof series);
    snprintf(final_series, sizeof final_series, "%s/timeseries.csv", run->dir);
    if (access(series, F_OK) != 0 && errno == ENOENT && access(final_series, F_OK) == 0)
        (void)rename(final_series, series);
    run->series = fopen(series, "r+");
    if (!run->series || fseek(run->series, 0, SEEK_END) != 0 || ftell(run->series) < series_bytes ||
        ftruncate(fileno(run->series), (off_t)series_bytes) != 0 || fseek(run->series, series_bytes, SEEK_SET) != 0) {
        snprintf(run->message, sizeof run->message, "%s is missing or shorter than %s records", series, path);
        goto done;
    }
    failed = 0;
done:
    free(parts[0].data);
    free(parts[1].data);
    return failed;
}
