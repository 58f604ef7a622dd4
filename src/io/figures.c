/* The article's figures as gnuplot data + script pairs (figures.h). Each
 * figure is built in memory first and validated before anything touches the
 * disk, so a bad input never leaves a half-written figure behind. */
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
#include "io/gnuplot_outputs.h"
#include "rollcd/figures.h"

/* ------------------------------------------------------------ messages */

typedef struct Report {
    char *text;
    size_t size;
} Report;

static rcdStatus fail(Report *report, rcdStatus status, const char *format, ...)
    __attribute__((format(printf, 3, 4)));

static rcdStatus fail(Report *report, rcdStatus status, const char *format, ...) {
    if (report->text && report->size > 0) {
        va_list args;
        va_start(args, format);
        vsnprintf(report->text, report->size, format, args);
        va_end(args);
    }
    return status;
}

static void report_clear(Report *report) {
    if (report->text && report->size > 0) report->text[0] = '\0';
}

/* ------------------------------------------------------- text building */

/* A growing string; the first allocation failure sticks so that builders
 * need not check every append, only the end result. */
typedef struct Text {
    char *data;
    size_t length, capacity;
    bool failed;
} Text;

static void text_init(Text *text) {
    text->length = 0;
    text->capacity = 4096;
    text->data = malloc(text->capacity);
    text->failed = text->data == NULL;
    if (text->data) text->data[0] = '\0';
}

static void text_free(Text *text) {
    free(text->data);
    text->data = NULL;
    text->length = text->capacity = 0;
}

static void text_add(Text *text, const char *format, ...) __attribute__((format(printf, 2, 3)));

