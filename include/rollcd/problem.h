/* rollcd problems: frictional contact problems in the W-form, as Siconos
 * numerics stores them, solved by rollcd's own NLGS.
 *
 *     u = W r + q,   for every contact c:  (r_c, u_c) obey the contact laws
 *
 * with W the Delassus operator (H^T M^-1 H), q the free local velocity and,
 * per contact, the unknowns
 *     dimension 2: (r_n, r_t)      Siconos's FrictionContactProblem in 2D
 *     dimension 3: (r_n, r_t, m)   Siconos's RollingFrictionContactProblem in 2D
 * Laws: Signorini on n; Coulomb |r_t| <= mu r_n, r_t opposing u_t when at the
 * bound, u_t = 0 inside; rolling |m| <= mu_r r_n likewise with u_m. Note that
 * mu_r here multiplies r_n directly (Siconos's convention): for a rollcd
 * contact it is the engine's mu_r times the run's lever l (R_i + R_j by default).
 *
 * Files: Siconos's .dat text format (docs/PROBLEMS.md), read and written by
 * src/io/fc2d_file.c. A file of dimension 3 is read as the rolling 2D problem
 * (Siconos's 3D frictional problem, also of dimension 3, is not supported).
 *
 * Errors: functions that take (message, capacity) write one line, without a
 * trailing newline, "PATH:LINE: problem" for a bad file; message may be NULL.
 * RCD_ERR_INVALID_ARGUMENT covers bad arguments, unreadable and malformed
 * files and failed writes; RCD_ERR_OUT_OF_MEMORY a failed allocation. */
#ifndef ROLLCD_PROBLEM_H
#define ROLLCD_PROBLEM_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Siconos's NumericsMatrix storage types, with their numbers in the files. */
typedef enum rcdMatrixStorage {
    RCD_STORAGE_DENSE = 0,        /* column-major dense */
    RCD_STORAGE_SPARSE_BLOCK = 1, /* Siconos's SparseBlockStructuredMatrix */
    RCD_STORAGE_SPARSE = 2        /* CSparse, compressed column or triplet */
} rcdMatrixStorage;

/* A square matrix of block_rows x block_rows blocks of block_size^2 values,
 * stored by block rows (block CSR), blocks sorted by column within a row,
 * each block row-major. Blocks not stored are zero. */
typedef struct rcdBlockMatrix {
    int block_size;
    int block_rows;
    int64_t *row_start;  /* block_rows + 1 offsets into block_column */
    int *block_column;   /* row_start[block_rows] entries */
    double *values;      /* block_size^2 per stored block */
} rcdBlockMatrix;

typedef struct rcdFrictionProblem {
    int dimension;             /* 2 or 3 */
    int contact_count;         /* >= 0 */
    rcdBlockMatrix W;          /* block_size = dimension, block_rows = contact_count */
    double *q;                 /* dimension * contact_count */
    double *mu;                /* contact_count, >= 0; INFINITY allowed (rollcd only) */
    double *mu_r;              /* contact_count for dimension 3, else NULL */
    rcdMatrixStorage storage;  /* storage of W in the file it came from */
} rcdFrictionProblem;

/* Upper bounds on what the reader accepts (besides the file's own size). */
enum { RCD_PROBLEM_MAX_CONTACTS = 10000000 };

/* Builds a block matrix from scalar entries (row, column, value) of a
 * square matrix of size block_size * block_rows; entries of the same
 * position are added, zero values dropped. out is the caller's to free with
 * rcdBlockMatrix_Free. */
rcdStatus rcdBlockMatrix_FromEntries(int block_size, int block_rows, int64_t count, const int *rows,
                                     const int *columns, const double *values, rcdBlockMatrix *out);
void rcdBlockMatrix_Free(rcdBlockMatrix *m);
int64_t rcdBlockMatrix_BlockCount(const rcdBlockMatrix *m);
/* The block (row, column) or NULL when it is not stored. */
const double *rcdBlockMatrix_Find(const rcdBlockMatrix *m, int row, int column);

