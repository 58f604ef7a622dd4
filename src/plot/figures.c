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

#include "plot/plot.h"
#include "rollcd/figures.h"

rcdFigureDef rcdDefaultFigureDef(void) {
    return (rcdFigureDef){.directory = ".", .gnuplot = NULL, .render = true, .width = 0, .height = 0};
}

rcdStatus rcdFigure_Render(const rcdFigureDef *def, const char *name, char *message,
                           size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure: no name given");
    rcdStatus status = rcdPlot_CheckDef(def, name, &report);
    if (status == RCD_OK) status = rcdPlot_CheckDirectory(name, def->directory, &report);
    if (status == RCD_OK) status = rcdPlot_RunGnuplot(def, name, &report);
    return status;
}

/* ------------------------------------------------------------ checks */

static rcdStatus check_count(rcdPlotReport *report, const char *figure, int count) {
    if (count < 1)
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': nothing to draw", figure);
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
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = "strain_series";
    rcdStatus status = rcdPlot_CheckDef(def, name, &report);
    if (status != RCD_OK) return status;
    if (!series && series_count > 0)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no series array", name);
    if ((status = check_count(&report, name, series_count)) != RCD_OK) return status;

    bool any_ratio = false, any_mu = false, any_volume = false;
    for (int s = 0; s < series_count; s++) {
        const rcdStrainSeries *one = &series[s];
        int bad = 0;
        if (one->count < 1 || !one->strain)
            return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': series %d has no strain", name, s);
        if (!all_finite(one->strain, one->count, &bad))
            return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': series %d: strain[%d] is not finite",
                        name, s, bad);
        any_ratio |= count_finite(one->wall_ratio, one->count) > 0;
        any_mu |= count_finite(one->mu_star, one->count) > 0;
        any_volume |= count_finite(one->volume, one->count) > 0;
    }
    if (!any_ratio && !any_mu && !any_volume)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': no series has a finite wall ratio, mu* or volume", name);

    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    rcdPlotText_Add(&dat, "# %s.dat: shear test time series (Estrada et al. 2008, Fig. 5)\n", name);
    rcdPlotText_Add(&dat, "# columns: gamma = x_wall/y_wall [-]  wall_ratio = tau_wall/sigma_wall [-]  "
                   "mu_star = tau/sigma_yy [-]  volume = V/<d>^2 [-]\n");
    rcdPlotText_Add(&dat, "# NaN: not recorded. One block per series, two blank lines apart (gnuplot index).\n");
    for (int s = 0; s < series_count; s++) {
        const rcdStrainSeries *one = &series[s];
        if (s > 0) rcdPlotText_Add(&dat, "\n\n");
        rcdPlotText_Add(&dat, "# series %d: ", s);
        rcdPlotText_Comment(&dat, one->label ? one->label : "");
        rcdPlotText_Add(&dat, "\n");
        for (int k = 0; k < one->count; k++) {
            double row[4] = {one->strain[k], one->wall_ratio ? one->wall_ratio[k] : NAN,
                             one->mu_star ? one->mu_star[k] : NAN, one->volume ? one->volume[k] : NAN};
            rcdPlotText_Row(&dat, 4, row);
        }
    }

    bool top = any_ratio || any_mu;
    int panels = (top ? 1 : 0) + (any_volume ? 1 : 0);
    rcdPlot_ScriptBegin(&gp, "rollcd", 0.6, name, "shear ratio and volume against shear strain (Estrada et al. 2008, Fig. 5)",
             rcdPlot_Size(def->width, 800), rcdPlot_Size(def->height, panels == 2 ? 800 : 500));
    rcdPlot_OutputsOpen(&gp, name);
    if (panels == 2) rcdPlotText_Add(&gp, "set multiplot layout 2,1\n");
    rcdPlotText_Add(&gp, "set xlabel 'γ'\nset key tmargin center horizontal\nset grid\n");
    if (top) {
        if (panels == 2) rcdPlot_PanelLabel(&gp, "(a)");
        rcdPlotText_Add(&gp, "set ylabel '%s'\n",
                 any_ratio && any_mu ? "τ_{wall}/σ_{wall}, μ^*" : any_ratio ? "τ_{wall}/σ_{wall}" : "μ^*");
        rcdPlotText_Add(&gp, "plot");
        const char *separator = " ";
        for (int s = 0; s < series_count; s++) {
            const rcdStrainSeries *one = &series[s];
            bool label = one->label && one->label[0];
            if (count_finite(one->wall_ratio, one->count) > 0) {
                rcdPlotText_Add(&gp, "%sdatafile index %d using 1:2 with lines lt %d title ", separator, s, s + 1);
                if (label) rcdPlotText_Quoted(&gp, one->label);
                else rcdPlotText_Add(&gp, "'τ_{wall}/σ_{wall}'");
                separator = ", \\\n     ";
            }
            if (count_finite(one->mu_star, one->count) > 0) {
                rcdPlotText_Add(&gp, "%sdatafile index %d using 1:3 with lines lt %d dt 2 title ", separator, s, s + 1);
                if (label && any_ratio) {
                    rcdPlotText_Add(&gp, "'μ^*: ' . ");
                    rcdPlotText_Quoted(&gp, one->label);
                } else if (label) {
                    rcdPlotText_Quoted(&gp, one->label);
                } else {
                    rcdPlotText_Add(&gp, "'μ^*'");
                }
                separator = ", \\\n     ";
            }
        }
        rcdPlotText_Add(&gp, "\n");
    }
    if (any_volume) {
        if (panels == 2) rcdPlot_PanelLabel(&gp, "(b)");
        rcdPlotText_Add(&gp, "set ylabel 'V/⟨d⟩^2'\n");
        rcdPlotText_Add(&gp, "plot");
        const char *separator = " ";
        for (int s = 0; s < series_count; s++) {
            const rcdStrainSeries *one = &series[s];
            if (count_finite(one->volume, one->count) == 0) continue;
            rcdPlotText_Add(&gp, "%sdatafile index %d using 1:4 with lines lt %d title ", separator, s, s + 1);
            rcdPlotText_CurveTitle(&gp, one->label, "V/⟨d⟩^2", s);
            separator = ", \\\n     ";
        }
        rcdPlotText_Add(&gp, "\n");
    }
    if (panels == 2) rcdPlotText_Add(&gp, "unset multiplot\n");
    rcdPlot_OutputsClose(&gp);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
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
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = "displacement_profile";
    rcdStatus status = rcdPlot_CheckDef(def, name, &report);
    if (status != RCD_OK) return status;
    if (!curves && curve_count > 0)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no curve array", name);
    if ((status = check_count(&report, name, curve_count)) != RCD_OK) return status;

    double x_low = 0.0, x_high = 1.0, y_low = 0.0, y_high = 1.0;
    int *drawn = calloc((size_t)(curve_count > 0 ? curve_count : 1), sizeof *drawn);
    if (!drawn) return rcdPlot_Fail(&report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    int total = 0;
    for (int c = 0; c < curve_count; c++) {
        const rcdProfileCurve *curve = &curves[c];
        if (curve->count < 1 || (!curve->bins && (!curve->position || !curve->displacement))) {
            free(drawn);
            return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d has no points", name, c);
        }
        for (int k = 0; k < curve->count; k++) {
            double y, x;
            if (!profile_point(curve, k, &y, &x)) continue;
            if (!isfinite(y)) {
                free(drawn);
                return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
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
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no finite displacement", name);
    }

    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    rcdPlotText_Add(&dat, "# %s.dat: mean horizontal displacement profiles (Estrada et al. 2008, Fig. 6)\n", name);
    rcdPlotText_Add(&dat, "# columns: y_over_ywall = (y - y_bottom)/(y_wall - y_bottom) [-]  "
                   "x_over_xwall = <x>/x_wall [-]\n");
    rcdPlotText_Add(&dat, "# One block per curve, two blank lines apart (gnuplot index); empty bins left out.\n");
    for (int c = 0; c < curve_count; c++) {
        if (c > 0) rcdPlotText_Add(&dat, "\n\n");
        rcdPlotText_Add(&dat, "# curve %d: ", c);
        rcdPlotText_Comment(&dat, curves[c].label ? curves[c].label : "");
        rcdPlotText_Add(&dat, "\n");
        for (int k = 0; k < curves[c].count; k++) {
            double row[2];
            if (profile_point(&curves[c], k, &row[0], &row[1])) rcdPlotText_Row(&dat, 2, row);
        }
    }

    double x_pad = 0.05 * (x_high - x_low), y_pad = 0.02 * (y_high - y_low);
    rcdPlot_ScriptBegin(&gp, "rollcd", 0.6, name, "displacement profiles <x>/x_wall against y/y_wall (Estrada et al. 2008, Fig. 6)",
             rcdPlot_Size(def->width, 600), rcdPlot_Size(def->height, 600));
    rcdPlotText_Add(&gp, "x_low = %.6g; x_high = %.6g; y_low = %.6g; y_high = %.6g\n", x_low - x_pad,
             x_high + x_pad, y_low - y_pad, y_high + y_pad);
    rcdPlot_OutputsOpen(&gp, name);
    rcdPlotText_Add(&gp, "set xlabel '⟨x⟩/x_{wall}'\nset ylabel 'y/y_{wall}'\n"
                  "set xrange [x_low:x_high]\nset yrange [y_low:y_high]\n"
                  "set size square\nset key top left\nset grid\n");
    rcdPlotText_Add(&gp, "plot x with lines dt 2 lc rgb 'gray50' title 'affine'");
    for (int c = 0; c < curve_count; c++) {
        if (drawn[c] == 0) continue;
        rcdPlotText_Add(&gp, ", \\\n     datafile index %d using 2:1 with linespoints lt %d title ", c, c + 1);
        rcdPlotText_CurveTitle(&gp, curves[c].label, curve_count == 1 ? "⟨x⟩/x_{wall}" : NULL, c);
    }
    rcdPlotText_Add(&gp, "\n");
    rcdPlot_OutputsClose(&gp);
    free(drawn);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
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
                               rcdPlotReport *report) {
    if (!packing) return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no packing", name);
    if (packing->disk_count < 0 ||
        (packing->disk_count > 0 && !packing->disks &&
         (!packing->x || !packing->y || !packing->radius)))
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no disk arrays", name);
    if (!(isfinite(packing->box_width) && packing->box_width > 0.0) || !isfinite(packing->bottom_wall_y) ||
        !isfinite(packing->top_wall_y))
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT,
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
            return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT,
                        "figure '%s': disk %d needs a finite position and radius > 0", name, k);
        if (!box->top_wall) box->top = fmax(box->top, y + r);
        box->reach = fmax(box->reach, r);
    }
    if (!(box->top > box->bottom)) box->top = box->bottom + box->width; /* no disk, no wall */
    return RCD_OK;
}

