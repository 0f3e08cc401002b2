#include "uri.h"

#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const URI_FORM_NAMES[URI_FORMS] = {
    "standard", "one slash", "localhost", "unencoded", "lower-case drive", "encoded colon",
    "backslashes",
};

static int keep(unsigned char c, int encode) {
    return !encode || isalnum(c) || strchr("-._~/:", c) != NULL;
}

char *file_uri(const char *path, UriForm form) {
#if defined(_WIN32)
    const int windows = 1;
#else
    const int windows = 0;
#endif
    int has_drive = isalpha((unsigned char)path[0]) && path[1] == ':';
    if (form >= URI_LOWER_DRIVE && !(windows && has_drive)) return NULL;
    const char *prefix = form == URI_ONE_SLASH ? "file:/"
                         : form == URI_LOCALHOST ? "file://localhost/"
                                                 : "file:///";
    const char *rest = path[0] == '/' ? path + 1 : path;
    char *uri = malloc(strlen(prefix) + 3 * strlen(rest) + 3);
    if (!uri) return NULL;
    char *w = uri + sprintf(uri, "%s", prefix);
    int encode = form != URI_UNENCODED;
    for (const char *r = rest; *r; r++) {
        unsigned char c = (unsigned char)*r;
        size_t at = (size_t)(r - rest);
        if (at == 0 && form == URI_LOWER_DRIVE)
            *w++ = (char)tolower(c);
        else if (at == 1 && form == URI_ENCODED_COLON)
            w += sprintf(w, "%%3A");
        else if (c == '/' && form == URI_BACKSLASHES)
            *w++ = '\\';
        else if (keep(c, encode))
            *w++ = (char)c;
        else
            w += sprintf(w, "%%%02X", c);
    }
    *w = '\0';
    return uri;
}
