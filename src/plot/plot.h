/* The plotting module: what every figure of rollcd shares, the run's
 * (figures.c) and the study's (study_figures.c). A figure is a data file and
 * a gnuplot script built in memory (rcdPlotText), written atomically beside
 * each other, the data first, and drawn by running gnuplot in their folder
 * into PNG and SVG from one copy of the plotting commands. */
#ifndef ROLLCD_PLOT_PLOT_H
#define ROLLCD_PLOT_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#include "rollcd/figures.h"

/* Where a figure function writes its one-line message. */
typedef struct rcdPlotReport {
    char *text;
    size_t size;
} rcdPlotReport;

/* Writes the message (when there is room for one) and returns status. */
rcdStatus rcdPlot_Fail(rcdPlotReport *report, rcdStatus status, const char *format, ...)
    __attribute__((format(printf, 3, 4)));
void rcdPlotReport_Clear(rcdPlotReport *report);

/* A growing string; the first allocation failure sticks (failed), so that
 * builders need not check every append, only the end result. */
typedef struct rcdPlotText {
    char *data;
    size_t length, capacity;
    bool failed;
} rcdPlotText;

void rcdPlotText_Init(rcdPlotText *text);
void rcdPlotText_Free(rcdPlotText *text);
void rcdPlotText_Add(rcdPlotText *text, const char *format, ...) __attribute__((format(printf, 2, 3)));
/* %.10g, or NaN (gnuplot's undefined point, which it skips). */
void rcdPlotText_Number(rcdPlotText *text, double value);
/* count numbers separated by spaces, and a newline. */
void rcdPlotText_Row(rcdPlotText *text, int count, const double *values);
/* A single-quoted gnuplot string: '' for a quote, a control character (which
 * would end the command) as a space. */
void rcdPlotText_Quoted(rcdPlotText *text, const char *string);
/* A label inside a '#' comment of a data file, on one line. */
void rcdPlotText_Comment(rcdPlotText *text, const char *string);
/* A curve's title: its label, else the fallback, else its number. */
void rcdPlotText_CurveTitle(rcdPlotText *text, const char *label, const char *fallback, int index);

/* Names end up in file names and inside gnuplot strings: letters, digits,
 * '_', '-' and '.', not first (a leading dot would hide the files). */
bool rcdPlot_ValidName(const char *name);
/* DIRECTORY/PREFIXNAMESUFFIX, malloc'd; NULL without memory. */
char *rcdPlot_PathJoin(const char *directory, const char *prefix, const char *name, const char *suffix);
rcdStatus rcdPlot_CheckDirectory(const char *figure, const char *directory, rcdPlotReport *report);
/* A folder, a valid name and, if given, a non-empty gnuplot program. */
rcdStatus rcdPlot_CheckDef(const rcdFigureDef *def, const char *name, rcdPlotReport *report);
/* Runs gnuplot on NAME.gp in def->directory; its last line of output in
 * the message when it fails. */
rcdStatus rcdPlot_RunGnuplot(const rcdFigureDef *def, const char *name, rcdPlotReport *report);
/* Writes NAME.dat, then NAME.gp, then draws (when def->render). Frees both
 * texts. */
rcdStatus rcdPlot_Finish(const rcdFigureDef *def, const char *name, rcdPlotText *data, rcdPlotText *script,
                         rcdPlotReport *report);

/* The requested size, or the fallback where it is not positive. */
int rcdPlot_Size(int requested, int fallback);
/* A script's head: what it draws, who wrote it, its data file, size, font
 * and the eight line types (the article's curves: black and red first). */
void rcdPlot_ScriptBegin(rcdPlotText *gp, const char *writer, double point_size, const char *name, const char *what,
                         int width, int height);
/* The loop that draws both formats from one copy of the plotting commands
 * (`reset` keeps the two passes alike: it leaves terminal, output,
 * encoding and line types); close it with rcdPlot_OutputsClose. */
void rcdPlot_OutputsOpen(rcdPlotText *gp, const char *name);
void rcdPlot_OutputsClose(rcdPlotText *gp);
/* A panel's label above the frame's top left corner, where no data can be. */
void rcdPlot_PanelLabel(rcdPlotText *gp, const char *label);
/* A tic step giving at most about ten tics over span. */
double rcdPlot_NiceStep(double span);

#endif
