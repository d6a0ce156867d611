// evgrid/engine/scenario.hpp — the scenario file: what to simulate, validated before anything runs.
//
// A scenario is a TOML file (format: docs/scenarios.md). load_scenario() checks all of it before
// the run starts: an unknown key, a wrong type, a value out of range, a missing file, a plugin
// that does not exist, is of another kind, or whose version does not match, are each an
// InputError "FILE:LINE: what is wrong; what was expected". Relative paths in the file are
// relative to the scenario file's directory.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "evgrid/engine/plugin_host.hpp"
#include "evgrid/io/synthetic.hpp"
#include "evgrid/io/timeseries.hpp"
#include "evgrid/models/weather.hpp"
#include "evgrid/network_model.hpp"
#include "evgrid/params.hpp"

namespace evgrid {

/// A scenario table that names a plugin: `plugin = "name"`, optional `version = "1"` (a
/// prefix of the plugin's MAJOR.MINOR.PATCH), and the plugin's parameters.
struct PluginRef {
  std::string table;                     ///< "devices.office", "controller", ...
  std::shared_ptr<PluginLibrary> library;
  ParamSet params;
  SourceLocation where;
};

/// `[traces.NAME] generate = "KIND"`: a trace drawn inside the run, at Simulation construction,
/// for the run's days (docs/scenarios.md, "Generated traces"). Every field is resolved by the
/// loader (the resolved scenario.toml lists them all, with the seed used).
struct TraceGenerator {
  /// weather | weather_forecast | office_load | load_forecast
  std::string kind;
  /// The trace's seed: the table's `seed`, else instance_seed(scenario seed, "traces.NAME") >> 1
  /// (63 bits, so that the resolved scenario can write it as a TOML integer).
  std::uint64_t seed = 0;
  /// weather: the site, sample step and temperatures (start_s, days and seed are set when the
  /// trace is generated).
  models::WeatherConfig weather;
  /// weather: one day type per day (`day_types`), or empty and the types drawn per day from
  /// `day_type_weights` (sunny, cloudy, rainy; each >= 0, positive sum).
  std::vector<models::DayType> day_types;
  std::vector<double> day_type_weights;
  /// weather_forecast: the weather trace whose day types the forecast knows, and the forecast
  /// process (its seed is derived from `seed` when generated).
  std::string of;
  models::DayAheadWeatherConfig forecast;
  /// office_load: the generator's options (utc_offset_min and seed set when generated).
  io::OfficeLoadOptions office;
  /// load_forecast: the fitted load model (absolute path) and the sample step, s.
  std::filesystem::path model;
  double step_s = 60.0;
};

struct TraceSpec {
  std::string name;
  std::filesystem::path file;            ///< absolute; empty for a generated or provided trace
  std::vector<std::string> columns;      ///< required columns (empty: all)
  std::string fill = "error";            ///< error | hold | linear | zero
  std::string time_column = "time";
  /// Set for `generate = "KIND"` (then `file` is empty).
  std::optional<TraceGenerator> generator;
  /// `provided = true`: the series is given by the caller (ScenarioOverrides::provided_traces:
  /// the robust_plan planner's forecast scenario gets the run's forecast traces so); a scenario
  /// with a provided trace cannot run on its own.
  std::shared_ptr<const io::TimeSeries> provided;
  SourceLocation where;
};

/// The seed of the plugin instance or trace of table `table` ("devices.evcs1", "planner",
/// "traces.weather"): the scenario seed mixed with the table's name (FNV-1a, then splitmix64),
/// so that adding a device does not change the others' random streams.
std::uint64_t instance_seed(std::uint64_t scenario_seed, const std::string& table);

struct DeviceSpec {
  std::string name;
  std::string bus;                       ///< "" on the copper plate when not given
  std::string phases = "abc";
  PluginRef ref;
};

struct ForecasterSpec {
  std::string name;
  std::string device;                    ///< the device it forecasts
  int device_index = -1;
  PluginRef ref;
};

struct GridSpec {
  std::string model = "copper_plate";    ///< copper_plate | file
  std::filesystem::path file;            ///< absolute, when model = file
  std::string taps = "fixed";            ///< fixed | control
  double v_min_pu = 0.95;                ///< voltage limits for the controllers and the metrics
  double v_max_pu = 1.05;
  SourceLocation where;
};

/// [actuation]: how setpoints reach the devices.
struct ActuationSpec {
  /// Communication latency from the controller's decision (the start of the control step) to
  /// the devices with a controllable point, s; in [0, control step). Default 0.1 s.
  double latency_s = 0.1;
};

/// [measurements]: the site's instruments (evgrid/network_model.hpp). Each channel's reading is
/// the true value averaged over the control step, times (1 + gain error) and rotated by a phase
/// error (both drawn once per run and channel from N(0, std^2), seeded by the scenario seed), plus
/// complex Gaussian noise of standard deviation noise_rel * |value| + noise_abs per part.
struct MeasurementSpec {
  struct Instrument {
    double gain_std = 0.0;       ///< ratio error, relative (0.001 = 0.1 %)
    double phase_std_rad = 0.0;  ///< phase displacement, rad (Power: none)
    double noise_rel = 0.0;      ///< random error per reading, relative
    double noise_abs = 0.0;      ///< random error per reading, V / A / kVA
  };
  /// PMUs: the voltage phasor of each phase of the bus and the current phasor of each phase of
  /// every branch end at the bus.
  std::vector<std::string> pmu_buses;
  /// Power meters: the power drawn at each phase of the bus (its devices and grid-file loads).
  std::vector<std::string> power_buses;
  Instrument voltage, current, power;
  const Instrument& instrument(MeasurementChannel::Kind k) const {
    return k == MeasurementChannel::Kind::Voltage ? voltage : k == MeasurementChannel::Kind::Current ? current : power;
  }
  bool declared = false;         ///< the scenario has a [measurements] table
  SourceLocation where;          ///< the [measurements] table
  SourceLocation pmu_where, power_where;  ///< the pmu_buses / power_buses values (a line or --set)
};

struct OutputSpec {
  std::filesystem::path dir;             ///< run directory (relative to the working directory)
  bool timeseries = true;                ///< write timeseries.csv
  int record_every = 1;                  ///< write every Nth physics step
  bool lcm_log = true;                   ///< `evgrid run` writes run.lcmlog (every message)
};

/// [counterfactual]: the paper's "without control" run beside the controlled one (metrics.json
/// "no_control", the improvement factors), on the same scenario and the controlled run's plans.
struct CounterfactualSpec {
  bool enabled = true;                   ///< off for studies that have an uncontrolled arm
  std::shared_ptr<PluginLibrary> controller;  ///< default: `uncontrolled` (run with its defaults)
  /// Also the seed paper's construction (metrics.json "no_control_paper"): the controlled run
  /// with every storage device's power removed, the grid solved again at every physics step.
  bool paper = true;
};

struct Scenario {
  std::filesystem::path file;            ///< absolute path of the scenario file
  std::string name;
  std::string description;
  double start_s = 0.0;                  ///< UTC seconds
  int utc_offset_min = 0;                ///< offset of `start`; used for local times in outputs
  int days = 1;
  std::uint64_t seed = 1;
  double dt_phys_s = 5.0;
  double dt_ctrl_s = 30.0;
  double dispatch_period_s = 300.0;
  /// [clock] forecast_horizon_s, s: 0 = every forecast reaches to the end of the current
  /// dispatch period; > 0 = over max(the rest of the period, forecast_horizon_s), in whole
  /// control steps (a multiple of dt_ctrl_s, at most a day).
  double forecast_horizon_s = 0.0;
  GridSpec grid;
  std::vector<TraceSpec> traces;
  std::vector<DeviceSpec> devices;
  std::vector<ForecasterSpec> forecasters;
  PluginRef planner;
  PluginRef estimator;
  PluginRef controller;
  ActuationSpec actuation;
  MeasurementSpec measurements;
  CounterfactualSpec counterfactual;
  OutputSpec output;
  std::vector<std::filesystem::path> plugin_path;  ///< absolute: --plugin-path, then plugin_path
  /// Folders where relative file paths not found beside the scenario are looked for, in order
  /// (absolute): the scenario's data_path, then EVGRID_DATA_PATH. The installed data folder
  /// (<dir of evgrid>/../share/evgrid) is searched last and is not listed here.
  std::vector<std::filesystem::path> data_path;
  /// The scenario with every default filled in, as TOML: written to the run directory.
  std::string resolved_toml;

