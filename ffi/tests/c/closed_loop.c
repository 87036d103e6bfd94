/* C99 client of the ttas C ABI: 60 s of the paper's Condition 1 in closed loop (plant and
 * controller handles), for the air-damping and the line-damper law. Prints, after every step
 * k = 1..3000, the bit patterns of the plant's outputs and of the command held over the step,
 * and after each run the swing meter's measures of those samples, in the format of
 * `cargo run -p ttas-ffi --example ffi_reference` (which runs the crate's `simulate`): the two
 * must be identical bytes (ffi/tests/run_c.sh). With an argument FILE, also writes the
 * air-damping run's `t` and `command` after every step in decimal (%.17g), for the check
 * against the CLI's C1-C3 columns. */
#include <inttypes.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ttas.h"

static void bits(double x) {
    uint64_t u;
    memcpy(&u, &x, sizeof u);
    printf(" %016" PRIx64, u);
}

static int fail(const char *what, TtasStatus s) {
    char msg[512];
    size_t needed = 0;
    ttas_last_error_message(msg, sizeof msg, &needed);
    fprintf(stderr, "%s failed (%d): %s\n", what, (int)s, msg);
    return 1;
}

static int run(int32_t law, const char *name, FILE *commands) {
    TtasPlantParams pp;
    TtasControllerParams cp;
    TtasPlant *plant = NULL;
    TtasController *ctl = NULL;
    TtasMeter *meter = NULL;
    TtasSwingSummary sum;
    TtasMeasurement m;
    TtasPlantOutput o;
    double cmd[3];
    TtasStatus s;
    int k, i, rc = 0;
    const int n = 3000; /* 60 s at 0.02 s */

    ttas_plant_params_default(&pp); /* Condition 1, hoist 1.2 m, 25 kg, 50 Hz */
    ttas_controller_params_default(&cp);
    cp.law = law;
    if (law == TTAS_LAW_LINE_DAMPER) {
        cp.damping = 100.0;
    }
    if ((s = ttas_plant_new(&pp, &plant)) != TTAS_OK) {
        return fail("ttas_plant_new", s);
    }
    if ((s = ttas_controller_new(&cp, &ctl)) != TTAS_OK) {
        ttas_plant_free(plant);
        return fail("ttas_controller_new", s);
    }
    if ((s = ttas_meter_new(&meter)) != TTAS_OK) {
        ttas_controller_free(ctl);
        ttas_plant_free(plant);
        return fail("ttas_meter_new", s);
    }
    printf("# %s\n", name);
    for (k = 0; k < n; ++k) {
        if ((s = ttas_plant_measurement(plant, &m)) != TTAS_OK) { rc = fail("measurement", s); break; }
        if ((s = ttas_controller_update(ctl, &m, cmd)) != TTAS_OK) { rc = fail("update", s); break; }
        if ((s = ttas_plant_step(plant, pp.sample_period, cmd, &o)) != TTAS_OK) { rc = fail("step", s); break; }
        if ((s = ttas_meter_push(meter, &o)) != TTAS_OK) { rc = fail("meter", s); break; }
        if (commands != NULL) {
            fprintf(commands, "%.17g %.17g %.17g %.17g\n", o.t, o.command[0], o.command[1], o.command[2]);
        }
        bits(o.t);
        bits(o.theta);
        bits(o.psi);
        bits(o.theta_dot);
        bits(o.psi_dot);
        bits(o.hoist_tension);
        for (i = 0; i < 3; ++i) bits(o.tension[i]);
        for (i = 0; i < 3; ++i) bits(o.payload_position[i]);
        for (i = 0; i < 3; ++i) bits(o.line_length[i]);
        for (i = 0; i < 3; ++i) bits(o.command[i]);
        printf("\n");
        if (o.flags & (TTAS_FLAG_SLACK_ROPE | TTAS_FLAG_SINGULAR)) { break; }
    }
    if (rc == 0) {
        if ((s = ttas_meter_summary(meter, &sum)) != TTAS_OK) {
            rc = fail("summary", s);
        } else {
            printf("# metrics");
            bits(sum.theta_amplitude);
            bits(sum.psi_amplitude);
            bits(sum.extent);
            printf(" %" PRIu64 "\n", sum.samples);
        }
    }
    /* The error path: a wrong step size is refused with a message, nothing crosses. */
    if (rc == 0 && ttas_plant_step(plant, 0.5, cmd, &o) != TTAS_ERR_INVALID) {
        fprintf(stderr, "a wrong dt was accepted\n");
        rc = 1;
    }
    ttas_meter_free(meter);
    ttas_controller_free(ctl);
    ttas_plant_free(plant);
    return rc;
}

int main(int argc, char **argv) {
    char msg[256];
    FILE *commands = NULL;
    TtasPlant *none = NULL;
    /* NULL parameters: a status code and a message, no crash. */
    if (ttas_plant_new(NULL, &none) != TTAS_ERR_NULL || none != NULL) {
        fprintf(stderr, "NULL params not refused\n");
        return 1;
    }
    if (ttas_last_error_message(msg, sizeof msg, NULL) != TTAS_OK || strstr(msg, "params") == NULL) {
        fprintf(stderr, "no last error message\n");
        return 1;
    }
    ttas_plant_free(NULL);
    if (argc > 1 && (commands = fopen(argv[1], "w")) == NULL) {
        fprintf(stderr, "cannot write %s\n", argv[1]);
        return EXIT_FAILURE;
    }
    if (run(TTAS_LAW_AIR_DAMPING, "air_damping", commands) != 0) return EXIT_FAILURE;
    if (commands != NULL && fclose(commands) != 0) return EXIT_FAILURE;
    if (run(TTAS_LAW_LINE_DAMPER, "line_damper", NULL) != 0) return EXIT_FAILURE;
    return EXIT_SUCCESS;
}
