/* rollcd VTK output for ParaView: particles and contact forces as VTK XML
 * PolyData (.vtp, ASCII), and a .pvd collection that indexes them in time.
 *
 * Every file is written atomically: into "path.tmp.<pid>", synced and
 * closed, then renamed onto path; on failure the temporary is removed and
 * path is left as it was. Numbers are written in the C locale with 17
 * significant digits, so values read back exactly.
 *
 * Errors: RCD_ERR_INVALID_ARGUMENT for bad arguments (missing arrays,
 * non-finite values, contact indices out of range, L <= 0) and for failed
 * writes; RCD_ERR_OUT_OF_MEMORY. The message (may be NULL) gets one line,
 * without newline, naming the file and the problem. */
#ifndef ROLLCD_VTK_H
#define ROLLCD_VTK_H

#include <stdbool.h>
#include <stddef.h>

#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Disk centres as points (z = 0), each also a vertex cell so that ParaView
 * draws them without a filter. Point data: radius, velocity (3 components,
 * z = 0), angle, angular_velocity, and, when the array is not NULL,
 * load_carrying (UInt8, 0/1) and displacement_x (horizontal displacement
 * since the start of shear). Every value must be finite. */
rcdStatus rcdVtk_WriteParticles(const char *path, const rcdDiskState *disks, int disk_count,
                                const bool *load_carrying, const double *displacement_x, char *message,
                                size_t capacity);

/* Contact classes written in the "class" cell array. */
enum {
    RCD_VTK_CLASS_NO_FORCE = -1, /* f_n <= 0 */
    RCD_VTK_CLASS_S_NR = 0,      /* sliding, not rolling */
    RCD_VTK_CLASS_NS_R = 1,      /* not sliding, rolling */
    RCD_VTK_CLASS_S_R = 2,       /* sliding and rolling */
    RCD_VTK_CLASS_NS_NR = 3      /* neither */
};

/* One line cell per contact, each with its own two points (z = 0): a
 * disk-disk contact runs from centre i to the minimum image of centre j
 * (x_i + dx, dx wrapped into [-L/2, L/2]), so lines across x = L stay short;
 * a wall contact runs from its disk's centre to the contact point (also
 * taken as the image nearest the centre). Cell data: normal_force,
 * tangential_force, rolling_torque, class (Int32), body_i, body_j (Int32).
 * classes (contact_count entries) may be NULL: the class then comes from
 * the engine's flags, -1 for f_n <= 0, else from sliding and rolling as in
 * the enum above. Given classes must be -1..3; the value 4 (analysis.h's
 * RCD_CLASS_NO_FORCE) is accepted and written as -1, so an analysis class
 * array converted element by element to int can be passed as is. */
rcdStatus rcdVtk_WriteContacts(const char *path, const rcdDiskState *disks, int disk_count,
                               const rcdContactData *contacts, int contact_count, double box_width,
                               const int *classes, char *message, size_t capacity);

typedef struct rcdPvdEntry {
    double time;      /* finite */
    const char *file; /* as ParaView should open it: relative to the .pvd's folder, or absolute */
} rcdPvdEntry;

/* A ParaView collection listing count (time, file) entries in the given
 * order; file names are XML-escaped. entries may be NULL when count is 0. */
rcdStatus rcdPvd_Write(const char *path, const rcdPvdEntry *entries, int count, char *message,
                       size_t capacity);

#ifdef __cplusplus
}
#endif

#endif
