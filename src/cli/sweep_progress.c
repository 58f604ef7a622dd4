/* What a running sweep, local pool or MPI ranks (sweep.c, sweep_mpi.c),
 * shares: the signals that stop it, the progress line and the closing
 * account (the table, the figures, the failed cases). */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli/study.h"

static volatile sig_atomic_t received_signal = 0;
static volatile sig_atomic_t received_count = 0;

static void on_signal(int signal_number) {
    received_signal = signal_number;
    received_count++;
}

void rcdSweep_CatchSignals(void) {
    struct sigaction action;
    memset(&action, 0, sizeof action);
    action.sa_handler = on_signal;
    sigemptyset(&action.sa_mask);
    /* No SA_RESTART: the waits in the loops return early and see the flag. */
    action.sa_flags = 0;
    sigaction(SIGINT, &action, NULL);
    sigaction(SIGTERM, &action, NULL);
}

int rcdSweep_ReceivedSignal(void) { return received_signal; }

int rcdSweep_SignalCount(void) { return received_count; }

static void format_duration(double seconds, char *text, size_t capacity) {
    if (!isfinite(seconds) || seconds < 0) {
        snprintf(text, capacity, "?");
        return;
    }
    const long s = lround(seconds);
    if (s >= 3600) snprintf(text, capacity, "%ld:%02ld:%02ld", s / 3600, s / 60 % 60, s % 60);
    else snprintf(text, capacity, "%ld:%02ld", s / 60, s % 60);
}

/* ------------------------------------------------------------ progress */

void rcdSweepProgress_Init(rcdSweepProgress *progress, const rcdStudy *study) {
    memset(progress, 0, sizeof *progress);
    progress->study = study;
    for (int k = 0; k < study->plan.case_count; k++)
        if (rcdStudy_CaseState(study, &study->plan.cases[k], NULL, 0) == RCD_CASE_DONE) progress->done++;
    progress->pending = study->plan.case_count - progress->done;
    progress->started = rcdSweep_Now();
    progress->tty = isatty(fileno(stderr));
}

static void clear_line(rcdSweepProgress *progress) {
    if (!progress->line_shown) return;
    fprintf(stderr, "\r\033[K");
    fflush(stderr);
    progress->line_shown = false;
}

static void progress_text(const rcdSweepProgress *progress, double now, char *text, size_t capacity) {
    const double elapsed = now - progress->started;
    char elapsed_text[32], left_text[48] = "time left unknown";
    format_duration(elapsed, elapsed_text, sizeof elapsed_text);
    if (progress->finished_here > 0) {
        char t[32];
        const int left = progress->pending + progress->running;
        format_duration(elapsed / progress->finished_here * left, t, sizeof t);
        snprintf(left_text, sizeof left_text, "about %s left", t);
    }
    snprintf(text, capacity, "sweep: %d/%d done, %d running, %d failed, %s elapsed, %s", progress->done,
             progress->study->plan.case_count, progress->running, progress->failed, elapsed_text, left_text);
}

void rcdSweepProgress_Draw(rcdSweepProgress *progress, bool force) {
    if (!progress->tty) return;
    const double now = rcdSweep_Now();
    if (!force && now - progress->drawn < 1.0) return;
    progress->drawn = now;
    char text[256];
    progress_text(progress, now, text, sizeof text);
    fprintf(stderr, "\r\033[K%s", text);
    fflush(stderr);
    progress->line_shown = true;
}

void rcdSweepProgress_Report(rcdSweepProgress *progress, const rcdStudyCase *c, rcdCaseOutcome outcome,
                             bool was_running, double seconds, const char *message) {
    if (outcome == RCD_CASE_OUTCOME_RUNNING) {
        progress->running++;
        progress->pending--;
        rcdSweepProgress_Draw(progress, true);
        return;
    }
    if (was_running) progress->running--;
    else progress->pending--;
    clear_line(progress);
    const int total = progress->study->plan.case_count;
    switch (outcome) {
    case RCD_CASE_OUTCOME_DONE:
        progress->done++;
        if (was_running) {
            progress->finished_here++;
            printf("[%d/%d] %s done in %.1f s\n", progress->done, total, c->name, seconds);
        } else {
            printf("[%d/%d] %s was finished elsewhere\n", progress->done, total, c->name);
        }
        break;
    case RCD_CASE_OUTCOME_FAILED:
        progress->failed++;
        printf("[%d/%d] %s FAILED after %.1f s: %s\n", progress->done, total, c->name, seconds, message);
        break;
    case RCD_CASE_OUTCOME_BUSY:
        progress->failed++;
        printf("[%d/%d] %s skipped: %s\n", progress->done, total, c->name, message);
        break;
    case RCD_CASE_OUTCOME_INTERRUPTED:
        progress->pending++;
        printf("[%d/%d] %s interrupted after %.1f s (it runs again next time)\n", progress->done, total, c->name,
               seconds);
        break;
    case RCD_CASE_OUTCOME_RUNNING: break;
    }
    /* Off a terminal (a batch job's log, nohup) the progress line is a
     * line of its own after each case, so the log shows the time left. */
    if (!progress->tty) {
        char text[256];
        progress_text(progress, rcdSweep_Now(), text, sizeof text);
        printf("%s\n", text);
    }
    fflush(stdout);
    rcdSweepProgress_Draw(progress, true);
}

int rcdSweep_Finish(const rcdStudy *study, rcdSweepProgress *progress, int signal_number) {
    clear_line(progress);
    char message[RCD_STUDY_MESSAGE_CAPACITY * 2];
    int counts[3] = {0, 0, 0};
    int status = 0;
    if (rcdStudy_WriteTable(study, counts, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd sweep: %s\n", message);
        status = 1;
    }
    int listed = 0;
    for (int k = 0; k < study->plan.case_count && listed < 20; k++) {
        char error[RCD_STUDY_MESSAGE_CAPACITY];
        if (rcdStudy_CaseState(study, &study->plan.cases[k], error, sizeof error) != RCD_CASE_FAILED) continue;
        printf("failed: %s: %s (log: %s/%s/log.txt)\n", study->plan.cases[k].name, error, study->cases_dir,
               study->plan.cases[k].name);
        listed++;
    }
    int figures = 0;
    char figure_note[64] = "";
    if (signal_number == 0 && counts[0] > 0) {
        if (rcdStudy_WriteFigures(study, &figures, message, sizeof message) != RCD_OK) {
            fprintf(stderr, "rollcd sweep: figures: %s\n", message);
            status = 1;
        }
        snprintf(figure_note, sizeof figure_note, ", %d figures in %s/figures/", figures, study->out_dir);
    }
    printf("sweep %s: %d cases: %d done, %d failed, %d not run; table %s/study.csv%s\n", study->title,
           study->plan.case_count, counts[0], counts[1], counts[2], study->out_dir, figure_note);
    fflush(stdout);
    if (signal_number != 0) {
        fprintf(stderr, "rollcd sweep: interrupted by signal %d; run the same command again to go on\n",
                signal_number);
        return 128 + signal_number;
    }
    if (counts[1] + counts[2] > 0) return 1;
    return status;
}

