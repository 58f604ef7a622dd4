#include "io/message.h"

#include <stdio.h>

void rcdMessage_Format(char *message, size_t capacity, const char *path, const char *action, const char *format,
                       va_list args) {
    if (!message || capacity == 0) return;
    size_t used = 0;
    message[0] = '\0';
    const char *prefixes[2] = {path, action};
    for (int k = 0; k < 2; k++) {
        if (!prefixes[k] || used >= capacity) continue;
        const int n = snprintf(message + used, capacity - used, "%s: ", prefixes[k]);
        used += n < 0 ? 0 : (size_t)n;
    }
    if (used < capacity) vsnprintf(message + used, capacity - used, format, args);
    for (char *p = message; *p; p++) {
        if (*p == '\n' || *p == '\r' || *p == '\t') *p = ' ';
        else if ((unsigned char)*p < 0x20 || *p == 0x7f) *p = '?';
    }
}

void rcdMessage_Say(char *message, size_t capacity, const char *format, ...) {
    va_list args;
    va_start(args, format);
    rcdMessage_Format(message, capacity, NULL, NULL, format, args);
    va_end(args);
}
