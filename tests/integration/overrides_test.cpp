// Command-line overrides of a scenario (--controller, --set, --seed, --plugin-path), the data
// search path, and the resolved scenario that holds every default.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "evgrid/engine/scenario.hpp"
#include "evgrid/engine/simulation.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kSrc = EVGRID_SOURCE_DIR;
const fs::path kDay1 = kSrc / "scenarios/ell-day1.toml";

std::string error_of(const fs::path& file, const evgrid::ScenarioOverrides& o) {
  try {
    evgrid::Simulation sim(evgrid::load_scenario(file, o));  // plugins check their parameters here
  } catch (const evgrid::InputError& e) {
    return e.what();
  }
  return "";
}

evgrid::ScenarioOverrides set(std::vector<std::string> kv) {
  evgrid::ScenarioOverrides o;
  o.set = std::move(kv);
  return o;
}

TEST(Overrides, ControllerOfTheSamePluginKeepsTheScenarioParameters) {
  evgrid::ScenarioOverrides o;
  o.controller = "rt_mpc";
  evgrid::Scenario sc = evgrid::load_scenario(kDay1, o);
  EXPECT_EQ(sc.controller.library->name(), "rt_mpc");
  EXPECT_EQ(sc.controller.params.string("backend"), "clp");  // the scenario's, not the default ipopt
  EXPECT_TRUE(sc.controller.params.given("backend"));
}

TEST(Overrides, AnotherControllerStartsFromItsDefaultsAndRefusesKeysItDoesNotDeclare) {
  evgrid::ScenarioOverrides o;
  o.controller = "uncontrolled";
  evgrid::Scenario sc = evgrid::load_scenario(kDay1, o);
  EXPECT_EQ(sc.controller.library->name(), "uncontrolled");
  o.set = {"controller.backend=clp"};
  const std::string msg = error_of(kDay1, o);
  EXPECT_EQ(msg.rfind("--set controller.backend=clp: unknown key 'backend' in [controller]; plugin 'uncontrolled'", 0), 0u)
      << msg;
  o.controller = "no_such_controller";
  o.set.clear();
  const std::string msg2 = error_of(kDay1, o);
  EXPECT_EQ(msg2.rfind("--controller no_such_controller: controller.plugin = \"no_such_controller\": no controller plugin", 0), 0u)
      << msg2;
}

TEST(Overrides, SetValuesAreTypedAsTheScenarioWouldBe) {
  evgrid::Scenario sc = evgrid::load_scenario(
      kDay1, set({"controller.backend=ipopt", "controller.w_bess=1e-5", "devices.bess1.capacity_kwh=500",
                  "devices.bess1.bus=B05", "clock.physics_step_s=10", "output.lcm_log=false",
                  "counterfactual.enabled=false", "grid.v_min_pu=0.9", "clock.forecast_horizon_s=900",
                  "controller.horizon_s=900"}));
  EXPECT_EQ(sc.controller.params.string("backend"), "ipopt");
  EXPECT_DOUBLE_EQ(sc.controller.params.number("w_bess"), 1e-5);
  EXPECT_DOUBLE_EQ(sc.devices[0].ref.params.number("capacity_kwh"), 500.0);
  EXPECT_EQ(sc.devices[0].bus, "B05");
  EXPECT_DOUBLE_EQ(sc.dt_phys_s, 10.0);
  EXPECT_FALSE(sc.output.lcm_log);
  EXPECT_FALSE(sc.counterfactual.enabled);
  EXPECT_DOUBLE_EQ(sc.grid.v_min_pu, 0.9);
  EXPECT_DOUBLE_EQ(sc.forecast_horizon_s, 900.0);
  EXPECT_NE(sc.resolved_toml.find("forecast_horizon_s = 900"), std::string::npos) << sc.resolved_toml;
  EXPECT_DOUBLE_EQ(sc.controller.params.number("horizon_s"), 900.0);
  // Text that a string key expects is a string, even when it reads as a TOML integer.
  EXPECT_EQ(evgrid::load_scenario(kDay1, set({"devices.bess1.bus=650"})).devices[0].bus, "650");
  EXPECT_EQ(evgrid::load_scenario(kDay1, set({"controller.backend=\"ipopt\""})).controller.params.string("backend"), "ipopt");
}

