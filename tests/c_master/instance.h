/* An FMU instance with a logger of its own that counts and keeps what the FMU reported. */
#ifndef MASTER_INSTANCE_H
#define MASTER_INSTANCE_H

#include "fmu.h"

typedef struct {
    int echo;              /* print every message to stderr */
    unsigned errors;       /* messages with status fmi2Error or fmi2Fatal */
    unsigned messages;
    char last[1024];
} Log;

typedef struct {
    const Fmu *fmu;
    fmi2Component c;
    Log log;
    fmi2CallbackFunctions callbacks;
} Instance;

/* Fills `in` with its log and callbacks, without instantiating. */
void instance_prepare(Instance *in, const Fmu *fmu, int echo);
/* instance_prepare, then fmi2Instantiate (Co-Simulation, logging off); 0 if it returned an
 * instance. `uri` and `guid` NULL mean the FMU's own. */
int instance_new(Instance *in, const Fmu *fmu, const char *name, const char *uri,
                 const char *guid, int echo);
void instance_free(Instance *in);

/* setupExperiment(0, stop) and enterInitializationMode. */
int instance_enter_init(Instance *in, double stop);
int instance_set_real(Instance *in, const char *name, double x);
int instance_set_integer(Instance *in, const char *name, int x);
int instance_get_real(Instance *in, const char *name, double *x);
/* 0 for fmi2OK or fmi2Warning (the FMU logged the warning); otherwise reports the status on
 * stderr with the FMU's last message. */
int instance_ok(Instance *in, fmi2Status status, const char *what);

#endif
