/* Sequential geometric deposition: every disk goes to the lowest position
 * where it rests on the bottom or on two placed disks without overlapping
 * any of them.
 *
 * The candidate positions are "rests": a pair of supports (two disks, or the
 * floor and one disk) on which a disk of radius R has one well-defined
 * resting centre p(R). Because radii differ from disk to disk, a rest that
 * is blocked for the current radius may still serve a later, smaller or
 * larger disk (a hole under a big disk that only a small one fits), so a rest
 * is discarded only once it is proven useless for every radius still to
 * come. For each rest we keep the interval of radii for which it may be
 * valid and, as its priority, the height of p at the smallest such radius:
 * along a stable rest the centre rises with R (dp/dR bisects the two
 * support directions), so that height is a lower bound for every future use.
 * Min-heaps on that bound, one per bin of radii (a rest is filed in every
 * bin its radii meet, with the bound for that bin), give each disk the few
 * rests of its size that can beat the best position found so far; all
 * others are never looked at.
 *
 * Proving a rest useless: a third body k blocks p(R) exactly on the radii
 * between the solutions of "a circle of radius R touches both supports and
 * k" (an Apollonius problem: two linear equations and one quadratic, so at
 * most two roots), so the blocked radii of each neighbour are found by
 * classifying the few sub-intervals between its roots. The rest survives if
 * the union of blocked intervals leaves any radius uncovered. */
#include <math.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "rollcd/lab.h"

/* Relative slack for contacts: a placed disk touches its supports only to
 * rounding, and crystalline arrangements touch third disks exactly. */
static const double CONTACT_TOLERANCE = 1e-12;

enum { FLOOR_SUPPORT = -1 };

/* More bins file each rest more often but let fewer waiting rests (of
 * sizes still to come) sit in a disk's way: 32 costs ~8% against 16 for
 * sizes in random order and is 3x faster for sizes sorted either way. */
enum { RADIUS_BIN_COUNT = 32 };

typedef struct Rest {
    double radius_lo;     /* the radii outside [radius_lo, radius_hi] cannot use it */
    double radius_hi;
    double dx, dy;        /* second support minus first, periodic image resolved */
    uint64_t sequence;    /* creation order: breaks ties between equal heights */
    int32_t first;        /* disk index */
    int32_t second;       /* disk index or FLOOR_SUPPORT */
    int32_t side;         /* floor rests: +1 right of the disk, -1 left */
    bool useless;         /* proven invalid for every radius left */
} Rest;

/* A rest as seen by one radius bin: key is a lower bound of its resting
 * height for the radii of that bin. */
typedef struct Entry {
    double key;
    uint64_t sequence;
    size_t rest;
} Entry;

typedef struct Heap {
    Entry *items;
    size_t len, cap;
} Heap;

/* A line of the tangency system a.p = e + f R (p relative to the first support). */
typedef struct TangencyLine {
    double ax, ay, e, f;
} TangencyLine;

typedef struct Blocker {
    double x, y, radius; /* relative to the first support; radius < 0 marks the floor */
} Blocker;

typedef struct Interval {
    double lo, hi;
} Interval;

typedef struct Grid {
    double cell_size;
    double column_width;
    int columns;
    int rows;
    int *head;
    int *next;
} Grid;

typedef struct Deposit {
    double box_width;
    int count;
    const double *radii;
    double *x;
    double *y;
    double radius_max;
    double *suffix_min; /* radii range of disks k..count-1, the ones still to place */
    double *suffix_max;
    Grid grid;
    Rest *rests; /* every rest ever alive; entries refer to them by index */
    size_t rests_len, rests_cap;
    /* One heap per radius bin, so that a disk only meets the rests that
     * may serve its own size (holes waiting for small disks stay out of a
     * large disk's way, whatever the order of the sizes). */
    Heap *bins;
    int bin_count;
    double bin_origin, bin_width;
    Entry *aside;
    size_t aside_len, aside_cap;
    int *found;
    size_t found_len, found_cap;
    /* When set, the disks to draw blockers from instead of querying the grid
     * (every rest of a new disk shares one neighbourhood). */
    const int *neighbourhood;
    size_t neighbourhood_len;
    int *neighbours;
    size_t neighbours_cap;
    Blocker *blockers;
    size_t blockers_len, blockers_cap;
    Interval *blocked;
    size_t blocked_len, blocked_cap;
    uint64_t next_sequence;
} Deposit;

/* Returns the array, moved if needed, with room for `needed` items; NULL on
 * failure, the old array then still being valid and the caller's. */
static void *reserve(void *items, size_t *capacity, size_t needed, size_t item_size) {
    if (needed <= *capacity && items != NULL) {
        return items;
    }
    size_t new_capacity = *capacity ? *capacity : 64;
    while (new_capacity < needed) {
        if (new_capacity > SIZE_MAX / 2 / item_size) {
            return NULL;
        }
        new_capacity *= 2;
    }
    void *grown = realloc(items, new_capacity * item_size);
    if (grown != NULL) {
        *capacity = new_capacity;
    }
    return grown;
}

