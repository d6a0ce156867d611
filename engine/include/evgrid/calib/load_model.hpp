// evgrid/calib/load_model.hpp — the day-type load model that `evgrid calibrate load` fits and a
// load forecaster evaluates.
//
// Model, for each quantity (p_kw, and q_kvar if fitted), on the local wall clock:
//
//     x(t) = c0_d + sum_{k=1..K} [ a_dk cos(2 pi k h / 24) + b_dk sin(2 pi k h / 24) ]
//            + beta (T_air - T_ref)
//
// h the hour of the day (0 <= h < 24) of the wall clock, d the day type of its date (weekend =
// Saturday and Sunday, weekday otherwise), K the number of harmonics, T_ref the model's reference
// temperature, beta the temperature coefficient (kW/°C or kvar/°C; 0 and T_ref unused for a model
// without temperature). Load convention: positive = consumption.
//
// File (TOML):
//
//     format = "evgrid-load-model-1"
//     [model]
//     harmonics = 6                # K, integer in [0, 24]
//     temperature_ref_c = 17.5     # optional: present = the model has a temperature term
//     [p_kw]                       # required
//     weekday = [c0, a1, b1, ..., aK, bK]   # 2K + 1 numbers
//     weekend = [ ... ]
//     temp_coeff_per_c = 0.35      # required with temperature_ref_c, forbidden without
//     residual_std = 0.52          # optional, >= 0: the fit's robust noise estimate
//     [q_kvar]                     # optional, same keys
//     [calibration]                # optional, free-form, not read
//
// Failure modes: read_load_model_file() throws evgrid::InputError "FILE:LINE: key ...: expected
// ..." for an unknown key or table, a wrong type, a wrong array length, a non-finite number or a
// missing required key; write_load_model_file() validates first (evgrid::Error) and throws
// evgrid::Error if the file cannot be written.
#pragma once

#include <array>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "evgrid/io/timeseries.hpp"

// Compiled into evgrid_models (so into libevgrid): evaluating, reading and forecasting with a
// model needs no Ceres; only its fit (evgrid/calib/calibrate_load.hpp, evgrid_calib) does.
namespace evgrid::calib {

enum class DayKind { weekday = 0, weekend = 1 };

/// Day type of the date of a wall-clock reading (seconds since 1970-01-01T00:00 of that clock).
DayKind day_kind(double wall_s);
/// Hour of the day of a wall-clock reading, [0, 24).
double hour_of_day(double wall_s);

/// The Fourier profile c0 + sum_k a_k cos(k w h) + b_k sin(k w h), w = 2 pi / 24 h, at hour h,
/// for coefficients c = [c0, a1, b1, ..., aK, bK] of any scalar type (Ceres Jets included).
template <class T>
T fourier_profile(const T* c, int harmonics, double hour) {
  T v = c[0];
  const double w = 2.0 * 3.14159265358979323846 / 24.0 * hour;
  for (int k = 1; k <= harmonics; ++k) {
    v += c[2 * k - 1] * std::cos(k * w) + c[2 * k] * std::sin(k * w);
  }
  return v;
}

/// One modelled quantity (p_kw or q_kvar).
struct LoadComponent {
  std::array<std::vector<double>, 2> profile;  ///< [weekday, weekend], each 2K + 1 coefficients
  double temp_coeff_per_c = 0.0;               ///< beta, kW/°C (kvar/°C for q)
  double residual_std = 0.0;                   ///< robust noise estimate of the fit, kW (kvar)
};

struct LoadModel {
  int harmonics = 6;                        ///< K
  std::optional<double> temperature_ref_c;  ///< T_ref; unset = no temperature term
  LoadComponent p;
  std::optional<LoadComponent> q;

  /// x(t) of a component at a wall-clock reading and air temperature, °C (ignored without a
  /// temperature term; with one, a NaN temperature gives NaN).
  double evaluate(const LoadComponent& c, double wall_s, double temp_air_c) const;
  double p_kw(double wall_s, double temp_air_c = 0.0) const { return evaluate(p, wall_s, temp_air_c); }
  /// 0 if the model has no q component.
  double q_kvar(double wall_s, double temp_air_c = 0.0) const {
    return q ? evaluate(*q, wall_s, temp_air_c) : 0.0;
  }
  /// Same, at a UTC instant and a fixed UTC offset of the wall clock (minutes, east positive).
  double p_kw_at(double t_utc, int utc_offset_min, double temp_air_c = 0.0) const {
    return p_kw(t_utc + 60.0 * utc_offset_min, temp_air_c);
  }
};

/// Throws evgrid::Error "WHAT: FIELD: ..." for harmonics outside [0, 24], a profile not of
/// 2K + 1 finite numbers, a non-finite coefficient, a negative residual_std.
void validate_load_model(const LoadModel& model, const std::string& what = "load model");

LoadModel read_load_model_file(const std::filesystem::path& path);

/// Writes every field; `calibration_toml` (key = value lines), if not empty, goes verbatim under
/// a [calibration] header.
void write_load_model_file(const std::filesystem::path& path, const LoadModel& model,
                           const std::string& calibration_toml = "");

/// The model's day-ahead forecast (what `evgrid forecast load` writes and a scenario's
/// `[traces.NAME] generate = "load_forecast"` generates): columns p_kw and q_kvar (kW, kvar, load
/// convention; q_kvar is 0 for a model without a q component) at start_s + i·step_s, i = 0 … n−1,
/// n = days·86400/step_s + 1 (the last sample is the end of the last day), the day type and hour
/// on the wall clock at utc_offset_min. `temperature` (a series with a `temp_air_c` column, °C) is
/// required for a model with a temperature term and ignored otherwise. Deterministic.
/// Throws evgrid::Error for days < 1, step_s outside [1, 3600] s, or a model with a temperature
/// term and no temperature series.
io::TimeSeries load_forecast(const LoadModel& model, double start_s, int days, double step_s, int utc_offset_min,
                             const io::TimeSeries* temperature = nullptr);

}  // namespace evgrid::calib
