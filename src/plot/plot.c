/* The plotting module: what every figure of rollcd shares (plot/plot.h). */
#include "plot/plot.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/atomic_file.h"
#include "io/message.h"

/* ------------------------------------------------------------ messages */

rcdStatus rcdPlot_Fail(rcdPlotReport *report, rcdStatus status, const char *format, ...) {
    va_list args;
    va_start(args, format);
    rcdMessage_Format(report->text, report->size, NULL, NULL, format, args);
    va_end(args);
    return status;
}

void rcdPlotReport_Clear(rcdPlotReport *report) {
    if (report->text && report->size > 0) report->text[0] = '\0';
}

/* ------------------------------------------------------- text building */

/* A growing string; the first allocation failure sticks so that builders
 * need not check every append, only the end result. */
void rcdPlotText_Init(rcdPlotText *text) {
    text->length = 0;
    text->capacity = 4096;
    text->data = malloc(text->capacity);
    text->failed = text->data == NULL;
    if (text->data) text->data[0] = '\0';
}

void rcdPlotText_Free(rcdPlotText *text) {
    free(text->data);
    text->data = NULL;
    text->length = text->capacity = 0;
}

void rcdPlotText_Add(rcdPlotText *text, const char *format, ...) {
    if (text->failed) return;
    va_list args, again;
    va_start(args, format);
    va_copy(again, args);
    size_t room = text->capacity - text->length;
    int written = vsnprintf(text->data + text->length, room, format, args);
    va_end(args);
    if (written >= 0 && (size_t)written >= room) {
        size_t needed = text->length + (size_t)written + 1;
        size_t capacity = text->capacity * 2;
        while (capacity < needed) capacity *= 2;
        char *grown = realloc(text->data, capacity);
        if (!grown) {
            text->failed = true;
        } else {
            text->data = grown;
            text->capacity = capacity;
            written = vsnprintf(text->data + text->length, capacity - text->length, format, again);
        }
    }
    va_end(again);
    if (text->failed) return;
    if (written < 0) {
        text->failed = true;
        return;
    }
    text->length += (size_t)written;
}

/* gnuplot reads "NaN" as an undefined point and skips it. */
void rcdPlotText_Number(rcdPlotText *text, double value) {
    if (isfinite(value))
        rcdPlotText_Add(text, "%.10g", value);
    else
        rcdPlotText_Add(text, "NaN");
}

void rcdPlotText_Row(rcdPlotText *text, int count, const double *values) {
    for (int k = 0; k < count; k++) {
        if (k > 0) rcdPlotText_Add(text, " ");
        rcdPlotText_Number(text, values[k]);
    }
    rcdPlotText_Add(text, "\n");
}

/* A single-quoted gnuplot string: only '' needs escaping there, and a
 * control character would end the command, so it becomes a space. */
void rcdPlotText_Quoted(rcdPlotText *text, const char *string) {
    rcdPlotText_Add(text, "'");
    for (const unsigned char *c = (const unsigned char *)string; *c; c++) {
        if (*c == '\'')
            rcdPlotText_Add(text, "''");
        else if (*c < 0x20 || *c == 0x7f)
            rcdPlotText_Add(text, " ");
        else
            rcdPlotText_Add(text, "%c", *c);
    }
    rcdPlotText_Add(text, "'");
}

/* A label inside a '#' comment of a data file: one line. */
void rcdPlotText_Comment(rcdPlotText *text, const char *string) {
    for (const unsigned char *c = (const unsigned char *)string; *c; c++)
        rcdPlotText_Add(text, "%c", (*c < 0x20 || *c == 0x7f) ? ' ' : *c);
}

void rcdPlotText_CurveTitle(rcdPlotText *text, const char *label, const char *fallback, int index) {
    if (label && label[0]) {
        rcdPlotText_Quoted(text, label);
    } else if (fallback) {
        rcdPlotText_Quoted(text, fallback);
    } else {
        rcdPlotText_Add(text, "'%d'", index + 1);
    }
}

/* ------------------------------------------------------------ files */

/* Names end up in file names and inside gnuplot strings, so only a safe
 * alphabet is taken; a leading dot would hide the files. */
