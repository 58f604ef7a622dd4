/* HDF5 snapshots: layout in include/rollcd/snapshot.h. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>

#include "io/hdf5_common.h"
#include "io/message.h"
#include "rollcd/snapshot.h"

#define FORMAT_NAME "rollcd-snapshot"

/* Unit-normal tolerance, as rcdFrame_Validate uses, so that whatever the
 * reader accepts the analysis accepts too. */
#define NORMAL_TOLERANCE 1e-6

/* Most elements per chunk: each chunk carries its own Fletcher-32 checksum,
 * and chunks of at most 512 KiB keep a damaged region local without many
 * index entries. */
#define CHUNK_ELEMENTS 65536

/* ------------------------------------------------------------ field tables */

typedef enum FieldKind { KIND_F64, KIND_I64, KIND_I32, KIND_U8 } FieldKind;

/* units: written as each dataset's "units" attribute, in rollcd's units
 * (d the reference diameter, rho the density, sigma the pressure; forces
 * per unit thickness); "1" for a pure number. */
typedef struct ArrayField {
    const char *name;
    size_t offset; /* of the array pointer in rcdSnapshot */
    FieldKind kind;
    bool optional;
    const char *units;
} ArrayField;

#define ARRAY_F64(member, units) {#member, offsetof(rcdSnapshot, member), KIND_F64, false, units}

static const ArrayField disk_fields[] = {
    ARRAY_F64(x, "d"),
    ARRAY_F64(y, "d"),
    ARRAY_F64(angle, "rad"),
    ARRAY_F64(velocity_x, "sqrt(sigma/rho)"),
    ARRAY_F64(velocity_y, "sqrt(sigma/rho)"),
    ARRAY_F64(angular_velocity, "sqrt(sigma/rho)/d"),
    ARRAY_F64(radius, "d"),
    ARRAY_F64(mass, "rho d^2"),
    ARRAY_F64(inertia, "rho d^4"),
    {"displacement_x", offsetof(rcdSnapshot, displacement_x), KIND_F64, true, "d"},
};

static const ArrayField contact_fields[] = {
    {"body_i", offsetof(rcdSnapshot, body_i), KIND_I32, false, "index (-1 bottom wall, -2 top wall)"},
    {"body_j", offsetof(rcdSnapshot, body_j), KIND_I32, false, "index (-1 bottom wall, -2 top wall)"},
    ARRAY_F64(normal_x, "1"),
    ARRAY_F64(normal_y, "1"),
    ARRAY_F64(point_x, "d"),
    ARRAY_F64(point_y, "d"),
    ARRAY_F64(gap, "d"),
    ARRAY_F64(normal_force, "sigma d"),
    ARRAY_F64(tangential_force, "sigma d"),
    ARRAY_F64(rolling_torque, "sigma d^2"),
    {"sliding", offsetof(rcdSnapshot, sliding), KIND_U8, false, "boolean"},
    {"rolling", offsetof(rcdSnapshot, rolling), KIND_U8, false, "boolean"},
};

#define COUNT_OF(a) (sizeof(a) / sizeof((a)[0]))

typedef struct ScalarField {
    const char *name;
    size_t offset; /* of a double in rcdSnapshot */
    const char *units; /* as ArrayField's; all of them in the file's "units" attribute */
} ScalarField;

static const ScalarField scalar_fields[] = {
    {"time", offsetof(rcdSnapshot, meta.time), "d sqrt(rho/sigma)"},
    {"strain", offsetof(rcdSnapshot, meta.strain), "1"},
    {"box_width", offsetof(rcdSnapshot, meta.box_width), "d"},
    {"mu_s", offsetof(rcdSnapshot, meta.mu_s), "1"},
    {"mu_r", offsetof(rcdSnapshot, meta.mu_r), "1"},
    {"wall_mu_s", offsetof(rcdSnapshot, meta.wall_mu_s), "1"},
    {"wall_mu_r", offsetof(rcdSnapshot, meta.wall_mu_r), "1"},
    {"bottom_wall_y", offsetof(rcdSnapshot, wall.bottom_y), "d"},
    {"top_wall_y", offsetof(rcdSnapshot, wall.top_y), "d"},
    {"top_wall_velocity_x", offsetof(rcdSnapshot, wall.top_velocity_x), "sqrt(sigma/rho)"},
    {"top_wall_velocity_y", offsetof(rcdSnapshot, wall.top_velocity_y), "sqrt(sigma/rho)"},
    {"top_wall_x_displacement", offsetof(rcdSnapshot, wall.top_x_displacement), "d"},
    {"bottom_wall_force_x", offsetof(rcdSnapshot, wall.bottom_force_x), "sigma d"},
    {"bottom_wall_force_y", offsetof(rcdSnapshot, wall.bottom_force_y), "sigma d"},
    {"top_wall_force_x", offsetof(rcdSnapshot, wall.top_force_x), "sigma d"},
    {"top_wall_force_y", offsetof(rcdSnapshot, wall.top_force_y), "sigma d"},
};

static size_t kind_size(FieldKind kind) {
    switch (kind) {
    case KIND_F64: return sizeof(double);
    case KIND_I64: return sizeof(int64_t);
    case KIND_I32: return sizeof(int32_t);
    case KIND_U8: return sizeof(uint8_t);
    }
    return 1;
}

