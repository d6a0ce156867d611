// ac_cases.hpp — hand-made ac_mpc problems on the shipped grids, for the unit tests and the
// benchmark: a load flow with ports at chosen buses (its state is the ideal estimate) and the
// controller input around it.
#pragma once

#include <complex>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <evgrid/grid/estimation_model.hpp>
#include <evgrid/grid/load_network.hpp>
#include <evgrid/grid/power_flow.hpp>
#include <evgrid/grid/sensitivities.hpp>
#include <evgrid/sdk.hpp>

namespace evgrid::ac_cases {

namespace g = evgrid::grid;
using Cx = std::complex<double>;
using evgrid::NetworkModel;

inline std::string grid_file(const char* rel) { return std::string(EVGRID_SOURCE_DIR) + "/" + rel; }

struct Case {
  g::Network net;
  std::unique_ptr<g::PowerFlow> pf;
  std::vector<g::PortId> ports;
  std::vector<std::vector<int>> phases;
};

/// A grid with wye ports at `buses` (three-phase "BUS.1.2.3" or single-phase "BUS.k") and the
/// given total powers, solved.
inline Case solved(const char* file, const std::vector<std::string>& specs, const std::vector<Cx>& s_kva) {
  Case c;
  c.net = g::load_network(grid_file(file));
  g::PowerFlowOptions o;
  o.tolerance_kva = 1e-9;  // the comparisons below are at 1e-6 pu: the load flow far tighter
  c.pf = std::make_unique<g::PowerFlow>(c.net, o);
  for (std::size_t i = 0; i < specs.size(); ++i) {
    c.ports.push_back(c.pf->add_port(specs[i]));
    std::vector<int> ph;
    const auto dot = specs[i].find('.');
    for (std::size_t k = dot + 1; k < specs[i].size(); k += 2) ph.push_back(specs[i][k] - '1');
    c.phases.push_back(ph);
    c.pf->set_port_power_total(c.ports.back(), s_kva[i].real(), s_kva[i].imag());
  }
  if (!c.pf->solve().converged) throw std::runtime_error(std::string("load flow of ") + file + " did not converge");
  return c;
}

/// Limits for every bus phase node of the model, and the controller input's fixed parts.
inline void fill_limits(const NetworkModel& model, double v_min_pu, double v_max_pu, evgrid::LinearGridModel& lin) {
  for (std::size_t i = 0; i < model.nodes.size(); ++i) {
    const auto& nd = model.nodes[i];
    if (nd.number < 1 || nd.number > 3) continue;
    lin.v_rows.push_back(nd.bus + "." + static_cast<char>('a' + nd.number - 1));
    lin.v_min_pu.push_back(v_min_pu);
    lin.v_max_pu.push_back(v_max_pu);
  }
}

/// The linearized grid model at the case's load-flow solution, as the engine builds it for
/// rt_mpc (engine/src/core/ac_grid.cpp): rows of every bus phase and branch phase, limits
/// [v_min, v_max], ampacities from the network model.
inline void linearize(Case& c, const NetworkModel& model, double v_min_pu, double v_max_pu, evgrid::LinearGridModel& m) {
  const g::LinearGridModel lg = g::compute_sensitivities(*c.pf, c.ports);
  m = evgrid::LinearGridModel{};
  for (const auto& r : lg.voltage_rows) m.v_rows.push_back(r.bus + "." + static_cast<char>('a' + r.node - 1));
  m.v_min_pu.assign(m.v_rows.size(), v_min_pu);
  m.v_max_pu.assign(m.v_rows.size(), v_max_pu);
  for (const auto& r : lg.current_rows) {
    m.i_rows.push_back(r.branch + "." + static_cast<char>('a' + r.node - 1));
    double rating = 0;
    for (const auto& b : model.branches)
      if (b.name == r.branch) rating = b.rating_a;
    m.i_max_a.push_back(rating);
  }
  auto copy = [](const Eigen::MatrixXd& a, std::vector<double>& out) {
    out.resize(static_cast<std::size_t>(a.size()));
    for (Eigen::Index r = 0; r < a.rows(); ++r)
      for (Eigen::Index k = 0; k < a.cols(); ++k) out[static_cast<std::size_t>(r * a.cols() + k)] = a(r, k);
  };
  copy(lg.a_v, m.A_v);
  m.b_v.assign(lg.b_v.data(), lg.b_v.data() + lg.b_v.size());
  copy(lg.a_i, m.A_i);
  m.b_i.assign(lg.b_i.data(), lg.b_i.data() + lg.b_i.size());
  copy(lg.a_0, m.A_0);
  m.b_0.assign(lg.b_0.data(), lg.b_0.data() + lg.b_0.size());
  m.x0.assign(lg.x0.data(), lg.x0.data() + lg.x0.size());
  for (std::size_t d = 0; d < c.ports.size(); ++d) m.ports.push_back("port" + std::to_string(d));
  m.s_max_kva = 800;
  m.valid = true;
}

inline evgrid::PointStatus battery(double kw, double kwh, double soc) {
  evgrid::PointStatus b;
  b.controllable_p = b.controllable_q = true;
  b.p_min_kw = b.q_min_kvar = -kw;
  b.p_max_kw = b.q_max_kvar = kw;
  b.s_max_kva = kw;
  b.soc = soc;
  b.soc_min = 0.2;
  b.soc_max = 0.9;
  b.energy_capacity_kwh = kwh;
  b.charge_efficiency = b.discharge_efficiency = 0.95;
  return b;
}

/// A hand-made controller input on the ELL grid: a controllable 150 kW / 300 kWh battery at B04,
/// uncontrollable loads (persistence of their measured power) at B06 and B20, the state of the
/// load flow with those powers as the (ideal) estimate, and a plan the battery must act on.
struct EllInput {
  Case c;
  std::vector<evgrid::DeviceDescription> devs;
  std::vector<std::vector<evgrid::PointStatus>> status;
  evgrid::GridState state;
  evgrid::LinearGridModel lin;
  std::vector<double> plan;
  evgrid::ControllerInput in;
  NetworkModel model;
  evgrid::RunInfo run;

