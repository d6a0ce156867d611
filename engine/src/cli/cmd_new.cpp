// `evgrid new KIND NAME [-o DIR]`: writes a plugin project that builds outside the evgrid tree
// against an installed evgrid (find_package(evgrid), docs/sdk.md): CMakeLists.txt, NAME.cpp (a
// working plugin of that kind), README.md, test/NAME.toml (a one-day scenario using the plugin)
// and .gitignore.
//
// The templates are raw strings in this file, so that the command is one self-contained source
// and nothing has to be found at run time; tests/integration/sdk_test.sh builds and runs the
// project of every kind against an installed evgrid. Placeholders: @name@ (the plugin name),
// @Class@ (its class), @kind@, @api@ (plugin API version), @version@ (evgrid's version).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <string>
#include <system_error>
#include <vector>

#include "commands.hpp"
#include "evgrid/engine/plugin_host.hpp"
#include "evgrid/plugin.h"

namespace fs = std::filesystem;

namespace evgrid::cli {

namespace {

// ------------------------------------------------------------------------------------------------
// Files common to every kind

constexpr const char* kCMakeLists = R"TEMPLATE(# The evgrid @kind@ plugin `@name@`, built against an installed evgrid (made by
# `evgrid new @kind@ @name@`; evgrid's docs/sdk.md):
#
#   cmake -S . -B build -G Ninja -DCMAKE_PREFIX_PATH=<evgrid prefix>
#   cmake --build build
#   ctest --test-dir build --output-on-failure
cmake_minimum_required(VERSION 3.20)
project(@name@ VERSION 1.0.0 LANGUAGES CXX)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# evgrid::sdk, EVGRID_EXECUTABLE, EVGRID_PLUGIN_API_VERSION and evgrid_add_plugin().
find_package(evgrid REQUIRED)

# Builds the target evgrid_@kind@_@name@ (evgrid_@kind@_@name@.so) into ${CMAKE_BINARY_DIR}/plugins;
# `cmake --install build --prefix P` puts it into P/lib/evgrid/plugins.
evgrid_add_plugin(@name@ KIND @kind@ SOURCES @name@.cpp)
target_compile_options(evgrid_@kind@_@name@ PRIVATE -Wall -Wextra)

enable_testing()
# The plugin in its test scenario, run by the installed evgrid: first the old run directory is
# removed, then the scenario runs, then its metrics.json must say the run finished.
set(run_dir "${CMAKE_BINARY_DIR}/test-run")
add_test(NAME @name@_clean COMMAND ${CMAKE_COMMAND} -E rm -rf "${run_dir}")
add_test(NAME @name@_run
  COMMAND "${EVGRID_EXECUTABLE}" run "${CMAKE_CURRENT_SOURCE_DIR}/test/@name@.toml"
          --plugin-path "${CMAKE_BINARY_DIR}/plugins" -o "${run_dir}")
add_test(NAME @name@_finished COMMAND ${CMAKE_COMMAND} -E cat "${run_dir}/metrics.json")
set_tests_properties(@name@_clean PROPERTIES FIXTURES_SETUP @name@_clean)
set_tests_properties(@name@_run PROPERTIES FIXTURES_REQUIRED @name@_clean FIXTURES_SETUP @name@_run)
set_tests_properties(@name@_finished PROPERTIES FIXTURES_REQUIRED @name@_run
  PASS_REGULAR_EXPRESSION "\"status\": \"finished\"")
)TEMPLATE";

constexpr const char* kGitignore = R"TEMPLATE(build/
)TEMPLATE";

constexpr const char* kReadme = R"TEMPLATE(# @name@: an evgrid @kind@ plugin

@summary@

Made by `evgrid new @kind@ @name@` (evgrid @version@, plugin API @api@). The plugin is the
class `@Class@` in `@name@.cpp` and its `EVGRID_PLUGIN(...)` line; evgrid's `docs/plugins.md`
describes the SDK and `docs/sdk.md` the installed SDK this project builds against.

## Build and test