static double minimum_image(double delta, double box_width) {
    const double half = 0.5 * box_width;
    if (delta >= -half && delta < half) {
        return delta; /* the common case, without a division */
    }
    return delta - box_width * floor(delta / box_width + 0.5);
}

static double wrap_into_box(double x, double box_width) {
    double wrapped = x - box_width * floor(x / box_width);
    /* floor of a tiny negative quotient rounds the result up to the width. */
    return (wrapped >= box_width || wrapped < 0.0) ? 0.0 : wrapped;
}

/* ---- cell grid ------------------------------------------------------------ */

static int grid_row(const Grid *grid, double y) {
    double row = floor(y / grid->cell_size);
    return row < 0.0 ? 0 : (row > (double)(INT32_MAX / 2) ? INT32_MAX / 2 : (int)row);
}

static int grid_column(const Grid *grid, double x) {
    long column = (long)floor(x / grid->column_width) % grid->columns;
    return (int)(column < 0 ? column + grid->columns : column);
}

static bool grid_insert(Grid *grid, int disk, double x, double y) {
    int row = grid_row(grid, y);
    if (row >= grid->rows) {
        int new_rows = grid->rows;
        while (new_rows <= row) {
            new_rows = new_rows > INT32_MAX / 2 ? row + 1 : 2 * new_rows;
        }
        if ((size_t)new_rows > SIZE_MAX / sizeof(int) / (size_t)grid->columns) {
            return false;
        }
        int *grown = realloc(grid->head, (size_t)new_rows * (size_t)grid->columns * sizeof(int));
        if (grown == NULL) {
            return false;
        }
        for (size_t k = (size_t)grid->rows * (size_t)grid->columns;
             k < (size_t)new_rows * (size_t)grid->columns; k++) {
            grown[k] = -1;
        }
        grid->head = grown;
        grid->rows = new_rows;
    }
    size_t cell = (size_t)row * (size_t)grid->columns + (size_t)grid_column(grid, x);
    grid->next[disk] = grid->head[cell];
    grid->head[cell] = disk;
    return true;
}

/* Collects into dep->found every placed disk whose cell meets the square of
 * half-width reach around (xc, yc), each disk once. */
static bool grid_gather(Deposit *dep, double xc, double yc, double reach) {
    const Grid *grid = &dep->grid;
    dep->found_len = 0;
    int row_lo = grid_row(grid, yc - reach);
    int row_hi = grid_row(grid, yc + reach);
    if (row_hi >= grid->rows) {
        row_hi = grid->rows - 1;
    }
    long column_lo = (long)floor((xc - reach) / grid->column_width);
    long column_hi = (long)floor((xc + reach) / grid->column_width);
    if (column_hi - column_lo + 1 >= grid->columns) {
        column_lo = 0;
        column_hi = grid->columns - 1;
    }
    for (int row = row_lo; row <= row_hi; row++) {
        for (long c = column_lo; c <= column_hi; c++) {
            long column = c % grid->columns;
            if (column < 0) {
                column += grid->columns;
            }
            for (int disk = grid->head[(size_t)row * (size_t)grid->columns + (size_t)column];
                 disk >= 0; disk = grid->next[disk]) {
                if (dep->found_len == dep->found_cap) {
                    int *found = reserve(dep->found, &dep->found_cap, dep->found_len + 1,
                                         sizeof *found);
                    if (found == NULL) {
                        return false;
                    }
                    dep->found = found;
                }
                dep->found[dep->found_len++] = disk;
            }
        }
    }
    return true;
}

/* ---- rest geometry -------------------------------------------------------- */

/* Centre of a disk of radius R resting on the rest, relative to the first
 * support. Returns false where the supports are out of reach for R; the
 * point is then the nearest one (clamped), still usable as a bound. */
static bool rest_point(const Deposit *dep, const Rest *rest, double radius, double *px,
                       double *py) {
    const double r1 = dep->radii[rest->first];
    if (rest->second == FLOOR_SUPPORT) {
        const double height = dep->y[rest->first];
        const double reach = r1 + radius;
        const double lift = height - radius;
        const double q = (reach - lift) * (reach + lift);
        *px = rest->side * sqrt(fmax(q, 0.0));
        *py = radius - height;
        return q >= -CONTACT_TOLERANCE * reach * reach;
    }
    const double r2 = dep->radii[rest->second];
    const double a = r1 + radius;
    const double b = r2 + radius;
    const double d2 = rest->dx * rest->dx + rest->dy * rest->dy;
    const double d = sqrt(d2);
    const double along = (d2 + (a - b) * (a + b)) / (2.0 * d);
    const double h2 = (a - along) * (a + along);
    const double across = sqrt(fmax(h2, 0.0));
    /* dx > 0, so (-dy, dx) is the upward side of the segment. */
    *px = (along * rest->dx - across * rest->dy) / d;
    *py = (along * rest->dy + across * rest->dx) / d;
    return h2 >= -CONTACT_TOLERANCE * a * a;
}

/* Gravity lies in the cone of the two contact normals exactly when the
 * centre is above the segment (by construction) and between the supports. */
