/* Which rollcd produced a result: the release and the source revision. */
#include "cli/commands.h"
#include "rollcd_revision.h"

const char *rcdCli_Version(void) { return ROLLCD_VERSION " (" ROLLCD_SOURCE_REVISION ")"; }
