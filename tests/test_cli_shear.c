/* The rollcd shear command as a user meets it: bad configurations and
 * overrides are refused with one line and exit status 2 before any output
 * folder exists; a small run writes a folder that real parsers read back. */
#include <stdbool.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "check.h"

static const char *bin, *source;
static char work[256];

static int run_command(const char *command, char *output, size_t capacity) {
    FILE *p = popen(command, "r");
    if (!p) return -1;
    size_t used = fread(output, 1, capacity - 1, p);
    output[used] = '\0';
    const int status = pclose(p);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

static void write_file(const char *name, const char *text) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", work, name);
    FILE *f = fopen(path, "w");
    fputs(text, f);
    fclose(f);
}

typedef struct BadCase {
    const char *config_text; /* NULL: no file */
    const char *arguments;
    const char *expected;    /* in the message */
} BadCase;

static const BadCase bad_cases[] = {
    {"[sample]\nn_particles = 100\ncolour = red\n", "", "bad.ini:3: unknown key 'sample.colour'"},
    {"[sampel]\nn_particles = 100\n", "", "bad.ini:1: unknown section '[sampel]'"},
    {"[material]\nmu_s = -0.1\n", "", "bad.ini:2: key 'material.mu_s': -0.1 is out of range"},
    {"[material]\nmu_s = abc\n", "", "bad.ini:2: key 'material.mu_s': 'abc' is not a finite number"},
    {"[material]\nmu_r = inf\n", "", "key 'material.mu_r': 'inf' is not a finite number"},
    {"[sample]\nn_particles = 0\n", "", "key 'sample.n_particles': 0 is out of range"},
    {"[sample]\nn_particles = 10.5\n", "", "key 'sample.n_particles': '10.5' is not an integer"},
    {"[solver]\ntime_step = 0\n", "", "bad.ini:2: key 'solver.time_step': 0 is out of range"},
    {"[solver]\ntime_step = -1e-3\n", "", "key 'solver.time_step'"},
    {"[solver]\ntheta = 1.5\n", "", "key 'solver.theta': 1.5 is out of range"},
    {"[shear]\ninertial_number = 0\n", "", "key 'shear.inertial_number'"},
    {"[shear]\nstrain = nan\n", "", "key 'shear.strain'"},
    {"[sample]\nd_min = 2\nd_max = 1\n", "", "key 'sample.d_max'"},
    {"[sample]\nbox_width = 3\n", "", "key 'sample.box_width': 3 is too narrow"},
    {"[sample\nn_particles = 10\n", "", "bad.ini:1: malformed line"},
    {"just some words\n", "", "bad.ini:1: malformed line"},
    {"preset = nowhere\n", "", "bad.ini:1: key 'preset': unknown preset 'nowhere'"},
    {NULL, "--set material.mu_s=-1", "--set: key 'material.mu_s': -1 is out of range"},
    {NULL, "--set material.colour=1", "--set: unknown key 'material.colour'"},
    {NULL, "--set mu_s=0.3", "--set 'mu_s=0.3': expected section.key=value"},
    {NULL, "--set material.mu_s", "expected section.key=value"},
    {NULL, "--set", "--set needs a value"},
    {NULL, "--preset nowhere", "unknown preset 'nowhere'"},
    {NULL, "--frobnicate", "unknown option '--frobnicate'"},
    {NULL, "MISSING.ini", "MISSING.ini: cannot open"},
    {NULL, "--set solver.max_sweeps=0", "key 'solver.max_sweeps': 0 is out of range"},
    {NULL, "--set output.sample_strain=5 --set shear.strain=1", "key 'output.sample_strain'"},
    {NULL, "--set material.wall_mu_s=-inf", "key 'material.wall_mu_s'"},
    {NULL, "--set sample.seed=-4", "key 'sample.seed': -4 is out of range"},
    {NULL, "--set shear.pressure=0", "key 'shear.pressure'"},
};

