/* rollcd study figures: the parametric study's figures of Estrada, Taboada
 * & Radjai, PRE 78, 021301 (2008), drawn by gnuplot over the grid of
 * (mu_s, mu_r): maps (Figs. 8, 10, 11, 12, 20), cuts at fixed mu_r and fixed
 * mu_s (Fig. 7) and the partial friction coefficients (Fig. 9).
 *
 * Same three steps as figures.h: NAME.dat (the numbers, '#' header naming
 * each column), NAME.gp (a self-contained script, the numbers to tune at its
 * top), then `gnuplot NAME.gp` in the folder, which writes NAME.png and
 * NAME.svg. The .dat and .gp are written atomically; when gnuplot is missing
 * or fails, they stay and the error says so.
 *
 * A map needs at least two values of each coefficient; a cut at least two
 * along its axis. Undefined values (a failed case, a quantity without a
 * value) are NaN and left blank in the maps.
 *
 * Errors: RCD_ERR_INVALID_ARGUMENT (a missing array, a grid that is not
 * ascending, too few values, nothing finite to draw), RCD_ERR_OUT_OF_MEMORY,
 * RCD_ERR_STATE (the folder, a file, gnuplot); message (may be NULL / 0)
 * then holds one line naming the figure. */
#ifndef ROLLCD_STUDY_FIGURES_H
#define ROLLCD_STUDY_FIGURES_H

#include <stddef.h>

#include "rollcd/figures.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rcdStudyGrid {
    const char *title;            /* the study's name, drawn above the maps; NULL: none */
    int mu_s_count, mu_r_count;
    const double *mu_s, *mu_r;    /* strictly ascending */
} rcdStudyGrid;

/* One steady-state quantity over the grid: value[i * mu_r_count + j] at
 * (mu_s[i], mu_r[j]), NaN where there is none. */
typedef struct rcdStudyQuantity {
    const char *key;      /* column name in the data files, e.g. "mu_star" */
    const char *label;    /* gnuplot enhanced text, e.g. "μ^*" */
    const double *value;
    const double *error;  /* standard errors, or NULL */
} rcdStudyQuantity;

/* NAME: a colour map of the quantity with its contour lines; with boundary,
 * also that quantity's zero line, thick (the sliding / rolling phase
 * boundary k = 0 of Fig. 8). Columns: mu_s mu_r value error boundary, one
 * block per mu_s (gnuplot's grid layout). */
rcdStatus rcdStudyFigure_Map(const rcdFigureDef *def, const char *name, const rcdStudyGrid *grid,
                             const rcdStudyQuantity *quantity, const rcdStudyQuantity *boundary,
                             const char *boundary_label, char *message, size_t message_size);

/* NAME (Fig. 7): (a) the quantity against mu_s, one curve per mu_r, (b)
 * against mu_r, one curve per mu_s, with error bars; at most max_curves
 * curves a panel, spread evenly over the values whose cut has a case (<= 0:
 * 7); a panel without any is left out. Blocks (gnuplot index): the curves of
 * (a), then those of (b); columns: abscissa value error. */
rcdStatus rcdStudyFigure_Cuts(const rcdFigureDef *def, const char *name, const rcdStudyGrid *grid,
                              const rcdStudyQuantity *quantity, int max_curves, char *message,
                              size_t message_size);

/* NAME (Fig. 9): the partial coefficients and their sum against mu_r at the
 * grid's mu_s nearest to at_mu_s (a), and against mu_s at the mu_r nearest
 * to at_mu_r (b). parts: part_count quantities (e.g. the four contact
 * classes), total: their sum (mu*; may be NULL). Block 0: (a), block 1:
 * (b); columns: abscissa, then value and error of each part, then total.
 * Cases without a value have no row (lines join the cases there are); a
 * panel whose cut has no case yet is not drawn (its block stays, empty);
 * with neither, RCD_ERR_INVALID_ARGUMENT, and rcdStudyFigure_RenderAll
 * skips the figure. */
rcdStatus rcdStudyFigure_Partial(const rcdFigureDef *def, const char *name, const rcdStudyGrid *grid,
                                 const rcdStudyQuantity *parts, int part_count, const rcdStudyQuantity *total,
                                 double at_mu_s, double at_mu_r, char *message, size_t message_size);

/* What a study has; NULL skips a figure. */
typedef struct rcdStudyFigureSet {
    rcdStudyGrid grid;
    const rcdStudyQuantity *mu_star;      /* "mu_star_map" (Fig. 8), "mu_star_cuts" (Fig. 7) */
    const rcdStudyQuantity *k;            /* "k_map" (Fig. 10), the boundary of Fig. 8 */
    const rcdStudyQuantity *nu;           /* "nu_map" (Fig. 11) */
    const rcdStudyQuantity *nu_star;      /* "nu_star_map" (Fig. 12) */
    const rcdStudyQuantity *xi0;          /* "xi0_map" (Fig. 20) */
    const rcdStudyQuantity *partial;      /* "partial_coefficients" (Fig. 9) */
    int partial_count;
    double partial_mu_s, partial_mu_r;
} rcdStudyFigureSet;

/* Every figure the set and its grid allow (a map needs two values of each
 * coefficient, a figure a finite value) into def->directory, created when
 * missing. A failing figure does not stop the others; the first error is
 * returned. figure_count (may be NULL): the figures drawn. */
rcdStatus rcdStudyFigure_RenderAll(const rcdFigureDef *def, const rcdStudyFigureSet *set, int *figure_count,
                                   char *message, size_t message_size);

#ifdef __cplusplus
}
#endif

#endif
