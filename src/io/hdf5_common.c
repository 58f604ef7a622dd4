/* Shared HDF5 helpers of src/io (declared in hdf5_common.h). */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>

#include "io/hdf5_common.h"

#include "io/atomic_file.h"
#include "io/message.h"

void rcdIo_Report(const rcdIoReport *r, const char *format, ...) {
    va_list args;
    va_start(args, format);
    rcdMessage_Format(r->message, r->capacity, r->path, r->action, format, args);
    va_end(args);
}

typedef struct ErrorWalk {
    char *text;
    size_t capacity;
} ErrorWalk;

static herr_t take_innermost(unsigned n, const H5E_error2_t *error, void *data) {
    ErrorWalk *walk = data;
    if (n == 0 && error->desc) snprintf(walk->text, walk->capacity, "%s", error->desc);
    return 0;
}

/* The most specific entry of HDF5's error stack ("truncated file: ...",
 * "incorrect metadata checksum ..."), then the stack is cleared. */
static void hdf5_detail(char *text, size_t capacity) {
    ErrorWalk walk = {text, capacity};
    text[0] = '\0';
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_UPWARD, take_innermost, &walk);
    H5Eclear2(H5E_DEFAULT);
    if (!text[0]) snprintf(text, capacity, "no detail");
}

void rcdIo_ReportHdf5(const rcdIoReport *r, const char *what) {
    char detail[256];
    hdf5_detail(detail, sizeof detail);
    rcdIo_Report(r, "%s (HDF5: %s)", what, detail);
}

void rcdIo_Hdf5Silence(void) { H5Eset_auto2(H5E_DEFAULT, NULL, NULL); }

bool rcdIo_HasHdf5Signature(const char *path) {
    static const unsigned char signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    FILE *f = fopen(path, "rb");
    if (!f) return false;
    bool found = false;
    for (long offset = 0; !found; offset = offset == 0 ? 512 : offset * 2) {
        unsigned char head[8];
        if (fseek(f, offset, SEEK_SET) != 0 || fread(head, 1, sizeof head, f) != sizeof head) break;
        found = memcmp(head, signature, sizeof head) == 0;
        if (offset > (LONG_MAX / 4)) break;
    }
    fclose(f);
    return found;
}

hid_t rcdIo_CreateFile(const rcdIoReport *r, const char *path, hid_t fcpl, rcdAtomicFile *out) {
    const int error = rcdAtomicFile_Begin(out, path);
    if (error != 0) {
        rcdIo_Report(r, "cannot create a temporary file beside it: %s", strerror(error));
        return -1;
    }
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    /* The 1.10 object formats checksum all metadata. */
    bool ok = fapl >= 0 && H5Pset_libver_bounds(fapl, H5F_LIBVER_V110, H5F_LIBVER_V110) >= 0 &&
              H5Pset_fapl_core(fapl, 1 << 20, 1) >= 0;
    errno = 0;
    hid_t file = ok ? H5Fcreate(out->temporary, H5F_ACC_TRUNC, fcpl, fapl) : -1;
    const int saved = errno;
    if (fapl >= 0) H5Pclose(fapl);
    if (file < 0) {
        char what[256];
        snprintf(what, sizeof what, "cannot create HDF5 file%s%s", saved ? ": " : "", saved ? strerror(saved) : "");
        rcdIo_ReportHdf5(r, what);
        rcdAtomicFile_Abort(out);
    }
    return file;
}

void rcdIo_AbandonFile(hid_t file, rcdAtomicFile *out) {
    H5Fclose(file);
    rcdAtomicFile_Abort(out);
}

bool rcdIo_PublishFile(const rcdIoReport *r, hid_t file, rcdAtomicFile *out) {
    errno = 0;
    if (H5Fclose(file) < 0) {
        const int saved = errno;
        char what[256];
        snprintf(what, sizeof what, "cannot write '%s'%s%s", out->temporary, saved ? ": " : "",
                 saved ? strerror(saved) : "");
        rcdIo_ReportHdf5(r, what);
        rcdAtomicFile_Abort(out);
        return false;
    }
    const int error = rcdAtomicFile_Commit(out);
    if (error != 0) rcdIo_Report(r, "cannot write it: %s", strerror(error));
    return error == 0;
}

hid_t rcdIo_OpenFile(const rcdIoReport *r, const char *path) {
    /* Plain open first: "No such file or directory" beats HDF5's text. */
    int fd = open(path, O_RDONLY);
    if (fd < 0) {
        rcdIo_Report(r, "cannot open: %s", strerror(errno));
        return -1;
    }
    struct stat st;
    const bool regular = fstat(fd, &st) == 0 && S_ISREG(st.st_mode);
    close(fd);
    if (!regular) {
        rcdIo_Report(r, "not a regular file");
        return -1;
    }
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (file < 0) {
        if (!rcdIo_HasHdf5Signature(path)) {
            H5Eclear2(H5E_DEFAULT);
            rcdIo_Report(r, "not an HDF5 file");
        } else {
            rcdIo_ReportHdf5(r, "cannot open HDF5 file: truncated or corrupt");
        }
    }
    return file;
}
