// evgrid/engine/generated_traces.hpp — the traces a scenario draws inside the run
// (`[traces.NAME] generate = "KIND"`, docs/scenarios.md "Generated traces").
//
// Kinds (each from the library function the `evgrid synth` / `evgrid forecast` commands use):
//   weather           models::generate_weather for the run's days; the day types given
//                     (`day_types`) or drawn per day from `day_type_weights` with the trace's seed.
//                     Columns ghi_wm2 (W/m²), temp_air_c (°C), ghi_clear_wm2 (W/m²), kc (1).
//   weather_forecast  the day-ahead forecast of the weather trace `of` as an operator has it: it
//                     knows `of`'s day types (the weather regime, as an NWP model knows a front is
//                     coming) but never reads `of`'s values. It is models::day_ahead_forecast (the
//                     process of `evgrid forecast weather`: hourly, smoothed, a daily bias, AR(1)
//                     errors) applied to an INDEPENDENT realisation of the same day types drawn
//                     with this trace's own seed. Consequence: the forecast errors include the
//                     timing of the clouds (the forecast's smoothed index follows clouds that are
//                     not the realisation's), on top of the process's own errors. Same columns.
//   office_load       io::synth_office_load (the `synth load` generator, AR(1) noise included):
//                     p_kw (kW), q_kvar (kvar).
//   load_forecast     calib::load_forecast of a fitted load model (`evgrid forecast load`):
//                     p_kw, q_kvar; deterministic (no seed).
// Every kind spans the run: from the scenario's start to the end of its last day, both included.
//
// Seeds: the trace's (TraceGenerator::seed); the independent streams a kind needs are derived
// from it (weather: day-type draw and the weather; weather_forecast: its realisation and its
// forecast errors), so the same seed gives bit-identical series on every machine.
//
// Failure modes: generate_traces throws evgrid::Error naming the trace if a generator refuses its
// options (they are checked by load_scenario first, so this is not expected for a loaded scenario).
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "evgrid/engine/scenario.hpp"
#include "evgrid/io/timeseries.hpp"

namespace evgrid {

struct GeneratedTrace {
  io::TimeSeries series;
  /// weather and weather_forecast: the day type of each day of the run ("sunny", ...), given or
  /// drawn (a forecast's are those of its `of` trace). Empty for the loads.
  std::vector<std::string> day_types;
  /// One line for events.csv and metrics.json: the kind, the seed and how the day types came.
  std::string summary;
};

/// The day types of a `generate = "weather"` trace for `days` days from its seed: `day_types`
/// as given, or each day drawn independently from `day_type_weights` (sunny, cloudy, rainy).
std::vector<models::DayType> weather_day_types(const TraceGenerator& g, int days);

/// Every generated trace of the scenario, by name (weather traces before the forecasts of them).
std::map<std::string, GeneratedTrace> generate_traces(const Scenario& sc);

/// Writes a series as a trace CSV (docs/traces.md): `# comment` lines, then time (ISO 8601 at the
/// UTC offset) and every column, numbers in the shortest text that reads back exactly, so that a
/// scenario reading the file with `file =` gets the same series. Throws evgrid::Error if the file
/// cannot be written.
void write_trace_csv(const std::filesystem::path& path, const io::TimeSeries& series, int utc_offset_min,
                     const std::string& comment);

}  // namespace evgrid
