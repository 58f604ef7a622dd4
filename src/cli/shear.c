/* rollcd shear: one simple-shear test, from the configuration to the run
 * folder (resolved config, time series, steady-state summary). */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli/commands.h"
#include "rollcd/analysis.h"
#include "rollcd/config.h"
#include "rollcd/figures.h"
#include "rollcd/lab.h"
#include "rollcd/snapshot.h"
#include "rollcd/vtk.h"

#include "cli/json.h"
#include "cli/run_folder.h"
#include "cli/shear_run.h"
#include "io/atomic_file.h"
#include "cli/study.h"

/* timeseries.csv's header (names) or the units of its columns
 * (timeseries_units.csv's second line), from the lab's list. */
static void write_series_line(FILE *out, bool units) {
    for (int k = 0; k < RCD_SERIES_COLUMN_COUNT; k++) {
        const rcdSeriesColumn *column = rcdShearSeries_Column(k);
        fprintf(out, "%s%s", k ? "," : "", units ? column->unit : column->name);
    }
    fputc('\n', out);
}

static double now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* DIR/NAME written atomically (io/atomic_file.h), so a killed run never
 * leaves a truncated file under the final name: the stream, or NULL with
 * errno set. */
static FILE *open_atomic(rcdAtomicFile *file, const char *dir, const char *name) {
    char path[4300];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    const int error = rcdAtomicFile_Open(file, path);
    errno = error;
    return error == 0 ? file->stream : NULL;
}

/* ok false (a write failed): the file is abandoned. Returns 0, or -1 with
 * errno set. */
static int commit_atomic(rcdAtomicFile *file, bool ok) {
    if (!ok) {
        rcdAtomicFile_Abort(file);
        errno = EIO;
        return -1;
    }
    const int error = rcdAtomicFile_Commit(file);
    errno = error;
    return error == 0 ? 0 : -1;
}

static rcdStatus read_frame(ShearRun *run, const rcdWorld *world, rcdFrame *frame) {
    const rcdStatus status = rcdFrame_FromWorld(world, &run->frames, frame);
    if (status != RCD_OK) return status;
    const int n = frame->disk_count;
    /* Unwrapped horizontal displacements: between two observations a disk
     * moves far less than L / 2, so the minimum image is the true step. */
    const double L = frame->box_width;
    for (int k = 0; k < n; k++) {
        double dx = frame->disks[k].x - run->previous_x[k];
        dx -= L * nearbyint(dx / L);
        run->displacement_x[k] += dx;
        run->previous_x[k] = frame->disks[k].x;
    }
    return RCD_OK;
}

/* Writes snapshot k of the frame: snapshots/snapshot_K.h5, vtk/particles_K.vtp,
 * vtk/contacts_K.vtp, and rewrites particles.pvd and contacts.pvd. */
