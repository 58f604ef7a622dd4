/* Figures: every figure type is drawn from synthetic data by the real
 * gnuplot (the project installs it, so its absence fails the test), and the
 * data files must read back with the rows that were meant. Failure paths: a
 * missing folder, a missing gnuplot, a broken script, a bad name. */
#include <dirent.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "io_helpers.h"
#include "rollcd/analysis.h"
#include "rollcd/figures.h"

/* ------------------------------------------------------------ helpers */

static char *figure_path(const char *folder, const char *name, const char *suffix) {
    size_t length = strlen(folder) + strlen(name) + strlen(suffix) + 2;
    char *path = malloc(length);
    snprintf(path, length, "%s/%s%s", folder, name, suffix);
    return path;
}

static bool exists(const char *folder, const char *name, const char *suffix) {
    char *path = figure_path(folder, name, suffix);
    struct stat info;
    bool ok = stat(path, &info) == 0;
    free(path);
    return ok;
}

/* The whole file, NUL-terminated; NULL when unreadable. */
static char *slurp(const char *path, long *size) {
    FILE *file = fopen(path, "rb");
    if (!file) return NULL;
    fseek(file, 0, SEEK_END);
    long length = ftell(file);
    fseek(file, 0, SEEK_SET);
    char *data = malloc((size_t)length + 1);
    size_t got = fread(data, 1, (size_t)length, file);
    fclose(file);
    data[got] = '\0';
    if (size) *size = (long)got;
    return data;
}

/* Data rows of a .dat: lines that are neither blank nor comments, each a
 * list of numbers (NaN allowed); -1 when a row does not parse. columns > 0
 * counts only rows of that many numbers. */
static int data_rows(const char *folder, const char *name, int columns_wanted) {
    char *path = figure_path(folder, name, ".dat");
    char *data = slurp(path, NULL);
    free(path);
    if (!data) return -1;
    int rows = 0;
    bool bad = false;
    for (char *line = strtok(data, "\n"); line; line = strtok(NULL, "\n")) {
        while (*line == ' ' || *line == '\t') line++;
        if (*line == '\0' || *line == '#') continue;
        int columns = 0;
        char *cursor = line;
        for (;;) {
            while (*cursor == ' ' || *cursor == '\t') cursor++;
            if (*cursor == '\0') break;
            char *end;
            strtod(cursor, &end);
            if (end == cursor) {
                bad = true;
                break;
            }
            columns++;
            cursor = end;
        }
        if (columns_wanted <= 0 || columns == columns_wanted) rows++;
    }
    free(data);
    return bad ? -1 : rows;
}

/* NAME.png is a real PNG of some size, NAME.svg an SVG document, and the
 * data file has the expected rows. */
static void check_figure(const char *folder, const char *name, int columns, int rows) {
    char *png = figure_path(folder, name, ".png");
    long size = 0;
    char *data = slurp(png, &size);
    static const unsigned char signature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    CHECK(data != NULL);
    if (data) {
        CHECK(size > 3000);
        CHECK(size >= 8 && memcmp(data, signature, 8) == 0);
    }
    if (!data || size <= 3000) fprintf(stderr, "  figure %s: bad PNG (%ld bytes)\n", name, size);
    free(data);
    free(png);
    char *svg = figure_path(folder, name, ".svg");
    data = slurp(svg, &size);
    CHECK(data != NULL && strstr(data, "<svg") != NULL);
    free(data);
    free(svg);
    CHECK(exists(folder, name, ".gp"));
    int got = data_rows(folder, name, columns);
    CHECK(got == rows);
    if (got != rows) fprintf(stderr, "  figure %s: %d data rows, expected %d\n", name, got, rows);
}

/* Local, so no global state: a small LCG. */
static double uniform(uint64_t *state) {
    *state = *state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (double)(*state >> 11) * 0x1.0p-53;
}

static void remove_tree(const char *folder) {
    DIR *dir = opendir(folder);
    if (!dir) return;
    struct dirent *entry;
    while ((entry = readdir(dir))) {
        if (!strcmp(entry->d_name, ".") || !strcmp(entry->d_name, "..")) continue;
        char *path = figure_path(folder, entry->d_name, "");
        struct stat info;
        if (stat(path, &info) == 0 && S_ISDIR(info.st_mode))
            remove_tree(path);
        else
            unlink(path);
        free(path);
    }
    closedir(dir);
    rmdir(folder);
}

