/* rollcd sweep: the parametric study over (mu_s, mu_r) (docs/STUDY.md). The
 * same case folders are filled by a local pool of processes, by MPI ranks
 * (sweep_mpi.c) or by a Slurm job array (--emit-slurm, --case, --collect),
 * so the three give the same table. */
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
#include "cli/study.h"

static void pause_briefly(void) {
    const struct timespec interval = {0, 100 * 1000 * 1000};
    nanosleep(&interval, NULL);
}

static int run_one_case(const rcdStudy *study, const char *self, const rcdStudyCase *c) {
    char message[RCD_STUDY_MESSAGE_CAPACITY * 2];
    rcdCaseRun run;
    rcdCaseOutcome outcome = rcdCase_Start(study, self, c, &run, message, sizeof message);
    if (outcome == RCD_CASE_OUTCOME_DONE) {
        printf("case %s: finished already; results in %s/%s/\n", c->name, study->cases_dir, c->name);
        return 0;
    }
    int forwarded_count = 0;
    while (outcome == RCD_CASE_OUTCOME_RUNNING) {
        const int signal_number = rcdSweep_ReceivedSignal();
        if (signal_number && forwarded_count < rcdSweep_SignalCount() && forwarded_count < 2)
            rcdCase_Signal(&run, forwarded_count++ == 0 ? signal_number : SIGKILL);
        outcome = rcdCase_Poll(study, self, &run, message, sizeof message);
        if (outcome == RCD_CASE_OUTCOME_RUNNING) pause_briefly();
    }
    const double seconds = rcdSweep_Now() - run.started;
    switch (outcome) {
    case RCD_CASE_OUTCOME_DONE:
        printf("case %s: done (%.1f s); results in %s/%s/\n", c->name, seconds, study->cases_dir, c->name);
        return 0;
    case RCD_CASE_OUTCOME_INTERRUPTED:
        fprintf(stderr, "rollcd sweep: case %s interrupted by signal %d\n", c->name, rcdSweep_ReceivedSignal());
        return 128 + rcdSweep_ReceivedSignal();
    default:
        fprintf(stderr, "rollcd sweep: case %s %s: %s (log: %s/%s/log.txt)\n", c->name,
                outcome == RCD_CASE_OUTCOME_BUSY ? "skipped" : "failed", message, study->cases_dir, c->name);
        return 1;
    }
}

/* A single-quoted bash word. */
static void shell_word(FILE *f, const char *text) {
    fputc('\'', f);
    for (const char *p = text; *p; p++) {
        if (*p == '\'') fputs("'\\''", f);
        else fputc(*p, f);
    }
    fputc('\'', f);
}

static bool plain_path(const char *text) {
    for (const char *p = text; *p; p++)
        if (*p == ' ' || *p == '\t' || *p == '\'' || *p == '"' || *p == '%' || *p == '\\' || *p == '$' ||
            (unsigned char)*p < 0x20)
            return false;
    return true;
}

