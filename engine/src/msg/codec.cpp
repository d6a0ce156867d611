// SDK types <-> evgrid_lcm types.
#include "evgrid/msg/codec.hpp"

#include <cmath>

namespace evgrid::msg {

namespace {

std::int32_t i32(std::size_t n) { return static_cast<std::int32_t>(n); }

}  // namespace

std::int64_t to_utime(double t_s) { return static_cast<std::int64_t>(std::llround(t_s * 1e6)); }

evgrid_lcm::point_status_t to_lcm(const PointStatus& p) {
  evgrid_lcm::point_status_t m;
  m.name = p.name;
  m.controllable_p = p.controllable_p;
  m.controllable_q = p.controllable_q;
  m.p_kw = p.p_kw;
  m.q_kvar = p.q_kvar;
  m.p_min_kw = p.p_min_kw;
  m.p_max_kw = p.p_max_kw;
  m.q_min_kvar = p.q_min_kvar;
  m.q_max_kvar = p.q_max_kvar;
  m.s_max_kva = p.s_max_kva;
  m.p_rated_kw = p.p_rated_kw;
  m.group_p_max_kw = p.group_p_max_kw;
  m.p_step_kw = p.p_step_kw;
  m.p_on_min_kw = p.p_on_min_kw;
  m.soc = p.soc;
  m.soc_min = p.soc_min;
  m.soc_max = p.soc_max;
  m.energy_capacity_kwh = p.energy_capacity_kwh;
  m.charge_efficiency = p.charge_efficiency;
  m.discharge_efficiency = p.discharge_efficiency;
  m.connected = p.connected;
  m.soc_target = p.soc_target;
  m.departure_s = p.departure_s;
  return m;
}

PointStatus from_lcm(const evgrid_lcm::point_status_t& m) {
  PointStatus p;
  p.name = m.name;
  p.controllable_p = m.controllable_p;
  p.controllable_q = m.controllable_q;
  p.p_kw = m.p_kw;
  p.q_kvar = m.q_kvar;
  p.p_min_kw = m.p_min_kw;
  p.p_max_kw = m.p_max_kw;
  p.q_min_kvar = m.q_min_kvar;
  p.q_max_kvar = m.q_max_kvar;
  p.s_max_kva = m.s_max_kva;
  p.p_rated_kw = m.p_rated_kw;
  p.group_p_max_kw = m.group_p_max_kw;
  p.p_step_kw = m.p_step_kw;
  p.p_on_min_kw = m.p_on_min_kw;
  p.soc = m.soc;
  p.soc_min = m.soc_min;
  p.soc_max = m.soc_max;
  p.energy_capacity_kwh = m.energy_capacity_kwh;
  p.charge_efficiency = m.charge_efficiency;
  p.discharge_efficiency = m.discharge_efficiency;
  p.connected = m.connected;
  p.soc_target = m.soc_target;
  p.departure_s = m.departure_s;
  return p;
}

evgrid_lcm::grid_state_t to_lcm(const GridState& g, std::span<const DeviceDescription> devices) {
  evgrid_lcm::grid_state_t m;
  m.gcp_p_kw = g.gcp_p_kw;
  m.gcp_q_kvar = g.gcp_q_kvar;
  m.n_nodes = i32(g.device_voltages.size());
  m.nodes.resize(g.device_voltages.size());
  for (std::size_t i = 0; i < g.device_voltages.size(); ++i) {
    auto& n = m.nodes[i];
    if (i < devices.size()) {
      n.device = devices[i].name;
      n.bus = devices[i].bus;
    }
    for (int ph = 0; ph < kPhases; ++ph) n.v_pu[ph] = g.device_voltages[i].v_pu[ph];
  }
  m.n_lines = 0;
  return m;
}

evgrid_lcm::forecast_t to_lcm(const Forecast& f) {
  evgrid_lcm::forecast_t m;
  m.device = f.device;
  m.t0_s = f.t0_s;
  m.dt_s = f.dt_s;
  m.n = i32(f.p_kw.size());
  m.p_kw = f.p_kw;
  m.q_kvar = f.q_kvar;
  m.q_kvar.resize(f.p_kw.size(), kNaN);  // both arrays have n values on the wire
  return m;
}

evgrid_lcm::device_state_t to_lcm(const DeviceDescription& d, const std::vector<PointStatus>& pts) {
  evgrid_lcm::device_state_t m;
  m.device = d.name;
  m.n_points = i32(pts.size());
  m.points.reserve(pts.size());
  for (const PointStatus& p : pts) m.points.push_back(to_lcm(p));
  return m;
}

evgrid_lcm::setpoints_t to_lcm(std::span<const std::vector<Setpoint>> sp,
                               std::span<const DeviceDescription> devices, double t_s,
                               std::int64_t seq, std::int64_t run_id) {
  evgrid_lcm::setpoints_t m;
  m.utime = to_utime(t_s);
  m.run_id = run_id;
  m.seq = seq;
  m.n_devices = i32(sp.size());
  m.devices.resize(sp.size());
  for (std::size_t d = 0; d < sp.size(); ++d) {
    auto& md = m.devices[d];
    if (d < devices.size()) md.device = devices[d].name;
    md.n_points = i32(sp[d].size());
    md.p_kw.resize(sp[d].size());
    md.q_kvar.resize(sp[d].size());
    for (std::size_t i = 0; i < sp[d].size(); ++i) {
      md.p_kw[i] = sp[d][i].p_kw;
      md.q_kvar[i] = sp[d][i].q_kvar;
    }
  }
  return m;
}

evgrid_lcm::linear_model_t to_lcm(const LinearGridModel& g) {
  evgrid_lcm::linear_model_t m;
  const std::size_t cols = g.cols();
  m.valid = g.valid;
  m.n_ports = i32(g.ports.size());
  m.ports = g.ports;
  m.n_cols = i32(cols);
  auto matrix = [cols](const std::vector<double>& a, std::size_t rows) {
    std::vector<std::vector<double>> out(rows, std::vector<double>(cols, kNaN));
    for (std::size_t r = 0; r < rows; ++r) {
      for (std::size_t c = 0; c < cols && r * cols + c < a.size(); ++c) out[r][c] = a[r * cols + c];
    }
    return out;
  };
  auto vec = [](const std::vector<double>& a, std::size_t n) {
    std::vector<double> out = a;
    out.resize(n, kNaN);
    return out;
  };
  const std::size_t nv = g.v_rows.size(), ni = g.i_rows.size();
  m.n_v = i32(nv);
  m.v_rows = g.v_rows;
  m.A_v = matrix(g.A_v, nv);
  m.b_v = vec(g.b_v, nv);
  m.v_min_pu = vec(g.v_min_pu, nv);
  m.v_max_pu = vec(g.v_max_pu, nv);
  m.n_i = i32(ni);
  m.i_rows = g.i_rows;
  m.A_i = matrix(g.A_i, ni);
  m.b_i = vec(g.b_i, ni);
  m.i_max_a = vec(g.i_max_a, ni);
  m.A_0 = matrix(g.A_0, 2);
  for (int r = 0; r < 2; ++r) m.b_0[r] = r < static_cast<int>(g.b_0.size()) ? g.b_0[r] : kNaN;
  m.s_max_kva = g.s_max_kva;
  return m;
}

evgrid_lcm::controller_input_t to_lcm(const ControllerInput& in, std::int64_t run_id,
                                      std::int64_t n_steps) {
  evgrid_lcm::controller_input_t m;
  m.utime = to_utime(in.t_s);
  m.run_id = run_id;
  m.seq = in.k;
  m.n_steps = n_steps;
  m.t_s = in.t_s;
  m.dt_s = in.dt_s;
  m.steps_per_period = in.steps_per_period;
  m.step_in_period = in.step_in_period;
  m.p_disp_kw = in.p_disp_kw;
  m.period_in_day = in.period_in_day;
  m.n_plan = i32(in.plan_kw.size());
  m.plan_kw.assign(in.plan_kw.begin(), in.plan_kw.end());
  m.n_gcp_period = i32(in.gcp_p_period_kw.size());
  m.gcp_p_period_kw.assign(in.gcp_p_period_kw.begin(), in.gcp_p_period_kw.end());
  if (in.grid != nullptr) {
    m.estimate = to_lcm(*in.grid, in.devices);
  } else {
    m.estimate.gcp_p_kw = m.estimate.gcp_q_kvar = kNaN;
    m.estimate.n_nodes = m.estimate.n_lines = 0;
  }
  m.n_devices = i32(in.devices.size());
  m.devices.resize(in.devices.size());
  m.status.resize(in.devices.size());
  for (std::size_t d = 0; d < in.devices.size(); ++d) {
    const DeviceDescription& dd = in.devices[d];
    m.devices[d].name = dd.name;
    m.devices[d].role = role_name(dd.role);
    m.devices[d].plugin = dd.plugin;
    m.devices[d].bus = dd.bus;
    m.devices[d].phases = dd.phases;
    static const std::vector<PointStatus> none;
    m.status[d] = to_lcm(dd, d < in.status.size() ? in.status[d] : none);
  }
  m.n_forecasts = i32(in.forecasts.size());
  for (const Forecast& f : in.forecasts) m.forecasts.push_back(to_lcm(f));
  if (in.grid_model != nullptr) {
    m.grid_model = to_lcm(*in.grid_model);
  } else {
    m.grid_model = to_lcm(LinearGridModel{});
  }
  return m;
}

std::string check_shape(const evgrid_lcm::setpoints_t& sp,
                        std::span<const DeviceDescription> devices,
                        std::span<const std::vector<PointStatus>> status) {
  if (sp.n_devices < 0 || static_cast<std::size_t>(sp.n_devices) != devices.size() ||
      sp.devices.size() != devices.size()) {
    return "n_devices = " + std::to_string(sp.n_devices) + ", expected " +
           std::to_string(devices.size());
  }
  for (std::size_t d = 0; d < devices.size(); ++d) {
    const auto& md = sp.devices[d];
    if (md.device != devices[d].name) {
      return "device " + std::to_string(d) + " is '" + md.device + "', expected '" +
             devices[d].name + "'";
    }
    const std::size_t np = d < status.size() ? status[d].size() : 0;
    if (md.n_points < 0 || static_cast<std::size_t>(md.n_points) != np || md.p_kw.size() != np ||
        md.q_kvar.size() != np) {
      return "device '" + md.device + "' has " + std::to_string(md.n_points) +
             " points, expected " + std::to_string(np);
    }
    for (std::size_t i = 0; i < np; ++i) {
      if (std::isinf(md.p_kw[i]) || std::isinf(md.q_kvar[i])) {
        return "device '" + md.device + "' point " + std::to_string(i) + ": infinite setpoint";
      }
    }
  }
  return "";
}

void copy_setpoints(const evgrid_lcm::setpoints_t& sp, std::vector<std::vector<Setpoint>>& out) {
  out.resize(sp.devices.size());
  for (std::size_t d = 0; d < sp.devices.size(); ++d) {
    const auto& md = sp.devices[d];
    out[d].resize(md.p_kw.size());
    for (std::size_t i = 0; i < md.p_kw.size(); ++i) {
      out[d][i].p_kw = md.p_kw[i];
      out[d][i].q_kvar = md.q_kvar[i];
    }
  }
}

}  // namespace evgrid::msg
