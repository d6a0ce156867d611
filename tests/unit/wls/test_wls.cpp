// The state estimator core: exact readings give the exact state; bad data is found and removed;
// an unobservable channel set is refused with the nodes named; power channels converge (Gauss-
// Newton); the Kalman filter's posterior is tighter than one WLS solve. On the ELL grid: the
// admittance model reproduces the load flow (zero injections, GCP power), and PMUs at the GCP,
// the substations and the device buses estimate every node.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evgrid/errors.hpp"
#include "evgrid/grid/estimation_model.hpp"
#include "evgrid/grid/load_network.hpp"
#include "evgrid/grid/power_flow.hpp"
#include "wls_core.hpp"

namespace {

using Cx = std::complex<double>;
using evgrid::MeasurementChannel;
using evgrid::NetworkModel;
using Kind = MeasurementChannel::Kind;

// A single-phase chain 0 - 1 - 2 - 3: node 0 is the source, 1 is a joint (zero injection), 2 and
// 3 have loads. 230 V base; lines of (0.05 + 0.02j) ohm.
struct Chain {
  NetworkModel net;
  std::vector<Cx> v;  // the true state
  Chain() {
    const Cx y = 1.0 / Cx(0.05, 0.02);
    for (int i = 0; i < 4; ++i) net.nodes.push_back({"n" + std::to_string(i), 1, 230.0, i == 1});
    auto add = [&](int a, int b, int k) {
      NetworkModel::Branch br;
      br.name = "line.l" + std::to_string(k);
      br.from_bus = "n" + std::to_string(a);
      br.to_bus = "n" + std::to_string(b);
      br.terminals = {a, b};
      br.n_from = 1;
      br.from_numbers = {1};
      br.to_numbers = {1};
      br.y = {y, -y, -y, y};
      net.branches.push_back(br);
    };
    add(0, 1, 1);
    add(1, 2, 2);
    add(2, 3, 3);
    // Y
    std::vector<std::vector<Cx>> Y(4, std::vector<Cx>(4));
    for (const auto& br : net.branches)
      for (int r = 0; r < 2; ++r)
        for (int c = 0; c < 2; ++c) Y[static_cast<std::size_t>(br.terminals[static_cast<std::size_t>(r)])][static_cast<std::size_t>(br.terminals[static_cast<std::size_t>(c)])] += br.y[static_cast<std::size_t>(r * 2 + c)];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c)
        if (std::abs(Y[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]) > 0) net.y.push_back({r, c, Y[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)]});
    net.source_nodes = {0, -1, -1};
    net.device_nodes = {{2, -1, -1}, {3, -1, -1}};
    // A state with zero injection at node 1: V1 = (V0 + V2) / 2 on equal lines.
    v = {Cx(231.0, 0.0), Cx(0, 0), Cx(226.0, -1.5), Cx(223.5, -2.4)};
    v[1] = 0.5 * (v[0] + v[2]);
  }
  Cx current(int branch, int terminal) const {
    const auto& br = net.branches[static_cast<std::size_t>(branch)];
    Cx i{};
    for (std::size_t j = 0; j < 2; ++j) i += br.y[static_cast<std::size_t>(terminal) * 2 + j] * v[static_cast<std::size_t>(br.terminals[j])];
    return i;
  }
  Cx power(int node) const {  // drawn, kVA
    Cx inj{};
    for (const auto& e : net.y)
      if (e.row == node) inj += e.y * v[static_cast<std::size_t>(e.col)];
    return -v[static_cast<std::size_t>(node)] * std::conj(inj) / 1000.0;
  }
  MeasurementChannel vch(int node) const {
    MeasurementChannel c;
    c.kind = Kind::Voltage;
    c.name = "v" + std::to_string(node);
    c.node = node;
    c.std_rel = 1e-3;
    return c;
  }
  MeasurementChannel ich(int branch, int terminal) const {
    MeasurementChannel c;
    c.kind = Kind::Current;
    c.name = "i" + std::to_string(branch) + "." + std::to_string(terminal);
    c.branch = branch;
    c.terminal = terminal;
    c.std_rel = 3e-3;
    c.std_abs = 0.05;
    return c;
  }
  MeasurementChannel sch(int node) const {
    MeasurementChannel c;
    c.kind = Kind::Power;
    c.name = "s" + std::to_string(node);
    c.node = node;
    c.std_rel = 5e-3;
    c.std_abs = 0.01;
    return c;
  }
  Cx reading(const MeasurementChannel& c) const {
    return c.kind == Kind::Voltage ? v[static_cast<std::size_t>(c.node)] : c.kind == Kind::Current ? current(c.branch, c.terminal) : power(c.node);
  }
};

