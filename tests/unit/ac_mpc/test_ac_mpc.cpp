// ac_mpc: the exact network reduction, and the AC problem's predicted voltages against the AC
// load flow at the problem's own setpoints (issue: "within 1e-6 pu").
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <string>
#include <vector>

#include <evgrid/grid/estimation_model.hpp>
#include <evgrid/grid/load_network.hpp>
#include <evgrid/grid/power_flow.hpp>

#include "ac_cases.hpp"
#include "ac_mpc_controller.hpp"
#include "ac_network.hpp"

namespace {

namespace g = evgrid::grid;
using Cx = std::complex<double>;
using evgrid::NetworkModel;
using evgrid::ac_cases::Case;
using evgrid::ac_cases::EllInput;
using evgrid::ac_cases::solved;

void expect_reduction_exact(const Case& c, double min_ratio) {
  const NetworkModel m = g::build_network_model(*c.pf, c.ports, c.phases);
  const evgrid::ac_mpc::ReducedNetwork r = evgrid::ac_mpc::reduce(m);
  const std::vector<Cx> v = c.pf->node_voltages();
  std::vector<Cx> vk(r.kept.size());
  for (std::size_t a = 0; a < r.kept.size(); ++a) vk[a] = v[static_cast<std::size_t>(r.kept[a])] / m.nodes[static_cast<std::size_t>(r.kept[a])].base_volts;
  // Every eliminated voltage from the kept ones.
  for (std::size_t i = 0; i < m.nodes.size(); ++i) {
    const Cx vi = evgrid::ac_mpc::evaluate(r.node_map[i], vk);
    EXPECT_LT(std::abs(vi - v[i] / m.nodes[i].base_volts), 1e-9) << m.nodes[i].bus << "." << m.nodes[i].number;
  }
  // Branch currents from the kept voltages equal the full network's.
  for (std::size_t bi = 0; bi < m.branches.size(); ++bi) {
    const auto& br = m.branches[bi];
    const std::size_t k = br.terminals.size();
    for (std::size_t t = 0; t < k; ++t) {
      Cx i{};
      for (std::size_t j = 0; j < k; ++j)
        if (br.terminals[j] >= 0) i += br.y[t * k + j] * v[static_cast<std::size_t>(br.terminals[j])];
      EXPECT_LT(std::abs(evgrid::ac_mpc::evaluate(r.branch_map[bi][t], vk) - i), 1e-7 * std::max(1.0, std::abs(i)))
          << br.name << " terminal " << t;
    }
  }
  // The reduced equations: at every kept node, the injected power equals the full network's.
  std::vector<Cx> inj(m.nodes.size());
  for (const auto& e : m.y) inj[static_cast<std::size_t>(e.row)] += e.y * v[static_cast<std::size_t>(e.col)];
  for (std::size_t a = 0; a < r.kept.size(); ++a) {
    Cx w{};
    for (const auto& [b, y] : r.y[a]) w += y * vk[static_cast<std::size_t>(b)];
    const std::size_t node = static_cast<std::size_t>(r.kept[a]);
    const Cx s_red = vk[a] * std::conj(w), s_full = v[node] * std::conj(inj[node]) / 1000.0;
    EXPECT_LT(std::abs(s_red - s_full), 1e-6 * std::max(1.0, std::abs(s_full))) << m.nodes[node].bus;
  }
  std::printf("%zu nodes, %zu kept\n", m.nodes.size(), r.kept.size());
  EXPECT_GE(static_cast<double>(m.nodes.size()) / static_cast<double>(r.kept.size()), min_ratio)
      << m.nodes.size() << " nodes, " << r.kept.size() << " kept";
}

TEST(AcNetwork, TheReductionOfTheEllGridIsExact) {
  const Case c = solved("grids/ell/ell.toml", {"B04.1.2.3", "B06.1.2.3", "B20.1.2.3", "B14.1.2.3"},
                        {{-60, 10}, {150, 5}, {20, 6}, {-9, 0}});
  expect_reduction_exact(c, 1.0);
}

TEST(AcNetwork, TheReductionOfTheEuropeanLvFeederIsExactAndKeepsAFractionOfItsNodes) {
  // The feeder's 55 households on their load shapes at the shape's first point, three home
  // chargers (one three-phase, two single-phase) and a battery.
  const Case c = solved("grids/european_lv/Master.dss", {"34.1.2.3", "562.1", "899.2", "556.1.2.3"},
                        {{11, 0}, {7.4, 0}, {3.7, 0}, {-20, 5}});
  expect_reduction_exact(c, 5.0);
}

evgrid::ac_mpc::AcConfig ac_config() {
  evgrid::ac_mpc::AcConfig cfg;
  cfg.lp.backend = "clp";
  return cfg;
}

/// The load flow at the controller's first-step port powers; the largest difference to its
/// predicted node voltages, pu.
double prediction_error(EllInput& x, const evgrid::ac_mpc::AcStepReport& rep) {
  for (std::size_t d = 0; d < x.c.ports.size(); ++d)
    x.c.pf->set_port_power_total(x.c.ports[d], rep.port_p[d][0], rep.port_q[d][0]);
  EXPECT_TRUE(x.c.pf->solve().converged);
  const std::vector<Cx> v = x.c.pf->node_voltages();
  double worst = 0;
  for (std::size_t i = 0; i < v.size(); ++i)
    worst = std::max(worst, std::abs(v[i] - rep.node_v[0][i]) / x.model.nodes[i].base_volts);
  return worst;
}

TEST(AcMpc, PredictedVoltagesEqualTheLoadFlowAtItsOwnSetpoints) {
  // The plan asks for 100 kW at the GCP against ~175 kW of load: the battery discharges.
  EllInput x(100.0, 0.9, 1.1);
  evgrid::ac_mpc::AcMpcController ac(ac_config());
  ac.init(x.run, x.devs);
  evgrid::ControllerOutput out;
  out.setpoints = {{evgrid::Setpoint{}}, {evgrid::Setpoint{}}, {evgrid::Setpoint{}}};
  ac.compute(x.in, out);
  const auto& rep = ac.last();
  ASSERT_TRUE(rep.solved) << rep.detail;
  EXPECT_FALSE(out.solver_failed);
  EXPECT_LT(rep.port_p[0][0], -50.0) << "the battery should discharge to follow the plan";
  EXPECT_NEAR(out.setpoints[0][0].p_kw, rep.port_p[0][0], 1e-9);
  // The plan is tracked with the losses the AC equations predict.
  EXPECT_NEAR(rep.p0_kw[0], 100.0, 0.05);
  // The grid file's loads: none on ELL; the devices' powers explain every injection.
  for (const Cx& s : rep.other_kva) EXPECT_LT(std::abs(s), 1e-6);
  const double err = prediction_error(x, rep);
  EXPECT_LT(err, 1e-6);
  EXPECT_NEAR(x.c.pf->p0_kw(), rep.p0_kw[0], 1e-4);  // the GCP power too
  // The next control step, warm-started from this one.
  x.in.k = 1;
  x.in.step_in_period = 1;
  ac.compute(x.in, out);
  EXPECT_TRUE(ac.last().solved) << ac.last().detail;
  EXPECT_LT(prediction_error(x, ac.last()), 1e-6);
}

TEST(AcMpc, AVoltageLimitBindsAndTheLoadFlowAtTheSetpointsRespectsIt) {
  // A lower limit just below the present minimum: the battery must raise the voltage (inject
  // power or reactive power) although the plan asks for more import.
  EllInput probe(250.0, 0.5, 1.5);
  double vmin = 10;
  for (std::size_t i = 0; i < probe.model.nodes.size(); ++i)
    if (probe.model.nodes[i].number >= 1 && probe.model.nodes[i].number <= 3)
      vmin = std::min(vmin, std::abs(probe.state.node_v[i]) / probe.model.nodes[i].base_volts);
  const double limit = vmin + 0.003;  // above today's minimum: only the battery can lift it
  EllInput x(250.0, limit, 1.5);
  evgrid::ac_mpc::AcMpcController ac(ac_config());
  ac.init(x.run, x.devs);
  evgrid::ControllerOutput out;
  out.setpoints = {{evgrid::Setpoint{}}, {evgrid::Setpoint{}}, {evgrid::Setpoint{}}};
  ac.compute(x.in, out);
  const auto& rep = ac.last();
  ASSERT_TRUE(rep.solved) << rep.detail;
  EXPECT_LT(prediction_error(x, rep), 1e-6);
  const std::vector<Cx> v = x.c.pf->node_voltages();
  double got = 10;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (x.model.nodes[i].number >= 1 && x.model.nodes[i].number <= 3)
      got = std::min(got, std::abs(v[i]) / x.model.nodes[i].base_volts);
  EXPECT_GE(got, limit + 0.002 - 1e-6) << "the limit with rt_mpc's 0.002 pu margin";
  // The battery lifts the voltage with reactive power (free in the objective but for its
  // tie-break weight) and keeps tracking the plan.
  EXPECT_LT(rep.port_q[0][0], -1.0);
  EXPECT_NEAR(rep.p0_kw[0], 250.0, 0.05);
}

TEST(AcMpc, RefusesTheCopperPlate) {
  evgrid::ac_mpc::AcMpcController ac(ac_config());
  evgrid::RunInfo run;
  EXPECT_THROW(ac.init(run, {}), evgrid::Error);
}

}  // namespace