/* One disk and, when it crosses x = 0 or x = L, its periodic copy on the
 * other side; the plot clips both to the box. */
static void write_disks(rcdPlotText *dat, const rcdPackingFigure *packing, const Box *box, const bool *load) {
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
                rcdPlotText_Row(dat, 5, row);
            } else {
                double row[4] = {(x + shifts[s]) / box->unit, y / box->unit, r / box->unit,
                                 s > 0 ? 1.0 : 0.0};
                rcdPlotText_Row(dat, 4, row);
            }
        }
    }
}

static const char *length_label(const Box *box, bool x) {
    if (box->unit != 1.0) return x ? "x/⟨d⟩" : "y/⟨d⟩";
    return x ? "x" : "y";
}

static const char *length_unit_name(const Box *box) { return box->unit != 1.0 ? "<d>" : "length"; }

/* The frame follows the article's Fig. 4b: walls solid, periodic
 * boundaries dashed. gnuplot drops a circle whose centre is outside the x
 * range instead of clipping it, so the range reaches out to where the
 * periodic copies of disks and contacts end (two largest radii: no edge
 * clipping, whose antialiasing would leave specks), and white masks hide
 * all beyond x = 0 and x = L. */
static void gp_box(rcdPlotText *gp, const Box *box) {
    rcdPlotText_Add(gp, "set size ratio -1\nunset border\nset tics out nomirror\n");
    rcdPlotText_Add(gp, "set xrange [-x_reach:L + x_reach]\nset yrange [y_bottom - frame_margin:y_top + frame_margin]\n");
    rcdPlotText_Add(gp, "set xtics 0, x_step, L\n");
    rcdPlotText_Add(gp, "set object 1 rectangle from graph 0, graph 0 to first 0, graph 1 "
                 "fc rgb 'white' fs solid 1.0 noborder front\n");
    rcdPlotText_Add(gp, "set object 2 rectangle from first L, graph 0 to screen 1, graph 1 "
                 "fc rgb 'white' fs solid 1.0 noborder front\n");
    rcdPlotText_Add(gp, "set xlabel '%s'\nset ylabel '%s'\n", length_label(box, true), length_label(box, false));
    rcdPlotText_Add(gp, "set arrow 1 from 0, y_bottom to L, y_bottom nohead lw wall_width lc rgb 'black' front\n");
    if (box->top_wall)
        rcdPlotText_Add(gp, "set arrow 2 from 0, y_top to L, y_top nohead lw wall_width lc rgb 'black' front\n");
    rcdPlotText_Add(gp, "set arrow 3 from 0, y_bottom to 0, y_top nohead dt 2 lc rgb 'gray30' front\n");
    rcdPlotText_Add(gp, "set arrow 4 from L, y_bottom to L, y_top nohead dt 2 lc rgb 'gray30' front\n");
}

