/* One case of a study as a child process: `rollcd shear` (or `rollcd resume`
 * after an interruption) in the case's folder. A crashing or killed case
 * takes only itself down; its error is kept in the folder for the table. */
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/run_folder.h"
#include "cli/study.h"

extern char **environ;

rcdStatus rcdSweep_FindSelf(char *path, size_t capacity) {
    const ssize_t length = readlink("/proc/self/exe", path, capacity - 1);
    if (length <= 0 || (size_t)length >= capacity - 1) return RCD_ERR_STATE;
    path[length] = '\0';
    return RCD_OK;
}

static bool exists(const char *path) {
    struct stat info;
    return stat(path, &info) == 0;
}

static void record_failure(const rcdStudy *study, const rcdStudyCase *c, const char *text) {
    char path[4096];
    rcdStudy_CasePath(study, c, "error.txt", path, sizeof path);
    char line[RCD_STUDY_MESSAGE_CAPACITY + 2];
    const int length = snprintf(line, sizeof line, "%s\n", text);
    rcdSweep_WriteAtomic(path, line, (size_t)length, NULL, 0);
}

static void release(rcdCaseRun *run) {
    if (run->lock_fd >= 0) close(run->lock_fd);
    run->lock_fd = -1;
    run->pid = 0;
}

static void log_line(int fd, const char *format, const char *a, const char *b) {
    char line[1024];
    time_t now = time(NULL);
    struct tm local;
    char when[32] = "";
    if (localtime_r(&now, &local)) strftime(when, sizeof when, "%Y-%m-%d %H:%M:%S", &local);
    char host[64] = "";
    gethostname(host, sizeof host);
    host[sizeof host - 1] = '\0';
    int length = snprintf(line, sizeof line, "== rollcd sweep %s: ", when);
    length += snprintf(line + length, sizeof line - (size_t)length, format, a, b);
    length += snprintf(line + length, sizeof line - (size_t)length, " (host %s, sweep pid %ld, rollcd %s) ==\n",
                       host, (long)getpid(), rcdCli_Version());
    if (length > (int)sizeof line - 1) length = (int)sizeof line - 1;
    ssize_t ignored = write(fd, line, (size_t)length);
    (void)ignored;
}

/* The child: the sweep's own binary, its output appended to log.txt. */
static rcdCaseOutcome spawn(const rcdStudy *study, const char *self, rcdCaseRun *run, bool resume, char *message,
                            size_t capacity) {
    const rcdStudyCase *c = run->c;
    char dir[4096], config[4200], log_path[4200];
    rcdStudy_CasePath(study, c, NULL, dir, sizeof dir);
    rcdStudy_CasePath(study, c, "case.ini", config, sizeof config);
    rcdStudy_CasePath(study, c, "log.txt", log_path, sizeof log_path);
    if (!resume) {
        /* A case stopped before its first checkpoint starts again: its old
         * run's files go first; the sweep's own (the case's input, log,
         * last error and lock) stay. */
        if (rcdRunFolder_Prepare(dir, true, rcdRunFolder_StudyCaseFiles, message, capacity) != 0) return RCD_CASE_OUTCOME_FAILED;
    }
    const int log_fd = open(log_path, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0666);
    if (log_fd < 0) {
        rcdSweep_Say(message, capacity, "cannot open %s: %s", log_path, strerror(errno));
        return RCD_CASE_OUTCOME_FAILED;
    }
    log_line(log_fd, resume ? "%s %s from its checkpoint" : "%s %s from the start", resume ? "resume" : "shear",
             c->name);
    run->log_offset = lseek(log_fd, 0, SEEK_END);
    char *resume_argv[] = {(char *)self, "resume", dir, NULL};
    char *shear_argv[] = {(char *)self, "shear", config, "-o", dir, NULL};
    posix_spawn_file_actions_t actions;
    posix_spawnattr_t attributes;
    posix_spawn_file_actions_init(&actions);
    posix_spawnattr_init(&attributes);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&actions, log_fd, STDOUT_FILENO);
    posix_spawn_file_actions_adddup2(&actions, log_fd, STDERR_FILENO);
    /* The sweep catches SIGINT and SIGTERM; the case must die of them. */
    sigset_t defaults, empty;
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    sigaddset(&defaults, SIGPIPE);
    sigemptyset(&empty);
    posix_spawnattr_setsigdefault(&attributes, &defaults);
    posix_spawnattr_setsigmask(&attributes, &empty);
    posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGDEF | POSIX_SPAWN_SETSIGMASK);
    pid_t pid = 0;
    const int error = posix_spawn(&pid, self, &actions, &attributes, resume ? resume_argv : shear_argv, environ);
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attributes);
    close(log_fd);
    if (error != 0) {
        rcdSweep_Say(message, capacity, "cannot start %s: %s", self, strerror(error));
        return RCD_CASE_OUTCOME_FAILED;
    }
    run->pid = pid;
    run->resuming = resume;
    return RCD_CASE_OUTCOME_RUNNING;
}

