// ac_mpc control steps through one dispatch period (10 steps of 30 s, the horizon shrinking from
// 10 to 1 step, each warm-started from the previous one as in a run). The time of one iteration
// is the mean over the period's 10 steps of one compute() (rt_mpc's LP with Clp, then the AC
// problem, with its added-constraint rounds); the controller is built outside the timing.
// BM_RtMpcEulvStep: rt_mpc (Clp, linearized grid) on the same European LV problem, for the
// comparison and its own target.
// Problems: tests/unit/ac_mpc/ac_cases.hpp (ELL: a 150 kW battery against 170 kW of load and a
// plan of 100 kW; European LV: 18 home chargers at full power, a 30 kW battery, the households at
// 1 kW, a voltage limit 0.004 pu above the uncontrolled minimum so that chargers are curtailed).
#include <benchmark/benchmark.h>

#include <chrono>

#include "ac_cases.hpp"
#include "ac_mpc_controller.hpp"

namespace {

evgrid::ac_mpc::AcConfig config() {
  evgrid::ac_mpc::AcConfig c;
  c.lp.backend = "clp";
  return c;
}

template <class Input>
void run_period(benchmark::State& state, Input& x) {
  for (auto _ : state) {
    evgrid::ac_mpc::AcMpcController ac(config());
    ac.init(x.run, x.devs);
    evgrid::ControllerOutput out;
    out.setpoints.assign(x.devs.size(), {evgrid::Setpoint{}});
    double total = 0;
    int failed = 0;
    for (int j = 0; j < 10; ++j) {
      x.in.k = j;
      x.in.step_in_period = j;
      const auto t0 = std::chrono::steady_clock::now();
      ac.compute(x.in, out);
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      failed += ac.last().solved ? 0 : 1;
    }
    state.SetIterationTime(total / 10.0);
    state.counters["failed_steps"] = failed;
    state.counters["iterations_last"] = ac.last().iterations;
  }
}

void BM_AcMpcEllStep(benchmark::State& state) {
  evgrid::ac_cases::EllInput x(100.0, 0.9, 1.1);
  run_period(state, x);
}
BENCHMARK(BM_AcMpcEllStep)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(5);

void BM_AcMpcEulvStep(benchmark::State& state) {
  double v_full = 10;
  {
    evgrid::ac_cases::EulvInput probe(150.0, 0.5);
    for (std::size_t i = 0; i < probe.model.nodes.size(); ++i)
      if (probe.model.nodes[i].number >= 1 && probe.model.nodes[i].number <= 3)
        v_full = std::min(v_full, std::abs(probe.state.node_v[i]) / probe.model.nodes[i].base_volts);
  }
  evgrid::ac_cases::EulvInput x(150.0, v_full + 0.004);
  run_period(state, x);
}
BENCHMARK(BM_AcMpcEulvStep)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(2);

// rt_mpc (Clp) on the same European LV problem with the linearized grid model at the load-flow
// solution (issue target: median <= 5 ms per control step).
void BM_RtMpcEulvStep(benchmark::State& state) {
  double v_full = 10;
  evgrid::ac_cases::EulvInput x(150.0, 0.5);
  for (std::size_t i = 0; i < x.model.nodes.size(); ++i)
    if (x.model.nodes[i].number >= 1 && x.model.nodes[i].number <= 3)
      v_full = std::min(v_full, std::abs(x.state.node_v[i]) / x.model.nodes[i].base_volts);
  evgrid::ac_cases::linearize(x.c, x.model, v_full + 0.004, 1.10, x.lin);
  for (auto _ : state) {
    evgrid::rt_mpc::MpcController mpc(config().lp);
    evgrid::ControllerOutput out;
    out.setpoints.assign(x.devs.size(), {evgrid::Setpoint{}});
    double total = 0;
    int failed = 0;
    for (int j = 0; j < 10; ++j) {
      x.in.k = j;
      x.in.step_in_period = j;
      out.solver_failed = false;
      const auto t0 = std::chrono::steady_clock::now();
      mpc.compute(x.in, out);
      total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      failed += out.solver_failed ? 1 : 0;
    }
    state.SetIterationTime(total / 10.0);
    state.counters["failed_steps"] = failed;
  }
}
BENCHMARK(BM_RtMpcEulvStep)->UseManualTime()->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace

BENCHMARK_MAIN();
