#include "io/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

int rcdFile_WriteAtomic(const char *path, const void *data, size_t length) {
    char host[64] = "host";
    gethostname(host, sizeof host);
    host[sizeof host - 1] = '\0';
    const char *slash = strrchr(path, '/');
    const int folder_length = slash ? (int)(slash - path + 1) : 0;
    char temporary[4352];
    if (snprintf(temporary, sizeof temporary, "%.*s.%s.tmp.%s.%ld", folder_length, path, slash ? slash + 1 : path,
                 host, (long)getpid()) >= (int)sizeof temporary)
        return ENAMETOOLONG;
    const int fd = open(temporary, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) return errno;
    int error = 0;
    for (const char *p = data; length > 0 && error == 0;) {
        const ssize_t written = write(fd, p, length);
        if (written < 0) {
            if (errno != EINTR) error = errno;
            continue;
        }
        p += written;
        length -= (size_t)written;
    }
    /* Without fsync a crash can leave the new name on an empty file. */
    if (error == 0 && fsync(fd) != 0) error = errno;
    if (close(fd) != 0 && error == 0) error = errno;
    if (error == 0 && rename(temporary, path) != 0) error = errno;
    if (error != 0) unlink(temporary);
    return error;
}