static rcdStatus write_snapshot(ShearRun *run, const rcdWorld *world, const rcdFrame *frame, double strain) {
    if (run->snapshot_count == run->snapshot_capacity) {
        const int capacity = run->snapshot_capacity ? 2 * run->snapshot_capacity : 64;
        void *a = realloc(run->particle_files, (size_t)capacity * sizeof *run->particle_files);
        if (a) run->particle_files = a;
        void *b = realloc(run->contact_files, (size_t)capacity * sizeof *run->contact_files);
        if (b) run->contact_files = b;
        void *c = realloc(run->snapshot_times, (size_t)capacity * sizeof *run->snapshot_times);
        if (c) run->snapshot_times = c;
        if (!a || !b || !c) {
            snprintf(run->message, sizeof run->message, "out of memory indexing snapshots");
            return RCD_ERR_OUT_OF_MEMORY;
        }
        run->snapshot_capacity = capacity;
    }
    const int k = run->snapshot_count;
    const rcdWorldDef *wdef = rcdWorld_GetDef(world);
    const rcdWallState walls = rcdWorld_GetWallState(world);
    const rcdSnapshotMeta meta = {rcdWorld_GetCounters(world).steps, rcdWorld_GetTime(world), strain,
                                  wdef->box_width, wdef->mu_s, wdef->mu_r, wdef->wall_mu_s, wdef->wall_mu_r};
    rcdSnapshot snapshot = {0};
    rcdStatus status = rcdSnapshot_FromState(&meta, &walls, frame->disks, frame->disk_count, frame->contacts,
                                             frame->contact_count, run->displacement_x, &snapshot);
    char path[4300];
    if (status == RCD_OK) {
        snprintf(path, sizeof path, "%s/snapshots/snapshot_%05d.h5", run->dir, k);
        status = rcdSnapshot_Write(path, &snapshot, run->message, sizeof run->message);
    }
    rcdSnapshot_Free(&snapshot);
    if (status != RCD_OK) return status;
    int *classes = malloc((size_t)(frame->contact_count + 1) * sizeof *classes);
    rcdContactClass *analysed = malloc((size_t)(frame->contact_count + 1) * sizeof *analysed);
    if (!classes || !analysed) {
        free(classes);
        free(analysed);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    status = rcdAnalysis_ClassifyContacts(frame, &run->test.measurement.def.analysis, analysed);
    for (int c = 0; c < frame->contact_count; c++) classes[c] = (int)analysed[c];
    free(analysed);
    snprintf(run->particle_files[k], sizeof run->particle_files[k], "vtk/particles_%05d.vtp", k);
    snprintf(run->contact_files[k], sizeof run->contact_files[k], "vtk/contacts_%05d.vtp", k);
    run->snapshot_times[k] = strain;
    if (status == RCD_OK) {
        snprintf(path, sizeof path, "%s/%s", run->dir, run->particle_files[k]);
        status = rcdVtk_WriteParticles(path, frame->disks, frame->disk_count, NULL, run->displacement_x,
                                       run->message, sizeof run->message);
    }
    if (status == RCD_OK) {
        snprintf(path, sizeof path, "%s/%s", run->dir, run->contact_files[k]);
        status = rcdVtk_WriteContacts(path, frame->disks, frame->disk_count, frame->contacts,
                                      frame->contact_count, frame->box_width, classes, run->message,
                                      sizeof run->message);
    }
    free(classes);
    if (status != RCD_OK) return status;
    run->snapshot_count++;
    rcdPvdEntry *entries = malloc((size_t)run->snapshot_count * sizeof *entries);
    if (!entries) return RCD_ERR_OUT_OF_MEMORY;
    /* The .pvd time axis is the strain, what a user scrubs through. */
    for (int pass = 0; pass < 2 && status == RCD_OK; pass++) {
        for (int e = 0; e < run->snapshot_count; e++)
            entries[e] = (rcdPvdEntry){run->snapshot_times[e], pass == 0 ? run->particle_files[e]
                                                                          : run->contact_files[e]};
        snprintf(path, sizeof path, "%s/%s", run->dir, pass == 0 ? "particles.pvd" : "contacts.pvd");
        status = rcdPvd_Write(path, entries, run->snapshot_count, run->message, sizeof run->message);
    }
    free(entries);
    return status;
}

/* Progress: on a terminal a live line at every measurement; elsewhere (a
 * pipe, nohup, a batch job) a line at the first measurement and then every
 * output.progress_seconds. The rate and the time left count the shear of
 * this process alone, not the settling before it. */
static void report_progress(ShearRun *run, const rcdShearProgress *p, double mu_star, double sweeps) {
    if (run->quiet) return;
    const double now = now_seconds();
    const bool line = !run->tty && run->config->progress_seconds > 0.0 &&
                      (run->last_progress_clock == 0.0 || now - run->last_progress_clock >= run->config->progress_seconds);
    if (!run->tty && !line) return;
    const double shearing = now - run->shear_clock;
    const double rate = (p->strain - run->resumed_strain) / fmax(shearing, 1e-9);
    const double left = fmax(0.0, (run->config->shear.strain - p->strain) / fmax(rate, 1e-12));
    const double used = run->elapsed_before + (now - run->started_clock);
    if (run->tty) {
        fprintf(stderr, "\rstrain %.4f / %.4f  mu* %+.3f  %.3g strain/s  %lld steps  time left %.0f s   ",
                p->strain, run->config->shear.strain, mu_star, rate, (long long)p->step, left);
    } else {
        fprintf(stderr, "progress: strain %.4f / %.4f, mu* %+.4f, %lld steps, %.1f sweeps a step, %.0f s used, "
                "%.0f s left\n", p->strain, run->config->shear.strain, mu_star, (long long)p->step, sweeps, used,
                left);
        run->last_progress_clock = now;
    }
    fflush(stderr);
}

/* Settling can take half an hour at 7,500 disks: off a terminal, a line
 * every output.progress_seconds says how far it is. */
static void report_settling(const rcdSettleProgress *p, void *user) {
    ShearRun *run = user;
    if (run->quiet || run->config->progress_seconds <= 0.0) return;
    const double now = now_seconds();
    if (now - run->last_settle_clock < run->config->progress_seconds) return;
    run->last_settle_clock = now;
    run->settle_lines++;
    fprintf(stderr, "%ssettling: step %d (at most %d), the top wall moved %.2e d over the last interval (at rest "
            "below %.0e), %.0f s used%s", run->tty ? "\r" : "", p->step, p->max_steps, p->wall_move,
            p->settled_below, now - run->started_clock, run->tty ? "   " : "\n");
    fflush(stderr);
}

/* Called after every step. Each schedule acts at the step where the
 * strain crosses its next multiple: measurements every
 * output.sample_strain (and at the last step), snapshots every
 * output.snapshot_strain, PDF frames every output.pdf_strain in the steady
 * state; a signal is answered at the next step with a checkpoint. */
static int observe(const rcdWorld *world, const rcdShearProgress *p, void *user) {
    ShearRun *run = user;
    const bool measure = p->last || p->strain >= run->next_sample_strain;
    const bool snapshot = p->strain >= run->next_snapshot_strain;
    const bool pool = rcdShearMeasurement_WantsFrame(&run->test.measurement, p->strain);
    if (!measure && !snapshot && !pool && !*run->stop_signal) return 0;
    /* Only the schedules read the frame: each reading advances the
     * displacements' unwrapping, which an interrupted run must do at the
     * same steps as an uninterrupted one. */
    rcdFrame frame;
    if ((measure || snapshot || pool) && read_frame(run, world, &frame) != RCD_OK) {
        snprintf(run->message, sizeof run->message, "out of memory reading contacts");
        return 1;
    }
    if (pool && rcdShearMeasurement_PoolFrame(&run->test.measurement, &frame, p->strain) != RCD_OK) {
        snprintf(run->message, sizeof run->message, "out of memory pooling forces");
        return 1;
    }
    double row[RCD_SERIES_COLUMN_COUNT];
    if (measure) {
        if (rcdShearMeasurement_Sample(&run->test.measurement, world, &frame, p, &run->steps_at_last,
                                       &run->sweeps_at_last, row, run->message, sizeof run->message) != RCD_OK)
            return 1;
        for (int k = 0; k < RCD_SERIES_COLUMN_COUNT; k++) {
            if (k) fputc(',', run->series);
            fprintf(run->series, rcdShearSeries_Column(k)->format, row[k]);
        }
        fputc('\n', run->series);
        run->next_sample_strain = rcdStrainSchedule_Next(p->strain, run->config->sample_strain);
    }
    if (snapshot) {
        if (write_snapshot(run, world, &frame, p->strain) != RCD_OK) return 1;
        run->next_snapshot_strain = rcdStrainSchedule_Next(p->strain, run->config->snapshot_strain);
    }
    if (*run->stop_signal) {
        /* Interrupted: the state is consistent here, between two steps. */
        if (rcdShearRun_WriteCheckpoint(run, world) != 0) return 1;
        snprintf(run->message, sizeof run->message, "interrupted by signal %d at strain %.4f; checkpoint written",
                 (int)*run->stop_signal, p->strain);
        return 1;
    }
    if (!measure) return 0;
    const bool by_strain = run->config->checkpoint_strain > 0.0 && p->strain >= run->next_checkpoint_strain;
    const bool by_clock = run->config->checkpoint_seconds > 0.0 &&
                          now_seconds() - run->last_checkpoint_clock >= run->config->checkpoint_seconds;
    if ((by_strain || by_clock) && p->strain < run->config->shear.strain) {
        if (rcdShearRun_WriteCheckpoint(run, world) != 0) return 1;
        while (run->next_checkpoint_strain <= p->strain) run->next_checkpoint_strain += run->config->checkpoint_strain;
    }
    report_progress(run, p, row[RCD_SERIES_MU_STAR], row[RCD_SERIES_SWEEPS]);
    return 0;
}

/* How run_shear starts: from the start (building the folder and the
 * packing, a given one with packing) or from DIR/checkpoint.h5 (resume);
 * extend_from_checksum, when not 0, accepts a checkpoint written with that
 * config.ini (rollcd resume --strain, which rewrote it). */
typedef struct ShearStart {
    bool resume, quiet, overwrite;
    const rcdPackingFile *packing;
    const char *packing_path;
    uint64_t extend_from_checksum;
} ShearStart;

static int run_shear(const rcdConfig *config, const char *dir, ShearStart start);

/* The user's packing as a sample: at least RCD_SAMPLE_MIN_DISKS disks, a box
 * that holds RCD_SAMPLE_MIN_WIDTH_IN_D_MAX of the largest side by side, and
 * disks that can be settled; the configuration's sample keys then describe
 * it (config.ini). Non-zero, with a message naming the file, otherwise. */
static int adopt_packing(rcdConfig *config, const char *path, const rcdPackingFile *file, char *message,
                         size_t capacity) {
    double d_min = INFINITY, d_max = 0.0;
    for (int k = 0; k < file->count; k++) {
        d_min = fmin(d_min, 2.0 * file->radius[k]);
        d_max = fmax(d_max, 2.0 * file->radius[k]);
    }
    if (file->count < RCD_SAMPLE_MIN_DISKS) {
        snprintf(message, capacity, "%s: %d disks cannot make a sheared sample: at least %d", path, file->count,
                 RCD_SAMPLE_MIN_DISKS);
        return 2;
    }
    const rcdPackingDisks disks = {file->count, file->box_width, file->x, file->y, file->radius};
    const rcdPackingProblem problem = rcdPackingDisks_Check(&disks, config->world.alert_distance);
    switch (problem.kind) {
    case RCD_PACKING_OK: break;
    case RCD_PACKING_BAD_DISK:
        snprintf(message, capacity, "%s: disk %d: a radius that is not positive or a position that is not finite",
                 path, problem.first);
        return 2;
    case RCD_PACKING_OUTSIDE:
        snprintf(message, capacity, "%s: disk %d at (%g, %g): outside the box [0, %g) in x or below the bottom wall",
                 path, problem.first, file->x[problem.first], file->y[problem.first], file->box_width);
        return 2;
    case RCD_PACKING_NARROW:
        snprintf(message, capacity, "%s: box_width %g is too narrow for disks of diameter %g", path, file->box_width,
                 d_max);
        return 2;
    case RCD_PACKING_OVERLAP:
        snprintf(message, capacity, "%s: disks %d and %d overlap by more than %g d", path, problem.first,
                 problem.second, RCD_PACKING_OVERLAP_TOLERANCE);
        return 2;
    }
    if (file->box_width < RCD_SAMPLE_MIN_WIDTH_IN_D_MAX * d_max) {
        snprintf(message, capacity, "%s: box_width %g holds fewer than %g of its largest disks (d = %g) side by side",
                 path, file->box_width, RCD_SAMPLE_MIN_WIDTH_IN_D_MAX, d_max);
        return 2;
    }
    config->packing.disk_count = file->count;
    config->packing.box_width = file->box_width;
    config->packing.d_min = d_min;
    config->packing.d_max = d_max;
    return 0;
}

static void usage(FILE *out) {
    fprintf(out,
            "usage: rollcd shear [CONFIG.ini] [--preset NAME] [--set section.key=value]... [-o DIR] [--overwrite]\n"
            "                    [--packing FILE] [--quiet]\n"
            "  One simple-shear test under constant pressure. Writes DIR/config.ini (the resolved\n"
            "  configuration), DIR/timeseries.csv and DIR/summary.json (steady-state averages).\n"
            "  Keys: docs/CONFIG.md or 'rollcd config-reference'. Default DIR: rollcd-shear.\n"
            "  Progress goes to stderr: a live line on a terminal, else a line every\n"
            "  output.progress_seconds (60 s); --quiet: none.\n"
            "  A DIR that holds a run is refused; --overwrite removes that run's files first\n"
            "  (those its summary.json lists), and refuses a DIR that holds any other file.\n"
            "  --packing FILE: settle and shear these disks instead of a deposited packing: a snapshot\n"
            "  (.h5, e.g. another run's) or text, a line 'box_width L' and a line 'x y radius' per disk\n"
            "  (docs/LAB.md, \"A packing of one's own\").\n");
}

int rcdCommand_Shear(int argc, char **argv) {
    rcdConfig config = rcdDefaultConfig();
    char message[768] = "";
    const char *dir = "rollcd-shear";
    const char *config_path = NULL;
    /* Order of precedence: preset, then the file, then each --set in turn. */
    const char *preset = NULL;
    bool quiet = false, overwrite = false;
    const char *packing_path = NULL;
    for (int a = 0; a < argc; a++) {
        if (strcmp(argv[a], "--preset") == 0) {
            if (a + 1 >= argc || argv[a + 1][0] == '-') {
                fprintf(stderr, "rollcd shear: --preset needs a value\n");
                return 2;
            }
            preset = argv[++a];
        } else if (strcmp(argv[a], "-h") == 0 || strcmp(argv[a], "--help") == 0) {
            usage(stdout);
            return 0;
        }
    }
    if (preset && rcdConfig_ApplyPreset(&config, preset, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd shear: --preset: %s\n", message);
        return 2;
    }
    for (int a = 0; a < argc; a++) {
        const char *arg = argv[a];
        if (strcmp(arg, "--preset") == 0) {
            a++;
        } else if (strcmp(arg, "--quiet") == 0) {
            quiet = true;
        } else if (strcmp(arg, "--overwrite") == 0) {
            overwrite = true;
        } else if (strcmp(arg, "--set") == 0 || strcmp(arg, "-o") == 0 || strcmp(arg, "--packing") == 0) {
            if (a + 1 >= argc || argv[a + 1][0] == '-') {
                fprintf(stderr, "rollcd shear: %s needs a value\n", arg);
                return 2;
            }
            a++;
            if (strcmp(arg, "-o") == 0) dir = argv[a];
            if (strcmp(arg, "--packing") == 0) packing_path = argv[a];
        } else if (arg[0] == '-') {
            fprintf(stderr, "rollcd shear: unknown option '%s'\n", arg);
            return 2;
        } else if (config_path) {
            fprintf(stderr, "rollcd shear: more than one configuration file ('%s', '%s')\n", config_path, arg);
            return 2;
        } else {
            config_path = arg;
        }
    }
    if (config_path && rcdConfig_LoadFile(&config, config_path, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd shear: %s\n", message);
        return 2;
    }
    for (int a = 0; a < argc; a++) {
        if (strcmp(argv[a], "--set") != 0) continue;
        if (rcdConfig_Set(&config, argv[++a], message, sizeof message) != RCD_OK) {
            fprintf(stderr, "rollcd shear: %s\n", message);
            return 2;
        }
    }
    if (rcdConfig_Validate(&config, message, sizeof message) != RCD_OK) {
        /* The message names the file and line, or --set, of the key. */
        fprintf(stderr, "rollcd shear: %s\n", message);
        return 2;
    }
    if (!packing_path) return run_shear(&config, dir, (ShearStart){.quiet = quiet, .overwrite = overwrite});
    /* Read and checked before the run folder exists: bad input leaves nothing. */
    rcdPackingFile packing = {0};
    if (rcdPackingFile_Read(packing_path, &packing, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd shear: --packing: %s\n", message);
        return 2;
    }
    int code = adopt_packing(&config, packing_path, &packing, message, sizeof message);
    if (code != 0) fprintf(stderr, "rollcd shear: --packing: %s\n", message);
    else
        code = run_shear(&config, dir,
                         (ShearStart){.quiet = quiet, .overwrite = overwrite, .packing = &packing,
                                      .packing_path = packing_path});
    rcdPackingFile_Free(&packing);
    return code;
}

static volatile sig_atomic_t stop_signal = 0;
static void request_stop(int signal_number) { stop_signal = signal_number; }

/* The run folder and its snapshots/ and vtk/; errno, or 0. A resumed run
 * makes them again: a folder carried without its empty subfolders (git
 * carries none) would otherwise fail at its first snapshot, possibly the
 * last one after hours of shear. */
static int make_output_folders(const char *dir) {
    int mkdir_error = rcdCli_MakeDirectories(dir);
    char subdir[4200];
    snprintf(subdir, sizeof subdir, "%s/snapshots", dir);
    if (mkdir_error == 0) mkdir_error = rcdCli_MakeDirectories(subdir);
    snprintf(subdir, sizeof subdir, "%s/vtk", dir);
    if (mkdir_error == 0) mkdir_error = rcdCli_MakeDirectories(subdir);
    return mkdir_error;
}

static int make_run_folder(const rcdConfig *config, const char *dir) {
    const int mkdir_error = make_output_folders(dir);
    if (mkdir_error != 0) {
        fprintf(stderr, "rollcd shear: cannot create output folder '%s': %s\n", dir, strerror(mkdir_error));
        return 2;
    }
    rcdAtomicFile file;
    FILE *resolved = open_atomic(&file, dir, "config.ini");
    if (!resolved || commit_atomic(&file, rcdConfig_Print(config, resolved) == RCD_OK) != 0) {
        fprintf(stderr, "rollcd shear: cannot write %s/config.ini: %s\n", dir, strerror(errno));
        return 1;
    }
    return 0;
}

/* A shear test from the start (resume false: builds the folder and the
 * packing) or from DIR/checkpoint.h5 (resume true), to the end: summary,
 * time series, snapshots and figures. */
static int run_shear(const rcdConfig *config_in, const char *dir, ShearStart start) {
    const bool resume = start.resume, quiet = start.quiet, overwrite = start.overwrite;
    const rcdPackingFile *packing = start.packing;
    const char *packing_path = start.packing_path;
    rcdConfig config = *config_in;
    const char *command = resume ? "rollcd resume" : "rollcd shear";
    if (!resume) {
        char refusal[9000];
        const int prepared = rcdRunFolder_Prepare(dir, overwrite, NULL, refusal, sizeof refusal);
        if (prepared != 0) {
            fprintf(stderr, "%s: %s\n", command, refusal);
            return prepared;
        }
        const int folder_status = make_run_folder(&config, dir);
        if (folder_status != 0) return folder_status;
    }
    char config_path[4200];
    snprintf(config_path, sizeof config_path, "%s/config.ini", dir);

    ShearRun run;
    memset(&run, 0, sizeof run);
    run.config = &config;
    run.tty = isatty(fileno(stderr));
    run.quiet = quiet;
    run.dir = dir;
    run.config_checksum = rcdShearRun_FileChecksum(config_path);
    run.extend_from_checksum = start.extend_from_checksum;
    run.stop_signal = &stop_signal;
    run.started_clock = now_seconds();
    run.last_checkpoint_clock = run.started_clock;
    char series_path[4200];
    snprintf(series_path, sizeof series_path, "%s/timeseries.csv.partial", dir);
    rcdWorld *world = NULL;
    int exit_code = 1;
    rcdShearResults results;
    memset(&results, 0, sizeof results);
    bool *load_carrying = NULL;
    double *segment_buffer = NULL;
    rcdStatus status;
    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = request_stop;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, NULL);
    sigaction(SIGTERM, &action, NULL);

    rcdShearDef sdef = config.shear;
    if (resume) {
        if (rcdShearRun_ReadCheckpoint(&run, &world) != 0) {
            fprintf(stderr, "%s: %s\n", command, run.message);
            exit_code = 2;
            goto done;
        }
        const int mkdir_error = make_output_folders(dir);
        if (mkdir_error != 0) {
            fprintf(stderr, "%s: cannot create the output folders of '%s': %s\n", command, dir,
                    strerror(mkdir_error));
            goto done;
        }
        sdef.mean_diameter = run.test.packing.mean_diameter;
        if (start.extend_from_checksum) {
            /* From the transient checkpoint: nothing steady yet, and the
             * PDFs' schedule starts at the new steady window. */
            rcdShearMeasurement *m = &run.test.measurement;
            if (run.test.state.steady_steps != 0 || m->averages.snapshot_count != 0 || m->pooled_frames != 0) {
                fprintf(stderr, "%s: %s/checkpoint_transient.h5 is inside the steady window\n", command, dir);
                exit_code = 2;
                goto done;
            }
            m->next_pdf_strain = m->def.steady_start;
        }
        run.resumed_strain = run.test.state.strain;
        printf("resuming %s at strain %.4f (step %lld of the shear)\n", dir, run.test.state.strain,
               (long long)run.test.state.steps);
    } else {
        run.last_settle_clock = run.started_clock;
        config.packing.settle_progress = report_settling;
        config.packing.settle_progress_user = &run;
        if (packing) {
            const rcdPackingDisks disks = {packing->count, packing->box_width, packing->x, packing->y,
                                           packing->radius};
            status = rcdPacking_CreateFromDisks(&config.packing, config.world, &disks, &world, &run.test.packing, NULL);
        } else {
            status = rcdPacking_Create(&config.packing, config.world, &world, &run.test.packing);
        }
        if (run.tty && run.settle_lines > 0) fputs("\n", stderr);
        if (status != RCD_OK) {
            fprintf(stderr, "%s: building the packing failed: %s\n", command, rcdStatus_String(status));
            goto done;
        }
        run.settle_seconds = now_seconds() - run.started_clock;
        const rcdPackingReport *rep = &run.test.packing;
        printf("sample: N = %d, <d> = %.4f, L = %.3f (%.1f <d>), %s solid fraction %.4f, settled in %d steps (%.3f s)%s\n",
               rep->disk_count, rep->mean_diameter, rep->box_width, rep->box_width / rep->mean_diameter,
               packing ? "given" : "deposited", rep->initial_solid_fraction, rep->settle_steps, run.settle_seconds,
               rep->settled ? "" : " (step limit: NOT at rest)");
        if (packing) printf("sample: the disks of %s\n", packing_path);
        sdef.mean_diameter = rep->mean_diameter;
        const rcdShearMeasurementDef mdef = rcdShearRun_MeasurementDef(&config, rep->mean_diameter);
        if (rcdShearMeasurement_Init(&run.test.measurement, &mdef) != RCD_OK) {
            fprintf(stderr, "%s: cannot start the measurements\n", command);
            goto done;
        }
        run.next_sample_strain = config.sample_strain;
        run.next_snapshot_strain = config.snapshot_strain > 0.0 ? config.snapshot_strain : INFINITY;
        run.next_checkpoint_strain = config.checkpoint_strain > 0.0 ? config.checkpoint_strain : INFINITY;
        const int n = rep->disk_count;
        run.disk_count = n;
        run.previous_x = malloc((size_t)n * sizeof(double));
        run.displacement_x = calloc((size_t)n, sizeof(double));
        run.series = fopen(series_path, "w");
        rcdFrame settled;
        if (rcdFrame_FromWorld(world, &run.frames, &settled) != RCD_OK || !run.previous_x || !run.displacement_x ||
            !run.series) {
            fprintf(stderr, "%s: cannot start the run (memory or %s not writable)\n", command, dir);
            goto done;
        }
        for (int k = 0; k < n; k++) run.previous_x[k] = settled.disks[k].x;
        write_series_line(run.series, false);
        status = rcdShear_Start(world, &sdef, &run.test.state);
        if (status != RCD_OK) {
            fprintf(stderr, "%s: cannot start the shear: %s\n", command, rcdStatus_String(status));
            goto done;
        }
        const rcdCounters start = rcdWorld_GetCounters(world);
        run.steps_at_last = start.steps;
        run.sweeps_at_last = start.sweeps;
        /* Settling can be long: the sheared run starts from a checkpoint,
         * also when a signal came during settling (it takes effect here). */
        if ((config.checkpoint_strain > 0.0 || config.checkpoint_seconds > 0.0 || stop_signal) &&
            rcdShearRun_WriteCheckpoint(&run, world) != 0) {
            fprintf(stderr, "%s: %s\n", command, run.message);
            goto done;
        }
        if (stop_signal) {
            fprintf(stderr, "%s: interrupted by signal %d after settling; checkpoint written; continue with: "
                    "rollcd resume %s\n", command, (int)stop_signal, dir);
            exit_code = 128 + (int)stop_signal;
            goto done;
        }
    }
    const rcdPackingReport rep = run.test.packing;
    const int n = rep.disk_count;
    sdef.observe_every_step = true;
    rcdShearSummary sum;
    run.shear_clock = now_seconds();
    status = rcdShear_Continue(world, &sdef, &run.test.state, observe, &run, &sum);
    if (run.tty && !run.quiet) fprintf(stderr, "\n");
    if (status != RCD_OK) {
        if (stop_signal) {
            fprintf(stderr, "%s: %s; continue with: rollcd resume %s\n", command, run.message, dir);
            exit_code = 128 + (int)stop_signal;
        } else if (run.test.state.fault != RCD_SHEAR_FAULT_NONE) {
            char fault[256];
            rcdShearState_DescribeFault(&run.test.state, fault, sizeof fault);
            fprintf(stderr, "%s: %s; the last good checkpoint is kept in %s\n", command, fault, dir);
        } else {
            fprintf(stderr, "%s: the run failed: %s%s%s\n", command, rcdStatus_String(status),
                    run.message[0] ? ": " : "", run.message);
        }
        goto done;
    }
    {
        FILE *series = run.series;
        run.series = NULL;
        const bool ok = fflush(series) == 0 && !ferror(series) && fsync(fileno(series)) == 0;
        if (fclose(series) != 0 || !ok) {
            fprintf(stderr, "%s: cannot write %s/timeseries.csv\n", command, dir);
            goto done;
        }
    }
    if (rcdShearMeasurement_Finish(&run.test.measurement, &results) != RCD_OK) {
        fprintf(stderr, "%s: out of memory finishing the measurements\n", command);
        goto done;
    }
    const rcdMeasureAverages *averages = &run.test.measurement.averages;
    const double xi0 = results.xi0;
    const double mu_star = rcdMeasure_Mean(averages, RCD_MEASURE_MU_STAR);
    const double wall_time = run.elapsed_before + (now_seconds() - run.started_clock);
    printf("steady state (last %.0f%% of gamma = %.3g, %lld snapshots): mu* = %.4f (wall %.4f), nu = %.4f, "
           "nu* = %.4f, k = %.3f, xi0 = %.3f\n",
           100.0 * config.shear.steady_fraction, sum.strain, (long long)averages->snapshot_count, mu_star,
           rcdMeasure_Mean(averages, RCD_MEASURE_WALL_RATIO), rcdMeasure_Mean(averages, RCD_MEASURE_SOLID_FRACTION),
           rcdMeasure_Mean(averages, RCD_MEASURE_LOAD_SOLID_FRACTION), rcdMeasure_Mean(averages, RCD_MEASURE_K), xi0);
    const bool overlap_above = sum.max_overlap / rep.mean_diameter > RCD_OVERLAP_BOUND;
    printf("solver: %lld steps, %.1f sweeps/step, %lld not converged, largest overlap %.2e <d>%s; %.1f s "
           "(settling %.1f s)\n",
           (long long)sum.steps, sum.sweeps_mean, (long long)sum.nonconverged_steps,
           sum.max_overlap / rep.mean_diameter, overlap_above ? " (above the bound of 1e-3 <d>)" : "", wall_time,
           run.settle_seconds);

    /* Figures of the final state and of the steady-state statistics. */
    {
        rcdFrame frame;
        if (read_frame(&run, world, &frame) != RCD_OK) goto done;
        if (run.snapshot_count == 0 || run.snapshot_times[run.snapshot_count - 1] < sum.strain) {
            if (write_snapshot(&run, world, &frame, sum.strain) != RCD_OK) {
                fprintf(stderr, "%s: snapshot: %s\n", command, run.message);
                goto done;
            }
        }
        load_carrying = calloc((size_t)n, sizeof(bool));
        rcdNetwork network;
        int segment_count = 0;
        if (!load_carrying || rcdAnalysis_Network(&frame, load_carrying, &network) != RCD_OK) goto done;
        rcdFigure_ContactSegments(&frame, NULL, 0, NULL, NULL, NULL, NULL, NULL, &segment_count);
        segment_buffer = malloc((size_t)(5 * (segment_count + 1)) * sizeof(double));
        if (!segment_buffer) goto done;
        double *sx1 = segment_buffer, *sy1 = sx1 + segment_count + 1, *sx2 = sy1 + segment_count + 1,
               *sy2 = sx2 + segment_count + 1, *sfn = sy2 + segment_count + 1;
        rcdFigure_ContactSegments(&frame, NULL, segment_count, sx1, sy1, sx2, sy2, sfn, &segment_count);
        double mean_fn = 0.0;
        int fn_count = 0;
        rcdAnalysis_MeanNormalForce(&frame, &mean_fn, &fn_count);
        const rcdWallState walls = rcdWorld_GetWallState(world);
        rcdProfileBin profile[20];
        const bool profile_ok =
            rcdAnalysis_DisplacementProfile(&frame, run.displacement_x, walls.top_x_displacement, 20, profile) ==
            RCD_OK;
        const rcdPackingFigure packing = {n, frame.disks, NULL, NULL, NULL, frame.box_width, frame.bottom_wall_y,
                                          frame.top_wall_y, rep.mean_diameter};
        const rcdNetworkFigure net_figure = {packing, load_carrying, {segment_count, sx1, sy1, sx2, sy2, sfn},
                                             mean_fn};
        char label[96];
        snprintf(label, sizeof label, "μ_s = %g, μ_r = %g", config.world.mu_s, config.world.mu_r);
        const rcdShearMeasurement *mm = &run.test.measurement;
        const rcdStrainSeries series = {label, mm->series_count, mm->series_strain, mm->series_wall_ratio,
                                        mm->series_mu_star, mm->series_volume};
        const rcdProfileCurve profile_curve = {label, profile, NULL, NULL, 20};
        rcdPdfCurve pdf_curves[RCD_QUANTITY_COUNT];
        rcdFigureSet set;
        memset(&set, 0, sizeof set);
        set.packing = &packing;
        set.strain_series = mm->series_count > 0 ? &series : NULL;
        set.strain_series_count = mm->series_count > 0 ? 1 : 0;
        set.profiles = profile_ok ? &profile_curve : NULL;
        set.profile_count = profile_ok ? 1 : 0;
        set.network = &net_figure;
        for (int q = 0; q < RCD_QUANTITY_COUNT; q++) {
            pdf_curves[q] = (rcdPdfCurve){label, results.pdf_bins, results.pdf_edges[q], results.pdf_density[q],
                                          &results.pdfs[q]};
            set.pdfs[q] = results.pdf_ok[q] ? &pdf_curves[q] : NULL;
            set.pdf_counts[q] = results.pdf_ok[q] ? 1 : 0;
        }
        const rcdOrientationFigure orientation = {label, RCD_ORIENTATION_BINS, results.strong, results.weak};
        set.orientation = results.have_orientation ? &orientation : NULL;
        const int levels = results.level_count;
        const rcdForceLevelCurve level_curve = {label,   NULL, results.xi, results.signed_anisotropy,
                                                results.mu_star, levels, xi0, levels > 0 && results.crossed};
        set.force_levels = levels > 0 ? &level_curve : NULL;
        set.force_level_count = levels > 0 ? 1 : 0;
        char figures_dir[4200];
        snprintf(figures_dir, sizeof figures_dir, "%s/figures", dir);
        rcdFigureDef fdef = rcdDefaultFigureDef();
        fdef.directory = figures_dir;
        int figure_count = 0;
        char figure_message[1024] = "";
        if (rcdFigure_RenderAll(&fdef, &set, &figure_count, figure_message, sizeof figure_message) != RCD_OK) {
            fprintf(stderr, "%s: figures: %s (the data and scripts are in %s/)\n", command, figure_message,
                    figures_dir);
            goto done;
        }
        printf("figures: %d in %s/ (PNG and SVG, with their gnuplot scripts and data)\n", figure_count,
               figures_dir);
    }
    /* The series and the summary get their final names last, after the final
     * snapshot and the figures: a sweep takes a case with summary.json for
     * finished, so a run that fails at its end must not leave one (it
     * resumes from its last checkpoint instead). */
    {
        char final_path[4200];
        snprintf(final_path, sizeof final_path, "%s/timeseries.csv", dir);
        if (rename(series_path, final_path) != 0) {
            fprintf(stderr, "%s: cannot write %s/timeseries.csv\n", command, dir);
            goto done;
        }
    }
    {
        /* The time series' units, column for column (its header, then one
         * row), beside it: a second row in timeseries.csv would trip CSV
         * readers that take every row for data. */
        rcdAtomicFile units_file;
        FILE *units = open_atomic(&units_file, dir, "timeseries_units.csv");
        if (units) {
            write_series_line(units, false);
            write_series_line(units, true);
        }
        if (!units || commit_atomic(&units_file, true) != 0) {
            fprintf(stderr, "%s: cannot write %s/timeseries_units.csv\n", command, dir);
            goto done;
        }
    }
    rcdJson js;
    rcdJson_Start(&js);
    /* The test's own summary (the lab's list), then what the command adds:
     * the partial coefficients again as one object, xi0's case, times,
     * version, units and the files. */
    {
        rcdSummaryValue values[RCD_SUMMARY_VALUE_CAPACITY];
        const int count = rcdShearTest_Summarize(&run.test, &sdef, &sum, &results, values, RCD_SUMMARY_VALUE_CAPACITY);
        for (int k = 0; k < count && k < RCD_SUMMARY_VALUE_CAPACITY; k++) {
            if (values[k].flag)
                rcdJson_Bool(&js, values[k].name, values[k].value != 0.0);
            else
                rcdJson_Number(&js, values[k].name, values[k].value);
        }
    }
    rcdJson_Partials(&js, averages);
    rcdJson_String(&js, "xi0_status", rcdShearResults_Xi0Status(&results));
    /* Where the disks came from, when not deposited (--packing). */
    if (packing_path) rcdJson_String(&js, "packing_file", packing_path);
    rcdJson_Number(&js, "wall_time_s", wall_time);
    /* The settling apart: a comparison with another code started from
     * rollcd's settled packing (bench/lammps) times the shear alone. */
    rcdJson_Number(&js, "settle_wall_time_s", run.settle_seconds);
    rcdJson_Number(&js, "shear_wall_time_s", wall_time - run.settle_seconds);
    rcdJson_String(&js, "rollcd_version", rcdCli_Version());
    /* rollcd's units (d the reference diameter, rho, sigma): every value not
     * named here is a pure number; a NAME_error has NAME's unit. */
    static const char *const units[][2] = {
        {"mean_diameter", "d"}, {"box_width", "d"}, {"max_overlap", "<d>"},
        {"max_disk_speed", "sqrt(sigma/rho)"}, {"wall_velocity", "sqrt(sigma/rho)"}, {"sigma_yy", "sigma"},
        {"tau", "sigma"}, {"pressure", "sigma"}, {"dissipation_rate", "sigma sqrt(sigma/rho) / d"},
        {"wall_time_s", "s"}, {"settle_wall_time_s", "s"}, {"shear_wall_time_s", "s"}, {"other", "1"},
    };
    rcdJson unit_object = rcdJson_Nested(&js, "units");
    for (size_t k = 0; k < sizeof units / sizeof units[0]; k++) rcdJson_String(&unit_object, units[k][0], units[k][1]);
    /* Every file of the run, last: the figures and the final series are
     * written by now (docs/LAB.md, "The run folder"). */
    rcdRunFolder_AddManifest(&js, dir);
    {
        char summary_path[4300];
        snprintf(summary_path, sizeof summary_path, "%s/summary.json", dir);
        const int error = rcdJson_WriteFile(&js, summary_path);
        if (error != 0) {
            fprintf(stderr, "%s: cannot write %s/summary.json: %s\n", command, dir, strerror(error));
            goto done;
        }
    }
    printf("results in %s/ (config.ini, timeseries.csv, summary.json, figures/, %d snapshots in snapshots/ "
           "and vtk/ with particles.pvd and contacts.pvd)\n", dir, run.snapshot_count);
    exit_code = 0;
done:
    rcdShearResults_Free(&results);
    free(load_carrying);
    free(segment_buffer);
    free(run.particle_files);
    free(run.contact_files);
    free(run.snapshot_times);
    /* A run that stops early keeps its partial series for rollcd resume. */
    if (run.series) fclose(run.series);
    rcdShearMeasurement_Destroy(&run.test.measurement);
    rcdFrameBuffer_Free(&run.frames);
    free(run.previous_x);
    free(run.displacement_x);
    rcdWorld_Destroy(world);
    return exit_code;
}

static void resume_usage(FILE *out) {
    fprintf(out,
            "usage: rollcd resume DIR [--strain G]\n"
            "  Continues the shear test of run folder DIR (written by rollcd shear) from its last\n"
            "  checkpoint, DIR/checkpoint.h5, with DIR/config.ini; the results equal those of an\n"
            "  uninterrupted run. Without a checkpoint the run starts again from the beginning.\n"
            "  --strain G: extends the run, finished or not, to the larger strain G: from its last\n"
            "  checkpoint before the steady window (DIR/checkpoint_transient.h5), with config.ini's\n"
            "  shear.strain set to G, ending as a run to G from the start would, bit for bit.\n");
}

/* rollcd resume DIR --strain G: config.ini rewritten with the new strain,
 * the transient checkpoint made the one to resume, the run unfinished. */
static int extend_run(const char *dir, rcdConfig *config, double strain, uint64_t *old_checksum) {
    char path[4200], transient[4200];
    snprintf(transient, sizeof transient, "%s/checkpoint_transient.h5", dir);
    if (!(strain > config->shear.strain)) {
        fprintf(stderr, "rollcd resume: --strain %g is not beyond the run's strain %g\n", strain, config->shear.strain);
        return 2;
    }
    if (access(transient, F_OK) != 0) {
        fprintf(stderr, "rollcd resume: %s has no checkpoint from before its steady window (checkpoint_transient.h5): "
                "run it again with --set shear.strain=%g\n", dir, strain);
        return 2;
    }
    rcdConfig extended = *config;
    extended.shear.strain = strain;
    char message[768] = "";
    if (rcdConfig_Validate(&extended, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd resume: --strain: %s\n", message);
        return 2;
    }
    snprintf(path, sizeof path, "%s/config.ini", dir);
    *old_checksum = rcdShearRun_FileChecksum(path);
    /* The transient checkpoint's bytes become checkpoint.h5. */
    FILE *in = fopen(transient, "rb");
    uint8_t *bytes = NULL;
    long size = -1;
    if (in && fseek(in, 0, SEEK_END) == 0 && (size = ftell(in)) > 0 && fseek(in, 0, SEEK_SET) == 0) {
        bytes = malloc((size_t)size);
        if (bytes && fread(bytes, 1, (size_t)size, in) != (size_t)size) size = -1;
    }
    if (in) fclose(in);
    snprintf(path, sizeof path, "%s/checkpoint.h5", dir);
    const int copied = bytes && size > 0 ? rcdFile_WriteAtomic(path, bytes, (size_t)size) : EIO;
    free(bytes);
    if (copied != 0) {
        fprintf(stderr, "rollcd resume: cannot copy %s to %s: %s\n", transient, path, strerror(copied));
        return 1;
    }
    /* Unfinished from here on: summary.json marks a finished run. */
    snprintf(path, sizeof path, "%s/summary.json", dir);
    if (remove(path) != 0 && errno != ENOENT) {
        fprintf(stderr, "rollcd resume: cannot remove %s: %s\n", path, strerror(errno));
        return 1;
    }
    rcdAtomicFile file;
    FILE *resolved = open_atomic(&file, dir, "config.ini");
    if (!resolved || commit_atomic(&file, rcdConfig_Print(&extended, resolved) == RCD_OK) != 0) {
        fprintf(stderr, "rollcd resume: cannot write %s/config.ini: %s\n", dir, strerror(errno));
        return 1;
    }
    *config = extended;
    printf("rollcd resume: extending %s to strain %g from its checkpoint before the steady window\n", dir, strain);
    return 0;
}

int rcdCommand_Resume(int argc, char **argv) {
    double strain = NAN;
    const char *dir = NULL;
    for (int a = 0; a < argc; a++) {
        if (strcmp(argv[a], "-h") == 0 || strcmp(argv[a], "--help") == 0) {
            resume_usage(stdout);
            return 0;
        }
        if (strcmp(argv[a], "--strain") == 0) {
            if (a + 1 >= argc) {
                fprintf(stderr, "rollcd resume: --strain needs a value\n");
                return 2;
            }
            if (!rcdCli_OptionNumber("resume", "--strain", argv[++a], false, &strain)) return 2;
        } else if (argv[a][0] == '-' || dir) {
            resume_usage(stderr);
            return 2;
        } else {
            dir = argv[a];
        }
    }
    if (!dir) {
        resume_usage(stderr);
        return 2;
    }
    const bool extend = !isnan(strain);
    char path[4200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    if (!extend && access(path, F_OK) == 0) {
        printf("rollcd resume: %s is finished (summary.json exists); nothing to do (--strain G extends it)\n", dir);
        return 0;
    }
    snprintf(path, sizeof path, "%s/config.ini", dir);
    rcdConfig config = rcdDefaultConfig();
    char message[768] = "";
    if (rcdConfig_LoadFile(&config, path, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd resume: %s\n", message);
        return 2;
    }
    if (rcdConfig_Validate(&config, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd resume: %s\n", message);
        return 2;
    }
    if (extend) {
        uint64_t old_checksum = 0;
        const int code = extend_run(dir, &config, strain, &old_checksum);
        if (code != 0) return code;
        return run_shear(&config, dir, (ShearStart){.resume = true, .extend_from_checksum = old_checksum});
    }
    snprintf(path, sizeof path, "%s/checkpoint.h5", dir);
    if (access(path, F_OK) != 0) {
        printf("rollcd resume: %s has no checkpoint yet; starting the run again\n", dir);
        /* The unfinished run's own files go; a study case's input and log
         * stay beside it. */
        char refusal[9000];
        const int prepared = rcdRunFolder_Prepare(dir, true, rcdRunFolder_StudyCaseFiles, refusal, sizeof refusal);
        if (prepared != 0) {
            fprintf(stderr, "rollcd resume: %s\n", refusal);
            return prepared;
        }
        return run_shear(&config, dir, (ShearStart){0});
    }
    return run_shear(&config, dir, (ShearStart){.resume = true});
}