static bool rest_is_stable(const Deposit *dep, const Rest *rest, double radius, double px) {
    if (rest->second == FLOOR_SUPPORT) {
        return true;
    }
    const double slack =
        CONTACT_TOLERANCE * (dep->radii[rest->first] + dep->radii[rest->second] + radius);
    return px >= -slack && px <= rest->dx + slack;
}

static bool rest_clears_floor(const Deposit *dep, const Rest *rest, double radius, double py) {
    return dep->y[rest->first] + py >= radius * (1.0 - CONTACT_TOLERANCE);
}

static bool rest_geometry_holds(const Deposit *dep, const Rest *rest, double radius) {
    double px, py;
    return rest_point(dep, rest, radius, &px, &py) && rest_is_stable(dep, rest, radius, px);
}

static double rest_height(const Deposit *dep, const Rest *rest, double radius) {
    double px, py;
    (void)rest_point(dep, rest, radius, &px, &py);
    return dep->y[rest->first] + py;
}

/* Is the disk of radius R centred at (px, py) (x possibly outside the box)
 * clear of every placed disk? */
static bool position_is_free(Deposit *dep, double px, double py, double radius, bool *ok) {
    *ok = grid_gather(dep, px, py, radius + dep->radius_max);
    if (!*ok) {
        return false;
    }
    const double width = dep->box_width;
    for (size_t k = 0; k < dep->found_len; k++) {
        const int disk = dep->found[k];
        const double contact = (dep->radii[disk] + radius) * (1.0 - CONTACT_TOLERANCE);
        const double ddy = dep->y[disk] - py;
        if (fabs(ddy) >= contact) {
            continue;
        }
        const double ddx = minimum_image(dep->x[disk] - px, width);
        for (int image = -1; image <= 1; image++) {
            const double ix = ddx + image * width;
            if (ix * ix + ddy * ddy < contact * contact) {
                return false;
            }
        }
    }
    return true;
}

/* ---- tangency roots ------------------------------------------------------- */

static int solve_quadratic(double a, double b, double c, double *roots) {
    const double scale = fmax(fabs(a), fmax(fabs(b), fabs(c)));
    if (scale == 0.0) {
        return 0;
    }
    if (fabs(a) <= 1e-14 * scale) {
        if (b == 0.0) {
            return 0;
        }
        roots[0] = -c / b;
        return 1;
    }
    const double discriminant = b * b - 4.0 * a * c;
    if (discriminant < 0.0) {
        /* No crossing, but a near-double root is a touching point: keeping
         * the vertex as a split point costs nothing and guards rounding. */
        roots[0] = -b / (2.0 * a);
        return 1;
    }
    const double q = -0.5 * (b + copysign(sqrt(discriminant), b));
    roots[0] = q / a;
    if (q == 0.0) {
        return 1;
    }
    roots[1] = c / q;
    return 2;
}

/* Radii at which a disk touching the first support (|p| = rho + R) also
 * satisfies the two lines. Extra roots (other branch) only split intervals
 * more finely, which is harmless; a missing root would not be. */
static int touching_radii(TangencyLine l1, TangencyLine l2, double rho, double *roots) {
    const double n1 = sqrt(l1.ax * l1.ax + l1.ay * l1.ay);
    const double n2 = sqrt(l2.ax * l2.ax + l2.ay * l2.ay);
    if (n1 == 0.0 || n2 == 0.0) {
        return 0;
    }
    const double det = l1.ax * l2.ay - l1.ay * l2.ax;
    int count = 0;
    if (fabs(det) > 1e-14 * n1 * n2) {
        const double p0x = (l1.e * l2.ay - l2.e * l1.ay) / det;
        const double p0y = (l1.ax * l2.e - l2.ax * l1.e) / det;
        const double p1x = (l1.f * l2.ay - l2.f * l1.ay) / det;
        const double p1y = (l1.ax * l2.f - l2.ax * l1.f) / det;
        count += solve_quadratic(p1x * p1x + p1y * p1y - 1.0,
                                 2.0 * (p0x * p1x + p0y * p1y - rho),
                                 p0x * p0x + p0y * p0y - rho * rho, roots);
    }
    if (fabs(det) < 1e-6 * n1 * n2) {
        /* Nearly parallel lines (collinear centres): they agree only where
         * their right-hand sides do, which is where tangency can occur. */
        const double lambda = (l1.ax * l2.ax + l1.ay * l2.ay) / (n1 * n1);
        const double denominator = l2.f - lambda * l1.f;
        if (denominator != 0.0) {
            roots[count++] = (lambda * l1.e - l2.e) / denominator;
        }
    }
    return count;
}

static void sort_doubles(double *values, int count) {
    for (int k = 1; k < count; k++) {
        double v = values[k];
        int m = k - 1;
        while (m >= 0 && values[m] > v) {
            values[m + 1] = values[m];
            m--;
        }
        values[m + 1] = v;
    }
}

static int compare_intervals(const void *a, const void *b) {
    const Interval *u = a, *v = b;
    return (u->lo > v->lo) - (u->lo < v->lo);
}

/* ---- rest classification -------------------------------------------------- */

