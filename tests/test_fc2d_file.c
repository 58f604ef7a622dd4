/* The .dat reader and writer: exact round trips in the three storages
 * (synthetic problems, the stored ones), a rolling problem written by
 * Siconos itself, and malformed files refused with one line naming the file
 * and line: every truncation of small files, wrong counts, sizes, indices,
 * numbers and bytes. */
#include "check.h"
#include "io_helpers.h"
#include "rollcd/problem.h"

#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

static char temp_dir[256];

static bool same_problem(const rcdFrictionProblem *a, const rcdFrictionProblem *b) {
    if (a->dimension != b->dimension || a->contact_count != b->contact_count) return false;
    const int d = a->dimension, nc = a->contact_count;
    const int64_t blocks = rcdBlockMatrix_BlockCount(&a->W);
    if (blocks != rcdBlockMatrix_BlockCount(&b->W)) return false;
    for (int c = 0; c <= nc; c++)
        if (a->W.row_start[c] != b->W.row_start[c]) return false;
    for (int64_t k = 0; k < blocks; k++)
        if (a->W.block_column[k] != b->W.block_column[k]) return false;
    if (blocks > 0 && memcmp(a->W.values, b->W.values, (size_t)blocks * d * d * sizeof(double)) != 0) return false;
    if (nc > 0 && memcmp(a->q, b->q, (size_t)nc * d * sizeof(double)) != 0) return false;
    for (int c = 0; c < nc; c++) {
        if (a->mu[c] != b->mu[c]) return false;
        if (d == 3 && a->mu_r[c] != b->mu_r[c]) return false;
    }
    return true;
}

/* A problem with coupled blocks, off-diagonal blocks, an empty block row
 * pattern and values that need all 17 digits. */
static void synthetic_problem(int d, int nc, rcdFrictionProblem *p) {
    int64_t count = 0;
    int *rows = malloc((size_t)(nc * 3 * d * d) * sizeof *rows);
    int *cols = malloc((size_t)(nc * 3 * d * d) * sizeof *cols);
    double *vals = malloc((size_t)(nc * 3 * d * d) * sizeof *vals);
    for (int c = 0; c < nc; c++) {
        const int partners[3] = {c, (c + 1) % nc, (c + 3) % nc};
        for (int k = 0; k < 3; k++) {
            if (k > 0 && partners[k] == c) continue;
            for (int i = 0; i < d; i++)
                for (int j = 0; j < d; j++) {
                    rows[count] = c * d + i;
                    cols[count] = partners[k] * d + j;
                    vals[count++] = (k == 0 && i == j ? 3.0 : 0.0) + sin(1.0 + c * 7.3 + k * 1.1 + i * 0.37 + j) / 3.0;
                }
        }
    }
    memset(p, 0, sizeof *p);
    p->dimension = d;
    p->contact_count = nc;
    CHECK_OK(rcdBlockMatrix_FromEntries(d, nc, count, rows, cols, vals, &p->W));
    p->q = malloc((size_t)(nc * d) * sizeof *p->q);
    p->mu = malloc((size_t)nc * sizeof *p->mu);
    p->mu_r = d == 3 ? malloc((size_t)nc * sizeof *p->mu_r) : NULL;
    for (int i = 0; i < nc * d; i++) p->q[i] = cos(0.1 + i * 2.9) * 1e-3;
    for (int c = 0; c < nc; c++) {
        p->mu[c] = c == 1 ? INFINITY : 0.1 * (c % 7) + 1.0 / 3.0;
        if (d == 3) p->mu_r[c] = c == 2 ? INFINITY : 0.01 * c;
    }
    free(rows);
    free(cols);
    free(vals);
}

