/* Closed-loop check of the C API, driven by tests/c_api.rs.
 *
 * For each of five configurations (every law, both plumbings): create a controller, fly a deterministic altitude loop on a tiny
 * vertical model (lift ~ amp |amp|, normalised at the hover amplitude) with a scripted
 * attitude, inject one NaN measurement and one bad dt, reset mid-run, and read the learned
 * parameters at the end. Every input and output goes to stdout as CSV with %.17g (exact
 * round trip), so the Rust side can replay the same inputs on the Rust controller and
 * compare without having to reproduce this model's floating-point arithmetic.
 *
 * Then the error paths: bad configurations must give NULL and a message, NULL pointers
 * must give FWMAV_ERR_NULL. Contract violations are also checked here and make the exit
 * status nonzero, so a failure points at the C side directly.
 *
 * Lines: version,<v> | config,<law>,<json> | step,<law>,<k>,<reference>,<altitude>,<roll>,
 * <pitch>,<w_bx>,<w_by>,<w_bz>,<dt>,<status>,<amp1..4>,<collective>,<error>,<error_rate>,
 * <saturated> | reset,<law>,<k> | learned,<law>,<has_rule_base>,<10 centres>,<10 widths>,
 * <25 consequents>,<output offset>,<pid_integral> | error,<case>,<message> |
 * status,<case>,<code>
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fwmav_controller.h"

#define STEPS 700
#define DT 0.01
#define NAN_STEP 250
#define BAD_DT_STEP 251
#define RESET_STEP 450
#define G 9.81
/* The library's default hover amplitude (DEFAULT_HOVER_AMPLITUDE_DEG), deg. */
#define HOVER_DEG 59.93729853309441

static int failures = 0;

static void expect(int ok, const char *what) {
    if (!ok) {
        fprintf(stderr, "closed_loop.c: FAILED: %s\n", what);
        failures++;
    }
}

static double reference_at(double t) {
    if (t < 0.2) {
        return 0.0;
    }
    if (t < 3.0) {
        return 1.0;
    }
    /* A ramp down, so the loop also tracks a moving target. */
    return t < 4.5 ? 1.0 - 0.4 * (t - 3.0) : 0.4;
}

static void print_command(const fwmav_command *c) {
    printf("%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", c->amp[0], c->amp[1], c->amp[2],
           c->amp[3], c->collective, c->error, c->error_rate, c->saturated);
}

/* Field by field: memcmp would also compare the struct's padding, which the library does
 * not promise to preserve. */
static int same_command(const fwmav_command *a, const fwmav_command *b) {
    for (int i = 0; i < 4; i++) {
        if (a->amp[i] != b->amp[i]) {
            return 0;
        }
    }
    return a->collective == b->collective && a->error == b->error &&
           a->error_rate == b->error_rate && a->saturated == b->saturated;
}

static void fly(int law, const char *config) {
    char err[256];
    fwmav_controller *ctl = fwmav_controller_new(config, err, sizeof err);
    if (ctl == NULL) {
        fprintf(stderr, "closed_loop.c: law %d: %s\n", law, err);
        failures++;
        return;
    }
    expect(err[0] == '\0', "success leaves an empty message");
    expect(fwmav_controller_law(ctl) == law, "configured law");
    printf("config,%d,%s\n", law, config == NULL ? "" : config);

    double z = 0.0, vz = 0.0;
    fwmav_command prev;
    memset(&prev, 0, sizeof prev);
    for (int k = 0; k < STEPS; k++) {
        double t = k * DT;
        fwmav_measurement m;
        m.altitude = z;
        m.roll = 0.08 * exp(-t) * sin(7.0 * t);
        m.pitch = -0.05 * exp(-0.7 * t) * cos(5.0 * t);
        m.w_bx = 0.3 * exp(-t) * cos(3.0 * t);
        m.w_by = -0.2 * exp(-0.5 * t) * sin(4.0 * t);
        m.w_bz = 0.05 * sin(t);
        double dt = DT;
        if (k == NAN_STEP) {
            m.altitude = NAN;
        }
        if (k == BAD_DT_STEP) {
            dt = 0.0;
        }
        double r = reference_at(t);

        fwmav_command c;
        int status = fwmav_controller_step(ctl, &m, r, dt, &c);
        printf("step,%d,%d,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,", law, k, r,
               m.altitude, m.roll, m.pitch, m.w_bx, m.w_by, m.w_bz, dt, status);
        print_command(&c);

        if (k == NAN_STEP) {
            expect(status == FWMAV_ERR_NONFINITE, "NaN altitude gives FWMAV_ERR_NONFINITE");
        } else if (k == BAD_DT_STEP) {
            expect(status == FWMAV_ERR_DT, "dt = 0 gives FWMAV_ERR_DT");
        } else {
            expect(status == FWMAV_OK, "step succeeds");
        }
        if (status != FWMAV_OK) {
            expect(same_command(&c, &prev), "a rejected step holds the last command");
        }
        double lift = 0.0;
        for (int i = 0; i < 4; i++) {
            expect(c.amp[i] >= -90.0 && c.amp[i] <= 90.0, "amplitude within range");
            lift += c.amp[i] * fabs(c.amp[i]) / (4.0 * HOVER_DEG * HOVER_DEG);
        }
        prev = c;

        double az = G * (lift * cos(m.roll) * cos(m.pitch) - 1.0);
        vz += az * DT;
        z += vz * DT;
        if (z < 0.0) {
            z = 0.0;
            vz = vz < 0.0 ? 0.0 : vz;
        }
        if (k == RESET_STEP) {
            fwmav_controller_reset(ctl);
            printf("reset,%d,%d\n", law, k);
        }
    }
    /* The four other laws end within 0.0085 m (measured at commit 1fef7a3, adaptive fuzzy
     * the farthest): that this toy can be flown to the reference is what makes the pin
     * below meaningful.
     * A PIN of a limitation: the paper's law on the shared plumbing, as shipped, hunts about
     * +/-0.45 m at about 0.7 Hz on this drag-free toy and has not settled after 7 s
     * (docs/results.md); it ends about 0.4 m off. It must still be more than 0.1 m off, so that a
     * fix shows here (then update docs/results.md), and less than 0.5 m. */
    double off = fabs(z - reference_at(STEPS * DT));
    if (law == FWMAV_LAW_PAPER_FUZZY) {
        expect(off > 0.1 && off < 0.5, "the paper's law still hunts, within 0.5 m");
    } else {
        expect(off < 0.03, "the loop ends near the reference");
    }

    fwmav_learned l;
    expect(fwmav_controller_learned(ctl, &l) == FWMAV_OK, "learned succeeds");
    printf("learned,%d,%d", law, l.has_rule_base);
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < FWMAV_SETS; i++) {
            printf(",%.17g", l.centres[k][i]);
        }
    }
    for (int k = 0; k < 2; k++) {
        for (int i = 0; i < FWMAV_SETS; i++) {
            printf(",%.17g", l.widths[k][i]);
        }
    }
    for (int j = 0; j < FWMAV_RULES; j++) {
        printf(",%.17g", l.consequents[j]);
    }
    printf(",%.17g,%.17g\n", l.output_offset, l.pid_integral);
    fwmav_controller_free(ctl);
}

