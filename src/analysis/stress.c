/* Frame validation, contact classes and the stress tensor. */
#include <math.h>

#include "rollcd/analysis.h"

/* A unit normal comes from a division by a distance: round-off far below
 * this, anything above it is a corrupt frame. */
#define NORMAL_TOLERANCE 1e-6

rcdAnalysisDef rcdDefaultAnalysisDef(void) {
    return (rcdAnalysisDef){
        .mu_s = 0.0,
        .mu_r = 0.0,
        .wall_mu_s = INFINITY,
        .wall_mu_r = INFINITY,
        .mobilization_tolerance = 1e-6,
        .rolling_lever = RCD_LEVER_SUM,
    };
}

rcdAnalysisDef rcdAnalysisDef_FromWorldDef(const rcdWorldDef *world_def) {
    rcdAnalysisDef def = rcdDefaultAnalysisDef();
    if (!world_def) return def;
    def.mu_s = world_def->mu_s;
    def.mu_r = world_def->mu_r;
    def.wall_mu_s = world_def->wall_mu_s;
    def.wall_mu_r = world_def->wall_mu_r;
    def.rolling_lever = world_def->rolling_lever;
    return def;
}

static bool is_disk(const rcdFrame *frame, int body) { return body >= 0 && body < frame->disk_count; }

static bool contact_is_valid(const rcdFrame *frame, const rcdContactData *c) {
    const bool bottom = c->body_i == RCD_BOTTOM_WALL;
    const bool top = c->body_j == RCD_TOP_WALL;
    if (bottom && top) return false;
    if (!bottom && !is_disk(frame, c->body_i)) return false;
    if (!top && !is_disk(frame, c->body_j)) return false;
    if (!bottom && !top && c->body_i == c->body_j) return false;
    if (!isfinite(c->normal_x) || !isfinite(c->normal_y) || !isfinite(c->gap) ||
        !isfinite(c->normal_force) || !isfinite(c->tangential_force) || !isfinite(c->rolling_torque))
        return false;
    const double length2 = c->normal_x * c->normal_x + c->normal_y * c->normal_y;
    if (fabs(length2 - 1.0) > NORMAL_TOLERANCE) return false;
    if ((bottom || top) && fabs(c->normal_x) > NORMAL_TOLERANCE) return false;
    return true;
}

rcdStatus rcdFrame_Validate(const rcdFrame *frame) {
    if (!frame || frame->disk_count < 0 || frame->contact_count < 0) return RCD_ERR_INVALID_ARGUMENT;
    if (frame->disk_count > 0 && !frame->disks) return RCD_ERR_INVALID_ARGUMENT;
    if (frame->contact_count > 0 && !frame->contacts) return RCD_ERR_INVALID_ARGUMENT;
    if (!(isfinite(frame->box_width) && frame->box_width > 0.0)) return RCD_ERR_INVALID_ARGUMENT;
    if (!(isfinite(frame->bottom_wall_y) && isfinite(frame->top_wall_y) &&
          frame->top_wall_y > frame->bottom_wall_y))
        return RCD_ERR_INVALID_ARGUMENT;
    for (int p = 0; p < frame->disk_count; p++) {
        const rcdDiskState *d = &frame->disks[p];
        if (!(isfinite(d->radius) && d->radius > 0.0 && isfinite(d->x) && isfinite(d->y)))
            return RCD_ERR_INVALID_ARGUMENT;
    }
    for (int c = 0; c < frame->contact_count; c++)
        if (!contact_is_valid(frame, &frame->contacts[c])) return RCD_ERR_INVALID_ARGUMENT;
    return RCD_OK;
}

/* A contact's body radius, a wall counting as radius 0. */
static double body_radius(const rcdFrame *frame, int body) { return body >= 0 ? frame->disks[body].radius : 0.0; }

/* The rolling law's lever (the engine's definition). */
static double rolling_lever(const rcdFrame *frame, const rcdAnalysisDef *def, const rcdContactData *c) {
    return rcdContactLaw_RollingLever(def->rolling_lever, body_radius(frame, c->body_i), body_radius(frame, c->body_j));
}

/* The centre-to-centre distance R_i + R_j + g (centre to wall: R + g). */
static double branch_length(const rcdFrame *frame, const rcdContactData *c) {
    return body_radius(frame, c->body_i) + body_radius(frame, c->body_j) + c->gap;
}

