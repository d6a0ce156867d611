// Baseline controllers (rule_based, edf, llf, round_robin, equal_share): one compute() call on an
// ELL-sized input (two batteries, a 5-plug and a 3-plug station with four EVs, five other
// devices with forecasts). Target (issue 16): <= 20 us per control step each.
//
//   build/release/bin/bench_baselines --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include "evgrid/engine/plugin_host.hpp"
#include "evgrid/engine/scenario.hpp"
#include "evgrid/sdk.hpp"

namespace {

using namespace evgrid;

struct Input {
  std::vector<DeviceDescription> devices;
  std::vector<std::vector<PointStatus>> status;
  std::vector<Forecast> forecasts;
  std::vector<double> plan = std::vector<double>(288, 120.0);
  std::vector<double> period = {118.0, 121.0, 119.5};
  GridState grid;
  LinearGridModel model;
  ControllerInput in;
  Input() {
    auto add = [&](const std::string& n, DeviceRole r, std::vector<PointStatus> pts) {
      devices.push_back({n, r, "", "", "abc"});
      status.push_back(std::move(pts));
    };
    PointStatus bess;
    bess.controllable_p = bess.controllable_q = true;
    bess.p_min_kw = -150;
    bess.p_max_kw = 150;
    bess.soc = 0.5;
    add("bess1", DeviceRole::Storage, {bess});
    bess.p_min_kw = -25;
    bess.p_max_kw = 25;
    add("bess2", DeviceRole::Storage, {bess});
    auto plug = [](bool ev, double pmax, double soc, double dep, double step) {
      PointStatus p;
      p.controllable_p = true;
      p.connected = ev;
      p.p_max_kw = ev ? pmax : 0;
      p.soc = ev ? soc : kNaN;
      p.soc_target = ev ? 0.8 : kNaN;
      p.energy_capacity_kwh = ev ? 60 : kNaN;
      p.charge_efficiency = 0.95;
      p.departure_s = ev ? dep : kNaN;
      p.group_p_max_kw = 172;
      p.p_step_kw = step;
      p.p_on_min_kw = step * 6;
      return p;
    };
    const double t = 1.68e9;
    add("evcs1", DeviceRole::EvCharging,
        {plug(true, 150, 0.3, t + 1800, 0), plug(true, 100, 0.5, t + 900, 0), plug(false, 150, 0, 0, 0), plug(true, 43, 0.4, t + 7200, 0.69),
         plug(false, 22, 0, 0, 0.69)});
    add("evcs2", DeviceRole::EvCharging, {plug(true, 11, 0.2, t + 20000, 0.69), plug(false, 22, 0, 0, 0.69), plug(false, 10, 0, 0, 0)});
    for (const char* n : {"pv1", "pv2", "pv3", "office_a", "office_b"}) {
      add(n, std::string(n).rfind("pv", 0) == 0 ? DeviceRole::Generation : DeviceRole::Load, {PointStatus{}});
      forecasts.push_back({n, t, 30.0, std::vector<double>(7, 5.0), std::vector<double>(7, 0.0)});
    }
    grid.gcp_p_kw = 120.0;
    in.k = 3;
    in.t_s = t;
    in.steps_per_period = 10;
    in.step_in_period = 3;
    in.p_disp_kw = 120.0;
    in.plan_kw = plan;
    in.gcp_p_period_kw = period;
    in.grid = &grid;
    in.devices = devices;
    in.status = status;
    in.forecasts = forecasts;
    in.grid_model = &model;
  }
};

void BM_Baseline(benchmark::State& state, const std::string& name) {
  static Input input;
  PluginHost host({EVGRID_PLUGIN_DIR});
  auto lib = host.find(PluginKind::Controller, name);
  auto c = PluginHost::create<Controller>(lib, parse_plugin_params(*lib, "", name));
  RunInfo run;
  c->init(run, input.devices);
  ControllerOutput out;
  out.setpoints.resize(input.devices.size());
  for (std::size_t d = 0; d < input.devices.size(); ++d) out.setpoints[d].assign(input.status[d].size(), Setpoint{});
  for (auto _ : state) {
    c->compute(input.in, out);
    benchmark::DoNotOptimize(out.setpoints.data());
  }
}
BENCHMARK_CAPTURE(BM_Baseline, rule_based, std::string("rule_based"));
BENCHMARK_CAPTURE(BM_Baseline, edf, std::string("edf"));
BENCHMARK_CAPTURE(BM_Baseline, llf, std::string("llf"));
BENCHMARK_CAPTURE(BM_Baseline, round_robin, std::string("round_robin"));
BENCHMARK_CAPTURE(BM_Baseline, equal_share, std::string("equal_share"));

}  // namespace

BENCHMARK_MAIN();
