/* rollcd analyze DIR: recomputes the measurements of a shear run from its
 * stored snapshots, without rerunning it, into DIR/analysis.json. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/commands.h"
#include "cli/json.h"
#include "cli/run_folder.h"
#include "rollcd/analysis.h"
#include "rollcd/config.h"
#include "rollcd/experiment.h"
#include "rollcd/snapshot.h"

static int compare_names(const void *a, const void *b) {
    return strcmp(*(const char *const *)a, *(const char *const *)b);
}

/* The snapshot files of DIR/snapshots, sorted (their names carry the index). */
static int list_snapshots(const char *dir, char ***names_out) {
    char path[4200];
    snprintf(path, sizeof path, "%s/snapshots", dir);
    DIR *d = opendir(path);
    if (!d) return -1;
    char **names = NULL;
    int count = 0, capacity = 0;
    struct dirent *entry;
    while ((entry = readdir(d)) != NULL) {
        const size_t length = strlen(entry->d_name);
        if (strncmp(entry->d_name, "snapshot_", 9) != 0 || length < 4 || strcmp(entry->d_name + length - 3, ".h5"))
            continue;
        if (count == capacity) {
            capacity = capacity ? 2 * capacity : 64;
            char **grown = realloc(names, (size_t)capacity * sizeof *names);
            if (!grown) break;
            names = grown;
        }
        names[count] = malloc(length + 1);
        if (!names[count]) break;
        memcpy(names[count], entry->d_name, length + 1);
        count++;
    }
    closedir(d);
    /* qsort's array must not be NULL, even with nothing to sort. */
    if (count > 1) qsort(names, (size_t)count, sizeof *names, compare_names);
    *names_out = names;
    return count;
}