  std::int64_t control_steps() const;     ///< over all days
  int phys_per_ctrl() const { return static_cast<int>(dt_ctrl_s / dt_phys_s + 0.5); }
  int ctrl_per_period() const { return static_cast<int>(dispatch_period_s / dt_ctrl_s + 0.5); }
  /// Control steps a forecast covers at step_in_period: to the period's end, or
  /// forecast_horizon_s rounded up to whole control steps if that is longer.
  int forecast_steps(int step_in_period) const;
};

/// What the command line changes in a scenario (`evgrid run|validate`), applied to the file's
/// TOML before anything is validated, so that every value goes through the same checks. Errors
/// about an overridden value name the argument ("--set KEY=VALUE: ...") instead of FILE:LINE.
struct ScenarioOverrides {
  std::filesystem::path output_dir;      ///< replaces [output] dir when not empty
  /// --controller NAME: the same plugin as the scenario's keeps the [controller] table (its
  /// parameters); another plugin replaces the table by {plugin = NAME}, so the old plugin's
  /// parameters are not passed to it (give the new one's with --set controller.KEY=VALUE; keys
  /// it does not declare are refused).
  std::string controller;
  /// --set KEY=VALUE, in order, after --controller: a dotted key into the scenario's tables
  /// (days=2, controller.backend=clp, devices.bess1.capacity_kwh=500, output.lcm_log=false);
  /// VALUE is a TOML value, and any other text is a string (also where the key expects a string:
  /// devices.x.bus=650 is the bus "650"). Missing tables are created; array elements cannot be
  /// set. A relative path in VALUE is relative to the working directory.
  std::vector<std::string> set;
  std::optional<std::uint64_t> seed;     ///< --seed N: the scenario's seed (last)
  /// --plugin-path DIR: searched before the scenario's plugin_path. Must exist.
  std::vector<std::filesystem::path> plugin_path;
  /// The series of the scenario's `[traces.NAME] provided = true` traces, by NAME (the caller's
  /// own traces, e.g. the run's day-ahead forecasts for the robust_plan planner's forecast
  /// scenario, or `evgrid plan --trace NAME=FILE`). A provided trace without a series here, or a
  /// series for a trace the scenario does not declare `provided`, is an InputError; the
  /// series must have the trace's `columns`.
  std::map<std::string, std::shared_ptr<const io::TimeSeries>> provided_traces;
};

/// Validates the parameters of one plugin given as the body of a TOML table (e.g.
/// "capacity_kwh = 300\ns_max_kva = 150"), exactly as a scenario table would be. `source`
/// names it in messages; `traces` are the trace names a trace parameter may name. For tests and
/// tools. Throws InputError.
ParamSet parse_plugin_params(const PluginLibrary& lib, const std::string& toml_body,
                             const std::string& source = "<params>",
                             const std::vector<std::string>& traces = {});

/// Parses and validates a scenario. Throws InputError (bad content) or PluginError (a plugin
/// library on the search path is unusable and was asked for).
Scenario load_scenario(const std::filesystem::path& file, const ScenarioOverrides& o = {});

}  // namespace evgrid