static const char *kind_name(FieldKind kind) {
    switch (kind) {
    case KIND_F64: return "float64";
    case KIND_I64: return "int64";
    case KIND_I32: return "int32";
    case KIND_U8: return "uint8";
    }
    return "?";
}

/* The pointer members have different types, so each is accessed through an
 * lvalue of its own type rather than through a void * alias. */
static void *array_get(const rcdSnapshot *s, const ArrayField *f) {
    const char *slot = (const char *)s + f->offset;
    switch (f->kind) {
    case KIND_F64: return *(double *const *)slot;
    case KIND_I32: return *(int32_t *const *)slot;
    case KIND_U8: return *(uint8_t *const *)slot;
    case KIND_I64: break;
    }
    return NULL;
}

static void array_set(rcdSnapshot *s, const ArrayField *f, void *p) {
    char *slot = (char *)s + f->offset;
    switch (f->kind) {
    case KIND_F64: *(double **)slot = p; break;
    case KIND_I32: *(int32_t **)slot = p; break;
    case KIND_U8: *(uint8_t **)slot = p; break;
    case KIND_I64: break;
    }
}

static double *scalar_slot(rcdSnapshot *s, const ScalarField *f) { return (double *)((char *)s + f->offset); }
static double scalar_get(const rcdSnapshot *s, const ScalarField *f) {
    return *(const double *)((const char *)s + f->offset);
}

/* ---------------------------------------------------------------- messages */

/* ----------------------------------------------------- allocation, builder */

void rcdSnapshot_Free(rcdSnapshot *s) {
    if (!s) return;
    for (size_t k = 0; k < COUNT_OF(disk_fields); k++) free(array_get(s, &disk_fields[k]));
    for (size_t k = 0; k < COUNT_OF(contact_fields); k++) free(array_get(s, &contact_fields[k]));
    memset(s, 0, sizeof *s);
}

/* Frees only the arrays, keeping meta and wall, for failure paths. */
static void free_arrays(rcdSnapshot *s) {
    for (size_t k = 0; k < COUNT_OF(disk_fields); k++) {
        free(array_get(s, &disk_fields[k]));
        array_set(s, &disk_fields[k], NULL);
    }
    for (size_t k = 0; k < COUNT_OF(contact_fields); k++) {
        free(array_get(s, &contact_fields[k]));
        array_set(s, &contact_fields[k], NULL);
    }
}

rcdStatus rcdSnapshot_Allocate(rcdSnapshot *s, int disk_count, int contact_count, bool with_displacement) {
    if (!s || disk_count < 0 || contact_count < 0) return RCD_ERR_INVALID_ARGUMENT;
    for (size_t k = 0; k < COUNT_OF(disk_fields); k++) array_set(s, &disk_fields[k], NULL);
    for (size_t k = 0; k < COUNT_OF(contact_fields); k++) array_set(s, &contact_fields[k], NULL);
    s->disk_count = disk_count;
    s->contact_count = contact_count;
    /* At least one element, so that a present optional array stays non-NULL
     * even with no disks. */
    for (size_t k = 0; k < COUNT_OF(disk_fields); k++) {
        const ArrayField *f = &disk_fields[k];
        if (f->optional && !with_displacement) continue;
        void *p = calloc((size_t)disk_count + 1, kind_size(f->kind));
        if (!p) goto out_of_memory;
        array_set(s, f, p);
    }
    for (size_t k = 0; k < COUNT_OF(contact_fields); k++) {
        const ArrayField *f = &contact_fields[k];
        void *p = calloc((size_t)contact_count + 1, kind_size(f->kind));
        if (!p) goto out_of_memory;
        array_set(s, f, p);
    }
    return RCD_OK;
out_of_memory:
    free_arrays(s);
    s->disk_count = 0;
    s->contact_count = 0;
    return RCD_ERR_OUT_OF_MEMORY;
}

rcdStatus rcdSnapshot_FromState(const rcdSnapshotMeta *meta, const rcdWallState *wall,
                                const rcdDiskState *disks, int disk_count,
                                const rcdContactData *contacts, int contact_count,
                                const double *displacement_x, rcdSnapshot *out) {
    if (!meta || !wall || !out || disk_count < 0 || contact_count < 0 ||
        (disk_count > 0 && !disks) || (contact_count > 0 && !contacts))
        return RCD_ERR_INVALID_ARGUMENT;
    rcdSnapshot s = {.meta = *meta, .wall = *wall};
    rcdStatus status = rcdSnapshot_Allocate(&s, disk_count, contact_count, displacement_x != NULL);
    if (status != RCD_OK) return status;
    for (int p = 0; p < disk_count; p++) {
        const rcdDiskState *d = &disks[p];
        s.x[p] = d->x;
        s.y[p] = d->y;
        s.angle[p] = d->angle;
        s.velocity_x[p] = d->velocity_x;
        s.velocity_y[p] = d->velocity_y;
        s.angular_velocity[p] = d->angular_velocity;
        s.radius[p] = d->radius;
        s.mass[p] = d->mass;
        s.inertia[p] = d->inertia;
        if (displacement_x) s.displacement_x[p] = displacement_x[p];
    }
    for (int c = 0; c < contact_count; c++) {
        const rcdContactData *k = &contacts[c];
        s.body_i[c] = k->body_i;
        s.body_j[c] = k->body_j;
        s.normal_x[c] = k->normal_x;
        s.normal_y[c] = k->normal_y;
        s.point_x[c] = k->point_x;
        s.point_y[c] = k->point_y;
        s.gap[c] = k->gap;
        s.normal_force[c] = k->normal_force;
        s.tangential_force[c] = k->tangential_force;
        s.rolling_torque[c] = k->rolling_torque;
        s.sliding[c] = k->sliding ? 1 : 0;
        s.rolling[c] = k->rolling ? 1 : 0;
    }
    *out = s;
    return RCD_OK;
}

