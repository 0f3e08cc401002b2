/* One FMU unpacked in a folder: its modelDescription.xml read, its binary for this platform
 * loaded and every FMI 2.0 function resolved. Value references come from the XML by name. */
#ifndef MASTER_FMU_H
#define MASTER_FMU_H

#include "fmi2.h"

typedef enum { VAR_REAL, VAR_INTEGER, VAR_BOOLEAN, VAR_STRING, VAR_OTHER } VarType;

typedef struct {
    char *name;
    char *causality; /* as in the XML; "local" when absent */
    fmi2ValueReference vr;
    VarType type;
} Variable;

typedef struct {
    char *dir;          /* absolute path of the unpacked folder */
    char *resource_uri; /* file URI of its resources/ folder, percent-encoded */
    char *guid;
    char *model_identifier;
    Variable *vars;
    size_t nvars;
    void *library;
    fmi2InstantiateTYPE instantiate;
    fmi2FreeInstanceTYPE freeInstance;
    fmi2SetupExperimentTYPE setupExperiment;
    fmi2ComponentTYPE enterInitializationMode, exitInitializationMode, terminate;
    fmi2GetRealTYPE getReal;
    fmi2SetRealTYPE setReal;
    fmi2GetIntegerTYPE getInteger;
    fmi2SetIntegerTYPE setInteger;
    fmi2GetFMUstateTYPE getFMUstate;
    fmi2SetFMUstateTYPE setFMUstate;
    fmi2FreeFMUstateTYPE freeFMUstate;
    fmi2SerializedFMUstateSizeTYPE serializedFMUstateSize;
    fmi2SerializeFMUstateTYPE serializeFMUstate;
    fmi2DeSerializeFMUstateTYPE deSerializeFMUstate;
    fmi2DoStepTYPE doStep;
} Fmu;

/* The binaries/ folder and file extension of this platform. */
extern const char *const FMU_PLATFORM;

/* 0 on success; otherwise prints why to stderr and returns -1. */
int fmu_load(Fmu *fmu, const char *dir);
void fmu_unload(Fmu *fmu);

/* The variable called `name` of type `type`, or NULL (and a message on stderr). */
const Variable *fmu_variable(const Fmu *fmu, const char *name, VarType type);

/* Indices of the variables of `type` and `causality`, in XML order, in a malloc'd array (NULL
 * when there are none); `*count` says how many. */
size_t *fmu_select(const Fmu *fmu, VarType type, const char *causality, size_t *count);

#endif
