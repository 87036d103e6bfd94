/* C99 client of the ttas C ABI's plant states, run under valgrind by ffi/tests/run_c.sh: the
 * closed loop of the tracking law on Condition 1 run to t = 17.3 s, its state saved (the
 * plant's with ttas_plant_state_save, the controller's with ttas_controller_clone), run to
 * 60 s, restored, run again: the outputs equal bit for bit (memcmp); the same from the
 * serialised state deserialised into a fresh plant, and from a plant clone; a state refused by
 * a plant of other parameters and damaged bytes refused; the hoist input saved with the state.
 * Prints one line per check; exits 1 on the first failure. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ttas.h"

#define SAVE_AT 865 /* 17.3 s at 0.02 s */
#define END 3000    /* 60 s */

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

/* Steps plant under ctl from step `from` to `to`, writing the outputs into out[from..to). */
static int run(TtasPlant *plant, TtasController *ctl, int from, int to, TtasPlantOutput *out) {
    TtasMeasurement m;
    double cmd[3];
    int k;
    for (k = from; k < to; ++k) {
        if (ttas_plant_measurement(plant, &m) != TTAS_OK) return 1;
        if (ttas_controller_update(ctl, &m, cmd) != TTAS_OK) return 1;
        if (ttas_plant_step(plant, 0.02, cmd, &out[k]) != TTAS_OK) return 1;
    }
    return 0;
}

/* Outputs SAVE_AT..END equal: the doubles bit for bit (memcmp up to `flags`: doubles only, no
 * padding), the flags and counts exactly. */
static int same(const TtasPlantOutput *a, const TtasPlantOutput *b) {
    int k;
    for (k = SAVE_AT; k < END; ++k) {
        if (memcmp(&a[k], &b[k], offsetof(TtasPlantOutput, flags)) != 0 || a[k].flags != b[k].flags ||
            a[k].speed_events != b[k].speed_events) {
            return 0;
        }
    }
    return 1;
}

int main(void) {
    TtasPlantParams pp, other_pp;
    TtasControllerParams cp;
    TtasPlant *plant = NULL, *fresh = NULL, *twin = NULL, *other = NULL;
    TtasController *ctl = NULL, *ctl_saved = NULL, *c = NULL;
    TtasPlantState *saved = NULL, *back = NULL, *bad = NULL;
    TtasPlantOutput *first = calloc(END, sizeof *first);
    TtasPlantOutput *again = calloc(END, sizeof *again);
    TtasPlantOutput o;
    uint8_t *bytes = NULL;
    size_t needed = 0;

    if (first == NULL || again == NULL) return EXIT_FAILURE;
    ttas_plant_params_default(&pp);
    ttas_controller_params_default(&cp);
    cp.law = TTAS_LAW_TRACKING;
    check(ttas_plant_new(&pp, &plant) == TTAS_OK && ttas_controller_new(&cp, &ctl) == TTAS_OK,
          "plant and tracking controller created");
    check(run(plant, ctl, 0, SAVE_AT, first) == 0, "run to 17.3 s");
    check(ttas_plant_state_save(plant, &saved) == TTAS_OK &&
              ttas_controller_clone(ctl, &ctl_saved) == TTAS_OK &&
              ttas_plant_clone(plant, &twin) == TTAS_OK,
          "state saved at 17.3 s (plant state, controller clone, plant clone)");
    check(run(plant, ctl, SAVE_AT, END, first) == 0 && first[END - 1].t > 59.99,
          "run on to 60 s");

    check(ttas_plant_state_restore(plant, saved) == TTAS_OK &&
              ttas_controller_clone(ctl_saved, &c) == TTAS_OK && run(plant, c, SAVE_AT, END, again) == 0 &&
              same(first, again),
          "restored: 17.3 s to 60 s again, bit for bit");
    ttas_controller_free(c);
    check(ttas_controller_clone(ctl_saved, &c) == TTAS_OK && run(twin, c, SAVE_AT, END, again) == 0 &&
              same(first, again),
          "the plant clone: the same outputs bit for bit");
    ttas_controller_free(c);

    check(ttas_plant_state_serialize(saved, NULL, 0, &needed) == TTAS_ERR_BUFFER && needed > 38,
          "serialised size queried");
    bytes = malloc(needed);
    check(bytes != NULL && ttas_plant_state_serialize(saved, bytes, needed, &needed) == TTAS_OK &&
              memcmp(bytes, "TTASSTAT", 8) == 0,
          "serialised (TTASSTAT header)");
    check(ttas_plant_state_deserialize(bytes, needed, &back) == TTAS_OK &&
              ttas_plant_new(&pp, &fresh) == TTAS_OK && ttas_plant_state_restore(fresh, back) == TTAS_OK,
          "deserialised into a fresh plant");
    check(ttas_controller_clone(ctl_saved, &c) == TTAS_OK && run(fresh, c, SAVE_AT, END, again) == 0 &&
              same(first, again),
          "the fresh plant: 17.3 s to 60 s bit for bit");
    ttas_controller_free(c);

    other_pp = pp;
    other_pp.payload_mass = 30.0;
    check(ttas_plant_new(&other_pp, &other) == TTAS_OK &&
              ttas_plant_state_restore(other, back) == TTAS_ERR_INVALID &&
              message_contains("other parameters"),
          "refused by a plant of other parameters, with a message");
    bytes[needed - 1] ^= 1;
    check(ttas_plant_state_deserialize(bytes, needed, &bad) == TTAS_ERR_INVALID && bad == NULL &&
              message_contains("checksum"),
          "corrupted bytes refused");
    check(ttas_plant_state_deserialize(bytes, 20, &bad) == TTAS_ERR_INVALID && bad == NULL,
          "truncated bytes refused");

    /* The hoist input is part of the state. */
    check(ttas_plant_set_hoist(fresh, 1.0, -0.05) == TTAS_OK && ttas_plant_output(fresh, &o) == TTAS_OK &&
              o.hoist[0] == 1.0 && o.hoist[1] == -0.05,
          "hoist input set (length, rate)");
    ttas_plant_state_free(saved);
    saved = NULL;
    check(ttas_plant_state_save(fresh, &saved) == TTAS_OK && ttas_plant_set_hoist(fresh, 1.5, 0.0) == TTAS_OK &&
              ttas_plant_state_restore(fresh, saved) == TTAS_OK && ttas_plant_output(fresh, &o) == TTAS_OK &&
              o.hoist[0] == 1.0 && o.hoist[1] == -0.05,
          "the hoist input restored with the state");
    check(ttas_plant_set_hoist(fresh, 0.0, 0.0) == TTAS_ERR_INVALID && message_contains("hoist_length"),
          "a zero hoist length refused, the field named");

    free(bytes);
    free(first);
    free(again);
    ttas_plant_state_free(saved);
    ttas_plant_state_free(back);
    ttas_plant_state_free(NULL);
    ttas_controller_free(ctl);
    ttas_controller_free(ctl_saved);
    ttas_plant_free(plant);
    ttas_plant_free(twin);
    ttas_plant_free(fresh);
    ttas_plant_free(other);
    if (failures != 0) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return EXIT_FAILURE;
    }
    return EXIT_SUCCESS;
}