static TangencyLine support_line(const Deposit *dep, const Rest *rest) {
    const double r1 = dep->radii[rest->first];
    if (rest->second == FLOOR_SUPPORT) {
        return (TangencyLine){0.0, 1.0, -dep->y[rest->first], 1.0};
    }
    const double r2 = dep->radii[rest->second];
    return (TangencyLine){rest->dx, rest->dy,
                          0.5 * (rest->dx * rest->dx + rest->dy * rest->dy - r2 * r2 + r1 * r1),
                          r1 - r2};
}

static TangencyLine blocker_line(const Deposit *dep, const Rest *rest, const Blocker *blocker) {
    const double r1 = dep->radii[rest->first];
    if (blocker->radius < 0.0) {
        return (TangencyLine){0.0, 1.0, -dep->y[rest->first], 1.0};
    }
    return (TangencyLine){blocker->x, blocker->y,
                          0.5 * (blocker->x * blocker->x + blocker->y * blocker->y -
                                 blocker->radius * blocker->radius + r1 * r1),
                          r1 - blocker->radius};
}

static bool blocker_overlaps(const Deposit *dep, const Rest *rest, const Blocker *blocker,
                             double radius, double px, double py) {
    if (blocker->radius < 0.0) {
        return !rest_clears_floor(dep, rest, radius, py);
    }
    const double contact = (blocker->radius + radius) * (1.0 - CONTACT_TOLERANCE);
    const double ddx = blocker->x - px;
    const double ddy = blocker->y - py;
    return ddx * ddx + ddy * ddy < contact * contact;
}

static bool push_blocker(Deposit *dep, Blocker blocker) {
    Blocker *blockers =
        reserve(dep->blockers, &dep->blockers_cap, dep->blockers_len + 1, sizeof *blockers);
    if (blockers == NULL) {
        return false;
    }
    dep->blockers = blockers;
    dep->blockers[dep->blockers_len++] = blocker;
    return true;
}

static bool push_blocked(Deposit *dep, Interval interval) {
    Interval *blocked =
        reserve(dep->blocked, &dep->blocked_cap, dep->blocked_len + 1, sizeof *blocked);
    if (blocked == NULL) {
        return false;
    }
    dep->blocked = blocked;
    dep->blocked[dep->blocked_len++] = interval;
    return true;
}

/* The bodies that could overlap p(R) for some R <= radius_hi, relative to
 * the first support, supports themselves excluded; the floor is one of them
 * for disk-disk rests. */
static bool gather_blockers(Deposit *dep, const Rest *rest, double radius_hi) {
    dep->blockers_len = 0;
    const int first = rest->first;
    const double r1 = dep->radii[first];
    const double x1 = dep->x[first];
    const double y1 = dep->y[first];
    const bool on_floor = rest->second == FLOOR_SUPPORT;
    const double r2 = on_floor ? 0.0 : dep->radii[rest->second];
    const int *candidates = dep->neighbourhood;
    size_t candidate_count = dep->neighbourhood_len;
    if (candidates == NULL) {
        if (!grid_gather(dep, x1, y1, r1 + dep->radius_max + 2.0 * radius_hi)) {
            return false;
        }
        candidates = dep->found;
        candidate_count = dep->found_len;
    }
    if (!on_floor && !push_blocker(dep, (Blocker){0.0, 0.0, -1.0})) {
        return false;
    }
    const double width = dep->box_width;
    for (size_t k = 0; k < candidate_count; k++) {
        const int disk = candidates[k];
        const double rk = dep->radii[disk];
        const double by = dep->y[disk] - y1;
        const double reach1 = r1 + rk + 2.0 * radius_hi;
        if (fabs(by) >= reach1) {
            continue;
        }
        const double base_dx = minimum_image(dep->x[disk] - x1, width);
        for (int image = -1; image <= 1; image++) {
            const double bx = base_dx + image * width;
            if (bx * bx + by * by >= reach1 * reach1) {
                continue;
            }
            /* Distinct disks are at least the sum of radii apart, so a
             * coarse match identifies the supports. */
            if (disk == first && fabs(bx) < 1e-6 && fabs(by) < 1e-6) {
                continue;
            }
            if (!on_floor) {
                const double ox = bx - rest->dx;
                const double oy = by - rest->dy;
                if (disk == rest->second && fabs(ox) < 1e-6 && fabs(oy) < 1e-6) {
                    continue;
                }
                const double reach2 = r2 + rk + 2.0 * radius_hi;
                if (ox * ox + oy * oy >= reach2 * reach2) {
                    continue;
                }
            }
            if (!push_blocker(dep, (Blocker){bx, by, rk})) {
                return false;
            }
        }
    }
    return true;
}

static bool rest_valid_against_blockers(const Deposit *dep, const Rest *rest, double radius) {
    double px, py;
    if (!rest_point(dep, rest, radius, &px, &py) || !rest_is_stable(dep, rest, radius, px)) {
        return false;
    }
    for (size_t k = 0; k < dep->blockers_len; k++) {
        if (blocker_overlaps(dep, rest, &dep->blockers[k], radius, px, py)) {
            return false;
        }
    }
    return true;
}

static void rest_set_range(Rest *rest, double lo, double hi) {
    rest->radius_lo = lo;
    rest->radius_hi = hi;
}