bool rcdPlot_ValidName(const char *name) {
    size_t length = strlen(name);
    if (length == 0 || length > 128 || name[0] == '.') return false;
    for (size_t k = 0; k < length; k++) {
        char c = name[k];
        bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                  c == '_' || c == '-' || c == '.';
        if (!ok) return false;
    }
    return true;
}

char *rcdPlot_PathJoin(const char *directory, const char *prefix, const char *name,
                       const char *suffix) {
    size_t length = strlen(directory) + strlen(prefix) + strlen(name) + strlen(suffix) + 2;
    char *path = malloc(length);
    if (path) snprintf(path, length, "%s/%s%s%s", directory, prefix, name, suffix);
    return path;
}

rcdStatus rcdPlot_CheckDirectory(const char *figure, const char *directory, rcdPlotReport *report) {
    struct stat info;
    if (stat(directory, &info) != 0)
        return rcdPlot_Fail(report, RCD_ERR_IO, "figure '%s': folder '%s': %s", figure, directory,
                    strerror(errno));
    if (!S_ISDIR(info.st_mode))
        return rcdPlot_Fail(report, RCD_ERR_IO, "figure '%s': '%s' is not a folder", figure, directory);
    return RCD_OK;
}

/* A figure's file, written atomically (io/atomic_file.h): a reader (or a
 * crash) sees the old file or the new one, never a part. */
static rcdStatus write_atomic(const char *figure, const char *directory, const char *name,
                              const char *suffix, const rcdPlotText *text, rcdPlotReport *report) {
    char *final_path = rcdPlot_PathJoin(directory, "", name, suffix);
    if (!final_path) return rcdPlot_Fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", figure);
    const int error = rcdFile_WriteAtomic(final_path, text->data, text->length);
    const rcdStatus status =
        error == 0 ? RCD_OK
                   : rcdPlot_Fail(report, error == ENOMEM ? RCD_ERR_OUT_OF_MEMORY : RCD_ERR_IO,
                          "figure '%s': cannot write '%s': %s", figure, final_path, strerror(error));
    free(final_path);
    return status;
}

/* ------------------------------------------------------------ gnuplot */

static bool read_some(int fd, char *buffer, size_t size, ssize_t *got) {
    for (;;) {
        *got = read(fd, buffer, size);
        if (*got >= 0) return true;
        if (errno != EINTR) return false;
    }
}

/* The last non-empty line of gnuplot's output: where it states the error
 * (the lines before echo the command and point a caret at it). */
static void last_line(const char *output, size_t length, char *line, size_t size) {
    size_t end = length;
    while (end > 0 && (output[end - 1] == '\n' || output[end - 1] == '\r' || output[end - 1] == ' '))
        end--;
    size_t start = end;
    while (start > 0 && output[start - 1] != '\n') start--;
    size_t n = end - start;
    if (n >= size) n = size - 1;
    memcpy(line, output + start, n);
    line[n] = '\0';
}

/* fork + chdir + exec rather than system(): no shell ever parses the
 * folder's name. A close-on-exec pipe tells the parent why a child failed
 * before exec (chdir, or the program not found), which an exit status alone
 * cannot distinguish from gnuplot's own exit 127. */