TEST(Overrides, BadSetValuesNameTheArgument) {
  struct Case {
    std::string kv, expect;
  };
  for (const Case& c : std::vector<Case>{
           {"days=two", "--set days=two: scenario.days is a string; expected an integer"},
           {"days=0", "--set days=0: scenario.days = 0: out of range"},
           {"controller.backend=glpk", "--set controller.backend=glpk: controller.backend = \"glpk\": expected one of: ipopt, clp"},
           {"devices.bess1.capacity_kwh=-3", "--set devices.bess1.capacity_kwh=-3: devices.bess1.capacity_kwh = -3: out of range"},
           {"devices.bess1.no_such_key=1", "--set devices.bess1.no_such_key=1: unknown key 'no_such_key' in [devices.bess1]"},
           {"no_such_table.x=1", "--set no_such_table.x=1: unknown key 'no_such_table' in the scenario"},
           {"controller=rt_mpc", "--set controller=rt_mpc: controller is a table; --set sets one value"},
           {"days", "--set days: expected KEY=VALUE"},
           {"devices.evcs1.plugs[0].p_max_kw=1", "array elements cannot be set"},
           {"traces.office_a.file=nowhere.csv", "--set traces.office_a.file=nowhere.csv: traces.office_a.file = \"nowhere.csv\": file not found"},
           {"clock.control_step_s=31", "--set clock.control_step_s=31: clock: control_step_s = 31 is not a whole multiple"},
           {"clock.forecast_horizon_s=45",
            "--set clock.forecast_horizon_s=45: clock: forecast_horizon_s = 45 is not a whole multiple of control_step_s = 30"},
           {"clock.forecast_horizon_s=-30", "--set clock.forecast_horizon_s=-30: clock.forecast_horizon_s = -30: out of range"},
           // rt_mpc refuses, at init, a receding horizon longer than the forecasts the engine requests
           {"controller.horizon_s=900",
            "--set controller.horizon_s=900: controller (plugin rt_mpc): horizon_s: a receding horizon of 900 s reaches "
            "beyond the forecasts, which cover the rest of the dispatch period ([clock] forecast_horizon_s = 0); expected "
            "[clock] forecast_horizon_s >= 900 (horizon_s in whole control steps of 30 s; e.g. --set "
            "clock.forecast_horizon_s=900)"},
           {"devices.bess1.soc_init=0.95", "--set devices.bess1.soc_init=0.95: devices.bess1 (plugin bess): soc_init: must be inside"},
       }) {
    const std::string msg = error_of(kDay1, set({c.kv}));
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.kv << " gave: " << msg;
    if (c.kv.find('[') == std::string::npos) {
      EXPECT_EQ(msg.rfind("--set " + c.kv + ": ", 0), 0u) << msg;
    }
  }
}

TEST(Overrides, SeedReplacesTheScenarioSeedAndIsResolved) {
  evgrid::ScenarioOverrides o;
  o.seed = 987654321;
  evgrid::Scenario sc = evgrid::load_scenario(kDay1, o);
  EXPECT_EQ(sc.seed, 987654321u);
  EXPECT_NE(sc.resolved_toml.find("seed = 987654321"), std::string::npos);
  o.set = {"seed=5"};  // --seed comes last
  EXPECT_EQ(evgrid::load_scenario(kDay1, o).seed, 987654321u);
}

TEST(Overrides, AMissingPluginPathIsAnError) {
  evgrid::ScenarioOverrides o;
  o.plugin_path = {"/no/such/plugin/folder"};
  const std::string msg = error_of(kDay1, o);
  EXPECT_EQ(msg.rfind("--plugin-path /no/such/plugin/folder: directory /no/such/plugin/folder does not exist", 0), 0u)
      << msg;
}

