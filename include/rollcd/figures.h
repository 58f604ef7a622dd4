/* rollcd figures: the figure types of Estrada, Taboada & Radjai, PRE 78,
 * 021301 (2008), drawn by gnuplot (a run's figures/, docs/LAB.md, "The run
 * folder").
 *
 * Every figure NAME is three steps, so that a user can restyle and redraw it
 * without the program:
 *   1. NAME.dat: the plotted numbers as whitespace-separated columns, with a
 *      '#' header naming each column and its unit. Figures with several
 *      curves hold one block per curve, blocks two blank lines apart
 *      (gnuplot's `index`); NaN marks a value that is not defined.
 *   2. NAME.gp: a self-contained gnuplot script that reads NAME.dat by its
 *      relative name and writes NAME.png (pngcairo) and NAME.svg (svg). The
 *      numbers a user would tune (sizes, colours, fitted guides, ranges) are
 *      variables at its top.
 *   3. `gnuplot NAME.gp`, run with the folder as working directory.
 * NAME.dat and NAME.gp are written atomically (temporary file, then rename);
 * NAME.png and NAME.svg are written by gnuplot itself. When gnuplot is
 * missing or fails, the function returns an error with gnuplot's own last
 * message, and the .dat and .gp stay for a later `gnuplot NAME.gp`.
 *
 * Inputs are plain caller arrays; where an analysis result (analysis.h) is
 * the natural input, a figure takes it directly as an alternative. Labels
 * are gnuplot enhanced text in UTF-8 ("μ_s = 0.4" draws a subscript); quotes
 * are escaped and control characters become spaces.
 *
 * Errors: RCD_ERR_INVALID_ARGUMENT for bad inputs (a missing array, a
 * non-finite coordinate, a name with characters other than letters, digits,
 * '_', '-', '.'), RCD_ERR_OUT_OF_MEMORY, and RCD_ERR_STATE when the outside
 * world refuses: the folder does not exist, a file cannot be written,
 * gnuplot cannot be started or exits non-zero. message (message_size bytes,
 * may be NULL / 0) then holds one line naming the figure and the cause; it
 * is emptied on success. Nothing here keeps state between calls. */
#ifndef ROLLCD_FIGURES_H
#define ROLLCD_FIGURES_H

#include <stdbool.h>
#include <stddef.h>

#include "rollcd/analysis.h"
#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rcdFigureDef {
    const char *directory; /* existing folder the files go into */
    const char *gnuplot;   /* program run, searched in PATH; NULL: "gnuplot" */
    bool render;           /* false: write NAME.dat and NAME.gp only */
    int width, height;     /* PNG / SVG size in pixels; <= 0: the figure's own */
} rcdFigureDef;

/* directory ".", gnuplot NULL, render true, sizes 0. */
rcdFigureDef rcdDefaultFigureDef(void);

/* Runs gnuplot on an existing NAME.gp in def->directory (what every figure
 * function does last), e.g. to redraw after editing the script. */
rcdStatus rcdFigure_Render(const rcdFigureDef *def, const char *name, char *message,
                           size_t message_size);

/* In every function below, name NULL selects the default name given. */

/* ------------------------------------------------- Fig. 5: time series */

typedef struct rcdStrainSeries {
    const char *label;        /* legend, e.g. "μ_s = 0.4, μ_r = 0"; NULL: none */
    int count;                /* samples, >= 1 */
    const double *strain;     /* γ = x_wall / y_wall, finite */
    const double *wall_ratio; /* τ_wall/σ_wall; NULL: not drawn */
    const double *mu_star;    /* μ* = τ/σ_yy of the stress tensor; NULL: not drawn */
    const double *volume;     /* V/⟨d⟩²; NULL: not drawn */
} rcdStrainSeries;

/* "strain_series": (a) τ_wall/σ_wall (solid) and μ* (dashed) against γ,
 * (b) V/⟨d⟩² against γ, one colour per series; a panel none of the series
 * has is left out. Columns: gamma wall_ratio mu_star volume. */
rcdStatus rcdFigure_StrainSeries(const rcdFigureDef *def, const char *name,
                                 const rcdStrainSeries *series, int series_count, char *message,
                                 size_t message_size);

/* ------------------------------------ Fig. 6: displacement profile */

typedef struct rcdProfileCurve {
    const char *label;
    /* Either bins (rcdAnalysis_DisplacementProfile; empty bins are skipped,
     * mean_position and displacement_ratio drawn) ... */
    const rcdProfileBin *bins;
    /* ... or, with bins NULL, plain arrays. */
    const double *position;     /* y/y_wall, finite */
    const double *displacement; /* ⟨x⟩/x_wall */
    int count;                  /* bins or array entries, >= 1 */
} rcdProfileCurve;

