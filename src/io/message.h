/* The one formatter of rollcd's one-line error messages (configuration,
 * files, figures, studies): "PATH: ACTION: text", kept on one line whatever
 * a file name, value or library description holds: a newline, return or
 * tab becomes a space, any other control character (and DEL) a '?', so that
 * nothing reaches a terminal as a control sequence (docs/ROBUSTNESS.md). */
#ifndef ROLLCD_IO_MESSAGE_H
#define ROLLCD_IO_MESSAGE_H

#include <stdarg.h>
#include <stddef.h>

/* path and action may be NULL; message may be NULL or capacity 0 (no-op). */
void rcdMessage_Format(char *message, size_t capacity, const char *path, const char *action, const char *format,
                       va_list args);
/* The same with the arguments inline, no path or action. */
void rcdMessage_Say(char *message, size_t capacity, const char *format, ...) __attribute__((format(printf, 3, 4)));

#endif
