/* HDF5 checkpoints: layout in include/rollcd/checkpoint.h. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <hdf5.h>

#include "io/hdf5_common.h"
#include "rollcd/checkpoint.h"

#define CHECKPOINT_FORMAT "rollcd-checkpoint-1"
/* Chunks bound what one corrupted byte costs and what the checksum covers. */
enum { CHUNK_BYTES = 1 << 20 };
/* Far above any real image (1 kB per disk), far below what a corrupted
 * size field could make us allocate. */
#define MAX_PART_BYTES ((hsize_t)1 << 36)

static bool write_scalar(const rcdIoReport *r, hid_t file, const char *name, hid_t type, const void *value) {
    hid_t space = H5Screate(H5S_SCALAR);
    hid_t attribute = space >= 0 ? H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT) : -1;
    bool ok = attribute >= 0 && H5Awrite(attribute, type, value) >= 0;
    if (attribute >= 0 && H5Aclose(attribute) < 0) ok = false;
    if (space >= 0) H5Sclose(space);
    if (!ok) rcdIo_ReportHdf5(r, "cannot write an attribute");
    return ok;
}

static bool write_format(const rcdIoReport *r, hid_t file) {
    hid_t type = H5Tcopy(H5T_C_S1);
    bool ok = type >= 0 && H5Tset_size(type, sizeof CHECKPOINT_FORMAT) >= 0;
    ok = ok && write_scalar(r, file, "format", type, CHECKPOINT_FORMAT);
    if (type >= 0) H5Tclose(type);
    return ok;
}

static bool write_part(const rcdIoReport *r, hid_t file, const rcdCheckpointPart *part) {
    const hsize_t dims[1] = {(hsize_t)part->size};
    hid_t space = H5Screate_simple(1, dims, NULL);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    bool ok = space >= 0 && dcpl >= 0;
    if (ok && part->size > 0) {
        const hsize_t chunk[1] = {part->size < CHUNK_BYTES ? (hsize_t)part->size : (hsize_t)CHUNK_BYTES};
        ok = H5Pset_chunk(dcpl, 1, chunk) >= 0 && H5Pset_fletcher32(dcpl) >= 0;
    }
    hid_t dataset = ok ? H5Dcreate2(file, part->name, H5T_NATIVE_UINT8, space, H5P_DEFAULT, dcpl, H5P_DEFAULT) : -1;
    ok = dataset >= 0;
    if (ok && part->size > 0)
        ok = H5Dwrite(dataset, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, part->data) >= 0;
    if (dataset >= 0 && H5Dclose(dataset) < 0) ok = false;
    if (dcpl >= 0) H5Pclose(dcpl);
    if (space >= 0) H5Sclose(space);
    if (!ok) {
        char what[160];
        snprintf(what, sizeof what, "cannot write dataset '%s'", part->name);
        rcdIo_ReportHdf5(r, what);
    }
    return ok;
}

static rcdStatus write_checkpoint(const rcdIoReport *r, const char *path, const rcdCheckpointPart *parts, int count,
                                  double strain, int64_t step) {
    rcdAtomicFile atomic;
    const hid_t file = rcdIo_CreateFile(r, path, H5P_DEFAULT, &atomic);
    if (file < 0) return RCD_ERR_IO;
    bool ok = write_format(r, file) && write_scalar(r, file, "strain", H5T_NATIVE_DOUBLE, &strain) &&
              write_scalar(r, file, "step", H5T_NATIVE_INT64, &step);
    for (int k = 0; k < count && ok; k++) ok = write_part(r, file, &parts[k]);
    if (!ok) {
        rcdIo_AbandonFile(file, &atomic);
        return RCD_ERR_IO;
    }
    return rcdIo_PublishFile(r, file, &atomic) ? RCD_OK : RCD_ERR_IO;
}