/* ---------------------------------------------------- synthetic state */

/* A square lattice of touching cells, cols x rows, periodic in x: each disk
 * touches its right neighbour (across x = L for the last column) and the
 * one above. Radii vary; the gap keeps the geometry consistent. */
enum { COLS = 24, ROWS = 14 };
#define DISKS (COLS * ROWS)
#define CONTACTS (COLS * ROWS + COLS * (ROWS - 1))

typedef struct Lattice {
    rcdDiskState disks[DISKS];
    rcdContactData contacts[CONTACTS];
    rcdFrame frame;
} Lattice;

static void lattice_build(Lattice *lattice, uint64_t *seed) {
    memset(lattice, 0, sizeof *lattice);
    for (int r = 0; r < ROWS; r++)
        for (int c = 0; c < COLS; c++) {
            rcdDiskState *d = &lattice->disks[r * COLS + c];
            d->x = c + 0.8; /* the last column crosses x = L */
            d->y = r + 0.5;
            d->radius = 0.42 + 0.08 * uniform(seed);
            d->mass = 1.0;
            d->inertia = 0.1;
        }
    int n = 0;
    for (int r = 0; r < ROWS; r++)
        for (int c = 0; c < COLS; c++) {
            int i = r * COLS + c;
            int neighbours[2] = {r * COLS + (c + 1) % COLS, r + 1 < ROWS ? i + COLS : -1};
            for (int k = 0; k < 2; k++) {
                int j = neighbours[k];
                if (j < 0) continue;
                rcdContactData *contact = &lattice->contacts[n++];
                contact->body_i = i;
                contact->body_j = j;
                contact->normal_x = k == 0 ? 1.0 : 0.0;
                contact->normal_y = k == 0 ? 0.0 : 1.0;
                contact->gap = 1.0 - lattice->disks[i].radius - lattice->disks[j].radius;
            }
        }
    lattice->frame = (rcdFrame){.disks = lattice->disks, .disk_count = DISKS, .contacts = lattice->contacts,
                                .contact_count = n, .box_width = COLS, .bottom_wall_y = 0.0,
                                .top_wall_y = ROWS};
}

/* Exponential-like normal forces, with vertical contacts stronger (a
 * fabric that the force levels can see), friction and torques below their
 * bounds; one contact in twenty carries nothing. */
static void lattice_forces(Lattice *lattice, uint64_t *seed) {
    for (int k = 0; k < lattice->frame.contact_count; k++) {
        rcdContactData *c = &lattice->contacts[k];
        double scale = c->normal_y > 0.5 ? 1.5 : 0.6;
        double u = uniform(seed);
        c->normal_force = u < 0.05 ? 0.0 : -scale * log(1.0 - uniform(seed));
        c->tangential_force = (2.0 * uniform(seed) - 1.0) * 0.4 * c->normal_force;
        c->rolling_torque = (2.0 * uniform(seed) - 1.0) * 0.1 * c->normal_force;
    }
}

/* ---------------------------------------------------------------- main */

