#include "io/atomic_file.h"

#include <errno.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* DIR/.NAME.tmp.HOST.PID.K: K counts this process's attempts, so that a
 * name already taken (two containers with one host name and PID writing a
 * shared folder) is passed over rather than shared. */
static char *temporary_name(const char *path, unsigned attempt) {
    char host[64] = "host";
    gethostname(host, sizeof host);
    host[sizeof host - 1] = '\0';
    const char *slash = strrchr(path, '/');
    const int folder_length = slash ? (int)(slash - path + 1) : 0;
    const char *name = slash ? slash + 1 : path;
    const size_t size = strlen(path) + strlen(host) + 64;
    char *temporary = malloc(size);
    if (temporary)
        snprintf(temporary, size, "%.*s.%s.tmp.%s.%ld.%u", folder_length, path, name, host, (long)getpid(), attempt);
    return temporary;
}

static int begin(rcdAtomicFile *f, const char *path, int *fd) {
    memset(f, 0, sizeof *f);
    f->path = strdup(path);
    if (!f->path) return ENOMEM;
    int error = 0;
    for (unsigned attempt = 0; attempt < 100; attempt++) {
        f->temporary = temporary_name(path, attempt);
        if (!f->temporary) {
            error = ENOMEM;
            break;
        }
        /* Created here, exclusively, with the usual 0666 & ~umask
         * permissions, so that a failure is a plain errno ("No such file
         * or directory", "Permission denied") whoever writes the file. */
        *fd = open(f->temporary, O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
        if (*fd >= 0) return 0;
        error = errno;
        free(f->temporary);
        f->temporary = NULL;
        if (error != EEXIST) break;
    }
    free(f->path);
    memset(f, 0, sizeof *f);
    return error;
}

int rcdAtomicFile_Begin(rcdAtomicFile *f, const char *path) {
    int fd;
    const int error = begin(f, path, &fd);
    if (error == 0) close(fd);
    return error;
}

int rcdAtomicFile_Open(rcdAtomicFile *f, const char *path) {
    int fd;
    const int error = begin(f, path, &fd);
    if (error != 0) return error;
    f->stream = fdopen(fd, "w");
    if (!f->stream) {
        const int saved = errno;
        close(fd);
        rcdAtomicFile_Abort(f);
        return saved;
    }
    return 0;
}

static void release(rcdAtomicFile *f) {
    free(f->path);
    free(f->temporary);
    memset(f, 0, sizeof *f);
}

void rcdAtomicFile_Abort(rcdAtomicFile *f) {
    if (f->stream) fclose(f->stream);
    if (f->temporary) unlink(f->temporary);
    release(f);
}

int rcdAtomicFile_Commit(rcdAtomicFile *f) {
    int error = 0;
    if (f->stream) {
        /* Without fsync a crash can leave the new name on an empty file. */
        errno = 0;
        if (fflush(f->stream) != 0 || ferror(f->stream)) error = errno ? errno : EIO;
        if (error == 0 && fsync(fileno(f->stream)) != 0) error = errno;
        if (fclose(f->stream) != 0 && error == 0) error = errno ? errno : EIO;
        f->stream = NULL;
    } else {
        const int fd = open(f->temporary, O_RDONLY | O_CLOEXEC);
        if (fd < 0 || fsync(fd) != 0) error = errno;
        if (fd >= 0 && close(fd) != 0 && error == 0) error = errno;
    }
    if (error == 0 && rename(f->temporary, f->path) != 0) error = errno;
    if (error == 0) rcdFile_SyncParentDirectory(f->path);
    else unlink(f->temporary);
    release(f);
    return error;
}

int rcdFile_WriteAtomic(const char *path, const void *data, size_t length) {
    rcdAtomicFile f;
    int fd;
    int error = begin(&f, path, &fd);
    if (error != 0) return error;
    for (const char *p = data; length > 0 && error == 0;) {
        const ssize_t written = write(fd, p, length);
        if (written < 0) {
            if (errno != EINTR) error = errno;
            continue;
        }
        p += written;
        length -= (size_t)written;
    }
    if (error == 0 && fsync(fd) != 0) error = errno;
    if (close(fd) != 0 && error == 0) error = errno;
    if (error == 0 && rename(f.temporary, f.path) != 0) error = errno;
    if (error == 0) rcdFile_SyncParentDirectory(f.path);
    else unlink(f.temporary);
    release(&f);
    return error;
}

void rcdFile_SyncParentDirectory(const char *path) {
    const char *slash = strrchr(path, '/');
    char *dir = NULL;
    if (!slash) dir = strdup(".");
    else if (slash == path) dir = strdup("/");
    else dir = strndup(path, (size_t)(slash - path));
    if (!dir) return;
    const int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd >= 0) {
        (void)fsync(fd);
        close(fd);
    }
    free(dir);
}
