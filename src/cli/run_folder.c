#include "cli/run_folder.h"

#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli/study.h"

/* The files a run writes at the top of its folder, and its subfolders,
 * whose every file is the run's. */
static const char *const RUN_FILES[] = {"config.ini",    "timeseries.csv", "timeseries.csv.partial", "checkpoint_transient.h5", "timeseries_units.csv",
                                        "summary.json",  "checkpoint.h5",  "particles.pvd",          "contacts.pvd",
                                        "analysis.json", NULL};
static const char *const RUN_FOLDERS[] = {"snapshots", "vtk", "figures", NULL};

const char *const rcdRunFolder_StudyCaseFiles[] = {"case.ini", "log.txt", "error.txt", ".lock", NULL};

static bool listed(const char *const *names, const char *name) {
    for (int k = 0; names && names[k]; k++)
        if (strcmp(names[k], name) == 0) return true;
    return false;
}

typedef struct List {
    char **names;
    int count, capacity;
    bool failed;
} List;

static void add(List *l, const char *name) {
    if (l->failed) return;
    if (l->count == l->capacity) {
        const int capacity = l->capacity ? 2 * l->capacity : 64;
        char **grown = realloc(l->names, (size_t)capacity * sizeof *grown);
        if (!grown) {
            l->failed = true;
            return;
        }
        l->names = grown;
        l->capacity = capacity;
    }
    l->names[l->count] = strdup(name);
    if (!l->names[l->count]) l->failed = true;
    else l->count++;
}

void rcdRunFolder_FreeList(char **files, int count) {
    for (int k = 0; k < count; k++) free(files[k]);
    free(files);
}

static int compare_names(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* Every file in dir (and one level into its folders) as a relative name,
 * sorted; folders that are not the run's are listed as "NAME/". */
static List walk(const char *dir) {
    List all = {0};
    DIR *top = opendir(dir);
    if (!top) {
        all.failed = errno != ENOENT; /* a folder that cannot be read is not an empty one */
        return all;
    }
    for (struct dirent *e; (e = readdir(top)) != NULL;) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0) continue;
        char path[4400];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        struct stat info;
        if (lstat(path, &info) != 0) continue;
        if (!S_ISDIR(info.st_mode)) {
            add(&all, e->d_name);
            continue;
        }
        if (!listed(RUN_FOLDERS, e->d_name)) {
            char name[300];
            snprintf(name, sizeof name, "%s/", e->d_name);
            add(&all, name);
            continue;
        }
        DIR *sub = opendir(path);
        if (!sub) all.failed = true; /* unreadable: nothing is judged, nothing removed */
        for (struct dirent *f; sub && (f = readdir(sub)) != NULL;) {
            if (strcmp(f->d_name, ".") == 0 || strcmp(f->d_name, "..") == 0) continue;
            char name[600], inner[5100];
            snprintf(inner, sizeof inner, "%s/%s", path, f->d_name);
            struct stat sub_info;
            /* A folder inside is no run's file: listed as "snapshots/NAME/". */
            const bool folder = lstat(inner, &sub_info) == 0 && S_ISDIR(sub_info.st_mode);
            snprintf(name, sizeof name, "%s/%s%s", e->d_name, f->d_name, folder ? "/" : "");
            add(&all, name);
        }
        if (sub) closedir(sub);
    }
    closedir(top);
    if (all.count > 1) qsort(all.names, (size_t)all.count, sizeof *all.names, compare_names);
    return all;
}

/* rollcd's figures of a run (rcdFigure_RenderAll), each as NAME.dat, .gp,
 * .png and .svg. */
static const char *const FIGURES[] = {"displacement_profile", "force_levels", "force_network", "load_network",
                                      "orientation", "packing", "pdf_normal", "pdf_tangential", "pdf_torque",
                                      "strain_series", NULL};

static bool numbered(const char *name, const char *prefix, const char *suffix) {
    const size_t p = strlen(prefix), n = strlen(name), q = strlen(suffix);
    if (n != p + 5 + q || strncmp(name, prefix, p) != 0 || strcmp(name + p + 5, suffix) != 0) return false;
    for (size_t k = p; k < p + 5; k++)
        if (name[k] < '0' || name[k] > '9') return false;
    return true;
}

/* Whether a name (from walk) is one that rollcd writes in a run folder. */
static bool run_name(const char *name) {
    if (listed(RUN_FILES, name)) return true;
    if (numbered(name, "snapshots/snapshot_", ".h5") || numbered(name, "vtk/particles_", ".vtp") ||
        numbered(name, "vtk/contacts_", ".vtp"))
        return true;
    if (strncmp(name, "figures/", 8) != 0) return false;
    const char *base = name + 8, *dot = strrchr(base, '.');
    if (!dot || !(strcmp(dot, ".dat") == 0 || strcmp(dot, ".gp") == 0 || strcmp(dot, ".png") == 0 ||
                  strcmp(dot, ".svg") == 0))
        return false;
    for (int k = 0; FIGURES[k]; k++)
        if (strlen(FIGURES[k]) == (size_t)(dot - base) && strncmp(base, FIGURES[k], (size_t)(dot - base)) == 0)
            return true;
    return false;
}

/* A writer's leftover temporary (io/atomic_file.h: .NAME.tmp.HOST.PID,
 * left by a process killed while writing) of a file of the run or of one
 * in keep: junk that may go with the run. */