It needs an installed evgrid (from evgrid's build: `cmake --install build/release --prefix P`):

    cmake -S . -B build -G Ninja -DCMAKE_PREFIX_PATH=P
    cmake --build build
    ctest --test-dir build --output-on-failure

The build writes `build/plugins/evgrid_@kind@_@name@.so`. The test runs `test/@name@.toml` (one
day on the copper plate, with the synthetic office load shipped with evgrid) with the installed
`evgrid` and checks that the run's `metrics.json` says `"status": "finished"`; the run directory
is `build/test-run/` (`timeseries.csv`, `events.csv`, `report.html`, ...).

## Use it in a scenario

@usage@
Run it with the plugin's folder on the plugin search path:

    P/bin/evgrid run test/@name@.toml --plugin-path build/plugins -o run

or put the folder in the scenario (`plugin_path = ["../build/plugins"]`, relative to the
scenario file) or in `EVGRID_PLUGIN_PATH`. `cmake --install build --prefix P` installs the plugin
into `P/lib/evgrid/plugins`, where the evgrid of prefix P finds it without any of these.
`P/bin/evgrid plugins --plugin-path build/plugins` lists it.

Relative file names in a scenario (`traces/default/office_load.csv`) are looked up beside the
scenario file, then in its `data_path` folders, `EVGRID_DATA_PATH` and evgrid's data folder
`P/share/evgrid` (`grids/`, `traces/`, `scenarios/`).

## Parameters

@parameters@
`P/bin/evgrid plugins --describe @name@ --plugin-path build/plugins` prints them as evgrid sees
them (type, unit, default, range).
)TEMPLATE";

// The scenario's first part, the same for every kind; each kind adds its own tables.
constexpr const char* kScenarioHead = R"TEMPLATE(# Test scenario of the @kind@ plugin `@name@` (made by `evgrid new @kind@ @name@`): one weekday
# of a synthetic office load on the copper plate, tracking a dispatch plan. The traces are
# evgrid's own (the data search path finds them in <evgrid prefix>/share/evgrid).
name = "@name@"
description = "@description@"
start = 2023-05-15T00:00:00+02:00
days = 1
seed = 1

[clock]
physics_step_s = 5
control_step_s = 30
dispatch_period_s = 300

[grid]
model = "copper_plate"

[traces.office]
file = "traces/default/office_load.csv"
columns = ["p_kw", "q_kvar"]

[devices.office]
plugin = "load"
trace = "office"
p_column = "p_kw"
q_column = "q_kvar"
)TEMPLATE";

constexpr const char* kCsvPlan = R"TEMPLATE(
[planner]
plugin = "csv_plan"
file = "traces/default/dispatch_plan.csv"
)TEMPLATE";

constexpr const char* kBattery = R"TEMPLATE(
[devices.battery]
plugin = "bess"
capacity_kwh = 50
s_max_kva = 20
soc_init = 0.5
)TEMPLATE";

constexpr const char* kUncontrolled = R"TEMPLATE(
[controller]
plugin = "uncontrolled"
)TEMPLATE";

// ------------------------------------------------------------------------------------------------
// Controller

constexpr const char* kControllerCpp = R"TEMPLATE(// Controller plugin `@name@` (made by `evgrid new controller @name@`): the batteries track the
// dispatch plan at the grid connection point (GCP).
//
// Every control step the host calls compute() with the estimated GCP power of the last control
// step (in.grid->gcp_p_kw, load convention: > 0 is import), the plan's value for the current
// dispatch period (in.p_disp_kw) and the status of every device's control points. The tracking
// error e = gcp_p_kw - p_disp_kw is what the site draws above the plan; the batteries together
// move their power by -gain * e (a battery's p > 0 charges it), so the GCP power settles on the
// plan within a few steps: an integral controller of the GCP error. Each battery takes a share
// proportional to its admissible range [p_min_kw, p_max_kw] (which its battery management already
// narrows near the SoC limits); the host checks every setpoint against that range again, clips
// it and records the clipping in events.csv.
//
// Devices are chosen by what they are (their role), never by plugin name: any plugin that
// declares DeviceRole::Storage is a battery here. Setpoints left NaN mean "no setpoint": the
// other devices follow their own behaviour.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace {

class @Class@ final : public evgrid::Controller {
 public:
  // The parameters of the [controller] table. The host checks the scenario against this list
  // (unknown keys, types, ranges) and fills in the defaults before constructing the plugin.
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {
        p::number("gain", "1", 0.8, 0.0, 1.0,
                  "Share of the GCP tracking error the batteries correct per control step."),
        p::number("deadband_kw", "kW", 0.0, 0.0, 1e6,
                  "A tracking error smaller than this is left alone."),
    };
  }

  explicit @Class@(const evgrid::ParamSet& ps)
      : gain_(ps.number("gain")), deadband_kw_(ps.number("deadband_kw")) {}

  void compute(const evgrid::ControllerInput& in, evgrid::ControllerOutput& out) override {
    double error_kw = in.grid->gcp_p_kw - in.p_disp_kw;
    if (std::abs(error_kw) <= deadband_kw_) error_kw = 0.0;

    // The batteries' control points that accept an active-power setpoint, and their ranges.
    auto is_battery_point = [&](std::size_t d, std::size_t i) {
      return in.devices[d].role == evgrid::DeviceRole::Storage && in.status[d][i].controllable_p;
    };
    double range_kw = 0.0;
    int points = 0;
    for (std::size_t d = 0; d < in.devices.size(); ++d) {
      for (std::size_t i = 0; i < in.status[d].size(); ++i) {
        if (!is_battery_point(d, i)) continue;
        range_kw += in.status[d][i].p_max_kw - in.status[d][i].p_min_kw;
        ++points;
      }
    }
    if (points == 0) return;  // no battery: every setpoint stays NaN

    // Each takes a share of the change in proportion to its range (equal shares if none has one).
    const double change_kw = -gain_ * error_kw;
    for (std::size_t d = 0; d < in.devices.size(); ++d) {
      for (std::size_t i = 0; i < in.status[d].size(); ++i) {
        if (!is_battery_point(d, i)) continue;
        const evgrid::PointStatus& s = in.status[d][i];
        const double share = range_kw > 0.0 ? (s.p_max_kw - s.p_min_kw) / range_kw : 1.0 / points;
        out.setpoints[d][i].p_kw = std::clamp(s.p_kw + share * change_kw, s.p_min_kw, s.p_max_kw);
      }
    }
  }

 private:
  double gain_;
  double deadband_kw_;
};

}  // namespace

EVGRID_PLUGIN(@Class@, controller, "@name@", "1.0.0",
              "Batteries track the dispatch plan at the GCP (integral control of the error)")
)TEMPLATE";

constexpr const char* kControllerScenario = R"TEMPLATE(
[controller]
plugin = "@name@"
gain = 0.8
)TEMPLATE";

constexpr const char* kControllerUsage = R"TEMPLATE(The scenario names it as its controller; it controls every device whose plugin declares the role
`storage` (the `bess` plugin, or yours):

    [controller]
    plugin = "@name@"
    gain = 0.8
)TEMPLATE";

constexpr const char* kControllerParams = R"TEMPLATE(| name | unit | default | range | meaning |
|---|---|---|---|---|
| `gain` | 1 | 0.8 | [0, 1] | share of the GCP tracking error the batteries correct per control step |
| `deadband_kw` | kW | 0 | [0, 1e6] | a tracking error smaller than this is left alone |
)TEMPLATE";

// ------------------------------------------------------------------------------------------------
// Forecaster

constexpr const char* kForecasterCpp = R"TEMPLATE(// Forecaster plugin `@name@` (made by `evgrid new forecaster @name@`): exponential smoothing of
// one device's measured power, held over the horizon.
//
// A forecaster belongs to one device (its `device = "..."` key in the scenario). Every control
// step the host calls forecast() with the latest measurements and the horizon: req.steps values,
// one per control step of req.dt_s seconds from req.t0_s to the end of the dispatch period (or
// over [clock] forecast_horizon_s if that is longer: the horizon may reach past the day and the
// run). The forecast is the smoothed level
//     level = alpha * latest + (1 - alpha) * level
// of the device's measured power (evgrid::latest_power: the sum over its control points, load
// convention), for every step of the horizon. alpha = 1 is plain persistence.
#include <evgrid/sdk.hpp>

#include <cstddef>
#include <vector>

namespace {

class @Class@ final : public evgrid::Forecaster {
 public:
  // The parameters of the [forecasters.X] table, checked by the host before the run.
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {p::number("alpha", "1", 0.3, 0.01, 1.0,
                      "Weight of the latest measurement in the smoothed level (1 = persistence).")};
  }

  explicit @Class@(const evgrid::ParamSet& ps) : alpha_(ps.number("alpha")) {}

  void init(const evgrid::RunInfo&, const evgrid::DeviceDescription&) override { started_ = false; }

  void forecast(const evgrid::ForecastRequest& req, evgrid::Forecast& out) override {
    const evgrid::Setpoint latest = evgrid::latest_power(req);
    if (!started_) {
      p_kw_ = latest.p_kw;
      q_kvar_ = latest.q_kvar;
      started_ = true;
    } else {
      p_kw_ = alpha_ * latest.p_kw + (1.0 - alpha_) * p_kw_;
      q_kvar_ = alpha_ * latest.q_kvar + (1.0 - alpha_) * q_kvar_;
    }
    // The host has set out.device, out.t0_s and out.dt_s; the values are ours to fill.
    out.p_kw.assign(static_cast<std::size_t>(req.steps), p_kw_);
    out.q_kvar.assign(static_cast<std::size_t>(req.steps), q_kvar_);
  }

 private:
  double alpha_;
  bool started_ = false;
  double p_kw_ = 0.0;
  double q_kvar_ = 0.0;
};

}  // namespace