/* The hull of the radii in [lo, hi] for which the supports reach and hold
 * the disk stably, other bodies ignored. False when there are none. */
static bool rest_geometric_radii(const Deposit *dep, const Rest *rest, double lo, double hi,
                                 double *out_lo, double *out_hi) {
    /* Reach and stability change at most once each along R: split there. */
    double splits[5];
    int split_count = 0;
    const double r1 = dep->radii[rest->first];
    if (rest->second == FLOOR_SUPPORT) {
        splits[split_count++] = 0.5 * (dep->y[rest->first] - r1);
    } else {
        const double r2 = dep->radii[rest->second];
        const double dx = rest->dx, dy = rest->dy;
        splits[split_count++] = 0.5 * (sqrt(dx * dx + dy * dy) - r1 - r2);
        /* Radii at which the centre passes right above one support. */
        const double above_first = 2.0 * (r1 - dy - r2);
        if (above_first != 0.0) {
            splits[split_count++] = (r2 * r2 - dx * dx - (r1 - dy) * (r1 - dy)) / above_first;
        }
        const double above_second = 2.0 * (dy + r2 - r1);
        if (above_second != 0.0) {
            splits[split_count++] = (r1 * r1 - dx * dx - (dy + r2) * (dy + r2)) / above_second;
        }
    }
    double bounds[7];
    int bound_count = 0;
    bounds[bound_count++] = lo;
    for (int k = 0; k < split_count; k++) {
        if (splits[k] > lo && splits[k] < hi) {
            bounds[bound_count++] = splits[k];
        }
    }
    bounds[bound_count++] = hi;
    sort_doubles(bounds, bound_count);
    double base_lo = INFINITY, base_hi = -INFINITY;
    for (int k = 0; k + 1 < bound_count; k++) {
        if (bounds[k + 1] > bounds[k] &&
            rest_geometry_holds(dep, rest, 0.5 * (bounds[k] + bounds[k + 1]))) {
            base_lo = fmin(base_lo, bounds[k]);
            base_hi = fmax(base_hi, bounds[k + 1]);
        }
    }
    *out_lo = base_lo;
    *out_hi = base_hi;
    return base_lo <= base_hi;
}

/* Narrows the radii a rest may still serve to those in [lo, hi] it is valid
 * for, given the disks placed so far. Sets *alive to false when no radius is
 * left. Returns false on allocation failure. */
static bool rest_refresh(Deposit *dep, Rest *rest, double lo, double hi, bool *alive) {
    *alive = false;
    lo = fmax(lo, rest->radius_lo);
    hi = fmin(hi, rest->radius_hi);
    if (lo > hi) {
        return true;
    }
    const double eps = 1e-12 * hi;
    if (hi - lo <= eps) {
        if (!gather_blockers(dep, rest, hi)) {
            return false;
        }
        if (rest_valid_against_blockers(dep, rest, lo)) {
            *alive = true;
            rest_set_range(rest, lo, hi);
        }
        return true;
    }

    double base_lo, base_hi;
    if (!rest_geometric_radii(dep, rest, lo, hi, &base_lo, &base_hi)) {
        return true;
    }

    if (!gather_blockers(dep, rest, base_hi)) {
        return false;
    }
    /* Each blocker overlaps p(R) on a union of the pieces between its
     * tangency radii; the sign at a piece's middle classifies the piece. */
    dep->blocked_len = 0;
    const TangencyLine support = support_line(dep, rest);
    for (size_t b = 0; b < dep->blockers_len; b++) {
        const Blocker *blocker = &dep->blockers[b];
        double roots[5];
        int root_count = touching_radii(support, blocker_line(dep, rest, blocker),
                                        dep->radii[rest->first], roots);
        double cuts[7];
        int cut_count = 0;
        cuts[cut_count++] = base_lo;
        for (int k = 0; k < root_count; k++) {
            if (roots[k] > base_lo && roots[k] < base_hi) {
                cuts[cut_count++] = roots[k];
            }
        }
        cuts[cut_count++] = base_hi;
        sort_doubles(cuts, cut_count);
        bool previous_blocked = false;
        for (int k = 0; k + 1 < cut_count; k++) {
            if (!(cuts[k + 1] > cuts[k])) {
                continue;
            }
            const double mid = 0.5 * (cuts[k] + cuts[k + 1]);
            double px, py;
            (void)rest_point(dep, rest, mid, &px, &py);
            const bool blocked = blocker_overlaps(dep, rest, blocker, mid, px, py);
            if (blocked) {
                if (previous_blocked) {
                    dep->blocked[dep->blocked_len - 1].hi = cuts[k + 1];
                } else {
                    if (!push_blocked(dep, (Interval){cuts[k], cuts[k + 1]})) {
                        return false;
                    }
                }
                const Interval *last = &dep->blocked[dep->blocked_len - 1];
                if (last->lo <= base_lo && last->hi >= base_hi) {
                    return true; /* one neighbour covers every radius: useless */
                }
            }
            previous_blocked = blocked;
        }
    }
    if (dep->blocked_len > 1) {
        qsort(dep->blocked, dep->blocked_len, sizeof(Interval), compare_intervals);
    }
    /* Gaps narrower than eps are touching points of two blockers; the
     * endpoints are checked directly below so that an exact fit of the
     * smallest or largest radius left is not lost. */
    double free_lo = INFINITY, free_hi = -INFINITY;
    double covered = base_lo;
    const double gap_eps = 1e-12 * base_hi;
    for (size_t k = 0; k < dep->blocked_len; k++) {
        if (dep->blocked[k].lo > covered + gap_eps) {
            free_lo = fmin(free_lo, covered);
            free_hi = fmax(free_hi, dep->blocked[k].lo);
        }
        covered = fmax(covered, dep->blocked[k].hi);
    }
    if (base_hi > covered + gap_eps) {
        free_lo = fmin(free_lo, covered);
        free_hi = base_hi;
    }
    if (free_lo > base_lo && rest_valid_against_blockers(dep, rest, base_lo)) {
        free_lo = base_lo;
        free_hi = fmax(free_hi, base_lo);
    }
    if (free_hi < base_hi && rest_valid_against_blockers(dep, rest, base_hi)) {
        free_hi = base_hi;
        free_lo = fmin(free_lo, base_hi);
    }
    if (free_lo <= free_hi) {
        *alive = true;
        rest_set_range(rest, free_lo, free_hi);
    }
    return true;
}

