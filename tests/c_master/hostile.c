#include "hostile.h"
#include "instance.h"
#include "uri.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define STEP 0.01
#define STEPS 40

static int failures;

static void report(const Fmu *fmu, const char *check, const char *detail, int ok) {
    if (ok)
        printf("ok %s %s\n", fmu->model_identifier, check);
    else {
        printf("FAIL %s %s: %s\n", fmu->model_identifier, check, detail);
        failures++;
    }
    fflush(stdout);
}

static void refused_instantiation(const Fmu *fmu) {
    fmi2Component c = fmu->instantiate("hostile", fmi2CoSimulation, fmu->guid,
                                       fmu->resource_uri, NULL, fmi2False, fmi2False);
    report(fmu, "null_callbacks", "fmi2Instantiate returned an instance", c == NULL);
    if (c) fmu->freeInstance(c);

    Instance in;
    instance_prepare(&in, fmu, 0);
    fmi2CallbackFunctions no_logger = in.callbacks;
    no_logger.logger = NULL;
    c = fmu->instantiate("hostile", fmi2CoSimulation, fmu->guid, fmu->resource_uri, &no_logger,
                         fmi2False, fmi2False);
    report(fmu, "null_logger", "fmi2Instantiate returned an instance", c == NULL);
    if (c) fmu->freeInstance(c);

    int made = instance_new(&in, fmu, "hostile", NULL, "{00000000-0000-0000-0000-000000000000}",
                            0) == 0;
    report(fmu, "wrong_guid",
           made ? "fmi2Instantiate returned an instance" : "refused without logging why",
           !made && in.log.errors > 0);
    instance_free(&in);
}

/* An initialized instance at t = 0 (the plant on its physics model), or -1. */
static int started(Instance *in, const Fmu *fmu) {
    if (instance_new(in, fmu, "hostile", NULL, NULL, 0)) return -1;
    if (instance_enter_init(in, 1e3) ||
        instance_ok(in, fmu->exitInitializationMode(in->c), "fmi2ExitInitializationMode")) {
        instance_free(in);
        return -1;
    }
    return 0;
}

static void nan_step(const Fmu *fmu, const char *check, double t, double h) {
    Instance in;
    if (started(&in, fmu)) {
        report(fmu, check, "could not start an instance", 0);
        return;
    }
    fmi2Status s = fmu->doStep(in.c, t, h, fmi2True);
    char detail[128];
    snprintf(detail, sizeof detail, "fmi2DoStep(%g, %g) returned %d with %u error messages", t, h,
             (int)s, in.log.errors);
    report(fmu, check, detail, s == fmi2Error && in.log.errors > 0);
    instance_free(&in);
}

/* `STEPS` steps from step k0 with inputs that depend on the step only; every output of every
 * step into `out` (STEPS * n values). */
static int run(Instance *in, long k0, const size_t *inputs, size_t nin, const size_t *outputs,
               size_t nout, const double *base, double *out) {
    const Fmu *fmu = in->fmu;
    for (long k = k0; k < k0 + STEPS; k++) {
        for (size_t i = 0; i < nin; i++) {
            double x = base[i] + 0.5 * sin(0.1 * (double)k + (double)i);
            if (instance_ok(in, fmu->setReal(in->c, &fmu->vars[inputs[i]].vr, 1, &x),
                            "fmi2SetReal"))
                return -1;
        }
        if (instance_ok(in, fmu->doStep(in->c, (double)k * STEP, STEP, fmi2True), "fmi2DoStep"))
            return -1;
        for (size_t o = 0; o < nout; o++)
            if (instance_ok(in, fmu->getReal(in->c, &fmu->vars[outputs[o]].vr, 1,
                                             &out[(k - k0) * (long)nout + (long)o]),
                            "fmi2GetReal"))
                return -1;
    }
    return 0;
}

/* Get a state, fly on, set it back and fly the same steps again: the same outputs, bit for bit;
 * and the same through serialize/deserialize. */
