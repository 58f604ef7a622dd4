/* rollcd snapshots: one state (disks, contacts, walls, metadata) as an HDF5
 * file that h5py and h5dump read directly.
 *
 * File layout (format "rollcd-snapshot", version 1):
 *   /                 scalar attributes: format (fixed-length string),
 *                     version (int32), step, disk_count, contact_count
 *                     (int64), time, strain, box_width, mu_s, mu_r,
 *                     wall_mu_s, wall_mu_r, bottom_wall_y, top_wall_y,
 *                     top_wall_velocity_x, top_wall_velocity_y,
 *                     top_wall_x_displacement, bottom_wall_force_x,
 *                     bottom_wall_force_y, top_wall_force_x,
 *                     top_wall_force_y (float64)
 *   /disks/<field>    1-D, disk_count elements: x, y, angle, velocity_x,
 *                     velocity_y, angular_velocity, radius, mass, inertia
 *                     (float64) and, only when present, displacement_x
 *   /contacts/<field> 1-D, contact_count elements: body_i, body_j (int32),
 *                     normal_x, normal_y, point_x, point_y, gap,
 *                     normal_force, tangential_force, rolling_torque
 *                     (float64), sliding, rolling (uint8, 0 or 1)
 * Field meanings and sign conventions are those of rollcd.h.
 *
 * All metadata carries checksums (objects in the HDF5 1.10 formats, so
 * reading needs HDF5 >= 1.10) and so does every data chunk (Fletcher-32),
 * so that a truncated or byte-corrupted file is rejected instead of read as
 * a different state; only flips in unused bytes can go unnoticed, and they
 * change nothing that is read.
 *
 * Errors: functions that take (message, capacity) write one line, without a
 * trailing newline, naming the file and the problem; message may be NULL.
 * RCD_ERR_INVALID_ARGUMENT covers bad arguments, unreadable, malformed or
 * corrupt files and failed writes (missing directory, no permission, disk
 * full); RCD_ERR_OUT_OF_MEMORY a failed allocation.
 *
 * HDF5's automatic error printing: rcdSnapshot_Write and rcdSnapshot_Read
 * turn it off for the default error stack (H5Eset_auto2(H5E_DEFAULT, NULL,
 * NULL)) and leave it off, so a bad file gives only the message above. It
 * cannot be restored after the call: HDF5 1.10 prints "infinite loop closing
 * library" at process exit after reading a file whose metadata checksum
 * fails (HDFGroup/hdf5#3790) whenever printing is on at that point. Code
 * that wants HDF5's stack dumps back must turn them on again itself.
 * Neither function is thread-safe (serial HDF5 is not). */
#ifndef ROLLCD_SNAPSHOT_H
#define ROLLCD_SNAPSHOT_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { RCD_SNAPSHOT_VERSION = 1 };

typedef struct rcdSnapshotMeta {
    int64_t step;                /* >= 0 */
    double time;
    double strain;               /* cumulative shear strain */
    double box_width;            /* L > 0 */
    double mu_s, mu_r;           /* disk-disk coefficients, finite, >= 0 */
    double wall_mu_s, wall_mu_r; /* >= 0; INFINITY = inhibited */
} rcdSnapshotMeta;

/* A struct of arrays the snapshot owns (rcdSnapshot_Allocate,
 * rcdSnapshot_FromState, rcdSnapshot_Read) or the caller points at its own
 * arrays (for writing only: never pass such a snapshot to rcdSnapshot_Free).
 * A zero-initialised snapshot is empty and valid to free. */
typedef struct rcdSnapshot {
    rcdSnapshotMeta meta;
    rcdWallState wall;

    int disk_count;
    double *x, *y, *angle;
    double *velocity_x, *velocity_y, *angular_velocity;
    double *radius, *mass, *inertia;
    /* Horizontal displacement of each disk since the start of shear;
     * optional: NULL when absent. */
    double *displacement_x;

    int contact_count;
    int32_t *body_i, *body_j; /* disk indices or RCD_BOTTOM_WALL / RCD_TOP_WALL */
    double *normal_x, *normal_y;
    double *point_x, *point_y;
    double *gap;
    double *normal_force, *tangential_force, *rolling_torque;
    uint8_t *sliding, *rolling; /* 0 or 1 */
} rcdSnapshot;