/* Frees the arrays of a problem (not the struct); a zeroed problem is valid. */
void rcdFrictionProblem_Free(rcdFrictionProblem *p);
/* Consistent sizes, finite W and q, coefficients >= 0 (not NaN). */
rcdStatus rcdFrictionProblem_Validate(const rcdFrictionProblem *p);

/* u = W r + q. */
void rcdFrictionProblem_Velocity(const rcdFrictionProblem *p, const double *r, double *u);

/* rollcd's residual, independent of any stopping rule: the natural map
 * r - proj_K(r - D^-1 u), D the diagonal of W, component by component
 * (r_n >= 0; |r_t| <= mu r_n+; |m| <= mu_r r_n+), summed in quadrature,
 * torque rows weighted by sqrt(W_mm / W_tt) so that they count as impulses,
 * relative to the norm of r with the same weights (absolute when r = 0). */
double rcdFrictionProblem_NaturalMapResidual(const rcdFrictionProblem *p, const double *r, const double *u);

/* Siconos 4.4's own error (fc2d_compute_error, rolling_fc2d_compute_error):
 *   e = sqrt(sum_c |r_c - proj_K(r_c - u~_c)|^2),
 *   u~_c = (u_n + mu |u_t| [+ mu_r |u_m|], u_t [, u_m]),
 * K the friction (or rolling) cone, divided by max(|r|, |u|, |q|) in
 * dimension 2 and by |q| in dimension 3 (when that divisor exceeds
 * DBL_EPSILON). u must be W r + q. An infinite coefficient, which Siconos
 * does not take, counts as the half-plane r_n >= 0 in that component. */
double rcdFrictionProblem_SiconosError(const rcdFrictionProblem *p, const double *r, const double *u);

/* The same error contact by contact, to see where it sits:
 * terms[c d + k] = (r_c - proj_K(r_c - u~_c))_k (caller-owned, d per
 * contact). Returns the divisor (1 where Siconos does not divide), so that
 * the error is sqrt(sum of terms^2) / divisor. */
double rcdFrictionProblem_SiconosErrorTerms(const rcdFrictionProblem *p, const double *r, const double *u,
                                            double *terms);

/* ------------------------------------------------------------------ files */

/* Reads a Siconos .dat problem (dimension 2 or 3, any of the three
 * storages). *out is zeroed first and left zeroed on failure. */
rcdStatus rcdFrictionProblem_Read(const char *path, rcdFrictionProblem *out, char *message, size_t capacity);
/* The same from memory; name stands for the path in messages. */
rcdStatus rcdFrictionProblem_ReadMemory(const char *name, const void *data, size_t size, rcdFrictionProblem *out,
                                        char *message, size_t capacity);
/* Writes p in the .dat format with W in the given storage, atomically
 * (temporary file, then rename). Siconos 4.4 reads all three storages; its
 * NSGS solves dense and sparse-block ones. */
rcdStatus rcdFrictionProblem_Write(const char *path, const rcdFrictionProblem *p, rcdMatrixStorage storage,
                                   char *message, size_t capacity);

/* ----------------------------------------------------------------- solver */

typedef enum rcdSweepOrder {
    RCD_ORDER_FORWARD = 0,   /* contacts 0, 1, ..., n-1 every sweep */
    RCD_ORDER_SYMMETRIC = 1, /* forward, then backward, alternately */
    RCD_ORDER_SHUFFLE = 2    /* a fresh random order every sweep (seeded) */
} rcdSweepOrder;

typedef enum rcdStopMeasure {
    RCD_STOP_CHANGE = 0,      /* relative change of r over a sweep (the engine's rule) */
    RCD_STOP_NATURAL_MAP = 1, /* rcdFrictionProblem_NaturalMapResidual */
    RCD_STOP_SICONOS = 2      /* rcdFrictionProblem_SiconosError */
} rcdStopMeasure;

