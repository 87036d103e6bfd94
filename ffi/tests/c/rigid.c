/* C99 client of the ttas C ABI's rigid payload: reads the scenario file given as the first
 * argument (ffi/tests/spec_rigid.toml: `[payload] model = "rigid"`, an elastic `[hoist_rope]`),
 * builds the plant and the law from its TOML text (ttas_plant_new_from_spec,
 * ttas_controller_new_from_spec) and runs the closed loop for the spec's duration. Prints one
 * CSV row per sample t_k, k = 0..n-1, in the 29 columns of a rigid run of `ttas simulate`
 * (t, theta, psi, theta_dot, psi_dot, xP, yP, zP, F_R, L1-L3, T1-T3, C1-C3, yaw, yaw_rate,
 * roll, pitch, qw, qx, qy, qz, wx, wy, wz), every double with %.17g; ffi/tests/run_c.sh
 * compares the rows with the CLI's CSV, each value parsed as a double, for exact equality.
 * (The yaw is ttas_plant_pose's, in (−π, π]; the CLI's column is unwrapped: the same values
 * while the load turns less than half a turn, as in this run.) Also checks the general state
 * (13 components, a unit quaternion), the pose's refusal for the point mass, and that a saved
 * state restores bit for bit. Exits 1 on a failure. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ttas.h"

static int failures = 0;

static void check(int ok, const char *what) {
    if (!ok) {
        char msg[512];
        ttas_last_error_message(msg, sizeof msg, NULL);
        fprintf(stderr, "FAIL %s (last error: %s)\n", what, msg);
        failures++;
    }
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

static void row(const TtasPlantOutput *o, const TtasPose *p, const double *cmd) {
    const double v[29] = {o->t, o->theta, o->psi, o->theta_dot, o->psi_dot,
                          o->payload_position[0], o->payload_position[1], o->payload_position[2],
                          o->hoist_tension, o->line_length[0], o->line_length[1], o->line_length[2],
                          o->tension[0], o->tension[1], o->tension[2], cmd[0], cmd[1], cmd[2],
                          p->yaw, p->yaw_rate, p->roll, p->pitch,
                          p->quaternion[0], p->quaternion[1], p->quaternion[2], p->quaternion[3],
                          p->angular_velocity[0], p->angular_velocity[1], p->angular_velocity[2]};
    int i;
    for (i = 0; i < 29; ++i) {
        printf(i == 0 ? "%.17g" : ",%.17g", v[i]);
    }
    printf("\n");
}

int main(int argc, char **argv) {
    size_t len = 0, dim = 0;
    char *text;
    TtasPlant *plant = NULL, *point = NULL;
    TtasController *ctl = NULL;
    TtasPlantState *saved = NULL;
    TtasMeasurement m;
    TtasPlantOutput o, o2;
    TtasPose pose, pose2;
    double cmd[3], y[13], saved_cmd[3] = {0.0, 0.0, 0.0};
    int k, n, rc = 0;
    const double ts = 0.02;
    const double duration = 4.0;
    const char *pm =
        "[simulation]\nduration = 1.0\n[hoist]\nkind = \"constant\"\nlength = 1.2\n"
        "[ship]\nkind = \"still\"\n[controller]\nkind = \"none\"\n";

    if (argc < 2 || (text = read_file(argv[1], &len)) == NULL) {
        fprintf(stderr, "usage: rigid SCENARIO.toml\n");
        return 2;
    }
    if (ttas_plant_new_from_spec(text, len, TTAS_SPEC_TOML, NULL, &plant) != TTAS_OK ||
        ttas_controller_new_from_spec(text, len, TTAS_SPEC_TOML, NULL, &ctl) != TTAS_OK) {
        check(0, "the scenario builds");
        ttas_plant_free(plant);
        free(text);
        return 1;
    }
    /* The general state: the rigid body's 13 components [r, v, q, w], q a unit quaternion. */
    check(ttas_plant_state_dim(plant, &dim) == TTAS_OK && dim == 13, "state dimension 13");
    check(ttas_plant_state_get(plant, y, 13) == TTAS_OK &&
              fabs(sqrt(y[6] * y[6] + y[7] * y[7] + y[8] * y[8] + y[9] * y[9]) - 1.0) < 1e-15,
          "the initial attitude is a unit quaternion");
    /* The point mass has no pose. */
    check(ttas_plant_new_from_spec(pm, strlen(pm), TTAS_SPEC_TOML, NULL, &point) == TTAS_OK &&
              ttas_plant_pose(point, &pose) == TTAS_ERR_INVALID,
          "the point mass's pose is refused");
    check(ttas_plant_pose(NULL, &pose) == TTAS_ERR_NULL, "a NULL plant refused");
    n = (int)(duration / ts + 0.5);
    for (k = 0; k < n; ++k) {
        if (ttas_plant_output(plant, &o) != TTAS_OK || ttas_plant_pose(plant, &pose) != TTAS_OK ||
            ttas_plant_measurement(plant, &m) != TTAS_OK ||
            ttas_controller_update(ctl, &m, cmd) != TTAS_OK) {
            check(0, "sample");
            rc = 1;
            break;
        }
        row(&o, &pose, cmd);
        if (k == n / 2) {
            check(ttas_plant_state_save(plant, &saved) == TTAS_OK, "state saved");
            memcpy(saved_cmd, cmd, sizeof cmd);
        }
        if (ttas_plant_step(plant, ts, cmd, &o) != TTAS_OK) {
            check(0, "step");
            rc = 1;
            break;
        }
    }
    /* Restored at n/2, the plant steps on as it did: the same output and pose, bit for bit. */
    check(ttas_plant_state_restore(plant, saved) == TTAS_OK, "the state restores");
    check(ttas_plant_step(plant, ts, saved_cmd, &o) == TTAS_OK &&
              ttas_plant_pose(plant, &pose) == TTAS_OK,
          "a step after the restore");
    check(ttas_plant_state_restore(plant, saved) == TTAS_OK &&
              ttas_plant_step(plant, ts, saved_cmd, &o2) == TTAS_OK &&
              ttas_plant_pose(plant, &pose2) == TTAS_OK &&
              memcmp(&o, &o2, offsetof(TtasPlantOutput, flags)) == 0 &&
              memcmp(&pose, &pose2, sizeof pose) == 0,
          "the same step again, bit for bit");
    ttas_plant_state_free(saved);
    ttas_plant_free(point);
    ttas_controller_free(ctl);
    ttas_plant_free(plant);
    free(text);
    if (failures != 0) {
        fprintf(stderr, "%d check(s) failed\n", failures);
        return 1;
    }
    return rc;
}