rcdStatus rcdPlot_RunGnuplot(const rcdFigureDef *def, const char *name, rcdPlotReport *report) {
    const char *program = def->gnuplot ? def->gnuplot : "gnuplot";
    char *script = rcdPlot_PathJoin(".", "", name, ".gp");
    if (!script) return rcdPlot_Fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    const char *script_name = script + 2; /* "NAME.gp", relative to the folder */
    char *argv[3] = {(char *)program, (char *)script_name, NULL};

    int output_pipe[2] = {-1, -1}, error_pipe[2] = {-1, -1};
    int null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
    if (null_fd < 0 || pipe(output_pipe) != 0 || pipe(error_pipe) != 0) {
        int saved = errno;
        if (null_fd >= 0) close(null_fd);
        for (int k = 0; k < 2; k++) {
            if (output_pipe[k] >= 0) close(output_pipe[k]);
            if (error_pipe[k] >= 0) close(error_pipe[k]);
        }
        free(script);
        return rcdPlot_Fail(report, RCD_ERR_STATE, "figure '%s': cannot start gnuplot: %s", name,
                    strerror(saved));
    }
    for (int k = 0; k < 2; k++) {
        fcntl(output_pipe[k], F_SETFD, FD_CLOEXEC);
        fcntl(error_pipe[k], F_SETFD, FD_CLOEXEC);
    }

    pid_t child = fork();
    if (child == 0) {
        /* Only async-signal-safe calls from here on. */
        int failure[2] = {0, 0};
        if (chdir(def->directory) != 0) {
            failure[0] = 1;
        } else if (dup2(null_fd, STDIN_FILENO) < 0 || dup2(output_pipe[1], STDOUT_FILENO) < 0 ||
                   dup2(output_pipe[1], STDERR_FILENO) < 0) {
            failure[0] = 2;
        } else {
            execvp(program, argv);
            failure[0] = 3;
        }
        failure[1] = errno;
        ssize_t ignored = write(error_pipe[1], failure, sizeof failure);
        (void)ignored;
        _exit(127);
    }
    int fork_errno = errno;
    close(null_fd);
    close(output_pipe[1]);
    close(error_pipe[1]);
    if (child < 0) {
        close(output_pipe[0]);
        close(error_pipe[0]);
        free(script);
        return rcdPlot_Fail(report, RCD_ERR_STATE, "figure '%s': cannot start gnuplot: %s", name,
                    strerror(fork_errno));
    }

    int failure[2] = {0, 0};
    size_t failure_bytes = 0;
    for (;;) {
        ssize_t got;
        if (!read_some(error_pipe[0], (char *)failure + failure_bytes, sizeof failure - failure_bytes,
                       &got) ||
            got == 0)
            break;
        failure_bytes += (size_t)got;
        if (failure_bytes == sizeof failure) break;
    }
    close(error_pipe[0]);

    /* Keep only the tail of what gnuplot says: the error is at the end. */
    enum { TAIL = 4096 };
    char tail[2 * TAIL];
    size_t tail_length = 0;
    for (;;) {
        ssize_t got;
        if (tail_length > TAIL) {
            memmove(tail, tail + tail_length - TAIL, TAIL);
            tail_length = TAIL;
        }
        if (!read_some(output_pipe[0], tail + tail_length, sizeof tail - tail_length, &got) || got == 0)
            break;
        tail_length += (size_t)got;
    }
    close(output_pipe[0]);

    int wait_status = 0;
    pid_t waited;
    do {
        waited = waitpid(child, &wait_status, 0);
    } while (waited < 0 && errno == EINTR);

    rcdStatus status = RCD_OK;
    if (failure_bytes == sizeof failure) {
        if (failure[0] == 3)
            status = rcdPlot_Fail(report, RCD_ERR_STATE,
                          "figure '%s': cannot run '%s' (%s): is gnuplot installed? %s.dat and %s.gp "
                          "are in '%s'; run 'gnuplot %s.gp' there to draw it",
                          name, program, strerror(failure[1]), name, name, def->directory, name);
        else
            status = rcdPlot_Fail(report, RCD_ERR_STATE, "figure '%s': cannot %s for gnuplot in '%s': %s",
                          name, failure[0] == 1 ? "enter the folder" : "redirect output",
                          def->directory, strerror(failure[1]));
    } else if (waited < 0) {
        status = rcdPlot_Fail(report, RCD_ERR_STATE, "figure '%s': lost track of gnuplot: %s", name,
                      strerror(errno));
    } else if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
        char line[320];
        last_line(tail, tail_length, line, sizeof line);
        char how[48];
        if (WIFEXITED(wait_status))
            snprintf(how, sizeof how, "exit status %d", WEXITSTATUS(wait_status));
        else
            snprintf(how, sizeof how, "signal %d", WIFSIGNALED(wait_status) ? WTERMSIG(wait_status) : 0);
        status = rcdPlot_Fail(report, RCD_ERR_STATE, "figure '%s': 'gnuplot %s.gp' in '%s' failed (%s): %s",
                      name, name, def->directory, how, line[0] ? line : "no message");
    }
    free(script);
    return status;
}

