/* Which rollcd produced a result: the release and the source revision. */
#include "rollcd/version.h"

#include "rollcd_revision.h"

const char *rcdVersion_String(void) { return ROLLCD_VERSION_STRING; }

const char *rcdVersion_SourceRevision(void) { return ROLLCD_SOURCE_REVISION; }
