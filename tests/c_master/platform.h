/* What differs between Windows and POSIX for a master: loading a library, absolute paths. */
#ifndef MASTER_PLATFORM_H
#define MASTER_PLATFORM_H

#include <stddef.h>

/* The library at `path`, or NULL with the reason in `why`. */
void *library_open(const char *path, char *why, size_t why_size);
void *library_symbol(void *library, const char *name);
void library_close(void *library);

/* The absolute path of an existing file or folder, with `/` separators (Windows: `C:/dir`),
 * malloc'd; NULL if it does not exist. */
char *absolute_path(const char *path);

#endif
