/* C99 client of the ttas C ABI's plant description: reads the scenario file given as the
 * first argument (ffi/tests/spec_crane.toml: a crane other than the paper's, a linear hoist, a
 * sine ship, winches, the line damper), builds the plant and the law from its TOML text
 * (ttas_plant_new_from_spec, ttas_controller_new_from_spec; no base directory: the spec names
 * no file) and runs the closed loop for the spec's duration. Prints one CSV row per sample
 * t_k, k = 0..n-1, in the columns of `ttas simulate` (t, theta, psi, theta_dot, psi_dot,
 * xP, yP, zP, F_R, L1-L3, T1-T3, C1-C3: the state at t_k and the command computed at t_k),
 * every double with %.17g (which parses back to the same double); ffi/tests/run_c.sh compares
 * the rows with the CLI's CSV, each value parsed as a double, for exact equality. Also checks
 * the refusals of the text constructors (the key path named), the general state functions and
 * that the plant's state restores into a plant of the same spec. Exits 1 on a failure. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ttas.h"

/* Degrees to radians as the library converts them (`f64::to_radians`: x · (π/180)). */
#define DEG (3.14159265358979323846 / 180.0)

static int failures = 0;

static void check(int ok, const char *what) {
    if (!ok) {
        char msg[512];
        ttas_last_error_message(msg, sizeof msg, NULL);
        fprintf(stderr, "FAIL %s (last error: %s)\n", what, msg);
        failures++;
    }
}

static int message_is(const char *want) {
    char msg[512];
    ttas_last_error_message(msg, sizeof msg, NULL);
    if (strcmp(msg, want) != 0) {
        fprintf(stderr, "message: got '%s', expected '%s'\n", msg, want);
        return 0;
    }
    return 1;
}

static char *read_file(const char *path, size_t *len) {
    FILE *f = fopen(path, "rb");
    char *buf = NULL;
    long n;
    if (f == NULL) return NULL;
    if (fseek(f, 0, SEEK_END) == 0 && (n = ftell(f)) >= 0 && fseek(f, 0, SEEK_SET) == 0) {
        buf = malloc((size_t)n + 1);
        if (buf != NULL && fread(buf, 1, (size_t)n, f) == (size_t)n) {
            buf[n] = '\0';
            *len = (size_t)n;
        } else {
            free(buf);
            buf = NULL;
        }
    }
    fclose(f);
    return buf;
}

/* Two outputs equal: the doubles bit for bit (memcmp up to `flags`: doubles only, no padding),
 * the flags and the event count. */
static int same(const TtasPlantOutput *a, const TtasPlantOutput *b) {
    return memcmp(a, b, offsetof(TtasPlantOutput, flags)) == 0 && a->flags == b->flags &&
           a->speed_events == b->speed_events;
}

static void row(const TtasPlantOutput *o, const double *cmd) {
    const double v[18] = {o->t, o->theta, o->psi, o->theta_dot, o->psi_dot,
                          o->payload_position[0], o->payload_position[1], o->payload_position[2],
                          o->hoist_tension, o->line_length[0], o->line_length[1], o->line_length[2],
                          o->tension[0], o->tension[1], o->tension[2], cmd[0], cmd[1], cmd[2]};
    int i;
    for (i = 0; i < 18; ++i) {
        printf(i == 0 ? "%.17g" : ",%.17g", v[i]);
    }
    printf("\n");
}

/* The refusals: NULL, another format, not UTF-8, a value the library refuses (the spec's
 * sentence naming the key), a syntax error (line and column). */
static void refusals(const char *text, size_t len) {
    TtasPlant *p = NULL;
    TtasController *c = NULL;
    const char bad_utf8[] = "[simulation]\nduration = 1.0\ntitle = \"\xff\"\n";
    const char *bad_key =
        "[simulation]\nduration = 1.0\n[crane]\nl_mn = -0.6\n[hoist]\nkind = \"constant\"\n"
        "length = 1.0\n[ship]\nkind = \"still\"\n[controller]\nkind = \"none\"\n";
    const char *unknown = "[simulation]\nduration = 1.0\n[crane]\nl_mm = 0.6\n";
    check(ttas_plant_new_from_spec(NULL, 0, TTAS_SPEC_TOML, NULL, &p) == TTAS_ERR_NULL && p == NULL,
          "NULL text: TTAS_ERR_NULL");
    check(ttas_plant_new_from_spec(text, len, 2, NULL, &p) == TTAS_ERR_INVALID && p == NULL &&
              message_is("format: expected TTAS_SPEC_TOML (0) or TTAS_SPEC_JSON (1), got 2"),
          "format 2: TTAS_ERR_INVALID, named");
    check(ttas_plant_new_from_spec(bad_utf8, sizeof bad_utf8 - 1, TTAS_SPEC_TOML, NULL, &p) ==
                  TTAS_ERR_INVALID && p == NULL,
          "non-UTF-8 text: TTAS_ERR_INVALID");
    check(ttas_plant_new_from_spec(bad_key, strlen(bad_key), TTAS_SPEC_TOML, NULL, &p) ==
                  TTAS_ERR_INVALID && p == NULL &&
              message_is("key `crane.l_mn`: expected a number >= 0, got -0.6"),
          "crane.l_mn = -0.6: the key path named");
    check(ttas_controller_new_from_spec(bad_key, strlen(bad_key), TTAS_SPEC_TOML, NULL, &c) ==
                  TTAS_ERR_INVALID && c == NULL &&
              message_is("key `crane.l_mn`: expected a number >= 0, got -0.6"),
          "the controller refuses it alike");
    check(ttas_plant_new_from_spec(unknown, strlen(unknown), TTAS_SPEC_TOML, NULL, &p) ==
                  TTAS_ERR_INVALID && p == NULL,
          "an unknown key: TTAS_ERR_INVALID");
    check(ttas_plant_new_from_spec(text, len, TTAS_SPEC_JSON, NULL, &p) == TTAS_ERR_INVALID &&
              p == NULL,
          "TOML read as JSON: TTAS_ERR_INVALID");
}

