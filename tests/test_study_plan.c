/* The study's plan (rcdStudyPlan, src/lab/study_plan.c): axes from ranges
 * and lists, case names, seeds, the coarse-first run order and the
 * refusals. */
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "rollcd/study.h"

static void test_axes(void) {
    rcdStudyAxis axis;
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 0.8, 0.05, &axis));
    CHECK(axis.count == 17);
    CHECK(axis.values[3] == 0.15 && axis.values[16] == 0.8 && axis.decimals == 2);
    rcdStudyAxis_Free(&axis);
    CHECK(axis.values == NULL && axis.count == 0);
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 0.25, 0.125, &axis));
    CHECK(axis.count == 3 && axis.decimals == 3);
    rcdStudyAxis_Free(&axis);
    CHECK_OK(rcdStudyAxis_FromRange(0.1, 0.35, 0.1, &axis)); /* 0.35 is not on the grid */
    CHECK(axis.count == 3 && axis.values[2] == 0.3);
    rcdStudyAxis_Free(&axis);
    CHECK(rcdStudyAxis_FromRange(0.5, 0.4, 0.1, &axis) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdStudyAxis_FromRange(0.0, 1.0, 0.0, &axis) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdStudyAxis_FromRange(0.0, 1.0, 1e-6, &axis) == RCD_ERR_INVALID_ARGUMENT); /* 10^6 values */
    const double given[] = {0.3, 0.1, 0.2};
    CHECK_OK(rcdStudyAxis_FromList(given, 3, &axis, NULL));
    CHECK(axis.values[0] == 0.1 && axis.values[1] == 0.2 && axis.values[2] == 0.3);
    rcdStudyAxis_Free(&axis);
    const double twice[] = {0.3, 0.1, 0.3};
    double repeated = 0.0;
    CHECK(rcdStudyAxis_FromList(twice, 3, &axis, &repeated) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(repeated == 0.3 && axis.values == NULL);
    CHECK(rcdStudyAxis_FromList(given, 0, &axis, NULL) == RCD_ERR_INVALID_ARGUMENT);
}

static void test_plan(void) {
    rcdStudyAxis mu_s, mu_r;
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 0.8, 0.05, &mu_s));
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 0.6, 0.05, &mu_r));
    rcdStudyPlan plan;
    CHECK_OK(rcdStudyPlan_Build(&plan, mu_s, mu_r, 2, 7, 1000, NULL));
    CHECK(plan.case_count == 17 * 13 * 2);
    const rcdStudyCase *c = &plan.cases[2 * 13 * 3 + 2 * 2 + 1]; /* mu_s 0.15, mu_r 0.10, replica 1 */
    CHECK(strcmp(c->name, "mus0.15_mur0.10_r1") == 0);
    CHECK(c->mu_s == 0.15 && c->mu_r == 0.1 && c->seed == 1007 && c->replica == 1);
    /* A permutation, the corners and 0.2 steps (20 pairs, both replicas)
     * first: the coarsest levels hold every 2^L-th value on both axes;
     * within a level replica 0 of every pair before replica 1. */
    int *seen = calloc((size_t)plan.case_count, sizeof *seen);
    for (int k = 0; k < plan.case_count; k++) seen[plan.run_order[k]]++;
    bool permutation = true;
    for (int k = 0; k < plan.case_count; k++) permutation = permutation && seen[k] == 1;
    CHECK(permutation);
    free(seen);
    const rcdStudyCase *first = &plan.cases[plan.run_order[0]];
    CHECK(first->mu_s_index == 0 && first->mu_r_index == 0 && first->replica == 0);
    for (int k = 0; k < 40; k++) {
        const rcdStudyCase *early = &plan.cases[plan.run_order[k]];
        CHECK(early->mu_s_index % 4 == 0 && early->mu_r_index % 4 == 0);
    }
    CHECK(plan.cases[plan.run_order[1]].replica == 1 && plan.cases[plan.run_order[1]].mu_s_index == 0);
    const rcdStudyCase *next = &plan.cases[plan.run_order[40]];
    CHECK(next->mu_s_index % 2 == 0 && next->mu_r_index % 2 == 0 && next->replica == 0);
    rcdStudyPlan_Free(&plan);
    CHECK(plan.cases == NULL && plan.mu_s.values == NULL);
}