TEST(Wls, ExactReadingsGiveTheExactState) {
  Chain ch;
  std::vector<MeasurementChannel> chans = {ch.vch(0), ch.vch(2), ch.vch(3), ch.ich(0, 0), ch.ich(2, 1)};
  evgrid::wls::StateEstimator se(ch.net, chans, {});
  std::vector<Cx> z;
  for (const auto& c : chans) z.push_back(ch.reading(c));
  const auto& v = se.estimate(z);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(std::abs(v[i] - ch.v[i]), 0.0, 1e-7) << "node " << i;
  EXPECT_TRUE(se.report().removed.empty());
  // GCP power: what node 0 delivers into the network
  const Cx s0 = ch.v[0] * std::conj(ch.current(0, 0)) / 1000.0;
  EXPECT_NEAR(std::abs(se.gcp_power_kva() - s0), 0.0, 1e-6);
}

TEST(Wls, FindsAndRemovesAGrossError) {
  Chain ch;
  // Redundant: voltages at 0, 2, 3 and currents at both ends of two lines.
  std::vector<MeasurementChannel> chans = {ch.vch(0), ch.vch(2), ch.vch(3), ch.ich(0, 0), ch.ich(1, 1), ch.ich(2, 0), ch.ich(2, 1)};
  evgrid::wls::StateEstimator se(ch.net, chans, {});
  std::mt19937 g(7);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Cx> z;
  for (const auto& c : chans) {
    const Cx x = ch.reading(c);
    const double s = c.std_rel * std::abs(x) + c.std_abs;
    z.push_back(x + s * Cx(n(g), n(g)));
  }
  z[2] *= 1.05;  // v3 reads 5 % high: about 50 of its standard deviations
  const auto& v = se.estimate(z);
  ASSERT_EQ(se.report().removed.size(), 1u);
  EXPECT_EQ(se.report().removed[0], 2);
  EXPECT_LT(std::abs(v[3] - ch.v[3]) / 230.0, 3e-3);
  EXPECT_LE(se.report().max_normalized_residual, 4.0);
}

TEST(Wls, RefusesAnUnobservableChannelSetNamingTheNodes) {
  Chain ch;
  // Only the source voltage and the first line: nodes 2 and 3 stay unknown (node 2's injection
  // is unmeasured).
  std::vector<MeasurementChannel> chans = {ch.vch(0), ch.ich(0, 0)};
  try {
    evgrid::wls::StateEstimator se(ch.net, chans, {});
    FAIL() << "expected an unobservable set to be refused";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not make the grid observable"), std::string::npos) << what;
    EXPECT_NE(what.find("n3.a"), std::string::npos) << what;
  }
  std::vector<MeasurementChannel> currents = {ch.ich(0, 0), ch.ich(1, 0), ch.ich(2, 0)};
  EXPECT_THROW(evgrid::wls::StateEstimator(ch.net, currents, {}), std::invalid_argument);  // no angle reference
}

TEST(Wls, PowerChannelsConvergeByGaussNewton) {
  Chain ch;
  // Voltage at the source only, powers at the two load nodes: nonlinear, exactly determined.
  std::vector<MeasurementChannel> chans = {ch.vch(0), ch.sch(2), ch.sch(3)};
  evgrid::wls::StateEstimator se(ch.net, chans, {});
  std::vector<Cx> z;
  for (const auto& c : chans) z.push_back(ch.reading(c));
  const auto& v = se.estimate(z);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_NEAR(std::abs(v[i] - ch.v[i]), 0.0, 1e-6) << "node " << i;
  EXPECT_GT(se.report().iterations, 1);
}