  EllInput(double p_disp_kw, double v_min_pu, double v_max_pu)
      : c(solved("grids/ell/ell.toml", {"B04.1.2.3", "B06.1.2.3", "B20.1.2.3"}, {{0, 0}, {150, 5}, {20, 6}})) {
    devs = {{"bess", evgrid::DeviceRole::Storage, "bess", "B04", "abc"},
            {"evcs", evgrid::DeviceRole::Load, "load", "B06", "abc"},
            {"office", evgrid::DeviceRole::Load, "load", "B20", "abc"}};
    const evgrid::PointStatus b = battery(150, 300, 0.5);
    evgrid::PointStatus l1, l2;
    l1.p_kw = 150;
    l1.q_kvar = 5;
    l2.p_kw = 20;
    l2.q_kvar = 6;
    status = {{b}, {l1}, {l2}};
    model = g::build_network_model(*c.pf, c.ports, c.phases);
    state.node_v = c.pf->node_voltages();
    state.gcp_p_kw = c.pf->p0_kw();
    state.gcp_q_kvar = c.pf->q0_kvar();
    fill_limits(model, v_min_pu, v_max_pu, lin);
    lin.s_max_kva = 1000;
    lin.valid = false;
    plan.assign(288, p_disp_kw);
    in.k = 0;
    in.t_s = 0;
    in.dt_s = 30;
    in.steps_per_period = 10;
    in.step_in_period = 0;
    in.p_disp_kw = p_disp_kw;
    in.plan_kw = plan;
    in.grid = &state;
    in.devices = devs;
    in.status = status;
    in.grid_model = &lin;
    run.network = &model;
  }
};

/// The European LV feeder in the evening: its 55 households at 1 kW each (the grid file's loads
/// at shape multiplier 1), 18 home chargers with EVs connected (every third household: 11 kW
/// three-phase, 7.4 and 3.7 kW single-phase), a 30 kW / 60 kWh battery at bus 556, limits
/// [v_min, 1.10] pu, and a plan of p_disp_kw at the transformer.
struct EulvInput {
  Case c;
  std::vector<evgrid::DeviceDescription> devs;
  std::vector<std::vector<evgrid::PointStatus>> status;
  evgrid::GridState state;
  evgrid::LinearGridModel lin;
  std::vector<double> plan;
  evgrid::ControllerInput in;
  NetworkModel model;
  evgrid::RunInfo run;

