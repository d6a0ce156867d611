// Shared by the baseline controllers (rule_based, edf, llf, round_robin, equal_share): the GCP
// power that keeps the dispatch period on plan, the forecast of the power nobody controls, and
// the allocation of an EV power budget over the plugs within every limit a station declares.
// Header-only; every input is what ControllerInput gives (never the grid model: the baselines
// are grid-unaware by design).
#pragma once

#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace evgrid::baselines {

/// The GCP power, kW, that makes the current dispatch period's mean equal its plan value, given
/// the estimated power of the steps already elapsed (ControllerInput::gcp_p_period_kw).
inline double gcp_target_kw(const ControllerInput& in) {
  double drawn = 0;  // kW x steps
  for (double p : in.gcp_p_period_kw) drawn += p;
  const int remaining = std::max(1, in.steps_per_period - in.step_in_period);
  return (in.p_disp_kw * in.steps_per_period - drawn) / remaining;
}

/// The power of everything the controller does not set over the next control step, kW: the
/// estimated GCP power minus what the controlled devices drew, with each forecasted device's
/// measured power replaced by its forecast's first value (persistence for the others).
inline double rest_forecast_kw(const ControllerInput& in, const std::vector<bool>& controlled) {
  double controlled_now = 0;
  for (std::size_t d = 0; d < in.status.size(); ++d)
    if (controlled[d])
      for (const PointStatus& s : in.status[d]) controlled_now += s.p_kw;
  double rest = in.grid->gcp_p_kw - controlled_now;
  for (const Forecast& f : in.forecasts) {
    for (std::size_t d = 0; d < in.devices.size(); ++d) {
      if (in.devices[d].name != f.device || controlled[d] || f.p_kw.empty()) continue;
      double now = 0;
      for (const PointStatus& s : in.status[d]) now += s.p_kw;
      rest += f.p_kw.front() - now;
    }
  }
  return rest;
}

/// One EV plug as the schedulers see it.
struct Plug {
  std::size_t device = 0, point = 0;
  double p_max_kw = 0;      ///< admissible now (acceptance, slot)
  double need_kwh = 0;      ///< energy still to draw from the grid to reach the declared target
  double departure_s = 0;   ///< declared departure (inf if none)
  double p_step_kw = 0, p_on_min_kw = 0;
  std::size_t station = 0;  ///< index into the station limits
  double p_kw = 0;          ///< allocated
};

/// Every connected plug of the stations with something to charge, and each station's limit.
inline std::vector<Plug> ev_plugs(const ControllerInput& in, const std::vector<std::size_t>& stations,
                                  std::vector<double>& station_left_kw) {
  std::vector<Plug> out;
  station_left_kw.clear();
  for (std::size_t k = 0; k < stations.size(); ++k) {
    const std::size_t d = stations[k];
    station_left_kw.push_back(in.status[d].empty() ? 0.0 : in.status[d].front().group_p_max_kw);
    for (std::size_t i = 0; i < in.status[d].size(); ++i) {
      const PointStatus& s = in.status[d][i];
      if (!s.connected || !(s.p_max_kw > 0)) continue;
      Plug p;
      p.device = d;
      p.point = i;
      p.p_max_kw = s.p_max_kw;
      const double target = std::isnan(s.soc_target) ? 1.0 : s.soc_target;
      const double eta = std::isnan(s.charge_efficiency) ? 1.0 : s.charge_efficiency;
      p.need_kwh = std::isnan(s.soc) || std::isnan(s.energy_capacity_kwh)
                       ? kInf
                       : std::max(0.0, target - s.soc) * s.energy_capacity_kwh / eta;
      if (p.need_kwh <= 1e-9) continue;
      p.departure_s = std::isnan(s.departure_s) ? kInf : s.departure_s;
      p.p_step_kw = s.p_step_kw;
      p.p_on_min_kw = s.p_on_min_kw;
      p.station = k;
      // No more than what reaches the target within the step.
      p.p_max_kw = std::min(p.p_max_kw, p.need_kwh * 3600.0 / in.dt_s);
      out.push_back(p);
    }
  }
  return out;
}

/// What a plug can really take of p: whole pilot-current steps, 0 below its minimum.
inline double realizable_kw(const Plug& p, double kw) {
  if (p.p_step_kw > 0) kw = std::floor(kw / p.p_step_kw + 1e-9) * p.p_step_kw;
  if (p.p_on_min_kw > 0 && kw < p.p_on_min_kw - 1e-9) kw = 0;
  return std::max(0.0, kw);
}

/// Gives each plug, in the order given, as much as it can take of the budget (greedy: EDF, LLF).
inline void allocate_in_order(std::vector<Plug>& plugs, const std::vector<std::size_t>& order, double budget_kw,
                              std::vector<double>& station_left_kw) {
  for (std::size_t j : order) {
    Plug& p = plugs[j];
    const double want = std::min({p.p_max_kw, std::max(0.0, budget_kw), std::max(0.0, station_left_kw[p.station])});
    p.p_kw = realizable_kw(p, want);
    budget_kw -= p.p_kw;
    station_left_kw[p.station] -= p.p_kw;
  }
}

/// Writes the allocation as setpoints; every other plug of the stations gets 0 kW.
inline void write_setpoints(const ControllerInput& in, const std::vector<std::size_t>& stations,
                            const std::vector<Plug>& plugs, ControllerOutput& out) {
  for (std::size_t d : stations)
    for (std::size_t i = 0; i < in.status[d].size(); ++i) out.setpoints[d][i].p_kw = 0.0;
  for (const Plug& p : plugs) out.setpoints[p.device][p.point].p_kw = p.p_kw;
}

/// Sets the batteries to `want_kw` in total, shared in proportion to each one's admissible range
/// in that direction (which keeps its SoC window over the step and its ratings), q = 0.
inline void share_over_batteries(const ControllerInput& in, const std::vector<std::size_t>& batteries, double want_kw,
                                 ControllerOutput& out) {
  double range = 0;
  for (std::size_t d : batteries)
    for (const PointStatus& s : in.status[d]) range += want_kw > 0 ? s.p_max_kw : -s.p_min_kw;
  for (std::size_t d : batteries) {
    for (std::size_t i = 0; i < in.status[d].size(); ++i) {
      const PointStatus& s = in.status[d][i];
      const double share = range > 0 ? (want_kw > 0 ? s.p_max_kw : -s.p_min_kw) / range : 0.0;
      out.setpoints[d][i].p_kw = std::clamp(want_kw * share, s.p_min_kw, s.p_max_kw);
      out.setpoints[d][i].q_kvar = 0.0;
    }
  }
}

}  // namespace evgrid::baselines
