/* What the HDF5 writers and readers of src/io share: one-line messages with
 * HDF5's own description appended, durable atomic publication, and the
 * signature test that tells "not HDF5" from "corrupt HDF5". */
#ifndef ROLLCD_IO_HDF5_COMMON_H
#define ROLLCD_IO_HDF5_COMMON_H

#include <stdbool.h>
#include <stddef.h>

typedef struct rcdIoReport {
    const char *path;   /* prefixed to the message when not NULL */
    const char *action; /* e.g. "cannot write snapshot", after the path */
    char *message;
    size_t capacity;
} rcdIoReport;

void rcdIo_Report(const rcdIoReport *r, const char *format, ...) __attribute__((format(printf, 2, 3)));
/* Reports a failed HDF5 call with the innermost entry of HDF5's error stack
 * ("truncated file: ...", "incorrect metadata checksum ..."), then clears it. */
void rcdIo_ReportHdf5(const rcdIoReport *r, const char *what);
/* HDF5 failures reach the caller as our one-line message, never as HDF5's
 * own stack dump, so automatic printing is switched off and left off: with
 * it on, HDF5 1.10 also prints "infinite loop closing library" at exit after
 * a metadata checksum failure (HDFGroup/hdf5#3790, fixed in 1.14.5), long
 * after the call that could have restored the caller's setting. */
void rcdIo_Hdf5Silence(void);
/* Makes a file's data durable before a rename publishes it: a crash must
 * leave either the old file or the complete new one. */
bool rcdIo_SyncFile(const char *path);
/* Best effort: persists the rename itself. */
void rcdIo_SyncParentDirectory(const char *path);
/* HDF5 looks for its signature at offset 0 and at every power of two from
 * 512 on (a user block may precede the file proper). */
bool rcdIo_HasHdf5Signature(const char *path);

#endif
