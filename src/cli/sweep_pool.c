/* The local pool of a sweep: up to -j case processes at a time on this
 * machine (also each MPI rank's own runner, sweep_mpi.c). */
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "cli/study.h"

static void pause_briefly(void) {
    const struct timespec interval = {0, 100 * 1000 * 1000};
    nanosleep(&interval, NULL);
}

int rcdSweep_RunPool(const rcdStudy *study, const char *self, int jobs) {
    rcdSweepProgress progress;
    rcdSweepProgress_Init(&progress, study);
    rcdCaseRun *runs = calloc((size_t)jobs, sizeof *runs);
    bool *busy = calloc((size_t)jobs, sizeof *busy);
    if (!runs || !busy) {
        free(runs);
        free(busy);
        fprintf(stderr, "rollcd sweep: out of memory\n");
        return 1;
    }
    char message[RCD_STUDY_MESSAGE_CAPACITY * 2];
    /* The table lists every case from the start, pending ones included. */
    if (rcdStudy_WriteTable(study, NULL, message, sizeof message) != RCD_OK)
        fprintf(stderr, "rollcd sweep: %s\n", message);
    int next = 0, active = 0, forwarded_count = 0;
    for (;;) {
        const int signal_number = rcdSweep_ReceivedSignal();
        if (signal_number && forwarded_count < rcdSweep_SignalCount() && forwarded_count < 2) {
            /* A second signal means: now. */
            for (int j = 0; j < jobs; j++)
                if (busy[j]) rcdCase_Signal(&runs[j], forwarded_count == 0 ? signal_number : SIGKILL);
            forwarded_count++;
        }
        bool changed = false;
        while (!signal_number && active < jobs && next < study->plan.case_count) {
            const rcdStudyCase *c = &study->plan.cases[study->plan.run_order[next++]];
            if (rcdStudy_CaseState(study, c, NULL, 0) == RCD_CASE_DONE) continue;
            int slot = 0;
            while (busy[slot]) slot++;
            const rcdCaseOutcome outcome = rcdCase_Start(study, self, c, &runs[slot], message, sizeof message);
            rcdSweepProgress_Report(&progress, c, outcome, false, 0.0, message);
            if (outcome == RCD_CASE_OUTCOME_RUNNING) {
                busy[slot] = true;
                active++;
            } else {
                changed = true;
            }
        }
        if (active == 0 && (signal_number || next >= study->plan.case_count)) break;
        for (int j = 0; j < jobs; j++) {
            if (!busy[j]) continue;
            const rcdCaseOutcome outcome = rcdCase_Poll(study, self, &runs[j], message, sizeof message);
            if (outcome == RCD_CASE_OUTCOME_RUNNING) continue;
            rcdSweepProgress_Report(&progress, runs[j].c, outcome, true, rcdSweep_Now() - runs[j].started,
                                    message);
            busy[j] = false;
            active--;
            changed = true;
        }
        if (changed && rcdStudy_WriteTable(study, NULL, message, sizeof message) != RCD_OK)
            fprintf(stderr, "rollcd sweep: %s\n", message);
        rcdSweepProgress_Draw(&progress, false);
        if (!changed) pause_briefly();
    }
    free(runs);
    free(busy);
    return rcdSweep_Finish(study, &progress, rcdSweep_ReceivedSignal());
}

/* ------------------------------------------------------ one case, Slurm */

