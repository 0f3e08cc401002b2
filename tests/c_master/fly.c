/* Every Real output of one FMU feeds the same-named Real input of the other, as the project's
 * SSP and built-in master connect them. At each communication point all connected outputs are
 * read, then all inputs written, then both FMUs step from t to t + h (Jacobi). */
#include "fly.h"
#include "instance.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    int from;                /* 0 plant, 1 controller; the target is the other */
    fmi2ValueReference out;  /* in `from` */
    fmi2ValueReference in;   /* in the other */
} Link;

static const char *const INSTANCE_NAMES[2] = {"plant", "controller"};

static size_t links_between(const Fmu *fmus[2], Link *links, size_t max) {
    size_t n = 0;
    for (int from = 0; from < 2; from++) {
        size_t nout = 0, nin = 0;
        size_t *outs = fmu_select(fmus[from], VAR_REAL, "output", &nout);
        size_t *ins = fmu_select(fmus[1 - from], VAR_REAL, "input", &nin);
        for (size_t i = 0; i < nout; i++) {
            const Variable *o = &fmus[from]->vars[outs[i]];
            for (size_t j = 0; j < nin && n < max; j++) {
                const Variable *t = &fmus[1 - from]->vars[ins[j]];
                if (strcmp(o->name, t->name) == 0) links[n++] = (Link){from, o->vr, t->vr};
            }
        }
        free(outs);
        free(ins);
    }
    return n;
}

/* An RFC 4180 field: quoted when it holds a comma, a quote or a line break. */
static void csv_field(FILE *f, const char *s) {
    if (strpbrk(s, ",\"\r\n") == NULL) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

int fly(const Fmu *plant, const Fmu *controller, const Flight *flight, const char *csv) {
    const Fmu *fmus[2] = {plant, controller};
    Instance in[2];
    memset(in, 0, sizeof in);
    Link links[256];
    size_t *outputs[2] = {NULL, NULL}, nout[2] = {0, 0};
    fmi2ValueReference *out_vrs[2] = {NULL, NULL};
    double *values = NULL, *buffer = NULL;
    FILE *f = NULL;
    int rc = -1;
    double hover, lowest = INFINITY, highest = -INFINITY;

    for (int i = 0; i < 2; i++) {
        if (instance_new(&in[i], fmus[i], INSTANCE_NAMES[i], NULL, NULL, 1)) {
            fprintf(stderr, "%s: fmi2Instantiate failed\n", fmus[i]->model_identifier);
            goto done;
        }
        if (instance_enter_init(&in[i], flight->stop)) goto done;
    }
    /* The plant starts in the controller's hover trim, as `fwmav paper` flies it. */
    if (instance_get_real(&in[1], "hover_amplitude", &hover) ||
        instance_set_integer(&in[1], "reference", flight->reference) ||
        instance_set_integer(&in[0], "model", flight->model) ||
        instance_set_real(&in[0], "amplitude_0", hover))
        goto done;
    for (int i = 0; i < 2; i++)
        if (instance_ok(&in[i], fmus[i]->exitInitializationMode(in[i].c),
                        "fmi2ExitInitializationMode"))
            goto done;

    size_t nlinks = links_between(fmus, links, sizeof links / sizeof links[0]);
    if (nlinks == 0) {
        fprintf(stderr, "no same-named outputs and inputs to connect\n");
        goto done;
    }
    size_t columns = 0;
    for (int i = 0; i < 2; i++) {
        outputs[i] = fmu_select(fmus[i], VAR_REAL, "output", &nout[i]);
        out_vrs[i] = malloc((nout[i] + 1) * sizeof *out_vrs[i]);
        if (!out_vrs[i]) goto done;
        for (size_t k = 0; k < nout[i]; k++) out_vrs[i][k] = fmus[i]->vars[outputs[i][k]].vr;
        columns += nout[i];
    }
    values = malloc((columns + 1) * sizeof *values);
    buffer = malloc(nlinks * sizeof *buffer);
    f = fopen(csv, "wb"); /* binary: the same CRLF bytes on every platform */
    if (!values || !buffer || !f) {
        fprintf(stderr, "cannot write %s\n", csv);
        goto done;
    }
    fputs("time", f);
    for (int i = 0; i < 2; i++)
        for (size_t k = 0; k < nout[i]; k++) {
            char name[512];
            snprintf(name, sizeof name, "%s.%s", INSTANCE_NAMES[i],
                     fmus[i]->vars[outputs[i][k]].name);
            fputc(',', f);
            csv_field(f, name);
        }
    fputs("\r\n", f);

    long steps = lround(flight->stop / flight->step);
    for (long k = 0;; k++) {
        double t = (double)k * flight->step; /* not accumulated: t = k h, as masters do */
        double *v = values;
        for (int i = 0; i < 2; i++) {
            if (nout[i] &&
                instance_ok(&in[i], fmus[i]->getReal(in[i].c, out_vrs[i], nout[i], v),
                            "fmi2GetReal"))
                goto done;
            v += nout[i];
        }
        fprintf(f, "%.17g", t);
        for (size_t c = 0; c < columns; c++) fprintf(f, ",%.17g", values[c]);
        fputs("\r\n", f);
        double altitude;
        if (instance_get_real(&in[0], "altitude", &altitude)) goto done;
        lowest = fmin(lowest, altitude);
        highest = fmax(highest, altitude);
        if (k == steps) break;

        for (size_t l = 0; l < nlinks; l++)
            if (instance_ok(&in[links[l].from],
                            fmus[links[l].from]->getReal(in[links[l].from].c, &links[l].out, 1,
                                                         &buffer[l]),
                            "fmi2GetReal"))
                goto done;
        for (size_t l = 0; l < nlinks; l++) {
            int to = 1 - links[l].from;
            if (instance_ok(&in[to], fmus[to]->setReal(in[to].c, &links[l].in, 1, &buffer[l]),
                            "fmi2SetReal"))
                goto done;
        }
        for (int i = 0; i < 2; i++)
            if (instance_ok(&in[i], fmus[i]->doStep(in[i].c, t, flight->step, fmi2True),
                            "fmi2DoStep"))
                goto done;
    }
    if (fclose(f) != 0) {
        f = NULL;
        fprintf(stderr, "cannot write %s\n", csv);
        goto done;
    }
    f = NULL;
    printf("flew %ld steps of %g s with %zu connections (plant model %d, reference %d): "
           "altitude %.4f to %.4f m; wrote %s\n",
           steps, flight->step, nlinks, flight->model, flight->reference, lowest, highest, csv);
    rc = 0;
done:
    if (f) fclose(f);
    for (int i = 0; i < 2; i++) {
        if (in[i].c) fmus[i]->terminate(in[i].c);
        instance_free(&in[i]);
        free(outputs[i]);
        free(out_vrs[i]);
    }
    free(values);
    free(buffer);
    return rc;
}