EVGRID_PLUGIN(@Class@, forecaster, "@name@", "1.0.0",
              "Exponential smoothing of the device's measured power, held over the horizon")
)TEMPLATE";

constexpr const char* kForecasterScenario = R"TEMPLATE(
[forecasters.office_forecast]
plugin = "@name@"
device = "office"
alpha = 0.3
)TEMPLATE";

constexpr const char* kForecasterUsage = R"TEMPLATE(A forecaster table names the device it forecasts:

    [forecasters.office_forecast]
    plugin = "@name@"
    device = "office"
    alpha = 0.3

Its forecasts go to the controller (`ControllerInput::forecasts`, one per forecaster table);
the test scenario's `uncontrolled` controller does not read them, a model-predictive controller
such as `rt_mpc` does.
)TEMPLATE";

constexpr const char* kForecasterParams = R"TEMPLATE(| name | unit | default | range | meaning |
|---|---|---|---|---|
| `alpha` | 1 | 0.3 | [0.01, 1] | weight of the latest measurement in the smoothed level (1 = persistence) |
)TEMPLATE";

// ------------------------------------------------------------------------------------------------
// Device

constexpr const char* kDeviceCpp = R"TEMPLATE(// Device plugin `@name@` (made by `evgrid new device @name@`): an electric water heater, a
// flexible load with a thermostat.
//
// The tank is one heat capacity C (kWh/K) at temperature T, heated by an element of p_rated_kw
// and cooled by the hot-water draw and its losses, lumped into draw_kw (thermal kW):
//     C dT/dt = p - draw_kw
// Without a setpoint the thermostat switches the element on at t_min_c and off at t_max_c. A
// controller may set the power instead (anything in [0, p_rated_kw]); the thermostat still
// keeps T inside [t_min_c, t_max_c], which status() reports as the admissible range.
//
// The host calls, every control step: status() (what a controller sees), apply() (the
// setpoints, already clipped to that range), then step() once per physics step. Powers follow
// the load convention (> 0 is consumption) and are split evenly over the device's phases.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

namespace {

// DeviceWith<IChannels>: the device adds its own columns to timeseries.csv ("<name>.temp_c").
class @Class@ final : public evgrid::DeviceWith<evgrid::IChannels> {
 public:
  // What this device is: controllers, planners and the metrics select devices by role.
  static constexpr evgrid::DeviceRole role = evgrid::DeviceRole::FlexibleLoad;

  // The parameters of the [devices.X] table, checked by the host before the run.
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {
        p::number("p_rated_kw", "kW", 3.0, 0.1, 1000.0, "Power of the heating element."),
        p::number("heat_capacity_kwh_per_k", "kWh/K", 0.35, 0.01, 100.0,
                  "Heat capacity of the tank (0.35 kWh/K: 300 l of water)."),
        p::number("draw_kw", "kW", 0.3, 0.0, 1000.0,
                  "Mean thermal power taken by the hot-water draw and the losses."),
        p::number("t_min_c", "degC", 50.0, 0.0, 100.0, "The thermostat switches on at this temperature."),
        p::number("t_max_c", "degC", 60.0, 0.0, 100.0, "The thermostat switches off at this temperature."),
        p::number("t_init_c", "degC", 55.0, 0.0, 100.0, "Temperature at the start of the run."),
    };
  }

  explicit @Class@(const evgrid::ParamSet& ps)
      : p_rated_(ps.number("p_rated_kw")), c_(ps.number("heat_capacity_kwh_per_k")),
        draw_(ps.number("draw_kw")), t_min_(ps.number("t_min_c")), t_max_(ps.number("t_max_c")),
        t_(ps.number("t_init_c")) {
    // Checks only the plugin can make: reported at the scenario line of the key.
    if (t_min_ >= t_max_) ps.fail("t_min_c", "must be below t_max_c");
    if (t_ < t_min_ || t_ > t_max_) ps.fail("t_init_c", "must be inside [t_min_c, t_max_c]");
  }

  void init(const evgrid::RunInfo&, const evgrid::DeviceDescription& self) override {
    phases_ = 0;
    for (int ph = 0; ph < evgrid::kPhases; ++ph) {
      on_phase_[ph] = self.phases.find(static_cast<char>('a' + ph)) != std::string::npos;
      phases_ += on_phase_[ph] ? 1 : 0;
    }
  }

  // IChannels: extra columns of timeseries.csv, without the "<device>." prefix.
  std::vector<std::string> channels() const override { return {"temp_c"}; }
  void channel_values(std::span<double> out) const override { out[0] = t_; }