static int snapshot_height(const Box *box, int width) {
    double height_range = (box->top - box->bottom) * 1.04;
    long height = lround((width - 130) * height_range / box->width + 110);
    if (height < 250) height = 250;
    if (height > 4000) height = 4000;
    return (int)height;
}

static void gp_box_variables(rcdPlotText *gp, const Box *box) {
    rcdPlotText_Add(gp, "L = %.10g; y_bottom = %.10g; y_top = %.10g\n", box->width / box->unit,
             box->bottom / box->unit, box->top / box->unit);
    rcdPlotText_Add(gp, "x_reach = %.10g; x_step = %.10g\n", 2.2 * box->reach / box->unit,
             rcdPlot_NiceStep(box->width / box->unit));
    rcdPlotText_Add(gp, "frame_margin = 0.02 * (y_top - y_bottom)\nwall_width = 3\n");
}

rcdStatus rcdFigure_Packing(const rcdFigureDef *def, const char *name,
                            const rcdPackingFigure *packing, char *message, size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = "packing";
    rcdStatus status = rcdPlot_CheckDef(def, name, &report);
    if (status != RCD_OK) return status;
    Box box;
    if ((status = check_packing(packing, name, &box, &report)) != RCD_OK) return status;
    if ((status = check_count(&report, name, packing->disk_count)) != RCD_OK) return status;

    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    rcdPlotText_Add(&dat, "# %s.dat: packing snapshot (Estrada et al. 2008, Fig. 4a), %d disks\n", name,
             packing->disk_count);
    rcdPlotText_Add(&dat, "# box: periodic in x over [0, %.10g], walls at y = %.10g and %.10g [%s]%s\n",
             box.width / box.unit, box.bottom / box.unit, box.top / box.unit, length_unit_name(&box),
             box.top_wall ? "" : " (no top wall)");
    rcdPlotText_Add(&dat, "# columns: x [%s]  y [%s]  radius [%s]  image (1: periodic copy of a disk "
                   "crossing x = 0 or x = L)\n",
             length_unit_name(&box), length_unit_name(&box), length_unit_name(&box));
    write_disks(&dat, packing, &box, NULL);

    int width = rcdPlot_Size(def->width, 1000);
    rcdPlot_ScriptBegin(&gp, "rollcd", 0.6, name, "packing snapshot (Estrada et al. 2008, Fig. 4a)", width,
             rcdPlot_Size(def->height, snapshot_height(&box, width)));
    gp_box_variables(&gp, &box);
    rcdPlotText_Add(&gp, "disk_fill = '#c8d4e3'; disk_border = '#202020'\n");
    rcdPlot_OutputsOpen(&gp, name);
    gp_box(&gp, &box);
    rcdPlotText_Add(&gp, "plot datafile using 1:2:3 with circles fc rgb disk_fill "
                  "fs solid 1.0 border lc rgb disk_border lw 0.5 notitle\n");
    rcdPlot_OutputsClose(&gp);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
}