static void text_add(Text *text, const char *format, ...) {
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
static void text_number(Text *text, double value) {
    if (isfinite(value))
        text_add(text, "%.10g", value);
    else
        text_add(text, "NaN");
}

static void text_row(Text *text, int count, const double *values) {
    for (int k = 0; k < count; k++) {
        if (k > 0) text_add(text, " ");
        text_number(text, values[k]);
    }
    text_add(text, "\n");
}

/* A single-quoted gnuplot string: only '' needs escaping there, and a
 * control character would end the command, so it becomes a space. */
static void text_quoted(Text *text, const char *string) {
    text_add(text, "'");
    for (const unsigned char *c = (const unsigned char *)string; *c; c++) {
        if (*c == '\'')
            text_add(text, "''");
        else if (*c < 0x20 || *c == 0x7f)
            text_add(text, " ");
        else
            text_add(text, "%c", *c);
    }
    text_add(text, "'");
}

/* A label inside a '#' comment of a data file: one line. */
static void text_comment(Text *text, const char *string) {
    for (const unsigned char *c = (const unsigned char *)string; *c; c++)
        text_add(text, "%c", (*c < 0x20 || *c == 0x7f) ? ' ' : *c);
}

static void text_curve_title(Text *text, const char *label, const char *fallback, int index) {
    if (label && label[0]) {
        text_quoted(text, label);
    } else if (fallback) {
        text_quoted(text, fallback);
    } else {
        text_add(text, "'%d'", index + 1);
    }
}

/* ------------------------------------------------------------ files */

/* Names end up in file names and inside gnuplot strings, so only a safe
 * alphabet is taken; a leading dot would hide the files. */
static bool valid_name(const char *name) {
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

static char *path_join(const char *directory, const char *prefix, const char *name,
                       const char *suffix) {
    size_t length = strlen(directory) + strlen(prefix) + strlen(name) + strlen(suffix) + 2;
    char *path = malloc(length);
    if (path) snprintf(path, length, "%s/%s%s%s", directory, prefix, name, suffix);
    return path;
}

static rcdStatus check_directory(const char *figure, const char *directory, Report *report) {
    struct stat info;
    if (stat(directory, &info) != 0)
        return fail(report, RCD_ERR_STATE, "figure '%s': folder '%s': %s", figure, directory,
                    strerror(errno));
    if (!S_ISDIR(info.st_mode))
        return fail(report, RCD_ERR_STATE, "figure '%s': '%s' is not a folder", figure, directory);
    return RCD_OK;
}

/* A figure's file, written atomically (io/atomic_file.h): a reader (or a
 * crash) sees the old file or the new one, never a part. */
static rcdStatus write_atomic(const char *figure, const char *directory, const char *name,
                              const char *suffix, const Text *text, Report *report) {
    char *final_path = path_join(directory, "", name, suffix);
    if (!final_path) return fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", figure);
    const int error = rcdFile_WriteAtomic(final_path, text->data, text->length);
    const rcdStatus status =
        error == 0 ? RCD_OK
                   : fail(report, error == ENOMEM ? RCD_ERR_OUT_OF_MEMORY : RCD_ERR_STATE,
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
static rcdStatus run_gnuplot(const rcdFigureDef *def, const char *name, Report *report) {
    const char *program = def->gnuplot ? def->gnuplot : "gnuplot";
    char *script = path_join(".", "", name, ".gp");
    if (!script) return fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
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
        return fail(report, RCD_ERR_STATE, "figure '%s': cannot start gnuplot: %s", name,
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
        return fail(report, RCD_ERR_STATE, "figure '%s': cannot start gnuplot: %s", name,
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
            status = fail(report, RCD_ERR_STATE,
                          "figure '%s': cannot run '%s' (%s): is gnuplot installed? %s.dat and %s.gp "
                          "are in '%s'; run 'gnuplot %s.gp' there to draw it",
                          name, program, strerror(failure[1]), name, name, def->directory, name);
        else
            status = fail(report, RCD_ERR_STATE, "figure '%s': cannot %s for gnuplot in '%s': %s",
                          name, failure[0] == 1 ? "enter the folder" : "redirect output",
                          def->directory, strerror(failure[1]));
    } else if (waited < 0) {
        status = fail(report, RCD_ERR_STATE, "figure '%s': lost track of gnuplot: %s", name,
                      strerror(errno));
    } else if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
        char line[320];
        last_line(tail, tail_length, line, sizeof line);
        char how[48];
        if (WIFEXITED(wait_status))
            snprintf(how, sizeof how, "exit status %d", WEXITSTATUS(wait_status));
        else
            snprintf(how, sizeof how, "signal %d", WIFSIGNALED(wait_status) ? WTERMSIG(wait_status) : 0);
        status = fail(report, RCD_ERR_STATE, "figure '%s': 'gnuplot %s.gp' in '%s' failed (%s): %s",
                      name, name, def->directory, how, line[0] ? line : "no message");
    }
    free(script);
    return status;
}

rcdFigureDef rcdDefaultFigureDef(void) {
    return (rcdFigureDef){.directory = ".", .gnuplot = NULL, .render = true, .width = 0, .height = 0};
}

static rcdStatus check_def(const rcdFigureDef *def, const char *name, Report *report) {
    if (!def || !def->directory || !def->directory[0])
        return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no folder given", name);
    if (!valid_name(name))
        return fail(report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': a name takes letters, digits, '_', '-' and '.' only", name);
    if (def->gnuplot && !def->gnuplot[0])
        return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': empty gnuplot program", name);
    return RCD_OK;
}

rcdStatus rcdFigure_Render(const rcdFigureDef *def, const char *name, char *message,
                           size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    if (!name) return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure: no name given");
    rcdStatus status = check_def(def, name, &report);
    if (status == RCD_OK) status = check_directory(name, def->directory, &report);
    if (status == RCD_OK) status = run_gnuplot(def, name, &report);
    return status;
}

/* Writes both files, the script last so that a script never exists without
 * its data, then draws. Frees both texts. */
static rcdStatus finish(const rcdFigureDef *def, const char *name, Text *data, Text *script,
                        Report *report) {
    rcdStatus status = RCD_OK;
    if (data->failed || script->failed)
        status = fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    if (status == RCD_OK) status = check_directory(name, def->directory, report);
    if (status == RCD_OK) status = write_atomic(name, def->directory, name, ".dat", data, report);
    if (status == RCD_OK) status = write_atomic(name, def->directory, name, ".gp", script, report);
    text_free(data);
    text_free(script);
    if (status == RCD_OK && def->render) status = run_gnuplot(def, name, report);
    return status;
}

/* ------------------------------------------------------ script skeleton */

static int pick_size(int requested, int fallback) { return requested > 0 ? requested : fallback; }

static void gp_begin(Text *gp, const char *name, const char *what, int width, int height) {
    text_add(gp, "# %s.gp: %s\n", name, what);
    text_add(gp,
             "# Written by rollcd. Draws %s.dat (beside this script) into %s.png and %s.svg;\n"
             "# edit and redraw with 'gnuplot %s.gp' in this folder.\n",
             name, name, name, name);
    text_add(gp, "set encoding utf8\n");
    text_add(gp, "datafile = '%s.dat'\n", name);
    text_add(gp, "width = %d; height = %d\n", width, height);
    text_add(gp, "font_spec = 'Sans,12'\n");
    /* The article's curves: black and red first. */
    static const char *const colours[] = {"#000000", "#d62728", "#1f77b4", "#2ca02c",
                                          "#ff7f0e", "#9467bd", "#8c564b", "#7f7f7f"};
    for (int k = 0; k < 8; k++)
        text_add(gp, "set linetype %d lc rgb '%s' lw 1.5 pt 7 ps 0.6\n", k + 1, colours[k]);
    text_add(gp, "set linetype cycle 8\n");
}

/* Both formats from one copy of the plotting commands; `reset` keeps the
 * two passes identical (it leaves terminal, output, encoding and linetypes). */
static void gp_open_outputs(Text *gp, const char *name) {
    text_add(gp, RCD_GNUPLOT_BOTH_FORMATS, name);
}

static void gp_close_outputs(Text *gp) { text_add(gp, "set output\n}\n"); }

/* Above the frame's top left corner, where no data can be. */
static void gp_panel_label(Text *gp, const char *label) {
    text_add(gp, "set label 1 '%s' at graph 0, graph 1 offset character -2, character 1 front\n", label);
}

/* ------------------------------------------------------------ checks */

static rcdStatus check_count(Report *report, const char *figure, int count) {
    if (count < 1)
        return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': nothing to draw", figure);
    return RCD_OK;
}

static bool all_finite(const double *values, int count, int *bad) {
    for (int k = 0; k < count; k++)
        if (!isfinite(values[k])) {
            *bad = k;
            return false;
        }
    return true;
}

static int count_finite(const double *values, int count) {
    int n = 0;
    if (values)
        for (int k = 0; k < count; k++) n += isfinite(values[k]) ? 1 : 0;
    return n;
}

/* ------------------------------------------------- Fig. 5: time series */

rcdStatus rcdFigure_StrainSeries(const rcdFigureDef *def, const char *name,
                                 const rcdStrainSeries *series, int series_count, char *message,
                                 size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    if (!name) name = "strain_series";
    rcdStatus status = check_def(def, name, &report);
    if (status != RCD_OK) return status;
    if (!series && series_count > 0)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no series array", name);
    if ((status = check_count(&report, name, series_count)) != RCD_OK) return status;

    bool any_ratio = false, any_mu = false, any_volume = false;
    for (int s = 0; s < series_count; s++) {
        const rcdStrainSeries *one = &series[s];
        int bad = 0;
        if (one->count < 1 || !one->strain)
            return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': series %d has no strain", name, s);
        if (!all_finite(one->strain, one->count, &bad))
            return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': series %d: strain[%d] is not finite",
                        name, s, bad);
        any_ratio |= count_finite(one->wall_ratio, one->count) > 0;
        any_mu |= count_finite(one->mu_star, one->count) > 0;
        any_volume |= count_finite(one->volume, one->count) > 0;
    }
    if (!any_ratio && !any_mu && !any_volume)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': no series has a finite wall ratio, mu* or volume", name);

    Text dat, gp;
    text_init(&dat);
    text_init(&gp);
    text_add(&dat, "# %s.dat: shear test time series (Estrada et al. 2008, Fig. 5)\n", name);
    text_add(&dat, "# columns: gamma = x_wall/y_wall [-]  wall_ratio = tau_wall/sigma_wall [-]  "
                   "mu_star = tau/sigma_yy [-]  volume = V/<d>^2 [-]\n");
    text_add(&dat, "# NaN: not recorded. One block per series, two blank lines apart (gnuplot index).\n");
    for (int s = 0; s < series_count; s++) {
        const rcdStrainSeries *one = &series[s];
        if (s > 0) text_add(&dat, "\n\n");
        text_add(&dat, "# series %d: ", s);
        text_comment(&dat, one->label ? one->label : "");
        text_add(&dat, "\n");
        for (int k = 0; k < one->count; k++) {
            double row[4] = {one->strain[k], one->wall_ratio ? one->wall_ratio[k] : NAN,
                             one->mu_star ? one->mu_star[k] : NAN, one->volume ? one->volume[k] : NAN};
            text_row(&dat, 4, row);
        }
    }

    bool top = any_ratio || any_mu;
    int panels = (top ? 1 : 0) + (any_volume ? 1 : 0);
    gp_begin(&gp, name, "shear ratio and volume against shear strain (Estrada et al. 2008, Fig. 5)",
             pick_size(def->width, 800), pick_size(def->height, panels == 2 ? 800 : 500));
    gp_open_outputs(&gp, name);
    if (panels == 2) text_add(&gp, "set multiplot layout 2,1\n");
    text_add(&gp, "set xlabel 'γ'\nset key tmargin center horizontal\nset grid\n");
    if (top) {
        if (panels == 2) gp_panel_label(&gp, "(a)");
        text_add(&gp, "set ylabel '%s'\n",
                 any_ratio && any_mu ? "τ_{wall}/σ_{wall}, μ^*" : any_ratio ? "τ_{wall}/σ_{wall}" : "μ^*");
        text_add(&gp, "plot");
        const char *separator = " ";
        for (int s = 0; s < series_count; s++) {
            const rcdStrainSeries *one = &series[s];
            bool label = one->label && one->label[0];
            if (count_finite(one->wall_ratio, one->count) > 0) {
                text_add(&gp, "%sdatafile index %d using 1:2 with lines lt %d title ", separator, s, s + 1);
                if (label) text_quoted(&gp, one->label);
                else text_add(&gp, "'τ_{wall}/σ_{wall}'");
                separator = ", \\\n     ";
            }
            if (count_finite(one->mu_star, one->count) > 0) {
                text_add(&gp, "%sdatafile index %d using 1:3 with lines lt %d dt 2 title ", separator, s, s + 1);
                if (label && any_ratio) {
                    text_add(&gp, "'μ^*: ' . ");
                    text_quoted(&gp, one->label);
                } else if (label) {
                    text_quoted(&gp, one->label);
                } else {
                    text_add(&gp, "'μ^*'");
                }
                separator = ", \\\n     ";
            }
        }
        text_add(&gp, "\n");
    }
    if (any_volume) {
        if (panels == 2) gp_panel_label(&gp, "(b)");
        text_add(&gp, "set ylabel 'V/⟨d⟩^2'\n");
        text_add(&gp, "plot");
        const char *separator = " ";
        for (int s = 0; s < series_count; s++) {
            const rcdStrainSeries *one = &series[s];
            if (count_finite(one->volume, one->count) == 0) continue;
            text_add(&gp, "%sdatafile index %d using 1:4 with lines lt %d title ", separator, s, s + 1);
            text_curve_title(&gp, one->label, "V/⟨d⟩^2", s);
            separator = ", \\\n     ";
        }
        text_add(&gp, "\n");
    }
    if (panels == 2) text_add(&gp, "unset multiplot\n");
    gp_close_outputs(&gp);
    return finish(def, name, &dat, &gp, &report);
}

/* ------------------------------------ Fig. 6: displacement profile */

static bool profile_point(const rcdProfileCurve *curve, int k, double *position, double *displacement) {
    if (curve->bins) {
        if (curve->bins[k].count <= 0) return false;
        *position = curve->bins[k].mean_position;
        *displacement = curve->bins[k].displacement_ratio;
    } else {
        *position = curve->position[k];
        *displacement = curve->displacement[k];
    }
    return true;
}

rcdStatus rcdFigure_DisplacementProfile(const rcdFigureDef *def, const char *name,
                                        const rcdProfileCurve *curves, int curve_count,
                                        char *message, size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    if (!name) name = "displacement_profile";
    rcdStatus status = check_def(def, name, &report);
    if (status != RCD_OK) return status;
    if (!curves && curve_count > 0)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no curve array", name);
    if ((status = check_count(&report, name, curve_count)) != RCD_OK) return status;

    double x_low = 0.0, x_high = 1.0, y_low = 0.0, y_high = 1.0;
    int *drawn = calloc((size_t)(curve_count > 0 ? curve_count : 1), sizeof *drawn);
    if (!drawn) return fail(&report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    int total = 0;
    for (int c = 0; c < curve_count; c++) {
        const rcdProfileCurve *curve = &curves[c];
        if (curve->count < 1 || (!curve->bins && (!curve->position || !curve->displacement))) {
            free(drawn);
            return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d has no points", name, c);
        }
        for (int k = 0; k < curve->count; k++) {
            double y, x;
            if (!profile_point(curve, k, &y, &x)) continue;
            if (!isfinite(y)) {
                free(drawn);
                return fail(&report, RCD_ERR_INVALID_ARGUMENT,
                            "figure '%s': curve %d: position %d is not finite", name, c, k);
            }
            y_low = fmin(y_low, y);
            y_high = fmax(y_high, y);
            if (isfinite(x)) {
                x_low = fmin(x_low, x);
                x_high = fmax(x_high, x);
                drawn[c]++;
            }
        }
        total += drawn[c];
    }
    if (total == 0) {
        free(drawn);
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no finite displacement", name);
    }

    Text dat, gp;
    text_init(&dat);
    text_init(&gp);
    text_add(&dat, "# %s.dat: mean horizontal displacement profiles (Estrada et al. 2008, Fig. 6)\n", name);
    text_add(&dat, "# columns: y_over_ywall = (y - y_bottom)/(y_wall - y_bottom) [-]  "
                   "x_over_xwall = <x>/x_wall [-]\n");
    text_add(&dat, "# One block per curve, two blank lines apart (gnuplot index); empty bins left out.\n");
    for (int c = 0; c < curve_count; c++) {
        if (c > 0) text_add(&dat, "\n\n");
        text_add(&dat, "# curve %d: ", c);
        text_comment(&dat, curves[c].label ? curves[c].label : "");
        text_add(&dat, "\n");
        for (int k = 0; k < curves[c].count; k++) {
            double row[2];
            if (profile_point(&curves[c], k, &row[0], &row[1])) text_row(&dat, 2, row);
        }
    }

    double x_pad = 0.05 * (x_high - x_low), y_pad = 0.02 * (y_high - y_low);
    gp_begin(&gp, name, "displacement profiles <x>/x_wall against y/y_wall (Estrada et al. 2008, Fig. 6)",
             pick_size(def->width, 600), pick_size(def->height, 600));
    text_add(&gp, "x_low = %.6g; x_high = %.6g; y_low = %.6g; y_high = %.6g\n", x_low - x_pad,
             x_high + x_pad, y_low - y_pad, y_high + y_pad);
    gp_open_outputs(&gp, name);
    text_add(&gp, "set xlabel '⟨x⟩/x_{wall}'\nset ylabel 'y/y_{wall}'\n"
                  "set xrange [x_low:x_high]\nset yrange [y_low:y_high]\n"
                  "set size square\nset key top left\nset grid\n");
    text_add(&gp, "plot x with lines dt 2 lc rgb 'gray50' title 'affine'");
    for (int c = 0; c < curve_count; c++) {
        if (drawn[c] == 0) continue;
        text_add(&gp, ", \\\n     datafile index %d using 2:1 with linespoints lt %d title ", c, c + 1);
        text_curve_title(&gp, curves[c].label, curve_count == 1 ? "⟨x⟩/x_{wall}" : NULL, c);
    }
    text_add(&gp, "\n");
    gp_close_outputs(&gp);
    free(drawn);
    return finish(def, name, &dat, &gp, &report);
}

/* ------------------------------------------- Figs. 4a and 13: snapshots */

typedef struct Box {
    double width, bottom, top, unit;
    double reach; /* largest radius: how far periodic copies stick out */
    bool top_wall;
} Box;

static void disk_at(const rcdPackingFigure *packing, int k, double *x, double *y, double *r) {
    if (packing->disks) {
        *x = packing->disks[k].x;
        *y = packing->disks[k].y;
        *r = packing->disks[k].radius;
    } else {
        *x = packing->x[k];
        *y = packing->y[k];
        *r = packing->radius[k];
    }
}

static rcdStatus check_packing(const rcdPackingFigure *packing, const char *name, Box *box,
                               Report *report) {
    if (!packing) return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no packing", name);
    if (packing->disk_count < 0 ||
        (packing->disk_count > 0 && !packing->disks &&
         (!packing->x || !packing->y || !packing->radius)))
        return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no disk arrays", name);
    if (!(isfinite(packing->box_width) && packing->box_width > 0.0) || !isfinite(packing->bottom_wall_y) ||
        !isfinite(packing->top_wall_y))
        return fail(report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': the box needs a finite width > 0 and finite walls", name);
    box->width = packing->box_width;
    box->bottom = packing->bottom_wall_y;
    box->top_wall = packing->top_wall_y > packing->bottom_wall_y;
    box->top = box->top_wall ? packing->top_wall_y : packing->bottom_wall_y;
    box->unit = packing->length_unit > 0.0 && isfinite(packing->length_unit) ? packing->length_unit : 1.0;
    box->reach = 0.0;
    for (int k = 0; k < packing->disk_count; k++) {
        double x, y, r;
        disk_at(packing, k, &x, &y, &r);
        if (!isfinite(x) || !isfinite(y) || !(isfinite(r) && r > 0.0))
            return fail(report, RCD_ERR_INVALID_ARGUMENT,
                        "figure '%s': disk %d needs a finite position and radius > 0", name, k);
        if (!box->top_wall) box->top = fmax(box->top, y + r);
        box->reach = fmax(box->reach, r);
    }
    if (!(box->top > box->bottom)) box->top = box->bottom + box->width; /* no disk, no wall */
    return RCD_OK;
}

/* One disk and, when it crosses x = 0 or x = L, its periodic copy on the
 * other side; the plot clips both to the box. */
static void write_disks(Text *dat, const rcdPackingFigure *packing, const Box *box, const bool *load) {
    for (int k = 0; k < packing->disk_count; k++) {
        double x, y, r;
        disk_at(packing, k, &x, &y, &r);
        x -= box->width * floor(x / box->width);
        double flag = load ? (load[k] ? 1.0 : 0.0) : 0.0;
        double shifts[3] = {0.0, 0.0, 0.0};
        int copies = 1;
        if (x - r < 0.0) shifts[copies++] = box->width;
        if (x + r > box->width) shifts[copies++] = -box->width;
        for (int s = 0; s < copies; s++) {
            if (load) {
                double row[5] = {(x + shifts[s]) / box->unit, y / box->unit, r / box->unit, flag,
                                 s > 0 ? 1.0 : 0.0};
                text_row(dat, 5, row);
            } else {
                double row[4] = {(x + shifts[s]) / box->unit, y / box->unit, r / box->unit,
                                 s > 0 ? 1.0 : 0.0};
                text_row(dat, 4, row);
            }
        }
    }
}

static const char *length_label(const Box *box, bool x) {
    if (box->unit != 1.0) return x ? "x/⟨d⟩" : "y/⟨d⟩";
    return x ? "x" : "y";
}

static const char *length_unit_name(const Box *box) { return box->unit != 1.0 ? "<d>" : "length"; }

/* A tic step giving at most about ten tics over span. */
static double nice_step(double span) {
    double magnitude = pow(10.0, floor(log10(span / 10.0)));
    static const double nice[] = {1.0, 2.0, 5.0, 10.0};
    for (int k = 0; k < 4; k++)
        if (span / (nice[k] * magnitude) <= 10.0) return nice[k] * magnitude;
    return 10.0 * magnitude;
}

/* The frame follows the article's Fig. 4b: walls solid, periodic
 * boundaries dashed. gnuplot drops a circle whose centre is outside the x
 * range instead of clipping it, so the range reaches out to where the
 * periodic copies of disks and contacts end (two largest radii: no edge
 * clipping, whose antialiasing would leave specks), and white masks hide
 * all beyond x = 0 and x = L. */
static void gp_box(Text *gp, const Box *box) {
    text_add(gp, "set size ratio -1\nunset border\nset tics out nomirror\n");
    text_add(gp, "set xrange [-x_reach:L + x_reach]\nset yrange [y_bottom - frame_margin:y_top + frame_margin]\n");
    text_add(gp, "set xtics 0, x_step, L\n");
    text_add(gp, "set object 1 rectangle from graph 0, graph 0 to first 0, graph 1 "
                 "fc rgb 'white' fs solid 1.0 noborder front\n");
    text_add(gp, "set object 2 rectangle from first L, graph 0 to screen 1, graph 1 "
                 "fc rgb 'white' fs solid 1.0 noborder front\n");
    text_add(gp, "set xlabel '%s'\nset ylabel '%s'\n", length_label(box, true), length_label(box, false));
    text_add(gp, "set arrow 1 from 0, y_bottom to L, y_bottom nohead lw wall_width lc rgb 'black' front\n");
    if (box->top_wall)
        text_add(gp, "set arrow 2 from 0, y_top to L, y_top nohead lw wall_width lc rgb 'black' front\n");
    text_add(gp, "set arrow 3 from 0, y_bottom to 0, y_top nohead dt 2 lc rgb 'gray30' front\n");
    text_add(gp, "set arrow 4 from L, y_bottom to L, y_top nohead dt 2 lc rgb 'gray30' front\n");
}

static int snapshot_height(const Box *box, int width) {
    double height_range = (box->top - box->bottom) * 1.04;
    long height = lround((width - 130) * height_range / box->width + 110);
    if (height < 250) height = 250;
    if (height > 4000) height = 4000;
    return (int)height;
}

static void gp_box_variables(Text *gp, const Box *box) {
    text_add(gp, "L = %.10g; y_bottom = %.10g; y_top = %.10g\n", box->width / box->unit,
             box->bottom / box->unit, box->top / box->unit);
    text_add(gp, "x_reach = %.10g; x_step = %.10g\n", 2.2 * box->reach / box->unit,
             nice_step(box->width / box->unit));
    text_add(gp, "frame_margin = 0.02 * (y_top - y_bottom)\nwall_width = 3\n");
}

rcdStatus rcdFigure_Packing(const rcdFigureDef *def, const char *name,
                            const rcdPackingFigure *packing, char *message, size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    if (!name) name = "packing";
    rcdStatus status = check_def(def, name, &report);
    if (status != RCD_OK) return status;
    Box box;
    if ((status = check_packing(packing, name, &box, &report)) != RCD_OK) return status;
    if ((status = check_count(&report, name, packing->disk_count)) != RCD_OK) return status;

    Text dat, gp;
    text_init(&dat);
    text_init(&gp);
    text_add(&dat, "# %s.dat: packing snapshot (Estrada et al. 2008, Fig. 4a), %d disks\n", name,
             packing->disk_count);
    text_add(&dat, "# box: periodic in x over [0, %.10g], walls at y = %.10g and %.10g [%s]%s\n",
             box.width / box.unit, box.bottom / box.unit, box.top / box.unit, length_unit_name(&box),
             box.top_wall ? "" : " (no top wall)");
    text_add(&dat, "# columns: x [%s]  y [%s]  radius [%s]  image (1: periodic copy of a disk "
                   "crossing x = 0 or x = L)\n",
             length_unit_name(&box), length_unit_name(&box), length_unit_name(&box));
    write_disks(&dat, packing, &box, NULL);

    int width = pick_size(def->width, 1000);
    gp_begin(&gp, name, "packing snapshot (Estrada et al. 2008, Fig. 4a)", width,
             pick_size(def->height, snapshot_height(&box, width)));
    gp_box_variables(&gp, &box);
    text_add(&gp, "disk_fill = '#c8d4e3'; disk_border = '#202020'\n");
    gp_open_outputs(&gp, name);
    gp_box(&gp, &box);
    text_add(&gp, "plot datafile using 1:2:3 with circles fc rgb disk_fill "
                  "fs solid 1.0 border lc rgb disk_border lw 0.5 notitle\n");
    gp_close_outputs(&gp);
    return finish(def, name, &dat, &gp, &report);
}

typedef struct NetworkData {
    Box box;
    double mean;    /* <f_n> used */
    double xi_max;  /* largest f_n / <f_n> */
    int load_count; /* load-carrying disks */
} NetworkData;

static rcdStatus check_network(const rcdNetworkFigure *network, const char *name, NetworkData *out,
                               Report *report) {
    if (!network) return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no network", name);
    rcdStatus status = check_packing(&network->packing, name, &out->box, report);
    if (status != RCD_OK) return status;
    const rcdContactSegments *segments = &network->segments;
    if (segments->count < 0 ||
        (segments->count > 0 && (!segments->x1 || !segments->y1 || !segments->x2 || !segments->y2 ||
                                 !segments->normal_force)))
        return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no segment arrays", name);
    if (network->packing.disk_count == 0 && segments->count == 0)
        return fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': nothing to draw", name);
    double sum = 0.0, largest = 0.0;
    int positive = 0;
    for (int k = 0; k < segments->count; k++) {
        double f = segments->normal_force[k];
        if (!isfinite(segments->x1[k]) || !isfinite(segments->y1[k]) || !isfinite(segments->x2[k]) ||
            !isfinite(segments->y2[k]) || !(isfinite(f) && f >= 0.0))
            return fail(report, RCD_ERR_INVALID_ARGUMENT,
                        "figure '%s': segment %d needs finite ends and a finite f_n >= 0", name, k);
        if (f > 0.0) {
            sum += f;
            positive++;
        }
        largest = fmax(largest, f);
    }
    out->mean = network->mean_normal_force > 0.0 && isfinite(network->mean_normal_force)
                    ? network->mean_normal_force
                    : (positive > 0 ? sum / positive : 1.0);
    out->xi_max = largest / out->mean;
    out->load_count = 0;
    if (network->load_carrying)
        for (int k = 0; k < network->packing.disk_count; k++) out->load_count += network->load_carrying[k];
    return RCD_OK;
}

static void write_network(Text *dat, const char *name, const char *what, const rcdNetworkFigure *network,
                          const NetworkData *data, const int *order) {
    const Box *box = &data->box;
    const char *unit = length_unit_name(box);
    text_add(dat, "# %s.dat: %s (Estrada et al. 2008, Fig. 13)\n", name, what);
    text_add(dat, "# box: periodic in x over [0, %.10g], walls at y = %.10g and %.10g [%s]\n",
             box->width / box->unit, box->bottom / box->unit, box->top / box->unit, unit);
    text_add(dat, "# mean normal force <f_n> = %.10g [force]\n", data->mean);
    text_add(dat, "# block 0 (index 0), disks: x [%s]  y [%s]  radius [%s]  load_carrying (0/1)  "
                  "image (1: periodic copy)\n",
             unit, unit, unit);
    write_disks(dat, &network->packing, box, network->load_carrying ? network->load_carrying : NULL);
    if (network->packing.disk_count == 0) text_add(dat, "# (no disks)\n");
    text_add(dat, "\n\n# block 1 (index 1), contacts by increasing f_n: x1 [%s]  y1 [%s]  x2 [%s]  y2 [%s]  "
                  "f_n [force]  xi = f_n/<f_n> [-]\n",
             unit, unit, unit, unit);
    const rcdContactSegments *s = &network->segments;
    for (int n = 0; n < s->count; n++) {
        int k = order ? order[n] : n;
        double row[6] = {s->x1[k] / box->unit, s->y1[k] / box->unit, s->x2[k] / box->unit,
                         s->y2[k] / box->unit, s->normal_force[k], s->normal_force[k] / data->mean};
        text_row(dat, 6, row);
    }
}

typedef struct ForceIndex {
    double force;
    int index;
} ForceIndex;

static int by_force(const void *a, const void *b) {
    const ForceIndex *x = a, *y = b;
    if (x->force != y->force) return x->force < y->force ? -1 : 1;
    return x->index - y->index; /* stable, so the file does not depend on qsort */
}

/* Segment indices by increasing f_n: gnuplot draws in file order, and the
 * strong forces must lie on top of the weak ones as in the article. */
static int *force_order(const rcdContactSegments *segments) {
    int n = segments->count;
    ForceIndex *pairs = malloc((size_t)(n > 0 ? n : 1) * sizeof *pairs);
    int *order = malloc((size_t)(n > 0 ? n : 1) * sizeof *order);
    if (!pairs || !order) {
        free(pairs);
        free(order);
        return NULL;
    }
    for (int k = 0; k < n; k++) pairs[k] = (ForceIndex){segments->normal_force[k], k};
    qsort(pairs, (size_t)n, sizeof *pairs, by_force);
    for (int k = 0; k < n; k++) order[k] = pairs[k].index;
    free(pairs);
    return order;
}

static rcdStatus network_figure(const rcdFigureDef *def, const char *name, const rcdNetworkFigure *network,
                                bool forces, Report *report) {
    rcdStatus status = check_def(def, name, report);
    if (status != RCD_OK) return status;
    NetworkData data;
    if ((status = check_network(network, name, &data, report)) != RCD_OK) return status;

    /* The disk block always has the load column so that both network
     * figures share one data layout. */
    bool *load = NULL;
    if (!network->load_carrying && network->packing.disk_count > 0) {
        load = calloc((size_t)network->packing.disk_count, sizeof *load);
        if (!load) return fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    }
    rcdNetworkFigure with_load = *network;
    if (load) with_load.load_carrying = load;
    int *order = force_order(&network->segments);
    if (!order) {
        free(load);
        return fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    }

    Text dat, gp;
    text_init(&dat);
    text_init(&gp);
    write_network(&dat, name, forces ? "normal force network" : "load-carrying network", &with_load, &data,
                  order);
    free(load);
    free(order);

    const Box *box = &data.box;
    int width = pick_size(def->width, 1000);
    gp_begin(&gp, name,
             forces ? "normal forces, strong black and weak red (Estrada et al. 2008, Fig. 13b/d)"
                    : "load-carrying disks and contact network (Estrada et al. 2008, Fig. 13a/c)",
             width, pick_size(def->height, snapshot_height(box, width) + 40));
    gp_box_variables(&gp, box);
    int disks = network->packing.disk_count, segments = network->segments.count;
    if (forces) {
        int classes = (int)ceil(data.xi_max / 0.25);
        if (classes < 1) classes = 1;
        if (classes > 60) classes = 60;
        text_add(&gp, "fmean = %.10g  # <f_n>: strong (f_n > fmean) black, weak red\n", data.mean);
        text_add(&gp, "strong_colour = 'black'; weak_colour = '#e01010'\n");
        text_add(&gp, "width_at_mean = 1.5  # line width of f_n = <f_n>\n");
        text_add(&gp, "width_step = 0.25    # widths come in classes of this much f_n/<f_n>\n");
        text_add(&gp, "nclass = %d          # the last class takes all larger forces\n", classes);
        text_add(&gp, "cls(xi) = (c = ceil(xi / width_step), c < 1 ? 1 : (c > nclass ? nclass : c))\n");
        text_add(&gp, "# arrow styles 1..nclass are weak forces, nclass+1..2 nclass strong ones\n");
        text_add(&gp, "style(f) = cls(f / fmean) + (f > fmean ? nclass : 0)\n");
        text_add(&gp, "show_disks = 1; disk_outline = 'gray80'\n");
    } else {
        text_add(&gp, "load_fill = 'gray60'; load_border = 'gray25'\n");
        text_add(&gp, "other_fill = 'white'; other_border = 'gray70'\n");
        text_add(&gp, "contact_colour = 'black'; contact_width = 1\n");
    }
    gp_open_outputs(&gp, name);
    gp_box(&gp, box);
    text_add(&gp, "set key above horizontal\n");
    text_add(&gp, "set style fill solid 1.0 border\n");
    if (forces)
        text_add(&gp, "do for [k=1:nclass] {\n"
                      "    set style arrow k nohead lw k * width_step * width_at_mean lc rgb weak_colour\n"
                      "    set style arrow nclass + k nohead lw k * width_step * width_at_mean lc rgb strong_colour\n"
                      "}\n");
    const char *separator = "plot ";
    if (forces) {
        if (disks > 0) {
            text_add(&gp, "%sdatafile index 0 using 1:2:(show_disks ? $3 : NaN) with circles "
                          "lc rgb disk_outline fs empty notitle",
                     separator);
            separator = ", \\\n     ";
        }
        if (segments > 0) {
            text_add(&gp, "%sdatafile index 1 using 1:2:($3 - $1):($4 - $2):(style($5)) "
                          "with vectors arrowstyle variable notitle",
                     separator);
            separator = ", \\\n     ";
        }
        text_add(&gp, "%sNaN with lines lw 2 lc rgb strong_colour title 'strong: f_n > ⟨f_n⟩', \\\n"
                      "     NaN with lines lw 2 lc rgb weak_colour title 'weak: f_n < ⟨f_n⟩'\n",
                 separator);
    } else {
        bool any_load = data.load_count > 0, any_other = data.load_count < disks;
        if (any_load) {
            text_add(&gp, "%sdatafile index 0 using ($4 > 0 ? $1 : NaN):2:3 with circles fc rgb load_fill "
                          "fs solid 1.0 border lc rgb load_border lw 0.5 title 'load-carrying'",
                     separator);
            separator = ", \\\n     ";
        }
        if (any_other) {
            text_add(&gp, "%sdatafile index 0 using ($4 > 0 ? NaN : $1):2:3 with circles fc rgb other_fill "
                          "fs solid 1.0 border lc rgb other_border lw 0.5 title 'other'",
                     separator);
            separator = ", \\\n     ";
        }
        if (segments > 0)
            text_add(&gp, "%sdatafile index 1 using 1:2:($3 - $1):($4 - $2) with vectors nohead "
                          "lw contact_width lc rgb contact_colour title 'contacts'",
                     separator);
        text_add(&gp, "\n");
    }
    gp_close_outputs(&gp);
    return finish(def, name, &dat, &gp, report);
}

rcdStatus rcdFigure_LoadNetwork(const rcdFigureDef *def, const char *name,
                                const rcdNetworkFigure *network, char *message, size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    return network_figure(def, name ? name : "load_network", network, false, &report);
}

rcdStatus rcdFigure_ForceNetwork(const rcdFigureDef *def, const char *name,
                                 const rcdNetworkFigure *network, char *message, size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    return network_figure(def, name ? name : "force_network", network, true, &report);
}

rcdStatus rcdFigure_ContactSegments(const rcdFrame *frame, const bool *disk_mask, int capacity,
                                    double *x1, double *y1, double *x2, double *y2,
                                    double *normal_force, int *count) {
    if (!frame || !count || (x1 && (!y1 || !x2 || !y2 || !normal_force))) return RCD_ERR_INVALID_ARGUMENT;
    *count = 0;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    const double width = frame->box_width;
    int n = 0;
    for (int c = 0; c < frame->contact_count; c++) {
        const rcdContactData *contact = &frame->contacts[c];
        int i = contact->body_i, j = contact->body_j;
        if (i < 0 || j < 0 || !(contact->normal_force > 0.0)) continue;
        if (disk_mask && !(disk_mask[i] && disk_mask[j])) continue;
        const rcdDiskState *a = &frame->disks[i], *b = &frame->disks[j];
        double length = a->radius + b->radius + contact->gap;
        double start_x = a->x - width * floor(a->x / width);
        double end_x = start_x + length * contact->normal_x;
        double end_y = a->y + length * contact->normal_y;
        /* The image starts from disk j's side, so both halves of a contact
         * across the boundary are drawn. */
        double shift = width * floor(end_x / width);
        int pieces = shift != 0.0 ? 2 : 1;
        for (int p = 0; p < pieces; p++) {
            if (x1) {
                if (n >= capacity) {
                    n++;
                    continue;
                }
                double s = p == 0 ? 0.0 : shift;
                x1[n] = start_x - s;
                y1[n] = a->y;
                x2[n] = end_x - s;
                y2[n] = end_y;
                normal_force[n] = contact->normal_force;
            }
            n++;
        }
    }
    *count = n;
    if (x1 && n > capacity) return RCD_ERR_INVALID_ARGUMENT;
    return RCD_OK;
}

/* ------------------------------------------------------ Figs. 14-16: PDFs */

/* Log bins lie in (0, 1] (x normalised by the mean), linear ones in
 * [1, x_max]: the layout of rcdForcePool_Pdf. */
static bool log_bin(double lower, double upper) { return lower > 0.0 && upper <= 1.0 + 1e-12; }

static double bin_centre(double lower, double upper) {
    return log_bin(lower, upper) ? sqrt(lower * upper) : 0.5 * (lower + upper);
}

typedef struct Guides {
    bool power, exponential;
    double alpha, a, x_low;  /* a x^-alpha on [x_low, 1] */
    double beta, b, x_high;  /* b exp(beta (1 - x)) on [1, x_high] */
} Guides;

/* With the slope fixed at the caller's fit, the weighted least-squares
 * prefactor is the weighted mean of the residual log P + alpha log x;
 * weights density * width are proportional to the counts, the weights
 * rcdForcePool_Pdf uses, so the guide is that fit's line. */
static Guides fit_guides(const rcdPdfCurve *curve) {
    Guides guides = {0};
    if (!curve->fit) return guides;
    double sum_w = 0.0, sum = 0.0, sum_w2 = 0.0, sum2 = 0.0, x_low = INFINITY;
    for (int k = 0; k < curve->bin_count; k++) {
        double lower = curve->edges[k], upper = curve->edges[k + 1], p = curve->density[k];
        double weight = p * (upper - lower), x = bin_centre(lower, upper);
        if (log_bin(lower, upper)) {
            x_low = fmin(x_low, lower);
            if (p > 0.0 && curve->fit->alpha_defined) {
                sum_w += weight;
                sum += weight * (log(p) + curve->fit->alpha * log(x));
            }
        } else if (lower >= 1.0 - 1e-12 && p > 0.0 && curve->fit->beta_defined) {
            sum_w2 += weight;
            sum2 += weight * (log(p) - curve->fit->beta * (1.0 - x));
        }
    }
    if (sum_w > 0.0 && isfinite(curve->fit->alpha)) {
        guides.power = true;
        guides.alpha = curve->fit->alpha;
        guides.a = exp(sum / sum_w);
        guides.x_low = x_low;
    }
    if (sum_w2 > 0.0 && isfinite(curve->fit->beta)) {
        guides.exponential = true;
        guides.beta = curve->fit->beta;
        guides.b = exp(sum2 / sum_w2);
        guides.x_high = curve->edges[curve->bin_count];
    }
    return guides;
}

rcdStatus rcdFigure_ForcePdf(const rcdFigureDef *def, const char *name, rcdForceQuantity quantity,
                             const rcdPdfCurve *curves, int curve_count, char *message,
                             size_t message_size) {
    static const char *const names[RCD_QUANTITY_COUNT] = {"pdf_normal", "pdf_tangential", "pdf_torque"};
    static const char *const x_labels[RCD_QUANTITY_COUNT] = {"f_n/⟨f_n⟩", "|f_t|/⟨|f_t|⟩", "|M|/⟨|M|⟩"};
    static const char *const y_labels[RCD_QUANTITY_COUNT] = {"P_n", "P_t", "P_M"};
    static const char *const columns[RCD_QUANTITY_COUNT] = {"f_n/<f_n>", "|f_t|/<|f_t|>", "|M|/<|M|>"};
    static const char *const figures[RCD_QUANTITY_COUNT] = {"14", "15", "16"};
    Report report = {message, message_size};
    report_clear(&report);
    if ((int)quantity < 0 || quantity >= RCD_QUANTITY_COUNT)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure: unknown force quantity %d", (int)quantity);
    if (!name) name = names[quantity];
    rcdStatus status = check_def(def, name, &report);
    if (status != RCD_OK) return status;
    if (!curves && curve_count > 0)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no curve array", name);
    if ((status = check_count(&report, name, curve_count)) != RCD_OK) return status;
    int positive_total = 0;
    for (int c = 0; c < curve_count; c++) {
        const rcdPdfCurve *curve = &curves[c];
        if (curve->bin_count < 1 || !curve->edges || !curve->density)
            return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d has no bins", name, c);
        for (int k = 0; k <= curve->bin_count; k++) {
            double e = curve->edges[k];
            if (!isfinite(e) || e < 0.0 || (k > 0 && !(e > curve->edges[k - 1])))
                return fail(&report, RCD_ERR_INVALID_ARGUMENT,
                            "figure '%s': curve %d: edges must be finite, >= 0 and increasing (edge %d)",
                            name, c, k);
        }
        for (int k = 0; k < curve->bin_count; k++) {
            double p = curve->density[k];
            if (!(isfinite(p) && p >= 0.0))
                return fail(&report, RCD_ERR_INVALID_ARGUMENT,
                            "figure '%s': curve %d: density[%d] must be finite and >= 0", name, c, k);
            positive_total += p > 0.0;
        }
    }
    if (positive_total == 0)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': every density is 0", name);

    Guides *guides = malloc((size_t)(curve_count > 0 ? curve_count : 1) * sizeof *guides);
    if (!guides) return fail(&report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    for (int c = 0; c < curve_count; c++) guides[c] = fit_guides(&curves[c]);

    Text dat, gp;
    text_init(&dat);
    text_init(&gp);
    text_add(&dat, "# %s.dat: probability density of %s (Estrada et al. 2008, Fig. %s)\n", name,
             columns[quantity], figures[quantity]);
    text_add(&dat, "# columns: x_lower [-]  x_upper [-]  x = %s at the bin's geometric centre (bins in "
                   "(0, 1]) or middle [-]  density [-]\n",
             columns[quantity]);
    text_add(&dat, "# One block per curve, two blank lines apart (gnuplot index).\n");
    for (int c = 0; c < curve_count; c++) {
        const rcdPdfCurve *curve = &curves[c];
        if (c > 0) text_add(&dat, "\n\n");
        text_add(&dat, "# curve %d: ", c);
        text_comment(&dat, curve->label ? curve->label : "");
        text_add(&dat, "\n");
        if (guides[c].power)
            text_add(&dat, "# fit below the mean: P = %.6g x^-%.6g\n", guides[c].a, guides[c].alpha);
        if (guides[c].exponential)
            text_add(&dat, "# fit above the mean: P = %.6g exp(%.6g (1 - x))\n", guides[c].b, guides[c].beta);
        for (int k = 0; k < curve->bin_count; k++) {
            double lower = curve->edges[k], upper = curve->edges[k + 1];
            double row[4] = {lower, upper, bin_centre(lower, upper), curve->density[k]};
            text_row(&dat, 4, row);
        }
    }

    gp_begin(&gp, name, "probability density in log-log (a) and log-linear (b) scales", pick_size(def->width, 1200),
             pick_size(def->height, 520));
    text_add(&gp, "# Dashed guides: power law a x^-alpha below the mean, b exp(beta (1 - x)) above.\n");
    for (int c = 0; c < curve_count; c++) {
        const Guides *g = &guides[c];
        if (g->power) {
            text_add(&gp, "alpha_%d = %.6g; a_%d = %.6g; x_low_%d = %.6g\n", c, g->alpha, c, g->a, c, g->x_low);
            text_add(&gp, "power_%d(x) = (x >= x_low_%d && x <= 1) ? a_%d * x**(-alpha_%d) : NaN\n", c, c, c, c);
        }
        if (g->exponential) {
            text_add(&gp, "beta_%d = %.6g; b_%d = %.6g; x_high_%d = %.6g\n", c, g->beta, c, g->b, c, g->x_high);
            text_add(&gp, "exponential_%d(x) = (x >= 1 && x <= x_high_%d) ? b_%d * exp(beta_%d * (1 - x)) : NaN\n",
                     c, c, c, c);
        }
    }
    gp_open_outputs(&gp, name);
    text_add(&gp, "set multiplot layout 1,2\nset tmargin 2.5\nset samples 400\nset grid\nset key top right\n");
    text_add(&gp, "set xlabel '%s'\nset ylabel '%s'\n", x_labels[quantity], y_labels[quantity]);
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 0) {
            gp_panel_label(&gp, "(a)");
            text_add(&gp, "set logscale xy\nset autoscale xfix\nset format x '10^{%%L}'\nset format y '10^{%%L}'\n");
        } else {
            gp_panel_label(&gp, "(b)");
            text_add(&gp, "unset logscale x\nset autoscale x\nset format x '%%g'\nset xrange [0:*]\n");
        }
        const char *separator = "plot ";
        for (int c = 0; c < curve_count; c++) {
            text_add(&gp, "%sdatafile index %d using 3:($4 > 0 ? $4 : NaN) with linespoints lt %d title ",
                     separator, c, c + 1);
            text_curve_title(&gp, curves[c].label, curve_count == 1 ? y_labels[quantity] : NULL, c);
            separator = ", \\\n     ";
            if (guides[c].power) {
                text_add(&gp, "%spower_%d(x) with lines lt %d dt 2 ", separator, c, c + 1);
                if (panel == 0)
                    text_add(&gp, "title sprintf('α = %%.2f', alpha_%d)", c);
                else
                    text_add(&gp, "notitle");
            }
            if (guides[c].exponential) {
                text_add(&gp, "%sexponential_%d(x) with lines lt %d dt 2 ", separator, c, c + 1);
                if (panel == 1)
                    text_add(&gp, "title sprintf('β = %%.2f', beta_%d)", c);
                else
                    text_add(&gp, "notitle");
            }
        }
        text_add(&gp, "\n");
    }
    text_add(&gp, "unset multiplot\n");
    gp_close_outputs(&gp);
    free(guides);
    return finish(def, name, &dat, &gp, &report);
}

/* ------------------------------------------- Fig. 17: polar orientations */

rcdStatus rcdFigure_Orientation(const rcdFigureDef *def, const char *name,
                                const rcdOrientationFigure *orientation, char *message,
                                size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    if (!name) name = "orientation";
    rcdStatus status = check_def(def, name, &report);
    if (status != RCD_OK) return status;
    if (!orientation || orientation->bin_count < 1 || (!orientation->strong && !orientation->weak))
        return fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': needs bins and a strong or weak distribution", name);
    const int bins = orientation->bin_count;
    double largest = 1.0 / M_PI;
    for (int k = 0; k < bins; k++) {
        const double *sets[2] = {orientation->strong, orientation->weak};
        for (int s = 0; s < 2; s++) {
            if (!sets[s]) continue;
            if (!(isfinite(sets[s][k]) && sets[s][k] >= 0.0))
                return fail(&report, RCD_ERR_INVALID_ARGUMENT,
                            "figure '%s': %s[%d] must be finite and >= 0", name, s == 0 ? "strong" : "weak", k);
            largest = fmax(largest, sets[s][k]);
        }
    }

    Text dat, gp;
    text_init(&dat);
    text_init(&gp);
    text_add(&dat, "# %s.dat: contact orientation distributions P(theta) (Estrada et al. 2008, Fig. 17)\n", name);
    if (orientation->label) {
        text_add(&dat, "# ");
        text_comment(&dat, orientation->label);
        text_add(&dat, "\n");
    }
    text_add(&dat, "# %d bins over [0, pi) at their centres, mirrored over [0, 2 pi) (theta and theta + pi are "
                   "one direction), first point repeated to close the curve\n",
             bins);
    text_add(&dat, "# columns: theta [rad]  strong = P(theta) of f_n > <f_n> [1/rad]  weak = P(theta) of "
                   "f_n <= <f_n> [1/rad]   (NaN: not given; isotropic P = 1/pi)\n");
    for (int k = 0; k <= 2 * bins; k++) {
        int bin = k % bins;
        double theta = (k % (2 * bins) + 0.5) * M_PI / bins;
        if (k == 2 * bins) theta += 2.0 * M_PI; /* closes the loop without wrapping back across it */
        double row[3] = {theta, orientation->strong ? orientation->strong[bin] : NAN,
                         orientation->weak ? orientation->weak[bin] : NAN};
        text_row(&dat, 3, row);
    }

    gp_begin(&gp, name, "P(theta) of strong and weak contacts in polar coordinates (Estrada et al. 2008, Fig. 17)",
             pick_size(def->width, 650), pick_size(def->height, 700));
    /* The outer grid circle closes the diagram at r_max, so it must be a
     * whole number of rtics steps. */
    double wanted = 1.1 * largest, magnitude = pow(10.0, floor(log10(wanted / 4.0))), step = magnitude;
    static const double nice[] = {1.0, 2.0, 2.5, 5.0, 10.0};
    for (int k = 0; k < 5; k++) {
        step = nice[k] * magnitude;
        if (wanted / step <= 5.0) break;
    }
    double r_max = ceil(wanted / step - 1e-9) * step;
    text_add(&gp, "r_step = %.6g\n", step);
    text_add(&gp, "r_max = %.6g\nstrong_colour = 'black'; weak_colour = '#e01010'; isotropic_colour = 'gray75'\n",
             r_max);
    gp_open_outputs(&gp, name);
    text_add(&gp, "set polar\nset angles radians\nset size square\nunset border\nunset xtics\nunset ytics\n"
                  "set grid polar pi/4\nset ttics 0,45 format '%%g°'\nset rtics 0, r_step scale 0.5 format '%%.2f' "
                  "font ',9'\nset rrange [0:r_max]\nset samples 200\nset key below horizontal\n");
    if (orientation->label) {
        text_add(&gp, "set title ");
        text_quoted(&gp, orientation->label);
        text_add(&gp, "\n");
    }
    text_add(&gp, "plot 1/pi with lines lw 5 lc rgb isotropic_colour title 'isotropic 1/π'");
    if (orientation->strong)
        text_add(&gp, ", \\\n     datafile using 1:2 with lines lw 2 lc rgb strong_colour title 'strong: f_n > ⟨f_n⟩'");
    if (orientation->weak)
        text_add(&gp, ", \\\n     datafile using 1:3 with lines lw 2 lc rgb weak_colour title 'weak: f_n < ⟨f_n⟩'");
    text_add(&gp, "\n");
    gp_close_outputs(&gp);
    return finish(def, name, &dat, &gp, &report);
}

/* --------------------------------------------- Figs. 18-19: force levels */

static bool level_point(const rcdForceLevelCurve *curve, int k, double row[3]) {
    if (curve->levels) {
        const rcdForceLevel *level = &curve->levels[k];
        if (level->contact_count + level->wall_contact_count <= 0) return false;
        row[0] = level->xi;
        row[1] = level->signed_anisotropy;
        row[2] = level->mu_star;
    } else {
        row[0] = curve->xi[k];
        row[1] = curve->signed_anisotropy[k];
        row[2] = curve->mu_star ? curve->mu_star[k] : NAN;
    }
    return true;
}

rcdStatus rcdFigure_ForceLevels(const rcdFigureDef *def, const char *name,
                                const rcdForceLevelCurve *curves, int curve_count, char *message,
                                size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    if (!name) name = "force_levels";
    rcdStatus status = check_def(def, name, &report);
    if (status != RCD_OK) return status;
    if (!curves && curve_count > 0)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no curve array", name);
    if ((status = check_count(&report, name, curve_count)) != RCD_OK) return status;
    double x_low = 0.0;
    int points = 0;
    for (int c = 0; c < curve_count; c++) {
        const rcdForceLevelCurve *curve = &curves[c];
        if (curve->count < 1 || (!curve->levels && (!curve->xi || !curve->signed_anisotropy)))
            return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d has no levels", name, c);
        if (curve->xi0_defined && !isfinite(curve->xi0))
            return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d: xi0 is not finite", name, c);
        if (curve->xi0_defined) x_low = fmin(x_low, curve->xi0);
        for (int k = 0; k < curve->count; k++) {
            double row[3];
            if (!level_point(curve, k, row)) continue;
            if (!isfinite(row[0]))
                return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d: xi[%d] is not finite",
                            name, c, k);
            x_low = fmin(x_low, row[0]);
            points += isfinite(row[1]) || isfinite(row[2]);
        }
    }
    if (points == 0)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no finite a' or mu* value", name);

    Text dat, gp;
    text_init(&dat);
    text_init(&gp);
    text_add(&dat, "# %s.dat: signed anisotropy a'(xi) and friction mu*(xi) of force-level classes "
                   "(Estrada et al. 2008, Figs. 18-19)\n",
             name);
    text_add(&dat, "# columns: xi = f_n/<f_n> [-]  a_prime = a cos 2(theta_a - theta_sigma) [-]  "
                   "mu_star = tau(xi)/sigma [-]\n");
    text_add(&dat, "# One block per curve, two blank lines apart (gnuplot index).\n");
    bool any_mu = false;
    for (int c = 0; c < curve_count; c++) {
        const rcdForceLevelCurve *curve = &curves[c];
        if (c > 0) text_add(&dat, "\n\n");
        text_add(&dat, "# curve %d: ", c);
        text_comment(&dat, curve->label ? curve->label : "");
        text_add(&dat, "\n");
        if (curve->xi0_defined) text_add(&dat, "# xi0 = %.10g\n", curve->xi0);
        for (int k = 0; k < curve->count; k++) {
            double row[3];
            if (!level_point(curve, k, row)) continue;
            any_mu |= isfinite(row[2]);
            text_row(&dat, 3, row);
        }
    }

    int panels = any_mu ? 2 : 1;
    gp_begin(&gp, name, "a'(xi) (Fig. 18) and mu*(xi) (Fig. 19) against the force level xi",
             pick_size(def->width, panels == 2 ? 1200 : 650), pick_size(def->height, 520));
    text_add(&gp, "x_low = %.6g\n", x_low);
    for (int c = 0; c < curve_count; c++)
        if (curves[c].xi0_defined) text_add(&gp, "xi0_%d = %.10g\n", c, curves[c].xi0);
    gp_open_outputs(&gp, name);
    if (panels == 2) text_add(&gp, "set multiplot layout 1,2\nset tmargin 2.5\n");
    text_add(&gp, "set xlabel 'ξ'\nset xrange [x_low:*]\nset grid\nset key top right\n");
    for (int c = 0; c < curve_count; c++) {
        if (!curves[c].xi0_defined) continue;
        text_add(&gp, "set arrow %d from first xi0_%d, graph 0 to first xi0_%d, graph 1 nohead lt %d dt 2\n",
                 c + 10, c, c, c + 1);
        text_add(&gp, "set label %d 'ξ_0' at first xi0_%d, graph 0.06 offset character 0.5, 0 tc lt %d\n",
                 c + 10, c, c + 1);
    }
    for (int panel = 0; panel < panels; panel++) {
        if (panels == 2) gp_panel_label(&gp, panel == 0 ? "(a)" : "(b)");
        text_add(&gp, "set ylabel ");
        text_quoted(&gp, panel == 0 ? "a'" : "μ^*(ξ)");
        text_add(&gp, "\nplot 0 with lines dt 3 lc rgb 'gray50' notitle");
        for (int c = 0; c < curve_count; c++) {
            text_add(&gp, ", \\\n     datafile index %d using 1:%d with linespoints lt %d title ", c,
                     panel + 2, c + 1);
            text_curve_title(&gp, curves[c].label, panel == 0 ? "a'" : "μ^*", c);
        }
        text_add(&gp, "\n");
    }
    if (panels == 2) text_add(&gp, "unset multiplot\n");
    gp_close_outputs(&gp);
    return finish(def, name, &dat, &gp, &report);
}

/* ---------------------------------------------------- the whole folder */

rcdStatus rcdFigure_RenderAll(const rcdFigureDef *def, const rcdFigureSet *set, int *figure_count,
                              char *message, size_t message_size) {
    Report report = {message, message_size};
    report_clear(&report);
    if (figure_count) *figure_count = 0;
    if (!def || !def->directory || !def->directory[0] || !set)
        return fail(&report, RCD_ERR_INVALID_ARGUMENT, "figures: no folder or no inputs given");
    if (mkdir(def->directory, 0777) != 0 && errno != EEXIST)
        return fail(&report, RCD_ERR_STATE, "figures: cannot create folder '%s': %s", def->directory,
                    strerror(errno));

    /* Each figure reports into its own buffer; the caller gets the first
     * failure, which is usually the cause of the rest. */
    rcdStatus first = RCD_OK;
    int attempted = 0;
    char one[512];
#define RCD_FIGURE_STEP(call)                                                      \
    do {                                                                           \
        attempted++;                                                               \
        rcdStatus step_status_ = (call);                                           \
        if (step_status_ != RCD_OK && first == RCD_OK) {                           \
            first = step_status_;                                                  \
            if (message && message_size > 0) snprintf(message, message_size, "%s", one); \
        }                                                                          \
    } while (0)
    if (set->packing) RCD_FIGURE_STEP(rcdFigure_Packing(def, NULL, set->packing, one, sizeof one));
    if (set->strain_series && set->strain_series_count > 0)
        RCD_FIGURE_STEP(rcdFigure_StrainSeries(def, NULL, set->strain_series, set->strain_series_count, one,
                                               sizeof one));
    if (set->profiles && set->profile_count > 0)
        RCD_FIGURE_STEP(
            rcdFigure_DisplacementProfile(def, NULL, set->profiles, set->profile_count, one, sizeof one));
    if (set->network) {
        RCD_FIGURE_STEP(rcdFigure_LoadNetwork(def, NULL, set->network, one, sizeof one));
        RCD_FIGURE_STEP(rcdFigure_ForceNetwork(def, NULL, set->network, one, sizeof one));
    }
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++)
        if (set->pdfs[q] && set->pdf_counts[q] > 0)
            RCD_FIGURE_STEP(rcdFigure_ForcePdf(def, NULL, (rcdForceQuantity)q, set->pdfs[q], set->pdf_counts[q],
                                               one, sizeof one));
    if (set->orientation) RCD_FIGURE_STEP(rcdFigure_Orientation(def, NULL, set->orientation, one, sizeof one));
    if (set->force_levels && set->force_level_count > 0)
        RCD_FIGURE_STEP(
            rcdFigure_ForceLevels(def, NULL, set->force_levels, set->force_level_count, one, sizeof one));
#undef RCD_FIGURE_STEP
    if (figure_count) *figure_count = attempted;
    return first;
}
