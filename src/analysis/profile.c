/* The horizontal displacement profile across the shear cell. */
#include <math.h>

#include "rollcd/analysis.h"

rcdStatus rcdAnalysis_DisplacementProfile(const rcdFrame *frame, const double *displacement_x,
                                          double wall_displacement_x, int bin_count,
                                          rcdProfileBin *bins) {
    if (bin_count < 1 || !bins || !isfinite(wall_displacement_x) || wall_displacement_x == 0.0)
        return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    if (frame->disk_count > 0 && !displacement_x) return RCD_ERR_INVALID_ARGUMENT;
    for (int p = 0; p < frame->disk_count; p++)
        if (!isfinite(displacement_x[p])) return RCD_ERR_INVALID_ARGUMENT;

    for (int b = 0; b < bin_count; b++)
        bins[b] = (rcdProfileBin){.position_lower = (double)b / bin_count,
                                  .position_upper = (double)(b + 1) / bin_count};
    const double height = frame->top_wall_y - frame->bottom_wall_y;
    for (int p = 0; p < frame->disk_count; p++) {
        const double eta = (frame->disks[p].y - frame->bottom_wall_y) / height;
        const double scaled = eta * bin_count;
        /* Clamped as a double: a disk far outside must not overflow int. */
        const int b = scaled < 0.0 ? 0 : scaled >= bin_count ? bin_count - 1 : (int)scaled;
        bins[b].mean_position += eta;
        bins[b].displacement_ratio += displacement_x[p];
        bins[b].count++;
    }
    for (int b = 0; b < bin_count; b++) {
        if (bins[b].count == 0) continue;
        bins[b].mean_position /= bins[b].count;
        bins[b].displacement_ratio /= bins[b].count * wall_displacement_x;
    }
    return RCD_OK;
}