  static std::vector<std::string> specs(std::vector<double>& kw, std::vector<evgrid::DeviceDescription>& devs) {
    // Buses and phases of households 1, 4, ..., 52 (grids/european_lv/Loads.txt).
    const char* homes[] = {"34.1", "73.1", "208.3", "249.2", "314.2", "337.3", "388.1", "502.1", "556.3",
                           "611.1", "629.1", "682.2", "702.2", "780.3", "813.2", "835.3", "886.2", "899.2"};
    const double kinds[] = {11.0, 7.4, 3.7};
    std::vector<std::string> out;
    for (int i = 0; i < 18; ++i) {
      const std::string h = homes[i];
      const std::string bus = h.substr(0, h.find('.'));
      const bool three = i % 3 == 0;
      out.push_back(three ? bus + ".1.2.3" : h);
      kw.push_back(kinds[i % 3]);
      devs.push_back({"ev" + std::to_string(i + 1), evgrid::DeviceRole::EvCharging, "evcs", bus,
                      three ? "abc" : std::string(1, static_cast<char>('a' + (h.back() - '1')))});
    }
    out.push_back("556.1.2.3");
    devs.push_back({"bess_c", evgrid::DeviceRole::Storage, "bess", "556", "abc"});
    return out;
  }

  EulvInput(double p_disp_kw, double v_min_pu)
      : c([&] {
          std::vector<double> kw;
          std::vector<evgrid::DeviceDescription> d;
          const auto sp = specs(kw, d);
          std::vector<Cx> s;
          for (double k : kw) s.emplace_back(k, 0.0);
          s.emplace_back(0.0, 0.0);
          return solved("grids/european_lv/Master.dss", sp, s);
        }()) {
    std::vector<double> kw;
    specs(kw, devs);
    for (std::size_t i = 0; i < kw.size(); ++i) {
      evgrid::PointStatus e;
      e.controllable_p = true;
      e.connected = true;
      e.p_kw = kw[i];
      e.p_min_kw = 0;
      e.p_max_kw = kw[i];
      e.p_rated_kw = kw[i];
      e.soc = 0.3 + 0.02 * static_cast<double>(i);
      e.soc_target = 0.9;
      e.energy_capacity_kwh = 58;
      e.charge_efficiency = 0.92;
      e.departure_s = 12 * 3600.0;
      status.push_back({e});
    }
    status.push_back({battery(30, 60, 0.5)});
    model = g::build_network_model(*c.pf, c.ports, c.phases);
    state.node_v = c.pf->node_voltages();
    state.gcp_p_kw = c.pf->p0_kw();
    state.gcp_q_kvar = c.pf->q0_kvar();
    fill_limits(model, v_min_pu, 1.10, lin);
    lin.s_max_kva = 800;
    lin.valid = false;
    plan.assign(288, p_disp_kw);
    in.k = 0;
    in.dt_s = 30;
    in.steps_per_period = 10;
    in.p_disp_kw = p_disp_kw;
    in.plan_kw = plan;
    in.grid = &state;
    in.devices = devs;
    in.status = status;
    in.grid_model = &lin;
    run.network = &model;
  }
};

}  // namespace evgrid::ac_cases