  // One control point: the element. The thermostat's limits are the admissible range.
  std::vector<evgrid::PointStatus> status(double) const override {
    evgrid::PointStatus s;
    s.controllable_p = true;
    s.p_kw = p_;
    s.p_min_kw = t_ <= t_min_ ? p_rated_ : 0.0;  // too cold: must heat
    s.p_max_kw = t_ >= t_max_ ? 0.0 : p_rated_;  // hot enough: may not heat
    return {s};
  }

  // The controller's setpoint for the next control step; NaN = none (thermostat).
  void apply(std::span<const evgrid::Setpoint> setpoints) override { p_set_ = setpoints[0].p_kw; }

  evgrid::PhasePower step(double, double dt_s, const evgrid::PortVoltage&) override {
    if (t_ <= t_min_) heating_ = true;
    if (t_ >= t_max_) heating_ = false;
    double p = std::isnan(p_set_) ? (heating_ ? p_rated_ : 0.0) : std::clamp(p_set_, 0.0, p_rated_);
    if (t_ <= t_min_) p = p_rated_;  // the thermostat overrides the setpoint at its limits
    if (t_ >= t_max_) p = 0.0;
    t_ += (p - draw_) * (dt_s / 3600.0) / c_;
    p_ = p;
    evgrid::PhasePower out;
    for (int ph = 0; ph < evgrid::kPhases; ++ph) {
      if (on_phase_[ph]) out.p_kw[ph] = p / phases_;
    }
    return out;
  }

 private:
  double p_rated_, c_, draw_, t_min_, t_max_;
  double t_;                  // tank temperature, degC
  double p_ = 0.0;            // power of the last physics step, kW
  double p_set_ = evgrid::kNaN;
  bool heating_ = false;      // thermostat state
  std::array<bool, evgrid::kPhases> on_phase_{true, true, true};
  int phases_ = 3;
};

}  // namespace

EVGRID_PLUGIN(@Class@, device, "@name@", "1.0.0",
              "Electric water heater: a thermostatic flexible load")
)TEMPLATE";

constexpr const char* kDeviceScenario = R"TEMPLATE(
[devices.@name@]
plugin = "@name@"
p_rated_kw = 3.0
t_init_c = 52.0
)TEMPLATE";

constexpr const char* kDeviceUsage = R"TEMPLATE(One `[devices.X]` table per instance (X is its name in the outputs: `X.p_kw`, `X.temp_c` in
`timeseries.csv`); with a grid file, `bus` and `phases` say where it is connected:

    [devices.water_heater]
    plugin = "@name@"
    p_rated_kw = 3.0
)TEMPLATE";

constexpr const char* kDeviceParams = R"TEMPLATE(| name | unit | default | range | meaning |
|---|---|---|---|---|
| `p_rated_kw` | kW | 3 | [0.1, 1000] | power of the heating element |
| `heat_capacity_kwh_per_k` | kWh/K | 0.35 | [0.01, 100] | heat capacity of the tank (0.35: 300 l of water) |
| `draw_kw` | kW | 0.3 | [0, 1000] | mean thermal power of the hot-water draw and the losses |
| `t_min_c` | degC | 50 | [0, 100] | the thermostat switches on at this temperature |
| `t_max_c` | degC | 60 | [0, 100] | the thermostat switches off at this temperature |
| `t_init_c` | degC | 55 | [0, 100] | temperature at the start of the run, inside [t_min_c, t_max_c] |
)TEMPLATE";

// ------------------------------------------------------------------------------------------------
// Estimator

constexpr const char* kEstimatorCpp = R"TEMPLATE(// Estimator plugin `@name@` (made by `evgrid new estimator @name@`): a low-pass filter of the
// measured grid connection point (GCP) power.
//
// Every control step the host calls estimate() with the measurements of the last control step
// (the GCP power averaged over it, the device-bus voltages, every device's status) and the grid
// state it hands to the controller. This one passes the voltages on and filters the GCP power:
//     p_est = alpha * p_measured + (1 - alpha) * p_est
// alpha = 1 gives the measurement itself (the `ideal` estimator). Measurements::grid is the TRUE
// state (this template, like `ideal` and `noisy`, works on the truth); an estimator that models a
// real one works from the instruments' readings, Measurements::channels, and RunInfo::network
// (docs/plugins.md, "Estimators"; plugins/estimators/wls). On an AC grid it must fill
// GridState::node_v, the full state the engine linearizes the grid model at (copied here).
#include <evgrid/sdk.hpp>

#include <vector>

namespace {

class @Class@ final : public evgrid::Estimator {
 public:
  // The parameters of the [estimator] table, checked by the host before the run.
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {p::number("alpha", "1", 0.5, 0.01, 1.0,
                      "Weight of the latest GCP measurement in the estimate (1 = no filter).")};
  }

