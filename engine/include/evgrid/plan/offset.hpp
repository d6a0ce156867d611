// evgrid/plan/offset.hpp — the BESS offset profile of a day-ahead dispatch plan.
//
// The dispatch plan is the point forecast of the prosumption plus an offset profile F (Sossan et
// al. 2016, "Achieving the dispatchability of distribution feeders through prosumers data driven
// forecasting and model predictive control of electrochemical storage"; the seed paper's Part-I):
// in real time the batteries take up the difference between the plan and the prosumption, so
// for a forecast scenario s the battery power is B_s,y = F_y + (P̂_y − P_s,y). F is chosen so
// that the stored energy stays inside the SoC window for every scenario of the forecast (its
// ensemble members, or the quantile envelope of their cumulative energy), as far from the
// window's edges as possible, and returns to a target at the end of every day for the point
// forecast. docs/planning.md states the LP.
//
// Load convention: power > 0 is consumption, battery power > 0 charges. kW, kWh, hours.
#pragma once

#include <string>
#include <vector>

#include "evgrid/types.hpp"

namespace evgrid::plan {

/// One battery (a device of role Storage), as it declares itself.
struct Battery {
  std::string name;
  double capacity_kwh = 0.0;
  double p_max_kw = 0.0;        ///< active power limit (both directions)
  double soc_min = 0.2;
  double soc_max = 0.9;
  double soc_init = 0.5;
  double eta_charge = 1.0;      ///< stored / drawn
  double eta_discharge = 1.0;   ///< delivered / taken from store
};

/// The battery that a Storage device's control point declares (PointStatus: capacity, SoC window,
/// SoC, efficiencies, p_rated_kw, else s_max_kva, else the larger of |p_min_kw|, |p_max_kw|).
/// Throws evgrid::Error naming `name` when the status lacks one of them.
Battery battery_from_status(const std::string& name, const PointStatus& s);

struct OffsetOptions {
  double period_h = 5.0 / 60.0;     ///< dispatch period length, hours
  int periods_per_day = 288;         ///< the end-of-day rows are at every multiple of this
  /// Target of the aggregate SoC at the end of every day for the point forecast; < 0: the
  /// initial aggregate SoC.
  double soc_target = -1.0;
  double soc_end_tol = 0.02;         ///< allowed |SoC_end − target| (fraction of capacity)
  /// 0: every member is a scenario (the envelope of the ensemble). In (0, 0.5): two scenarios,
  /// the per-period q and 1−q quantiles of the members' cumulative energy deviation.
  double quantile = 0.0;
  /// With quantile = 0: two scenarios, the lowest and the highest cumulative energy deviation of
  /// the members in every period (their envelope), instead of one scenario per member. The same
  /// rows for the upper SoC bound (linear in the cumulative energy); the lower bound's losses are
  /// those of the envelope path. An LP of 3 trajectories whatever the ensemble size (one per
  /// member: 100 members over a day make ~170 000 rows).
  bool envelope = false;
  double w_offset = 1e-3;            ///< cost per kWh of |F| (1 per kWh of worst margin)
  /// Reward of the mean over periods of each period's margin (1 per kWh of worst margin):
  /// centres the envelope in every period; 0: only the worst period counts.
  double w_balance = 0.1;
  /// Cost per kW of the offset's peak max_y |F_y| (1 per kWh of worst margin): among offsets
  /// with the same margins, the flattest.
  double w_peak = 0.01;
  bool efficiencies = true;          ///< false: η = 1 (lossless batteries)
};

struct OffsetResult {
  bool feasible = false;
  std::string message;               ///< why not, when infeasible; a summary otherwise
  std::vector<double> offset_kw;     ///< F_y, one per period
  double margin_kwh = 0.0;           ///< the LP's worst distance to the window over scenarios and periods
  /// Simulated aggregate SoC at the end of each period with the exact efficiencies:
  /// point forecast, and the lowest and highest over the scenarios.
  std::vector<double> soc_point, soc_low, soc_high;
  double soc_min = 0.0, soc_max = 1.0, soc_start = 0.5, soc_target = 0.5;  ///< aggregate
  double p_max_kw = 0.0;             ///< aggregate power limit
  int scenarios = 0;
  double quantile = 0.0;             ///< the quantile used (0: every member)
};

/// The aggregate of several batteries: capacities and power limits added, SoC window and start
/// as stored energies added; efficiencies: the conservative ones (see docs/planning.md).
Battery aggregate(const std::vector<Battery>& batteries);

/// The aggregate SoC at the end of each period for battery power b (kW per period) from the
/// battery's soc_init, with η_charge for charging and 1/η_discharge for discharging (no clipping).
std::vector<double> simulate_soc(const Battery& b, const std::vector<double>& power_kw, double period_h);

/// The robust offset. members_kw[m][y]: the prosumption (GCP power with idle batteries) of
/// ensemble member m in period y; the point forecast is their mean. Throws std::invalid_argument
/// on malformed input (no member, ragged members, non-finite values, bad batteries or options);
/// an infeasible problem is reported in the result, not thrown.
OffsetResult robust_offset(const std::vector<std::vector<double>>& members_kw, const std::vector<Battery>& batteries,
                           const OffsetOptions& options);

/// The widest coverage that fits: robust_offset with options.quantile = 0, step, 2·step, …
/// (< 0.5), the first feasible result; the last infeasible one if none is.
OffsetResult robust_offset_widest(const std::vector<std::vector<double>>& members_kw,
                                  const std::vector<Battery>& batteries, OffsetOptions options, double step = 0.05);

}  // namespace evgrid::plan