static int emit_slurm(const rcdStudy *study, const char *self) {
    char study_path[4096], out_path[4096];
    if (!realpath(study->path, study_path) || !realpath(study->out_dir, out_path)) {
        fprintf(stderr, "rollcd sweep: cannot resolve the paths of %s and %s: %s\n", study->path, study->out_dir,
                strerror(errno));
        return 1;
    }
    char job_name[64];
    snprintf(job_name, sizeof job_name, "rollcd-%s", study->title);
    for (char *p = job_name; *p; p++)
        if (!((*p >= 'a' && *p <= 'z') || (*p >= 'A' && *p <= 'Z') || (*p >= '0' && *p <= '9') || *p == '-' ||
              *p == '_' || *p == '.'))
            *p = '_';
    char *text = NULL;
    size_t length = 0;
    FILE *f = open_memstream(&text, &length);
    if (!f) {
        fprintf(stderr, "rollcd sweep: out of memory\n");
        return 1;
    }
    fprintf(f, "#!/bin/bash\n");
    fprintf(f, "# rollcd sweep: the study '%s' as a Slurm job array, one case per task (%d cases).\n",
            study->title, study->plan.case_count);
    fprintf(f, "# Written by 'rollcd sweep --emit-slurm'. Submit it, then gather the table and the figures\n"
               "# once every task has ended:\n");
    fprintf(f, "#   jobid=$(sbatch --parsable %s/sweep.slurm)\n", out_path);
    fprintf(f, "#   sbatch --dependency=afterany:$jobid --wrap \"%s sweep %s -o %s --collect\"\n", self, study_path,
            out_path);
    fprintf(f, "# A task whose case is finished returns at once: resubmitting reruns only the rest, and an\n"
               "# interrupted case resumes from its checkpoint. Add --time, --partition, ... as the cluster needs.\n");
    fprintf(f, "#SBATCH --job-name=%s\n", job_name);
    fprintf(f, "#SBATCH --array=0-%d\n", study->plan.case_count - 1);
    fprintf(f, "#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n");
    if (plain_path(out_path)) fprintf(f, "#SBATCH --output=%s/slurm-%%A_%%a.out\n", out_path);
    fprintf(f, "set -euo pipefail\n");
    fprintf(f, "rollcd=");
    shell_word(f, self);
    fprintf(f, "\nstudy=");
    shell_word(f, study_path);
    fprintf(f, "\nout=");
    shell_word(f, out_path);
    /* In the runners' order (rcdStudyPlan.run_order): Slurm starts an
     * array's tasks by index, so a cluster fills a map coarse level first,
     * and a study of pairs in the order given, as a local run does. */
    fprintf(f, "\n# Case folders under $out/cases, by array index (the order the local runners start them).\n"
               "cases=(\n");
    for (int k = 0; k < study->plan.case_count; k++)
        fprintf(f, "  %s\n", study->plan.cases[study->plan.run_order[k]].name);
    fprintf(f, ")\n");
    fprintf(f, ": \"${SLURM_ARRAY_TASK_ID:?submit this script with sbatch: it is a job array}\"\n");
    fprintf(f, "exec \"$rollcd\" sweep \"$study\" -o \"$out\" --case \"${cases[$SLURM_ARRAY_TASK_ID]}\"\n");
    if (fclose(f) != 0) {
        free(text);
        fprintf(stderr, "rollcd sweep: out of memory\n");
        return 1;
    }
    char path[4200], message[RCD_STUDY_MESSAGE_CAPACITY * 2];
    snprintf(path, sizeof path, "%s/sweep.slurm", study->out_dir);
    const rcdStatus status = rcdSweep_WriteAtomic(path, text, length, message, sizeof message);
    free(text);
    if (status != RCD_OK) {
        fprintf(stderr, "rollcd sweep: %s\n", message);
        return 1;
    }
    chmod(path, 0755);
    printf("wrote %s: a job array of %d cases. Submit with\n  jobid=$(sbatch --parsable %s/sweep.slurm)\n"
           "and gather the results when it has ended with\n  sbatch --dependency=afterany:$jobid --wrap \"%s "
           "sweep %s -o %s --collect\"\n",
           path, study->plan.case_count, out_path, self, study_path, out_path);
    return 0;
}

/* --------------------------------------------------------------- command */

static void usage(FILE *out) {
    fprintf(out,
            "usage: rollcd sweep STUDY.ini [-o DIR] [-j N]     every case not finished yet, N at a time\n"
            "                                                  (default: the number of cores)\n"
            "       mpirun -n P rollcd sweep STUDY.ini [-o DIR]  the same over MPI ranks\n"
            "       rollcd sweep STUDY.ini [-o DIR] --emit-slurm  write DIR/sweep.slurm, a Slurm job array\n"
            "       rollcd sweep STUDY.ini [-o DIR] --case NAME|INDEX  run one case in its folder\n"
            "       rollcd sweep STUDY.ini [-o DIR] --collect     gather the finished cases\n"
            "  A study over (mu_s, mu_r): the base shear configuration plus a [study] section\n"
            "  (docs/STUDY.md). Writes DIR/cases/NAME/ (one shear run each), DIR/study.csv and\n"
            "  DIR/figures/. Default DIR: the study file's name without .ini. Finished cases are\n"
            "  never run again; run the same command again after an interruption.\n");
}