  explicit @Class@(const evgrid::ParamSet& ps) : alpha_(ps.number("alpha")) {}

  void init(const evgrid::RunInfo&) override { started_ = false; }

  void estimate(const evgrid::Measurements& m, evgrid::GridState& est) override {
    if (!started_) {
      p_kw_ = m.grid.gcp_p_kw;
      q_kvar_ = m.grid.gcp_q_kvar;
      started_ = true;
    } else {
      p_kw_ = alpha_ * m.grid.gcp_p_kw + (1.0 - alpha_) * p_kw_;
      q_kvar_ = alpha_ * m.grid.gcp_q_kvar + (1.0 - alpha_) * q_kvar_;
    }
    est = m.grid;  // the device voltages as measured
    est.gcp_p_kw = p_kw_;
    est.gcp_q_kvar = q_kvar_;
  }

 private:
  double alpha_;
  bool started_ = false;
  double p_kw_ = 0.0;
  double q_kvar_ = 0.0;
};

}  // namespace

EVGRID_PLUGIN(@Class@, estimator, "@name@", "1.0.0", "Low-pass filter of the measured GCP power")
)TEMPLATE";

constexpr const char* kEstimatorScenario = R"TEMPLATE(
[estimator]
plugin = "@name@"
alpha = 0.5
)TEMPLATE";

constexpr const char* kEstimatorUsage = R"TEMPLATE(The scenario's one estimator (the default is `ideal`):

    [estimator]
    plugin = "@name@"
    alpha = 0.5

Its estimate is what the controller sees (`ControllerInput::grid`); the test scenario's
`uncontrolled` controller does not read it, a controller such as `rt_mpc` does.
)TEMPLATE";

constexpr const char* kEstimatorParams = R"TEMPLATE(| name | unit | default | range | meaning |
|---|---|---|---|---|
| `alpha` | 1 | 0.5 | [0.01, 1] | weight of the latest GCP measurement in the estimate (1 = no filter) |
)TEMPLATE";

// ------------------------------------------------------------------------------------------------
// Planner

constexpr const char* kPlannerCpp = R"TEMPLATE(// Planner plugin `@name@` (made by `evgrid new planner @name@`): a flat day-ahead dispatch plan
// that also brings the batteries to a target state of charge by the day's end.
//
// At each local midnight the host calls plan() with the day (in.periods dispatch periods of
// in.period_s seconds) and every device's status at the day's first control step. The plan is
// one value per period, kW at the grid connection point (load convention, > 0 is import):
//     p_base_kw + (energy the batteries need to reach soc_target) / (length of the day)
// Batteries are the devices whose role is DeviceRole::Storage, whatever their plugin. What the
// planner did goes to events.csv (source "planner") through in.events.
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <span>
#include <vector>

namespace {

class @Class@ final : public evgrid::Planner {
 public:
  // The parameters of the [planner] table, checked by the host before the run.
  static std::vector<evgrid::ParamSpec> parameters() {
    namespace p = evgrid::param;
    return {
        p::number("p_base_kw", "kW", 10.0, -1e6, 1e6,
                  "Dispatch value of every period before the battery term (load convention)."),
        p::number("soc_target", "1", 0.5, 0.0, 1.0, "State of charge the batteries reach at the day's end."),
    };
  }

  explicit @Class@(const evgrid::ParamSet& ps)
      : p_base_kw_(ps.number("p_base_kw")), soc_target_(ps.number("soc_target")) {}

  void plan(const evgrid::PlannerInput& in, std::span<double> plan_kw) override {
    // Energy drawn from the grid to bring every battery to soc_target (negative: given back).
    double energy_kwh = 0.0;
    for (std::size_t d = 0; d < in.devices.size(); ++d) {
      if (in.devices[d].role != evgrid::DeviceRole::Storage) continue;
      for (const evgrid::PointStatus& s : in.status[d]) {
        if (std::isnan(s.soc) || std::isnan(s.energy_capacity_kwh)) continue;
        const double stored_kwh = (soc_target_ - s.soc) * s.energy_capacity_kwh;
        const double eta_c = std::isnan(s.charge_efficiency) ? 1.0 : s.charge_efficiency;
        const double eta_d = std::isnan(s.discharge_efficiency) ? 1.0 : s.discharge_efficiency;
        energy_kwh += stored_kwh > 0.0 ? stored_kwh / eta_c : stored_kwh * eta_d;
      }
    }
    const double day_h = in.periods * in.period_s / 3600.0;
    const double battery_kw = energy_kwh / day_h;
    std::fill(plan_kw.begin(), plan_kw.end(), p_base_kw_ + battery_kw);

    char line[160];
    std::snprintf(line, sizeof line, "day %d: base %.3f kW, batteries %+.3f kW (%+.3f kWh to SoC %.3f)",
                  in.day_index, p_base_kw_, battery_kw, energy_kwh, soc_target_);
    in.events->push_back({"plan", line});
  }

