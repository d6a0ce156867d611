// evgrid/models/weather.hpp — seeded synthetic weather: GHI and air temperature.
//
// GHI = kc(t) · GHI_clear(t): the Ineichen–Perez clear-sky GHI (Ineichen & Perez 2002, Solar
// Energy 73:151) for the site and a Linke turbidity, times a stochastic clear-sky index kc whose
// process depends on the day type:
//   sunny  — kc = a day level ~ U(0.95, 1.02) plus slow AR(1) noise (sigma 0.015, tau 10 min);
//   cloudy — broken clouds: a two-state Markov chain (clear / cloud, mean durations 4 and 7 min),
//            each cloud with its own transmittance ~ U(0.2, 0.6), clear spells at 1.05 (diffuse
//            enhancement), cloud edges passing in ~15 s (first-order lag) and fast AR(1) noise
//            (sigma 0.04, tau 30 s): sub-minute variability; daily mean kc ≈ 0.6;
//   rainy  — overcast: a day level ~ U(0.12, 0.30) times (1 + slow AR(1) noise, sigma 0.25,
//            tau 15 min); daily mean kc ≈ 0.2.
// kc is kept in [0.03, 1.35]. Air temperature: a diurnal cosine in mean solar time with its
// maximum at 15:00, Ta = Tm + A/2 · cos(2π (h − 15) / 24), with the day's mean Tm and range A
// set by day type and blended linearly between consecutive solar noons, plus AR(1) noise
// (sigma 0.3 K, tau 1 h).
//
// Determinism: the same config (seed included) gives bit-identical series on every platform:
// the random numbers are std::mt19937_64 words turned into uniform and (Box–Muller) normal
// variates by this library's own code, not by <random>'s distributions.
//
// Units: UTC seconds, W/m², °C. Failure modes: generate_weather() throws evgrid::Error naming
// the config field that is out of range (no days, step_s not in (0, 3600], ...).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace evgrid::models {

enum class DayType { sunny, cloudy, rainy };

/// "sunny", "cloudy", "rainy"; the inverse throws evgrid::Error listing the valid names.
std::string to_string(DayType type);
DayType day_type_from_string(std::string_view name);

/// Ineichen–Perez clear-sky global horizontal irradiance, W/m², at an apparent solar zenith
/// (deg), extraterrestrial normal irradiance (W/m²), site altitude (m) and Linke turbidity (1);
/// 0 with the sun below the horizon. Uses the absolute air mass (Kasten & Young 1989 relative
/// air mass times p/p0), without the optional "Perez enhancement" factor.
double ineichen_ghi(double apparent_zenith_deg, double dni_extra_wm2, double altitude_m,
                    double linke_turbidity);

struct WeatherConfig {
  double latitude_deg = 46.518;    ///< [-90, 90]
  double longitude_deg = 6.565;    ///< [-180, 180]
  double altitude_m = 400.0;       ///< [-500, 9000]
  double linke_turbidity = 3.0;    ///< [1, 10]
  double start_s = 0.0;            ///< start of the first day, UTC s (e.g. local midnight)
  double step_s = 10.0;            ///< sample spacing, s, (0, 3600]
  std::vector<DayType> days;       ///< one per 24-h day from start_s; at least one
  double t_mean_c = 15.0;          ///< mean air temperature of a cloudy day, °C
  double t_offset_sunny_k = 2.0;   ///< day mean offset of a sunny day, K
  double t_offset_rainy_k = -2.0;  ///< day mean offset of a rainy day, K
  double t_range_sunny_k = 12.0;   ///< diurnal range (max − min) of a sunny day, K, >= 0
  double t_range_cloudy_k = 7.0;   ///< same, cloudy day
  double t_range_rainy_k = 3.0;    ///< same, rainy day
  std::uint64_t seed = 1;
};

/// Samples at start_s + i·step_s, i = 0 … n−1, n = days·86400/step_s + 1 (the last sample is the
/// end of the last day, so the series covers the whole run).
struct WeatherSeries {
  double start_s = 0.0;
  double step_s = 10.0;
  std::vector<double> ghi_wm2;
  std::vector<double> ghi_clear_wm2;
  std::vector<double> kc;           ///< clear-sky index (GHI / clear-sky GHI; defined at night too)
  std::vector<double> temp_air_c;
  std::size_t size() const { return ghi_wm2.size(); }
  double time(std::size_t i) const { return start_s + static_cast<double>(i) * step_s; }
};

WeatherSeries generate_weather(const WeatherConfig& config);

/// Writes `time,ghi_wm2,temp_air_c,ghi_clear_wm2,kc` as a trace CSV (docs/traces.md), times in
/// ISO 8601 with the given UTC offset. Throws evgrid::Error if the file cannot be written.
void write_weather_csv(const std::filesystem::path& path, const WeatherSeries& series,
                       int utc_offset_min = 0,
                       const std::string& comment = "synthetic weather (evgrid::models::generate_weather, docs/pv.md)");

/// The day-ahead weather forecast process of the synthetic traces: what a numerical weather
/// prediction (NWP) issued the day before would say about a realised weather series, with the
/// errors such forecasts have. The forecast never sees the realisation's day type or its
/// sub-hourly variability:
///   - the realised clear-sky index is reduced to hourly means (sum GHI / sum clear-sky GHI) and
///     smoothed by a centred `smoothing_h`-hour moving average (an NWP does not place clouds);
///   - an error is added: a bias per day ~ N(0, kc_bias_std) plus AR(1) noise of standard
///     deviation kc_noise_std and correlation time kc_noise_tau_h hours; the index is kept in
///     [0.03, 1.2];
///   - the air temperature is the realised hourly mean plus a bias per day ~ N(0, t_bias_std_k)
///     and AR(1) noise (t_noise_std_k, the same correlation time);
///   - values between the hourly points are linear; GHI = forecast index x the realisation's
///     clear-sky GHI (the sun's position is known in advance).
/// Defaults: chosen before looking at any scenario's result, to give hourly GHI errors of the
/// size published for day-ahead NWP-based forecasts at single sites in central Europe (a
/// relative RMSE of 30-50 % of the mean daytime GHI; traces/ell/README.md states what they
/// give on the ELL days). Deterministic for a seed.
struct DayAheadWeatherConfig {
  double smoothing_h = 3.0;      ///< [1, 24]
  double kc_bias_std = 0.10;     ///< [0, 1]
  double kc_noise_std = 0.15;    ///< [0, 1]
  double kc_noise_tau_h = 4.0;   ///< (0, 48]
  double t_bias_std_k = 1.0;     ///< [0, 10]
  double t_noise_std_k = 0.7;    ///< [0, 10]
  double step_s = 300.0;         ///< spacing of the output samples, (0, 3600]
  std::uint64_t seed = 1;
};

/// The forecast of `realised` (which must have ghi_clear_wm2 and kc, as generate_weather gives),
/// over the same span. Throws evgrid::Error naming a config field out of range, or if the
/// realisation is shorter than an hour.
WeatherSeries day_ahead_forecast(const WeatherSeries& realised, const DayAheadWeatherConfig& config);

/// Reads a weather trace written by write_weather_csv (time, ghi_wm2, temp_air_c, ghi_clear_wm2,
/// kc). Throws evgrid::InputError naming the file for a missing column or a bad time grid.
WeatherSeries read_weather_csv(const std::filesystem::path& path);

}  // namespace evgrid::models