/* Allocates zero-filled arrays for disk_count disks and contact_count
 * contacts (displacement_x only if with_displacement) and sets the counts;
 * meta and wall are left untouched. Array pointers already in *snapshot are
 * overwritten, not freed. On failure no array is allocated and all array
 * pointers are NULL. */
rcdStatus rcdSnapshot_Allocate(rcdSnapshot *snapshot, int disk_count, int contact_count,
                               bool with_displacement);

/* Frees the arrays of a snapshot filled by this module and empties it
 * (counts 0, pointers NULL; meta and wall zeroed). NULL is a no-op. */
void rcdSnapshot_Free(rcdSnapshot *snapshot);

/* Builds a snapshot from the engine's arrays (rcdWorld_GetDisks,
 * rcdWorld_GetContacts, rcdWorld_GetWallState). displacement_x (disk_count
 * entries) may be NULL. *out must be empty; it is left empty on failure.
 * The result is not validated here (rcdSnapshot_Write does that). */
rcdStatus rcdSnapshot_FromState(const rcdSnapshotMeta *meta, const rcdWallState *wall,
                                const rcdDiskState *disks, int disk_count,
                                const rcdContactData *contacts, int contact_count,
                                const double *displacement_x, rcdSnapshot *out);

/* Copies the disks into out (disk_count entries), e.g. for an rcdFrame. */
rcdStatus rcdSnapshot_GetDisks(const rcdSnapshot *snapshot, rcdDiskState *out);

/* Copies the contacts into out (contact_count entries). */
rcdStatus rcdSnapshot_GetContacts(const rcdSnapshot *snapshot, rcdContactData *out);

/* Checks what the reader checks on a file's content: step >= 0, L > 0,
 * coefficients >= 0 (only the wall ones may be INFINITY), every other
 * scalar and every array value finite, radius, mass and inertia > 0, each
 * contact between a disk and a disk or wall with the wall on its side
 * (bottom = body_i, top = body_j), two different disks for a disk pair, a
 * unit normal (1e-6, as rcdFrame_Validate) equal to (0, 1) at a wall, and
 * flags 0 or 1. The message names the first problem (no file name). */
rcdStatus rcdSnapshot_Validate(const rcdSnapshot *snapshot, char *message, size_t capacity);

/* Validates the snapshot, then writes it to path atomically: into
 * "path.tmp.<pid>", flushed, synced and closed, then renamed onto path.
 * On any failure the temporary is removed and path is left as it was (no
 * file if there was none). */
rcdStatus rcdSnapshot_Write(const char *path, const rcdSnapshot *snapshot, char *message,
                            size_t capacity);

/* Reads and validates a snapshot file into *out, which must be empty and is
 * left empty on failure; free it with rcdSnapshot_Free. Rejects a missing or
 * unreadable file, a file that is not HDF5 or is truncated or corrupt, a
 * wrong format or version, missing attributes or datasets, wrong types,
 * ranks or lengths, and any content rcdSnapshot_Validate rejects. Unknown
 * extra attributes and datasets are ignored. */
rcdStatus rcdSnapshot_Read(const char *path, rcdSnapshot *out, char *message, size_t capacity);

/* A packing of the user's own to shear (`rollcd shear --packing FILE`):
 * disks with centres above the bottom wall at y = 0 (x, y, radius: count
 * entries, malloc'd; release with rcdPackingFile_Free). */
typedef struct rcdPackingFile {
    int count;
    double box_width;
    double *x, *y, *radius;
} rcdPackingFile;

/* Reads a packing from a snapshot (HDF5, recognised by its signature: its
 * disks and box, heights from its bottom wall) or from a text file:
 *
 *     # comments and blank lines anywhere
 *     box_width 20
 *     x y radius          one disk a line, units of d
 *
 * *out must be zeroed and is left zeroed on failure; the message names the
 * file and line. Only the form is checked here: whether the disks make a
 * packing is rcdPacking_CreateFromDisks's to say. */
rcdStatus rcdPackingFile_Read(const char *path, rcdPackingFile *out, char *message, size_t capacity);
void rcdPackingFile_Free(rcdPackingFile *file);

#ifdef __cplusplus
}
#endif

#endif
