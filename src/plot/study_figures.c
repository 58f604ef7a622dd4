/* The study's figures over the (mu_s, mu_r) grid (study_figures.h). Maps are
 * drawn cell by cell and their contour lines are traced here (marching
 * squares) rather than by gnuplot's pm3d and contour, which give up on a
 * whole grid when one case is missing. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "plot/plot.h"
#include "rollcd/study_figures.h"

/* ------------------------------------------------------------- checks */

static rcdStatus check_common(const rcdFigureDef *def, const char *name, const rcdStudyGrid *grid,
                              const rcdStudyQuantity *quantity, rcdPlotReport *report) {
    const rcdStatus status = rcdPlot_CheckDef(def, name, report);
    if (status != RCD_OK) return status;
    if (!grid || grid->mu_s_count < 1 || grid->mu_r_count < 1 || !grid->mu_s || !grid->mu_r)
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no grid", name);
    for (int i = 0; i < grid->mu_s_count; i++)
        if (!isfinite(grid->mu_s[i]) || (i > 0 && !(grid->mu_s[i] > grid->mu_s[i - 1])))
            return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': mu_s is not ascending", name);
    for (int j = 0; j < grid->mu_r_count; j++)
        if (!isfinite(grid->mu_r[j]) || (j > 0 && !(grid->mu_r[j] > grid->mu_r[j - 1])))
            return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': mu_r is not ascending", name);
    if (!quantity || !quantity->value || !quantity->key)
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no quantity", name);
    const int n = grid->mu_s_count * grid->mu_r_count;
    int finite = 0;
    for (int k = 0; k < n; k++) finite += isfinite(quantity->value[k]) ? 1 : 0;
    if (finite == 0)
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': %s has no value in the grid", name,
                    quantity->key);
    return RCD_OK;
}

static double at(const rcdStudyQuantity *q, const rcdStudyGrid *g, int i, int j) {
    return q && q->value ? q->value[i * g->mu_r_count + j] : NAN;
}

static double error_at(const rcdStudyQuantity *q, const rcdStudyGrid *g, int i, int j) {
    return q && q->error ? q->error[i * g->mu_r_count + j] : NAN;
}

/* The cases with a value on a cut: along mu_s at the mu_r of index
 * `fixed`, or along mu_r at the mu_s of index `fixed`. */
static int cut_points(const rcdStudyQuantity *q, const rcdStudyGrid *g, bool along_mu_s, int fixed) {
    const int count = along_mu_s ? g->mu_s_count : g->mu_r_count;
    int points = 0;
    for (int k = 0; k < count; k++) points += isfinite(along_mu_s ? at(q, g, k, fixed) : at(q, g, fixed, k));
    return points;
}

/* Whether a cut has a value. gnuplot refuses a plot whose curves are all
 * undefined, which a study still running has on its cuts. */
static bool cut_filled(const rcdStudyQuantity *q, const rcdStudyGrid *g, bool along_mu_s, int fixed) {
    return cut_points(q, g, along_mu_s, fixed) > 0;
}

/* Cell edges: halfway to the neighbours, half a spacing past the ends. */
static void cell(const double *values, int count, int k, double *low, double *high) {
    const double left = k > 0 ? values[k] - values[k - 1] : count > 1 ? values[1] - values[0] : 0.1;
    const double right = k + 1 < count ? values[k + 1] - values[k] : left;
    *low = values[k] - 0.5 * left;
    *high = values[k] + 0.5 * right;
}

/* -------------------------------------------------- contours (marching squares) */

/* The segments of value == level through the grid, each "x y level" twice
 * and a blank line; cells with a missing corner are left out. */