 private:
  double p_base_kw_;
  double soc_target_;
};

}  // namespace

EVGRID_PLUGIN(@Class@, planner, "@name@", "1.0.0",
              "Flat dispatch plan that brings the batteries to a target SoC by the day's end")
)TEMPLATE";

constexpr const char* kPlannerScenario = R"TEMPLATE(
[planner]
plugin = "@name@"
p_base_kw = 12.0
soc_target = 0.6
)TEMPLATE";

constexpr const char* kPlannerUsage = R"TEMPLATE(The scenario's one planner, called at every local midnight:

    [planner]
    plugin = "@name@"
    p_base_kw = 12.0
    soc_target = 0.6

The plan of every dispatch period is the column `p_disp_kw` of the run's `tracking_errors.csv`;
the line the planner writes each day is in `events.csv` (source `planner`, event `plan`).
)TEMPLATE";

constexpr const char* kPlannerParams = R"TEMPLATE(| name | unit | default | range | meaning |
|---|---|---|---|---|
| `p_base_kw` | kW | 10 | [-1e6, 1e6] | dispatch value of every period before the battery term |
| `soc_target` | 1 | 0.5 | [0, 1] | state of charge the batteries reach at the day's end |
)TEMPLATE";

// ------------------------------------------------------------------------------------------------

struct KindTemplates {
  const char* kind;
  const char* cpp;
  const char* scenario_tail;  // after kScenarioHead
  const char* usage;
  const char* parameters;
  const char* summary;
  const char* description;    // the scenario's description
};

const std::vector<KindTemplates>& kinds() {
  static const std::vector<KindTemplates> all = {
      {"controller", kControllerCpp, kControllerScenario, kControllerUsage, kControllerParams,
       "A controller: every control step the batteries (devices of role `storage`) track the "
       "dispatch plan at the grid connection point, correcting a share of the tracking error.",
       "Office load and a battery; the battery tracks the plan"},
      {"forecaster", kForecasterCpp, kForecasterScenario, kForecasterUsage, kForecasterParams,
       "A forecaster: exponential smoothing of one device's measured power, held over the "
       "horizon.",
       "Office load forecast by exponential smoothing"},
      {"device", kDeviceCpp, kDeviceScenario, kDeviceUsage, kDeviceParams,
       "A device: an electric water heater, a flexible load (role `flexible_load`) with a "
       "thermostat, which a controller may also set.",
       "Office load and an electric water heater"},
      {"estimator", kEstimatorCpp, kEstimatorScenario, kEstimatorUsage, kEstimatorParams,
       "An estimator: a low-pass filter of the measured GCP power.",
       "Office load, GCP power estimated by a low-pass filter"},
      {"planner", kPlannerCpp, kPlannerScenario, kPlannerUsage, kPlannerParams,
       "A planner: a flat day-ahead dispatch plan that brings the batteries (role `storage`) to "
       "a target state of charge by the day's end.",
       "Office load and a battery; a flat plan that charges the battery to SoC 0.6"},
  };
  return all;
}

/// The tables after the common head: the kind's own, plus what the scenario still needs.
std::string scenario_tail(const KindTemplates& k) {
  const std::string kind = k.kind;
  if (kind == "controller") return std::string(kBattery) + kCsvPlan + k.scenario_tail;
  if (kind == "forecaster") return std::string(kCsvPlan) + k.scenario_tail + kUncontrolled;
  if (kind == "device") return std::string(k.scenario_tail) + kCsvPlan + kUncontrolled;
  if (kind == "estimator") return std::string(kCsvPlan) + k.scenario_tail + kUncontrolled;
  return std::string(kBattery) + k.scenario_tail + kUncontrolled;  // planner
}

void replace_all(std::string& s, const std::string& from, const std::string& to) {
  for (std::size_t pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size()))
    s.replace(pos, from.size(), to);
}

/// "my_plugin" -> "MyPlugin".
std::string class_name(const std::string& name) {
  std::string out;
  bool up = true;
  for (char c : name) {
    if (c == '_') {
      up = true;
      continue;
    }
    out += up && c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
    up = false;
  }
  return out;
}

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream f(p, std::ios::binary);
  f << text;
  f.close();
  if (!f) fail("cannot write " + p.string(), 1);
}

