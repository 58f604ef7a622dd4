/* Files written whole or not at all, the one way rollcd writes a file that
 * others read: results read while a run goes on (study tables, figures),
 * checkpoints and snapshots that a kill must not leave half-written. A
 * reader, or a crash, sees the old file or the new one, never a part.
 *
 * The file is written under a temporary name beside its final path,
 * DIR/.NAME.tmp.HOST.PID.K (named after the host and the process, since
 * Slurm tasks or MPI ranks on several nodes may write into one shared
 * folder, and created exclusively, K counting past a name already taken),
 * then flushed, synced and renamed onto the path, and the folder synced
 * (best effort) so that the rename itself persists. */
#ifndef ROLLCD_IO_ATOMIC_FILE_H
#define ROLLCD_IO_ATOMIC_FILE_H

#include <stddef.h>
#include <stdio.h>

typedef struct rcdAtomicFile {
    char *path;      /* the final path */
    char *temporary; /* beside it, the name written to */
    FILE *stream;    /* rcdAtomicFile_Open's stream; NULL after rcdAtomicFile_Begin */
} rcdAtomicFile;

/* Creates path's temporary, empty, for another library to write (HDF5).
 * Returns 0, or the errno of what failed (ENOMEM included), *file then
 * zeroed. */
int rcdAtomicFile_Begin(rcdAtomicFile *file, const char *path);

/* rcdAtomicFile_Begin, with the temporary open as file->stream for
 * writing. */
int rcdAtomicFile_Open(rcdAtomicFile *file, const char *path);

/* Closes the stream (after Open) and syncs the temporary, renames it onto
 * the path and syncs the folder. Returns 0, or the errno of the step that
 * failed (EIO for a stream error without one), the temporary then removed.
 * Either way *file is released. */
int rcdAtomicFile_Commit(rcdAtomicFile *file);

/* Gives up: closes the stream, removes the temporary, releases *file. */
void rcdAtomicFile_Abort(rcdAtomicFile *file);

/* The whole of a file in memory, written atomically: 0 or an errno. */
int rcdFile_WriteAtomic(const char *path, const void *data, size_t length);

/* Best effort: persists a rename into path's folder. */
void rcdFile_SyncParentDirectory(const char *path);

#endif
