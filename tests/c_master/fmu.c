#include "fmu.h"
#include "platform.h"
#include "uri.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#if defined(_WIN32)
const char *const FMU_PLATFORM = "win64";
static const char *const EXTENSION = ".dll";
#elif defined(__APPLE__)
const char *const FMU_PLATFORM = "darwin64";
static const char *const EXTENSION = ".dylib";
#else
const char *const FMU_PLATFORM = "linux64";
static const char *const EXTENSION = ".so";
#endif

/* Every function of the FMI 2.0 Co-Simulation API: a master may call any of them. */
static const char *const FUNCTIONS[] = {
    "fmi2GetTypesPlatform", "fmi2GetVersion", "fmi2SetDebugLogging", "fmi2Instantiate",
    "fmi2FreeInstance", "fmi2SetupExperiment", "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode", "fmi2Terminate", "fmi2Reset", "fmi2GetReal", "fmi2GetInteger",
    "fmi2GetBoolean", "fmi2GetString", "fmi2SetReal", "fmi2SetInteger", "fmi2SetBoolean",
    "fmi2SetString", "fmi2GetFMUstate", "fmi2SetFMUstate", "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize", "fmi2SerializeFMUstate", "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative", "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives", "fmi2DoStep", "fmi2CancelStep", "fmi2GetStatus",
    "fmi2GetRealStatus", "fmi2GetIntegerStatus", "fmi2GetBooleanStatus", "fmi2GetStringStatus",
};

static char *dup_range(const char *s, size_t n) {
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

static char *concat(const char *a, const char *b, const char *c) {
    size_t na = strlen(a), nb = strlen(b), nc = strlen(c);
    char *s = malloc(na + nb + nc + 1);
    if (s) {
        memcpy(s, a, na);
        memcpy(s + na, b, nb);
        memcpy(s + na + nb, c, nc + 1);
    }
    return s;
}

static char *read_file(const char *path) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 1 << 16, len = 0, got;
    char *buf = malloc(cap + 1);
    while (buf && (got = fread(buf + len, 1, cap - len, f)) > 0) {
        len += got;
        if (len == cap) {
            char *bigger = realloc(buf, 2 * cap + 1);
            if (!bigger) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = bigger;
            cap *= 2;
        }
    }
    fclose(f);
    if (buf) buf[len] = '\0';
    return buf;
}

/* Replaces the five predefined XML entities in place. */
static void xml_unescape(char *s) {
    static const char *const ent[][2] = {
        {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}};
    char *w = s;
    for (const char *r = s; *r;) {
        size_t i, n = sizeof ent / sizeof ent[0];
        for (i = 0; i < n; i++) {
            size_t len = strlen(ent[i][0]);
            if (strncmp(r, ent[i][0], len) == 0) {
                *w++ = ent[i][1][0];
                r += len;
                break;
            }
        }
        if (i == n) *w++ = *r++;
    }
    *w = '\0';
}

/* The value of attribute `key` of the tag starting at `tag` (just after its name), or NULL.
 * Walks the attributes one by one, so a key inside another attribute's value never matches. */
static char *attribute(const char *tag, const char *key) {
    const char *p = tag;
    size_t klen = strlen(key);
    for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') p++;
        if (*p == '\0' || *p == '>' || *p == '/') return NULL;
        const char *k = p;
        while (*p && *p != '=' && *p != ' ' && *p != '>') p++;
        size_t n = (size_t)(p - k);
        while (*p == ' ') p++;
        if (*p != '=') return NULL;
        p++;
        while (*p == ' ') p++;
        char quote = *p;
        if (quote != '"' && quote != '\'') return NULL;
        const char *v = ++p;
        while (*p && *p != quote) p++;
        if (!*p) return NULL;
        if (n == klen && strncmp(k, key, n) == 0) {
            char *value = dup_range(v, (size_t)(p - v));
            if (value) xml_unescape(value);
            return value;
        }
        p++;
    }
}

/* The tag after `<name` (the character after the name must end it), or NULL. */
static const char *find_tag(const char *from, const char *name) {
    size_t n = strlen(name);
    for (const char *p = from; (p = strchr(p, '<')) != NULL; p++) {
        if (strncmp(p + 1, name, n) == 0) {
            char c = p[1 + n];
            if (c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '>' || c == '/')
                return p + 1 + n;
        }
    }
    return NULL;
}

static VarType type_of(const char *element) {
    static const struct {
        const char *name;
        VarType type;
    } types[] = {{"Real", VAR_REAL}, {"Integer", VAR_INTEGER},
                 {"Enumeration", VAR_INTEGER}, /* read and set with fmi2Get/SetInteger */
                 {"Boolean", VAR_BOOLEAN}, {"String", VAR_STRING}};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++) {
        size_t n = strlen(types[i].name);
        if (strncmp(element, types[i].name, n) == 0 && strchr(" \t\r\n/>", element[n]))
            return types[i].type;
    }
    return VAR_OTHER;
}

