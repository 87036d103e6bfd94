// C++17 client of the ttas C ABI: the loop of closed_loop.c with RAII handles (unique_ptr with
// the library's free functions) and exceptions for error codes. Same output, byte for byte.
#include <array>
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>

#include "ttas.h"

namespace {

struct PlantDeleter {
    void operator()(TtasPlant *p) const noexcept { ttas_plant_free(p); }
};
struct ControllerDeleter {
    void operator()(TtasController *c) const noexcept { ttas_controller_free(c); }
};
using PlantPtr = std::unique_ptr<TtasPlant, PlantDeleter>;
using ControllerPtr = std::unique_ptr<TtasController, ControllerDeleter>;
struct MeterDeleter {
    void operator()(TtasMeter *m) const noexcept { ttas_meter_free(m); }
};
using MeterPtr = std::unique_ptr<TtasMeter, MeterDeleter>;

void check(TtasStatus s, const char *what) {
    if (s != TTAS_OK) {
        std::array<char, 512> msg{};
        ttas_last_error_message(msg.data(), msg.size(), nullptr);
        throw std::runtime_error(std::string(what) + ": " + msg.data());
    }
}

void bits(double x) {
    std::uint64_t u = 0;
    std::memcpy(&u, &x, sizeof u);
    std::printf(" %016" PRIx64, u);
}

void run(std::int32_t law, const char *name) {
    TtasPlantParams pp{};
    TtasControllerParams cp{};
    check(ttas_plant_params_default(&pp), "params");
    check(ttas_controller_params_default(&cp), "params");
    cp.law = law;
    if (law == TTAS_LAW_LINE_DAMPER) {
        cp.damping = 100.0;
    }
    TtasPlant *raw_plant = nullptr;
    check(ttas_plant_new(&pp, &raw_plant), "ttas_plant_new");
    PlantPtr plant(raw_plant);
    TtasController *raw_ctl = nullptr;
    check(ttas_controller_new(&cp, &raw_ctl), "ttas_controller_new");
    ControllerPtr ctl(raw_ctl);
    TtasMeter *raw_meter = nullptr;
    check(ttas_meter_new(&raw_meter), "ttas_meter_new");
    MeterPtr meter(raw_meter);
    std::printf("# %s\n", name);
    TtasMeasurement m{};
    TtasPlantOutput o{};
    std::array<double, 3> cmd{};
    for (int k = 0; k < 3000; ++k) {
        check(ttas_plant_measurement(plant.get(), &m), "measurement");
        check(ttas_controller_update(ctl.get(), &m, cmd.data()), "update");
        check(ttas_plant_step(plant.get(), pp.sample_period, cmd.data(), &o), "step");
        check(ttas_meter_push(meter.get(), &o), "meter");
        for (double x : {o.t, o.theta, o.psi, o.theta_dot, o.psi_dot, o.hoist_tension}) bits(x);
        for (double x : o.tension) bits(x);
        for (double x : o.payload_position) bits(x);
        for (double x : o.line_length) bits(x);
        for (double x : o.command) bits(x);
        std::printf("\n");
        if (o.flags & (TTAS_FLAG_SLACK_ROPE | TTAS_FLAG_SINGULAR)) break;
    }
    TtasSwingSummary sum{};
    check(ttas_meter_summary(meter.get(), &sum), "summary");
    std::printf("# metrics");
    for (double x : {sum.theta_amplitude, sum.psi_amplitude, sum.extent}) bits(x);
    std::printf(" %" PRIu64 "\n", sum.samples);
    if (ttas_plant_step(plant.get(), 0.5, cmd.data(), &o) != TTAS_ERR_INVALID) {
        throw std::runtime_error("a wrong dt was accepted");
    }
}

}  // namespace

int main() {
    try {
        TtasPlant *none = nullptr;
        if (ttas_plant_new(nullptr, &none) != TTAS_ERR_NULL || none != nullptr) {
            throw std::runtime_error("NULL params not refused");
        }
        run(TTAS_LAW_AIR_DAMPING, "air_damping");
        run(TTAS_LAW_LINE_DAMPER, "line_damper");
    } catch (const std::exception &e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    return 0;
}
