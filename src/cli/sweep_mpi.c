/* rollcd sweep over MPI ranks: rank 0 coordinates, handing out one case at
 * a time to whichever worker asks next, so that long cases never hold up
 * the short ones; every worker runs its case as a child process, exactly
 * as the local pool does, in the shared study folder. MPI is touched only
 * when a launcher started this process (rcdSweepMpi_Launched), so plain
 * `rollcd sweep` and `rollcd shear` never initialize it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/study.h"

bool rcdSweepMpi_Launched(void) {
    /* Open MPI's mpirun, and Slurm's srun with PMI-2 or PMIx. */
    return getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMI_SIZE") || getenv("PMIX_RANK");
}

#ifndef ROLLCD_HAVE_MPI

int rcdSweepMpi_Run(const rcdStudy *study, const char *self) {
    (void)study;
    (void)self;
    fprintf(stderr, "rollcd sweep: started by an MPI launcher, but this rollcd was built without MPI "
                    "(install libopenmpi-dev and rebuild); run 'rollcd sweep -j N' instead\n");
    return 2;
}

#else

#include <signal.h>
#include <time.h>

#include <mpi.h>

enum { TAG_REPORT = 1, TAG_WORK = 2, TAG_STOP = 3 };

/* What a worker says when it asks for work: the end of its last case. */
typedef struct WorkerReport {
    int index; /* -1: none yet */
    int outcome;
    double seconds;
    char message[RCD_STUDY_MESSAGE_CAPACITY];
} WorkerReport;

static void nap(long milliseconds) {
    const struct timespec interval = {0, milliseconds * 1000 * 1000};
    nanosleep(&interval, NULL);
}