rcdStatus rcdAnalysis_ClassifyContacts(const rcdFrame *frame, const rcdAnalysisDef *def,
                                       rcdContactClass *classes) {
    if (!def || (frame && frame->contact_count > 0 && !classes)) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    const double eps = def->mobilization_tolerance;
    if (!(eps >= 0.0 && eps < 1.0) || !(def->mu_s >= 0.0) || !(def->mu_r >= 0.0) ||
        !(def->wall_mu_s >= 0.0) || !(def->wall_mu_r >= 0.0) || !rcdRollingLever_String(def->rolling_lever))
        return RCD_ERR_INVALID_ARGUMENT;
    for (int k = 0; k < frame->contact_count; k++) {
        const rcdContactData *c = &frame->contacts[k];
        const double fn = c->normal_force;
        if (!(fn > 0.0)) {
            classes[k] = RCD_CLASS_NO_FORCE;
            continue;
        }
        const bool wall = c->body_i < 0 || c->body_j < 0;
        const double mu_s = wall ? def->wall_mu_s : def->mu_s;
        const double mu_r = wall ? def->wall_mu_r : def->mu_r;
        /* With mu = INFINITY the bound is INFINITY and a finite force never
         * reaches it; fn > 0 keeps INFINITY * fn from being NaN. */
        const bool sliding = fabs(c->tangential_force) >= (1.0 - eps) * mu_s * fn;
        const bool rolling = fabs(c->rolling_torque) >= (1.0 - eps) * mu_r * rolling_lever(frame, def, c) * fn;
        classes[k] = sliding ? (rolling ? RCD_CLASS_S_R : RCD_CLASS_S_NR)
                             : (rolling ? RCD_CLASS_NS_R : RCD_CLASS_NS_NR);
    }
    return RCD_OK;
}

/* Summed over both bodies, -(f on p) (x) (branch of p) is l f (x) n with f
 * the force on j and l the centre-to-centre distance (R_i + R_j + g); a wall
 * contributes nothing of its own, leaving l = R + g, the centre-to-wall
 * distance. Using n rather than positions resolves periodic images. */
static void add_contact_stress(const rcdFrame *frame, const rcdContactData *c, rcdStress *sum) {
    const double nx = c->normal_x, ny = c->normal_y;
    const double tx = -ny, ty = nx;
    const double fx = c->normal_force * nx + c->tangential_force * tx;
    const double fy = c->normal_force * ny + c->tangential_force * ty;
    const double branch = branch_length(frame, c);
    sum->xx += branch * fx * nx;
    sum->xy += branch * fx * ny;
    sum->yx += branch * fy * nx;
    sum->yy += branch * fy * ny;
}

rcdStatus rcdAnalysis_Stress(const rcdFrame *frame, const bool *selected, rcdStress *out) {
    if (!out) return RCD_ERR_INVALID_ARGUMENT;
    rcdStatus status = rcdFrame_Validate(frame);
    if (status != RCD_OK) return status;
    rcdStress sum = {0.0, 0.0, 0.0, 0.0};
    for (int k = 0; k < frame->contact_count; k++) {
        if (selected && !selected[k]) continue;
        if (!(frame->contacts[k].normal_force > 0.0)) continue;
        add_contact_stress(frame, &frame->contacts[k], &sum);
    }
    const double volume = frame->box_width * (frame->top_wall_y - frame->bottom_wall_y);
    *out = (rcdStress){sum.xx / volume, sum.xy / volume, sum.yx / volume, sum.yy / volume};
    return RCD_OK;
}

rcdPrincipalStress rcdStress_Principal(rcdStress stress) {
    const double shear = 0.5 * (stress.xy + stress.yx);
    const double mean = 0.5 * (stress.xx + stress.yy);
    const double half_difference = 0.5 * (stress.xx - stress.yy);
    const double radius = hypot(half_difference, shear);
    double direction = 0.0;
    if (radius > 0.0) {
        direction = 0.5 * atan2(shear, half_difference);
        if (direction < 0.0) direction += M_PI;
        if (direction >= M_PI) direction -= M_PI;
    }
    return (rcdPrincipalStress){mean + radius, mean - radius, direction};
}
