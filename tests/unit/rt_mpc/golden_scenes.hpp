// Controller inputs whose rt_mpc instances and Clp solutions were recorded by the rt_mpc core of
// commit b55ad3e, before the receding horizon (data/golden/*.mpc and *.sol): with horizon_s = 0
// the controller must still build exactly those instances and LPs and find exactly those
// solutions (RtMpcHorizon.ZeroGivesTheShrinkingHorizonLpBitForBit). Do not change a scene: the
// recordings are of these numbers.
#pragma once

#include <string>
#include <vector>

#include "mpc_test_util.hpp"

namespace evgrid::rt_mpc::test {

struct GoldenScene {
  std::string name;
  Scene scene;
};

/// A site with everything the LP has: a forecast load and one without forecast (persistence),
/// two batteries, a station with a limit, an EV leaving inside the period, an urgent and a relaxed
/// EV and an empty plug, a voltage row; at the period's first, fifth and last step.
inline std::vector<GoldenScene> golden_scenes() {
  std::vector<GoldenScene> out;
  for (const int step : {0, 4, 9}) {
    Scene s;
    const int H = 10 - step;
    s.add_load("office", 50.0, 10.0, true, H);
    for (int j = 0; j < H; ++j) s.forecasts.back().p_kw[static_cast<std::size_t>(j)] = 50.0 + 1.5 * j;
    s.add_load("pv", -20.0, 0.0, false);
    s.add_bess("bess1", 300, 150, 0.5);
    s.add_bess("bess2", 25, 25, 0.85);
    Scene::Plug leaving{true, 0.4, 50, 0.6, 200, 50, 20};
    Scene::Plug urgent{true, 0.2, 40, 0.8, 1800, 22, 11};
    Scene::Plug relaxed{true, 0.7, 60, 0.8, 36000, 22, 0};
    Scene::Plug empty{false};
    const int ev = s.add_evcs("evcs", {leaving, urgent, relaxed, empty});
    for (PointStatus& p : s.status[static_cast<std::size_t>(ev)]) p.group_p_max_kw = 60.0;
    s.copper_plate();
    s.add_voltage_row({-1e-4, -1e-4, -2e-4, -2e-4, -3e-4}, {0.0, 0.0, -2e-4, -2e-4, 0.0}, 0.95, 1.05, 1.0);
    s.p_disp = 30.0;
    s.step_in_period = step;
    s.k = step;
    for (int j = 0; j < step; ++j) s.gcp_period.push_back(30.0 + (j % 2 == 0 ? 6.0 : -2.5));
    out.push_back({"step" + std::to_string(step), s});
  }
  return out;
}

}  // namespace evgrid::rt_mpc::test
