/* Checkpoints: named byte images (the engine's rcdWorld_SaveState image, the
 * laboratory's run state) in one HDF5 file. Each image is a dataset of bytes
 * under HDF5's Fletcher-32 checksum and carries its own checksum too; the
 * strain and step are attributes, for a reader's eye. Files are written to
 * a temporary name, synced and renamed: a crash leaves the old checkpoint or
 * the complete new one. */
#ifndef ROLLCD_CHECKPOINT_H
#define ROLLCD_CHECKPOINT_H

#include <stddef.h>
#include <stdint.h>

#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rcdCheckpointPart {
    const char *name; /* dataset name: letters, digits, '_' */
    uint8_t *data;
    size_t size;
} rcdCheckpointPart;

rcdStatus rcdCheckpoint_Write(const char *path, const rcdCheckpointPart *parts, int count, double strain,
                              int64_t step, char *message, size_t capacity);
/* Fills data and size of each named part (allocated: release with free());
 * a missing part, a truncated or corrupted file is RCD_ERR_INVALID_ARGUMENT
 * with a one-line message naming the file. */
rcdStatus rcdCheckpoint_Read(const char *path, rcdCheckpointPart *parts, int count, char *message,
                             size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