int main(void) {
    const char *base = getenv("TMPDIR");
    char folder[512];
    snprintf(folder, sizeof folder, "%s/rollcd_figures_XXXXXX", base && base[0] ? base : "/tmp");
    if (!mkdtemp(folder)) {
        perror("mkdtemp");
        return EXIT_FAILURE;
    }
    char message[512];
    uint64_t seed = 12345;

    /* Fig. 5: two series, the second without mu* and with an undefined
     * sample. */
    enum { SAMPLES = 150 };
    double strain[SAMPLES], ratio[2][SAMPLES], mu[SAMPLES], volume[2][SAMPLES];
    for (int k = 0; k < SAMPLES; k++) {
        strain[k] = 2.0 * k / (SAMPLES - 1);
        double rise = 1.0 - exp(-strain[k] / 0.1);
        for (int s = 0; s < 2; s++) {
            ratio[s][k] = (0.25 + 0.15 * s) * rise + 0.03 * (uniform(&seed) - 0.5);
            volume[s][k] = 9000.0 * (1.0 + 0.01 * s) + 40.0 * rise + 5.0 * (uniform(&seed) - 0.5);
        }
        mu[k] = ratio[0][k] + 0.01 * (uniform(&seed) - 0.5);
    }
    ratio[1][10] = NAN;
    rcdStrainSeries series[2] = {
        {.label = "μ_s = 0.4, μ_r = 0", .count = SAMPLES, .strain = strain, .wall_ratio = ratio[0],
         .mu_star = mu, .volume = volume[0]},
        {.label = "μ_s = 0.7, μ_r = 0.5", .count = SAMPLES, .strain = strain, .wall_ratio = ratio[1],
         .volume = volume[1]},
    };

    /* Fig. 6: one profile from analysis bins (one empty), one from arrays. */
    enum { SLABS = 12 };
    rcdProfileBin bins[SLABS];
    double position[SLABS], displacement[SLABS];
    for (int k = 0; k < SLABS; k++) {
        double eta = (k + 0.5) / SLABS;
        bins[k] = (rcdProfileBin){.position_lower = (double)k / SLABS, .position_upper = (k + 1.0) / SLABS,
                                  .mean_position = eta, .displacement_ratio = eta + 0.05 * sin(6.0 * eta),
                                  .count = k == 5 ? 0 : 30};
        position[k] = eta;
        displacement[k] = eta * eta;
    }
    rcdProfileCurve profiles[2] = {
        {.label = "μ_s = 0, μ_r = 0", .bins = bins, .count = SLABS},
        {.label = "μ_s = 0.8, μ_r = 0.6", .position = position, .displacement = displacement, .count = SLABS},
    };

    /* Figs. 4a, 13: the lattice, disks crossing x = 0 / L drawn twice. */
    static Lattice lattice;
    lattice_build(&lattice, &seed);
    lattice_forces(&lattice, &seed);
    CHECK_OK(rcdFrame_Validate(&lattice.frame));
    int crossing = 0;
    for (int k = 0; k < DISKS; k++) {
        const rcdDiskState *d = &lattice.disks[k];
        crossing += (d->x - d->radius < 0.0) + (d->x + d->radius > COLS);
    }
    CHECK(crossing == ROWS); /* the images are exercised */
    rcdPackingFigure packing = {.disk_count = DISKS, .disks = lattice.disks, .box_width = COLS,
                                .bottom_wall_y = 0.0, .top_wall_y = ROWS, .length_unit = 0.92};

    bool load[DISKS];
    rcdNetwork network_measures;
    CHECK_OK(rcdAnalysis_Network(&lattice.frame, load, &network_measures));
    for (int k = 0; k < DISKS; k++) load[k] = load[k] && (k % 7 != 3); /* some white disks */
    int segment_count = -1;
    CHECK_OK(rcdFigure_ContactSegments(&lattice.frame, NULL, 0, NULL, NULL, NULL, NULL, NULL, &segment_count));
    int carrying = 0;
    for (int k = 0; k < CONTACTS; k++) carrying += lattice.contacts[k].normal_force > 0.0;
    int wrapped = 0; /* right contacts of the last column, each split in two */
    for (int k = 0; k < CONTACTS; k++) {
        const rcdContactData *c = &lattice.contacts[k];
        wrapped += c->normal_force > 0.0 && c->normal_x > 0.5 && c->body_i % COLS == COLS - 1;
    }
    CHECK(segment_count == carrying + wrapped);
    double *ends = malloc(5 * (size_t)segment_count * sizeof *ends);
    double *x1 = ends, *y1 = ends + segment_count, *x2 = ends + 2 * segment_count,
           *y2 = ends + 3 * segment_count, *fn = ends + 4 * segment_count;
    int got_segments = 0;
    CHECK(rcdFigure_ContactSegments(&lattice.frame, NULL, segment_count - 1, x1, y1, x2, y2, fn,
                                    &got_segments) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(got_segments == segment_count);
    CHECK_OK(rcdFigure_ContactSegments(&lattice.frame, NULL, segment_count, x1, y1, x2, y2, fn, &got_segments));
    CHECK(got_segments == segment_count);
    double mean_force = 0.0;
    int mean_count = 0;
    CHECK_OK(rcdAnalysis_MeanNormalForce(&lattice.frame, &mean_force, &mean_count));
    rcdNetworkFigure network = {.packing = packing, .load_carrying = load,
                                .segments = {.count = segment_count, .x1 = x1, .y1 = y1, .x2 = x2, .y2 = y2,
                                             .normal_force = fn},
                                .mean_normal_force = mean_force};

    /* Figs. 14-16: real PDFs and fits of forces pooled over ten frames, and
     * a second, analytic normal-force curve as plain arrays. */
    rcdForcePool pool;
    rcdForcePool_Init(&pool, NULL);
    for (int f = 0; f < 10; f++) {
        lattice_forces(&lattice, &seed);
        CHECK_OK(rcdForcePool_AddFrame(&pool, &lattice.frame));
    }
    rcdPdfDef pdf_def = rcdDefaultPdfDef();
    const int pdf_bins = rcdPdfDef_BinCount(&pdf_def);
    double edges[RCD_QUANTITY_COUNT][64], density[RCD_QUANTITY_COUNT][64];
    rcdPdf pdfs[RCD_QUANTITY_COUNT];
    CHECK(pdf_bins > 0 && pdf_bins < 64);
    for (int q = 0; q < RCD_QUANTITY_COUNT; q++)
        CHECK_OK(rcdForcePool_Pdf(&pool, (rcdForceQuantity)q, &pdf_def, edges[q], density[q], NULL, &pdfs[q]));
    rcdForcePool_Destroy(&pool);
    enum { MODEL_BINS = 30 };
    double model_edges[MODEL_BINS + 1], model_density[MODEL_BINS];
    for (int k = 0; k <= MODEL_BINS; k++) model_edges[k] = k < 10 ? pow(10.0, -3.0 + 0.3 * k) : 1.0 + 0.25 * (k - 10);
    for (int k = 0; k < MODEL_BINS; k++) {
        /* where the figure puts each bin: geometric centre below 1 */
        double lo = model_edges[k], hi = model_edges[k + 1];
        double x = hi <= 1.0 ? sqrt(lo * hi) : 0.5 * (lo + hi);
        model_density[k] = x < 1.0 ? 0.6 * pow(x, -0.37) : 0.6 * exp(0.81 * (1.0 - x));
    }
    rcdPdf model_fit = {.bin_count = MODEL_BINS, .alpha = 0.37, .alpha_defined = true, .beta = 0.81,
                        .beta_defined = true};
    rcdPdfCurve normal_curves[2] = {
        {.label = "S1 (lattice)", .bin_count = pdf_bins, .edges = edges[0], .density = density[0], .fit = &pdfs[0]},
        {.label = "S2 (model)", .bin_count = MODEL_BINS, .edges = model_edges, .density = model_density,
         .fit = &model_fit},
    };
    rcdPdfCurve tangential_curve = {.bin_count = pdf_bins, .edges = edges[1], .density = density[1], .fit = &pdfs[1]};
    rcdPdfCurve torque_curve = {.label = "S2", .bin_count = pdf_bins, .edges = edges[2], .density = density[2],
                                .fit = &pdfs[2]};

    /* Fig. 17: analytic P(theta) of the article's shape. */
    enum { ANGLE_BINS = 36 };
    double strong[ANGLE_BINS], weak[ANGLE_BINS];
    for (int k = 0; k < ANGLE_BINS; k++) {
        double theta = (k + 0.5) * M_PI / ANGLE_BINS;
        strong[k] = (1.0 + 0.6 * cos(2.0 * (theta - 3.0 * M_PI / 4.0))) / M_PI;
        weak[k] = (1.0 + 0.2 * cos(2.0 * (theta - M_PI / 4.0))) / M_PI;
    }
    rcdOrientationFigure orientation = {.label = "S1: μ_s = 0.4, μ_r = 0", .bin_count = ANGLE_BINS,
                                        .strong = strong, .weak = weak};

    /* Figs. 18-19: levels of the lattice from the analysis (empty ones
     * skipped) and an article-like curve with a sign change as arrays. */
    enum { LEVELS = 16 };
    double thresholds[LEVELS];
    for (int k = 0; k < LEVELS; k++) thresholds[k] = 0.25 * k;
    rcdForceLevel levels[LEVELS];
    double lattice_xi0 = 0.0;
    CHECK_OK(rcdAnalysis_ForceLevels(&lattice.frame, thresholds, LEVELS, RCD_FORCE_LEVEL_BANDS, 3.0 * M_PI / 4.0,
                                     levels, &lattice_xi0));
    int nonempty = 0;
    for (int k = 0; k < LEVELS; k++) nonempty += levels[k].contact_count + levels[k].wall_contact_count > 0;
    double xi[LEVELS], a_prime[LEVELS], mu_xi[LEVELS];
    for (int k = 0; k < LEVELS; k++) {
        xi[k] = 0.125 + 0.25 * k;
        a_prime[k] = 0.4 * tanh(xi[k] - 0.9);
        mu_xi[k] = xi[k] < 0.9 ? 0.002 : 0.02 * exp(-(xi[k] - 1.0));
    }
    double s1_xi0 = 0.0;
    bool crossed = false;
    CHECK_OK(rcdForceLevels_SignChange(xi, a_prime, LEVELS, &s1_xi0, &crossed));
    CHECK(crossed);
    rcdForceLevelCurve level_curves[2] = {
        {.label = "S1", .xi = xi, .signed_anisotropy = a_prime, .mu_star = mu_xi, .count = LEVELS,
         .xi0 = s1_xi0, .xi0_defined = true},
        {.label = "lattice", .levels = levels, .count = LEVELS, .xi0 = lattice_xi0, .xi0_defined = true},
    };

    /* ---- every figure, through the whole-folder call */
    char figures[600];
    snprintf(figures, sizeof figures, "%s/figures", folder);
    rcdFigureSet set = {
        .packing = &packing,
        .strain_series = series, .strain_series_count = 2,
        .profiles = profiles, .profile_count = 2,
        .network = &network,
        .pdfs = {normal_curves, &tangential_curve, &torque_curve}, .pdf_counts = {2, 1, 1},
        .orientation = &orientation,
        .force_levels = level_curves, .force_level_count = 2,
    };
    rcdFigureDef def = rcdDefaultFigureDef();
    def.directory = figures;
    int figure_count = 0;
    message[0] = 'x';
    rcdStatus status = rcdFigure_RenderAll(&def, &set, &figure_count, message, sizeof message);
    CHECK(status == RCD_OK);
    if (status != RCD_OK) fprintf(stderr, "  RenderAll: %s\n", message);
    CHECK(message[0] == '\0');
    CHECK(figure_count == 10);

    check_figure(figures, "packing", 4, DISKS + crossing);
    check_figure(figures, "strain_series", 4, 2 * SAMPLES);
    check_figure(figures, "displacement_profile", 2, 2 * SLABS - 1);
    /* The network files hold disks (5 columns), then segments (6). */
    check_figure(figures, "load_network", 0, DISKS + crossing + segment_count);
    check_figure(figures, "force_network", 0, DISKS + crossing + segment_count);
    CHECK(data_rows(figures, "force_network", 5) == DISKS + crossing);
    CHECK(data_rows(figures, "force_network", 6) == segment_count);
    CHECK(data_rows(figures, "load_network", 6) == segment_count);
    check_figure(figures, "pdf_normal", 4, pdf_bins + MODEL_BINS);
    check_figure(figures, "pdf_tangential", 4, pdf_bins);
    check_figure(figures, "pdf_torque", 4, pdf_bins);
    check_figure(figures, "orientation", 3, 2 * ANGLE_BINS + 1);
    check_figure(figures, "force_levels", 3, LEVELS + nonempty);

    /* The scripts carry the fitted guides and the article's labels. */
    {
        char *path = figure_path(figures, "pdf_normal", ".gp");
        char *script = slurp(path, NULL);
        free(path);
        CHECK(script && strstr(script, "alpha_1 = 0.37") && strstr(script, "beta_1 = 0.81"));
        CHECK(script && strstr(script, "f_n/⟨f_n⟩") && strstr(script, "P_n"));
        CHECK(script && strstr(script, "set logscale xy"));
        free(script);
        /* The model curve's prefactor is exact: P = 0.6 x^-0.37 below 1. */
        path = figure_path(figures, "pdf_normal", ".dat");
        script = slurp(path, NULL);
        free(path);
        char *fit = script ? strstr(script, "# fit below the mean: P = 0.6 x^-0.37") : NULL;
        CHECK(fit != NULL);
        free(script);
        path = figure_path(figures, "force_levels", ".gp");
        script = slurp(path, NULL);
        free(path);
        CHECK(script && strstr(script, "xi0_0 = ") && strstr(script, "ξ_0"));
        free(script);
    }

    /* ---- a single figure with its own name, and a redraw */
    def.directory = folder;
    status = rcdFigure_Orientation(&def, "s2_orientation", &orientation, message, sizeof message);
    CHECK(status == RCD_OK);
    check_figure(folder, "s2_orientation", 3, 2 * ANGLE_BINS + 1);
    CHECK(no_temporaries(folder));
    CHECK_OK(rcdFigure_Render(&def, "s2_orientation", message, sizeof message));

    /* ---- absent inputs are skipped */
    rcdFigureSet only = {.orientation = &orientation};
    rcdFigureDef quiet = def;
    quiet.render = false;
    char sparse[600];
    snprintf(sparse, sizeof sparse, "%s/sparse", folder);
    quiet.directory = sparse;
    CHECK_OK(rcdFigure_RenderAll(&quiet, &only, &figure_count, message, sizeof message));
    CHECK(figure_count == 1);
    CHECK(exists(sparse, "orientation", ".dat") && exists(sparse, "orientation", ".gp"));
    CHECK(!exists(sparse, "orientation", ".png") && !exists(sparse, "packing", ".dat"));

    /* ---- failures */
    char missing[600];
    snprintf(missing, sizeof missing, "%s/no/such/folder", folder);
    rcdFigureDef nowhere = def;
    nowhere.directory = missing;
    message[0] = '\0';
    status = rcdFigure_StrainSeries(&nowhere, NULL, series, 2, message, sizeof message);
    CHECK(status == RCD_ERR_IO);
    CHECK(strstr(message, "no/such/folder") != NULL && strstr(message, "strain_series") != NULL);
    CHECK(rcdFigure_StrainSeries(&nowhere, NULL, series, 2, NULL, 0) == RCD_ERR_IO); /* no buffer */
    status = rcdFigure_RenderAll(&nowhere, &set, &figure_count, message, sizeof message);
    CHECK(status == RCD_ERR_IO && message[0] != '\0');

    rcdFigureDef no_gnuplot = def;
    no_gnuplot.gnuplot = "rollcd-no-such-gnuplot-program";
    status = rcdFigure_Orientation(&no_gnuplot, "lost", &orientation, message, sizeof message);
    CHECK(status == RCD_ERR_STATE);
    CHECK(strstr(message, "rollcd-no-such-gnuplot-program") != NULL && strstr(message, "lost.gp") != NULL);
    CHECK(exists(folder, "lost", ".dat") && exists(folder, "lost", ".gp") && !exists(folder, "lost", ".png"));

    {
        char *path = figure_path(folder, "broken", ".gp");
        FILE *file = fopen(path, "w");
        free(path);
        if (file) {
            fputs("set terminal pngcairo\nset output 'broken.png'\nplot no_such_function(x)\n", file);
            fclose(file);
        }
        status = rcdFigure_Render(&def, "broken", message, sizeof message);
        CHECK(status == RCD_ERR_STATE);
        CHECK(strstr(message, "exit status") != NULL && strstr(message, "undefined") != NULL);
    }

    CHECK(rcdFigure_Orientation(&def, "../escape", &orientation, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdFigure_Orientation(&def, "with space", &orientation, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    double bad_strain[3] = {0.0, NAN, 1.0}, some[3] = {1, 2, 3};
    rcdStrainSeries bad = {.count = 3, .strain = bad_strain, .wall_ratio = some};
    status = rcdFigure_StrainSeries(&def, "bad", &bad, 1, message, sizeof message);
    CHECK(status == RCD_ERR_INVALID_ARGUMENT && strstr(message, "strain[1]") != NULL);
    CHECK(!exists(folder, "bad", ".dat"));
    rcdStrainSeries empty = {.count = 3, .strain = some};
    CHECK(rcdFigure_StrainSeries(&def, "empty", &empty, 1, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdFigure_ForcePdf(&def, NULL, RCD_QUANTITY_COUNT, normal_curves, 2, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);

    free(ends);
    int result = check_report("test_io_figures");
    /* ROLLCD_KEEP_FIGURES=1 keeps the folder for looking at the figures. */
    const char *keep = getenv("ROLLCD_KEEP_FIGURES");
    if (result == EXIT_SUCCESS && !(keep && keep[0] && strcmp(keep, "0") != 0))
        remove_tree(folder);
    else
        fprintf(stderr, "figures left in %s\n", folder);
    return result;
}
