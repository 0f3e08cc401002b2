/* The controller C library in a loop of your own: climb from the ground to 1 m and hold it.
 *
 * The vehicle here is a toy, vertical only, standing in for your firmware's sensors and
 * actuators: the lift of a wing goes as amp |amp| (the mean lift of a flapping wing goes as
 * the square of its amplitude), normalised so that the library's hover amplitude holds the
 * weight, with the plant's 0.05 s first-order actuator lag. Attitude stays level.
 *
 * Build and run (from the repository root):
 *     cargo build --release -p controller-capi
 *     cc -std=c11 -O2 examples/c/hover.c -I controller-capi/include \
 *        target/release/libfwmav_controller.a -lgcc_s -lutil -lrt -lpthread -lm -ldl -o hover
 *     ./hover            # adaptive fuzzy on the shared plumbing, the default
 *     ./hover '{"law": "pid", "plumbing": "plain"}'
 *
 * Prints `t,reference,altitude,amp_1` every 0.5 s, then `rmse,<m>` and `final,<altitude m>`.
 */
#include <math.h>
#include <stdio.h>

#include "fwmav_controller.h"

#define DT 0.01          /* s: the step the gains were tuned at */
#define DURATION 10.0    /* s */
#define REFERENCE 1.0    /* m */
#define G 9.81           /* m/s^2 */
#define HOVER_DEG 59.94  /* deg: the vehicle's hover amplitude (the library's trim) */
#define LAG 0.05         /* s: actuator time constant */

int main(int argc, char **argv) {
    const char *config = argc > 1 ? argv[1] : NULL;
    char err[256];
    fwmav_controller *ctl = fwmav_controller_new(config, err, sizeof err);
    if (ctl == NULL) {
        fprintf(stderr, "hover: %s\n", err);
        return 1;
    }
    fwmav_measurement m = {0}; /* on the ground, level, at rest */
    double climb_rate = 0.0, amp = HOVER_DEG, squared_error = 0.0;
    int steps = (int)(DURATION / DT + 0.5);
    printf("t,reference,altitude,amp_1\n");
    for (int k = 0; k < steps; k++) {
        fwmav_command cmd;
        int status = fwmav_controller_step(ctl, &m, REFERENCE, DT, &cmd);
        if (status != FWMAV_OK) {
            fprintf(stderr, "hover: step %d: status %d\n", k, status);
            fwmav_controller_free(ctl);
            return 1;
        }
        double e = REFERENCE - m.altitude;
        squared_error += e * e;
        if (k % 50 == 0) {
            printf("%.2f,%.1f,%.4f,%.3f\n", k * DT, REFERENCE, m.altitude, cmd.amp[0]);
        }
        /* The toy vehicle: every wing commanded alike, so the collective drives the climb. */
        amp += (cmd.amp[0] - amp) * DT / LAG;
        double lift_per_weight = amp * fabs(amp) / (HOVER_DEG * HOVER_DEG);
        climb_rate += G * (lift_per_weight - 1.0) * DT;
        m.altitude += climb_rate * DT;
    }
    printf("rmse,%.6f\nfinal,%.6f\n", sqrt(squared_error / steps), m.altitude);
    fwmav_controller_free(ctl);
    return 0;
}
