/* Frames read off a live world, into buffers that outlive one reading. */
#include <stdlib.h>

#include "rollcd/analysis.h"

/* Twice what is needed, so that a flow whose contact count wanders does not
 * reallocate at every reading. */
static void *grow(void *array, int *capacity, int needed, size_t element) {
    if (needed <= *capacity) return array;
    const int capacity_new = needed < 1 << 29 ? 2 * needed : needed;
    void *grown = realloc(array, (size_t)capacity_new * element);
    if (grown) *capacity = capacity_new;
    return grown;
}

rcdStatus rcdFrame_FromWorld(const rcdWorld *world, rcdFrameBuffer *buffer, rcdFrame *frame) {
    if (!world || !buffer || !frame) return RCD_ERR_INVALID_ARGUMENT;
    const int disk_count = rcdWorld_GetDiskCount(world);
    const int contact_count = rcdWorld_GetContactCount(world);
    rcdDiskState *disks = grow(buffer->disks, &buffer->disk_capacity, disk_count > 0 ? disk_count : 1,
                               sizeof *buffer->disks);
    if (!disks) return RCD_ERR_OUT_OF_MEMORY;
    buffer->disks = disks;
    rcdContactData *contacts = grow(buffer->contacts, &buffer->contact_capacity,
                                    contact_count > 0 ? contact_count : 1, sizeof *buffer->contacts);
    if (!contacts) return RCD_ERR_OUT_OF_MEMORY;
    buffer->contacts = contacts;
    rcdWorld_GetDisks(world, 0, disk_count, buffer->disks);
    rcdWorld_GetContacts(world, 0, contact_count, buffer->contacts);
    const rcdWallState walls = rcdWorld_GetWallState(world);
    *frame = (rcdFrame){buffer->disks,  disk_count,  buffer->contacts, contact_count, rcdWorld_GetDef(world)->box_width,
                        walls.bottom_y, walls.top_y};
    return RCD_OK;
}

void rcdFrameBuffer_Free(rcdFrameBuffer *buffer) {
    if (!buffer) return;
    free(buffer->disks);
    free(buffer->contacts);
    *buffer = (rcdFrameBuffer){0};
}
