/* libFuzzer harness of the configuration parser (rcdConfig_LoadString):
 * whatever the bytes, it accepts them or refuses them with one line, never
 * reads out of bounds; what it accepts, printed (config.ini) and parsed
 * again, reads back the same. The first line of the input is also tried as
 * a --set assignment. Replayed over fuzz/corpus/config by the test suite
 * (fuzz/replay.c); fuzzed by scripts/fuzz.sh. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/config.h"

/* A property the parser broke: crash loudly, so libFuzzer keeps the input. */
static void require(int condition, const char *what, const char *detail) {
    if (condition) return;
    fprintf(stderr, "fuzz_config: %s: %s\n", what, detail ? detail : "");
    abort();
}

/* Refusals come with a message of one line, NUL-terminated in its buffer. */
static void check_refusal(rcdStatus status, const char *message, size_t capacity) {
    require(status == RCD_ERR_INVALID_ARGUMENT, "refusal with an unexpected status", message);
    require(memchr(message, '\0', capacity) != NULL, "message not terminated", NULL);
    require(message[0] != '\0', "empty message", NULL);
    require(strchr(message, '\n') == NULL && strchr(message, '\r') == NULL, "message of more than one line",
            message);
}

/* config.ini as written into a run folder, without its comment lines (the
 * preset comment is not a key: a re-read config has none). */
static char *print_keys(const rcdConfig *config) {
    char *text = NULL;
    size_t length = 0;
    FILE *out = open_memstream(&text, &length);
    require(out != NULL, "open_memstream failed", NULL);
    require(rcdConfig_Print(config, out) == RCD_OK, "rcdConfig_Print failed", NULL);
    fclose(out);
    char *w = text;
    for (const char *line = text; *line;) {
        const char *end = strchr(line, '\n');
        const size_t n = end ? (size_t)(end - line) + 1 : strlen(line);
        if (line[0] != '#') {
            memmove(w, line, n);
            w += n;
        }
        line += n;
    }
    *w = '\0';
    return text;
}

static void check_round_trip(const rcdConfig *config) {
    char *printed = print_keys(config);
    rcdConfig again = rcdDefaultConfig();
    char message[512] = "";
    const rcdStatus status =
        rcdConfig_LoadString(&again, printed, strlen(printed), "config.ini", NULL, message, sizeof message);
    require(status == RCD_OK, "the printed configuration is refused", message);
    again.packing.pressure = again.shear.pressure;
    char *reprinted = print_keys(&again);
    require(strcmp(printed, reprinted) == 0, "the printed configuration reads back differently", reprinted);
    char first[512] = "", second[512] = "";
    require(rcdConfig_Validate(config, first, sizeof first) == rcdConfig_Validate(&again, second, sizeof second),
            "validation differs after a round trip", second);
    free(printed);
    free(reprinted);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *text = (const char *)data;
    char message[512];
    rcdConfig config = rcdDefaultConfig();
    rcdStatus status = rcdConfig_LoadString(&config, text, size, "fuzz.ini", NULL, message, sizeof message);
    /* A tiny buffer is truncated, never overrun, and changes nothing else. */
    char small[12];
    rcdConfig other = rcdDefaultConfig();
    require(rcdConfig_LoadString(&other, text, size, "fuzz.ini", NULL, small, sizeof small) == status,
            "status depends on the message capacity", NULL);
    if (status != RCD_OK) check_refusal(status, message, sizeof message);
    /* The study file's way: one section left to its own reader. */
    rcdConfig study = rcdDefaultConfig();
    const rcdStatus study_status =
        rcdConfig_LoadString(&study, text, size, "fuzz.ini", "study", message, sizeof message);
    if (study_status != RCD_OK) check_refusal(study_status, message, sizeof message);

    /* The first line (without NUL bytes: argv cannot hold them) as --set,
     * on the defaults and on what the file gave. */
    char assignment[256];
    size_t n = 0;
    while (n < size && n + 1 < sizeof assignment && text[n] != '\n' && text[n] != '\0') n++;
    memcpy(assignment, text, n);
    assignment[n] = '\0';
    rcdConfig defaults = rcdDefaultConfig();
    const rcdStatus set_status = rcdConfig_Set(&defaults, assignment, message, sizeof message);
    if (set_status != RCD_OK) check_refusal(set_status, message, sizeof message);
    if (status != RCD_OK) return 0;
    if (rcdConfig_Set(&config, assignment, message, sizeof message) != RCD_OK)
        check_refusal(RCD_ERR_INVALID_ARGUMENT, message, sizeof message);

    config.packing.pressure = config.shear.pressure;
    status = rcdConfig_Validate(&config, message, sizeof message);
    if (status != RCD_OK) check_refusal(status, message, sizeof message);
    check_round_trip(&config);
    return 0;
}