/* ---- radius bins of rest entries ----------------------------------------- */

static int bin_of(const Deposit *dep, double radius) {
    if (dep->bin_count == 1) {
        return 0;
    }
    const double position = floor((radius - dep->bin_origin) / dep->bin_width);
    return position < 0.0 ? 0
                          : (position >= dep->bin_count ? dep->bin_count - 1 : (int)position);
}

static double bin_start(const Deposit *dep, int bin) {
    return bin == 0 ? -INFINITY : dep->bin_origin + bin * dep->bin_width;
}

static double bin_end(const Deposit *dep, int bin) {
    return bin == dep->bin_count - 1 ? INFINITY : dep->bin_origin + (bin + 1) * dep->bin_width;
}

/* Lower bound of the resting height over the rest's radii within a bin:
 * the height at the smallest of them, since the centre rises with R. */
static double bin_key(const Deposit *dep, const Rest *rest, int bin) {
    const double radius = fmax(rest->radius_lo, bin_start(dep, bin));
    const double height =
        rest->second == FLOOR_SUPPORT ? radius : rest_height(dep, rest, radius);
    /* Margin so that rounding never lets the bound exceed the true height. */
    return height - 1e-12 * (1.0 + fabs(height));
}

static bool entry_before(const Entry *a, const Entry *b) {
    return a->key < b->key || (a->key == b->key && a->sequence < b->sequence);
}

static bool heap_push(Heap *heap, Entry entry) {
    Entry *items = reserve(heap->items, &heap->cap, heap->len + 1, sizeof *items);
    if (items == NULL) {
        return false;
    }
    heap->items = items;
    size_t k = heap->len++;
    while (k > 0) {
        size_t parent = (k - 1) / 2;
        if (!entry_before(&entry, &items[parent])) {
            break;
        }
        items[k] = items[parent];
        k = parent;
    }
    items[k] = entry;
    return true;
}

static Entry heap_pop(Heap *heap) {
    Entry *items = heap->items;
    Entry top = items[0];
    Entry last = items[--heap->len];
    const size_t len = heap->len;
    size_t k = 0;
    while (len > 0) {
        size_t child = 2 * k + 1;
        if (child >= len) {
            break;
        }
        if (child + 1 < len && entry_before(&items[child + 1], &items[child])) {
            child++;
        }
        if (!entry_before(&items[child], &last)) {
            break;
        }
        items[k] = items[child];
        k = child;
    }
    if (len > 0) {
        items[k] = last;
    }
    return top;
}

static bool set_aside(Deposit *dep, Entry entry) {
    Entry *aside = reserve(dep->aside, &dep->aside_cap, dep->aside_len + 1, sizeof *aside);
    if (aside == NULL) {
        return false;
    }
    dep->aside = aside;
    dep->aside[dep->aside_len++] = entry;
    return true;
}

/* ---- deposition ----------------------------------------------------------- */

/* Files a new rest in every radius bin its radii meet. Later narrowing of
 * its radii leaves the entries valid: bounds only grow tighter, and entries
 * of bins it no longer meets are dropped when they come up. */
static bool add_rest(Deposit *dep, Rest rest, double lo, double hi) {
    rest.sequence = dep->next_sequence++;
    rest.radius_lo = -INFINITY;
    rest.radius_hi = INFINITY;
    rest.useless = false;
    bool alive;
    if (!rest_refresh(dep, &rest, lo, hi, &alive)) {
        return false;
    }
    if (!alive) {
        return true;
    }
    Rest *rests = reserve(dep->rests, &dep->rests_cap, dep->rests_len + 1, sizeof *rests);
    if (rests == NULL) {
        return false;
    }
    dep->rests = rests;
    const size_t index = dep->rests_len++;
    rests[index] = rest;
    for (int bin = bin_of(dep, rest.radius_lo); bin <= bin_of(dep, rest.radius_hi); bin++) {
        Entry entry = {bin_key(dep, &rest, bin), rest.sequence, index};
        if (!heap_push(&dep->bins[bin], entry)) {
            return false;
        }
    }
    return true;
}

