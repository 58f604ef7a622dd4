/* rollcd run configuration: INI files (libinih) with command-line
 * overrides, every key typed, ranged and documented (docs/CONFIG.md). */
#ifndef ROLLCD_CONFIG_H
#define ROLLCD_CONFIG_H

#include <stddef.h>
#include <stdio.h>

#include "rollcd/lab.h"
#include "rollcd/rollcd.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct rcdConfig {
    rcdPackingDef packing;
    rcdWorldDef world;  /* solver settings and coefficients */
    rcdShearDef shear;
    double sample_strain;     /* strain between measurements (time series, averages) */
    double snapshot_strain;   /* strain between stored snapshots; 0: only the last */
    double pdf_strain;        /* strain between frames pooled into the force PDFs */
    char preset[32];          /* the preset applied first, "" for none */
} rcdConfig;

rcdConfig rcdDefaultConfig(void);

/* Messages are one line, naming the file, line and key where there is one.
 * All these return RCD_ERR_INVALID_ARGUMENT on bad input. */
rcdStatus rcdConfig_ApplyPreset(rcdConfig *config, const char *name, char *message, size_t capacity);
rcdStatus rcdConfig_LoadFile(rcdConfig *config, const char *path, char *message, size_t capacity);
/* "section.key=value", as given to --set. */
rcdStatus rcdConfig_Set(rcdConfig *config, const char *assignment, char *message, size_t capacity);
/* Cross-key checks (the box fits the disks, the steady window, ...). */
rcdStatus rcdConfig_Validate(const rcdConfig *config, char *message, size_t capacity);
/* The fully resolved configuration as INI, every key with its value. */
rcdStatus rcdConfig_Print(const rcdConfig *config, FILE *out);
/* Markdown table of every key: section, key, default, unit, meaning. */
void rcdConfig_PrintReference(FILE *out);

#ifdef __cplusplus
}
#endif

#endif