rcdStatus rcdPlot_CheckDef(const rcdFigureDef *def, const char *name, rcdPlotReport *report) {
    if (!def || !def->directory || !def->directory[0])
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no folder given", name);
    if (!rcdPlot_ValidName(name))
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': a name takes letters, digits, '_', '-' and '.' only", name);
    if (def->gnuplot && !def->gnuplot[0])
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': empty gnuplot program", name);
    return RCD_OK;
}

/* Writes both files, the script last so that a script never exists without
 * its data, then draws. Frees both texts. */
rcdStatus rcdPlot_Finish(const rcdFigureDef *def, const char *name, rcdPlotText *data, rcdPlotText *script,
                        rcdPlotReport *report) {
    rcdStatus status = RCD_OK;
    if (data->failed || script->failed)
        status = rcdPlot_Fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    if (status == RCD_OK) status = rcdPlot_CheckDirectory(name, def->directory, report);
    if (status == RCD_OK) status = write_atomic(name, def->directory, name, ".dat", data, report);
    if (status == RCD_OK) status = write_atomic(name, def->directory, name, ".gp", script, report);
    rcdPlotText_Free(data);
    rcdPlotText_Free(script);
    if (status == RCD_OK && def->render) status = rcdPlot_RunGnuplot(def, name, report);
    return status;
}

/* ------------------------------------------------------ script skeleton */

int rcdPlot_Size(int requested, int fallback) { return requested > 0 ? requested : fallback; }

void rcdPlot_ScriptBegin(rcdPlotText *gp, const char *writer, double point_size, const char *name, const char *what,
                         int width, int height) {
    rcdPlotText_Add(gp, "# %s.gp: %s\n", name, what);
    rcdPlotText_Add(gp,
                    "# Written by %s. Draws %s.dat (beside this script) into %s.png and %s.svg;\n"
                    "# edit and redraw with 'gnuplot %s.gp' in this folder.\n",
                    writer, name, name, name, name);
    rcdPlotText_Add(gp, "set encoding utf8\n");
    rcdPlotText_Add(gp, "datafile = '%s.dat'\n", name);
    rcdPlotText_Add(gp, "width = %d; height = %d\n", width, height);
    rcdPlotText_Add(gp, "font_spec = 'Sans,12'\n");
    /* The article's curves: black and red first. */
    static const char *const colours[] = {"#000000", "#d62728", "#1f77b4", "#2ca02c",
                                          "#ff7f0e", "#9467bd", "#8c564b", "#7f7f7f"};
    for (int k = 0; k < 8; k++)
        rcdPlotText_Add(gp, "set linetype %d lc rgb '%s' lw 1.5 pt 7 ps %g\n", k + 1, colours[k], point_size);
    rcdPlotText_Add(gp, "set linetype cycle 8\n");
}

/* Both formats from one copy of the plotting commands; `reset` keeps the
 * two passes identical (it leaves terminal, output, encoding and linetypes). */
void rcdPlot_OutputsOpen(rcdPlotText *gp, const char *name) {
    rcdPlotText_Add(gp,
                    "do for [format in 'png svg'] {\n"
                    "if (format eq 'png') {\n"
                    "    set terminal pngcairo size width,height enhanced font font_spec\n"
                    "} else {\n"
                    "    set terminal svg size width,height dynamic enhanced font font_spec background rgb 'white'\n"
                    "}\n"
                    "set output '%s.'.format\n"
                    "reset\n",
                    name);
}

void rcdPlot_OutputsClose(rcdPlotText *gp) { rcdPlotText_Add(gp, "set output\n}\n"); }

/* Above the frame's top left corner, where no data can be. */
void rcdPlot_PanelLabel(rcdPlotText *gp, const char *label) {
    rcdPlotText_Add(gp, "set label 1 '%s' at graph 0, graph 1 offset character -2, character 1 front\n", label);
}


/* A tic step giving at most about ten tics over span. */
double rcdPlot_NiceStep(double span) {
    double magnitude = pow(10.0, floor(log10(span / 10.0)));
    static const double nice[] = {1.0, 2.0, 5.0, 10.0};
    for (int k = 0; k < 4; k++)
        if (span / (nice[k] * magnitude) <= 10.0) return nice[k] * magnitude;
    return 10.0 * magnitude;
}
