/* Files of the sweep: folders, atomic rewrites, whole-file reads. */
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "cli/study.h"
#include "io/atomic_file.h"
#include "io/message.h"

double rcdSweep_Now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void rcdSweep_Say(char *message, size_t capacity, const char *format, ...) {
    va_list args;
    va_start(args, format);
    rcdMessage_Format(message, capacity, NULL, NULL, format, args);
    va_end(args);
}

int rcdCli_MakeDirectories(const char *path) {
    char buffer[4096];
    if (snprintf(buffer, sizeof buffer, "%s", path) >= (int)sizeof buffer) return ENAMETOOLONG;
    for (char *p = buffer + 1; *p; p++) {
        if (*p != '/') continue;
        *p = '\0';
        if (mkdir(buffer, 0777) != 0 && errno != EEXIST) return errno;
        *p = '/';
    }
    if (mkdir(buffer, 0777) != 0 && errno != EEXIST) return errno;
    struct stat info;
    if (stat(buffer, &info) != 0) return errno;
    return S_ISDIR(info.st_mode) ? 0 : ENOTDIR;
}

rcdStatus rcdSweep_WriteAtomic(const char *path, const char *data, size_t length, char *message,
                               size_t capacity) {
    const int error = rcdFile_WriteAtomic(path, data, length);
    if (error == 0) return RCD_OK;
    rcdSweep_Say(message, capacity, "cannot write '%s': %s", path, strerror(error));
    return error == ENOMEM ? RCD_ERR_OUT_OF_MEMORY : RCD_ERR_IO;
}

char *rcdSweep_ReadFile(const char *path, size_t *length) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t capacity = 4096, used = 0;
    char *data = malloc(capacity);
    while (data) {
        const size_t got = fread(data + used, 1, capacity - used - 1, f);
        used += got;
        if (got == 0) break;
        if (capacity - used < 2) {
            char *grown = realloc(data, 2 * capacity);
            if (!grown) {
                free(data);
                data = NULL;
                break;
            }
            data = grown;
            capacity *= 2;
        }
    }
    const bool failed = ferror(f);
    fclose(f);
    if (!data || failed) {
        free(data);
        errno = failed ? EIO : ENOMEM;
        return NULL;
    }
    data[used] = '\0';
    if (length) *length = used;
    return data;
}