static int trace_level(rcdPlotText *f, const rcdStudyGrid *g, const rcdStudyQuantity *q, double level) {
    int segments = 0;
    for (int i = 0; i + 1 < g->mu_s_count; i++) {
        for (int j = 0; j + 1 < g->mu_r_count; j++) {
            /* Corners counter-clockwise from (i, j); edge k joins corners k
             * and k + 1. */
            const double x[4] = {g->mu_s[i], g->mu_s[i + 1], g->mu_s[i + 1], g->mu_s[i]};
            const double y[4] = {g->mu_r[j], g->mu_r[j], g->mu_r[j + 1], g->mu_r[j + 1]};
            const double v[4] = {at(q, g, i, j), at(q, g, i + 1, j), at(q, g, i + 1, j + 1), at(q, g, i, j + 1)};
            if (!isfinite(v[0]) || !isfinite(v[1]) || !isfinite(v[2]) || !isfinite(v[3])) continue;
            bool above[4];
            int crossings = 0;
            for (int k = 0; k < 4; k++) above[k] = v[k] >= level;
            double px[4], py[4];
            for (int k = 0; k < 4; k++) {
                const int m = (k + 1) % 4;
                if (above[k] == above[m]) continue;
                const double t = (level - v[k]) / (v[m] - v[k]);
                px[k] = x[k] + t * (x[m] - x[k]);
                py[k] = y[k] + t * (y[m] - y[k]);
                crossings++;
            }
            if (crossings == 0) continue;
            if (crossings == 2) {
                int ends[2], e = 0;
                for (int k = 0; k < 4; k++)
                    if (above[k] != above[(k + 1) % 4]) ends[e++] = k;
                rcdPlotText_Add(f, "%.10g %.10g %.10g\n%.10g %.10g %.10g\n\n", px[ends[0]], py[ends[0]], level, px[ends[1]],
                        py[ends[1]], level);
                segments++;
                continue;
            }
            /* A saddle: the two corners on the other side from the cell's
             * centre are each cut off across their two edges. */
            const bool centre = 0.25 * (v[0] + v[1] + v[2] + v[3]) >= level;
            for (int k = 0; k < 4; k++) {
                if (above[k] == centre) continue;
                const int before = (k + 3) % 4;
                rcdPlotText_Add(f, "%.10g %.10g %.10g\n%.10g %.10g %.10g\n\n", px[before], py[before], level, px[k], py[k],
                        level);
                segments++;
            }
        }
    }
    return segments;
}

/* The spacing of a map's contour levels: about eight over span, rounded to
 * 1, 2 or 5 times a power of ten (tics are rcdPlot_NiceStep's). */
static double contour_step(double span) {
    if (!(span > 0.0)) return 1.0;
    const double raw = span / 8.0, magnitude = pow(10.0, floor(log10(raw))), r = raw / magnitude;
    return magnitude * (r < 1.5 ? 1.0 : r < 3.5 ? 2.0 : r < 7.5 ? 5.0 : 10.0);
}

/* ----------------------------------------------------------------- maps */