static void bad_config(const char *name, const char *config) {
    char err[256];
    memset(err, 'x', sizeof err);
    fwmav_controller *ctl = fwmav_controller_new(config, err, sizeof err);
    expect(ctl == NULL, "a bad configuration gives NULL");
    expect(memchr(err, '\0', sizeof err) != NULL && err[0] != '\0',
           "a bad configuration gives a NUL-terminated message");
    err[sizeof err - 1] = '\0';
    printf("error,%s,%s\n", name, err);
    fwmav_controller_free(ctl);
}

static void error_paths(void) {
    bad_config("malformed", "{\"pid\": {\"kp\": 1.0,}}");
    bad_config("unknown_key", "{\"pid\": {\"kq\": 1.0}}");
    bad_config("bad_law", "{\"law\": 9}");
    bad_config("out_of_range", "{\"amplitude_limit_deg\": 120}");

    /* A short buffer gets a truncated, terminated message; a NULL one is not written. */
    char small[8];
    memset(small, 'x', sizeof small);
    expect(fwmav_controller_new("{", small, sizeof small) == NULL, "'{' is rejected");
    expect(strlen(small) == sizeof small - 1, "message truncated to the buffer");
    expect(fwmav_controller_new("{", NULL, 64) == NULL, "NULL error buffer");

    expect(fwmav_controller_new_default(5, FWMAV_PLUMBING_SHARED) == NULL, "law 5 is rejected");
    expect(fwmav_controller_new_default(-1, FWMAV_PLUMBING_SHARED) == NULL, "law -1 is rejected");
    expect(fwmav_controller_new_default(FWMAV_LAW_PID, 2) == NULL, "plumbing 2 is rejected");

    fwmav_controller *ctl = fwmav_controller_new_default(FWMAV_LAW_PID, FWMAV_PLUMBING_PLAIN);
    expect(ctl != NULL, "new_default(PID)");
    fwmav_measurement m;
    memset(&m, 0, sizeof m);
    fwmav_command c;
    fwmav_learned l;
    printf("status,step_null_controller,%d\n", fwmav_controller_step(NULL, &m, 1.0, DT, &c));
    printf("status,step_null_measurement,%d\n", fwmav_controller_step(ctl, NULL, 1.0, DT, &c));
    printf("status,step_null_out,%d\n", fwmav_controller_step(ctl, &m, 1.0, DT, NULL));
    printf("status,step_inf_reference,%d\n",
           fwmav_controller_step(ctl, &m, INFINITY, DT, &c));
    printf("status,step_negative_dt,%d\n", fwmav_controller_step(ctl, &m, 1.0, -DT, &c));
    printf("status,learned_null_controller,%d\n", fwmav_controller_learned(NULL, &l));
    printf("status,learned_null_out,%d\n", fwmav_controller_learned(ctl, NULL));
    printf("status,law_null,%d\n", fwmav_controller_law(NULL));
    printf("status,plumbing_null,%d\n", fwmav_controller_plumbing(NULL));
    fwmav_controller_reset(NULL);
    fwmav_controller_free(NULL);
    fwmav_controller_free(ctl);
}

int main(void) {
    printf("version,%s\n", fwmav_version());
    fly(FWMAV_LAW_ADAPTIVE_FUZZY, NULL);
    fly(FWMAV_LAW_PID, "{\"law\": 1, \"plumbing\": 0, \"pid\": {\"kp\": 15.0}}");
    fly(FWMAV_LAW_FIXED_FUZZY, "{\"law\": \"fixed_fuzzy\", \"tilt_compensation\": true}");
    fly(FWMAV_LAW_ADRC, "{\"law\": \"adrc\", \"plumbing\": \"plain\"}");
    fly(FWMAV_LAW_PAPER_FUZZY, "{\"law\": 4, \"plumbing\": \"shared\"}");
    error_paths();
    if (failures != 0) {
        fprintf(stderr, "closed_loop.c: %d check(s) failed\n", failures);
        return 1;
    }
    return 0;
}
