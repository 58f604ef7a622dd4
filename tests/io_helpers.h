/* File-system helpers shared by the io tests. */
#ifndef ROLLCD_TESTS_IO_HELPERS_H
#define ROLLCD_TESTS_IO_HELPERS_H

#include <dirent.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

static inline bool file_exists(const char *path) {
    struct stat st;
    return stat(path, &st) == 0;
}

/* No "*.tmp.*" left in dir. */
static inline bool no_temporaries(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return false;
    bool clean = true;
    for (struct dirent *e; (e = readdir(d)) != NULL;)
        if (strstr(e->d_name, ".tmp.")) clean = false;
    closedir(d);
    return clean;
}

/* A failure message: non-empty, one line, naming the file. */
static inline bool good_message(const char *message, const char *path) {
    return message[0] != '\0' && strchr(message, '\n') == NULL && strstr(message, path) != NULL;
}

static inline int run_command(const char *command) {
    int status = system(command);
    if (status == -1 || !WIFEXITED(status)) return -1;
    return WEXITSTATUS(status);
}

static inline void join(char *out, size_t size, const char *dir, const char *name) {
    const int length = snprintf(out, size, "%s/%s", dir, name);
    if (length < 0 || (size_t)length >= size) {
        fprintf(stderr, "path too long: %s/%s\n", dir, name);
        exit(EXIT_FAILURE);
    }
}

#endif