/* The rests that the newly placed disk offers to the disks still to come,
 * whose radii lie in [lo, hi]. */
static bool add_rests_of(Deposit *dep, int disk, double lo, double hi) {
    const double r = dep->radii[disk];
    const double xd = dep->x[disk];
    const double yd = dep->y[disk];
    if (!grid_gather(dep, xd, yd, r + dep->radius_max + 2.0 * hi)) {
        return false;
    }
    /* add_rest reuses the gather buffer, so take the neighbours out first. */
    const size_t neighbour_count = dep->found_len;
    int *neighbours = reserve(dep->neighbours, &dep->neighbours_cap, neighbour_count + 1,
                              sizeof *neighbours);
    if (neighbours == NULL) {
        return false;
    }
    dep->neighbours = neighbours;
    if (neighbour_count > 0) {
        memcpy(neighbours, dep->found, neighbour_count * sizeof(int));
    }
    /* Blockers of a rest lie within reach of each support, hence of this
     * disk: the gathered neighbourhood holds them all. */
    dep->neighbourhood = neighbours;
    dep->neighbourhood_len = neighbour_count;
    bool ok = true;
    if (yd - r <= 2.0 * hi) {
        for (int side = 1; ok && side >= -1; side -= 2) {
            ok = add_rest(dep, (Rest){.first = disk, .second = FLOOR_SUPPORT, .side = side}, lo,
                          hi);
        }
    }
    const double width = dep->box_width;
    for (size_t k = 0; ok && k < neighbour_count; k++) {
        const int other = neighbours[k];
        const double reach = r + dep->radii[other] + 2.0 * hi;
        const double dy = dep->y[other] - yd;
        const double base_dx = minimum_image(dep->x[other] - xd, width);
        for (int image = -1; ok && image <= 1; image++) {
            const double dx = base_dx + image * width;
            /* A disk and its own periodic image can carry a disk in a narrow
             * box; one orientation of that pair is enough. */
            if (other == disk && image != 1) {
                continue;
            }
            if (dx == 0.0 || dx * dx + dy * dy > reach * reach) {
                continue;
            }
            Rest rest = dx > 0.0 ? (Rest){.first = disk, .second = other, .dx = dx, .dy = dy}
                                 : (Rest){.first = other, .second = disk, .dx = -dx, .dy = -dy};
            ok = add_rest(dep, rest, lo, hi);
        }
    }
    dep->neighbourhood = NULL;
    dep->neighbourhood_len = 0;
    return ok;
}

static rcdStatus place_disk(Deposit *dep, int disk) {
    const double radius = dep->radii[disk];
    const double lo = dep->suffix_min[disk];
    const double hi = dep->suffix_max[disk];
    const int bin = bin_of(dep, radius);
    Heap *heap = &dep->bins[bin];
    const double slack = 1e-12 * radius;
    bool have_best = false;
    Entry best = {0};
    double best_height = INFINITY, best_x = 0.0;
    dep->aside_len = 0;
    while (heap->len > 0 && !(have_best && heap->items[0].key > best_height)) {
        Entry entry = heap_pop(heap);
        Rest *rest = &dep->rests[entry.rest];
        if (rest->useless || rest->radius_hi < bin_start(dep, bin) - slack ||
            rest->radius_lo > bin_end(dep, bin) + slack) {
            continue; /* for good: radii only narrow */
        }
        /* The bound may have tightened since the entry was filed: requeue
         * it under the tighter one before spending any work on it. */
        const double key = bin_key(dep, rest, bin);
        if (key > entry.key) {
            entry.key = key;
            if (!heap_push(heap, entry)) {
                return RCD_ERR_OUT_OF_MEMORY;
            }
            continue;
        }
        if (radius < rest->radius_lo - slack || radius > rest->radius_hi + slack) {
            if (!set_aside(dep, entry)) {
                return RCD_ERR_OUT_OF_MEMORY;
            }
            continue;
        }
        double px, py;
        bool valid = rest_point(dep, rest, radius, &px, &py) &&
                     rest_is_stable(dep, rest, radius, px) &&
                     rest_clears_floor(dep, rest, radius, py);
        const double x_abs = dep->x[rest->first] + px;
        const double y_abs = dep->y[rest->first] + py;
        if (valid) {
            bool ok;
            valid = position_is_free(dep, x_abs, y_abs, radius, &ok);
            if (!ok) {
                return RCD_ERR_OUT_OF_MEMORY;
            }
        }
        if (valid) {
            if (!have_best || y_abs < best_height ||
                (y_abs == best_height && entry.sequence < best.sequence)) {
                if (have_best && !set_aside(dep, best)) {
                    return RCD_ERR_OUT_OF_MEMORY;
                }
                have_best = true;
                best = entry;
                best_height = y_abs;
                best_x = x_abs;
            } else if (!set_aside(dep, entry)) {
                return RCD_ERR_OUT_OF_MEMORY;
            }
            continue;
        }
        bool alive;
        if (!rest_refresh(dep, rest, lo, hi, &alive)) {
            return RCD_ERR_OUT_OF_MEMORY;
        }
        if (!alive) {
            rest->useless = true;
            continue;
        }
        entry.key = bin_key(dep, rest, bin);
        if (!set_aside(dep, entry)) {
            return RCD_ERR_OUT_OF_MEMORY;
        }
    }
    for (size_t k = 0; k < dep->aside_len; k++) {
        if (!heap_push(heap, dep->aside[k])) {
            return RCD_ERR_OUT_OF_MEMORY;
        }
    }
    if (!have_best) {
        return RCD_ERR_NUMERICAL;
    }
    /* The rest stays: a smaller disk may still fit underneath this one. */
    if (!heap_push(heap, best)) {
        return RCD_ERR_OUT_OF_MEMORY;
    }
    dep->x[disk] = wrap_into_box(best_x, dep->box_width);
    dep->y[disk] = best_height;
    return RCD_OK;
}

