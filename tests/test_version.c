/* The version: the library's release is its headers' (what a program
 * compiled against them can compare), the three numbers spell the string,
 * and the revision is a commit or says it is unknown. */
#include <stdio.h>
#include <string.h>

#include "check.h"
#include "rollcd/all.h"

int main(void) {
    CHECK(strcmp(rcdVersion_String(), ROLLCD_VERSION_STRING) == 0);
    char spelled[32];
    snprintf(spelled, sizeof spelled, "%d.%d.%d", ROLLCD_VERSION_MAJOR, ROLLCD_VERSION_MINOR, ROLLCD_VERSION_PATCH);
    CHECK(strcmp(spelled, ROLLCD_VERSION_STRING) == 0);
    CHECK(ROLLCD_VERSION_NUMBER == ROLLCD_VERSION_MAJOR * 10000 + ROLLCD_VERSION_MINOR * 100 + ROLLCD_VERSION_PATCH);
    const char *revision = rcdVersion_SourceRevision();
    CHECK(revision != NULL);
    if (revision && strcmp(revision, "unknown") != 0) {
        size_t hex = strspn(revision, "0123456789abcdef");
        CHECK(hex == 12);
        CHECK(revision[hex] == '\0' || strcmp(revision + hex, "-modified") == 0);
    }
    return check_report("test_version");
}