/* "displacement_profile": ⟨x⟩/x_wall (abscissa) against y/y_wall, with the
 * affine profile as a dashed reference. Columns: y_over_ywall x_over_xwall. */
rcdStatus rcdFigure_DisplacementProfile(const rcdFigureDef *def, const char *name,
                                        const rcdProfileCurve *curves, int curve_count,
                                        char *message, size_t message_size);

/* --------------------------------------------- Fig. 4a: packing snapshot */

typedef struct rcdPackingFigure {
    int disk_count;
    /* Either disks (x, y, radius read) or, with disks NULL, x, y, radius. */
    const rcdDiskState *disks;
    const double *x, *y, *radius;
    double box_width;     /* L > 0: x is periodic over [0, L) */
    double bottom_wall_y;
    double top_wall_y;    /* <= bottom_wall_y: no top wall (drawn to the top disk) */
    /* Coordinates are divided by it and the axes read x/⟨d⟩, y/⟨d⟩ (pass
     * ⟨d⟩); <= 0: 1 and plain x, y. */
    double length_unit;
} rcdPackingFigure;

/* "packing": the disks as circles in the box, walls as thick lines,
 * periodic boundaries dashed, disks crossing them drawn on both sides.
 * Columns: x y radius image (1 for a periodic copy). */
rcdStatus rcdFigure_Packing(const rcdFigureDef *def, const char *name,
                            const rcdPackingFigure *packing, char *message, size_t message_size);

/* ------------------------------------- Fig. 13: contact and force networks */

/* Contact segments, periodic images resolved by the caller (a contact
 * across x = 0 or x = L is two segments, each drawn clipped to the box). */
typedef struct rcdContactSegments {
    int count;
    const double *x1, *y1, *x2, *y2; /* ends, same units as the disks */
    const double *normal_force;      /* f_n >= 0 */
} rcdContactSegments;

typedef struct rcdNetworkFigure {
    rcdPackingFigure packing;  /* disks and box */
    const bool *load_carrying; /* per disk (rcdAnalysis_Network); NULL: none grey */
    rcdContactSegments segments;
    /* ⟨f_n⟩ separating strong from weak forces (rcdAnalysis_MeanNormalForce);
     * <= 0: the mean of the segments' positive f_n (biased by image pairs). */
    double mean_normal_force;
} rcdNetworkFigure;

/* "load_network" (Fig. 13a/c): load-carrying disks grey, the others white,
 * the segments as thin black lines. */
rcdStatus rcdFigure_LoadNetwork(const rcdFigureDef *def, const char *name,
                                const rcdNetworkFigure *network, char *message,
                                size_t message_size);

/* "force_network" (Fig. 13b/d): strong forces (f_n > ⟨f_n⟩) black, weak ones
 * red, line width proportional to f_n/⟨f_n⟩ (drawn in classes of 0.25, a
 * variable of the script), disks as faint outlines. Both network files:
 * block 0 disks (x y radius load_carrying image), block 1 segments by
 * increasing f_n, so that strong forces are drawn over weak ones
 * (x1 y1 x2 y2 f_n xi). */
rcdStatus rcdFigure_ForceNetwork(const rcdFigureDef *def, const char *name,
                                 const rcdNetworkFigure *network, char *message,
                                 size_t message_size);

/* The force-carrying disk-disk contacts of a frame as segments from the
 * centre of body_i along n, length R_i + R_j + gap, plus the periodic image
 * of each one that leaves [0, L) in x; with disk_mask (NULL: all) only the
 * contacts of two masked disks, e.g. the load-carrying ones. With x1 NULL
 * only *count is set (at most 2 per contact); otherwise capacity must hold
 * them all, else RCD_ERR_INVALID_ARGUMENT with *count the number needed. */
rcdStatus rcdFigure_ContactSegments(const rcdFrame *frame, const bool *disk_mask, int capacity,
                                    double *x1, double *y1, double *x2, double *y2,
                                    double *normal_force, int *count);

/* ------------------------------------------------------ Figs. 14-16: PDFs */

typedef struct rcdPdfCurve {
    const char *label;
    int bin_count;          /* >= 1 */
    const double *edges;    /* bin_count + 1, strictly increasing, >= 0 */
    const double *density;  /* bin_count, >= 0 (0: not drawn on log axes) */
    /* alpha / beta with their flags give the dashed guides, power law below
     * the mean and exponential above; their prefactors are fitted here, with
     * the slope fixed, on the same bins and weights as rcdForcePool_Pdf.
     * NULL: no guides. */
    const rcdPdf *fit;
} rcdPdfCurve;