namespace {

double min_phase_voltage_pu(const NetworkModel& m, const std::vector<Cx>& v) {
  double lo = 10;
  for (std::size_t i = 0; i < v.size(); ++i)
    if (m.nodes[i].number >= 1 && m.nodes[i].number <= 3) lo = std::min(lo, std::abs(v[i]) / m.nodes[i].base_volts);
  return lo;
}

TEST(AcMpc, OnTheEuropeanLvFeederTheChargersAreCurtailedToKeepTheVoltageLimitExactly) {
  evgrid::ac_cases::EulvInput probe(150.0, 0.5);
  const double v_full = min_phase_voltage_pu(probe.model, probe.state.node_v);
  const double limit = v_full + 0.004;  // with every EV at full power the far end is below it
  evgrid::ac_cases::EulvInput x(150.0, limit);
  evgrid::ac_mpc::AcMpcController ac(ac_config());
  ac.init(x.run, x.devs);
  EXPECT_GT(ac.network().eliminated, 2000);
  evgrid::ControllerOutput out;
  out.setpoints.assign(x.devs.size(), {evgrid::Setpoint{}});
  ac.compute(x.in, out);
  const auto& rep = ac.last();
  ASSERT_TRUE(rep.solved) << rep.detail;
  // The households: the grid file's loads, 1 kW at pf 0.95 each, seen at their nodes.
  Cx other{};
  for (const Cx& s : rep.other_kva) other += s;
  EXPECT_NEAR(other.real(), 55.0, 0.5);
  double ev_kw = 0, ev_full = 0;
  for (std::size_t d = 0; d + 1 < x.devs.size(); ++d) {
    ev_kw += rep.port_p[d][0];
    ev_full += x.status[d][0].p_max_kw;
  }
  EXPECT_LT(ev_kw, ev_full - 1.0) << "some charger must give way";
  for (std::size_t d = 0; d < x.c.ports.size(); ++d)
    x.c.pf->set_port_power_total(x.c.ports[d], rep.port_p[d][0], rep.port_q[d][0]);
  ASSERT_TRUE(x.c.pf->solve().converged);
  const std::vector<Cx> v = x.c.pf->node_voltages();
  double err = 0;
  for (std::size_t i = 0; i < v.size(); ++i) err = std::max(err, std::abs(v[i] - rep.node_v[0][i]) / x.model.nodes[i].base_volts);
  // Not 1e-6 here: the feeder's OpenDSS loads (rated 230 V, model 1) turn into constant
  // impedances above 1.05 of their rating, as the households near the transformer (252 V) are;
  // ac_mpc holds the grid file's loads at their estimated power (README, "What the model
  // knows"). Measured: 4.2e-4 pu.
  EXPECT_LT(err, 1e-3);
  EXPECT_GE(min_phase_voltage_pu(x.model, v), limit + 0.002 - 1e-3);
}

}  // namespace
