/* The contact law's formulas, written once for one contact and for four
 * lanes of contacts (no include guard: included once per instantiation).
 *
 * The law is the article's: Signorini for the normal impulse r_n >= 0,
 * Coulomb's |r_t| <= mu_s r_n and the rolling law |m| <= mu_r l r_n with
 * l = R_i + R_j (docs/MODEL.md). contact_law.h instantiates these for
 * double (the scalar kernel, the residual, the stored-problem solver);
 * contact_kernel_wide.c instantiates them for its four-lane vectors. Written
 * once, the two kernels do the same IEEE operations in the same order, which
 * is what makes the wide kernel's results the scalar one's bit for bit
 * (tests/test_solver_wide.c); a new law, or a change of this one, is made
 * here.
 *
 * The includer defines:
 *   LAW_REAL              the number type (double, or a vector of doubles)
 *   LAW_FN(name)          the name of this instantiation's function `name`
 *   LAW_SELECT(m, a, b)   a where the comparison m holds, else b; a and b
 *                         are plain values (no side effects)
 *   LAW_ABS(x)            |x|
 *   LAW_CONSTANT(x)       the number x as a LAW_REAL
 *   LAW_MASK              the type of a comparison of two LAW_REALs
 * Comparisons and their & are written as C operators, which mean the same,
 * lane by lane, for gcc's vector types. The parameters are undefined again
 * at the end of this file. */

/* value clamped to [-bound, bound], tested in this order (a NaN stays a
 * NaN; an infinite bound leaves any number as it is). */
static inline RCD_ALWAYS_INLINE LAW_REAL LAW_FN(clamp)(LAW_REAL value, LAW_REAL bound) {
    return LAW_SELECT(value > bound, bound, LAW_SELECT(value < -bound, -bound, value));
}

/* The sliding threshold mu_s r_n and the rolling threshold mu_r l r_n. An
 * infinite coefficient (sliding or rolling inhibited) has an infinite
 * threshold at any r_n: inf * 0 would be NaN. */
static inline RCD_ALWAYS_INLINE LAW_REAL LAW_FN(sliding_threshold)(LAW_REAL mu_s, LAW_REAL normal) {
    return LAW_SELECT(LAW_ABS(mu_s) == LAW_CONSTANT(INFINITY), LAW_CONSTANT(INFINITY), mu_s * normal);
}

static inline RCD_ALWAYS_INLINE LAW_REAL LAW_FN(rolling_threshold)(LAW_REAL mu_r, LAW_REAL lever, LAW_REAL normal) {
    return LAW_SELECT(LAW_ABS(mu_r) == LAW_CONSTANT(INFINITY), LAW_CONSTANT(INFINITY), mu_r * lever * normal);
}

/* Whether an impulse component is at its threshold: sliding or rolling. A
 * threshold of 0 counts (r_n > 0 with mu = 0); an infinite one never does. */
static inline RCD_ALWAYS_INLINE LAW_MASK LAW_FN(at_threshold)(LAW_REAL impulse, LAW_REAL threshold) {
    return (LAW_ABS(threshold) < LAW_CONSTANT(INFINITY)) & (LAW_ABS(impulse) >= threshold);
}

/* Signorini with the normal row decoupled (w_nt = w_nm = 0): the normal
 * impulse that closes the contact, admissible (the contact closed) only
 * where it is > 0. */
static inline RCD_ALWAYS_INLINE LAW_REAL LAW_FN(signorini_impulse)(LAW_REAL w_nn, LAW_REAL free_n) {
    return -free_n / w_nn;
}

/* The projection onto the admissible set: r_n >= 0 (NaN to 0), then r_t and
 * m clamped to their thresholds at that r_n. */
static inline RCD_ALWAYS_INLINE void LAW_FN(project)(LAW_REAL mu_s, LAW_REAL mu_r, LAW_REAL lever, LAW_REAL *normal,
                                                     LAW_REAL *tangential, LAW_REAL *rolling) {
    const LAW_REAL n = LAW_SELECT(*normal > LAW_CONSTANT(0.0), *normal, LAW_CONSTANT(0.0));
    *normal = n;
    *tangential = LAW_FN(clamp)(*tangential, LAW_FN(sliding_threshold)(mu_s, n));
    *rolling = LAW_FN(clamp)(*rolling, LAW_FN(rolling_threshold)(mu_r, lever, n));
}

/* The box problem of (r_t, m) (contact_law.h): minimise
 * 1/2 x^T W x + b^T x over |x_t| <= B_t, |x_m| <= B_m, W = [[a, c], [c, d]]
 * symmetric positive definite, b = (b_t, b_m). First the unconstrained
 * minimiser: the answer wherever it lies in the box (a sticking,
 * non-rolling contact). */
static inline RCD_ALWAYS_INLINE void LAW_FN(box_free)(LAW_REAL a, LAW_REAL c, LAW_REAL d, LAW_REAL bt, LAW_REAL bm,
                                                      LAW_REAL *xt, LAW_REAL *xm) {
    const LAW_REAL det = a * d - c * c;
    *xt = (c * bm - d * bt) / det;
    *xm = (c * bt - a * bm) / det;
}

/* A candidate with one component held at sign times its bound (hold_t: the
 * tangential one, else the rolling one) and the other the 1D minimiser
 * clamped to its box. Returns the candidate's violation: how far the held
 * component's velocity pushes it back inside (x = +B needs y <= 0, x = -B
 * needs y >= 0), over its diagonal entry; 0 for the solution. */
static inline RCD_ALWAYS_INLINE LAW_REAL LAW_FN(box_candidate)(int hold_t, LAW_REAL sign, LAW_REAL a, LAW_REAL c,
                                                               LAW_REAL d, LAW_REAL bt, LAW_REAL bm, LAW_REAL Bt,
                                                               LAW_REAL Bm, LAW_REAL *xt, LAW_REAL *xm) {
    LAW_REAL held_velocity;
    if (hold_t) {
        *xt = sign * Bt;
        *xm = LAW_FN(clamp)(-(bm + c * *xt) / d, Bm);
        held_velocity = a * *xt + c * *xm + bt;
    } else {
        *xm = sign * Bm;
        *xt = LAW_FN(clamp)(-(bt + c * *xm) / a, Bt);
        held_velocity = c * *xt + d * *xm + bm;
    }
    const LAW_REAL pushed = sign * held_velocity;
    return LAW_SELECT(pushed > LAW_CONSTANT(0.0), pushed, LAW_CONSTANT(0.0)) / (hold_t ? a : d);
}

/* |r|^2 with the torque impulse over the lever, so that all three
 * components are impulses: the stopping rule's norm. */
static inline RCD_ALWAYS_INLINE LAW_REAL LAW_FN(impulse_norm2)(LAW_REAL normal, LAW_REAL tangential, LAW_REAL rolling,
                                                               LAW_REAL inv_lever) {
    return normal * normal + tangential * tangential + rolling * rolling * inv_lever * inv_lever;
}

#undef LAW_REAL
#undef LAW_MASK
#undef LAW_FN
#undef LAW_SELECT
#undef LAW_ABS
#undef LAW_CONSTANT
