#if !defined(_WIN32)
#define _XOPEN_SOURCE 700 /* realpath */
#endif

#include "platform.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(_WIN32)
#include <windows.h>

void *library_open(const char *path, char *why, size_t why_size) {
    /* LoadLibrary wants backslashes. */
    char *native = malloc(strlen(path) + 1);
    if (!native) return NULL;
    strcpy(native, path);
    for (char *p = native; *p; p++)
        if (*p == '/') *p = '\\';
    HMODULE h = LoadLibraryA(native);
    if (!h) snprintf(why, why_size, "LoadLibrary error %lu", (unsigned long)GetLastError());
    free(native);
    return (void *)h;
}

void *library_symbol(void *library, const char *name) {
    FARPROC f = GetProcAddress((HMODULE)library, name);
    void *p;
    memcpy(&p, &f, sizeof p);
    return p;
}

void library_close(void *library) { FreeLibrary((HMODULE)library); }

char *absolute_path(const char *path) {
    DWORD n = GetFullPathNameA(path, 0, NULL, NULL);
    char *out = n ? malloc(n) : NULL;
    if (!out || GetFullPathNameA(path, n, out, NULL) == 0 ||
        GetFileAttributesA(out) == INVALID_FILE_ATTRIBUTES) {
        free(out);
        return NULL;
    }
    for (char *p = out; *p; p++)
        if (*p == '\\') *p = '/';
    size_t len = strlen(out);
    if (len > 3 && out[len - 1] == '/') out[len - 1] = '\0';
    return out;
}

#else
#include <dlfcn.h>

void *library_open(const char *path, char *why, size_t why_size) {
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) snprintf(why, why_size, "%s", dlerror());
    return h;
}

void *library_symbol(void *library, const char *name) { return dlsym(library, name); }

void library_close(void *library) { dlclose(library); }

char *absolute_path(const char *path) { return realpath(path, NULL); }
#endif
