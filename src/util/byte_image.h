/* A flat byte image of plain values, for checkpoints: values are appended in
 * native byte order (a checkpoint is resumed by the same binary on the same
 * kind of machine) and read back with bounds checks, so a truncated or
 * corrupted image fails cleanly instead of reading past its end. The image
 * ends with an FNV-1a checksum of everything before it. */
#ifndef ROLLCD_UTIL_BYTE_IMAGE_H
#define ROLLCD_UTIL_BYTE_IMAGE_H

#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct rcdByteWriter {
    uint8_t *data;
    size_t size, capacity;
    bool failed; /* out of memory: every later put is a no-op */
} rcdByteWriter;

typedef struct rcdByteReader {
    const uint8_t *data;
    size_t size, offset;
    bool failed; /* a get ran past the end: every later get yields zeros */
} rcdByteReader;

static inline void rcdBytes_Put(rcdByteWriter *w, const void *value, size_t size) {
    /* memcpy from NULL is undefined even for 0 bytes (empty arrays). */
    if (w->failed || size == 0) return;
    if (w->size + size > w->capacity) {
        size_t capacity = w->capacity ? w->capacity : 4096;
        while (capacity < w->size + size) capacity *= 2;
        uint8_t *grown = realloc(w->data, capacity);
        if (!grown) {
            w->failed = true;
            return;
        }
        w->data = grown;
        w->capacity = capacity;
    }
    memcpy(w->data + w->size, value, size);
    w->size += size;
}

static inline void rcdBytes_PutDouble(rcdByteWriter *w, double value) { rcdBytes_Put(w, &value, sizeof value); }
static inline void rcdBytes_PutInt(rcdByteWriter *w, int64_t value) { rcdBytes_Put(w, &value, sizeof value); }
static inline void rcdBytes_PutDoubles(rcdByteWriter *w, const double *values, size_t count) {
    rcdBytes_Put(w, values, count * sizeof *values);
}

/* 64-bit FNV-1a, which can be fed in pieces: start from
 * RCD_CHECKSUM_START and pass each piece's result on. */
#define RCD_CHECKSUM_START 14695981039346656037ull
static inline uint64_t rcdBytes_ChecksumMore(uint64_t hash, const uint8_t *data, size_t size) {
    for (size_t k = 0; k < size; k++) {
        hash ^= data[k];
        hash *= 1099511628211ull;
    }
    return hash;
}

static inline uint64_t rcdBytes_Checksum(const uint8_t *data, size_t size) {
    return rcdBytes_ChecksumMore(RCD_CHECKSUM_START, data, size);
}

/* Appends the checksum; the image is then complete. */
static inline void rcdBytes_Seal(rcdByteWriter *w) {
    if (w->failed) return;
    const uint64_t sum = rcdBytes_Checksum(w->data, w->size);
    rcdBytes_Put(w, &sum, sizeof sum);
}

static inline void rcdBytes_Free(rcdByteWriter *w) {
    free(w->data);
    memset(w, 0, sizeof *w);
}

/* The format version written after an image's 8-byte magic, read without
 * the checksum (so that an image of another format, whose layout may differ
 * anywhere, is named as such rather than as corrupt); -1 when the image is
 * too short or does not start with the magic. */
static inline int64_t rcdBytes_PeekVersion(const void *data, size_t size, const char magic[8]) {
    int64_t version;
    if (!data || size < 8 + sizeof version || memcmp(data, magic, 8) != 0) return -1;
    memcpy(&version, (const uint8_t *)data + 8, sizeof version);
    return version;
}

/* Starts reading a sealed image; false when it is too short or its checksum
 * does not match. */
static inline bool rcdBytes_Open(rcdByteReader *r, const void *data, size_t size) {
    memset(r, 0, sizeof *r);
    r->failed = true;
    if (!data || size < sizeof(uint64_t)) return false;
    uint64_t stored;
    memcpy(&stored, (const uint8_t *)data + size - sizeof stored, sizeof stored);
    if (stored != rcdBytes_Checksum(data, size - sizeof stored)) return false;
    r->data = data;
    r->size = size - sizeof stored;
    r->failed = false;
    return true;
}

static inline void rcdBytes_Get(rcdByteReader *r, void *value, size_t size) {
    if (size == 0) return;
    if (r->failed || size > r->size - r->offset) {
        r->failed = true;
        memset(value, 0, size);
        return;
    }
    memcpy(value, r->data + r->offset, size);
    r->offset += size;
}

static inline double rcdBytes_GetDouble(rcdByteReader *r) {
    double value;
    rcdBytes_Get(r, &value, sizeof value);
    return value;
}

static inline int64_t rcdBytes_GetInt(rcdByteReader *r) {
    int64_t value;
    rcdBytes_Get(r, &value, sizeof value);
    return value;
}

/* Reads count doubles into values (which must hold count). */
static inline void rcdBytes_GetDoubles(rcdByteReader *r, double *values, size_t count) {
    if (r->failed || count > (r->size - r->offset) / sizeof *values) {
        r->failed = true;
        memset(values, 0, count * sizeof *values);
        return;
    }
    rcdBytes_Get(r, values, count * sizeof *values);
}

static inline size_t rcdBytes_Remaining(const rcdByteReader *r) { return r->failed ? 0 : r->size - r->offset; }

/* The image was read completely and without running past its end. */
static inline bool rcdBytes_Done(const rcdByteReader *r) { return !r->failed && r->offset == r->size; }

/* A count read from the image, refused (the reader failed) when the rest of
 * the image could not hold that many items of per_item_doubles doubles: a
 * corrupted count allocates nothing. */
static inline int64_t rcdBytes_GetCount(rcdByteReader *r, int per_item_doubles, int64_t limit) {
    const int64_t count = rcdBytes_GetInt(r);
    if (count < 0 || count > limit || (uint64_t)count * (uint64_t)per_item_doubles * 8u > rcdBytes_Remaining(r)) {
        r->failed = true;
        return 0;
    }
    return count;
}

/* count doubles read into a new array (malloc'd; NULL without memory). */
static inline double *rcdBytes_TakeDoubles(rcdByteReader *r, int64_t count) {
    double *values = malloc((size_t)(count > 0 ? count : 1) * sizeof *values);
    if (values) rcdBytes_GetDoubles(r, values, (size_t)count);
    return values;
}

/* Whether every value read is finite: a state with a NaN is no state. */
static inline bool rcdBytes_AllFinite(const double *values, int64_t count) {
    for (int64_t k = 0; k < count; k++)
        if (!isfinite(values[k])) return false;
    return true;
}

#endif