static int read_description(Fmu *fmu, const char *xml) {
    const char *root = find_tag(xml, "fmiModelDescription");
    const char *cs = find_tag(xml, "CoSimulation");
    if (!root || !cs) {
        fprintf(stderr, "%s: no fmiModelDescription or CoSimulation element\n", fmu->dir);
        return -1;
    }
    fmu->guid = attribute(root, "guid");
    fmu->model_identifier = attribute(cs, "modelIdentifier");
    if (!fmu->guid || !fmu->model_identifier) {
        fprintf(stderr, "%s: no guid or modelIdentifier\n", fmu->dir);
        return -1;
    }
    size_t cap = 0;
    for (const char *sv = xml; (sv = find_tag(sv, "ScalarVariable")) != NULL;) {
        const char *body = strchr(sv, '>');
        const char *element = body ? strchr(body, '<') : NULL;
        char *vr = attribute(sv, "valueReference");
        char *name = attribute(sv, "name");
        char *causality = attribute(sv, "causality");
        if (!element || !vr || !name) {
            fprintf(stderr, "%s: a ScalarVariable without name, valueReference or type\n",
                    fmu->dir);
            free(vr), free(name), free(causality);
            return -1;
        }
        if (fmu->nvars == cap) {
            cap = cap ? 2 * cap : 64;
            Variable *bigger = realloc(fmu->vars, cap * sizeof *bigger);
            if (!bigger) return -1;
            fmu->vars = bigger;
        }
        Variable *v = &fmu->vars[fmu->nvars++];
        v->name = name;
        v->causality = causality ? causality : dup_range("local", 5);
        v->vr = (fmi2ValueReference)strtoul(vr, NULL, 10);
        v->type = type_of(element + 1);
        free(vr);
        sv = element;
    }
    return 0;
}

int fmu_load(Fmu *fmu, const char *dir) {
    memset(fmu, 0, sizeof *fmu);
    fmu->dir = absolute_path(dir);
    if (!fmu->dir) {
        fprintf(stderr, "%s: no such folder\n", dir);
        return -1;
    }
    char *md_path = concat(fmu->dir, "/", "modelDescription.xml");
    char *xml = md_path ? read_file(md_path) : NULL;
    if (!xml) fprintf(stderr, "cannot read %s\n", md_path ? md_path : dir);
    int rc = xml ? read_description(fmu, xml) : -1;
    free(xml);
    free(md_path);
    if (rc) return -1;

    char *resources = concat(fmu->dir, "/", "resources");
    fmu->resource_uri = resources ? file_uri(resources, URI_STANDARD) : NULL;
    free(resources);
    char *folder = concat("/binaries/", FMU_PLATFORM, "/");
    char *file = concat(fmu->model_identifier, EXTENSION, "");
    char *base = folder ? concat(fmu->dir, folder, "") : NULL;
    char *binary = base && file ? concat(base, file, "") : NULL;
    free(folder), free(file), free(base);
    if (!binary || !fmu->resource_uri) return -1;
    char why[512] = "";
    fmu->library = library_open(binary, why, sizeof why);
    if (!fmu->library) {
        fprintf(stderr, "cannot load %s: %s\n", binary, why);
        free(binary);
        return -1;
    }
    free(binary);

    int missing = 0;
    for (size_t i = 0; i < sizeof FUNCTIONS / sizeof FUNCTIONS[0]; i++) {
        if (!library_symbol(fmu->library, FUNCTIONS[i])) {
            fprintf(stderr, "%s does not export %s\n", fmu->model_identifier, FUNCTIONS[i]);
            missing++;
        }
    }
    if (missing) return -1;
#define RESOLVE(field, name) *(void **)&fmu->field = library_symbol(fmu->library, name)
    RESOLVE(instantiate, "fmi2Instantiate");
    RESOLVE(freeInstance, "fmi2FreeInstance");
    RESOLVE(setupExperiment, "fmi2SetupExperiment");
    RESOLVE(enterInitializationMode, "fmi2EnterInitializationMode");
    RESOLVE(exitInitializationMode, "fmi2ExitInitializationMode");
    RESOLVE(terminate, "fmi2Terminate");
    RESOLVE(getReal, "fmi2GetReal");
    RESOLVE(setReal, "fmi2SetReal");
    RESOLVE(getInteger, "fmi2GetInteger");
    RESOLVE(setInteger, "fmi2SetInteger");
    RESOLVE(getFMUstate, "fmi2GetFMUstate");
    RESOLVE(setFMUstate, "fmi2SetFMUstate");
    RESOLVE(freeFMUstate, "fmi2FreeFMUstate");
    RESOLVE(serializedFMUstateSize, "fmi2SerializedFMUstateSize");
    RESOLVE(serializeFMUstate, "fmi2SerializeFMUstate");
    RESOLVE(deSerializeFMUstate, "fmi2DeSerializeFMUstate");
    RESOLVE(doStep, "fmi2DoStep");
#undef RESOLVE
    return 0;
}

void fmu_unload(Fmu *fmu) {
    if (fmu->library) library_close(fmu->library);
    for (size_t i = 0; i < fmu->nvars; i++) {
        free(fmu->vars[i].name);
        free(fmu->vars[i].causality);
    }
    free(fmu->vars);
    free(fmu->dir);
    free(fmu->resource_uri);
    free(fmu->guid);
    free(fmu->model_identifier);
    memset(fmu, 0, sizeof *fmu);
}

const Variable *fmu_variable(const Fmu *fmu, const char *name, VarType type) {
    for (size_t i = 0; i < fmu->nvars; i++) {
        if (strcmp(fmu->vars[i].name, name) == 0 && fmu->vars[i].type == type)
            return &fmu->vars[i];
    }
    fprintf(stderr, "%s has no variable %s of the expected type\n", fmu->model_identifier, name);
    return NULL;
}

size_t *fmu_select(const Fmu *fmu, VarType type, const char *causality, size_t *count) {
    size_t *out = malloc((fmu->nvars ? fmu->nvars : 1) * sizeof *out);
    *count = 0;
    for (size_t i = 0; out && i < fmu->nvars; i++) {
        if (fmu->vars[i].type == type && strcmp(fmu->vars[i].causality, causality) == 0)
            out[(*count)++] = i;
    }
    if (out && *count == 0) {
        free(out);
        out = NULL;
    }
    return out;
}