static bool has_disk_arrays(const rcdSnapshot *s) {
    if (s->disk_count == 0) return true;
    for (size_t k = 0; k < COUNT_OF(disk_fields); k++)
        if (!disk_fields[k].optional && !array_get(s, &disk_fields[k])) return false;
    return true;
}

static bool has_contact_arrays(const rcdSnapshot *s) {
    if (s->contact_count == 0) return true;
    for (size_t k = 0; k < COUNT_OF(contact_fields); k++)
        if (!array_get(s, &contact_fields[k])) return false;
    return true;
}

rcdStatus rcdSnapshot_GetDisks(const rcdSnapshot *s, rcdDiskState *out) {
    if (!s || s->disk_count < 0 || (s->disk_count > 0 && !out) || !has_disk_arrays(s))
        return RCD_ERR_INVALID_ARGUMENT;
    for (int p = 0; p < s->disk_count; p++) {
        out[p] = (rcdDiskState){
            .x = s->x[p],
            .y = s->y[p],
            .angle = s->angle[p],
            .velocity_x = s->velocity_x[p],
            .velocity_y = s->velocity_y[p],
            .angular_velocity = s->angular_velocity[p],
            .radius = s->radius[p],
            .mass = s->mass[p],
            .inertia = s->inertia[p],
        };
    }
    return RCD_OK;
}

rcdStatus rcdSnapshot_GetContacts(const rcdSnapshot *s, rcdContactData *out) {
    if (!s || s->contact_count < 0 || (s->contact_count > 0 && !out) || !has_contact_arrays(s))
        return RCD_ERR_INVALID_ARGUMENT;
    for (int c = 0; c < s->contact_count; c++) {
        out[c] = (rcdContactData){
            .body_i = s->body_i[c],
            .body_j = s->body_j[c],
            .normal_x = s->normal_x[c],
            .normal_y = s->normal_y[c],
            .point_x = s->point_x[c],
            .point_y = s->point_y[c],
            .gap = s->gap[c],
            .normal_force = s->normal_force[c],
            .tangential_force = s->tangential_force[c],
            .rolling_torque = s->rolling_torque[c],
            .sliding = s->sliding[c] != 0,
            .rolling = s->rolling[c] != 0,
        };
    }
    return RCD_OK;
}

/* -------------------------------------------------------------- validation */

static bool is_wall_coefficient(const ScalarField *f) {
    return strcmp(f->name, "wall_mu_s") == 0 || strcmp(f->name, "wall_mu_r") == 0;
}

static bool is_coefficient(const ScalarField *f) {
    return strncmp(f->name, "mu_", 3) == 0 || is_wall_coefficient(f);
}

