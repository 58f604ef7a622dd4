/* One-line error messages of the io modules: "PATH: ACTION: text", with
 * control characters (from file names or library descriptions) flattened. */
#ifndef ROLLCD_IO_MESSAGE_H
#define ROLLCD_IO_MESSAGE_H

#include <stdarg.h>
#include <stddef.h>

/* path and action may be NULL; message may be NULL or capacity 0 (no-op). */
void rcdMessage_Format(char *message, size_t capacity, const char *path, const char *action, const char *format,
                       va_list args);

#endif