static void state_round_trip(const Fmu *fmu) {
    Instance in;
    size_t nin = 0, nout = 0;
    size_t *inputs = fmu_select(fmu, VAR_REAL, "input", &nin);
    size_t *outputs = fmu_select(fmu, VAR_REAL, "output", &nout);
    double *base = calloc(nin + 1, sizeof *base);
    double *first = calloc(STEPS * nout + 1, sizeof *first);
    double *again = calloc(STEPS * nout + 1, sizeof *again);
    fmi2FMUstate state = NULL, restored = NULL;
    fmi2Byte *blob = NULL;
    size_t size = 0;
    const char *why = "could not start an instance";
    int ok = 0;
    if (!base || !first || !again || started(&in, fmu)) goto done;
    why = "a call failed (see stderr)";
    for (size_t i = 0; i < nin; i++)
        if (instance_ok(&in, fmu->getReal(in.c, &fmu->vars[inputs[i]].vr, 1, &base[i]),
                        "fmi2GetReal"))
            goto done;
    if (run(&in, 0, inputs, nin, outputs, nout, base, first) ||
        instance_ok(&in, fmu->getFMUstate(in.c, &state), "fmi2GetFMUstate") ||
        run(&in, STEPS, inputs, nin, outputs, nout, base, first) ||
        instance_ok(&in, fmu->setFMUstate(in.c, state), "fmi2SetFMUstate") ||
        run(&in, STEPS, inputs, nin, outputs, nout, base, again))
        goto done;
    why = "outputs after fmi2SetFMUstate differ from the first run";
    if (memcmp(first, again, STEPS * nout * sizeof *first) != 0) goto done;
    why = "a serialization call failed (see stderr)";
    if (instance_ok(&in, fmu->serializedFMUstateSize(in.c, state, &size),
                    "fmi2SerializedFMUstateSize"))
        goto done;
    blob = malloc(size ? size : 1);
    if (!blob ||
        instance_ok(&in, fmu->serializeFMUstate(in.c, state, blob, size),
                    "fmi2SerializeFMUstate") ||
        instance_ok(&in, fmu->deSerializeFMUstate(in.c, blob, size, &restored),
                    "fmi2DeSerializeFMUstate") ||
        instance_ok(&in, fmu->setFMUstate(in.c, restored), "fmi2SetFMUstate") ||
        run(&in, STEPS, inputs, nin, outputs, nout, base, again))
        goto done;
    why = "outputs after a deserialized state differ from the first run";
    ok = memcmp(first, again, STEPS * nout * sizeof *first) == 0;
done:
    report(fmu, "state_round_trip", why, ok);
    if (in.c) {
        if (state) fmu->freeFMUstate(in.c, &state);
        if (restored) fmu->freeFMUstate(in.c, &restored);
        instance_free(&in);
    }
    free(inputs), free(outputs), free(base), free(first), free(again), free(blob);
}

/* The identified plant (model = 1) reads its model from resources/ when initialized: it flies
 * only if the URI led to the folder. */
static int flies_from(const Fmu *fmu, const char *uri, char *why, size_t why_size) {
    Instance in;
    double altitude = NAN;
    if (instance_new(&in, fmu, "hostile", uri, NULL, 0)) {
        snprintf(why, why_size, "fmi2Instantiate refused %s: %s", uri, in.log.last);
        return 0;
    }
    int ok = instance_enter_init(&in, 1e3) == 0 && instance_set_integer(&in, "model", 1) == 0 &&
             instance_ok(&in, fmu->exitInitializationMode(in.c), "fmi2ExitInitializationMode") ==
                 0 &&
             instance_ok(&in, fmu->doStep(in.c, 0.0, STEP, fmi2True), "fmi2DoStep") == 0 &&
             instance_get_real(&in, "altitude", &altitude) == 0 && isfinite(altitude);
    if (!ok) snprintf(why, why_size, "%s: %s", uri, in.log.last);
    instance_free(&in);
    return ok;
}

static void resource_uris(const Fmu *fmu) {
    char *resources = malloc(strlen(fmu->dir) + sizeof "/resources");
    if (!resources) return;
    sprintf(resources, "%s/resources", fmu->dir);
    for (int form = 0; form < URI_FORMS; form++) {
        char *uri = file_uri(resources, (UriForm)form);
        if (!uri) continue; /* not a form this platform's masters write */
        char check[64], why[1400] = "";
        snprintf(check, sizeof check, "resource_uri(%s)", URI_FORM_NAMES[form]);
        int ok = flies_from(fmu, uri, why, sizeof why);
        report(fmu, check, why, ok);
        if (ok) printf("   %s\n", uri);
        free(uri);
    }
    char *missing = malloc(strlen(fmu->dir) + sizeof "/no such folder");
    if (missing) {
        sprintf(missing, "%s/no such folder", fmu->dir);
        char *uri = file_uri(missing, URI_STANDARD);
        Instance in;
        int made = uri && instance_new(&in, fmu, "hostile", uri, NULL, 0) == 0;
        report(fmu, "resource_uri(missing folder)",
               made ? "fmi2Instantiate accepted a folder that does not exist"
                    : "refused without logging why",
               uri && !made && in.log.errors > 0);
        if (made) instance_free(&in);
        free(uri);
        free(missing);
    }
    free(resources);
}

int hostile(const Fmu *plant, const Fmu *controller) {
    const Fmu *fmus[2] = {plant, controller};
    failures = 0;
    for (int i = 0; i < 2; i++) {
        refused_instantiation(fmus[i]);
        nan_step(fmus[i], "nan_step_size", 0.0, NAN);
        nan_step(fmus[i], "nan_time", NAN, STEP);
        state_round_trip(fmus[i]);
    }
    resource_uris(plant);
    return failures;
}
