/* The parametric study of rollcd sweep (docs/STUDY.md): the study file, its
 * grid of cases over (mu_s, mu_r) and replicas, each case's run folder, and
 * the table and figures gathered from the finished cases.
 *
 * Every case is one `rollcd shear` run in a child process, in its own folder
 * STUDY_OUT/cases/NAME/. A case is finished exactly when NAME/summary.json
 * exists: the shear command commits it atomically, so a killed case never
 * looks finished, and a finished case is never run again. */
#ifndef ROLLCD_CLI_STUDY_H
#define ROLLCD_CLI_STUDY_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>

#include "rollcd/config.h"
#include "rollcd/study.h"

enum { RCD_STUDY_MESSAGE_CAPACITY = 512 };

typedef struct rcdStudy {
    char *path;        /* the study file as given */
    char *title;       /* [study] name, or the file's base name */
    char *out_dir;     /* -o, or the file's base name without .ini */
    char *cases_dir;   /* out_dir/cases */
    rcdConfig base;    /* every section but [study], resolved */
    double figure_mu_s, figure_mu_r; /* the cuts of the partial-coefficient figure */
    /* The axes, replicas, cases and the order the local pool and the MPI
     * coordinator start them (coarse grids first: a study stopped part-way
     * has covered the whole (mu_s, mu_r) range at a coarser step). */
    rcdStudyPlan plan;
} rcdStudy;

/* Reads and checks the whole study: the [study] section, the base shear
 * configuration and every case's configuration. Nothing is written. On bad
 * input: RCD_ERR_INVALID_ARGUMENT and a one-line message naming the file,
 * line and key. out_dir NULL: the default. */
rcdStatus rcdStudy_Load(rcdStudy *study, const char *path, const char *out_dir, char *message, size_t capacity);
void rcdStudy_Destroy(rcdStudy *study);

/* The case with this folder name or decimal index, or NULL. */
const rcdStudyCase *rcdStudy_FindCase(const rcdStudy *study, const char *name_or_index);

/* Creates STUDY_OUT/cases/NAME/ for every case and writes its case.ini (the
 * base configuration with the case's mu_s, mu_r and seed: a complete shear
 * configuration). A case that has results and a different configuration
 * (the study file was changed under it) is refused: RCD_ERR_INVALID_ARGUMENT.
 * case_index < 0: every case. */
rcdStatus rcdStudy_Prepare(const rcdStudy *study, int case_index, char *message, size_t capacity);

/* "CASES_DIR/NAME/FILE" into path. */
void rcdStudy_CasePath(const rcdStudy *study, const rcdStudyCase *c, const char *file, char *path, size_t capacity);

typedef enum rcdCaseState {
    RCD_CASE_PENDING,  /* not run, or interrupted (killed with its sweep) */
    RCD_CASE_DONE,     /* summary.json exists */
    RCD_CASE_FAILED,   /* error.txt exists: the last attempt failed */
} rcdCaseState;

/* What the case folder says; message: the failure, for RCD_CASE_FAILED. */
rcdCaseState rcdStudy_CaseState(const rcdStudy *study, const rcdStudyCase *c, char *message, size_t capacity);

/* ------------------------------------------------------------- one case */

typedef enum rcdCaseOutcome {
    RCD_CASE_OUTCOME_RUNNING,  /* still (or again) running: keep waiting */
    RCD_CASE_OUTCOME_DONE,
    RCD_CASE_OUTCOME_FAILED,
    RCD_CASE_OUTCOME_BUSY,     /* another process holds the case */
    RCD_CASE_OUTCOME_INTERRUPTED, /* stopped by the sweep's own signal: still pending */
} rcdCaseOutcome;

typedef struct rcdCaseRun {
    const rcdStudyCase *c;
    pid_t pid;          /* the child, 0 when none */
    int lock_fd;        /* flock on NAME/.lock while it runs */
    off_t log_offset;   /* where this attempt's part of log.txt begins */
    bool resuming;      /* the child is `rollcd resume`, not `shear` */
    double started;     /* monotonic seconds */
    bool interrupted;   /* rcdCase_Signal was called */
} rcdCaseRun;

/* The path of this executable (/proc/self/exe), read once at start so that a
 * rebuilt binary does not change what the running cases were started with. */
rcdStatus rcdSweep_FindSelf(char *path, size_t capacity);

/* Starts the case's child: `rollcd resume NAME` when NAME/checkpoint.h5
 * exists, else `rollcd shear NAME/case.ini -o NAME`, its output appended to
 * NAME/log.txt. Returns RCD_CASE_OUTCOME_RUNNING, _DONE (already finished,
 * nothing started), _BUSY, or _FAILED with message (it could not start; the
 * failure is recorded in NAME/error.txt). */