rcdStatus rcdStudyFigure_Map(const rcdFigureDef *def, const char *name, const rcdStudyGrid *grid,
                             const rcdStudyQuantity *quantity, const rcdStudyQuantity *boundary,
                             const char *boundary_label, char *message, size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = quantity && quantity->key ? quantity->key : "map";
    rcdStatus status = check_common(def, name, grid, quantity, &report);
    if (status != RCD_OK) return status;
    if (grid->mu_s_count < 2 || grid->mu_r_count < 2)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': a map needs two values of mu_s and of mu_r at least", name);
    if (boundary && !boundary->value) boundary = NULL;
    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    const char *label = quantity->label ? quantity->label : quantity->key;
    rcdPlotText *f = &dat;
    rcdPlotText_Add(f, "# %s.dat: %s over the (mu_s, mu_r) grid of the study\n", name, quantity->key);
    rcdPlotText_Add(f, "# block 0, one row per case: mu_s mu_r %s %s_error %s mu_s_low mu_s_high mu_r_low mu_r_high\n",
            quantity->key, quantity->key, boundary ? boundary->key : "boundary");
    rcdPlotText_Add(f, "#   (the last four: the cell drawn; NaN: no value)\n");
    rcdPlotText_Add(f, "# block 1: contour lines of %s (x y level, two points a segment)\n", quantity->key);
    rcdPlotText_Add(f, "# block 2: the line %s = 0 (x y 0)\n", boundary ? boundary->key : "(none)");
    double low = INFINITY, high = -INFINITY;
    for (int i = 0; i < grid->mu_s_count; i++) {
        for (int j = 0; j < grid->mu_r_count; j++) {
            double xl, xh, yl, yh;
            cell(grid->mu_s, grid->mu_s_count, i, &xl, &xh);
            cell(grid->mu_r, grid->mu_r_count, j, &yl, &yh);
            const double row[9] = {grid->mu_s[i], grid->mu_r[j], at(quantity, grid, i, j),
                                   error_at(quantity, grid, i, j), at(boundary, grid, i, j), xl, xh, yl, yh};
            for (int c = 0; c < 9; c++) {
                if (c) rcdPlotText_Add(f, " ");
                rcdPlotText_Number(f, row[c]);
            }
            rcdPlotText_Add(f, "\n");
            if (isfinite(row[2])) {
                low = fmin(low, row[2]);
                high = fmax(high, row[2]);
            }
        }
    }
    rcdPlotText_Add(f, "\n\n# contour lines\n");
    int iso = 0;
    const double step = contour_step(high - low);
    if (high > low)
        for (double level = ceil(low / step) * step; level <= high + 1e-12 * step; level += step)
            iso += trace_level(f, grid, quantity, fabs(level) < 1e-12 * step ? 0.0 : level);
    /* A block gnuplot can index even when it is empty. */
    if (iso == 0) rcdPlotText_Add(f, "NaN NaN NaN\n");
    rcdPlotText_Add(f, "\n\n# zero line of %s\n", boundary ? boundary->key : "(none)");
    const int zero = boundary ? trace_level(f, grid, boundary, 0.0) : 0;
    if (zero == 0) rcdPlotText_Add(f, "NaN NaN NaN\n");

    double xl, xh, yl, yh, ignored;
    cell(grid->mu_s, grid->mu_s_count, 0, &xl, &ignored);
    cell(grid->mu_s, grid->mu_s_count, grid->mu_s_count - 1, &ignored, &xh);
    cell(grid->mu_r, grid->mu_r_count, 0, &yl, &ignored);
    cell(grid->mu_r, grid->mu_r_count, grid->mu_r_count - 1, &ignored, &yh);
    char what[256];
    snprintf(what, sizeof what, "map of %s over (mu_s, mu_r)%s (Estrada et al. 2008, study figures)", quantity->key,
             boundary ? " with its phase boundary" : "");
    rcdPlotText *g = &gp;
    rcdPlot_ScriptBegin(g, "rollcd sweep", 0.7, name, what, rcdPlot_Size(def->width, 760), rcdPlot_Size(def->height, 620));
    rcdPlotText_Add(g, "iso_colour = '#303030'; iso_width = 0.8\n");
    rcdPlotText_Add(g, "boundary_colour = '#d62728'; boundary_width = 3\n");
    rcdPlot_OutputsOpen(g, name);
    /* Viridis: ordered in lightness, readable in grey. */
    rcdPlotText_Add(g, "set palette defined (0 '#440154', 1 '#3b528b', 2 '#21918c', 3 '#5ec962', 4 '#fde725')\n");
    /* The title names the quantity; the study's name goes small in a
     * corner, and the right margin leaves room for the colour bar's label
     * (it was clipped at the image's edge). */
    char title[256];
    snprintf(title, sizeof title, "%s over (μ_s, μ_r)", label);
    rcdPlotText_Add(g, "set title ");
    rcdPlotText_Quoted(g, title);
    rcdPlotText_Add(g, "\n");
    if (grid->title) {
        rcdPlotText_Add(g, "set label 2 ");
        rcdPlotText_Quoted(g, grid->title);
        rcdPlotText_Add(g, " at screen 0.99, screen 0.02 right noenhanced font ',9'\n");
    }
    rcdPlotText_Add(g, "set rmargin 12\n");
    rcdPlotText_Add(g, "set xlabel 'μ_s'\nset ylabel 'μ_r'\nset cblabel ");
    rcdPlotText_Quoted(g, label);
    rcdPlotText_Add(g, "\nset xrange [%.10g:%.10g]\nset yrange [%.10g:%.10g]\n", xl, xh, yl, yh);
    rcdPlotText_Add(g, "set key below\nset tics out\n");
    rcdPlotText_Add(g, "plot datafile index 0 using 1:2:6:7:8:9:3 with boxxyerror fs solid 1.0 noborder lc palette notitle");
    if (iso > 0) rcdPlotText_Add(g, ", \\\n     datafile index 1 using 1:2 with lines lc rgb iso_colour lw iso_width notitle");
    if (zero > 0) {
        rcdPlotText_Add(g, ", \\\n     datafile index 2 using 1:2 with lines lc rgb boundary_colour lw boundary_width title ");
        rcdPlotText_Quoted(g, boundary_label ? boundary_label : "0");
    }
    rcdPlotText_Add(g, "\n");
    rcdPlot_OutputsClose(g);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
}

