/* A run folder's own files (docs/LAB.md, "The run folder"): what a shear run
 * writes, listed in summary.json's manifest ("files") when it ends, so that
 * a rerun never silently replaces a run or mixes its files with another's,
 * and `rollcd analyze` reads the run's own snapshots only. */
#ifndef ROLLCD_CLI_RUN_FOLDER_H
#define ROLLCD_CLI_RUN_FOLDER_H

#include <stdbool.h>
#include <stddef.h>

#include "cli/json.h"

/* Before a run into dir: 0 when dir holds no run (missing, empty, or files
 * that are no run's), else 2 with the message saying why, unless overwrite:
 * then the old run's files (the manifest of a finished run; the names a run
 * writes for an unfinished one, or one finished by a rollcd that wrote no
 * manifest) are removed first, and a folder that holds
 * any other file is refused (2), so that a mistyped -o never deletes a
 * user's files. keep: files that may stay beside the run (NULL-terminated,
 * may be NULL), such as a study case's case.ini and log.txt. 1 when a file
 * could not be removed. */
int rcdRunFolder_Prepare(const char *dir, bool overwrite, const char *const *keep, char *message, size_t capacity);

/* The files a study case's folder holds beside its run (the sweep's: the
 * case's input, log, last error and lock), which stay when it starts
 * again. */
extern const char *const rcdRunFolder_StudyCaseFiles[];

/* The manifest of the run in dir, as summary.json's "files": every file
 * the run wrote, summary.json included, relative to dir. */
void rcdRunFolder_AddManifest(rcdJson *summary, const char *dir);

/* The manifest of dir's finished run (malloc'd array of malloc'd names;
 * free with rcdRunFolder_FreeList): its count, or -1 when dir/summary.json
 * is missing or has none. */
int rcdRunFolder_ReadManifest(const char *dir, char ***files);
void rcdRunFolder_FreeList(char **files, int count);

#endif
