/* Study figures: maps, cuts and partial coefficients over a synthetic
 * (mu_s, mu_r) grid, drawn by the real gnuplot. The traced contour lines
 * must lie where the field has the level (a plane, so linear interpolation
 * is exact); a missing case leaves a hole, not an empty figure; bad grids
 * and names are refused. */
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "rollcd/study_figures.h"

enum { NS = 5, NR = 4 };
static const double mu_s[NS] = {0.0, 0.2, 0.4, 0.6, 0.8};
static const double mu_r[NR] = {0.0, 0.05, 0.1, 0.2}; /* uneven on purpose */

static bool exists(const char *folder, const char *name, const char *suffix) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s%s", folder, name, suffix);
    struct stat info;
    return stat(path, &info) == 0 && info.st_size > 0;
}

static bool file_has(const char *folder, const char *name, const char *text) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", folder, name);
    FILE *f = fopen(path, "r");
    if (!f) return false;
    static char content[1 << 16];
    const size_t length = fread(content, 1, sizeof content - 1, f);
    fclose(f);
    content[length] = '\0';
    return strstr(content, text) != NULL;
}

/* The rows "x y level" of block 1 (contours) or 2 (zero line) of a map. */
static int block_rows(const char *folder, const char *name, int wanted, double *max_residual,
                      double (*field)(double, double)) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s.dat", folder, name);
    FILE *f = fopen(path, "r");
    if (!f) return -1;
    char line[512];
    int block = 0, blanks = 0, rows = 0;
    *max_residual = 0.0;
    while (fgets(line, sizeof line, f)) {
        if (line[0] == '\n') {
            if (++blanks == 2) block++;
            continue;
        }
        blanks = 0;
        if (line[0] == '#' || block != wanted) continue;
        double x, y, level;
        if (sscanf(line, "%lf %lf %lf", &x, &y, &level) != 3 || isnan(x)) continue;
        *max_residual = fmax(*max_residual, fabs(field(x, y) - level));
        rows++;
    }
    fclose(f);
    return rows;
}

static double plane(double s, double r) { return 0.3 + s + 2.0 * r; }
static double tilted(double s, double r) { return s - 2.0 * r - 0.3; } /* zero on s = 2 r + 0.3 */