static bool leftover(const char *name, const char *const *keep) {
    const char *slash = strrchr(name, '/'), *base = slash ? slash + 1 : name;
    const char *tmp = strstr(base, ".tmp.");
    if (base[0] != '.' || !tmp || tmp == base + 1) return false;
    char file[600];
    snprintf(file, sizeof file, "%.*s%.*s", slash ? (int)(slash - name + 1) : 0, name, (int)(tmp - base - 1), base + 1);
    return run_name(file) || listed(keep, file);
}

/* A run's config.ini is rollcd's resolved configuration; a hand-written
 * one in a folder is not a run. */
static bool run_config(const char *dir) {
    char path[4400], line[64] = "";
    snprintf(path, sizeof path, "%s/config.ini", dir);
    FILE *f = fopen(path, "r");
    if (!f) return false;
    const bool read = fgets(line, sizeof line, f) != NULL;
    fclose(f);
    return read && strncmp(line, "# rollcd resolved configuration", 31) == 0;
}

/* Whether a name in dir is a sign of a run there: any name rollcd writes,
 * but config.ini only as rollcd writes it. */
static bool run_sign(const char *dir, const char *name) {
    return strcmp(name, "config.ini") == 0 ? run_config(dir) : run_name(name);
}

void rcdRunFolder_AddManifest(rcdJson *summary, const char *dir) {
    List all = walk(dir);
    rcdJson files = rcdJson_Array(summary, "files");
    bool summary_listed = false;
    for (int k = 0; k < all.count; k++) {
        if (!run_name(all.names[k])) continue;
        summary_listed = summary_listed || strcmp(all.names[k], "summary.json") == 0;
        rcdJson_ArrayString(&files, all.names[k]);
    }
    if (!summary_listed) rcdJson_ArrayString(&files, "summary.json");
    if (all.failed) *summary->failed = true;
    rcdRunFolder_FreeList(all.names, all.count);
}

int rcdRunFolder_ReadManifest(const char *dir, char ***files) {
    *files = NULL;
    char path[4400];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *text = rcdSweep_ReadFile(path, NULL);
    if (!text) return -1;
    cJSON *root = cJSON_Parse(text);
    free(text);
    const cJSON *list = cJSON_GetObjectItemCaseSensitive(root, "files");
    if (!cJSON_IsArray(list)) {
        cJSON_Delete(root);
        return -1;
    }
    List l = {0};
    const cJSON *item;
    cJSON_ArrayForEach(item, list) {
        /* A manifest names files inside the folder, nothing above it. */
        if (cJSON_IsString(item) && item->valuestring[0] && item->valuestring[0] != '/' &&
            !strstr(item->valuestring, ".."))
            add(&l, item->valuestring);
    }
    cJSON_Delete(root);
    if (l.failed) {
        rcdRunFolder_FreeList(l.names, l.count);
        return -1;
    }
    *files = l.names;
    return l.count;
}

int rcdRunFolder_Prepare(const char *dir, bool overwrite, const char *const *keep, char *message, size_t capacity) {
    List all = walk(dir);
    if (all.failed) {
        rcdSweep_Say(message, capacity, "%s: out of memory listing the folder", dir);
        rcdRunFolder_FreeList(all.names, all.count);
        return 1;
    }
    bool holds_run = false;
    for (int k = 0; k < all.count && !holds_run; k++) holds_run = run_sign(dir, all.names[k]);
    if (!holds_run) {
        rcdRunFolder_FreeList(all.names, all.count);
        return 0;
    }
    char summary[4400];
    snprintf(summary, sizeof summary, "%s/summary.json", dir);
    const bool finished = access(summary, F_OK) == 0;
    if (!overwrite) {
        rcdSweep_Say(message, capacity,
                     finished ? "%s holds a finished run (summary.json): give --overwrite to replace it, or "
                                "another -o"
                              : "%s holds an unfinished run: 'rollcd resume %s' goes on with it, --overwrite "
                                "replaces it",
                     dir, dir);
        rcdRunFolder_FreeList(all.names, all.count);
        return 2;
    }
    /* What may be removed: the finished run's manifest, or for an
     * unfinished one (or one of a rollcd without manifests) the names a
     * run writes. */
    char **manifest = NULL;
    const int manifest_count = finished ? rcdRunFolder_ReadManifest(dir, &manifest) : -1;
    const bool by_manifest = manifest_count >= 0;
    int status = 0;
    for (int k = 0; k < all.count && status == 0; k++) {
        const char *name = all.names[k];
        /* analysis.json is rollcd analyze's, written after the manifest. */
        bool in_manifest = (!by_manifest && run_name(name)) || strcmp(name, "analysis.json") == 0 ||
                           leftover(name, keep);
        for (int m = 0; by_manifest && m < manifest_count && !in_manifest; m++)
            in_manifest = strcmp(manifest[m], name) == 0;
        if (!in_manifest && !listed(keep, name)) {
            rcdSweep_Say(message, capacity, "%s holds '%s', which is not the old run's: nothing was removed; give "
                         "another -o", dir, name);
            status = 2;
        }
    }
    for (int k = 0; k < all.count && status == 0; k++) {
        if (listed(keep, all.names[k])) continue;
        char path[4400];
        snprintf(path, sizeof path, "%s/%s", dir, all.names[k]);
        if (unlink(path) != 0 && errno != ENOENT) {
            rcdSweep_Say(message, capacity, "cannot remove %s: %s", path, strerror(errno));
            status = 1;
        }
    }
    rcdRunFolder_FreeList(manifest, manifest_count > 0 ? manifest_count : 0);
    rcdRunFolder_FreeList(all.names, all.count);
    return status;
}