int main(void) {
    bin = getenv("ROLLCD_BIN");
    source = getenv("ROLLCD_SOURCE_DIR");
    if (!bin || !source) {
        fprintf(stderr, "test_cli_shear: ROLLCD_BIN and ROLLCD_SOURCE_DIR must be set (ctest sets them)\n");
        return EXIT_FAILURE;
    }
    snprintf(work, sizeof work, "/tmp/rollcd-test-cli-%ld", (long)getpid());
    CHECK(mkdir(work, 0777) == 0);
    char command[2048], output[8192];
    const int count = sizeof bad_cases / sizeof bad_cases[0];
    for (int k = 0; k < count; k++) {
        const BadCase *c = &bad_cases[k];
        if (c->config_text) write_file("bad.ini", c->config_text);
        snprintf(command, sizeof command, "cd %s && %s shear %s %s -o %s/out-%d 2>&1", work, bin,
                 c->config_text ? "bad.ini" : "", c->arguments, work, k);
        const int status = run_command(command, output, sizeof output);
        const bool one_line = strchr(output, '\n') == output + strlen(output) - 1;
        const bool names = strstr(output, c->expected) != NULL;
        char folder[512];
        snprintf(folder, sizeof folder, "%s/out-%d", work, k);
        struct stat st;
        const bool no_folder = stat(folder, &st) != 0;
        if (status != 2 || !one_line || !names || !no_folder)
            fprintf(stderr, "case %d (%s%s): status %d, output: %s", k, c->config_text ? "file " : "", c->arguments,
                    status, output);
        CHECK(status == 2);
        CHECK(one_line);
        CHECK(names);
        CHECK(no_folder);
    }
    /* A small run, read back by real parsers. Slow enough to be nearly
     * quasi-static, since check_summary.py compares the bulk stress with the
     * walls': at I = 1e-2 the mean of sigma_yy over this window sits about
     * 5 % below sigma (0.946-0.953 in three runs), at 2e-3 it is 0.988-1.011
     * for seeds 1-5, each within 2 standard errors of sigma. */
    snprintf(command, sizeof command,
             "%s shear --set sample.n_particles=120 --set shear.strain=0.1 --set shear.inertial_number=2e-3 "
             "--set output.sample_strain=0.005 --set output.snapshot_strain=0.05 -o %s/run > %s/run.log 2>&1",
             bin, work, work);
    CHECK(system(command) == 0);
    snprintf(command, sizeof command, "'%s' %s/tests/cli/check_summary.py %s/run 120 0.1 2>&1", check_python(),
             source, work);
    const int status = run_command(command, output, sizeof output);
    printf("%s", output);
    CHECK(status == 0);
    /* analyze recomputes the averages from the snapshots alone: with the
     * snapshots on the measurements' schedule (the step that crosses each
     * multiple of 0.005) it must find the run's own numbers. */
    snprintf(command, sizeof command,
             "%s shear --set sample.n_particles=100 --set shear.strain=0.05 --set shear.inertial_number=1e-2 "
             "--set output.sample_strain=0.005 --set output.snapshot_strain=0.005 -o %s/every > /dev/null 2>&1 && "
             "%s analyze %s/every > /dev/null 2>&1 && '%s' %s/tests/cli/compare_analysis.py %s/every 2>&1",
             bin, work, bin, work, check_python(), source, work);
    const int analyze_status = run_command(command, output, sizeof output);
    printf("%s", output);
    CHECK(analyze_status == 0);
    snprintf(command, sizeof command, "%s analyze %s/nowhere 2>&1", bin, work);
    CHECK(run_command(command, output, sizeof output) == 2);
    CHECK(strstr(output, "nowhere is not a run folder") != NULL);
    /* The resolved config is itself a valid configuration. */
    snprintf(command, sizeof command, "%s shear %s/run/config.ini --set shear.strain=0.01 -o %s/rerun > /dev/null 2>&1",
             bin, work, work);
    CHECK(system(command) == 0);
    snprintf(command, sizeof command, "rm -rf %s", work);
    CHECK(system(command) == 0);
    printf("%d bad inputs refused\n", count);
    return check_report("test_cli_shear");
}
