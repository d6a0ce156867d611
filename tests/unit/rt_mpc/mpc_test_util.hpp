// Helpers for the rt_mpc tests: a ControllerInput built by hand (devices, statuses, forecasts,
// grid model) that owns all the storage its spans point to.
#pragma once

#include <string>
#include <vector>

#include <evgrid/sdk.hpp>

namespace evgrid::rt_mpc::test {

struct Scene {
  std::vector<DeviceDescription> devices;
  std::vector<std::vector<PointStatus>> status;
  std::vector<Forecast> forecasts;
  std::vector<double> gcp_period;
  std::vector<double> plan = std::vector<double>(288, 0.0);
  LinearGridModel grid;
  GridState state;
  double p_disp = 0.0;
  int step_in_period = 0;
  int period_in_day = 0;            ///< plan[period_in_day] is set to p_disp by input()
  std::int64_t k = 0;

  Scene() {
    grid.valid = true;  // copper plate: filled by finish()
  }

  int add_load(const std::string& name, double p_kw, double q_kvar = 0.0, bool with_forecast = true, int H = 10) {
    devices.push_back({name, DeviceRole::Load, "load", "", "abc"});
    PointStatus s;
    s.p_kw = p_kw;
    s.q_kvar = q_kvar;
    status.push_back({s});
    if (with_forecast) {
      Forecast f;
      f.device = name;
      f.p_kw.assign(static_cast<std::size_t>(H), p_kw);
      f.q_kvar.assign(static_cast<std::size_t>(H), q_kvar);
      forecasts.push_back(f);
    }
    return static_cast<int>(devices.size()) - 1;
  }

  int add_bess(const std::string& name, double cap_kwh, double s_max, double soc, double soc_min = 0.2,
               double soc_max = 0.9, double eta = 0.95) {
    devices.push_back({name, DeviceRole::Storage, "bess", "", "abc"});
    PointStatus s;
    s.controllable_p = s.controllable_q = true;
    const double h = 30.0 / 3600.0;
    s.p_max_kw = std::min(s_max, std::max(0.0, (soc_max - soc) * cap_kwh / (eta * h)));
    s.p_min_kw = std::max(-s_max, -std::max(0.0, (soc - soc_min) * cap_kwh * eta / h));
    s.q_min_kvar = -s_max;
    s.q_max_kvar = s_max;
    s.s_max_kva = s_max;
    s.soc = soc;
    s.soc_min = soc_min;
    s.soc_max = soc_max;
    s.energy_capacity_kwh = cap_kwh;
    s.charge_efficiency = s.discharge_efficiency = eta;
    status.push_back({s});
    return static_cast<int>(devices.size()) - 1;
  }

  struct Plug {
    bool connected = true;
    double soc = 0.3, capacity = 50, target = 0.8, departure_in_s = 3600, p_max = 22, p_meas = 0;
  };
  int add_evcs(const std::string& name, const std::vector<Plug>& plugs) {
    devices.push_back({name, DeviceRole::EvCharging, "evcs", "", "abc"});
    std::vector<PointStatus> pts;
    for (std::size_t i = 0; i < plugs.size(); ++i) {
      const Plug& p = plugs[i];
      PointStatus s;
      s.name = "plug" + std::to_string(i + 1);
      s.controllable_p = true;
      s.connected = p.connected;
      s.p_kw = p.p_meas;
      s.p_min_kw = 0;
      s.p_max_kw = p.connected ? p.p_max : 0.0;
      if (p.connected) {
        s.soc = p.soc;
        s.energy_capacity_kwh = p.capacity;
        s.soc_target = p.target;
        s.departure_s = t0() + p.departure_in_s;
      }
      s.charge_efficiency = 0.95;
      pts.push_back(s);
    }
    status.push_back(pts);
    return static_cast<int>(devices.size()) - 1;
  }

  static double t0() { return 1684101600.0; }

  /// The copper-plate model for the current devices.
  void copper_plate() {
    const std::size_t n = devices.size();
    grid = LinearGridModel{};
    for (const auto& d : devices) grid.ports.push_back(d.name);
    grid.A_0.assign(2 * 2 * n, 0.0);
    for (std::size_t d = 0; d < n; ++d) {
      grid.A_0[d] = 1.0;
      grid.A_0[2 * n + n + d] = 1.0;
    }
    grid.b_0 = {0.0, 0.0};
    grid.s_max_kva = kInf;
    grid.valid = true;
  }

  /// Adds one voltage row v = 1 + sum_d s_p[d] p_d + s_q[d] q_d (operating point at zero power).
  void add_voltage_row(const std::vector<double>& s_p, const std::vector<double>& s_q, double v_min,
                       double v_max, double b = 1.0) {
    const std::size_t n = devices.size();
    grid.v_rows.push_back("row" + std::to_string(grid.v_rows.size()));
    for (std::size_t d = 0; d < n; ++d) grid.A_v.push_back(s_p[d]);
    for (std::size_t d = 0; d < n; ++d) grid.A_v.push_back(s_q[d]);
    grid.b_v.push_back(b);
    grid.v_min_pu.push_back(v_min);
    grid.v_max_pu.push_back(v_max);
  }

  ControllerInput input() {
    ControllerInput in;
    in.k = k;
    in.t_s = t0() + 30.0 * static_cast<double>(k);
    in.dt_s = 30;
    in.steps_per_period = 10;
    in.step_in_period = step_in_period;
    in.p_disp_kw = p_disp;
    plan[static_cast<std::size_t>(period_in_day)] = p_disp;
    in.plan_kw = plan;
    in.period_in_day = period_in_day;
    in.gcp_p_period_kw = gcp_period;
    in.grid = &state;
    in.devices = devices;
    in.status = status;
    in.forecasts = forecasts;
    in.grid_model = &grid;
    return in;
  }

  ControllerOutput output() const {
    ControllerOutput out;
    for (const auto& s : status) out.setpoints.emplace_back(s.size(), Setpoint{});
    return out;
  }
};

}  // namespace evgrid::rt_mpc::test
