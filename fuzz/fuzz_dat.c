/* libFuzzer harness of the Siconos .dat problem reader
 * (rcdFrictionProblem_ReadMemory): whatever the bytes, it accepts them or
 * refuses them with one line "fuzz.dat:LINE: ...", never reads out of
 * bounds, and what it accepts is a valid problem that the NLGS can sweep
 * without crashing (whatever the blocks: indefinite, singular, huge).
 * Replayed over fuzz/corpus/dat by the test suite (fuzz/replay.c); fuzzed by
 * scripts/fuzz.sh with fuzz/dat.dict. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/problem.h"

/* A property the reader broke: crash loudly, so libFuzzer keeps the input. */
static void require(int condition, const char *what, const char *detail) {
    if (condition) return;
    fprintf(stderr, "fuzz_dat: %s: %s\n", what, detail ? detail : "");
    abort();
}

/* "fuzz.dat:LINE: text" on one line, LINE a positive number. */
static void check_refusal(rcdStatus status, const char *message, size_t capacity) {
    require(status == RCD_ERR_INVALID_ARGUMENT, "refusal with an unexpected status", message);
    require(memchr(message, '\0', capacity) != NULL, "message not terminated", NULL);
    require(strncmp(message, "fuzz.dat:", 9) == 0, "message does not name the file", message);
    const char *p = message + 9;
    require(*p >= '1' && *p <= '9', "message does not name a line", message);
    while (*p >= '0' && *p <= '9') p++;
    require(p[0] == ':' && p[1] == ' ', "message does not name a line", message);
    require(strchr(message, '\n') == NULL && strchr(message, '\r') == NULL, "message of more than one line",
            message);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    rcdFrictionProblem p;
    char message[512];
    const rcdStatus status = rcdFrictionProblem_ReadMemory("fuzz.dat", data, size, &p, message, sizeof message);
    /* A tiny message buffer is truncated, never overrun, and changes nothing. */
    rcdFrictionProblem q;
    char small[10];
    require(rcdFrictionProblem_ReadMemory("fuzz.dat", data, size, &q, small, sizeof small) == status,
            "status depends on the message capacity", NULL);
    rcdFrictionProblem_Free(&q);
    if (status != RCD_OK) {
        if (status != RCD_ERR_OUT_OF_MEMORY) check_refusal(status, message, sizeof message);
        require(p.q == NULL && p.W.row_start == NULL && p.contact_count == 0, "refused problem not empty", NULL);
        return 0;
    }
    require(rcdFrictionProblem_Validate(&p) == RCD_OK, "accepted problem does not validate", NULL);
    if (p.contact_count <= 2000) {
        const int64_t n = (int64_t)p.dimension * p.contact_count;
        double *r = calloc((size_t)n + 1, sizeof *r), *u = calloc((size_t)n + 1, sizeof *u);
        require(r && u, "out of memory", NULL);
        rcdProblemSolverOptions o = rcdDefaultProblemSolverOptions();
        o.max_sweeps = 3;
        rcdProblemSolveReport rep;
        const rcdStatus solved = rcdFrictionProblem_Solve(&p, &o, r, u, &rep);
        /* Overflowing blocks may end in infinities; that is reported. */
        require(solved == RCD_OK || solved == RCD_ERR_NUMERICAL, "solver failed on a valid problem", NULL);
        free(r);
        free(u);
    }
    rcdFrictionProblem_Free(&p);
    return 0;
}