/// The evgrid prefix this binary runs from, if it is an installed evgrid with its CMake package.
fs::path installed_prefix() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  fs::path prefix = exe.parent_path().parent_path();
  if (fs::exists(prefix / "lib" / "cmake" / "evgrid" / "evgridConfig.cmake", ec)) return prefix;
  return {};
}

}  // namespace

void register_new_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "new", "Write a plugin project (CMake, source, README, test scenario) that builds against the installed evgrid");
  auto kind = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>();
  auto dir = std::make_shared<std::string>();
  cmd->add_option("kind", *kind, "controller | forecaster | device | estimator | planner")->required();
  cmd->add_option("name", *name, "Plugin name, a snake_case identifier (e.g. my_controller)")->required();
  cmd->add_option("-o,--output", *dir, "Folder to write (default: ./NAME); must be new or empty");
  cmd->callback([=] {
    const KindTemplates* k = nullptr;
    std::string names;
    for (const KindTemplates& t : kinds()) {
      if (*kind == t.kind) k = &t;
      names += names.empty() ? t.kind : std::string(" | ") + t.kind;
    }
    if (k == nullptr) fail("new: unknown plugin kind '" + *kind + "'; expected one of " + names, 2);
    static const std::regex snake("[a-z][a-z0-9_]*");
    if (!std::regex_match(*name, snake))
      fail("new: NAME '" + *name + "' is not a snake_case identifier; expected a lower-case letter "
           "followed by lower-case letters, digits and '_' (e.g. my_" + *kind + ")", 2);

    const fs::path out = dir->empty() ? fs::path(*name) : fs::path(*dir);
    std::error_code ec;
    if (fs::exists(out, ec)) {
      if (!fs::is_directory(out, ec))
        fail("new: " + out.string() + " exists and is not a folder; expected a new or empty folder", 2);
      if (!fs::is_empty(out, ec))
        fail("new: " + out.string() + " exists and is not empty; expected a new or empty folder "
             "(choose another with -o DIR)", 2);
    }
    fs::create_directories(out / "test", ec);
    if (ec) fail("new: cannot create " + (out / "test").string() + ": " + ec.message(), 1);

    const std::string cls = class_name(*name);
    auto fill = [&](std::string s) {
      replace_all(s, "@usage@", k->usage);
      replace_all(s, "@parameters@", k->parameters);
      replace_all(s, "@summary@", k->summary);
      replace_all(s, "@description@", k->description);
      replace_all(s, "@name@", *name);
      replace_all(s, "@Class@", cls);
      replace_all(s, "@kind@", k->kind);
      replace_all(s, "@api@", std::to_string(EVGRID_PLUGIN_API_VERSION));
      replace_all(s, "@version@", EVGRID_VERSION);
      return s;
    };
    write_file(out / "CMakeLists.txt", fill(kCMakeLists));
    write_file(out / (*name + ".cpp"), fill(k->cpp));
    write_file(out / "README.md", fill(kReadme));
    write_file(out / "test" / (*name + ".toml"), fill(std::string(kScenarioHead) + scenario_tail(*k)));
    write_file(out / ".gitignore", kGitignore);

    std::printf("evgrid new: the %s plugin '%s' in %s:\n", k->kind, name->c_str(), out.c_str());
    std::printf("  CMakeLists.txt  %s.cpp  README.md  test/%s.toml  .gitignore\n", name->c_str(), name->c_str());
    const fs::path prefix = installed_prefix();
    const std::string pp = prefix.empty() ? std::string("<evgrid prefix>") : prefix.string();
    std::printf("Build and test it:\n");
    std::printf("  cmake -S %s -B %s -G Ninja -DCMAKE_PREFIX_PATH=%s\n", out.c_str(),
                (out / "build").c_str(), pp.c_str());
    std::printf("  cmake --build %s && ctest --test-dir %s --output-on-failure\n",
                (out / "build").c_str(), (out / "build").c_str());
    if (prefix.empty())
      std::printf("(this evgrid is not an installed one: install it first, e.g. "
                  "cmake --install build/release --prefix <evgrid prefix>)\n");

    std::fflush(stdout);
    // A plugin of the same name elsewhere on the search path would be shadowed by this one when
    // its folder comes first (--plugin-path), and would shadow it otherwise.
    try {
      PluginHost host;
      for (const auto& lib : host.find_any(*name))
        if (lib->kind() == kind_from_name(k->kind))
          std::fprintf(stderr,
                       "note: evgrid already has a %s named '%s' (%s); the one found first on "
                       "the plugin search path is used\n",
                       k->kind, name->c_str(), lib->file().c_str());
    } catch (const Error&) {
      // EVGRID_PLUGIN_PATH names a missing folder: `evgrid run` will say so; nothing to add here.
    }
  });
}

}  // namespace evgrid::cli