int main(void) {
    char folder[128];
    snprintf(folder, sizeof folder, "/tmp/rollcd-test-study-figures-%ld", (long)getpid());
    CHECK(mkdir(folder, 0777) == 0);
    double value[NS * NR], error[NS * NR], k[NS * NR], parts[4][NS * NR];
    for (int i = 0; i < NS; i++)
        for (int j = 0; j < NR; j++) {
            value[i * NR + j] = plane(mu_s[i], mu_r[j]);
            error[i * NR + j] = 0.01;
            k[i * NR + j] = tilted(mu_s[i], mu_r[j]);
            for (int p = 0; p < 4; p++) parts[p][i * NR + j] = 0.25 * value[i * NR + j] * (p + 1) / 2.5;
        }
    const rcdStudyGrid grid = {"test grid", NS, NR, mu_s, mu_r};
    const rcdStudyQuantity q = {"mu_star", "μ^*", value, error};
    const rcdStudyQuantity kq = {"k", "k", k, NULL};
    rcdFigureDef def = rcdDefaultFigureDef();
    def.directory = folder;
    char message[1024];

    /* A map with its boundary: contour lines and the zero line exactly on
     * their levels (the fields are planes). */
    CHECK_OK(rcdStudyFigure_Map(&def, "map", &grid, &q, &kq, "k = 0", message, sizeof message));
    if (message[0]) fprintf(stderr, "%s\n", message);
    CHECK(exists(folder, "map", ".dat") && exists(folder, "map", ".gp"));
    CHECK(exists(folder, "map", ".png") && exists(folder, "map", ".svg"));
    /* Readable: the title names the quantity, the study's name sits in a
     * corner, and the margin leaves room for the colour bar's label. */
    CHECK(file_has(folder, "map.gp", "set title 'μ^* over (μ_s, μ_r)'"));
    CHECK(file_has(folder, "map.gp", "set label 2 'test grid' at screen 0.99, screen 0.02 right noenhanced"));
    CHECK(file_has(folder, "map.gp", "set rmargin 12") && file_has(folder, "map.gp", "set cblabel 'μ^*'"));
    double residual = 0.0;
    CHECK(block_rows(folder, "map", 1, &residual, plane) > 10);
    CHECK(residual < 1e-9);
    const int zero_rows = block_rows(folder, "map", 2, &residual, tilted);
    CHECK(zero_rows >= 2 && zero_rows % 2 == 0);
    CHECK(residual < 1e-9);

    /* A missing case: a hole in the map, the figure still drawn, and no
     * contour through the cells that touch it. */
    value[2 * NR + 1] = NAN;
    k[2 * NR + 1] = NAN;
    CHECK_OK(rcdStudyFigure_Map(&def, "holed", &grid, &q, &kq, "k = 0", message, sizeof message));
    CHECK(exists(folder, "holed", ".png"));
    CHECK(block_rows(folder, "holed", 1, &residual, plane) > 0 && residual < 1e-9);

    CHECK_OK(rcdStudyFigure_Cuts(&def, "cuts", &grid, &q, 3, message, sizeof message));
    /* Two panels: room above each frame for "(a)" and "(b)". */
    CHECK(file_has(folder, "cuts.gp", "set multiplot layout 1,2\nset tmargin 3"));
    CHECK(file_has(folder, "cuts.gp", "set label 1 '(a)'") && file_has(folder, "cuts.gp", "set label 1 '(b)'"));
    CHECK(exists(folder, "cuts", ".png") && exists(folder, "cuts", ".svg"));
    rcdStudyQuantity pq[4];
    for (int p = 0; p < 4; p++) pq[p] = (rcdStudyQuantity){"part", "part", parts[p], NULL};
    CHECK_OK(rcdStudyFigure_Partial(&def, "partial", &grid, pq, 4, &q, 0.4, 0.1, message, sizeof message));
    CHECK(exists(folder, "partial", ".png"));

    /* The whole set; a one-row grid gets the cuts only. */
    const rcdStudyFigureSet set = {grid, &q, &kq, &q, &q, &kq, pq, 4, 0.4, 0.1};
    int drawn = 0;
    CHECK_OK(rcdStudyFigure_RenderAll(&def, &set, &drawn, message, sizeof message));
    CHECK(drawn == 7);
    const rcdStudyFigureSet line = {{"line", NS, 1, mu_s, mu_r}, &q, &kq, &q, &q, &kq, pq, 4, 0.4, 0.1};
    def.render = false;
    CHECK_OK(rcdStudyFigure_RenderAll(&def, &line, &drawn, message, sizeof message));
    CHECK(drawn == 2);

    /* A study still running: no case yet at mu_r = 0.1 (index 2). The cuts
     * leave that curve out, the partial figure draws its mu_s = 0.4 panel
     * alone, which gnuplot would refuse with every point undefined. */
    double open_value[NS * NR], open_parts[4][NS * NR];
    for (int n = 0; n < NS * NR; n++) {
        const bool missing = n % NR == 2;
        open_value[n] = missing ? NAN : value[n];
        for (int p = 0; p < 4; p++) open_parts[p][n] = missing ? NAN : parts[p][n];
    }
    value[2 * NR + 1] = plane(mu_s[2], mu_r[1]);
    open_value[2 * NR + 1] = value[2 * NR + 1];
    const rcdStudyQuantity open_q = {"mu_star", "μ^*", open_value, error};
    rcdStudyQuantity open_pq[4];
    for (int p = 0; p < 4; p++) open_pq[p] = (rcdStudyQuantity){"part", "part", open_parts[p], NULL};
    def.render = true;
    CHECK_OK(rcdStudyFigure_Cuts(&def, "open_cuts", &grid, &open_q, 3, message, sizeof message));
    CHECK(exists(folder, "open_cuts", ".png"));
    CHECK(!file_has(folder, "open_cuts.dat", "mu_r = 0.1\n"));
    CHECK(file_has(folder, "open_cuts.dat", "mu_r = 0.05\n") && file_has(folder, "open_cuts.dat", "mu_r = 0.2\n"));
    /* The curves along mu_r have no row at mu_r = 0.1, so they join its neighbours (a NaN row breaks a line). */
    CHECK(!file_has(folder, "open_cuts.dat", "NaN"));
    CHECK_OK(rcdStudyFigure_Partial(&def, "open_partial", &grid, open_pq, 4, &open_q, 0.4, 0.1, message,
                                    sizeof message));
    CHECK(exists(folder, "open_partial", ".png"));
    CHECK(!file_has(folder, "open_partial.gp", "multiplot"));
    CHECK(file_has(folder, "open_partial.gp", "index 0 ") && !file_has(folder, "open_partial.gp", "index 1 "));
    /* Nor at mu_s = 0.4: no panel left, refused alone, skipped in the set. */
    for (int j = 0; j < NR; j++) {
        open_value[2 * NR + j] = NAN;
        for (int p = 0; p < 4; p++) open_parts[p][2 * NR + j] = NAN;
    }
    CHECK(rcdStudyFigure_Partial(&def, "none", &grid, open_pq, 4, &open_q, 0.4, 0.1, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message, "fewer than two cases") != NULL);
    const rcdStudyFigureSet open_set = {grid, &open_q, &kq, &q, &q, &kq, open_pq, 4, 0.4, 0.1};
    def.render = false;
    CHECK_OK(rcdStudyFigure_RenderAll(&def, &open_set, &drawn, message, sizeof message));
    CHECK(drawn == 6);

    /* A study of chosen pairs: one case on the cut at mu_r = 0.1 and none
     * on the one at mu_s = 0.4. A panel of one point has no abscissa range
     * (gnuplot refused it: "x range is invalid"): refused alone, skipped in
     * the set, which draws the rest. */
    double pair_value[NS * NR], pair_parts[4][NS * NR];
    for (int n = 0; n < NS * NR; n++) {
        pair_value[n] = NAN;
        for (int p = 0; p < 4; p++) pair_parts[p][n] = NAN;
    }
    for (int n = 0; n < 2; n++) { /* (0.2, 0.1) and its mirror-like neighbour (0.6, 0.05) */
        const int i = n == 0 ? 1 : 3, j = n == 0 ? 2 : 1;
        pair_value[i * NR + j] = plane(mu_s[i], mu_r[j]);
        for (int p = 0; p < 4; p++) pair_parts[p][i * NR + j] = parts[p][i * NR + j];
    }
    const rcdStudyQuantity pair_q = {"mu_star", "μ^*", pair_value, error};
    rcdStudyQuantity pair_pq[4];
    for (int p = 0; p < 4; p++) pair_pq[p] = (rcdStudyQuantity){"part", "part", pair_parts[p], NULL};
    def.render = true;
    CHECK(rcdStudyFigure_Partial(&def, "pairs_partial", &grid, pair_pq, 4, &pair_q, 0.4, 0.1, message,
                                 sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message, "fewer than two cases") != NULL);
    CHECK(!exists(folder, "pairs_partial", ".gp"));
    const rcdStudyFigureSet pair_set = {grid, &pair_q, &kq, &pair_q, &pair_q, &kq, pair_pq, 4, 0.4, 0.1};
    CHECK_OK(rcdStudyFigure_RenderAll(&def, &pair_set, &drawn, message, sizeof message));
    CHECK(drawn == 6);

    /* Refusals. */
    const double descending[2] = {0.4, 0.2};
    const rcdStudyGrid bad_grid = {NULL, 2, NR, descending, mu_r};
    CHECK(rcdStudyFigure_Map(&def, "bad", &bad_grid, &q, NULL, NULL, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message, "ascending") != NULL);
    const rcdStudyGrid thin = {NULL, NS, 1, mu_s, mu_r};
    CHECK(rcdStudyFigure_Map(&def, "thin", &thin, &q, NULL, NULL, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdStudyFigure_Map(&def, "../up", &grid, &q, NULL, NULL, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    double nothing[NS * NR];
    for (int n = 0; n < NS * NR; n++) nothing[n] = NAN;
    const rcdStudyQuantity empty = {"xi0", "ξ_0", nothing, NULL};
    CHECK(rcdStudyFigure_Map(&def, "empty", &grid, &empty, NULL, NULL, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message, "no value") != NULL);
    def.directory = "/nonexistent/folder";
    CHECK(rcdStudyFigure_Cuts(&def, "cuts", &grid, &q, 0, message, sizeof message) == RCD_ERR_IO);

    char command[256];
    snprintf(command, sizeof command, "rm -rf '%s'", folder);
    if (check_failures == 0 && system(command) != 0) fprintf(stderr, "could not remove %s\n", folder);
    return check_report("test_io_study_figures");
}
