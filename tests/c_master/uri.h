/* fmuResourceLocation URIs of a folder, in the forms masters write them. */
#ifndef MASTER_URI_H
#define MASTER_URI_H

typedef enum {
    URI_STANDARD,      /* file:///C:/a%20b or file:///tmp/a%20b */
    URI_ONE_SLASH,     /* file:/C:/a%20b */
    URI_LOCALHOST,     /* file://localhost/C:/a%20b */
    URI_UNENCODED,     /* file:///C:/a b 100%: a path pasted as it is */
    URI_LOWER_DRIVE,   /* Windows: file:///c:/a%20b */
    URI_ENCODED_COLON, /* Windows: file:///C%3A/a%20b */
    URI_BACKSLASHES,   /* Windows: file:///C:\a%20b */
    URI_FORMS
} UriForm;

extern const char *const URI_FORM_NAMES[URI_FORMS];

/* The URI of absolute path `path` (as absolute_path() writes it) in `form`, malloc'd; NULL if
 * the form does not exist on this platform. */
char *file_uri(const char *path, UriForm form);

#endif