/* "pdf_normal", "pdf_tangential", "pdf_torque" by quantity: (a) log-log,
 * (b) log-linear, axes f_n/⟨f_n⟩ and P_n (|f_t|/⟨|f_t|⟩, P_t; |M|/⟨|M|⟩,
 * P_M). A bin is drawn at its geometric centre when it lies in (0, 1] (the
 * log bins), at its middle otherwise. Columns: x_lower x_upper x density. */
rcdStatus rcdFigure_ForcePdf(const rcdFigureDef *def, const char *name,
                             rcdForceQuantity quantity, const rcdPdfCurve *curves,
                             int curve_count, char *message, size_t message_size);

/* ------------------------------------------- Fig. 17: polar orientations */

typedef struct rcdOrientationFigure {
    const char *label; /* title, e.g. "S1: μ_s = 0.4, μ_r = 0"; NULL: none */
    int bin_count;     /* B equal bins over [0, π), >= 1 */
    /* P(θ) of strong and weak contacts (rcdAnalysis_OrientationDistribution);
     * either may be NULL (not drawn), not both. */
    const double *strong;
    const double *weak;
} rcdOrientationFigure;

/* "orientation": P(θ) in polar coordinates at the bin centres, mirrored
 * over [0, 2π) (θ and θ + π are one direction) and closed, strong black,
 * weak red, the isotropic 1/π as a grey circle. Columns: theta strong weak. */
rcdStatus rcdFigure_Orientation(const rcdFigureDef *def, const char *name,
                                const rcdOrientationFigure *orientation, char *message,
                                size_t message_size);

/* --------------------------------------------- Figs. 18-19: force levels */

typedef struct rcdForceLevelCurve {
    const char *label;
    /* Either levels (rcdAnalysis_ForceLevels; levels without any contact
     * are skipped) ... */
    const rcdForceLevel *levels;
    /* ... or, with levels NULL, plain arrays. */
    const double *xi;                /* ξ = f_n/⟨f_n⟩, finite */
    const double *signed_anisotropy; /* a'(ξ) */
    const double *mu_star;           /* μ*(ξ); NULL: not drawn */
    int count;                       /* levels or array entries, >= 1 */
    double xi0;                      /* rcdForceLevels_SignChange */
    bool xi0_defined;                /* false: ξ0 not marked */
} rcdForceLevelCurve;

/* "force_levels": (a) a'(ξ) (Fig. 18), (b) μ*(ξ) (Fig. 19), zero dotted,
 * ξ0 a dashed vertical line in the curve's colour. Columns: xi a_prime
 * mu_star. */
rcdStatus rcdFigure_ForceLevels(const rcdFigureDef *def, const char *name,
                                const rcdForceLevelCurve *curves, int curve_count, char *message,
                                size_t message_size);

/* ---------------------------------------------------- the whole folder */

/* What a run has; a NULL pointer or a zero count skips the figure. */
typedef struct rcdFigureSet {
    const rcdPackingFigure *packing;           /* "packing", Fig. 4a */
    const rcdStrainSeries *strain_series;      /* "strain_series", Fig. 5 */
    int strain_series_count;
    const rcdProfileCurve *profiles;           /* "displacement_profile", Fig. 6 */
    int profile_count;
    const rcdNetworkFigure *network;           /* "load_network", "force_network", Fig. 13 */
    const rcdPdfCurve *pdfs[RCD_QUANTITY_COUNT]; /* "pdf_*", Figs. 14-16 */
    int pdf_counts[RCD_QUANTITY_COUNT];
    const rcdOrientationFigure *orientation;   /* "orientation", Fig. 17 */
    const rcdForceLevelCurve *force_levels;    /* "force_levels", Figs. 18-19 */
    int force_level_count;
} rcdFigureSet;

/* Every present figure under its default name into def->directory (e.g.
 * "run/figures"), which is created when missing (its parent must exist).
 * A failing figure does not stop the others, so all the .dat and .gp that
 * can be written are; the first error is returned and described.
 * figure_count (may be NULL): figures attempted. */
rcdStatus rcdFigure_RenderAll(const rcdFigureDef *def, const rcdFigureSet *set,
                              int *figure_count, char *message, size_t message_size);

#ifdef __cplusplus
}
#endif

#endif