static void check_round_trip(const rcdFrictionProblem *p, const char *label, bool dense) {
    for (int storage = 0; storage <= 2; storage++) {
        if (storage == RCD_STORAGE_DENSE && !dense) continue;
        char path[512], message[512];
        snprintf(path, sizeof path, "%s/%s.%d.dat", temp_dir, label, storage);
        CHECK_OK(rcdFrictionProblem_Write(path, p, (rcdMatrixStorage)storage, message, sizeof message));
        rcdFrictionProblem back;
        const rcdStatus s = rcdFrictionProblem_Read(path, &back, message, sizeof message);
        CHECK_OK(s);
        if (s != RCD_OK) {
            fprintf(stderr, "%s\n", message);
            continue;
        }
        CHECK(back.storage == (rcdMatrixStorage)storage);
        if (!same_problem(p, &back)) {
            fprintf(stderr, "round trip of %s in storage %d differs\n", label, storage);
            CHECK(false);
        }
        rcdFrictionProblem_Free(&back);
        unlink(path);
    }
}

/* The message of a refused input: one line "NAME:LINE: ..." with the
 * expected line number. */
static void check_refused(const char *text, int line, const char *needle) {
    rcdFrictionProblem p;
    char message[512];
    const rcdStatus s = rcdFrictionProblem_ReadMemory("bad.dat", text, strlen(text), &p, message, sizeof message);
    CHECK(s == RCD_ERR_INVALID_ARGUMENT);
    char prefix[64];
    snprintf(prefix, sizeof prefix, "bad.dat:%d: ", line);
    const bool ok = strncmp(message, prefix, strlen(prefix)) == 0 && !strchr(message, '\n') &&
                    (!needle || strstr(message, needle));
    if (!ok || s != RCD_ERR_INVALID_ARGUMENT)
        fprintf(stderr, "refusing (expected line %d, '%s'): status %d, message '%s'\n", line, needle ? needle : "",
                (int)s, message);
    CHECK(ok);
    CHECK(p.contact_count == 0 && p.q == NULL && p.W.row_start == NULL);
}

/* Every prefix of a valid file either is still a valid problem (when the cut
 * falls in trailing text or inside the last number) or is refused with a
 * one-line message naming the file and a line. */
static void check_truncations(const char *text) {
    const size_t n = strlen(text);
    int refused = 0;
    for (size_t cut = 0; cut < n; cut++) {
        char *copy = malloc(cut + 1); /* exact size: any read past the cut is an overflow */
        memcpy(copy, text, cut);
        rcdFrictionProblem p;
        char message[512];
        const rcdStatus s = rcdFrictionProblem_ReadMemory("cut.dat", copy, cut, &p, message, sizeof message);
        CHECK(s == RCD_OK || s == RCD_ERR_INVALID_ARGUMENT);
        if (s != RCD_OK) {
            refused++;
            CHECK(strncmp(message, "cut.dat:", 8) == 0 && !strchr(message, '\n'));
        }
        rcdFrictionProblem_Free(&p);
        free(copy);
    }
    CHECK(refused > (int)n * 9 / 10);
}

static const char *small_sparse_block =
    "2\n2\n1\n4\n4\n3\n2\n2\n2\t4\t\n2\t4\t\n3\n3\n0\t2\t3\t\n0\t1\t1\t\n"
    "0\n1.5\n0.25\n0.25\n2.0\n1\n0.1\n0.0\n0.0\n0.2\n2\n1.0\n0.0\n0.0\n1.0\n"
    "-1.0 0.5 -2.0 0.0 \n0.3 0.9 \n";
static const char *small_dense =
    "3\n1\n0\n3\n3\n3\t3\n 1.0 0.1 0.0 \n 0.1 2.0 0.3 \n 0.0 0.3 4.0 \n-1.0 0.2 0.1 \n0.5 \n0.05 \n";
static const char *small_sparse =
    "2\n1\n2\n2\n2\n2\nCSparse Version 3.1.9, May 4, 2016.  Copyright (c) Timothy A. Davis, 2006-2016\n"
    "2-by-2, nzmax: 3 nnz: 3, 1-norm: 2.5\n    col 0 : locations 0 to 1\n      0 : 2\n      1 : 0.5\n"
    "    col 1 : locations 2 to 2\n      1 : 1\n-1.0 0.25 \n0.4 \n";
