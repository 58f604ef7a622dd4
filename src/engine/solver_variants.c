/* The table of NLGS solver variants (solver.variant, docs/MODEL.md
 * "Variants"): one entry each, with its working set's reserve, destroy and
 * memory, so that the world and the step know no variant by name. A new
 * variant is a file with its solve (and working set, if any), a line here
 * and its name in rcdSolverVariant (rollcd.h). */
#include <string.h>

#include "engine/contact_solver_accelerated.h"
#include "engine/contact_solver_coloured.h"
#include "engine/contact_solver_serial.h"
#include "engine/world_internal.h"

typedef struct SolverVariantEntry {
    const char *name;
    void (*solve)(rcdWorld *world, rcdStepStats *stats);
    /* Creates the working set when *workspace is NULL and grows it for
     * that many contacts and bodies; NULL: the variant has none. */
    rcdStatus (*reserve)(void **workspace, int contacts, int bodies);
    void (*destroy)(void *workspace);
    size_t (*memory_bytes)(const void *workspace);
} SolverVariantEntry;

static const SolverVariantEntry variants[RCD_SOLVER_VARIANT_COUNT] = {
    [RCD_SOLVER_SERIAL] = {"serial", rcdContacts_SolveSerial, NULL, NULL, NULL},
    [RCD_SOLVER_COLOURED] = {"coloured", rcdContacts_SolveColoured, rcdColouredSweep_Reserve,
                             rcdColouredSweep_Destroy, rcdColouredSweep_MemoryBytes},
    [RCD_SOLVER_ACCELERATED] = {"accelerated", rcdContacts_SolveAccelerated, rcdAcceleratedSweep_Reserve,
                                rcdAcceleratedSweep_Destroy, rcdAcceleratedSweep_MemoryBytes},
    [RCD_SOLVER_COLOURED_ACCELERATED] = {"coloured-accelerated", rcdContacts_SolveColouredAccelerated,
                                         rcdColouredSweep_Reserve, rcdColouredSweep_Destroy,
                                         rcdColouredSweep_MemoryBytes},
};

/* The world's variant's entry; its def was validated when it was set. */
static const SolverVariantEntry *entry(const rcdWorld *w) { return &variants[w->def.solver_variant]; }

const char *rcdSolverVariant_String(rcdSolverVariant variant) {
    const int v = (int)variant; /* through int: an enum without negative values may be unsigned */
    return v >= 0 && v < (int)RCD_SOLVER_VARIANT_COUNT ? variants[v].name : NULL;
}

bool rcdSolverVariant_FromString(const char *name, rcdSolverVariant *variant) {
    for (int v = 0; v < (int)RCD_SOLVER_VARIANT_COUNT; v++)
        if (strcmp(name, variants[v].name) == 0) {
            *variant = (rcdSolverVariant)v;
            return true;
        }
    return false;
}

void rcdContacts_Solve(rcdWorld *w, rcdStepStats *stats) { entry(w)->solve(w, stats); }

rcdStatus rcdSolverWorkspace_Reserve(rcdWorld *w, int contacts) {
    const SolverVariantEntry *e = entry(w);
    return e->reserve ? e->reserve(&w->solver_workspace, contacts, w->body_count) : RCD_OK;
}

void rcdSolverWorkspace_Free(rcdWorld *w) {
    const SolverVariantEntry *e = entry(w);
    if (e->destroy) e->destroy(w->solver_workspace);
    w->solver_workspace = NULL;
}

size_t rcdSolverWorkspace_MemoryBytes(const rcdWorld *w) {
    const SolverVariantEntry *e = entry(w);
    return e->memory_bytes ? e->memory_bytes(w->solver_workspace) : 0;
}