rcdCaseOutcome rcdCase_Start(const rcdStudy *study, const char *self, const rcdStudyCase *c, rcdCaseRun *run,
                             char *message, size_t capacity);

/* After waitpid reported the child with wait_status: DONE, FAILED (message:
 * the child's error line or its signal, also written to NAME/error.txt), or
 * RUNNING when a refused resume was replaced by a fresh shear run. */
rcdCaseOutcome rcdCase_Reap(const rcdStudy *study, const char *self, rcdCaseRun *run, int wait_status,
                            char *message, size_t capacity);

/* Polls the child: waitpid without blocking, then rcdCase_Reap. */
rcdCaseOutcome rcdCase_Poll(const rcdStudy *study, const char *self, rcdCaseRun *run, char *message,
                            size_t capacity);

/* Passes the user's signal on to a running child; its end is then
 * RCD_CASE_OUTCOME_INTERRUPTED, not a failure. */
void rcdCase_Signal(rcdCaseRun *run, int signal_number);

/* ----------------------------------------------------- the sweep itself */

/* Counts and the progress line (on a terminal only), shared by the local
 * pool and the MPI coordinator. */
typedef struct rcdSweepProgress {
    const rcdStudy *study;
    int done, failed, running, pending;
    int finished_here;  /* cases this sweep ran to the end (for the time left) */
    double started, drawn;
    bool tty, line_shown;
} rcdSweepProgress;

/* Counts what the case folders say. */
void rcdSweepProgress_Init(rcdSweepProgress *progress, const rcdStudy *study);
/* A case started (outcome RUNNING) or ended: a line on stdout, the counts. */
void rcdSweepProgress_Report(rcdSweepProgress *progress, const rcdStudyCase *c, rcdCaseOutcome outcome,
                             bool was_running, double seconds, const char *message);
/* Redraws the progress line at most once a second (force: now). */
void rcdSweepProgress_Draw(rcdSweepProgress *progress, bool force);

/* SIGINT and SIGTERM set a flag instead of killing the sweep, so that it
 * can stop its cases and leave a correct table. */
void rcdSweep_CatchSignals(void);
/* The signal received last, 0 when none, and how many were received: a
 * second one stops the cases at once (SIGKILL). */
int rcdSweep_ReceivedSignal(void);
int rcdSweep_SignalCount(void);

/* The end of a sweep: the table, the figures (unless interrupted), the
 * closing line; returns the exit status (0, 1 when any case failed or is
 * left, 128 + the signal when interrupted). */
int rcdSweep_Finish(const rcdStudy *study, rcdSweepProgress *progress, int signal_number);

/* The local pool: up to jobs cases at once. Returns the exit status. */
int rcdSweep_RunPool(const rcdStudy *study, const char *self, int jobs);

/* --------------------------------------------------------------- results */

/* Rewrites STUDY_OUT/study.csv from the case folders, atomically. counts
 * (may be NULL): done, failed, pending. */
rcdStatus rcdStudy_WriteTable(const rcdStudy *study, int counts[3], char *message, size_t capacity);

/* The study figures (study_figures.h) into STUDY_OUT/figures/, from the
 * finished cases, replicas averaged. figure_count: figures drawn. */
rcdStatus rcdStudy_WriteFigures(const rcdStudy *study, int *figure_count, char *message, size_t capacity);

/* ------------------------------------------------------------ utilities */

double rcdSweep_Now(void);
/* snprintf into a message buffer (NULL or 0: nothing); control characters
 * become spaces, so that the message stays one line. */
void rcdSweep_Say(char *message, size_t capacity, const char *format, ...) __attribute__((format(printf, 3, 4)));
/* mkdir -p */
int rcdCli_MakeDirectories(const char *path);
/* Temporary file beside path, fsync, rename: a reader sees the old file or
 * the new one, never a part. */
rcdStatus rcdSweep_WriteAtomic(const char *path, const char *data, size_t length, char *message,
                               size_t capacity);
/* The whole file, NUL-terminated, or NULL (errno set). */
char *rcdSweep_ReadFile(const char *path, size_t *length);

/* ------------------------------------------------------------------ MPI */

/* True when this process was started by an MPI launcher (mpirun, srun with
 * PMI): only then is MPI initialized. */
bool rcdSweepMpi_Launched(void);
/* The study over MPI ranks: rank 0 coordinates and hands out cases one at a
 * time; the others run them. Returns the exit status. Without MPI support
 * built in: a message and status 2. */
int rcdSweepMpi_Run(const rcdStudy *study, const char *self);

#endif