static rcdStatus validate(const rcdSnapshot *s, const rcdIoReport *r) {
    if (s->meta.step < 0) {
        rcdIo_Report(r, "step %lld is negative", (long long)s->meta.step);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    for (size_t k = 0; k < COUNT_OF(scalar_fields); k++) {
        const ScalarField *f = &scalar_fields[k];
        const double v = scalar_get(s, f);
        if (is_coefficient(f)) {
            const bool ok = is_wall_coefficient(f) ? (v >= 0.0 && !isnan(v)) : (isfinite(v) && v >= 0.0);
            if (!ok) {
                rcdIo_Report(r, "%s = %g is not a valid coefficient (>= 0%s)", f->name, v,
                       is_wall_coefficient(f) ? ", or inf" : ", finite");
                return RCD_ERR_INVALID_ARGUMENT;
            }
        } else if (!isfinite(v)) {
            rcdIo_Report(r, "%s = %g is not finite", f->name, v);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    if (!(s->meta.box_width > 0.0)) {
        rcdIo_Report(r, "box_width = %g is not positive", s->meta.box_width);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (s->disk_count < 0 || s->contact_count < 0) {
        rcdIo_Report(r, "negative disk or contact count");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!has_disk_arrays(s) || !has_contact_arrays(s)) {
        rcdIo_Report(r, "an array is missing (NULL)");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    const int n = s->disk_count;
    for (int p = 0; p < n; p++) {
        const double values[] = {s->x[p], s->y[p], s->angle[p], s->velocity_x[p], s->velocity_y[p],
                                 s->angular_velocity[p], s->radius[p], s->mass[p], s->inertia[p]};
        for (size_t k = 0; k < COUNT_OF(values); k++) {
            if (!isfinite(values[k])) {
                rcdIo_Report(r, "disk %d: %s = %g is not finite", p, disk_fields[k].name, values[k]);
                return RCD_ERR_INVALID_ARGUMENT;
            }
        }
        if (!(s->radius[p] > 0.0) || !(s->mass[p] > 0.0) || !(s->inertia[p] > 0.0)) {
            rcdIo_Report(r, "disk %d: radius, mass and inertia must be positive (%g, %g, %g)", p, s->radius[p],
                   s->mass[p], s->inertia[p]);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (s->displacement_x && !isfinite(s->displacement_x[p])) {
            rcdIo_Report(r, "disk %d: displacement_x = %g is not finite", p, s->displacement_x[p]);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    for (int c = 0; c < s->contact_count; c++) {
        const int32_t i = s->body_i[c], j = s->body_j[c];
        const bool bottom = i == RCD_BOTTOM_WALL, top = j == RCD_TOP_WALL;
        if (!bottom && (i < 0 || i >= n)) {
            rcdIo_Report(r, "contact %d: body_i = %d is neither a disk (0..%d) nor the bottom wall (%d)", c, (int)i,
                   n - 1, RCD_BOTTOM_WALL);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (!top && (j < 0 || j >= n)) {
            rcdIo_Report(r, "contact %d: body_j = %d is neither a disk (0..%d) nor the top wall (%d)", c, (int)j, n - 1,
                   RCD_TOP_WALL);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (bottom && top) {
            rcdIo_Report(r, "contact %d: joins the two walls", c);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (!bottom && !top && i == j) {
            rcdIo_Report(r, "contact %d: joins disk %d to itself", c, (int)i);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        const double values[] = {s->normal_x[c], s->normal_y[c], s->point_x[c], s->point_y[c], s->gap[c],
                                 s->normal_force[c], s->tangential_force[c], s->rolling_torque[c]};
        for (size_t k = 0; k < COUNT_OF(values); k++) {
            if (!isfinite(values[k])) {
                rcdIo_Report(r, "contact %d: %s = %g is not finite", c, contact_fields[k + 2].name, values[k]);
                return RCD_ERR_INVALID_ARGUMENT;
            }
        }
        const double nx = s->normal_x[c], ny = s->normal_y[c];
        if (fabs(nx * nx + ny * ny - 1.0) > NORMAL_TOLERANCE) {
            rcdIo_Report(r, "contact %d: normal (%g, %g) is not a unit vector", c, nx, ny);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if ((bottom || top) && (fabs(nx) > NORMAL_TOLERANCE || ny < 0.0)) {
            rcdIo_Report(r, "contact %d: wall contact normal (%g, %g) is not (0, 1)", c, nx, ny);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (s->sliding[c] > 1 || s->rolling[c] > 1) {
            rcdIo_Report(r, "contact %d: sliding/rolling flags (%u, %u) are not 0 or 1", c, (unsigned)s->sliding[c],
                   (unsigned)s->rolling[c]);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    return RCD_OK;
}

rcdStatus rcdSnapshot_Validate(const rcdSnapshot *s, char *message, size_t capacity) {
    const rcdIoReport r = {NULL, NULL, message, capacity};
    if (!s) {
        rcdIo_Report(&r, "no snapshot");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdStatus status = validate(s, &r);
    if (status == RCD_OK && message && capacity > 0) message[0] = '\0';
    return status;
}

/* ------------------------------------------------------------------ types */

static hid_t file_type(FieldKind kind) {
    switch (kind) {
    case KIND_F64: return H5T_IEEE_F64LE;
    case KIND_I64: return H5T_STD_I64LE;
    case KIND_I32: return H5T_STD_I32LE;
    case KIND_U8: return H5T_STD_U8LE;
    }
    return H5T_STD_U8LE;
}

static hid_t memory_type(FieldKind kind) {
    switch (kind) {
    case KIND_F64: return H5T_NATIVE_DOUBLE;
    case KIND_I64: return H5T_NATIVE_INT64;
    case KIND_I32: return H5T_NATIVE_INT32;
    case KIND_U8: return H5T_NATIVE_UINT8;
    }
    return H5T_NATIVE_UINT8;
}

/* Accepts the stored type only when the conversion to the memory type is
 * exact: IEEE binary64 in either byte order, or an integer of exactly the
 * expected width and sign. */
static bool type_matches(hid_t type, FieldKind kind) {
    if (kind == KIND_F64) return H5Tequal(type, H5T_IEEE_F64LE) > 0 || H5Tequal(type, H5T_IEEE_F64BE) > 0;
    if (H5Tget_class(type) != H5T_INTEGER) return false;
    const size_t size = kind_size(kind);
    if (H5Tget_size(type) != size || H5Tget_precision(type) != 8 * size || H5Tget_offset(type) != 0) return false;
    const H5T_sign_t sign = H5Tget_sign(type);
    return kind == KIND_U8 ? sign == H5T_SGN_NONE : sign == H5T_SGN_2;
}

/* ----------------------------------------------------------------- writer */

static bool write_attribute(const rcdIoReport *r, hid_t object, const char *name, FieldKind kind, const void *value) {
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t attribute = space < 0 ? -1 : H5Acreate2(object, name, file_type(kind), space, H5P_DEFAULT, H5P_DEFAULT);
    bool ok = attribute >= 0 && H5Awrite(attribute, memory_type(kind), value) >= 0;
    if (attribute >= 0 && H5Aclose(attribute) < 0) ok = false;
    if (space >= 0) H5Sclose(space);
    if (!ok) {
        char what[128];
        snprintf(what, sizeof what, "cannot write attribute '%s'", name);
        rcdIo_ReportHdf5(r, what);
    }
    return ok;
}

/* A fixed-length, NUL-terminated string attribute. */
static bool write_text_attribute(const rcdIoReport *r, hid_t object, const char *name, const char *text) {
    hid_t type = H5Tcopy(H5T_C_S1);
    bool ok = type >= 0 && H5Tset_size(type, strlen(text) + 1) >= 0 && H5Tset_strpad(type, H5T_STR_NULLTERM) >= 0;
    hid_t space = ok ? H5Screate(H5S_SCALAR) : -1;
    hid_t attribute = space < 0 ? -1 : H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    ok = attribute >= 0 && H5Awrite(attribute, type, text) >= 0;
    if (attribute >= 0 && H5Aclose(attribute) < 0) ok = false;
    if (space >= 0) H5Sclose(space);
    if (type >= 0) H5Tclose(type);
    if (!ok) {
        char what[128];
        snprintf(what, sizeof what, "cannot write attribute '%s'", name);
        rcdIo_ReportHdf5(r, what);
    }
    return ok;
}

static bool write_format(const rcdIoReport *r, hid_t object) { return write_text_attribute(r, object, "format", FORMAT_NAME); }

/* The file's "units" attribute: "name: unit" for each scalar attribute,
 * separated by "; ". */
static bool write_scalar_units(const rcdIoReport *r, hid_t file) {
    char text[2048];
    size_t used = 0;
    text[0] = '\0';
    for (size_t k = 0; k < COUNT_OF(scalar_fields) && used < sizeof text; k++)
        used += (size_t)snprintf(text + used, sizeof text - used, "%s%s: %s", k ? "; " : "", scalar_fields[k].name,
                                 scalar_fields[k].units);
    return write_text_attribute(r, file, "units", text);
}

static bool write_array(const rcdIoReport *r, hid_t group, const char *group_name, const ArrayField *f, size_t count,
                        const void *data) {
    const hsize_t dims[1] = {(hsize_t)count};
    hid_t space = H5Screate_simple(1, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    bool ok = space >= 0 && dcpl >= 0;
    /* An empty dataset has no chunk to checksum; contiguous is the only
     * layout HDF5 allows for a zero-sized fixed extent. */
    if (ok && count > 0) {
        /* Equal chunks, so that the last one is not mostly padding. */
        const size_t chunk_count = (count + CHUNK_ELEMENTS - 1) / CHUNK_ELEMENTS;
        const hsize_t chunk[1] = {(hsize_t)((count + chunk_count - 1) / chunk_count)};
        ok = H5Pset_chunk(dcpl, 1, chunk) >= 0 && H5Pset_fletcher32(dcpl) >= 0 &&
             H5Pset_fill_time(dcpl, H5D_FILL_TIME_NEVER) >= 0;
    }
    hid_t dataset = ok ? H5Dcreate2(group, f->name, file_type(f->kind), space, H5P_DEFAULT, dcpl, H5P_DEFAULT) : -1;
    ok = dataset >= 0;
    if (ok && count > 0) ok = H5Dwrite(dataset, memory_type(f->kind), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
    if (ok) ok = write_text_attribute(r, dataset, "units", f->units);
    if (dataset >= 0 && H5Dclose(dataset) < 0) ok = false;
    if (dcpl >= 0) H5Pclose(dcpl);
    if (space >= 0) H5Sclose(space);
    if (!ok) {
        char what[160];
        snprintf(what, sizeof what, "cannot write dataset '/%s/%s'", group_name, f->name);
        rcdIo_ReportHdf5(r, what);
    }
    return ok;
}

static bool write_group(const rcdIoReport *r, hid_t file, const char *name, const ArrayField *fields, size_t field_count,
                        size_t count, const rcdSnapshot *s) {
    /* Compact link storage keeps every link inside the checksummed object
     * header (dense storage would add heaps of its own). */
    hid_t gcpl = H5Pcreate(H5P_GROUP_CREATE);
    bool ok = gcpl >= 0 && H5Pset_link_phase_change(gcpl, 64, 32) >= 0;
    hid_t group = ok ? H5Gcreate2(file, name, H5P_DEFAULT, gcpl, H5P_DEFAULT) : -1;
    if (gcpl >= 0) H5Pclose(gcpl);
    if (group < 0) {
        char what[96];
        snprintf(what, sizeof what, "cannot create group '/%s'", name);
        rcdIo_ReportHdf5(r, what);
        return false;
    }
    ok = true;
    for (size_t k = 0; k < field_count && ok; k++) {
        const void *data = array_get(s, &fields[k]);
        if (fields[k].optional && !data) continue;
        ok = write_array(r, group, name, &fields[k], count, data);
    }
    if (H5Gclose(group) < 0 && ok) {
        rcdIo_ReportHdf5(r, "cannot close group");
        ok = false;
    }
    return ok;
}

static bool write_content(const rcdIoReport *r, hid_t file, const rcdSnapshot *s) {
    const int32_t version = RCD_SNAPSHOT_VERSION;
    const int64_t disk_count = s->disk_count, contact_count = s->contact_count;
    if (!write_format(r, file) || !write_attribute(r, file, "version", KIND_I32, &version) ||
        !write_attribute(r, file, "step", KIND_I64, &s->meta.step) ||
        !write_attribute(r, file, "disk_count", KIND_I64, &disk_count) ||
        !write_attribute(r, file, "contact_count", KIND_I64, &contact_count))
        return false;
    for (size_t k = 0; k < COUNT_OF(scalar_fields); k++) {
        const double value = scalar_get(s, &scalar_fields[k]);
        if (!write_attribute(r, file, scalar_fields[k].name, KIND_F64, &value)) return false;
    }
    if (!write_scalar_units(r, file)) return false;
    return write_group(r, file, "disks", disk_fields, COUNT_OF(disk_fields), (size_t)s->disk_count, s) &&
           write_group(r, file, "contacts", contact_fields, COUNT_OF(contact_fields), (size_t)s->contact_count, s);
}

static rcdStatus write_snapshot(const char *path, const rcdSnapshot *s, const rcdIoReport *r) {
    if (validate(s, r) != RCD_OK) return RCD_ERR_INVALID_ARGUMENT;
    /* Compact attribute and link storage keep the root's attributes and
     * links in its checksummed object header. */
    hid_t fcpl = H5Pcreate(H5P_FILE_CREATE);
    if (fcpl < 0 || H5Pset_attr_phase_change(fcpl, 64, 32) < 0 || H5Pset_link_phase_change(fcpl, 64, 32) < 0) {
        rcdIo_ReportHdf5(r, "cannot set up HDF5 file properties");
        if (fcpl >= 0) H5Pclose(fcpl);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdAtomicFile atomic;
    const hid_t file = rcdIo_CreateFile(r, path, fcpl, &atomic);
    H5Pclose(fcpl);
    if (file < 0) return RCD_ERR_IO;
    if (!write_content(r, file, s)) {
        rcdIo_AbandonFile(file, &atomic);
        return RCD_ERR_IO;
    }
    return rcdIo_PublishFile(r, file, &atomic) ? RCD_OK : RCD_ERR_IO;
}

rcdStatus rcdSnapshot_Write(const char *path, const rcdSnapshot *s, char *message, size_t capacity) {
    const rcdIoReport r = {path, "cannot write snapshot", message, capacity};
    if (!path || !path[0] || !s) {
        const rcdIoReport bare = {NULL, "cannot write snapshot", message, capacity};
        rcdIo_Report(&bare, !s ? "no snapshot given" : "no file name given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdIo_Hdf5Silence();
    rcdStatus status = write_snapshot(path, s, &r);
    H5Eclear2(H5E_DEFAULT);
    if (status == RCD_OK && message && capacity > 0) message[0] = '\0';
    return status;
}

/* ----------------------------------------------------------------- reader */

static bool check_scalar_space(const rcdIoReport *r, hid_t attribute, const char *name) {
    hid_t space = H5Aget_space(attribute);
    const bool ok = space >= 0 && H5Sget_simple_extent_type(space) == H5S_SCALAR;
    if (space >= 0) H5Sclose(space);
    if (!ok) rcdIo_Report(r, "attribute '%s' is not a scalar", name);
    return ok;
}

/* Opens attribute name of object; false (reported) when it is missing. */
static hid_t open_attribute(const rcdIoReport *r, hid_t object, const char *name) {
    const htri_t exists = H5Aexists(object, name);
    if (exists < 0) {
        char what[96];
        snprintf(what, sizeof what, "cannot look up attribute '%s'", name);
        rcdIo_ReportHdf5(r, what);
        return -1;
    }
    if (exists == 0) {
        rcdIo_Report(r, "missing attribute '%s'", name);
        return -1;
    }
    hid_t attribute = H5Aopen(object, name, H5P_DEFAULT);
    if (attribute < 0) {
        char what[96];
        snprintf(what, sizeof what, "cannot open attribute '%s'", name);
        rcdIo_ReportHdf5(r, what);
    }
    return attribute;
}

static bool read_attribute(const rcdIoReport *r, hid_t object, const char *name, FieldKind kind, void *value) {
    hid_t attribute = open_attribute(r, object, name);
    if (attribute < 0) return false;
    bool ok = check_scalar_space(r, attribute, name);
    if (ok) {
        hid_t type = H5Aget_type(attribute);
        ok = type >= 0 && type_matches(type, kind);
        if (type >= 0) H5Tclose(type);
        if (!ok) rcdIo_Report(r, "attribute '%s' is not of type %s", name, kind_name(kind));
    }
    if (ok && H5Aread(attribute, memory_type(kind), value) < 0) {
        char what[96];
        snprintf(what, sizeof what, "cannot read attribute '%s'", name);
        rcdIo_ReportHdf5(r, what);
        ok = false;
    }
    H5Aclose(attribute);
    return ok;
}

/* Reads the string attribute 'format', fixed-length or variable-length,
 * and compares it with FORMAT_NAME. */
static bool check_format(const rcdIoReport *r, hid_t file) {
    hid_t attribute = open_attribute(r, file, "format");
    if (attribute < 0) return false;
    bool ok = check_scalar_space(r, attribute, "format");
    hid_t type = ok ? H5Aget_type(attribute) : -1;
    if (ok && (type < 0 || H5Tget_class(type) != H5T_STRING)) {
        rcdIo_Report(r, "attribute 'format' is not a string");
        ok = false;
    }
    char text[64] = "";
    if (ok) {
        const htri_t variable = H5Tis_variable_str(type);
        if (variable > 0) {
            hid_t memory = H5Tcopy(H5T_C_S1);
            char *value = NULL;
            ok = memory >= 0 && H5Tset_size(memory, H5T_VARIABLE) >= 0 && H5Aread(attribute, memory, &value) >= 0;
            if (ok && value) snprintf(text, sizeof text, "%s", value);
            if (value) H5free_memory(value);
            if (memory >= 0) H5Tclose(memory);
        } else if (variable == 0) {
            const size_t size = H5Tget_size(type);
            char buffer[sizeof text];
            if (size == 0 || size >= sizeof buffer) {
                snprintf(text, sizeof text, "(a %zu-byte string)", size);
            } else {
                /* Read in the stored type itself: the bytes come as stored,
                 * then NUL and space padding are trimmed here. */
                memset(buffer, 0, sizeof buffer);
                ok = H5Aread(attribute, type, buffer) >= 0;
                size_t length = strnlen(buffer, size);
                while (length > 0 && buffer[length - 1] == ' ') length--;
                buffer[length] = '\0';
                snprintf(text, sizeof text, "%s", buffer);
            }
        } else {
            ok = false;
        }
        if (!ok) rcdIo_ReportHdf5(r, "cannot read attribute 'format'");
    }
    if (type >= 0) H5Tclose(type);
    H5Aclose(attribute);
    if (ok && strcmp(text, FORMAT_NAME) != 0) {
        for (char *p = text; *p; p++)
            if ((unsigned char)*p < 0x20 || (unsigned char)*p > 0x7e) *p = '?';
        rcdIo_Report(r, "format is '%s', not '" FORMAT_NAME "'", text);
        ok = false;
    }
    return ok;
}

/* Only hard links are followed: a soft link could loop or dangle, and an
 * external one would make the reader open some other file. */
static bool is_hard_link(hid_t location, const char *name) {
    H5L_info_t info;
    if (H5Lget_info(location, name, &info, H5P_DEFAULT) < 0) {
        H5Eclear2(H5E_DEFAULT);
        return false;
    }
    return info.type == H5L_TYPE_HARD;
}

static rcdStatus read_array(const rcdIoReport *r, hid_t group, const char *group_name, const ArrayField *f,
                            int64_t count, rcdSnapshot *s) {
    const htri_t exists = H5Lexists(group, f->name, H5P_DEFAULT);
    if (exists < 0) {
        char what[128];
        snprintf(what, sizeof what, "cannot look up dataset '/%s/%s'", group_name, f->name);
        rcdIo_ReportHdf5(r, what);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (exists == 0) {
        if (f->optional) return RCD_OK;
        rcdIo_Report(r, "missing dataset '/%s/%s'", group_name, f->name);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!is_hard_link(group, f->name)) {
        rcdIo_Report(r, "'/%s/%s' is a soft or external link, not a dataset of this file", group_name, f->name);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    hid_t dataset = H5Dopen2(group, f->name, H5P_DEFAULT);
    if (dataset < 0) {
        char what[128];
        snprintf(what, sizeof what, "cannot open dataset '/%s/%s'", group_name, f->name);
        rcdIo_ReportHdf5(r, what);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    bool ok = true;
    hid_t type = H5Dget_type(dataset);
    if (type < 0 || !type_matches(type, f->kind)) {
        rcdIo_Report(r, "dataset '/%s/%s' is not of type %s", group_name, f->name, kind_name(f->kind));
        ok = false;
    }
    if (type >= 0) H5Tclose(type);
    hid_t space = ok ? H5Dget_space(dataset) : -1;
    if (ok) {
        hsize_t dims[1] = {0};
        if (space < 0 || H5Sget_simple_extent_type(space) != H5S_SIMPLE || H5Sget_simple_extent_ndims(space) != 1) {
            rcdIo_Report(r, "dataset '/%s/%s' is not one-dimensional", group_name, f->name);
            ok = false;
        } else if (H5Sget_simple_extent_dims(space, dims, NULL) != 1 || dims[0] != (hsize_t)count) {
            rcdIo_Report(r, "dataset '/%s/%s' has %llu elements, expected %lld (%s_count)", group_name, f->name,
                   (unsigned long long)dims[0], (long long)count, strcmp(group_name, "disks") == 0 ? "disk" : "contact");
            ok = false;
        }
    }
    if (space >= 0) H5Sclose(space);
    /* An unallocated dataset would read back as fill values: data that
     * was never written is missing, not zero. */
    if (ok && count > 0 && H5Dget_storage_size(dataset) == 0) {
        rcdIo_Report(r, "dataset '/%s/%s' has no stored data", group_name, f->name);
        ok = false;
    }
    void *data = NULL;
    if (ok) {
        data = calloc((size_t)count + 1, kind_size(f->kind));
        if (!data) {
            rcdIo_Report(r, "out of memory for dataset '/%s/%s'", group_name, f->name);
            H5Dclose(dataset);
            return RCD_ERR_OUT_OF_MEMORY;
        }
    }
    if (ok && count > 0 && H5Dread(dataset, memory_type(f->kind), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
        char what[160];
        snprintf(what, sizeof what, "cannot read dataset '/%s/%s' (corrupt or truncated)", group_name, f->name);
        rcdIo_ReportHdf5(r, what);
        ok = false;
    }
    H5Dclose(dataset);
    if (!ok) {
        free(data);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    array_set(s, f, data);
    return RCD_OK;
}

static rcdStatus read_group(const rcdIoReport *r, hid_t file, const char *name, const ArrayField *fields,
                            size_t field_count, int64_t count, rcdSnapshot *s) {
    const htri_t exists = H5Lexists(file, name, H5P_DEFAULT);
    if (exists <= 0) {
        if (exists < 0) {
            char what[96];
            snprintf(what, sizeof what, "cannot look up group '/%s'", name);
            rcdIo_ReportHdf5(r, what);
        } else {
            rcdIo_Report(r, "missing group '/%s'", name);
        }
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!is_hard_link(file, name)) {
        rcdIo_Report(r, "'/%s' is a soft or external link, not a group of this file", name);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    hid_t group = H5Gopen2(file, name, H5P_DEFAULT);
    if (group < 0) {
        char what[96];
        snprintf(what, sizeof what, "cannot open group '/%s'", name);
        rcdIo_ReportHdf5(r, what);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdStatus status = RCD_OK;
    for (size_t k = 0; k < field_count && status == RCD_OK; k++)
        status = read_array(r, group, name, &fields[k], count, s);
    H5Gclose(group);
    return status;
}

static rcdStatus read_content(const rcdIoReport *r, hid_t file, rcdSnapshot *s) {
    int32_t version = 0;
    int64_t disk_count = 0, contact_count = 0;
    if (!check_format(r, file) || !read_attribute(r, file, "version", KIND_I32, &version))
        return RCD_ERR_INVALID_ARGUMENT;
    if (version != RCD_SNAPSHOT_VERSION) {
        rcdIo_Report(r, "unsupported snapshot version %d (this build reads version %d)", (int)version,
               RCD_SNAPSHOT_VERSION);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!read_attribute(r, file, "step", KIND_I64, &s->meta.step) ||
        !read_attribute(r, file, "disk_count", KIND_I64, &disk_count) ||
        !read_attribute(r, file, "contact_count", KIND_I64, &contact_count))
        return RCD_ERR_INVALID_ARGUMENT;
    if (disk_count < 0 || disk_count > INT_MAX || contact_count < 0 || contact_count > INT_MAX) {
        rcdIo_Report(r, "disk_count %lld or contact_count %lld is out of range", (long long)disk_count,
               (long long)contact_count);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    for (size_t k = 0; k < COUNT_OF(scalar_fields); k++)
        if (!read_attribute(r, file, scalar_fields[k].name, KIND_F64, scalar_slot(s, &scalar_fields[k])))
            return RCD_ERR_INVALID_ARGUMENT;
    s->disk_count = (int)disk_count;
    s->contact_count = (int)contact_count;
    rcdStatus status = read_group(r, file, "disks", disk_fields, COUNT_OF(disk_fields), disk_count, s);
    if (status == RCD_OK)
        status = read_group(r, file, "contacts", contact_fields, COUNT_OF(contact_fields), contact_count, s);
    return status == RCD_OK ? validate(s, r) : status;
}

static rcdStatus read_snapshot(const char *path, rcdSnapshot *s, const rcdIoReport *r) {
    hid_t file = rcdIo_OpenFile(r, path);
    if (file < 0) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = read_content(r, file, s);
    if (H5Fclose(file) < 0 && status == RCD_OK) {
        rcdIo_ReportHdf5(r, "cannot close HDF5 file");
        status = RCD_ERR_INVALID_ARGUMENT;
    }
    return status;
}

rcdStatus rcdSnapshot_Read(const char *path, rcdSnapshot *out, char *message, size_t capacity) {
    if (!path || !path[0] || !out) {
        const rcdIoReport bare = {NULL, "cannot read snapshot", message, capacity};
        rcdIo_Report(&bare, !out ? "no output snapshot given" : "no file name given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    const rcdIoReport r = {path, NULL, message, capacity};
    rcdSnapshot s;
    memset(&s, 0, sizeof s);
    memset(out, 0, sizeof *out);
    rcdIo_Hdf5Silence();
    rcdStatus status = read_snapshot(path, &s, &r);
    H5Eclear2(H5E_DEFAULT);
    if (status != RCD_OK) {
        rcdSnapshot_Free(&s);
        return status;
    }
    if (message && capacity > 0) message[0] = '\0';
    *out = s;
    return RCD_OK;
}