int rcdCommand_Sweep(int argc, char **argv) {
    const char *study_path = NULL, *out_dir = NULL, *case_name = NULL;
    bool emit = false, collect = false;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    int jobs = cores >= 1 && cores <= 4096 ? (int)cores : 1;
    const rcdCliOption options[] = {
        {"-o", "DIR", "the study's folder", RCD_OPTION_TEXT, &out_dir, 0, 0, false, NULL, 0},
        {"-j", "N", "cases at a time in the local pool", RCD_OPTION_INT, &jobs, 1, 4096, false, NULL, 0},
        {"--case", "NAME", "one case, in its folder", RCD_OPTION_TEXT, &case_name, 0, 0, false, NULL, 0},
        {"--emit-slurm", NULL, "DIR/sweep.slurm, a Slurm job array", RCD_OPTION_FLAG, &emit, 0, 0, false, NULL, 0},
        {"--collect", NULL, "the table and figures from the case folders", RCD_OPTION_FLAG, &collect, 0, 0, false,
         NULL, 0},
    };
    const char *files[2];
    int file_count = 0;
    const int parsed = rcdCli_ParseOptions("sweep", options, (int)(sizeof options / sizeof options[0]), argc, argv,
                                           files, 2, &file_count);
    if (parsed == 1) {
        usage(stdout);
        return 0;
    }
    if (parsed != 0) return 2;
    if (file_count > 1) {
        fprintf(stderr, "rollcd sweep: more than one study file ('%s', '%s')\n", files[0], files[1]);
        return 2;
    }
    study_path = file_count == 1 ? files[0] : NULL;
    if (!study_path) {
        usage(stderr);
        return 2;
    }
    if ((emit ? 1 : 0) + (collect ? 1 : 0) + (case_name ? 1 : 0) > 1) {
        fprintf(stderr, "rollcd sweep: --emit-slurm, --collect and --case are separate steps: give one\n");
        return 2;
    }
    const bool over_mpi = !emit && !collect && !case_name && rcdSweepMpi_Launched();
    char message[RCD_STUDY_MESSAGE_CAPACITY * 2];
    rcdStudy study;
    const rcdStatus loaded = rcdStudy_Load(&study, study_path, out_dir, message, sizeof message);
    if (loaded != RCD_OK) {
        /* Every MPI rank reads the study; one message is enough. */
        const char *rank = getenv("OMPI_COMM_WORLD_RANK");
        if (!over_mpi || !rank || strcmp(rank, "0") == 0) fprintf(stderr, "rollcd sweep: %s\n", message);
        return 2;
    }
    char self[4096];
    if (rcdSweep_FindSelf(self, sizeof self) != RCD_OK) {
        fprintf(stderr, "rollcd sweep: cannot find this program's own path (/proc/self/exe)\n");
        rcdStudy_Destroy(&study);
        return 1;
    }
    int exit_status = 0;
    const rcdStudyCase *one = NULL;
    if (case_name && !(one = rcdStudy_FindCase(&study, case_name))) {
        fprintf(stderr, "rollcd sweep: --case: no case '%s' in %s (%d cases: an index 0..%d or a folder name)\n",
                case_name, study_path, study.plan.case_count, study.plan.case_count - 1);
        exit_status = 2;
    } else if (over_mpi) {
        exit_status = rcdSweepMpi_Run(&study, self);
    } else if (collect) {
        struct stat info;
        if (stat(study.cases_dir, &info) != 0 || !S_ISDIR(info.st_mode)) {
            fprintf(stderr, "rollcd sweep: --collect: no folder %s: run the sweep (or its Slurm array) first\n",
                    study.cases_dir);
            exit_status = 2;
        } else {
            rcdSweepProgress progress;
            rcdSweepProgress_Init(&progress, &study);
            progress.tty = false;
            exit_status = rcdSweep_Finish(&study, &progress, 0);
        }
    } else {
        const rcdStatus prepared = rcdStudy_Prepare(&study, one ? one->index : -1, message, sizeof message);
        if (prepared != RCD_OK) {
            fprintf(stderr, "rollcd sweep: %s\n", message);
            /* A changed study or an output folder that cannot be made: bad
             * input, like the shear command's. */
            exit_status = prepared == RCD_ERR_OUT_OF_MEMORY ? 1 : 2;
        } else if (emit) {
            exit_status = emit_slurm(&study, self);
        } else {
            rcdSweep_CatchSignals();
            exit_status = one ? run_one_case(&study, self, one) : rcdSweep_RunPool(&study, self, (int)jobs);
        }
    }
    rcdStudy_Destroy(&study);
    return exit_status;
}