typedef struct rcdProblemSolverOptions {
    double tolerance;     /* on the stop measure, > 0; default 1e-6 */
    int max_sweeps;       /* >= 1; default 10000 */
    rcdStopMeasure stop;  /* default RCD_STOP_SICONOS */
    /* For the residual measures: 0 (default) evaluates the residual when the
     * change over a sweep falls below the current change threshold, which
     * starts at the tolerance and shrinks by residual/tolerance whenever the
     * residual is still too large (Siconos's "light error with full final"
     * strategy: one product W r per check, not per sweep); k > 0 evaluates
     * it every k sweeps. */
    int check_interval;
    rcdSweepOrder order;  /* default forward */
    uint64_t seed;        /* for RCD_ORDER_SHUFFLE */
    bool warm_start;      /* true: start from the r passed in; false (default): from 0 */
    /* Nesterov momentum between sweeps with adaptive restart, projected
     * onto the cones: the engine's accelerated variant without its height
     * order (a stored problem has no geometry). Default false. */
    bool momentum;
} rcdProblemSolverOptions;

rcdProblemSolverOptions rcdDefaultProblemSolverOptions(void);

typedef struct rcdProblemSolveReport {
    int sweeps;
    bool converged;        /* the stop measure reached the tolerance */
    double change;         /* relative change of r over the last sweep */
    double natural_map;    /* both residuals at the final r */
    double siconos_error;
    int64_t inexact_local_solves; /* local problems without an exact solution (least violation kept) */
    double seconds;        /* wall time of the solve */
} rcdProblemSolveReport;

/* Non-linear Gauss-Seidel on the W-form: each contact's local problem,
 * with the others' impulses fixed, solved exactly (rcdLocal_SolveCoupled).
 * r (dimension * contact_count) holds the start when warm_start is set and
 * receives the solution; u, when not NULL, receives W r + q. report may be
 * NULL. Non-convergence is not an error: report->converged says it. */
rcdStatus rcdFrictionProblem_Solve(const rcdFrictionProblem *p, const rcdProblemSolverOptions *options, double *r,
                                   double *u, rcdProblemSolveReport *report);

/* ---------------------------------------------------------------- export */

/* The engine's contact problem of the last step, in the W-form. */
typedef struct rcdProblemExportDef {
    /* 0: 3 when any enforced contact has a nonzero rolling coefficient (walls
     * included), else 2. 2 or 3 force it; 2 is refused when a rolling
     * coefficient is nonzero, since dropping m would change the problem. */
    int dimension;
    /* Siconos takes no infinite coefficient: mu = inf (rough walls) becomes
     * this finite value, mu_r = inf becomes infinite_mu_r. 0 (default):
     * automatic, 10 times the largest |r_t| / r_n (|m| / r_n) of the
     * engine's solution over those contacts, at least 10 (10 l_max), so the
     * engine's solution stays strictly inside every such cone. */
    double infinite_mu;
    double infinite_mu_r;
} rcdProblemExportDef;

rcdProblemExportDef rcdDefaultProblemExportDef(void);

typedef struct rcdProblemExportReport {
    int contact_count, wall_contact_count;
    double mu_stand_in, mu_r_stand_in; /* values used for infinite coefficients (0: none) */
} rcdProblemExportReport;

/* Assembles W = H^T M^-1 H and q = H^T v_free of the contacts the last step
 * enforced (disk pairs and both walls, the top wall's vertical motion
 * included), in the engine's contact order, with mu and mu_r l per contact.
 * v_free is recovered as v+ - M^-1 H r, the free velocity the step's solver
 * saw. solution, when not NULL (dimension * contacts doubles, see
 * rcdWorld_GetContactCount), receives the engine's impulses in the same
 * layout. report may be NULL. RCD_ERR_STATE before the first step. */
rcdStatus rcdWorld_GetContactProblem(const rcdWorld *world, const rcdProblemExportDef *def, rcdFrictionProblem *out,
                                     double *solution, rcdProblemExportReport *report);

#ifdef __cplusplus
}
#endif

#endif