TEST(ResolvedScenario, HoldsEveryDefaultAndLoadsAgainToItself) {
  // The ELL scenario too: its PV devices write optional trace parameters out as "".
  for (const char* name : {"ell-day1", "ell-multiday"}) {
    evgrid::Scenario ell = evgrid::load_scenario(kSrc / "scenarios" / (std::string(name) + ".toml"));
    const fs::path d = fs::temp_directory_path() / ("evgrid-resolved-" + std::string(name) + std::to_string(getpid()));
    fs::create_directories(d);
    std::ofstream(d / "resolved.toml") << ell.resolved_toml;
    EXPECT_NO_THROW(evgrid::load_scenario(d / "resolved.toml")) << name;
    fs::remove_all(d);
  }
  evgrid::Scenario sc = evgrid::load_scenario(kSrc / "scenarios/default.toml");
  for (const char* want : {"v_min_pu = 0.95", "v_max_pu = 1.05", "lcm_log = true", "record_every = 1", "forecast_horizon_s = 0",
                           "[counterfactual]", "controller = 'uncontrolled'", "enabled = true", "time_column = 'time'",
                           "phases = 'abc'", "days = 1", "seed = 1"}) {
    EXPECT_NE(sc.resolved_toml.find(want), std::string::npos) << want << "\n" << sc.resolved_toml;
  }
  const fs::path dir = fs::temp_directory_path() / ("evgrid-resolved-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "resolved.toml") << sc.resolved_toml;
  evgrid::Scenario again = evgrid::load_scenario(dir / "resolved.toml");
  // The same scenario; only the comment line naming the file differs.
  auto body = [](const std::string& s) { return s.substr(s.find('\n', s.find('\n') + 1)); };
  EXPECT_EQ(body(again.resolved_toml), body(sc.resolved_toml));
  fs::remove_all(dir);
}

TEST(DataPath, ACopiedScenarioFindsTheProjectDataThroughTheDataPath) {
  const fs::path dir = fs::temp_directory_path() / ("evgrid-datapath-" + std::to_string(getpid()));
  fs::create_directories(dir);
  std::ifstream in(kSrc / "scenarios/default.toml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string body = ss.str();
  // The scenario names the data as the project does: relative to the data folder.
  for (std::size_t p; (p = body.find("\"../traces/")) != std::string::npos;) body.replace(p, 11, "\"traces/");
  std::ofstream(dir / "copy.toml") << body;
  std::ofstream(dir / "with_path.toml") << "data_path = [\"" + kSrc.string() + "\"]\n" + body;
  unsetenv("EVGRID_DATA_PATH");
  evgrid::Scenario sc = evgrid::load_scenario(dir / "with_path.toml");
  EXPECT_EQ(sc.traces[0].file, kSrc / "traces/default/office_load.csv");
  setenv("EVGRID_DATA_PATH", kSrc.c_str(), 1);
  EXPECT_EQ(evgrid::load_scenario(dir / "copy.toml").traces[0].file, kSrc / "traces/default/office_load.csv");
  setenv("EVGRID_DATA_PATH", "/no/such/data", 1);
  std::string msg = error_of(dir / "copy.toml", {});
  EXPECT_EQ(msg.rfind("EVGRID_DATA_PATH: directory /no/such/data does not exist", 0), 0u) << msg;
  unsetenv("EVGRID_DATA_PATH");
  // Not found anywhere: the message lists every place it looked.
  std::ofstream(dir / "missing.toml") << "data_path = [\"" + kSrc.string() + "\"]\n" << [&] {
    std::string b = body;
    b.replace(b.find("traces/default/office_load.csv"), 30, "traces/default/nowhere.csvxxxxx");
    return b;
  }();
  msg = error_of(dir / "missing.toml", {});
  EXPECT_NE(msg.find("file not found (looked for " + (dir / "traces/default/nowhere.csvxxxxx").string() + ", " +
                     (kSrc / "traces/default/nowhere.csvxxxxx").string()),
            std::string::npos)
      << msg;
  std::ofstream(dir / "bad_path.toml") << "data_path = [\"no-such-folder\"]\n" + body;
  msg = error_of(dir / "bad_path.toml", {});
  EXPECT_NE(msg.find("bad_path.toml:1: data_path: directory " + (dir / "no-such-folder").string() + " does not exist"),
            std::string::npos)
      << msg;
  fs::remove_all(dir);
}

}  // namespace