/* ----------------------------------------------------------------- cuts */

/* The cuts to draw (along mu_s at each mu_r if along_mu_s, else along mu_r
 * at each mu_s): those with a value, at most `wanted` (<= 0: 7) spread
 * evenly over them. Indices go into `indices`; returns their count. */
static int spread_cuts(const rcdStudyGrid *grid, const rcdStudyQuantity *quantity, bool along_mu_s, int wanted,
                       int *indices) {
    if (wanted <= 0) wanted = 7;
    const int total = along_mu_s ? grid->mu_r_count : grid->mu_s_count;
    int filled = 0;
    for (int k = 0; k < total; k++)
        if (cut_filled(quantity, grid, along_mu_s, k)) indices[filled++] = k;
    if (filled <= wanted) return filled;
    const double stride = wanted > 1 ? (double)(filled - 1) / (wanted - 1) : 0.0;
    int count = 0; /* picks in place: the k-th pick is at position >= k */
    for (int k = 0; k < wanted; k++) {
        const int index = indices[lround(k * stride)];
        if (count == 0 || indices[count - 1] != index) indices[count++] = index;
    }
    return count;
}

/* One curve: along mu_s at mu_r[fixed] (along_mu_s) or along mu_r at
 * mu_s[fixed]; "abscissa value error" rows. A case without a value has no
 * row, so that the line joins its neighbours: a NaN row would break it, and
 * a study still running, its cases every few grid steps, would draw
 * scattered points. */
static void write_cut(rcdPlotText *f, const rcdStudyGrid *grid, const rcdStudyQuantity *quantity, bool along_mu_s,
                      int fixed, int block) {
    rcdPlotText_Add(f, "%s# block %d: %s = %.10g\n", block ? "\n\n" : "", block, along_mu_s ? "mu_r" : "mu_s",
            along_mu_s ? grid->mu_r[fixed] : grid->mu_s[fixed]);
    const int count = along_mu_s ? grid->mu_s_count : grid->mu_r_count;
    for (int k = 0; k < count; k++) {
        const int i = along_mu_s ? k : fixed, j = along_mu_s ? fixed : k;
        if (!isfinite(at(quantity, grid, i, j))) continue;
        rcdPlotText_Add(f, "%.10g ", along_mu_s ? grid->mu_s[i] : grid->mu_r[j]);
        rcdPlotText_Number(f, at(quantity, grid, i, j));
        rcdPlotText_Add(f, " ");
        rcdPlotText_Number(f, error_at(quantity, grid, i, j));
        rcdPlotText_Add(f, "\n");
    }
}