typedef struct NetworkData {
    Box box;
    double mean;    /* <f_n> used */
    double xi_max;  /* largest f_n / <f_n> */
    int load_count; /* load-carrying disks */
} NetworkData;

static rcdStatus check_network(const rcdNetworkFigure *network, const char *name, NetworkData *out,
                               rcdPlotReport *report) {
    if (!network) return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no network", name);
    rcdStatus status = check_packing(&network->packing, name, &out->box, report);
    if (status != RCD_OK) return status;
    const rcdContactSegments *segments = &network->segments;
    if (segments->count < 0 ||
        (segments->count > 0 && (!segments->x1 || !segments->y1 || !segments->x2 || !segments->y2 ||
                                 !segments->normal_force)))
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no segment arrays", name);
    if (network->packing.disk_count == 0 && segments->count == 0)
        return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': nothing to draw", name);
    double sum = 0.0, largest = 0.0;
    int positive = 0;
    for (int k = 0; k < segments->count; k++) {
        double f = segments->normal_force[k];
        if (!isfinite(segments->x1[k]) || !isfinite(segments->y1[k]) || !isfinite(segments->x2[k]) ||
            !isfinite(segments->y2[k]) || !(isfinite(f) && f >= 0.0))
            return rcdPlot_Fail(report, RCD_ERR_INVALID_ARGUMENT,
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

static void write_network(rcdPlotText *dat, const char *name, const char *what, const rcdNetworkFigure *network,
                          const NetworkData *data, const int *order) {
    const Box *box = &data->box;
    const char *unit = length_unit_name(box);
    rcdPlotText_Add(dat, "# %s.dat: %s (Estrada et al. 2008, Fig. 13)\n", name, what);
    rcdPlotText_Add(dat, "# box: periodic in x over [0, %.10g], walls at y = %.10g and %.10g [%s]\n",
             box->width / box->unit, box->bottom / box->unit, box->top / box->unit, unit);
    rcdPlotText_Add(dat, "# mean normal force <f_n> = %.10g [force]\n", data->mean);
    rcdPlotText_Add(dat, "# block 0 (index 0), disks: x [%s]  y [%s]  radius [%s]  load_carrying (0/1)  "
                  "image (1: periodic copy)\n",
             unit, unit, unit);
    write_disks(dat, &network->packing, box, network->load_carrying ? network->load_carrying : NULL);
    if (network->packing.disk_count == 0) rcdPlotText_Add(dat, "# (no disks)\n");
    rcdPlotText_Add(dat, "\n\n# block 1 (index 1), contacts by increasing f_n: x1 [%s]  y1 [%s]  x2 [%s]  y2 [%s]  "
                  "f_n [force]  xi = f_n/<f_n> [-]\n",
             unit, unit, unit, unit);
    const rcdContactSegments *s = &network->segments;
    for (int n = 0; n < s->count; n++) {
        int k = order ? order[n] : n;
        double row[6] = {s->x1[k] / box->unit, s->y1[k] / box->unit, s->x2[k] / box->unit,
                         s->y2[k] / box->unit, s->normal_force[k], s->normal_force[k] / data->mean};
        rcdPlotText_Row(dat, 6, row);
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
                                bool forces, rcdPlotReport *report) {
    rcdStatus status = rcdPlot_CheckDef(def, name, report);
    if (status != RCD_OK) return status;
    NetworkData data;
    if ((status = check_network(network, name, &data, report)) != RCD_OK) return status;

    /* The disk block always has the load column so that both network
     * figures share one data layout. */
    bool *load = NULL;
    if (!network->load_carrying && network->packing.disk_count > 0) {
        load = calloc((size_t)network->packing.disk_count, sizeof *load);
        if (!load) return rcdPlot_Fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    }
    rcdNetworkFigure with_load = *network;
    if (load) with_load.load_carrying = load;
    int *order = force_order(&network->segments);
    if (!order) {
        free(load);
        return rcdPlot_Fail(report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    }

    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    write_network(&dat, name, forces ? "normal force network" : "load-carrying network", &with_load, &data,
                  order);
    free(load);
    free(order);

    const Box *box = &data.box;
    int width = rcdPlot_Size(def->width, 1000);
    rcdPlot_ScriptBegin(&gp, "rollcd", 0.6, name,
             forces ? "normal forces, strong black and weak red (Estrada et al. 2008, Fig. 13b/d)"
                    : "load-carrying disks and contact network (Estrada et al. 2008, Fig. 13a/c)",
             width, rcdPlot_Size(def->height, snapshot_height(box, width) + 40));
    gp_box_variables(&gp, box);
    int disks = network->packing.disk_count, segments = network->segments.count;
    if (forces) {
        int classes = (int)ceil(data.xi_max / 0.25);
        if (classes < 1) classes = 1;
        if (classes > 60) classes = 60;
        rcdPlotText_Add(&gp, "fmean = %.10g  # <f_n>: strong (f_n > fmean) black, weak red\n", data.mean);
        rcdPlotText_Add(&gp, "strong_colour = 'black'; weak_colour = '#e01010'\n");
        rcdPlotText_Add(&gp, "width_at_mean = 1.5  # line width of f_n = <f_n>\n");
        rcdPlotText_Add(&gp, "width_step = 0.25    # widths come in classes of this much f_n/<f_n>\n");
        rcdPlotText_Add(&gp, "nclass = %d          # the last class takes all larger forces\n", classes);
        rcdPlotText_Add(&gp, "cls(xi) = (c = ceil(xi / width_step), c < 1 ? 1 : (c > nclass ? nclass : c))\n");
        rcdPlotText_Add(&gp, "# arrow styles 1..nclass are weak forces, nclass+1..2 nclass strong ones\n");
        rcdPlotText_Add(&gp, "style(f) = cls(f / fmean) + (f > fmean ? nclass : 0)\n");
        rcdPlotText_Add(&gp, "show_disks = 1; disk_outline = 'gray80'\n");
    } else {
        rcdPlotText_Add(&gp, "load_fill = 'gray60'; load_border = 'gray25'\n");
        rcdPlotText_Add(&gp, "other_fill = 'white'; other_border = 'gray70'\n");
        rcdPlotText_Add(&gp, "contact_colour = 'black'; contact_width = 1\n");
    }
    rcdPlot_OutputsOpen(&gp, name);
    gp_box(&gp, box);
    rcdPlotText_Add(&gp, "set key above horizontal\n");
    rcdPlotText_Add(&gp, "set style fill solid 1.0 border\n");
    if (forces)
        rcdPlotText_Add(&gp, "do for [k=1:nclass] {\n"
                      "    set style arrow k nohead lw k * width_step * width_at_mean lc rgb weak_colour\n"
                      "    set style arrow nclass + k nohead lw k * width_step * width_at_mean lc rgb strong_colour\n"
                      "}\n");
    const char *separator = "plot ";
    if (forces) {
        if (disks > 0) {
            rcdPlotText_Add(&gp, "%sdatafile index 0 using 1:2:(show_disks ? $3 : NaN) with circles "
                          "lc rgb disk_outline fs empty notitle",
                     separator);
            separator = ", \\\n     ";
        }
        if (segments > 0) {
            rcdPlotText_Add(&gp, "%sdatafile index 1 using 1:2:($3 - $1):($4 - $2):(style($5)) "
                          "with vectors arrowstyle variable notitle",
                     separator);
            separator = ", \\\n     ";
        }
        rcdPlotText_Add(&gp, "%sNaN with lines lw 2 lc rgb strong_colour title 'strong: f_n > ⟨f_n⟩', \\\n"
                      "     NaN with lines lw 2 lc rgb weak_colour title 'weak: f_n < ⟨f_n⟩'\n",
                 separator);
    } else {
        bool any_load = data.load_count > 0, any_other = data.load_count < disks;
        if (any_load) {
            rcdPlotText_Add(&gp, "%sdatafile index 0 using ($4 > 0 ? $1 : NaN):2:3 with circles fc rgb load_fill "
                          "fs solid 1.0 border lc rgb load_border lw 0.5 title 'load-carrying'",
                     separator);
            separator = ", \\\n     ";
        }
        if (any_other) {
            rcdPlotText_Add(&gp, "%sdatafile index 0 using ($4 > 0 ? NaN : $1):2:3 with circles fc rgb other_fill "
                          "fs solid 1.0 border lc rgb other_border lw 0.5 title 'other'",
                     separator);
            separator = ", \\\n     ";
        }
        if (segments > 0)
            rcdPlotText_Add(&gp, "%sdatafile index 1 using 1:2:($3 - $1):($4 - $2) with vectors nohead "
                          "lw contact_width lc rgb contact_colour title 'contacts'",
                     separator);
        rcdPlotText_Add(&gp, "\n");
    }
    rcdPlot_OutputsClose(&gp);
    return rcdPlot_Finish(def, name, &dat, &gp, report);
}

rcdStatus rcdFigure_LoadNetwork(const rcdFigureDef *def, const char *name,
                                const rcdNetworkFigure *network, char *message, size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    return network_figure(def, name ? name : "load_network", network, false, &report);
}

rcdStatus rcdFigure_ForceNetwork(const rcdFigureDef *def, const char *name,
                                 const rcdNetworkFigure *network, char *message, size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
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
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if ((int)quantity < 0 || quantity >= RCD_QUANTITY_COUNT)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure: unknown force quantity %d", (int)quantity);
    if (!name) name = names[quantity];
    rcdStatus status = rcdPlot_CheckDef(def, name, &report);
    if (status != RCD_OK) return status;
    if (!curves && curve_count > 0)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no curve array", name);
    if ((status = check_count(&report, name, curve_count)) != RCD_OK) return status;
    int positive_total = 0;
    for (int c = 0; c < curve_count; c++) {
        const rcdPdfCurve *curve = &curves[c];
        if (curve->bin_count < 1 || !curve->edges || !curve->density)
            return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d has no bins", name, c);
        for (int k = 0; k <= curve->bin_count; k++) {
            double e = curve->edges[k];
            if (!isfinite(e) || e < 0.0 || (k > 0 && !(e > curve->edges[k - 1])))
                return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                            "figure '%s': curve %d: edges must be finite, >= 0 and increasing (edge %d)",
                            name, c, k);
        }
        for (int k = 0; k < curve->bin_count; k++) {
            double p = curve->density[k];
            if (!(isfinite(p) && p >= 0.0))
                return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                            "figure '%s': curve %d: density[%d] must be finite and >= 0", name, c, k);
            positive_total += p > 0.0;
        }
    }
    if (positive_total == 0)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': every density is 0", name);

    Guides *guides = malloc((size_t)(curve_count > 0 ? curve_count : 1) * sizeof *guides);
    if (!guides) return rcdPlot_Fail(&report, RCD_ERR_OUT_OF_MEMORY, "figure '%s': out of memory", name);
    for (int c = 0; c < curve_count; c++) guides[c] = fit_guides(&curves[c]);

    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    rcdPlotText_Add(&dat, "# %s.dat: probability density of %s (Estrada et al. 2008, Fig. %s)\n", name,
             columns[quantity], figures[quantity]);
    rcdPlotText_Add(&dat, "# columns: x_lower [-]  x_upper [-]  x = %s at the bin's geometric centre (bins in "
                   "(0, 1]) or middle [-]  density [-]\n",
             columns[quantity]);
    rcdPlotText_Add(&dat, "# One block per curve, two blank lines apart (gnuplot index).\n");
    for (int c = 0; c < curve_count; c++) {
        const rcdPdfCurve *curve = &curves[c];
        if (c > 0) rcdPlotText_Add(&dat, "\n\n");
        rcdPlotText_Add(&dat, "# curve %d: ", c);
        rcdPlotText_Comment(&dat, curve->label ? curve->label : "");
        rcdPlotText_Add(&dat, "\n");
        if (guides[c].power)
            rcdPlotText_Add(&dat, "# fit below the mean: P = %.6g x^-%.6g\n", guides[c].a, guides[c].alpha);
        if (guides[c].exponential)
            rcdPlotText_Add(&dat, "# fit above the mean: P = %.6g exp(%.6g (1 - x))\n", guides[c].b, guides[c].beta);
        for (int k = 0; k < curve->bin_count; k++) {
            double lower = curve->edges[k], upper = curve->edges[k + 1];
            double row[4] = {lower, upper, bin_centre(lower, upper), curve->density[k]};
            rcdPlotText_Row(&dat, 4, row);
        }
    }

    rcdPlot_ScriptBegin(&gp, "rollcd", 0.6, name, "probability density in log-log (a) and log-linear (b) scales", rcdPlot_Size(def->width, 1200),
             rcdPlot_Size(def->height, 520));
    rcdPlotText_Add(&gp, "# Dashed guides: power law a x^-alpha below the mean, b exp(beta (1 - x)) above.\n");
    for (int c = 0; c < curve_count; c++) {
        const Guides *g = &guides[c];
        if (g->power) {
            rcdPlotText_Add(&gp, "alpha_%d = %.6g; a_%d = %.6g; x_low_%d = %.6g\n", c, g->alpha, c, g->a, c, g->x_low);
            rcdPlotText_Add(&gp, "power_%d(x) = (x >= x_low_%d && x <= 1) ? a_%d * x**(-alpha_%d) : NaN\n", c, c, c, c);
        }
        if (g->exponential) {
            rcdPlotText_Add(&gp, "beta_%d = %.6g; b_%d = %.6g; x_high_%d = %.6g\n", c, g->beta, c, g->b, c, g->x_high);
            rcdPlotText_Add(&gp, "exponential_%d(x) = (x >= 1 && x <= x_high_%d) ? b_%d * exp(beta_%d * (1 - x)) : NaN\n",
                     c, c, c, c);
        }
    }
    rcdPlot_OutputsOpen(&gp, name);
    rcdPlotText_Add(&gp, "set multiplot layout 1,2\nset tmargin 2.5\nset samples 400\nset grid\nset key top right\n");
    rcdPlotText_Add(&gp, "set xlabel '%s'\nset ylabel '%s'\n", x_labels[quantity], y_labels[quantity]);
    for (int panel = 0; panel < 2; panel++) {
        if (panel == 0) {
            rcdPlot_PanelLabel(&gp, "(a)");
            rcdPlotText_Add(&gp, "set logscale xy\nset autoscale xfix\nset format x '10^{%%L}'\nset format y '10^{%%L}'\n");
        } else {
            rcdPlot_PanelLabel(&gp, "(b)");
            rcdPlotText_Add(&gp, "unset logscale x\nset autoscale x\nset format x '%%g'\nset xrange [0:*]\n");
        }
        const char *separator = "plot ";
        for (int c = 0; c < curve_count; c++) {
            rcdPlotText_Add(&gp, "%sdatafile index %d using 3:($4 > 0 ? $4 : NaN) with linespoints lt %d title ",
                     separator, c, c + 1);
            rcdPlotText_CurveTitle(&gp, curves[c].label, curve_count == 1 ? y_labels[quantity] : NULL, c);
            separator = ", \\\n     ";
            if (guides[c].power) {
                rcdPlotText_Add(&gp, "%spower_%d(x) with lines lt %d dt 2 ", separator, c, c + 1);
                if (panel == 0)
                    rcdPlotText_Add(&gp, "title sprintf('α = %%.2f', alpha_%d)", c);
                else
                    rcdPlotText_Add(&gp, "notitle");
            }
            if (guides[c].exponential) {
                rcdPlotText_Add(&gp, "%sexponential_%d(x) with lines lt %d dt 2 ", separator, c, c + 1);
                if (panel == 1)
                    rcdPlotText_Add(&gp, "title sprintf('β = %%.2f', beta_%d)", c);
                else
                    rcdPlotText_Add(&gp, "notitle");
            }
        }
        rcdPlotText_Add(&gp, "\n");
    }
    rcdPlotText_Add(&gp, "unset multiplot\n");
    rcdPlot_OutputsClose(&gp);
    free(guides);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
}

/* ------------------------------------------- Fig. 17: polar orientations */

rcdStatus rcdFigure_Orientation(const rcdFigureDef *def, const char *name,
                                const rcdOrientationFigure *orientation, char *message,
                                size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = "orientation";
    rcdStatus status = rcdPlot_CheckDef(def, name, &report);
    if (status != RCD_OK) return status;
    if (!orientation || orientation->bin_count < 1 || (!orientation->strong && !orientation->weak))
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                    "figure '%s': needs bins and a strong or weak distribution", name);
    const int bins = orientation->bin_count;
    double largest = 1.0 / M_PI;
    for (int k = 0; k < bins; k++) {
        const double *sets[2] = {orientation->strong, orientation->weak};
        for (int s = 0; s < 2; s++) {
            if (!sets[s]) continue;
            if (!(isfinite(sets[s][k]) && sets[s][k] >= 0.0))
                return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT,
                            "figure '%s': %s[%d] must be finite and >= 0", name, s == 0 ? "strong" : "weak", k);
            largest = fmax(largest, sets[s][k]);
        }
    }

    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    rcdPlotText_Add(&dat, "# %s.dat: contact orientation distributions P(theta) (Estrada et al. 2008, Fig. 17)\n", name);
    if (orientation->label) {
        rcdPlotText_Add(&dat, "# ");
        rcdPlotText_Comment(&dat, orientation->label);
        rcdPlotText_Add(&dat, "\n");
    }
    rcdPlotText_Add(&dat, "# %d bins over [0, pi) at their centres, mirrored over [0, 2 pi) (theta and theta + pi are "
                   "one direction), first point repeated to close the curve\n",
             bins);
    rcdPlotText_Add(&dat, "# columns: theta [rad]  strong = P(theta) of f_n > <f_n> [1/rad]  weak = P(theta) of "
                   "f_n <= <f_n> [1/rad]   (NaN: not given; isotropic P = 1/pi)\n");
    for (int k = 0; k <= 2 * bins; k++) {
        int bin = k % bins;
        double theta = (k % (2 * bins) + 0.5) * M_PI / bins;
        if (k == 2 * bins) theta += 2.0 * M_PI; /* closes the loop without wrapping back across it */
        double row[3] = {theta, orientation->strong ? orientation->strong[bin] : NAN,
                         orientation->weak ? orientation->weak[bin] : NAN};
        rcdPlotText_Row(&dat, 3, row);
    }

    rcdPlot_ScriptBegin(&gp, "rollcd", 0.6, name, "P(theta) of strong and weak contacts in polar coordinates (Estrada et al. 2008, Fig. 17)",
             rcdPlot_Size(def->width, 650), rcdPlot_Size(def->height, 700));
    /* The outer grid circle closes the diagram at r_max, so it must be a
     * whole number of rtics steps. */
    double wanted = 1.1 * largest, magnitude = pow(10.0, floor(log10(wanted / 4.0))), step = magnitude;
    static const double nice[] = {1.0, 2.0, 2.5, 5.0, 10.0};
    for (int k = 0; k < 5; k++) {
        step = nice[k] * magnitude;
        if (wanted / step <= 5.0) break;
    }
    double r_max = ceil(wanted / step - 1e-9) * step;
    rcdPlotText_Add(&gp, "r_step = %.6g\n", step);
    rcdPlotText_Add(&gp, "r_max = %.6g\nstrong_colour = 'black'; weak_colour = '#e01010'; isotropic_colour = 'gray75'\n",
             r_max);
    rcdPlot_OutputsOpen(&gp, name);
    rcdPlotText_Add(&gp, "set polar\nset angles radians\nset size square\nunset border\nunset xtics\nunset ytics\n"
                  "set grid polar pi/4\nset ttics 0,45 format '%%g°'\nset rtics 0, r_step scale 0.5 format '%%.2f' "
                  "font ',9'\nset rrange [0:r_max]\nset samples 200\nset key below horizontal\n");
    if (orientation->label) {
        rcdPlotText_Add(&gp, "set title ");
        rcdPlotText_Quoted(&gp, orientation->label);
        rcdPlotText_Add(&gp, "\n");
    }
    rcdPlotText_Add(&gp, "plot 1/pi with lines lw 5 lc rgb isotropic_colour title 'isotropic 1/π'");
    if (orientation->strong)
        rcdPlotText_Add(&gp, ", \\\n     datafile using 1:2 with lines lw 2 lc rgb strong_colour title 'strong: f_n > ⟨f_n⟩'");
    if (orientation->weak)
        rcdPlotText_Add(&gp, ", \\\n     datafile using 1:3 with lines lw 2 lc rgb weak_colour title 'weak: f_n < ⟨f_n⟩'");
    rcdPlotText_Add(&gp, "\n");
    rcdPlot_OutputsClose(&gp);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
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
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (!name) name = "force_levels";
    rcdStatus status = rcdPlot_CheckDef(def, name, &report);
    if (status != RCD_OK) return status;
    if (!curves && curve_count > 0)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no curve array", name);
    if ((status = check_count(&report, name, curve_count)) != RCD_OK) return status;
    double x_low = 0.0;
    int points = 0;
    for (int c = 0; c < curve_count; c++) {
        const rcdForceLevelCurve *curve = &curves[c];
        if (curve->count < 1 || (!curve->levels && (!curve->xi || !curve->signed_anisotropy)))
            return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d has no levels", name, c);
        if (curve->xi0_defined && !isfinite(curve->xi0))
            return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d: xi0 is not finite", name, c);
        if (curve->xi0_defined) x_low = fmin(x_low, curve->xi0);
        for (int k = 0; k < curve->count; k++) {
            double row[3];
            if (!level_point(curve, k, row)) continue;
            if (!isfinite(row[0]))
                return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': curve %d: xi[%d] is not finite",
                            name, c, k);
            x_low = fmin(x_low, row[0]);
            points += isfinite(row[1]) || isfinite(row[2]);
        }
    }
    if (points == 0)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figure '%s': no finite a' or mu* value", name);

    rcdPlotText dat, gp;
    rcdPlotText_Init(&dat);
    rcdPlotText_Init(&gp);
    rcdPlotText_Add(&dat, "# %s.dat: signed anisotropy a'(xi) and friction mu*(xi) of force-level classes "
                   "(Estrada et al. 2008, Figs. 18-19)\n",
             name);
    rcdPlotText_Add(&dat, "# columns: xi = f_n/<f_n> [-]  a_prime = a cos 2(theta_a - theta_sigma) [-]  "
                   "mu_star = tau(xi)/sigma [-]\n");
    rcdPlotText_Add(&dat, "# One block per curve, two blank lines apart (gnuplot index).\n");
    bool any_mu = false;
    for (int c = 0; c < curve_count; c++) {
        const rcdForceLevelCurve *curve = &curves[c];
        if (c > 0) rcdPlotText_Add(&dat, "\n\n");
        rcdPlotText_Add(&dat, "# curve %d: ", c);
        rcdPlotText_Comment(&dat, curve->label ? curve->label : "");
        rcdPlotText_Add(&dat, "\n");
        if (curve->xi0_defined) rcdPlotText_Add(&dat, "# xi0 = %.10g\n", curve->xi0);
        for (int k = 0; k < curve->count; k++) {
            double row[3];
            if (!level_point(curve, k, row)) continue;
            any_mu |= isfinite(row[2]);
            rcdPlotText_Row(&dat, 3, row);
        }
    }

    int panels = any_mu ? 2 : 1;
    rcdPlot_ScriptBegin(&gp, "rollcd", 0.6, name, "a'(xi) (Fig. 18) and mu*(xi) (Fig. 19) against the force level xi",
             rcdPlot_Size(def->width, panels == 2 ? 1200 : 650), rcdPlot_Size(def->height, 520));
    rcdPlotText_Add(&gp, "x_low = %.6g\n", x_low);
    for (int c = 0; c < curve_count; c++)
        if (curves[c].xi0_defined) rcdPlotText_Add(&gp, "xi0_%d = %.10g\n", c, curves[c].xi0);
    rcdPlot_OutputsOpen(&gp, name);
    if (panels == 2) rcdPlotText_Add(&gp, "set multiplot layout 1,2\nset tmargin 2.5\n");
    rcdPlotText_Add(&gp, "set xlabel 'ξ'\nset xrange [x_low:*]\nset grid\nset key top right\n");
    for (int c = 0; c < curve_count; c++) {
        if (!curves[c].xi0_defined) continue;
        rcdPlotText_Add(&gp, "set arrow %d from first xi0_%d, graph 0 to first xi0_%d, graph 1 nohead lt %d dt 2\n",
                 c + 10, c, c, c + 1);
        rcdPlotText_Add(&gp, "set label %d 'ξ_0' at first xi0_%d, graph 0.06 offset character 0.5, 0 tc lt %d\n",
                 c + 10, c, c + 1);
    }
    for (int panel = 0; panel < panels; panel++) {
        if (panels == 2) rcdPlot_PanelLabel(&gp, panel == 0 ? "(a)" : "(b)");
        rcdPlotText_Add(&gp, "set ylabel ");
        rcdPlotText_Quoted(&gp, panel == 0 ? "a'" : "μ^*(ξ)");
        rcdPlotText_Add(&gp, "\nplot 0 with lines dt 3 lc rgb 'gray50' notitle");
        for (int c = 0; c < curve_count; c++) {
            rcdPlotText_Add(&gp, ", \\\n     datafile index %d using 1:%d with linespoints lt %d title ", c,
                     panel + 2, c + 1);
            rcdPlotText_CurveTitle(&gp, curves[c].label, panel == 0 ? "a'" : "μ^*", c);
        }
        rcdPlotText_Add(&gp, "\n");
    }
    if (panels == 2) rcdPlotText_Add(&gp, "unset multiplot\n");
    rcdPlot_OutputsClose(&gp);
    return rcdPlot_Finish(def, name, &dat, &gp, &report);
}

/* ---------------------------------------------------- the whole folder */

rcdStatus rcdFigure_RenderAll(const rcdFigureDef *def, const rcdFigureSet *set, int *figure_count,
                              char *message, size_t message_size) {
    rcdPlotReport report = {message, message_size};
    rcdPlotReport_Clear(&report);
    if (figure_count) *figure_count = 0;
    if (!def || !def->directory || !def->directory[0] || !set)
        return rcdPlot_Fail(&report, RCD_ERR_INVALID_ARGUMENT, "figures: no folder or no inputs given");
    if (mkdir(def->directory, 0777) != 0 && errno != EEXIST)
        return rcdPlot_Fail(&report, RCD_ERR_IO, "figures: cannot create folder '%s': %s", def->directory,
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
