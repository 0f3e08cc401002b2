/* The closed loop: plant and controller coupled Jacobi-style at a fixed step, to a CSV file. */
#ifndef MASTER_FLY_H
#define MASTER_FLY_H

#include "fmu.h"

typedef struct {
    int model;     /* the plant's `model` */
    int reference; /* the controller's built-in `reference` */
    double stop;   /* s */
    double step;   /* s */
} Flight;

/* 0 when the whole flight ran and `csv` (RFC 4180) was written. */
int fly(const Fmu *plant, const Fmu *controller, const Flight *flight, const char *csv);

#endif