rcdStatus rcdStudyFigure_Cuts(const rcdFigureDef *def, const char *name, const rcdStudyGrid *grid,
                              const rcdStudyQuantity *quantity, int max_curves, char *message,
                              size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = "cuts";
    rcdStatus status = check_common(def, name, grid, quantity, &report);
    if (status != RCD_OK) return status;
    const bool panel_a = grid->mu_s_count >= 2, panel_b = grid->mu_r_count >= 2;
    if (!panel_a && !panel_b)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': a cut needs two values of mu_s or of mu_r at least", name);
    int *along_s = malloc((size_t)grid->mu_r_count * sizeof *along_s);
    int *along_r = malloc((size_t)grid->mu_s_count * sizeof *along_r);
    if (!along_s || !along_r) {
        free(along_s);
        free(along_r);
        return rcdPlot_Fail(&report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    }
    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    /* Curves of (a) run along mu_s, one per chosen mu_r; (b) the other way. */
    const int curves_a = panel_a ? spread_cuts(grid, quantity, true, max_curves, along_s) : 0;
    const int curves_b = panel_b ? spread_cuts(grid, quantity, false, max_curves, along_r) : 0;
    const char *label = quantity->label ? quantity->label : quantity->key;
    rcdPlotText *f = &dat;
    rcdPlotText_Add(f, "# %s.dat: %s against mu_s at fixed mu_r (blocks 0..%d) and against mu_r at fixed mu_s "
               "(blocks %d..%d)\n",
            name, quantity->key, curves_a - 1, curves_a, curves_a + curves_b - 1);
    rcdPlotText_Add(f, "# columns: abscissa (mu_s or mu_r) %s %s_error; cases without a value left out. Blocks two "
               "blank lines apart (gnuplot index).\n",
            quantity->key, quantity->key);
    int block = 0;
    for (int c = 0; c < curves_a; c++) write_cut(f, grid, quantity, true, along_s[c], block++);
    for (int c = 0; c < curves_b; c++) write_cut(f, grid, quantity, false, along_r[c], block++);
    rcdPlotText *g = &gp;
    const int panels = (curves_a > 0 ? 1 : 0) + (curves_b > 0 ? 1 : 0);
    char what[192];
    snprintf(what, sizeof what, "%s against mu_s at fixed mu_r and against mu_r at fixed mu_s (Estrada et al. "
                                "2008, Fig. 7)",
             quantity->key);
    rcdPlot_ScriptBegin(g, "rollcd sweep", 0.7, name, what, rcdPlot_Size(def->width, panels == 2 ? 1200 : 640), rcdPlot_Size(def->height, 520));
    rcdPlot_OutputsOpen(g, name);
    /* Room above each frame for its panel label, "(a)", "(b)". */
    if (panels == 2) rcdPlotText_Add(g, "set multiplot layout 1,2\nset tmargin 3\n");
    rcdPlotText_Add(g, "set grid\nset key top left\nset offsets graph 0.04, graph 0.04, 0, 0\nset ylabel ");
    rcdPlotText_Quoted(g, label);
    rcdPlotText_Add(g, "\n");
    block = 0;
    for (int panel = 0; panel < 2; panel++) {
        const int curves = panel == 0 ? curves_a : curves_b;
        if (curves == 0) continue;
        if (panels == 2)
            rcdPlotText_Add(g, "set label 1 '(%c)' at graph 0, graph 1 offset character -2, character 1 front\n",
                    panel == 0 ? 'a' : 'b');
        rcdPlotText_Add(g, "set xlabel '%s'\nplot", panel == 0 ? "μ_s" : "μ_r");
        for (int c = 0; c < curves; c++) {
            const double fixed = panel == 0 ? grid->mu_r[along_s[c]] : grid->mu_s[along_r[c]];
            rcdPlotText_Add(g, "%s datafile index %d using 1:2:3 with yerrorlines lt %d title '%s = %.4g'",
                    c ? ", \\\n    " : "", block++, c + 1, panel == 0 ? "μ_r" : "μ_s", fixed);
        }
        rcdPlotText_Add(g, "\n");
    }
    if (panels == 2) rcdPlotText_Add(g, "unset multiplot\n");
    rcdPlot_OutputsClose(g);
    free(along_s);
    free(along_r);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
}

/* ------------------------------------------------------ partial coefficients */

static int nearest(const double *values, int count, double wanted) {
    int best = 0;
    for (int k = 1; k < count; k++)
        if (fabs(values[k] - wanted) < fabs(values[best] - wanted)) best = k;
    return best;
}

/* Which panels can be drawn: (a) along mu_r at mu_s[fixed_s], (b) along
 * mu_s at mu_r[fixed_r], each once some quantity has two cases on it. A
 * panel of one case has no abscissa range (gnuplot refuses it) and shows
 * no trend: a study of chosen pairs has at most one case on most cuts. A
 * panel left out keeps its block in the data. */
static void partial_panels(const rcdStudyGrid *grid, const rcdStudyQuantity *parts, int part_count,
                           const rcdStudyQuantity *total, int fixed_s, int fixed_r, bool *panel_a, bool *panel_b) {
    *panel_a = *panel_b = false;
    for (int p = -1; p < part_count; p++) {
        const rcdStudyQuantity *q = p < 0 ? total : &parts[p];
        *panel_a = *panel_a || cut_points(q, grid, false, fixed_s) >= 2;
        *panel_b = *panel_b || cut_points(q, grid, true, fixed_r) >= 2;
    }
}

rcdStatus rcdStudyFigure_Partial(const rcdFigureDef *def, const char *name, const rcdStudyGrid *grid,
                                 const rcdStudyQuantity *parts, int part_count, const rcdStudyQuantity *total,
                                 double at_mu_s, double at_mu_r, char *message, size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = "partial_coefficients";
    if (!parts || part_count < 1 || part_count > 8)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': 1 to 8 parts needed", name);
    rcdStatus status = check_common(def, name, grid, &parts[0], &report);
    if (status != RCD_OK) return status;
    for (int p = 0; p < part_count; p++)
        if (!parts[p].value || !parts[p].key)
            return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': part %d has no values", name,
                        p);
    if (grid->mu_r_count < 2 && grid->mu_s_count < 2)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': needs two values of mu_s or of mu_r at least", name);
    const int fixed_s = nearest(grid->mu_s, grid->mu_s_count, at_mu_s);
    const int fixed_r = nearest(grid->mu_r, grid->mu_r_count, at_mu_r);
    bool panel_a, panel_b;
    partial_panels(grid, parts, part_count, total, fixed_s, fixed_r, &panel_a, &panel_b);
    if (!panel_a && !panel_b)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': fewer than two cases on the cut at mu_s = %.4g and on the one at mu_r = %.4g", name,
                    grid->mu_s[fixed_s], grid->mu_r[fixed_r]);
    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    rcdPlotText *f = &dat;
    rcdPlotText_Add(f, "# %s.dat: partial friction coefficients (Estrada et al. 2008, Fig. 9)\n", name);
    rcdPlotText_Add(f, "# block 0: against mu_r at mu_s = %.10g; block 1: against mu_s at mu_r = %.10g\n",
            grid->mu_s[fixed_s], grid->mu_r[fixed_r]);
    rcdPlotText_Add(f, "# (cases without a value left out) columns: abscissa");
    for (int p = 0; p < part_count; p++) rcdPlotText_Add(f, " %s %s_error", parts[p].key, parts[p].key);
    rcdPlotText_Add(f, " %s %s_error\n", total && total->key ? total->key : "total", total && total->key ? total->key : "total");
    for (int panel = 0; panel < 2; panel++) {
        if (panel) rcdPlotText_Add(f, "\n\n");
        rcdPlotText_Add(f, "# block %d\n", panel);
        const int count = panel == 0 ? grid->mu_r_count : grid->mu_s_count;
        for (int k = 0; k < count; k++) {
            const int i = panel == 0 ? fixed_s : k, j = panel == 0 ? k : fixed_r;
            /* A case without any value has no row, as in the cuts. */
            bool any = isfinite(at(total, grid, i, j));
            for (int p = 0; p < part_count && !any; p++) any = isfinite(at(&parts[p], grid, i, j));
            if (!any) continue;
            rcdPlotText_Add(f, "%.10g", panel == 0 ? grid->mu_r[j] : grid->mu_s[i]);
            for (int p = 0; p < part_count; p++) {
                rcdPlotText_Add(f, " ");
                rcdPlotText_Number(f, at(&parts[p], grid, i, j));
                rcdPlotText_Add(f, " ");
                rcdPlotText_Number(f, error_at(&parts[p], grid, i, j));
            }
            rcdPlotText_Add(f, " ");
            rcdPlotText_Number(f, at(total, grid, i, j));
            rcdPlotText_Add(f, " ");
            rcdPlotText_Number(f, error_at(total, grid, i, j));
            rcdPlotText_Add(f, "\n");
        }
    }
    rcdPlotText *g = &gp;
    const int panels = (panel_a ? 1 : 0) + (panel_b ? 1 : 0);
    rcdPlot_ScriptBegin(g, "rollcd sweep", 0.7, name, "partial friction coefficients of the contact classes (Estrada et al. 2008, Fig. 9)",
                 rcdPlot_Size(def->width, panels == 2 ? 1200 : 640), rcdPlot_Size(def->height, 520));
    rcdPlot_OutputsOpen(g, name);
    if (panels == 2) rcdPlotText_Add(g, "set multiplot layout 1,2\n");
    rcdPlotText_Add(g, "set grid\nset key top left\nset offsets graph 0.04, graph 0.04, 0, 0\nset ylabel 'μ^* and its parts'\n");
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 0 ? !panel_a : !panel_b) continue;
        if (panels == 2)
            rcdPlotText_Add(g, "set label 1 '(%c)' at graph 0, graph 1 offset character -2, character 1 front\n",
                    panel == 0 ? 'a' : 'b');
        rcdPlotText_Add(g, "set xlabel '%s'\nset title '%s = %.4g'\nplot", panel == 0 ? "μ_r" : "μ_s",
                panel == 0 ? "μ_s" : "μ_r", panel == 0 ? grid->mu_s[fixed_s] : grid->mu_r[fixed_r]);
        for (int p = 0; p < part_count; p++) {
            rcdPlotText_Add(g, "%s datafile index %d using 1:%d:%d with yerrorlines lt %d title ", p ? ", \\\n    " : "",
                    panel, 2 + 2 * p, 3 + 2 * p, p + 2);
            rcdPlotText_Quoted(g, parts[p].label ? parts[p].label : parts[p].key);
        }
        if (total && total->value) {
            rcdPlotText_Add(g, ", \\\n     datafile index %d using 1:%d:%d with yerrorlines lt 1 lw 2.5 title ", panel,
                    2 + 2 * part_count, 3 + 2 * part_count);
            rcdPlotText_Quoted(g, total->label ? total->label : total->key);
        }
        rcdPlotText_Add(g, "\n");
    }
    if (panels == 2) rcdPlotText_Add(g, "unset multiplot\n");
    rcdPlot_OutputsClose(g);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
}

