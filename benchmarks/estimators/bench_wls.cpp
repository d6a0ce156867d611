// State-estimator benchmark: one wls / kalman estimate on the ELL grid with the ELL scenarios'
// PMU placement (12 PMUs), from readings with noise (so bad-data checks and, for kalman, the
// prior change every iteration). Counters: the channels and the state size.
//
//   build/release/bin/evgrid_estimator_benchmarks --benchmark_repetitions=5
#include <benchmark/benchmark.h>

#include <random>

#include "evgrid/grid/estimation_model.hpp"
#include "evgrid/grid/load_network.hpp"
#include "evgrid/grid/power_flow.hpp"
#include "wls_core.hpp"

namespace {

using Cx = std::complex<double>;
namespace g = evgrid::grid;

struct Ell {
  g::Network net = g::load_network(std::string(EVGRID_SOURCE_DIR) + "/grids/ell/ell.toml");
  g::PowerFlow pf{net};
  evgrid::NetworkModel model;
  std::vector<evgrid::MeasurementChannel> channels;
  std::vector<Cx> truth;
  Ell() {
    const std::vector<std::pair<const char*, double>> devices = {
        {"B06", 150.0}, {"B11", 22.0}, {"B04", -60.0}, {"B10", 10.0}, {"B14", -8.0}, {"B16", -20.0}, {"B20", 18.0}, {"B21", 4.0}};
    std::vector<g::PortId> ports;
    std::vector<std::vector<int>> phases;
    for (const auto& [bus, p] : devices) {
      ports.push_back(pf.add_port(std::string(bus) + ".1.2.3"));
      phases.push_back({0, 1, 2});
      pf.set_port_power_total(ports.back(), p, 0.1 * p);
    }
    pf.solve();
    model = g::build_network_model(pf, ports, phases);
    for (const char* bus : {"MV", "A_LV", "B_LV", "C_LV", "B04", "B06", "B10", "B11", "B14", "B16", "B20", "B21"}) {
      auto c = g::pmu_channels(model, bus, {7.1e-4, 0.0}, {1.5e-3, 0.05});
      channels.insert(channels.end(), c.begin(), c.end());
    }
    const std::vector<Cx> v = pf.node_voltages();
    for (const auto& c : channels) truth.push_back(g::channel_value(model, c, v));
  }
};

const Ell& ell() {
  static const Ell e;
  return e;
}

void BM_EllEstimate(benchmark::State& state) {
  const Ell& e = ell();
  evgrid::wls::Options o;
  o.kalman = state.range(0) == 1;
  evgrid::wls::StateEstimator se(e.model, e.channels, o);
  // 64 noisy reading sets, drawn before timing; the loop cycles through them.
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<std::vector<Cx>> sets(64, e.truth);
  for (auto& z : sets)
    for (std::size_t c = 0; c < z.size(); ++c) {
      const double s = e.channels[c].std_rel * std::abs(z[c]) + e.channels[c].std_abs;
      z[c] += s * Cx(n(rng), n(rng));
    }
  std::size_t k = 0;
  long removed = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(se.estimate(sets[k++ % sets.size()]).data());
    removed += static_cast<long>(se.report().removed.size());
  }
  state.counters["channels"] = static_cast<double>(e.channels.size());
  state.counters["nodes"] = static_cast<double>(e.model.nodes.size());
  state.counters["removed_per_estimate"] = static_cast<double>(removed) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_EllEstimate)->Arg(0)->Arg(1)->ArgName("kalman")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
