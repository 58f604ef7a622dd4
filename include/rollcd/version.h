/* Which rollcd this is. The macros are the headers' release, the functions
 * the library's: a program compiled against one release and run with
 * another can tell (compare ROLLCD_VERSION_STRING with rcdVersion_String()).
 * CMakeLists.txt reads the release from this file: change it here alone. */
#ifndef ROLLCD_VERSION_H
#define ROLLCD_VERSION_H

#ifdef __cplusplus
extern "C" {
#endif

#define ROLLCD_VERSION_MAJOR 0
#define ROLLCD_VERSION_MINOR 2
#define ROLLCD_VERSION_PATCH 0
#define ROLLCD_VERSION_STRING "0.2.0"
/* One number that grows with each release, for #if comparisons. */
#define ROLLCD_VERSION_NUMBER (ROLLCD_VERSION_MAJOR * 10000 + ROLLCD_VERSION_MINOR * 100 + ROLLCD_VERSION_PATCH)

/* The library's release, "MAJOR.MINOR.PATCH". */
const char *rcdVersion_String(void);
/* The source revision the library was built from: the git commit (12 hex
 * digits), with "-modified" when its sources differed from that commit,
 * or "unknown" outside a git checkout. */
const char *rcdVersion_SourceRevision(void);

#ifdef __cplusplus
}
#endif

#endif