int main(int argc, char **argv) {
    size_t len = 0, dim = 0;
    char *text;
    TtasPlant *plant = NULL, *twin = NULL;
    TtasController *ctl = NULL;
    TtasPlantState *saved = NULL;
    TtasMeasurement m;
    TtasPlantOutput o, o2;
    double cmd[3], y[8], y0[8];
    int k, n, rc = 0;
    const double ts = 0.02;
    const double duration = 20.0;

    if (argc < 2 || (text = read_file(argv[1], &len)) == NULL) {
        fprintf(stderr, "usage: spec SCENARIO.toml\n");
        return 2;
    }
    refusals(text, len);
    if (ttas_plant_new_from_spec(text, len, TTAS_SPEC_TOML, NULL, &plant) != TTAS_OK ||
        ttas_controller_new_from_spec(text, len, TTAS_SPEC_TOML, NULL, &ctl) != TTAS_OK) {
        check(0, "the scenario builds");
        ttas_plant_free(plant);
        free(text);
        return 1;
    }
    /* The general state: the point mass's four components, the spec's [initial] in rad. */
    check(ttas_plant_state_dim(plant, &dim) == TTAS_OK && dim == 4, "state dimension 4");
    check(ttas_plant_state_get(plant, y0, 3) == TTAS_ERR_BUFFER, "a short buffer refused");
    check(ttas_plant_state_get(plant, y0, 8) == TTAS_OK && y0[0] == 3.0 * DEG && y0[1] == -2.0 * DEG && y0[2] == 0.0 && y0[3] == 0.0,
          "the initial state is the spec's");
    n = (int)(duration / ts + 0.5);
    for (k = 0; k < n; ++k) {
        if (ttas_plant_output(plant, &o) != TTAS_OK ||
            ttas_plant_measurement(plant, &m) != TTAS_OK ||
            ttas_controller_update(ctl, &m, cmd) != TTAS_OK) {
            check(0, "sample");
            rc = 1;
            break;
        }
        row(&o, cmd);
        if (k == n / 2) {
            check(ttas_plant_state_save(plant, &saved) == TTAS_OK, "state saved");
        }
        if (ttas_plant_step(plant, ts, cmd, &o) != TTAS_OK) {
            check(0, "step");
            rc = 1;
            break;
        }
    }
    /* The state restores into a fresh plant of the same text, which then equals the first. */
    check(ttas_plant_new_from_spec(text, len, TTAS_SPEC_TOML, NULL, &twin) == TTAS_OK,
          "a second plant of the text");
    check(saved != NULL && ttas_plant_state_restore(twin, saved) == TTAS_OK,
          "the state restores into it");
    check(ttas_plant_state_restore(plant, saved) == TTAS_OK, "and into the first");
    check(ttas_plant_step(plant, ts, cmd, &o) == TTAS_OK &&
              ttas_plant_step(twin, ts, cmd, &o2) == TTAS_OK && same(&o, &o2),
          "both step on alike, bit for bit");
    /* Reset into a general state, checked by the model. */
    memcpy(y, y0, sizeof y);
    y[1] = NAN; /* not finite */
    check(ttas_plant_reset_state(plant, y, 4) == TTAS_ERR_INVALID, "a state the model refuses");
    check(ttas_plant_reset_state(plant, y0, 3) == TTAS_ERR_INVALID, "a state of another length");
    y[1] = 0.1;
    check(ttas_plant_reset_state(plant, y, 4) == TTAS_OK &&
              ttas_plant_state_get(plant, y0, 4) == TTAS_OK && y0[1] == 0.1 &&
              ttas_plant_output(plant, &o) == TTAS_OK && o.t == 0.0 && o.psi == 0.1,
          "reset into a general state");
    ttas_plant_state_free(saved);
    ttas_plant_free(twin);
    ttas_controller_free(ctl);
    ttas_plant_free(plant);
    free(text);
    if (failures != 0) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    return rc;
}
