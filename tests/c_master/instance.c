#include "instance.h"

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void logger(fmi2ComponentEnvironment env, fmi2String name, fmi2Status status,
                   fmi2String category, fmi2String message, ...) {
    Log *log = env;
    char text[sizeof log->last];
    va_list ap;
    va_start(ap, message);
    vsnprintf(text, sizeof text, message ? message : "(NULL)", ap);
    va_end(ap);
    if (!log) return;
    log->messages++;
    if (status >= fmi2Error) log->errors++;
    memcpy(log->last, text, sizeof text);
    if (log->echo)
        fprintf(stderr, "[%d] %s %s: %s\n", (int)status, name ? name : "?",
                category ? category : "", text);
}

void instance_prepare(Instance *in, const Fmu *fmu, int echo) {
    memset(in, 0, sizeof *in);
    in->fmu = fmu;
    in->log.echo = echo;
    in->callbacks.logger = logger;
    in->callbacks.allocateMemory = calloc;
    in->callbacks.freeMemory = free;
    in->callbacks.componentEnvironment = &in->log;
}

int instance_new(Instance *in, const Fmu *fmu, const char *name, const char *uri,
                 const char *guid, int echo) {
    instance_prepare(in, fmu, echo);
    in->c = fmu->instantiate(name, fmi2CoSimulation, guid ? guid : fmu->guid,
                             uri ? uri : fmu->resource_uri, &in->callbacks, fmi2False,
                             fmi2False);
    return in->c ? 0 : -1;
}

void instance_free(Instance *in) {
    if (in->c) in->fmu->freeInstance(in->c);
    in->c = NULL;
}

int instance_ok(Instance *in, fmi2Status status, const char *what) {
    if (status == fmi2OK || status == fmi2Warning) return 0;
    fprintf(stderr, "%s: %s returned status %d: %s\n", in->fmu->model_identifier, what,
            (int)status, in->log.last);
    return -1;
}

int instance_enter_init(Instance *in, double stop) {
    if (instance_ok(in, in->fmu->setupExperiment(in->c, fmi2False, 0.0, 0.0, fmi2True, stop),
                    "fmi2SetupExperiment"))
        return -1;
    return instance_ok(in, in->fmu->enterInitializationMode(in->c),
                       "fmi2EnterInitializationMode");
}

int instance_set_real(Instance *in, const char *name, double x) {
    const Variable *v = fmu_variable(in->fmu, name, VAR_REAL);
    return v ? instance_ok(in, in->fmu->setReal(in->c, &v->vr, 1, &x), name) : -1;
}

int instance_set_integer(Instance *in, const char *name, int x) {
    const Variable *v = fmu_variable(in->fmu, name, VAR_INTEGER);
    return v ? instance_ok(in, in->fmu->setInteger(in->c, &v->vr, 1, &x), name) : -1;
}

int instance_get_real(Instance *in, const char *name, double *x) {
    const Variable *v = fmu_variable(in->fmu, name, VAR_REAL);
    return v ? instance_ok(in, in->fmu->getReal(in->c, &v->vr, 1, x), name) : -1;
}
