/* C99 client of the ttas C ABI's refusals, run under valgrind by ffi/tests/run_c.sh: every
 * out-of-range enumeration value in a parameter struct (ship.kind, law, hoist.kind, crane.chain,
 * integrator.kind) returns TTAS_ERR_INVALID with a message naming the field, and no handle; a
 * value the library refuses names the spec's key path; keys left out (NaN, TTAS_PRESET) take
 * the presets; a successful call clears the thread's last-error message. Prints one line per check; exits 1 on the first failure. */
#include <stdint.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ttas.h"

static int failures = 0;

static void check(int ok, const char *what) {
    printf("%s %s\n", ok ? "ok  " : "FAIL", what);
    if (!ok) failures++;
}

static int message_contains(const char *needle) {
    char msg[512];
    ttas_last_error_message(msg, sizeof msg, NULL);
    return strstr(msg, needle) != NULL;
}

static int message_is_empty(void) {
    char msg[512];
    size_t needed = 0;
    msg[0] = 'x';
    return ttas_last_error_message(msg, sizeof msg, &needed) == TTAS_OK && msg[0] == '\0' &&
           needed == 1;
}

int main(void) {
    const int32_t kinds[] = {5, -1, 4096, INT32_MAX, INT32_MIN};
    const int32_t laws[] = {5, -1, 77, INT32_MAX, INT32_MIN};
    char what[128];
    size_t i;
    TtasPlantParams pp;
    TtasControllerParams cp;
    TtasPlant *plant = NULL;
    TtasController *ctl = NULL;

    for (i = 0; i < sizeof kinds / sizeof kinds[0]; ++i) {
        ttas_plant_params_default(&pp);
        pp.ship.kind = kinds[i];
        plant = NULL;
        sprintf(what, "ship.kind = %ld: TTAS_ERR_INVALID, no handle, the field named", (long)kinds[i]);
        check(ttas_plant_new(&pp, &plant) == TTAS_ERR_INVALID && plant == NULL &&
                  message_contains("ship.kind"),
              what);
    }
    /* The plant description's enumerations: hoist.kind, crane.chain, actuator.kind,
     * integrator.kind, sensors.suite (TTAS_PRESET, -1, is "left out" for all but the hoist). */
    for (i = 0; i < sizeof kinds / sizeof kinds[0]; ++i) {
        const int32_t v = kinds[i] == -1 ? -2 : kinds[i];
        ttas_plant_params_default(&pp);
        pp.hoist.kind = kinds[i];
        plant = NULL;
        sprintf(what, "hoist.kind = %ld: TTAS_ERR_INVALID, the field named", (long)kinds[i]);
        check(ttas_plant_new(&pp, &plant) == TTAS_ERR_INVALID && plant == NULL &&
                  message_contains("hoist.kind"),
              what);
        ttas_plant_params_default(&pp);
        pp.crane.chain = v;
        sprintf(what, "crane.chain = %ld: TTAS_ERR_INVALID, the field named", (long)v);
        check(ttas_plant_new(&pp, &plant) == TTAS_ERR_INVALID && plant == NULL &&
                  message_contains("crane.chain"),
              what);
        ttas_plant_params_default(&pp);
        pp.integrator.kind = v;
        sprintf(what, "integrator.kind = %ld: TTAS_ERR_INVALID, the field named", (long)v);
        check(ttas_plant_new(&pp, &plant) == TTAS_ERR_INVALID && plant == NULL &&
                  message_contains("integrator.kind"),
              what);
    }
    /* A value the library refuses: the spec's sentence naming the key path. */
    ttas_plant_params_default(&pp);
    pp.actuator.tau = -1.0;
    check(ttas_plant_new(&pp, &plant) == TTAS_ERR_INVALID && plant == NULL &&
              message_contains("key `actuator.tau`: expected a number > 0, got -1"),
          "actuator.tau = -1: the key path named");
    /* Left out (NaN, TTAS_PRESET): the preset, accepted. */
    ttas_plant_params_default(&pp);
    pp.crane.l_mn = NAN;
    pp.crane.chain = TTAS_PRESET;
    pp.sample_period = NAN;
    check(ttas_plant_new(&pp, &plant) == TTAS_OK && plant != NULL, "keys left out: the presets");
    ttas_plant_free(plant);
    plant = NULL;
    for (i = 0; i < sizeof laws / sizeof laws[0]; ++i) {
        ttas_controller_params_default(&cp);
        cp.law = laws[i];
        ctl = NULL;
        sprintf(what, "law = %ld: TTAS_ERR_INVALID, no handle, the field named", (long)laws[i]);
        check(ttas_controller_new(&cp, &ctl) == TTAS_ERR_INVALID && ctl == NULL &&
                  message_contains("law"),
              what);
    }
    /* The message of the failure above, then a success: the message is cleared. */
    check(!message_is_empty(), "the last failure left a message");
    ttas_controller_params_default(&cp);
    check(ttas_controller_new(&cp, &ctl) == TTAS_OK && ctl != NULL, "a valid law is accepted");
    check(message_is_empty(), "a success clears the last-error message");
    ttas_controller_free(ctl);
    /* Every valid kind is accepted (TTAS_SHIP_RECORDED needs arrays: its NULL arrays refused). */
    ttas_plant_params_default(&pp);
    pp.ship.kind = TTAS_SHIP_RECORDED;
    check(ttas_plant_new(&pp, &plant) == TTAS_ERR_NULL && plant == NULL,
          "TTAS_SHIP_RECORDED without arrays: TTAS_ERR_NULL");
    pp.ship.kind = TTAS_SHIP_INPUT;
    check(ttas_plant_new(&pp, &plant) == TTAS_OK, "TTAS_SHIP_INPUT is accepted");
    check(message_is_empty(), "and clears the message");
    ttas_plant_free(plant);
    if (failures != 0) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return EXIT_FAILURE;
    }
    return EXIT_SUCCESS;
}