rcdCaseOutcome rcdCase_Start(const rcdStudy *study, const char *self, const rcdStudyCase *c, rcdCaseRun *run,
                             char *message, size_t capacity) {
    memset(run, 0, sizeof *run);
    run->c = c;
    run->lock_fd = -1;
    run->started = rcdSweep_Now();
    message[0] = '\0';
    char path[4200];
    /* The lock keeps two sweeps (or a sweep and a Slurm task) out of one
     * case; it lives as long as this process holds the descriptor. */
    rcdStudy_CasePath(study, c, ".lock", path, sizeof path);
    run->lock_fd = open(path, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (run->lock_fd < 0) {
        rcdSweep_Say(message, capacity, "cannot open %s: %s", path, strerror(errno));
        record_failure(study, c, message);
        return RCD_CASE_OUTCOME_FAILED;
    }
    if (flock(run->lock_fd, LOCK_EX | LOCK_NB) != 0) {
        const int error = errno;
        if (error == EWOULDBLOCK) {
            release(run);
            rcdSweep_Say(message, capacity, "another rollcd process is running this case");
            return RCD_CASE_OUTCOME_BUSY;
        }
        /* A shared file system without locks (some cluster mounts): the
         * coordinator's hand-out alone keeps cases apart, so go on. */
        if (error != ENOLCK && error != EOPNOTSUPP && error != ENOSYS && error != EINVAL) {
            release(run);
            rcdSweep_Say(message, capacity, "cannot lock %s: %s", path, strerror(error));
            record_failure(study, c, message);
            return RCD_CASE_OUTCOME_FAILED;
        }
    }
    rcdStudy_CasePath(study, c, "summary.json", path, sizeof path);
    if (exists(path)) {
        release(run);
        return RCD_CASE_OUTCOME_DONE;
    }
    rcdStudy_CasePath(study, c, "error.txt", path, sizeof path);
    unlink(path);
    rcdStudy_CasePath(study, c, "checkpoint.h5", path, sizeof path);
    const rcdCaseOutcome outcome = spawn(study, self, run, exists(path), message, capacity);
    if (outcome == RCD_CASE_OUTCOME_FAILED) {
        record_failure(study, c, message);
        release(run);
    }
    return outcome;
}

/* The child's own account of its failure: its last "rollcd ..." line (the
 * commands' one-line errors), else its last line. */
static void error_line(const rcdStudy *study, const rcdCaseRun *run, char *line, size_t capacity) {
    line[0] = '\0';
    char path[4200];
    rcdStudy_CasePath(study, run->c, "log.txt", path, sizeof path);
    size_t length = 0;
    char *text = rcdSweep_ReadFile(path, &length);
    if (!text) return;
    const size_t start = run->log_offset > 0 && (size_t)run->log_offset <= length ? (size_t)run->log_offset : 0;
    const char *last = NULL, *last_rollcd = NULL;
    for (char *p = text + start; *p;) {
        char *end = strchr(p, '\n');
        if (end) *end = '\0';
        const char *q = p;
        while (*q == ' ' || *q == '\t' || *q == '\r') q++;
        if (*q) last = p;
        if (strncmp(p, "rollcd", 6) == 0) last_rollcd = p;
        if (!end) break;
        p = end + 1;
    }
    const char *chosen = last_rollcd ? last_rollcd : last;
    if (chosen) snprintf(line, capacity, "%s", chosen);
    for (char *p = line; *p; p++)
        if ((unsigned char)*p < 0x20) *p = ' ';
    free(text);
}

rcdCaseOutcome rcdCase_Reap(const rcdStudy *study, const char *self, rcdCaseRun *run, int wait_status,
                            char *message, size_t capacity) {
    message[0] = '\0';
    char summary[4200];
    rcdStudy_CasePath(study, run->c, "summary.json", summary, sizeof summary);
    const bool exited = WIFEXITED(wait_status);
    const int code = exited ? WEXITSTATUS(wait_status) : -1;
    /* summary.json is committed last but for the figures and the final
     * snapshot: with it the case is finished, whatever came after. */
    if (exists(summary)) {
        release(run);
        return RCD_CASE_OUTCOME_DONE;
    }
    /* A Ctrl-C reaches the cases too (one process group), possibly before
     * the sweep has passed its own signal on. */
    if (run->interrupted || rcdSweep_ReceivedSignal() != 0) {
        /* Stopped by the user's signal: the case is not at fault, and the
         * next sweep runs (or resumes) it. */
        release(run);
        rcdSweep_Say(message, capacity, "interrupted");
        return RCD_CASE_OUTCOME_INTERRUPTED;
    }
    if (run->resuming && exited && code == 2) {
        /* A refused checkpoint (or a rollcd without `resume`) is no reason to
         * give up on the case: run it from the start. */
        char path[4200];
        rcdStudy_CasePath(study, run->c, "log.txt", path, sizeof path);
        const int fd = open(path, O_WRONLY | O_APPEND | O_CLOEXEC);
        if (fd >= 0) {
            log_line(fd, "%s%s: resume refused the checkpoint (exit status 2), starting afresh", "",
                     run->c->name);
            close(fd);
        }
        const rcdCaseOutcome outcome = spawn(study, self, run, false, message, capacity);
        if (outcome == RCD_CASE_OUTCOME_RUNNING) return outcome;
    } else {
        char line[RCD_STUDY_MESSAGE_CAPACITY];
        error_line(study, run, line, sizeof line);
        if (!exited) {
            const int signal_number = WIFSIGNALED(wait_status) ? WTERMSIG(wait_status) : 0;
            rcdSweep_Say(message, capacity, "killed by signal %d (%s)%s%s", signal_number, strsignal(signal_number),
                     line[0] ? "; last output: " : "", line);
        } else if (code == 0) {
            rcdSweep_Say(message, capacity, "exited without writing summary.json%s%s", line[0] ? ": " : "", line);
        } else {
            rcdSweep_Say(message, capacity, "exit status %d: %s", code, line[0] ? line : "no message");
        }
    }
    record_failure(study, run->c, message);
    release(run);
    return RCD_CASE_OUTCOME_FAILED;
}

rcdCaseOutcome rcdCase_Poll(const rcdStudy *study, const char *self, rcdCaseRun *run, char *message,
                            size_t capacity) {
    int wait_status = 0;
    pid_t got;
    do {
        got = waitpid(run->pid, &wait_status, WNOHANG);
    } while (got < 0 && errno == EINTR);
    if (got == 0) return RCD_CASE_OUTCOME_RUNNING;
    if (got < 0) {
        rcdSweep_Say(message, capacity, "lost track of the case's process: %s", strerror(errno));
        record_failure(study, run->c, message);
        release(run);
        return RCD_CASE_OUTCOME_FAILED;
    }
    return rcdCase_Reap(study, self, run, wait_status, message, capacity);
}

void rcdCase_Signal(rcdCaseRun *run, int signal_number) {
    if (run->pid <= 0) return;
    run->interrupted = true;
    kill(run->pid, signal_number);
}