TEST(Wls, KalmanPosteriorIsTighterThanOneSolveOnASteadyState) {
  Chain ch;
  std::vector<MeasurementChannel> chans = {ch.vch(0), ch.vch(2), ch.ich(0, 0), ch.ich(2, 1)};
  evgrid::wls::Options ko;
  ko.kalman = true;
  ko.process_std_pu = 1e-5;
  evgrid::wls::StateEstimator kf(ch.net, chans, ko), ls(ch.net, chans, {});
  std::vector<Cx> z;
  for (const auto& c : chans) z.push_back(ch.reading(c));
  for (int k = 0; k < 20; ++k) {
    kf.estimate(z);
    ls.estimate(z);
  }
  const auto sk = kf.node_std_pu(), sl = ls.node_std_pu();
  for (std::size_t i = 0; i < 4; ++i) EXPECT_LT(sk[i], 0.5 * sl[i]) << "node " << i;
}

// ---- the ELL grid through the load flow's admittance model ---------------------------------

TEST(WlsEll, AdmittanceModelReproducesTheLoadFlowAndPmusEstimateEveryNode) {
  namespace g = evgrid::grid;
  const g::Network net = g::load_network(std::string(EVGRID_SOURCE_DIR) + "/grids/ell/ell.toml");
  g::PowerFlow pf(net);
  const auto p4 = pf.add_port("B04.1.2.3"), p6 = pf.add_port("B06.1.2.3"), p20 = pf.add_port("B20.1.2.3"), p14 = pf.add_port("B14.1.2.3");
  pf.set_port_power_total(p4, -60.0, 0.0);
  pf.set_port_power_total(p6, 150.0, 5.0);
  pf.set_port_power_total(p20, 20.0, 6.0);
  pf.set_port_power_total(p14, -9.0, 0.0);
  ASSERT_TRUE(pf.solve().converged);
  const g::AdmittanceModel a = g::admittance_model(pf);
  const std::vector<Cx> v = pf.node_voltages();
  const std::size_t n = v.size();
  std::vector<Cx> inj(n);
  for (const auto& e : a.y) inj[static_cast<std::size_t>(e.row)] += e.y * v[static_cast<std::size_t>(e.col)];
  // the GCP power from the network side equals the load flow's
  Cx s0{};
  for (int k : a.source_nodes) s0 += v[static_cast<std::size_t>(k)] * std::conj(inj[static_cast<std::size_t>(k)]) / 1000.0;
  EXPECT_NEAR(s0.real(), pf.p0_kw(), 1e-3);
  EXPECT_NEAR(s0.imag(), pf.q0_kvar(), 1e-3);
  EXPECT_NEAR(pf.network_side_source_power_kva().real(), pf.p0_kw(), 1e-3);

  // The NetworkModel as the engine builds it, PMUs as the ELL scenarios place them.
  const NetworkModel m = g::build_network_model(pf, {p4, p6, p20, p14}, {{0, 1, 2}, {0, 1, 2}, {0, 1, 2}, {0, 1, 2}});
  for (std::size_t i = 0; i < n; ++i) {
    if (m.nodes[i].zero_injection) {
      EXPECT_LT(std::abs(inj[i]), 1e-6) << "zero-injection node " << m.nodes[i].bus;
    }
  }
  EXPECT_EQ(m.device_nodes[0][0] >= 0, true);
  std::vector<MeasurementChannel> chans;
  for (const char* bus : {"MV", "A_LV", "B_LV", "C_LV", "B04", "B06", "B14", "B20"}) {
    const auto c = g::pmu_channels(m, bus, {7e-4, 0.0}, {1.5e-3, 0.05});
    chans.insert(chans.end(), c.begin(), c.end());
  }
  EXPECT_EQ(g::pmu_channels(m, "B04", {}, {}).size(), 6u);  // 3 voltages, the 3 phases of line a04
  EXPECT_THROW(g::pmu_channels(m, "B99", {}, {}), evgrid::Error);
  EXPECT_THROW(g::meter_channels(m, "B05", {}), evgrid::Error);  // no device there
  evgrid::wls::StateEstimator se(m, chans, {});
  std::vector<Cx> z;
  for (const auto& c : chans) z.push_back(g::channel_value(m, c, v));
  const auto& est = se.estimate(z);
  for (std::size_t i = 0; i < n; ++i) EXPECT_LT(std::abs(est[i] - v[i]) / m.nodes[i].base_volts, 1e-8) << m.nodes[i].bus;
  EXPECT_NEAR(se.gcp_power_kva().real(), pf.p0_kw(), 1e-3);
}

}  // namespace
