/* VTK XML PolyData and ParaView collections: see include/rollcd/vtk.h. */
#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "io/atomic_file.h"
#include "io/message.h"
#include "rollcd/vtk.h"

/* Value of analysis.h's RCD_CLASS_NO_FORCE, accepted as an input class. */
#define ANALYSIS_CLASS_NO_FORCE 4

/* Values per line of a DataArray: short lines keep the files diffable. */
#define VALUES_PER_LINE 6

/* ---------------------------------------------------------------- messages */

typedef struct Report {
    const char *path;
    char *message;
    size_t capacity;
} Report;

static void report(const Report *r, const char *format, ...) {
    va_list args;
    va_start(args, format);
    rcdMessage_Format(r->message, r->capacity, r->path, NULL, format, args);
    va_end(args);
}

static void clear_message(const Report *r) {
    if (r->message && r->capacity > 0) r->message[0] = '\0';
}

/* ------------------------------------------------------ atomic text files */

/* A text file written atomically (io/atomic_file.h), in the C locale. */
typedef struct TextFile {
    rcdAtomicFile atomic;
    FILE *file;
    locale_t c_locale; /* numbers must not follow the user's LC_NUMERIC */
    locale_t previous;
} TextFile;

static rcdStatus text_open(TextFile *t, const char *path, const Report *r) {
    memset(t, 0, sizeof *t);
    const int error = rcdAtomicFile_Open(&t->atomic, path);
    if (error != 0) {
        report(r, "cannot write: cannot create a temporary file beside it: %s", strerror(error));
        return error == ENOMEM ? RCD_ERR_OUT_OF_MEMORY : RCD_ERR_IO;
    }
    t->file = t->atomic.stream;
    /* uselocale is per thread: other threads keep their locale. */
    t->c_locale = newlocale(LC_NUMERIC_MASK, "C", (locale_t)0);
    if (t->c_locale != (locale_t)0) t->previous = uselocale(t->c_locale);
    return RCD_OK;
}

static void text_release_locale(TextFile *t) {
    if (t->c_locale != (locale_t)0) {
        uselocale(t->previous);
        freelocale(t->c_locale);
        t->c_locale = (locale_t)0;
    }
}

static rcdStatus text_commit(TextFile *t, const Report *r) {
    text_release_locale(t);
    t->file = NULL;
    const int error = rcdAtomicFile_Commit(&t->atomic);
    if (error != 0) report(r, "cannot write: %s", strerror(error));
    return error == 0 ? RCD_OK : RCD_ERR_IO;
}

/* -------------------------------------------------------------- DataArray */

typedef struct ArrayWriter {
    FILE *file;
    size_t written;
} ArrayWriter;

static ArrayWriter begin_array(FILE *file, const char *type, const char *name, int components) {
    fprintf(file, "        <DataArray type=\"%s\" Name=\"%s\" NumberOfComponents=\"%d\" format=\"ascii\">\n", type,
            name, components);
    return (ArrayWriter){file, 0};
}

static void separate(ArrayWriter *w) {
    if (w->written == 0) fputs("          ", w->file);
    else if (w->written % VALUES_PER_LINE == 0) fputs("\n          ", w->file);
    else fputc(' ', w->file);
    w->written++;
}

static void put_double(ArrayWriter *w, double value) {
    separate(w);
    fprintf(w->file, "%.17g", value);
}

static void put_integer(ArrayWriter *w, long long value) {
    separate(w);
    fprintf(w->file, "%lld", value);
}

static void end_array(ArrayWriter *w) {
    if (w->written > 0) fputc('\n', w->file);
    fputs("        </DataArray>\n", w->file);
}

static void write_header(FILE *f) {
    fputs("<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
          "  <PolyData>\n",
          f);
}

static void write_footer(FILE *f) {
    fputs("    </Piece>\n"
          "  </PolyData>\n"
          "</VTKFile>\n",
          f);
}

