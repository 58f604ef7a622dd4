/* The four-lane vectors of the coloured sweeps' wide kernel
 * (contact_kernel_wide.c) and the contact law instantiated on them, apart so
 * that tests/test_contact_law.c checks the very instantiation the kernel
 * uses. gcc's vector extensions; no contraction into fused multiply-adds
 * (-ffp-contract=off), so that each lane does the scalar operations. */
#ifndef ROLLCD_ENGINE_CONTACT_LAW_LANES_H
#define ROLLCD_ENGINE_CONTACT_LAW_LANES_H

#include <stdint.h>

#include "engine/contact_law.h"

/* The helpers below take and return 32-byte vectors; gcc warns that their
 * calling convention differs with and without AVX, which cannot matter for
 * static functions that are always inlined. */
#pragma GCC diagnostic ignored "-Wpsabi"

typedef double d4 __attribute__((vector_size(32)));
typedef long long m4 __attribute__((vector_size(32)));

static inline RCD_ALWAYS_INLINE d4 select4(m4 mask, d4 yes, d4 no) { return (d4)(((m4)yes & mask) | ((m4)no & ~mask)); }

static inline RCD_ALWAYS_INLINE d4 abs4(d4 x) {
    const m4 magnitude = {INT64_MAX, INT64_MAX, INT64_MAX, INT64_MAX};
    return (d4)((m4)x & magnitude);
}

static inline RCD_ALWAYS_INLINE d4 splat4(double x) { return (d4){x, x, x, x}; }

/* The contact law, four lanes at a time: the very formulas of the scalar
 * kernel (contact_law_formulas.h), on vectors, named law4_NAME. */
#define LAW_REAL d4
#define LAW_MASK m4
#define LAW_FN(name) law4_##name
#define LAW_SELECT(mask, yes, no) select4((mask), (yes), (no))
#define LAW_ABS(x) abs4(x)
#define LAW_CONSTANT(x) splat4(x)
#include "engine/contact_law_formulas.h"


#endif
