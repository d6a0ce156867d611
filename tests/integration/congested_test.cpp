// The congested scenarios (issue 16): ac_mpc on ell-congested, and eulv-evening, where
// uncontrolled home charging pulls the European LV feeder below its voltage limit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "evgrid/engine/scenario.hpp"
#include "evgrid/engine/simulation.hpp"

namespace {

namespace fs = std::filesystem;

nlohmann::json run(const std::string& name, const fs::path& out, std::vector<std::string> set,
                   const std::string& controller = "") {
  fs::remove_all(out);
  evgrid::ScenarioOverrides o;
  o.output_dir = out;
  set.insert(set.end(), {"output.lcm_log=false", "output.timeseries=false"});
  o.set = set;
  o.controller = controller;
  evgrid::Simulation sim(evgrid::load_scenario(fs::path(EVGRID_SOURCE_DIR) / "scenarios" / (name + ".toml"), o));
  sim.run();
  std::ifstream mf(out / "metrics.json");
  return nlohmann::json::parse(mf);
}

fs::path scratch(const std::string& what) {
  return fs::temp_directory_path() / ("evgrid-test-" + what + "-" + std::to_string(getpid()));
}

// The exact AC-MPC keeps the weak cable within its rating as rt_mpc does and tracks the plan
// alike (its grid model is exact, the rest of its problem is rt_mpc's).
TEST(EllCongested, AcMpcKeepsTheCableWithinItsRatingWithoutASolverFailure) {
  const fs::path base = scratch("congested-ac");
  const nlohmann::json m = run("ell-congested", base, {"counterfactual.enabled=false"}, "ac_mpc");
  ASSERT_EQ(m["status"], "finished");
  EXPECT_EQ(m["controller_plugin"], "ac_mpc");
  EXPECT_EQ(m["controller"]["grid"]["current_violations"].get<int>(), 0);
  EXPECT_EQ(m["controller"]["grid"]["voltage_violations"].get<int>(), 0);
  EXPECT_LE(m["controller"]["grid"]["max_loading"].get<double>(), 1.0);
  EXPECT_EQ(m["controller"]["solver"]["failures"].get<int>(), 0);
  EXPECT_LT(m["controller"]["tracking"]["rmse_kw"].get<double>(), 1.0);
  fs::remove_all(base);
}

// eulv-evening: without control the far end of the feeder drops below 0.95 pu in the evenings;
// rt_mpc with its linearized grid model keeps every node above it, the same MPC without grid
// constraints does not.
TEST(EulvEvening, UncontrolledChargingViolatesTheVoltageLimitAndTheGridAwareMpcDoesNot) {
  const fs::path base = scratch("eulv");
  const nlohmann::json aware = run("eulv-evening", base / "aware", {});  // its counterfactual: no control
  const nlohmann::json blind = run("eulv-evening", base / "blind", {"controller.grid=ignore", "counterfactual.enabled=false"});
  ASSERT_EQ(aware["status"], "finished");
  ASSERT_EQ(blind["status"], "finished");
  const auto& none = aware["no_control"]["grid"];
  EXPECT_GT(none["voltage_violations"].get<int>(), 0);
  EXPECT_LT(none["v_min_pu"].get<double>(), 0.95);
  EXPECT_EQ(aware["controller"]["grid"]["voltage_violations"].get<int>(), 0);
  EXPECT_GE(aware["controller"]["grid"]["v_min_pu"].get<double>(), 0.95);
  EXPECT_EQ(aware["controller"]["grid"]["current_violations"].get<int>(), 0);
  EXPECT_EQ(aware["controller"]["solver"]["failures"].get<int>(), 0);
  EXPECT_GT(blind["controller"]["grid"]["voltage_violations"].get<int>(), 0);
  // The first evening's EVs leave on the second morning: judged within the run.
  EXPECT_GT(aware["controller"]["ev"]["departed"].get<int>(), 10);
  EXPECT_GT(aware["controller"]["ev"]["open"].get<int>(), 0);
  fs::remove_all(base);
}

}  // namespace