/* Cells whose k-th one holds points k*size .. k*size + size - 1. */
static void write_cells(FILE *f, const char *section, size_t cell_count, int size) {
    fprintf(f, "      <%s>\n", section);
    ArrayWriter w = begin_array(f, "Int64", "connectivity", 1);
    for (size_t k = 0; k < cell_count * (size_t)size; k++) put_integer(&w, (long long)k);
    end_array(&w);
    w = begin_array(f, "Int64", "offsets", 1);
    for (size_t k = 1; k <= cell_count; k++) put_integer(&w, (long long)(k * (size_t)size));
    end_array(&w);
    fprintf(f, "      </%s>\n", section);
}

/* -------------------------------------------------------------- particles */

static rcdStatus check_disks(const Report *r, const rcdDiskState *disks, int count) {
    if (count < 0 || (count > 0 && !disks)) {
        report(r, "cannot write: %s", count < 0 ? "negative disk count" : "no disk array given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    for (int p = 0; p < count; p++) {
        const rcdDiskState *d = &disks[p];
        if (!(isfinite(d->x) && isfinite(d->y) && isfinite(d->angle) && isfinite(d->velocity_x) &&
              isfinite(d->velocity_y) && isfinite(d->angular_velocity) && isfinite(d->radius))) {
            report(r, "cannot write: disk %d has a non-finite position, velocity, angle or radius", p);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    return RCD_OK;
}

rcdStatus rcdVtk_WriteParticles(const char *path, const rcdDiskState *disks, int disk_count,
                                const bool *load_carrying, const double *displacement_x, char *message,
                                size_t capacity) {
    const Report r = {path, message, capacity};
    if (!path || !path[0]) {
        const Report bare = {NULL, message, capacity};
        report(&bare, "cannot write particles: no file name given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdStatus status = check_disks(&r, disks, disk_count);
    if (status != RCD_OK) return status;
    for (int p = 0; displacement_x && p < disk_count; p++) {
        if (!isfinite(displacement_x[p])) {
            report(&r, "cannot write: disk %d has a non-finite displacement_x", p);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }

    TextFile t;
    status = text_open(&t, path, &r);
    if (status != RCD_OK) return status;
    FILE *f = t.file;
    const size_t n = (size_t)disk_count;
    write_header(f);
    fprintf(f,
            "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"%zu\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
            "NumberOfPolys=\"0\">\n",
            n, n);
    fputs("      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n", f);
    ArrayWriter w = begin_array(f, "Float64", "radius", 1);
    for (size_t p = 0; p < n; p++) put_double(&w, disks[p].radius);
    end_array(&w);
    w = begin_array(f, "Float64", "velocity", 3);
    for (size_t p = 0; p < n; p++) {
        put_double(&w, disks[p].velocity_x);
        put_double(&w, disks[p].velocity_y);
        put_double(&w, 0.0);
    }
    end_array(&w);
    w = begin_array(f, "Float64", "angle", 1);
    for (size_t p = 0; p < n; p++) put_double(&w, disks[p].angle);
    end_array(&w);
    w = begin_array(f, "Float64", "angular_velocity", 1);
    for (size_t p = 0; p < n; p++) put_double(&w, disks[p].angular_velocity);
    end_array(&w);
    if (load_carrying) {
        w = begin_array(f, "UInt8", "load_carrying", 1);
        for (size_t p = 0; p < n; p++) put_integer(&w, load_carrying[p] ? 1 : 0);
        end_array(&w);
    }
    if (displacement_x) {
        w = begin_array(f, "Float64", "displacement_x", 1);
        for (size_t p = 0; p < n; p++) put_double(&w, displacement_x[p]);
        end_array(&w);
    }
    fputs("      </PointData>\n      <Points>\n", f);
    w = begin_array(f, "Float64", "Points", 3);
    for (size_t p = 0; p < n; p++) {
        put_double(&w, disks[p].x);
        put_double(&w, disks[p].y);
        put_double(&w, 0.0);
    }
    end_array(&w);
    fputs("      </Points>\n", f);
    write_cells(f, "Verts", n, 1);
    write_footer(f);
    status = text_commit(&t, &r);
    if (status == RCD_OK) clear_message(&r);
    return status;
}

/* --------------------------------------------------------------- contacts */

static double minimum_image(double dx, double box_width) { return dx - box_width * nearbyint(dx / box_width); }

static int engine_class(const rcdContactData *c) {
    if (!(c->normal_force > 0.0)) return RCD_VTK_CLASS_NO_FORCE;
    if (c->sliding) return c->rolling ? RCD_VTK_CLASS_S_R : RCD_VTK_CLASS_S_NR;
    return c->rolling ? RCD_VTK_CLASS_NS_R : RCD_VTK_CLASS_NS_NR;
}

/* The disk a contact's line starts from: body_i, or body_j for the bottom
 * wall (which is always body_i). */
static int anchor_disk(const rcdContactData *c) { return c->body_i == RCD_BOTTOM_WALL ? c->body_j : c->body_i; }

static rcdStatus check_contacts(const Report *r, int disk_count, const rcdContactData *contacts, int count,
                                double box_width, const int *classes) {
    if (count < 0 || (count > 0 && !contacts)) {
        report(r, "cannot write: %s", count < 0 ? "negative contact count" : "no contact array given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (!(isfinite(box_width) && box_width > 0.0)) {
        report(r, "cannot write: box width %g is not positive and finite", box_width);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    for (int k = 0; k < count; k++) {
        const rcdContactData *c = &contacts[k];
        const bool bottom = c->body_i == RCD_BOTTOM_WALL, top = c->body_j == RCD_TOP_WALL;
        const bool i_ok = bottom || (c->body_i >= 0 && c->body_i < disk_count);
        const bool j_ok = top || (c->body_j >= 0 && c->body_j < disk_count);
        if (!i_ok || !j_ok || (bottom && top) || (!bottom && !top && c->body_i == c->body_j)) {
            report(r, "cannot write: contact %d joins invalid bodies (%d, %d) for %d disks", k, c->body_i,
                   c->body_j, disk_count);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (!(isfinite(c->normal_force) && isfinite(c->tangential_force) && isfinite(c->rolling_torque)) ||
            ((bottom || top) && !(isfinite(c->point_x) && isfinite(c->point_y)))) {
            report(r, "cannot write: contact %d has a non-finite force, torque or point", k);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        if (classes && !(classes[k] >= -1 && classes[k] <= ANALYSIS_CLASS_NO_FORCE)) {
            report(r, "cannot write: contact %d has class %d, not -1..3 (or 4 = no force)", k, classes[k]);
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    return RCD_OK;
}

rcdStatus rcdVtk_WriteContacts(const char *path, const rcdDiskState *disks, int disk_count,
                               const rcdContactData *contacts, int contact_count, double box_width,
                               const int *classes, char *message, size_t capacity) {
    const Report r = {path, message, capacity};
    if (!path || !path[0]) {
        const Report bare = {NULL, message, capacity};
        report(&bare, "cannot write contacts: no file name given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdStatus status = check_disks(&r, disks, disk_count);
    if (status == RCD_OK) status = check_contacts(&r, disk_count, contacts, contact_count, box_width, classes);
    if (status != RCD_OK) return status;

    TextFile t;
    status = text_open(&t, path, &r);
    if (status != RCD_OK) return status;
    FILE *f = t.file;
    const size_t m = (size_t)contact_count;
    write_header(f);
    fprintf(f,
            "    <Piece NumberOfPoints=\"%zu\" NumberOfVerts=\"0\" NumberOfLines=\"%zu\" NumberOfStrips=\"0\" "
            "NumberOfPolys=\"0\">\n",
            2 * m, m);
    fputs("      <CellData Scalars=\"normal_force\">\n", f);
    ArrayWriter w = begin_array(f, "Float64", "normal_force", 1);
    for (size_t k = 0; k < m; k++) put_double(&w, contacts[k].normal_force);
    end_array(&w);
    w = begin_array(f, "Float64", "tangential_force", 1);
    for (size_t k = 0; k < m; k++) put_double(&w, contacts[k].tangential_force);
    end_array(&w);
    w = begin_array(f, "Float64", "rolling_torque", 1);
    for (size_t k = 0; k < m; k++) put_double(&w, contacts[k].rolling_torque);
    end_array(&w);
    w = begin_array(f, "Int32", "class", 1);
    for (size_t k = 0; k < m; k++) {
        int value = classes ? classes[k] : engine_class(&contacts[k]);
        if (value == ANALYSIS_CLASS_NO_FORCE) value = RCD_VTK_CLASS_NO_FORCE;
        put_integer(&w, value);
    }
    end_array(&w);
    w = begin_array(f, "Int32", "body_i", 1);
    for (size_t k = 0; k < m; k++) put_integer(&w, contacts[k].body_i);
    end_array(&w);
    w = begin_array(f, "Int32", "body_j", 1);
    for (size_t k = 0; k < m; k++) put_integer(&w, contacts[k].body_j);
    end_array(&w);
    fputs("      </CellData>\n      <Points>\n", f);
    w = begin_array(f, "Float64", "Points", 3);
    for (size_t k = 0; k < m; k++) {
        const rcdContactData *c = &contacts[k];
        const rcdDiskState *a = &disks[anchor_disk(c)];
        double end_x, end_y;
        if (c->body_i >= 0 && c->body_j >= 0) {
            const rcdDiskState *b = &disks[c->body_j];
            end_x = a->x + minimum_image(b->x - a->x, box_width);
            end_y = b->y;
        } else {
            end_x = a->x + minimum_image(c->point_x - a->x, box_width);
            end_y = c->point_y;
        }
        put_double(&w, a->x);
        put_double(&w, a->y);
        put_double(&w, 0.0);
        put_double(&w, end_x);
        put_double(&w, end_y);
        put_double(&w, 0.0);
    }
    end_array(&w);
    fputs("      </Points>\n", f);
    write_cells(f, "Lines", m, 2);
    write_footer(f);
    status = text_commit(&t, &r);
    if (status == RCD_OK) clear_message(&r);
    return status;
}

/* -------------------------------------------------------------------- pvd */

static void put_escaped(FILE *f, const char *text) {
    for (const char *p = text; *p; p++) {
        switch (*p) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&apos;", f); break;
        default: fputc(*p, f); break;
        }
    }
}

rcdStatus rcdPvd_Write(const char *path, const rcdPvdEntry *entries, int count, char *message, size_t capacity) {
    const Report r = {path, message, capacity};
    if (!path || !path[0]) {
        const Report bare = {NULL, message, capacity};
        report(&bare, "cannot write collection: no file name given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if (count < 0 || (count > 0 && !entries)) {
        report(&r, "cannot write: %s", count < 0 ? "negative entry count" : "no entries given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    for (int k = 0; k < count; k++) {
        const rcdPvdEntry *e = &entries[k];
        if (!isfinite(e->time) || !e->file || !e->file[0]) {
            report(&r, "cannot write: entry %d has a non-finite time or no file name", k);
            return RCD_ERR_INVALID_ARGUMENT;
        }
        /* XML 1.0 cannot carry these characters even escaped. */
        for (const unsigned char *p = (const unsigned char *)e->file; *p; p++) {
            if (*p < 0x20 || *p == 0x7f) {
                report(&r, "cannot write: entry %d's file name holds a control character", k);
                return RCD_ERR_INVALID_ARGUMENT;
            }
        }
    }
    TextFile t;
    rcdStatus status = text_open(&t, path, &r);
    if (status != RCD_OK) return status;
    FILE *f = t.file;
    fputs("<?xml version=\"1.0\"?>\n"
          "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
          "  <Collection>\n",
          f);
    for (int k = 0; k < count; k++) {
        fprintf(f, "    <DataSet timestep=\"%.17g\" group=\"\" part=\"0\" file=\"", entries[k].time);
        put_escaped(f, entries[k].file);
        fputs("\"/>\n", f);
    }
    fputs("  </Collection>\n"
          "</VTKFile>\n",
          f);
    status = text_commit(&t, &r);
    if (status == RCD_OK) clear_message(&r);
    return status;
}