static void deposit_free(Deposit *dep) {
    free(dep->suffix_min);
    free(dep->suffix_max);
    free(dep->grid.head);
    free(dep->grid.next);
    if (dep->bins != NULL) {
        for (int bin = 0; bin < dep->bin_count; bin++) {
            free(dep->bins[bin].items);
        }
    }
    free(dep->bins);
    free(dep->rests);
    free(dep->aside);
    free(dep->found);
    free(dep->neighbours);
    free(dep->blockers);
    free(dep->blocked);
}

static rcdStatus deposit_run(Deposit *dep) {
    const int count = dep->count;
    const size_t n = (size_t)count;
    dep->suffix_min = malloc(n * sizeof(double));
    dep->suffix_max = malloc(n * sizeof(double));
    dep->grid.next = malloc(n * sizeof(int));
    if (dep->suffix_min == NULL || dep->suffix_max == NULL || dep->grid.next == NULL) {
        return RCD_ERR_OUT_OF_MEMORY;
    }
    double lo = INFINITY, hi = 0.0;
    for (int k = count - 1; k >= 0; k--) {
        lo = fmin(lo, dep->radii[k]);
        hi = fmax(hi, dep->radii[k]);
        dep->suffix_min[k] = lo;
        dep->suffix_max[k] = hi;
    }
    dep->radius_max = hi;
    dep->bin_count = hi > lo ? RADIUS_BIN_COUNT : 1;
    dep->bin_origin = lo;
    dep->bin_width = (hi - lo) / dep->bin_count;
    dep->bins = calloc((size_t)dep->bin_count, sizeof *dep->bins);
    if (dep->bins == NULL) {
        return RCD_ERR_OUT_OF_MEMORY;
    }

    /* A cell at least one largest diameter wide holds every overlap of a
     * query to its 3x3 neighbourhood; the column count is capped so that a
     * wide, sparse box does not allocate a huge empty grid. */
    Grid *grid = &dep->grid;
    grid->cell_size = 2.0 * hi;
    double columns = floor(dep->box_width / grid->cell_size);
    const double column_cap = 4.0 * (double)count + 16.0;
    grid->columns = (int)fmax(1.0, fmin(columns, column_cap));
    grid->column_width = dep->box_width / grid->columns;
    grid->rows = 4;
    grid->head = malloc((size_t)grid->rows * (size_t)grid->columns * sizeof(int));
    if (grid->head == NULL) {
        return RCD_ERR_OUT_OF_MEMORY;
    }
    for (size_t k = 0; k < (size_t)grid->rows * (size_t)grid->columns; k++) {
        grid->head[k] = -1;
    }

    for (int disk = 0; disk < count; disk++) {
        if (disk == 0) {
            dep->x[0] = 0.0;
            dep->y[0] = dep->radii[0];
        } else {
            rcdStatus status = place_disk(dep, disk);
            if (status != RCD_OK) {
                return status;
            }
        }
        if (!grid_insert(grid, disk, dep->x[disk], dep->y[disk])) {
            return RCD_ERR_OUT_OF_MEMORY;
        }
        if (disk + 1 < count &&
            !add_rests_of(dep, disk, dep->suffix_min[disk + 1], dep->suffix_max[disk + 1])) {
            return RCD_ERR_OUT_OF_MEMORY;
        }
    }
    return RCD_OK;
}

rcdStatus rcdDeposit_Disks(double box_width, int count, const double *radii, double *x,
                           double *y) {
    if (radii == NULL || x == NULL || y == NULL || count < 1 || !isfinite(box_width) ||
        !(box_width > 0.0)) {
        return RCD_ERR_INVALID_ARGUMENT;
    }
    if ((size_t)count > SIZE_MAX / sizeof(Rest)) {
        return RCD_ERR_OUT_OF_MEMORY;
    }
    for (int k = 0; k < count; k++) {
        if (!isfinite(radii[k]) || !(radii[k] > 0.0) || !(2.0 * radii[k] < box_width)) {
            return RCD_ERR_INVALID_ARGUMENT;
        }
    }
    Deposit dep = {.box_width = box_width, .count = count, .radii = radii, .x = x, .y = y};
    rcdStatus status = deposit_run(&dep);
    deposit_free(&dep);
    return status;
}