static int coordinate(const rcdStudy *study, int size) {
    char message[RCD_STUDY_MESSAGE_CAPACITY * 2];
    bool stopping = false;
    int exit_status = 0;
    if (rcdStudy_Prepare(study, -1, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd sweep: %s\n", message);
        stopping = true;
        exit_status = 2;
    }
    rcdSweepProgress progress;
    rcdSweepProgress_Init(&progress, study);
    if (!stopping && rcdStudy_WriteTable(study, NULL, message, sizeof message) != RCD_OK)
        fprintf(stderr, "rollcd sweep: %s\n", message);
    int *assigned = malloc((size_t)size * sizeof *assigned);
    if (!assigned) {
        fprintf(stderr, "rollcd sweep: out of memory\n");
        MPI_Abort(MPI_COMM_WORLD, 1);
        return 1;
    }
    for (int r = 0; r < size; r++) assigned[r] = -1;
    int next = 0, alive = size - 1;
    bool stop_sent = false;
    while (alive > 0) {
        if (rcdSweep_ReceivedSignal() && !stop_sent) {
            /* mpirun passes a Ctrl-C on to every rank, but a signal sent to
             * this rank alone must reach the workers' cases too. */
            stopping = stop_sent = true;
            int stop = 1;
            for (int r = 1; r < size; r++)
                if (assigned[r] >= 0) MPI_Send(&stop, 1, MPI_INT, r, TAG_STOP, MPI_COMM_WORLD);
        }
        int arrived = 0;
        MPI_Status status;
        /* Probe and nap rather than a blocking receive, which in Open MPI
         * spins on a core the cases need. */
        MPI_Iprobe(MPI_ANY_SOURCE, TAG_REPORT, MPI_COMM_WORLD, &arrived, &status);
        if (!arrived) {
            rcdSweepProgress_Draw(&progress, false);
            nap(20);
            continue;
        }
        WorkerReport report;
        MPI_Recv(&report, (int)sizeof report, MPI_BYTE, status.MPI_SOURCE, TAG_REPORT, MPI_COMM_WORLD, &status);
        const int worker = status.MPI_SOURCE;
        if (report.index >= 0 && report.index < study->plan.case_count) {
            report.message[sizeof report.message - 1] = '\0';
            rcdSweepProgress_Report(&progress, &study->plan.cases[report.index], (rcdCaseOutcome)report.outcome, true,
                                    report.seconds, report.message);
            if (rcdStudy_WriteTable(study, NULL, message, sizeof message) != RCD_OK)
                fprintf(stderr, "rollcd sweep: %s\n", message);
        }
        assigned[worker] = -1;
        int give = -1;
        while (!stopping && next < study->plan.case_count) {
            const rcdStudyCase *c = &study->plan.cases[study->plan.run_order[next++]];
            if (rcdStudy_CaseState(study, c, NULL, 0) == RCD_CASE_DONE) continue;
            give = c->index;
            break;
        }
        MPI_Send(&give, 1, MPI_INT, worker, TAG_WORK, MPI_COMM_WORLD);
        if (give < 0) {
            alive--;
        } else {
            assigned[worker] = give;
            rcdSweepProgress_Report(&progress, &study->plan.cases[give], RCD_CASE_OUTCOME_RUNNING, false, 0.0, "");
        }
    }
    free(assigned);
    if (exit_status != 0) return exit_status;
    return rcdSweep_Finish(study, &progress, rcdSweep_ReceivedSignal());
}

static void work(const rcdStudy *study, const char *self) {
    WorkerReport report;
    memset(&report, 0, sizeof report);
    report.index = -1;
    bool stop_received = false;
    for (;;) {
        MPI_Send(&report, (int)sizeof report, MPI_BYTE, 0, TAG_REPORT, MPI_COMM_WORLD);
        int index = -1;
        MPI_Recv(&index, 1, MPI_INT, 0, TAG_WORK, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (index < 0 || index >= study->plan.case_count) break;
        const rcdStudyCase *c = &study->plan.cases[index];
        rcdCaseRun run;
        memset(&report, 0, sizeof report);
        report.index = index;
        rcdCaseOutcome outcome = rcdCase_Start(study, self, c, &run, report.message, sizeof report.message);
        int forwarded = 0;
        while (outcome == RCD_CASE_OUTCOME_RUNNING) {
            if (!stop_received) {
                int arrived = 0;
                MPI_Iprobe(0, TAG_STOP, MPI_COMM_WORLD, &arrived, MPI_STATUS_IGNORE);
                if (arrived) {
                    int stop;
                    MPI_Recv(&stop, 1, MPI_INT, 0, TAG_STOP, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
                    stop_received = true;
                }
            }
            const int wanted = rcdSweep_SignalCount() + (stop_received ? 1 : 0);
            if (forwarded < wanted && forwarded < 2) {
                const int own = rcdSweep_ReceivedSignal();
                rcdCase_Signal(&run, forwarded == 0 ? (own ? own : SIGTERM) : SIGKILL);
                forwarded++;
            }
            outcome = rcdCase_Poll(study, self, &run, report.message, sizeof report.message);
            if (outcome == RCD_CASE_OUTCOME_RUNNING) nap(100);
        }
        report.outcome = (int)outcome;
        report.seconds = rcdSweep_Now() - run.started;
    }
    /* A stop that crossed the last report is still waiting: take it. */
    int arrived = 0;
    MPI_Iprobe(0, TAG_STOP, MPI_COMM_WORLD, &arrived, MPI_STATUS_IGNORE);
    if (arrived) {
        int stop;
        MPI_Recv(&stop, 1, MPI_INT, 0, TAG_STOP, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
}

int rcdSweepMpi_Run(const rcdStudy *study, const char *self) {
    /* The cases are started with posix_spawn (no copy of the registered
     * memory), so Open MPI's fork warning does not apply. */
    setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0);
    if (MPI_Init(NULL, NULL) != MPI_SUCCESS) {
        fprintf(stderr, "rollcd sweep: MPI_Init failed\n");
        return 1;
    }
    int rank = 0, size = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &size);
    rcdSweep_CatchSignals();
    int exit_status = 0;
    if (size == 1) {
        char message[RCD_STUDY_MESSAGE_CAPACITY * 2];
        if (rcdStudy_Prepare(study, -1, message, sizeof message) != RCD_OK) {
            fprintf(stderr, "rollcd sweep: %s\n", message);
            exit_status = 2;
        } else {
            exit_status = rcdSweep_RunPool(study, self, 1);
        }
    } else if (rank == 0) {
        printf("sweep %s: %d cases over %d MPI workers\n", study->title, study->plan.case_count, size - 1);
        fflush(stdout);
        exit_status = coordinate(study, size);
    } else {
        work(study, self);
    }
    MPI_Finalize();
    return exit_status;
}

#endif
