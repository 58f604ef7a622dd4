/* The parametric study's grid (docs/STUDY.md): the values of mu_s and mu_r,
 * replicas of each pair with their seeds, each case's name and the order a
 * runner starts them, coarse grid first. Plain data and no files: `rollcd
 * sweep` fills it from a study file's [study] section (src/cli/study.c). */
#ifndef ROLLCD_STUDY_H
#define ROLLCD_STUDY_H

#include <stdint.h>

#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* More values on an axis, or cases in a study, are a mistake, not a map. */
enum { RCD_STUDY_VALUE_LIMIT = 100000, RCD_STUDY_CASE_LIMIT = 100000, RCD_STUDY_NAME_CAPACITY = 64 };

typedef struct rcdStudyAxis {
    double *values; /* ascending, distinct */
    int count;
    int decimals;   /* in case names: the fewest (at least 2) that write every value exactly */
} rcdStudyAxis;

/* from, from + step, ... up to to (to itself when (to - from) / step is a
 * whole number up to rounding), each value snapped to 12 decimals so that
 * 0.15 is 0.15 and not 0.15000000000000002. RCD_ERR_INVALID_ARGUMENT for
 * step <= 0, to < from or more than RCD_STUDY_VALUE_LIMIT values. */
rcdStatus rcdStudyAxis_FromRange(double from, double to, double step, rcdStudyAxis *axis);
/* The count values given, sorted; a value given twice is
 * RCD_ERR_INVALID_ARGUMENT, with it in *repeated (may be NULL). */
rcdStatus rcdStudyAxis_FromList(const double *values, int count, rcdStudyAxis *axis, double *repeated);
void rcdStudyAxis_Free(rcdStudyAxis *axis);

typedef struct rcdStudyCase {
    int index;
    int mu_s_index, mu_r_index, replica;
    double mu_s, mu_r;
    uint64_t seed;                      /* first_seed + replica * seed_stride */
    char name[RCD_STUDY_NAME_CAPACITY]; /* mus0.40_mur0.10_r0 */
} rcdStudyCase;

typedef struct rcdStudyPlan {
    rcdStudyAxis mu_s, mu_r;
    int replicas;
    uint64_t first_seed, seed_stride;
    rcdStudyCase *cases; /* mu_s major, then mu_r, then replica; a plan of pairs only has the pairs' */
    int case_count;
    /* The order in which runners start the cases: coarsest grid level
     * first (every 2^L-th value on both axes), then replica 0 of every pair
     * before replica 1, then grid order; on the article's grid (17 x 13
     * values) the first 20 cases are the corners and the 0.2 steps. A
     * permutation of 0..case_count-1. */
    int *run_order;
} rcdStudyPlan;

/* Two values of an axis that would share a case name. */
typedef struct rcdStudyClash {
    const char *axis; /* "mu_s" or "mu_r"; NULL: none */
    double first, second;
} rcdStudyClash;

/* The cases of the two axes (taken over by the grid: freed with it, also
 * on failure) with replicas and seeds. RCD_ERR_INVALID_ARGUMENT for
 * replicas < 1, more than RCD_STUDY_CASE_LIMIT cases, or two values of an
 * axis that would share a case name, then in *clash (may be NULL). */
rcdStatus rcdStudyPlan_Build(rcdStudyPlan *grid, rcdStudyAxis mu_s, rcdStudyAxis mu_r, int replicas,
                             uint64_t first_seed, uint64_t seed_stride, rcdStudyClash *clash);
/* A plan of chosen points instead of the whole grid: pairs[2k], pairs[2k + 1]
 * the k-th (mu_s, mu_r). The axes are each coefficient's distinct values,
 * the cases those of the pairs (in grid order, replicas as above), and the
 * run order the pairs' own, replica 0 of every pair first. A pair given
 * twice is RCD_ERR_INVALID_ARGUMENT, with its second place in *repeated
 * (may be NULL; -1 otherwise); the other refusals are rcdStudyPlan_Build's. */
rcdStatus rcdStudyPlan_BuildPairs(rcdStudyPlan *plan, const double *pairs, int pair_count, int replicas,
                                  uint64_t first_seed, uint64_t seed_stride, rcdStudyClash *clash, int *repeated);
void rcdStudyPlan_Free(rcdStudyPlan *grid);

#ifdef __cplusplus
}
#endif

#endif
