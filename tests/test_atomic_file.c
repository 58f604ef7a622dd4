/* The one atomic writer (src/io/atomic_file.c): the temporary is beside the
 * path and named after the host and the process; a commit replaces the old
 * content whole and leaves no temporary; an abandoned write leaves the old
 * file as it was; a folder that does not exist is an errno, with nothing
 * created. */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "io/atomic_file.h"

static char *read_all(const char *path) {
    FILE *f = fopen(path, "r");
    if (!f) return NULL;
    static char buffer[256];
    const size_t got = fread(buffer, 1, sizeof buffer - 1, f);
    buffer[got] = '\0';
    fclose(f);
    return buffer;
}

static int entries(const char *folder) {
    DIR *dir = opendir(folder);
    int count = 0;
    for (struct dirent *e; dir && (e = readdir(dir)) != NULL;) count += e->d_name[0] != '.' || strstr(e->d_name, ".tmp.");
    if (dir) closedir(dir);
    return count;
}

int main(void) {
    char folder[] = "/tmp/rollcd-atomic-XXXXXX";
    if (!mkdtemp(folder)) return 1;
    char path[256];
    snprintf(path, sizeof path, "%s/result.txt", folder);

    rcdAtomicFile f;
    CHECK(rcdAtomicFile_Open(&f, path) == 0);
    char host[64] = "";
    gethostname(host, sizeof host);
    char expected[128];
    snprintf(expected, sizeof expected, "/.result.txt.tmp.%s.%ld", host, (long)getpid());
    CHECK(f.temporary && strstr(f.temporary, folder) == f.temporary && strstr(f.temporary, expected));
    fputs("first", f.stream);
    CHECK(access(path, F_OK) != 0); /* nothing under the final name before the commit */
    CHECK(rcdAtomicFile_Commit(&f) == 0);
    CHECK(f.temporary == NULL && f.stream == NULL);
    CHECK(read_all(path) && strcmp(read_all(path), "first") == 0);
    CHECK(entries(folder) == 1);

    /* Abandoned: the old content stays, no temporary. */
    CHECK(rcdAtomicFile_Open(&f, path) == 0);
    fputs("second, half", f.stream);
    rcdAtomicFile_Abort(&f);
    CHECK(strcmp(read_all(path), "first") == 0);
    CHECK(entries(folder) == 1);

    /* Whole buffers, and the Begin / Commit pair another library writes between. */
    CHECK(rcdFile_WriteAtomic(path, "third", 5) == 0);
    CHECK(strcmp(read_all(path), "third") == 0);
    CHECK(rcdAtomicFile_Begin(&f, path) == 0 && f.stream == NULL);
    FILE *other = fopen(f.temporary, "w");
    CHECK(other != NULL);
    if (other) {
        fputs("fourth", other);
        fclose(other);
    }
    CHECK(rcdAtomicFile_Commit(&f) == 0);
    CHECK(strcmp(read_all(path), "fourth") == 0);
    CHECK(entries(folder) == 1);

    /* A temporary name already taken (another container with the same host
     * name and PID) is passed over, and left alone. */
    char taken[512];
    snprintf(taken, sizeof taken, "%s/.result.txt.tmp.%s.%ld.0", folder, host, (long)getpid());
    FILE *squatter = fopen(taken, "w");
    CHECK(squatter != NULL);
    if (squatter) {
        fputs("theirs", squatter);
        fclose(squatter);
    }
    CHECK(rcdAtomicFile_Open(&f, path) == 0 && f.temporary && strcmp(f.temporary, taken) != 0);
    fputs("fifth", f.stream);
    CHECK(rcdAtomicFile_Commit(&f) == 0);
    CHECK(strcmp(read_all(path), "fifth") == 0 && strcmp(read_all(taken), "theirs") == 0);
    unlink(taken);

    /* A missing folder. */
    char missing[300];
    snprintf(missing, sizeof missing, "%s/no/such/file", folder);
    CHECK(rcdAtomicFile_Open(&f, missing) == ENOENT && f.temporary == NULL);
    CHECK(rcdFile_WriteAtomic(missing, "x", 1) == ENOENT);
    CHECK(entries(folder) == 1);

    unlink(path);
    rmdir(folder);
    return check_report("test_atomic_file");
}
