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

int main(void) {
    test_axes();
    test_plan();
    test_refusals();
    return check_report("test_study_plan");
}
