/* rollcd solve and rollcd export-problem: a stored problem solved with the
 * residuals reported (text and JSON), the solution written; bad files and
 * options refused with one line and exit status 2 (rollcd demo's too: the
 * same parsers); a small packing's step exported and solved again by rollcd
 * solve. */
#include "check.h"
#include "io_helpers.h"
#include "rollcd/problem.h"

#include <string.h>
#include <unistd.h>

static const char *bin;
static char dir[256];

/* Runs the command with stdout and stderr captured into out (at most
 * capacity - 1 bytes); returns the exit status, -1 when it did not exit. */
static int run(const char *args, char *out, size_t capacity) {
    char command[4096];
    snprintf(command, sizeof command, "%s %s 2>&1", bin, args);
    FILE *p = popen(command, "r");
    if (!p) return -1;
    const size_t n = fread(out, 1, capacity - 1, p);
    out[n] = '\0';
    const int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static bool one_line(const char *text) {
    const char *nl = strchr(text, '\n');
    return text[0] != '\0' && (!nl || nl[1] == '\0');
}

static void check_refused(const char *args, const char *needle) {
    char out[4096];
    const int status = run(args, out, sizeof out);
    CHECK(status == 2);
    CHECK(one_line(out));
    if (needle) CHECK(strstr(out, needle) != NULL);
    if (status != 2 || !one_line(out) || (needle && !strstr(out, needle)))
        fprintf(stderr, "rollcd %s: status %d, output '%s'\n", args, status, out);
}

/* Whether the JSON text has "key": followed (after spaces) by value. */
static bool json_value_is(const char *text, const char *key, const char *value) {
    char quoted[64];
    snprintf(quoted, sizeof quoted, "\"%s\":", key);
    const char *p = strstr(text, quoted);
    if (!p) return false;
    p += strlen(quoted);
    while (*p == ' ' || *p == '\t') p++;
    return strncmp(p, value, strlen(value)) == 0;
}

int main(void) {
    bin = getenv("ROLLCD_BIN");
    const char *source = getenv("ROLLCD_SOURCE_DIR");
    if (!bin || !source) {
        printf("test_cli_solve: SKIP: ROLLCD_BIN and ROLLCD_SOURCE_DIR are not set\n");
        return 77;
    }
    snprintf(dir, sizeof dir, "/tmp/rollcd_cli_solve_%ld", (long)getpid());
    CHECK(mkdir(dir, 0777) == 0);
    char args[4096], out[16384];

    /* A stored problem, text and JSON. */
    snprintf(args, sizeof args, "solve %s/tests/data/fc2d/FrictionContactProblem00237.dat --tolerance 1e-7", source);
    CHECK(run(args, out, sizeof out) == 0);
    CHECK(strstr(out, "376 contacts") && strstr(out, "converged after") && strstr(out, "Siconos error"));
    /* Momentum by default, the plain NLGS on request. */
    CHECK(strstr(out, "NLGS with momentum"));
    snprintf(args, sizeof args, "solve %s/tests/data/fc2d/FrictionContactProblem00237.dat --json --no-momentum", source);
    CHECK(run(args, out, sizeof out) == 0);
    CHECK(json_value_is(out, "momentum", "false"));
    snprintf(args, sizeof args, "solve %s/tests/data/fc2d/FrictionContactProblem00237.dat --json", source);
    CHECK(run(args, out, sizeof out) == 0);
    CHECK(json_value_is(out, "momentum", "true"));
    snprintf(args, sizeof args,
             "solve %s/tests/data/fc2d/rolling_fc2d_dense_3contacts.dat --json --tolerance 1e-10 --order symmetric "
             "--solution %s/r.txt",
             source, dir);
    CHECK(run(args, out, sizeof out) == 0);
    CHECK(json_value_is(out, "converged", "true") && json_value_is(out, "dimension", "3") &&
          strstr(out, "\"siconos_error\":"));
    {
        /* The JSON parses (by the project's Python, check.h). */
        char check[8192];
        snprintf(check, sizeof check,
                 "%s solve %s/tests/data/fc2d/rolling_fc2d_dense_3contacts.dat --json --tolerance 1e-10 | '%s' -c "
                 "\"import json,sys; d=json.load(sys.stdin); sys.exit(0 if d['siconos_error'] <= 1e-10 and "
                 "d['contacts'] == 3 else 1)\"",
                 bin, source, check_python());
        CHECK(system(check) == 0);
    }
    {
        /* --breakdown, unconverged so that the error is not round-off: the
         * terms add up to the reported error, every contact is in one state,
         * the shares add up to 1; the rolling problem has five states. */
        static const char *const cases[2][2] = {{"FrictionContactProblem00237.dat", "3"},
                                                {"rolling_fc2d_dense_3contacts.dat", "5"}};
        for (int k = 0; k < 2; k++) {
            char check[8192];
            snprintf(check, sizeof check,
                     "%s solve %s/tests/data/fc2d/%s --json --max-sweeps 2 --breakdown | '%s' -c "
                     "\"import json,sys; d=json.load(sys.stdin); b=d['breakdown']; s=b['states']; "
                     "total=sum(v for x in s for key,v in x.items() if key.endswith('_share')); "
                     "ok=len(s)==%s and sum(x['contacts'] for x in s)==d['contacts'] and abs(total-1)<1e-12 and "
                     "d['siconos_error']>1e-4 and abs(b['error_from_terms']/d['siconos_error']-1)<1e-9; "
                     "sys.exit(0 if ok else 1)\"",
                     bin, source, cases[k][0], check_python(), cases[k][1]);
            CHECK(system(check) == 0);
        }
        snprintf(args, sizeof args,
                 "solve %s/tests/data/fc2d/FrictionContactProblem00237.dat --max-sweeps 5 --breakdown", source);
        CHECK(run(args, out, sizeof out) == 1);
        CHECK(strstr(out, "Siconos error by contact state") && strstr(out, "slide") && !strstr(out, "slide-roll"));
    }
    /* The solution file: one contact a line, Siconos's solution (PROVENANCE.txt). */
    char path[512];
    snprintf(path, sizeof path, "%s/r.txt", dir);
    FILE *f = fopen(path, "r");
    CHECK(f != NULL);
    if (f) {
        double r[9] = {0};
        int read = 0;
        while (read < 9 && fscanf(f, "%lf", &r[read]) == 1) read++;
        fclose(f);
        CHECK(read == 9 && fabs(r[3] - 0.026937195408377492) < 1e-9 && fabs(r[8] + 0.027993438123277405) < 1e-9);
    }
    CHECK(no_temporaries(dir));
    /* Not converged within the sweep limit: exit status 1, said so. */
    snprintf(args, sizeof args,
             "solve %s/tests/data/fc2d/FrictionContactProblem00727.dat --max-sweeps 3 --stop natural-map", source);
    CHECK(run(args, out, sizeof out) == 1);
    CHECK(strstr(out, "NOT converged") != NULL);

    /* Bad files and options: one line, status 2, naming file and line. */
    snprintf(path, sizeof path, "%s/bad.dat", dir);
    f = fopen(path, "w");
    fputs("2\n1\n0\n2\n2\n2\t2\n1 0\n0 x\n", f);
    fclose(f);
    snprintf(args, sizeof args, "solve %s", path);
    char needle[600];
    snprintf(needle, sizeof needle, "%s:8: ", path);
    check_refused(args, needle);
    snprintf(args, sizeof args, "solve %s/missing.dat", dir);
    check_refused(args, "cannot open");
    check_refused("solve", "missing the problem file");
    snprintf(args, sizeof args, "solve %s/tests/data/fc2d/FrictionContactProblem00031.dat --tolerance -1", source);
    check_refused(args, "--tolerance");
    snprintf(args, sizeof args, "solve %s/tests/data/fc2d/FrictionContactProblem00031.dat --order sideways", source);
    check_refused(args, "--order");
    snprintf(args, sizeof args, "solve %s/tests/data/fc2d/FrictionContactProblem00031.dat --max-sweeps 0", source);
    check_refused(args, "--max-sweeps");
    check_refused("export-problem --disks 10", "missing -o");
    check_refused("export-problem -o x.dat --dimension 2", "--mu-r 0 --wall-mu-r 0");
    check_refused("export-problem -o x.dat --mu-s -1", "--mu-s");
    check_refused("export-problem -o x.dat --variant fast", "option --variant: 'fast' is not one of serial");
    /* rollcd demo reads its options with the same parsers. */
    check_refused("demo --disks 0", "rollcd demo: option --disks: '0' is not an integer in [1, ");
    check_refused("demo --seed 1.5", "option --seed: '1.5' is not an integer");
    check_refused("demo --mu-s abc", "rollcd demo: option --mu-s: 'abc' is not a finite number");
    check_refused("demo --variant fast",
                  "rollcd demo: option --variant: 'fast' is not one of serial coloured accelerated coloured-accelerated");
    check_refused("demo --threads -1", "rollcd demo: option --threads: '-1' is not an integer in [0, 1024]");
    /* ... and steps with the variant asked for, the default otherwise. */
    CHECK(run("demo --disks 40 --steps 3", out, sizeof out) == 0);
    CHECK(strstr(out, "coloured-accelerated variant") != NULL);
    CHECK(run("demo --disks 40 --steps 3 --variant serial", out, sizeof out) == 0);
    CHECK(strstr(out, "serial variant") != NULL && strstr(out, "coloured-accelerated variant") == NULL);

    /* A small packing's step, exported and solved again. */
    snprintf(args, sizeof args, "export-problem -o %s/step.dat --disks 40 --seed 2", dir);
    CHECK(run(args, out, sizeof out) == 0);
    CHECK(strstr(out, "RollingFrictionContactProblem 2D") && strstr(out, "infinite coefficients written as"));
    CHECK(strstr(out, "engine NLGS (coloured-accelerated)") != NULL);
    /* The variant asked for settles and steps the packing. */
    snprintf(args, sizeof args, "export-problem -o %s/step_accelerated.dat --disks 40 --seed 2 --variant accelerated",
             dir);
    CHECK(run(args, out, sizeof out) == 0);
    CHECK(strstr(out, "engine NLGS (accelerated)") != NULL);
    snprintf(args, sizeof args, "solve %s/step.dat --tolerance 1e-8", dir);
    CHECK(run(args, out, sizeof out) == 0);
    snprintf(args, sizeof args,
             "export-problem -o %s/step2.dat --disks 40 --seed 2 --mu-r 0 --wall-mu-r 0 --storage sparse", dir);
    CHECK(run(args, out, sizeof out) == 0);
    CHECK(strstr(out, "FrictionContactProblem 2D") != NULL);
    snprintf(path, sizeof path, "%s/step2.dat", dir);
    rcdFrictionProblem p;
    CHECK_OK(rcdFrictionProblem_Read(path, &p, NULL, 0));
    CHECK(p.dimension == 2 && p.storage == RCD_STORAGE_SPARSE && p.contact_count > 10);
    rcdFrictionProblem_Free(&p);
    CHECK(no_temporaries(dir));

    snprintf(args, sizeof args, "rm -rf %s", dir);
    CHECK(system(args) == 0);
    return check_report("test_cli_solve");
}