static void test_refusals(void) {
    rcdStudyAxis mu_s, mu_r;
    rcdStudyPlan plan;
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 0.4, 0.1, &mu_s));
    const double close[] = {0.1, 0.1 + 1e-11};
    CHECK_OK(rcdStudyAxis_FromList(close, 2, &mu_r, NULL));
    rcdStudyClash clash;
    CHECK(rcdStudyPlan_Build(&plan, mu_s, mu_r, 1, 1, 1, &clash) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(clash.axis && strcmp(clash.axis, "mu_r") == 0 && clash.first == 0.1);
    CHECK(plan.cases == NULL && plan.mu_s.values == NULL); /* the axes were freed */
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 0.4, 0.1, &mu_s));
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 0.4, 0.1, &mu_r));
    CHECK(rcdStudyPlan_Build(&plan, mu_s, mu_r, 0, 1, 1, NULL) == RCD_ERR_INVALID_ARGUMENT);
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 100.0, 0.01, &mu_s));
    CHECK_OK(rcdStudyAxis_FromRange(0.0, 100.0, 0.01, &mu_r));
    CHECK(rcdStudyPlan_Build(&plan, mu_s, mu_r, 1, 1, 1, NULL) == RCD_ERR_INVALID_ARGUMENT); /* 10^8 cases */
}

/* A plan of chosen points: mirrored pairs and two others, three replicas. */
static void test_pairs(void) {
    const double pairs[] = {0.1, 0.15, 0.15, 0.1, 0.4, 0.0, 0.7, 0.5};
    rcdStudyPlan plan;
    int repeated = 99;
    CHECK_OK(rcdStudyPlan_BuildPairs(&plan, pairs, 4, 3, 1, 10, NULL, &repeated));
    CHECK(repeated == -1);
    CHECK(plan.case_count == 12);
    CHECK(plan.mu_s.count == 4 && plan.mu_s.values[0] == 0.1 && plan.mu_s.values[3] == 0.7);
    CHECK(plan.mu_r.count == 4 && plan.mu_r.values[0] == 0.0 && plan.mu_r.values[3] == 0.5);
    /* Grid order: mu_s major, then mu_r, then replica. */
    CHECK(strcmp(plan.cases[0].name, "mus0.10_mur0.15_r0") == 0 && plan.cases[0].mu_r_index == 2);
    CHECK(strcmp(plan.cases[5].name, "mus0.15_mur0.10_r2") == 0 && plan.cases[5].seed == 21);
    CHECK(strcmp(plan.cases[11].name, "mus0.70_mur0.50_r2") == 0);
    for (int k = 0; k < plan.case_count; k++) CHECK(plan.cases[k].index == k);
    /* Run order: the pairs as given, replica 0 of each first. */
    static const char *const first_four[] = {"mus0.10_mur0.15_r0", "mus0.15_mur0.10_r0", "mus0.40_mur0.00_r0",
                                             "mus0.70_mur0.50_r0"};
    for (int k = 0; k < 4; k++) CHECK(strcmp(plan.cases[plan.run_order[k]].name, first_four[k]) == 0);
    CHECK(strcmp(plan.cases[plan.run_order[4]].name, "mus0.10_mur0.15_r1") == 0);
    CHECK(strcmp(plan.cases[plan.run_order[11]].name, "mus0.70_mur0.50_r2") == 0);
    int seen[12] = {0};
    for (int k = 0; k < 12; k++) seen[plan.run_order[k]]++;
    for (int k = 0; k < 12; k++) CHECK(seen[k] == 1);
    rcdStudyPlan_Free(&plan);

    /* A pair twice (0.4 0 and 0.40 0.00 are the same point) is named by
     * its second place; no pairs, or no replica, are refused. */
    const double twice[] = {0.4, 0.0, 0.1, 0.2, 0.40, 0.00};
    CHECK(rcdStudyPlan_BuildPairs(&plan, twice, 3, 1, 1, 1, NULL, &repeated) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(repeated == 2);
    CHECK(rcdStudyPlan_BuildPairs(&plan, pairs, 0, 1, 1, 1, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
    CHECK(rcdStudyPlan_BuildPairs(&plan, pairs, 4, 0, 1, 1, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
    const double bad[] = {0.1, NAN};
    CHECK(rcdStudyPlan_BuildPairs(&plan, bad, 1, 1, 1, 1, NULL, NULL) == RCD_ERR_INVALID_ARGUMENT);
}

int main(void) {
    test_axes();
    test_plan();
    test_pairs();
    test_refusals();
    return check_report("test_study_plan");
}
