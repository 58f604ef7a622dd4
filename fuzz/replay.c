/* Replays a fuzz corpus without libFuzzer: calls the harness's
 * LLVMFuzzerTestOneInput on every file of the folders (or files) given, so
 * that the default test suite, built with gcc, runs every input the fuzzer
 * ever kept, in the release and the sanitizer builds alike.
 * usage: replay_NAME CORPUS_DIR_OR_FILE... */
#include <dirent.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* The input gets a buffer of exactly its size, as under libFuzzer, so that
 * AddressSanitizer catches a read one byte past the end. */
static int replay_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) {
        fprintf(stderr, "replay: cannot open %s\n", path);
        return -1;
    }
    size_t size = 0, capacity = 4096;
    unsigned char *data = malloc(capacity);
    size_t n;
    while (data && (n = fread(data + size, 1, capacity - size, f)) > 0) {
        size += n;
        if (size == capacity) {
            unsigned char *grown = realloc(data, capacity *= 2);
            if (!grown) free(data);
            data = grown;
        }
    }
    const int failed = ferror(f);
    fclose(f);
    if (!data || failed) {
        free(data);
        fprintf(stderr, "replay: cannot read %s\n", path);
        return -1;
    }
    unsigned char *exact = malloc(size ? size : 1);
    if (!exact) {
        free(data);
        return -1;
    }
    memcpy(exact, data, size);
    free(data);
    LLVMFuzzerTestOneInput(exact, size);
    free(exact);
    return 0;
}

static int compare_names(const void *a, const void *b) {
    return strcmp(*(char *const *)a, *(char *const *)b);
}

/* Files of a folder in name order (hidden ones skipped), replayed. */
static int replay_folder(const char *dir, long *count) {
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "replay: cannot open folder %s\n", dir);
        return -1;
    }
    char **names = NULL;
    size_t used = 0, capacity = 0;
    struct dirent *entry;
    int status = 0;
    while ((entry = readdir(d)) != NULL) {
        if (entry->d_name[0] == '.') continue;
        if (used == capacity) {
            capacity = capacity ? 2 * capacity : 256;
            char **grown = realloc(names, capacity * sizeof *names);
            if (!grown) {
                status = -1;
                break;
            }
            names = grown;
        }
        names[used] = strdup(entry->d_name);
        if (!names[used]) {
            status = -1;
            break;
        }
        used++;
    }
    closedir(d);
    if (used > 0) qsort(names, used, sizeof *names, compare_names);
    for (size_t k = 0; k < used; k++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[k]);
        struct stat info;
        if (status == 0 && stat(path, &info) == 0 && S_ISREG(info.st_mode)) {
            if (replay_file(path) != 0) status = -1;
            else (*count)++;
        }
        free(names[k]);
    }
    free(names);
    return status;
}

int main(int argc, char **argv) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s CORPUS_DIR_OR_FILE...\n", argv[0]);
        return 2;
    }
    long count = 0;
    for (int a = 1; a < argc; a++) {
        struct stat info;
        if (stat(argv[a], &info) != 0) {
            fprintf(stderr, "replay: %s does not exist\n", argv[a]);
            return 1;
        }
        const int status = S_ISDIR(info.st_mode) ? replay_folder(argv[a], &count) : replay_file(argv[a]);
        if (status != 0) return 1;
        if (!S_ISDIR(info.st_mode)) count++;
    }
    /* An empty corpus is a mistake (a wrong path), not a pass. */
    if (count == 0) {
        fprintf(stderr, "replay: no input found\n");
        return 1;
    }
    printf("replayed %ld inputs\n", count);
    return 0;
}
