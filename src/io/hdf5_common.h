/* What the HDF5 writers and readers of src/io share: one-line messages with
 * HDF5's own description appended, durable atomic publication, and the
 * signature test that tells "not HDF5" from "corrupt HDF5". */
#ifndef ROLLCD_IO_HDF5_COMMON_H
#define ROLLCD_IO_HDF5_COMMON_H

#include <stdbool.h>
#include <stddef.h>

#include <hdf5.h>

#include "io/atomic_file.h"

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
/* Writing an HDF5 file atomically: the file is built in memory (HDF5's core
 * driver) and written out in one piece when closed, to a temporary name
 * that is then synced and renamed onto path. HDF5 1.10 with its default
 * driver crashed at exit after failing to close a file on a full disk; the
 * core driver fails cleanly. (Its H5Fget_file_image, which would let us do
 * the writing, returns images that 1.10.8 cannot read back for the 1.10
 * formats.) The temporary is io/atomic_file's. rcdIo_CreateFile returns
 * the file or -1 (reported), with *out the atomic file being written; fcpl
 * may be H5P_DEFAULT. rcdIo_PublishFile closes the file whatever happens
 * and returns true when the path holds the complete file;
 * rcdIo_AbandonFile closes it and removes the temporary. */
hid_t rcdIo_CreateFile(const rcdIoReport *r, const char *path, hid_t fcpl, rcdAtomicFile *out);
bool rcdIo_PublishFile(const rcdIoReport *r, hid_t file, rcdAtomicFile *out);
void rcdIo_AbandonFile(hid_t file, rcdAtomicFile *out);
/* Opens path read-only; -1 (reported: missing, not a regular file, not
 * HDF5, or truncated or corrupt) on failure. */
hid_t rcdIo_OpenFile(const rcdIoReport *r, const char *path);
/* HDF5 looks for its signature at offset 0 and at every power of two from
 * 512 on (a user block may precede the file proper). */
bool rcdIo_HasHdf5Signature(const char *path);

#endif
