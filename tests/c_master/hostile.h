/* What a careless or hostile master does, and what a good FMU answers. */
#ifndef MASTER_HOSTILE_H
#define MASTER_HOSTILE_H

#include "fmu.h"

/* Runs every check on both FMUs, prints "ok <fmu> <check>" or "FAIL <fmu> <check>: why" per
 * check, and returns the number of failures. */
int hostile(const Fmu *plant, const Fmu *controller);

#endif