int rcdCommand_Analyze(int argc, char **argv) {
    if (argc != 1 || argv[0][0] == '-') {
        fprintf(stderr, argc == 1 && (strcmp(argv[0], "-h") == 0 || strcmp(argv[0], "--help") == 0)
                            ? "usage: rollcd analyze DIR\n  recomputes the measurements from DIR/snapshots into "
                              "DIR/analysis.json\n"
                            : "usage: rollcd analyze DIR\n");
        return argc == 1 && argv[0][0] == '-' && (strcmp(argv[0], "-h") == 0 || strcmp(argv[0], "--help") == 0) ? 0 : 2;
    }
    const char *dir = argv[0];
    char path[4300], message[768] = "";
    rcdConfig config = rcdDefaultConfig();
    struct stat info;
    if (stat(dir, &info) != 0 || !S_ISDIR(info.st_mode)) {
        fprintf(stderr, "rollcd analyze: %s is not a run folder (no such folder)\n", dir);
        return 2;
    }
    snprintf(path, sizeof path, "%s/config.ini", dir);
    if (access(path, F_OK) != 0) {
        fprintf(stderr, "rollcd analyze: %s is not a run folder (no config.ini: rollcd shear -o %s makes one)\n", dir,
                dir);
        return 2;
    }
    if (rcdConfig_LoadFile(&config, path, message, sizeof message) != RCD_OK) {
        fprintf(stderr, "rollcd analyze: %s\n", message);
        return 2;
    }
    char **names = NULL;
    int count = list_snapshots(dir, &names);
    /* A finished run's snapshots are those its manifest lists: a file left
     * by another run is no part of it. */
    char **manifest = NULL;
    const int listed = rcdRunFolder_ReadManifest(dir, &manifest);
    if (listed >= 0 && count > 0) {
        int kept = 0;
        for (int k = 0; k < count; k++) {
            char entry[600];
            snprintf(entry, sizeof entry, "snapshots/%s", names[k]);
            bool in_manifest = false;
            for (int m = 0; m < listed && !in_manifest; m++) in_manifest = strcmp(manifest[m], entry) == 0;
            if (in_manifest) names[kept++] = names[k];
            else free(names[k]);
        }
        count = kept;
    }
    rcdRunFolder_FreeList(manifest, listed > 0 ? listed : 0);
    if (count <= 0) {
        fprintf(stderr, "rollcd analyze: %s/snapshots: no snapshot to analyse\n", dir);
        free(names);
        return 2;
    }
    const double steady_start = (1.0 - config.shear.steady_fraction) * config.shear.strain;
    /* The live run's measurements (rcdShearMeasurement), over the stored
     * snapshots: every steady snapshot's forces are pooled, since the
     * snapshots are already spaced by output.snapshot_strain. */
    const rcdShearMeasurementDef mdef = {
        .analysis = rcdAnalysisDef_FromWorldDef(&config.world),
        .steady_start = steady_start,
        .pdf_strain = 0.0,
        .mean_diameter = 1.0,
    };
    rcdShearMeasurement measurement;
    rcdShearResults results;
    memset(&results, 0, sizeof results);
    int exit_code = 2;
    if (rcdShearMeasurement_Init(&measurement, &mdef) != RCD_OK) {
        fprintf(stderr, "rollcd analyze: %s/config.ini: cannot set up the measurements\n", dir);
        for (int k = 0; k < count; k++) free(names[k]);
        free(names);
        return 2;
    }
    rcdDiskState *disks = NULL;
    rcdContactData *contacts = NULL;
    for (int k = 0; k < count; k++) {
        snprintf(path, sizeof path, "%s/snapshots/%s", dir, names[k]);
        rcdSnapshot snapshot = {0};
        if (rcdSnapshot_Read(path, &snapshot, message, sizeof message) != RCD_OK) {
            fprintf(stderr, "rollcd analyze: %s\n", message);
            goto done;
        }
        free(disks);
        free(contacts);
        disks = malloc((size_t)(snapshot.disk_count + 1) * sizeof *disks);
        contacts = malloc((size_t)(snapshot.contact_count + 1) * sizeof *contacts);
        rcdStatus status = RCD_ERR_OUT_OF_MEMORY;
        if (disks && contacts && rcdSnapshot_GetDisks(&snapshot, disks) == RCD_OK &&
            rcdSnapshot_GetContacts(&snapshot, contacts) == RCD_OK) {
            const rcdFrame frame = {disks, snapshot.disk_count, contacts, snapshot.contact_count,
                                    snapshot.meta.box_width, snapshot.wall.bottom_y, snapshot.wall.top_y};
            rcdSnapshotMeasures m;
            status = rcdShearMeasurement_Observe(&measurement, &frame, snapshot.meta.strain, NAN, &m);
        }
        rcdSnapshot_Free(&snapshot);
        if (status != RCD_OK) {
            fprintf(stderr, "rollcd analyze: %s: measurement failed: %s\n", path, rcdStatus_String(status));
            goto done;
        }
    }
    if (rcdShearMeasurement_Finish(&measurement, &results) != RCD_OK) {
        fprintf(stderr, "rollcd analyze: out of memory finishing the measurements\n");
        goto done;
    }
    const rcdMeasureAverages *averages = &measurement.averages;
    const int used = (int)averages->snapshot_count;
    rcdJson js;
    rcdJson_Start(&js);
    rcdJson_Number(&js, "snapshots", count);
    rcdJson_Number(&js, "steady_snapshots", used);
    rcdJson_Number(&js, "steady_from_strain", steady_start);
    rcdJson_Averages(&js, averages);
    rcdJson_Number(&js, "alpha_n", results.alpha[0]);
    rcdJson_Number(&js, "beta_n", results.beta[0]);
    rcdJson_Number(&js, "alpha_t", results.alpha[1]);
    rcdJson_Number(&js, "beta_t", results.beta[1]);
    rcdJson_Number(&js, "alpha_m", results.alpha[2]);
    rcdJson_Number(&js, "beta_m", results.beta[2]);
    snprintf(path, sizeof path, "%s/analysis.json", dir);
    const int error = rcdJson_WriteFile(&js, path);
    if (error != 0) {
        fprintf(stderr, "rollcd analyze: cannot write %s: %s\n", path, strerror(error));
        exit_code = 1;
        goto done;
    }
    printf("%d snapshots (%d in the steady state from strain %.3g): mu* = %.4f, nu = %.4f, nu* = %.4f, k = %.3f\n",
           count, used, steady_start, rcdMeasure_Mean(averages, RCD_MEASURE_MU_STAR),
           rcdMeasure_Mean(averages, RCD_MEASURE_SOLID_FRACTION),
           rcdMeasure_Mean(averages, RCD_MEASURE_LOAD_SOLID_FRACTION), rcdMeasure_Mean(averages, RCD_MEASURE_K));
    printf("written: %s\n", path);
    exit_code = 0;
done:
    for (int k = 0; k < count; k++) free(names[k]);
    free(names);
    free(disks);
    free(contacts);
    rcdShearResults_Free(&results);
    rcdShearMeasurement_Destroy(&measurement);
    return exit_code;
}