static const char *small_triplet =
    "2\n1\n2\n2\n2\n1\nCSparse Version 3.1.9, May 4, 2016.  Copyright (c) Timothy A. Davis, 2006-2016\n"
    "triplet: 2-by-2, nzmax: 2 nnz: 2\n    0 0 : 2\n    1 1 : 1\n-1.0 0.25 \n0.4 \n";

static void test_small_files(void) {
    const char *texts[4] = {small_sparse_block, small_dense, small_sparse, small_triplet};
    for (int k = 0; k < 4; k++) {
        rcdFrictionProblem p;
        char message[512];
        CHECK_OK(rcdFrictionProblem_ReadMemory("small.dat", texts[k], strlen(texts[k]), &p, message, sizeof message));
        if (message[0]) fprintf(stderr, "%s\n", message);
        check_round_trip(&p, "small", true);
        rcdFrictionProblem_Free(&p);
        check_truncations(texts[k]);
    }
    /* Values where they belong: the sparse block file's block (1, 0) is
     * block 2 with column-major values 1, 0, 0, 1... and block (0, 1) is
     * block 1 = [[0.1, 0], [0, 0.2]]. */
    rcdFrictionProblem p;
    CHECK_OK(rcdFrictionProblem_ReadMemory("small.dat", small_sparse_block, strlen(small_sparse_block), &p, NULL, 0));
    const double *b01 = rcdBlockMatrix_Find(&p.W, 0, 1), *b00 = rcdBlockMatrix_Find(&p.W, 0, 0);
    CHECK(b01 && b00 && b01[0] == 0.1 && b01[3] == 0.2 && b00[1] == 0.25 && b00[3] == 2.0);
    CHECK(p.q[2] == -2.0 && p.mu[1] == 0.9);
    rcdFrictionProblem_Free(&p);
    /* The dense file is column-major: W(0, 1) = 0.1 and W(2, 1) = 0.3. */
    CHECK_OK(rcdFrictionProblem_ReadMemory("small.dat", small_dense, strlen(small_dense), &p, NULL, 0));
    CHECK(p.dimension == 3 && p.mu_r && p.mu_r[0] == 0.05);
    const double *b = rcdBlockMatrix_Find(&p.W, 0, 0);
    CHECK(b && b[1] == 0.1 && b[7] == 0.3 && b[8] == 4.0);
    rcdFrictionProblem_Free(&p);
}

