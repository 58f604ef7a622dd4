/* Solid fraction, coordination and the load-carrying network. */
#include <math.h>
#include <stdlib.h>

#include "rollcd/analysis.h"

static bool carries_force(const rcdContactData *c) { return c->normal_force > 0.0; }
static bool is_disk_pair(const rcdContactData *c) { return c->body_i >= 0 && c->body_j >= 0; }

rcdStatus rcdAnalysis_MeanNormalForce(const rcdFrame *frame, double *mean, int *count) {
    if (!mean) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < frame->contact_count; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if (!carries_force(c) || !is_disk_pair(c)) continue;
        sum += c->normal_force;
        n++;
    }
    *mean = n > 0 ? sum / n : 0.0;
    if (count) *count = n;
    return RCD_OK;
}

/* Removal as a work list over a per-disk adjacency (compressed rows of
 * contact indices): each disk is queued at most once, when its count drops
 * below two, so the whole pruning is linear in disks plus contacts. */
rcdStatus rcdAnalysis_Network(const rcdFrame *frame, bool *load_carrying, rcdNetwork *out) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    const int n = frame->disk_count;
    const int nc = frame->contact_count;
    int *degree = calloc((size_t)n + 1, sizeof *degree);
    int *row_start = calloc((size_t)n + 1, sizeof *row_start);
    int *adjacency = malloc(((size_t)2 * nc + 1) * sizeof *adjacency);
    int *queue = malloc(((size_t)n + 1) * sizeof *queue);
    bool *removed = calloc((size_t)n + 1, sizeof *removed);
    if (!degree || !row_start || !adjacency || !queue || !removed) {
        free(degree), free(row_start), free(adjacency), free(queue), free(removed);
        return RCD_ERR_OUT_OF_MEMORY;
    }

    rcdNetwork net = {.disk_count = n};
    for (int k = 0; k < nc; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if (!carries_force(c)) continue;
        if (is_disk_pair(c)) net.contact_count++;
        else net.wall_contact_count++;
        if (c->body_i >= 0) degree[c->body_i]++;
        if (c->body_j >= 0) degree[c->body_j]++;
    }
    for (int p = 0; p < n; p++) row_start[p + 1] = row_start[p] + degree[p];
    {
        int *fill = queue; /* borrowed as per-row cursors before the pruning */
        for (int p = 0; p < n; p++) fill[p] = row_start[p];
        for (int k = 0; k < nc; k++) {
            const rcdContactData *c = &frame->contacts[k];
            if (!carries_force(c)) continue;
            if (c->body_i >= 0) adjacency[fill[c->body_i]++] = k;
            if (c->body_j >= 0) adjacency[fill[c->body_j]++] = k;
        }
    }

    int head = 0, tail = 0;
    for (int p = 0; p < n; p++) {
        if (degree[p] == 0) net.rattler_count++;
        if (degree[p] < 2) {
            removed[p] = true;
            queue[tail++] = p;
        }
    }
    while (head < tail) {
        const int p = queue[head++];
        for (int a = row_start[p]; a < row_start[p + 1]; a++) {
            const rcdContactData *c = &frame->contacts[adjacency[a]];
            const int other = c->body_i == p ? c->body_j : c->body_i;
            if (other < 0 || removed[other]) continue;
            if (--degree[other] < 2) {
                removed[other] = true;
                queue[tail++] = other;
            }
        }
    }

    double area = 0.0, load_area = 0.0;
    for (int p = 0; p < n; p++) {
        const double r = frame->disks[p].radius;
        area += M_PI * r * r;
        if (!removed[p]) {
            load_area += M_PI * r * r;
            net.load_carrying_count++;
        }
        if (load_carrying) load_carrying[p] = !removed[p];
    }
    for (int k = 0; k < nc; k++) {
        const rcdContactData *c = &frame->contacts[k];
        if (carries_force(c) && is_disk_pair(c) && !removed[c->body_i] && !removed[c->body_j])
            net.load_contact_count++;
    }
    const double volume = frame->box_width * (frame->top_wall_y - frame->bottom_wall_y);
    net.coordination = n > 0 ? 2.0 * net.contact_count / n : 0.0;
    net.load_coordination =
        net.load_carrying_count > 0 ? 2.0 * net.load_contact_count / net.load_carrying_count : 0.0;
    net.solid_fraction = area / volume;
    net.load_solid_fraction = load_area / volume;
    *out = net;
    free(degree), free(row_start), free(adjacency), free(queue), free(removed);
    return RCD_OK;
}