rcdStatus rcdCheckpoint_Write(const char *path, const rcdCheckpointPart *parts, int count, double strain,
                              int64_t step, char *message, size_t capacity) {
    const rcdIoReport r = {path, "cannot write checkpoint", message, capacity};
    if (!path || !path[0] || (!parts && count > 0) || count < 0) {
        const rcdIoReport bare = {NULL, "cannot write checkpoint", message, capacity};
        rcdIo_Report(&bare, "no file name or parts given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    rcdIo_Hdf5Silence();
    const rcdStatus status = write_checkpoint(&r, path, parts, count, strain, step);
    H5Eclear2(H5E_DEFAULT);
    if (status == RCD_OK && message && capacity > 0) message[0] = '\0';
    return status;
}

static bool format_matches(const rcdIoReport *r, hid_t file) {
    if (H5Aexists(file, "format") <= 0) {
        rcdIo_Report(r, "not a rollcd checkpoint (no 'format' attribute)");
        return false;
    }
    hid_t attribute = H5Aopen(file, "format", H5P_DEFAULT);
    hid_t type = attribute >= 0 ? H5Aget_type(attribute) : -1;
    char text[64] = "";
    bool ok = type >= 0 && H5Tget_class(type) == H5T_STRING && H5Tget_size(type) <= sizeof text - 1;
    hid_t memory = ok ? H5Tcopy(type) : -1;
    ok = ok && memory >= 0 && H5Aread(attribute, memory, text) >= 0;
    text[sizeof text - 1] = '\0';
    if (memory >= 0) H5Tclose(memory);
    if (type >= 0) H5Tclose(type);
    if (attribute >= 0) H5Aclose(attribute);
    ok = ok && strcmp(text, CHECKPOINT_FORMAT) == 0;
    if (!ok) rcdIo_Report(r, "not a rollcd checkpoint of format %s", CHECKPOINT_FORMAT);
    return ok;
}

static rcdStatus read_part(const rcdIoReport *r, hid_t file, rcdCheckpointPart *part) {
    if (H5Lexists(file, part->name, H5P_DEFAULT) <= 0) {
        rcdIo_Report(r, "dataset '%s' is missing", part->name);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    hid_t dataset = H5Dopen2(file, part->name, H5P_DEFAULT);
    hid_t space = dataset >= 0 ? H5Dget_space(dataset) : -1;
    hid_t type = dataset >= 0 ? H5Dget_type(dataset) : -1;
    hsize_t dims[1] = {0};
    bool ok = space >= 0 && type >= 0 && H5Sget_simple_extent_type(space) == H5S_SIMPLE &&
              H5Sget_simple_extent_ndims(space) == 1 && H5Sget_simple_extent_dims(space, dims, NULL) == 1 &&
              H5Tget_class(type) == H5T_INTEGER && H5Tget_size(type) == 1 && dims[0] <= MAX_PART_BYTES;
    if (!ok) rcdIo_Report(r, "dataset '%s' is not a byte array of sane size", part->name);
    uint8_t *data = ok ? malloc(dims[0] > 0 ? (size_t)dims[0] : 1) : NULL;
    if (ok && !data) {
        rcdIo_Report(r, "out of memory reading '%s'", part->name);
        ok = false;
    }
    if (ok && dims[0] > 0 && H5Dread(dataset, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) {
        char what[160];
        snprintf(what, sizeof what, "cannot read dataset '%s': truncated or corrupt", part->name);
        rcdIo_ReportHdf5(r, what);
        ok = false;
    }
    if (type >= 0) H5Tclose(type);
    if (space >= 0) H5Sclose(space);
    if (dataset >= 0) H5Dclose(dataset);
    if (!ok) {
        free(data);
        return RCD_ERR_INVALID_ARGUMENT;
    }
    part->data = data;
    part->size = (size_t)dims[0];
    return RCD_OK;
}

static rcdStatus read_checkpoint(const rcdIoReport *r, const char *path, rcdCheckpointPart *parts, int count) {
    hid_t file = rcdIo_OpenFile(r, path);
    if (file < 0) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = format_matches(r, file) ? RCD_OK : RCD_ERR_INVALID_ARGUMENT;
    for (int k = 0; k < count && status == RCD_OK; k++) status = read_part(r, file, &parts[k]);
    if (H5Fclose(file) < 0 && status == RCD_OK) {
        rcdIo_ReportHdf5(r, "cannot close HDF5 file");
        status = RCD_ERR_INVALID_ARGUMENT;
    }
    return status;
}

rcdStatus rcdCheckpoint_Read(const char *path, rcdCheckpointPart *parts, int count, char *message,
                             size_t capacity) {
    if (!path || !path[0] || (!parts && count > 0) || count < 0) {
        const rcdIoReport bare = {NULL, "cannot read checkpoint", message, capacity};
        rcdIo_Report(&bare, "no file name or parts given");
        return RCD_ERR_INVALID_ARGUMENT;
    }
    for (int k = 0; k < count; k++) {
        parts[k].data = NULL;
        parts[k].size = 0;
    }
    const rcdIoReport r = {path, NULL, message, capacity};
    rcdIo_Hdf5Silence();
    rcdStatus status = read_checkpoint(&r, path, parts, count);
    H5Eclear2(H5E_DEFAULT);
    if (status != RCD_OK) {
        for (int k = 0; k < count; k++) {
            free(parts[k].data);
            parts[k].data = NULL;
            parts[k].size = 0;
        }
        return status;
    }
    if (message && capacity > 0) message[0] = '\0';
    return RCD_OK;
}