static void test_refusals(void) {
    check_refused("", 1, "end of file");
    check_refused("4\n1\n", 1, "dimension");
    check_refused("2\n-1\n", 2, "contacts");
    check_refused("2\n5000000\n0\n", 2, "too short");
    check_refused("2\n1\n7\n2\n2\n", 3, "storage");
    check_refused("2\n1\n0\n3\n3\n", 4, "size0");
    check_refused("2\n1\n0\n2\n2\n2\t2\n1 0\n0 x\n-1 0\n0.3\n", 8, "'x'");
    check_refused("2\n1\n0\n2\n2\n2\t2\n1 0\n0 nan\n-1 0\n0.3\n", 8, "finite");
    check_refused("2\n1\n0\n2\n2\n2\t2\n1 0\n0 1\n-1 inf\n0.3\n", 9, "finite");
    check_refused("2\n1\n0\n2\n2\n2\t2\n1 0\n0 1\n-1 0\n-0.3\n", 10, "mu[0]");
    check_refused("2\n1\n0\n2\n2\n2\t2\n1 0\n0 1\n-1 0\n-inf\n", 10, "mu[0]");
    check_refused("2\n1\n0\n2\n2\n2\t2\n1 0\n0 1\n-1 0\n", 9, "mu[0]");
    check_refused("3\n1\n0\n3\n3\n3\t3\n1 0 0\n0 1 0\n0 0 1\n-1 0 0\n0.3\n", 11, "mu_r[0]");
    check_refused("2\n1\n0\n2\n2\n2\t2\n1 0\n0 100000000000000000000000000000000000000000000000000000000000000000000000000\n", 8,
                  "too long");
    /* Sparse block: sizes, indices and block numbers. */
    check_refused("2\n2\n1\n4\n4\n1\n2\n2\n2\t3\t\n", 9, "blocksize0");
    check_refused("2\n2\n1\n4\n4\n1\n2\n2\n2\t4\t\n2\t4\t\n2\n", 11, "filled1");
    check_refused("2\n2\n1\n4\n4\n1\n2\n2\n2\t4\t\n2\t4\t\n3\n1\n0\t1\t0\t\n", 13, "index1_data[2]");
    check_refused("2\n2\n1\n4\n4\n1\n2\n2\n2\t4\t\n2\t4\t\n3\n1\n0\t1\t1\t\n5\t\n", 14, "index2_data[0]");
    check_refused("2\n2\n1\n4\n4\n1\n2\n2\n2\t4\t\n2\t4\t\n3\n1\n0\t1\t1\t\n0\t\n3\n", 15, "block number");
    check_refused("2\n2\n1\n4\n4\n900\n", 6, "too short");
    /* Sparse: origin, banner, shape, columns, locations, rows, nnz. */
    check_refused("2\n1\n2\n2\n2\n3\n", 6, "origin");
    check_refused("2\n1\n2\n2\n2\n2 x\nCSparse\n", 6, "after the sparse origin");
    check_refused("2\n1\n2\n2\n2\n2\nCSpars\n", 7, "banner");
    check_refused("2\n1\n2\n2\n2\n2\nCSparse banner\n3-by-2, nzmax: 1 nnz: 1, 1-norm: 1\n", 8, "shape");
    check_refused("2\n1\n2\n2\n2\n2\nCSparse banner\n2-by-2, nzmax: 1 nnz: 1, 1-norm: 1\n    col 1 : locations 0 to 0\n",
                  9, "column number");
    check_refused("2\n1\n2\n2\n2\n2\nCSparse banner\n2-by-2, nzmax: 1 nnz: 1, 1-norm: 1\n    col 0 : locations 0 to 0\n"
                  "      2 : 1.0\n",
                  10, "row index");
    check_refused("2\n1\n2\n2\n2\n2\nCSparse banner\n2-by-2, nzmax: 1 nnz: 1, 1-norm: 1\n    col 0 : locations 0 to 1\n",
                  9, "last location");
    check_refused("2\n1\n2\n2\n2\n2\nCSparse banner\n2-by-2, nzmax: 2 nnz: 2, 1-norm: 1\n    col 0 : locations 0 to 0\n"
                  "      0 : 1.0\n    col 1 : locations 1 to 0\n-1 0\n0.3\n",
                  11, "nnz");
    check_refused("2\n1\n2\n2\n2\n1\nCSparse banner\ntriplet: 2-by-2, nzmax: 1 nnz: 1\n    0 5 : 1.0\n", 9,
                  "column index");
    /* A NUL byte inside a number. */
    const char with_nul[] = "2\n1\n0\n2\n2\n2\t2\n1 0\n0 1\n-1 0\n0.\0003\n";
    rcdFrictionProblem p;
    char message[256];
    CHECK(rcdFrictionProblem_ReadMemory("nul.dat", with_nul, sizeof with_nul - 1, &p, message, sizeof message) ==
          RCD_ERR_INVALID_ARGUMENT);
    CHECK(strncmp(message, "nul.dat:10: ", 12) == 0 && strstr(message, "NUL"));
    /* Trailing text after the last coefficient is ignored, as Siconos does. */
    const char *trailing = "2\n1\n0\n2\n2\n2\t2\n1 0\n0 1\n-1 0\n0.3\n1\n";
    CHECK_OK(rcdFrictionProblem_ReadMemory("t.dat", trailing, strlen(trailing), &p, NULL, 0));
    rcdFrictionProblem_Free(&p);
    /* Files that are not there, writes that cannot happen. */
    CHECK(rcdFrictionProblem_Read("/nonexistent/x.dat", &p, message, sizeof message) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(strstr(message, "/nonexistent/x.dat: cannot open") == message);
    rcdFrictionProblem small;
    CHECK_OK(rcdFrictionProblem_ReadMemory("s.dat", small_dense, strlen(small_dense), &small, NULL, 0));
    CHECK(rcdFrictionProblem_Write("/nonexistent/dir/x.dat", &small, RCD_STORAGE_SPARSE_BLOCK, message,
                                   sizeof message) == RCD_ERR_IO);
    CHECK(strstr(message, "/nonexistent/dir/x.dat: cannot write problem") == message);
    rcdFrictionProblem_Free(&small);
}

/* Siconos 4.4 wrote this rolling problem and solved it (PROVENANCE.txt). */
static void test_siconos_rolling_file(const char *source) {
    char path[4096];
    snprintf(path, sizeof path, "%s/tests/data/fc2d/rolling_fc2d_dense_3contacts.dat", source);
    rcdFrictionProblem p;
    char message[512];
    const rcdStatus s = rcdFrictionProblem_Read(path, &p, message, sizeof message);
    CHECK_OK(s);
    if (s != RCD_OK) {
        fprintf(stderr, "%s\n", message);
        return;
    }
    CHECK(p.dimension == 3 && p.contact_count == 3 && p.storage == RCD_STORAGE_DENSE);
    CHECK(p.mu[1] == 0.5 && p.mu_r[2] == 0.2);
    const double siconos[9] = {0, 0, 0, 0.026937195408377492, -0.013468597704188746, 0.0013468597704188747,
                               0.13996719061638702, -0.027993438123277405, -0.027993438123277405};
    double r[9], u[9];
    rcdProblemSolverOptions o = rcdDefaultProblemSolverOptions();
    o.tolerance = 1e-12;
    rcdProblemSolveReport rep;
    CHECK_OK(rcdFrictionProblem_Solve(&p, &o, r, u, &rep));
    CHECK(rep.converged);
    for (int k = 0; k < 9; k++) CHECK(fabs(r[k] - siconos[k]) <= 1e-9);
    /* Siconos's own error of its solution was 2.1e-11 (rolling_fc2d_compute_error). */
    rcdFrictionProblem_Velocity(&p, siconos, u);
    CHECK(rcdFrictionProblem_SiconosError(&p, siconos, u) < 1e-10);
    check_round_trip(&p, "rolling", true);
    rcdFrictionProblem_Free(&p);
}

static void test_stored_round_trips(const char *source) {
    const char *names[] = {"FrictionContactProblem00071.dat", "FC2D_SliderCrankLagrangian00000.dat",
                           "FrictionContactProblem00374.dat", "fc2d_granularflowonwall_00667_00000.dat"};
    for (int k = 0; k < 4; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/tests/data/fc2d/%s", source, names[k]);
        rcdFrictionProblem p;
        if (rcdFrictionProblem_Read(path, &p, NULL, 0) != RCD_OK) {
            CHECK(false);
            continue;
        }
        check_round_trip(&p, names[k], p.contact_count * p.dimension <= 1000);
        rcdFrictionProblem_Free(&p);
    }
}

int main(void) {
    const char *source = getenv("ROLLCD_SOURCE_DIR");
    if (!source) source = ".";
    snprintf(temp_dir, sizeof temp_dir, "/tmp/rollcd_fc2d_file_%ld", (long)getpid());
    CHECK(mkdir(temp_dir, 0777) == 0);
    for (int d = 2; d <= 3; d++) {
        rcdFrictionProblem p;
        synthetic_problem(d, 9, &p);
        CHECK_OK(rcdFrictionProblem_Validate(&p));
        check_round_trip(&p, d == 2 ? "synthetic2" : "synthetic3", true);
        rcdFrictionProblem_Free(&p);
    }
    rcdFrictionProblem empty;
    CHECK_OK(rcdFrictionProblem_ReadMemory("e.dat", "2\n0\n1\n0\n0\n0\n\n\n", 16, &empty, NULL, 0));
    CHECK(empty.contact_count == 0);
    check_round_trip(&empty, "empty", true);
    rcdFrictionProblem_Free(&empty);
    test_small_files();
    test_refusals();
    test_siconos_rolling_file(source);
    test_stored_round_trips(source);
    rmdir(temp_dir);
    return check_report("test_fc2d_file");
}
