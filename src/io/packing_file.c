/* Packings of the user's own, from a snapshot or a text file. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/message.h"
#include "rollcd/snapshot.h"

enum { PACKING_DISK_LIMIT = 100000000 };

void rcdPackingFile_Free(rcdPackingFile *file) {
    if (!file) return;
    free(file->x);
    free(file->y);
    free(file->radius);
    *file = (rcdPackingFile){0};
}

static rcdStatus from_snapshot(const char *path, rcdPackingFile *out, char *message, size_t capacity) {
    rcdSnapshot snapshot = {0};
    rcdStatus status = rcdSnapshot_Read(path, &snapshot, message, capacity);
    if (status != RCD_OK) return status;
    const int n = snapshot.disk_count;
    rcdPackingFile file = {.count = n, .box_width = snapshot.meta.box_width};
    file.x = malloc((size_t)(n > 0 ? n : 1) * sizeof *file.x);
    file.y = malloc((size_t)(n > 0 ? n : 1) * sizeof *file.y);
    file.radius = malloc((size_t)(n > 0 ? n : 1) * sizeof *file.radius);
    if (!file.x || !file.y || !file.radius) {
        rcdPackingFile_Free(&file);
        rcdSnapshot_Free(&snapshot);
        rcdMessage_Say(message, capacity, "%s: out of memory", path);
        return RCD_ERR_OUT_OF_MEMORY;
    }
    for (int k = 0; k < n; k++) {
        file.x[k] = snapshot.x[k];
        file.y[k] = snapshot.y[k] - snapshot.wall.bottom_y;
        file.radius[k] = snapshot.radius[k];
    }
    rcdSnapshot_Free(&snapshot);
    if (n < 1) {
        rcdPackingFile_Free(&file);
        rcdMessage_Say(message, capacity, "%s: the snapshot holds no disks", path);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    *out = file;
    return RCD_OK;
}

/* Reads up to three finite numbers from text; their count, -1 past three
 * or at anything else. */
static int numbers(const char *text, double value[3]) {
    int count = 0;
    const char *p = text;
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
        if (!*p) return count;
        if (count == 3) return -1;
        char *end = NULL;
        errno = 0;
        value[count] = strtod(p, &end);
        if (end == p || errno == ERANGE || !isfinite(value[count])) return -1;
        if (*end && *end != ' ' && *end != '\t' && *end != '\r' && *end != '\n') return -1;
        count++;
        p = end;
    }
}

static rcdStatus from_text(const char *path, FILE *stream, rcdPackingFile *out, char *message, size_t capacity) {
    rcdPackingFile file = {.box_width = NAN};
    int capacity_disks = 0, line_number = 0, box_line = 0;
    char line[4096];
    rcdStatus status = RCD_OK;
    while (status == RCD_OK && fgets(line, sizeof line, stream)) {
        line_number++;
        if (!strchr(line, '\n') && !feof(stream)) {
            rcdMessage_Say(message, capacity, "%s:%d: line longer than %zu bytes", path, line_number, sizeof line - 2);
            status = RCD_ERR_INVALID_ARGUMENT;
            break;
        }
        char *hash = strchr(line, '#');
        if (hash) *hash = '\0';
        const char *p = line;
        while (*p == ' ' || *p == '\t') p++;
        if (*p == '\0' || *p == '\n' || *p == '\r') continue;
        double value[3];
        if (strncmp(p, "box_width", 9) == 0 && (p[9] == ' ' || p[9] == '\t')) {
            if (box_line) {
                rcdMessage_Say(message, capacity, "%s:%d: box_width given again (first on line %d)", path,
                               line_number, box_line);
                status = RCD_ERR_INVALID_ARGUMENT;
            } else if (numbers(p + 9, value) != 1 || !(value[0] > 0.0)) {
                rcdMessage_Say(message, capacity, "%s:%d: expected 'box_width L' with L > 0", path, line_number);
                status = RCD_ERR_INVALID_ARGUMENT;
            } else {
                file.box_width = value[0];
                box_line = line_number;
            }
            continue;
        }
        if (numbers(p, value) != 3) {
            rcdMessage_Say(message, capacity, "%s:%d: expected three numbers 'x y radius' (or 'box_width L')", path,
                           line_number);
            status = RCD_ERR_INVALID_ARGUMENT;
            break;
        }
        if (file.count == PACKING_DISK_LIMIT) {
            rcdMessage_Say(message, capacity, "%s:%d: more than %d disks", path, line_number, PACKING_DISK_LIMIT);
            status = RCD_ERR_INVALID_ARGUMENT;
            break;
        }
        if (file.count == capacity_disks) {
            const int grown = capacity_disks ? 2 * capacity_disks : 1024;
            double *x = realloc(file.x, (size_t)grown * sizeof *x);
            if (x) file.x = x;
            double *y = realloc(file.y, (size_t)grown * sizeof *y);
            if (y) file.y = y;
            double *r = realloc(file.radius, (size_t)grown * sizeof *r);
            if (r) file.radius = r;
            if (!x || !y || !r) {
                rcdMessage_Say(message, capacity, "%s: out of memory", path);
                status = RCD_ERR_OUT_OF_MEMORY;
                break;
            }
            capacity_disks = grown;
        }
        file.x[file.count] = value[0];
        file.y[file.count] = value[1];
        file.radius[file.count] = value[2];
        file.count++;
    }
    if (status == RCD_OK && ferror(stream)) {
        rcdMessage_Say(message, capacity, "%s: cannot read: %s", path, strerror(errno));
        status = RCD_ERR_INVALID_ARGUMENT;
    }
    if (status == RCD_OK && !box_line) {
        rcdMessage_Say(message, capacity, "%s: no 'box_width L' line", path);
        status = RCD_ERR_INVALID_ARGUMENT;
    }
    if (status == RCD_OK && file.count == 0) {
        rcdMessage_Say(message, capacity, "%s: no disks (lines 'x y radius')", path);
        status = RCD_ERR_INVALID_ARGUMENT;
    }
    if (status != RCD_OK) {
        rcdPackingFile_Free(&file);
        return status;
    }
    *out = file;
    return RCD_OK;
}

rcdStatus rcdPackingFile_Read(const char *path, rcdPackingFile *out, char *message, size_t capacity) {
    if (!path || !out) return RCD_ERR_INVALID_ARGUMENT;
    *out = (rcdPackingFile){0};
    FILE *stream = fopen(path, "rb");
    if (!stream) {
        rcdMessage_Say(message, capacity, "%s: cannot open: %s", path, strerror(errno));
        return RCD_ERR_INVALID_ARGUMENT;
    }
    static const unsigned char hdf5_signature[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    unsigned char head[8] = {0};
    const size_t got = fread(head, 1, sizeof head, stream);
    const bool hdf5 = got == sizeof head && memcmp(head, hdf5_signature, sizeof head) == 0;
    rcdStatus status;
    if (hdf5) {
        fclose(stream);
        status = from_snapshot(path, out, message, capacity);
    } else {
        rewind(stream);
        status = from_text(path, stream, out, message, capacity);
        fclose(stream);
    }
    return status;
}
