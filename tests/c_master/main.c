/* A C99 FMI 2.0 co-simulation master of the project's own, for Linux (dlopen) and Windows
 * (LoadLibrary; run here under Wine). It loads FWMAVPlant and FWMAVController from their
 * unpacked folders, finds every value reference by name in modelDescription.xml, and either
 * flies the closed loop to a CSV file or runs the hostile checks. */
#include "fly.h"
#include "hostile.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int usage(void) {
    fprintf(stderr,
            "usage: master fly PLANT_DIR CONTROLLER_DIR MODEL OUT.csv [STOP_S]\n"
            "       master hostile PLANT_DIR CONTROLLER_DIR\n"
            "PLANT_DIR and CONTROLLER_DIR are the unpacked FWMAVPlant.fmu and\n"
            "FWMAVController.fmu; `fly` couples them at 0.01 s on the square reference.\n");
    return 2;
}

int main(int argc, char **argv) {
    if (argc < 4) return usage();
    int flying = strcmp(argv[1], "fly") == 0;
    if (!(flying ? argc == 6 || argc == 7 : strcmp(argv[1], "hostile") == 0 && argc == 4))
        return usage();
    Fmu plant, controller;
    if (fmu_load(&plant, argv[2])) return 1;
    if (fmu_load(&controller, argv[3])) {
        fmu_unload(&plant);
        return 1;
    }
    printf("loaded %s and %s (%s)\n", plant.model_identifier, controller.model_identifier,
           FMU_PLATFORM);
    int rc;
    if (flying) {
        char *end;
        Flight flight = {(int)strtol(argv[4], &end, 10), 3, 20.0, 0.01};
        if (*end || (argc == 7 && !((flight.stop = strtod(argv[6], &end)) > 0 && !*end))) {
            fmu_unload(&plant);
            fmu_unload(&controller);
            return usage();
        }
        rc = fly(&plant, &controller, &flight, argv[5]) ? 1 : 0;
    } else {
        int failed = hostile(&plant, &controller);
        printf("hostile checks: %d failed\n", failed);
        rc = failed ? 1 : 0;
    }
    fmu_unload(&controller);
    fmu_unload(&plant);
    return rc;
}
