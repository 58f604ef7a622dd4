/* Which rollcd produced a result: the release and the source revision. */
#include <stdio.h>

#include "cli/commands.h"
#include "rollcd/version.h"

const char *rcdCli_Version(void) {
    static char text[64];
    if (!text[0]) snprintf(text, sizeof text, "%s (%s)", rcdVersion_String(), rcdVersion_SourceRevision());
    return text;
}
