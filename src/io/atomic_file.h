/* Files written whole or not at all, for results that others read while a
 * run goes on (study tables, figure data): a reader, or a crash, sees the
 * old file or the new one, never a part. */
#ifndef ROLLCD_IO_ATOMIC_FILE_H
#define ROLLCD_IO_ATOMIC_FILE_H

#include <stddef.h>

/* Writes data to a temporary file beside path (named after the host and the
 * process, since Slurm tasks on several nodes may write into one shared
 * folder), fsyncs it and renames it onto path. Returns 0, or the errno of
 * the step that failed; the temporary file is then removed. */
int rcdFile_WriteAtomic(const char *path, const void *data, size_t length);

#endif