/* ------------------------------------------------------------ all of them */

static bool has_value(const rcdStudyGrid *grid, const rcdStudyQuantity *q) {
    if (!q || !q->value) return false;
    for (int k = 0; k < grid->mu_s_count * grid->mu_r_count; k++)
        if (isfinite(q->value[k])) return true;
    return false;
}

rcdStatus rcdStudyFigure_RenderAll(const rcdFigureDef *def, const rcdStudyFigureSet *set, int *figure_count,
                                   char *message, size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (figure_count) *figure_count = 0;
    if (!def || !def->directory || !set)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "study figures: no folder or set");
    if (mkdir(def->directory, 0777) != 0 && errno != EEXIST)
        return rcdPlot_Fail(&report, RCD_ERR_IO, "study figures: cannot create '%s': %s", def->directory,
                    strerror(errno));
    const rcdStudyGrid *grid = &set->grid;
    const bool maps = grid->mu_s_count >= 2 && grid->mu_r_count >= 2;
    const bool cuts = grid->mu_s_count >= 2 || grid->mu_r_count >= 2;
    rcdStatus first = RCD_OK;
    char one[1024];
    int drawn = 0;
#define DRAW(call)                                                                                                 \
    do {                                                                                                           \
        const rcdStatus s_ = (call);                                                                               \
        if (s_ == RCD_OK) drawn++;                                                                                 \
        else if (first == RCD_OK) {                                                                                \
            first = s_;                                                                                            \
            if (message && message_size) snprintf(message, message_size, "%s", one);                               \
        }                                                                                                          \
    } while (0)
    const rcdStudyQuantity *k = has_value(grid, set->k) ? set->k : NULL;
    if (maps && has_value(grid, set->mu_star))
        DRAW(rcdStudyFigure_Map(def, "mu_star_map", grid, set->mu_star, k, "k = 0 (sliding | rolling)", one,
                                sizeof one));
    if (cuts && has_value(grid, set->mu_star))
        DRAW(rcdStudyFigure_Cuts(def, "mu_star_cuts", grid, set->mu_star, 7, one, sizeof one));
    bool partial_a = false, partial_b = false;
    if (cuts && set->partial && set->partial_count > 0)
        partial_panels(grid, set->partial, set->partial_count, set->mu_star,
                       nearest(grid->mu_s, grid->mu_s_count, set->partial_mu_s),
                       nearest(grid->mu_r, grid->mu_r_count, set->partial_mu_r), &partial_a, &partial_b);
    if (partial_a || partial_b)
        DRAW(rcdStudyFigure_Partial(def, "partial_coefficients", grid, set->partial, set->partial_count,
                                    set->mu_star, set->partial_mu_s, set->partial_mu_r, one, sizeof one));
    if (maps && k) DRAW(rcdStudyFigure_Map(def, "k_map", grid, k, k, "k = 0", one, sizeof one));
    if (maps && has_value(grid, set->nu))
        DRAW(rcdStudyFigure_Map(def, "nu_map", grid, set->nu, NULL, NULL, one, sizeof one));
    if (maps && has_value(grid, set->nu_star))
        DRAW(rcdStudyFigure_Map(def, "nu_star_map", grid, set->nu_star, NULL, NULL, one, sizeof one));
    if (maps && has_value(grid, set->xi0))
        DRAW(rcdStudyFigure_Map(def, "xi0_map", grid, set->xi0, NULL, NULL, one, sizeof one));
#undef DRAW
    if (figure_count) *figure_count = drawn;
    return first;
}
