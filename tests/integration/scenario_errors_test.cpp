// Bad scenarios, data-driven: every file in bad_scenarios/ starts with
//   # expect-line: N
//   # expect: <substring of the message>
// and loading it must throw an InputError "FILE:N: ..." containing the substring.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "evgrid/engine/scenario.hpp"
#include "evgrid/engine/simulation.hpp"

namespace fs = std::filesystem;

namespace {

struct Case {
  fs::path file;
  int line = 0;
  std::string expect;
};

std::vector<Case> cases() {
  std::vector<Case> out;
  for (const auto& e : fs::directory_iterator(fs::path(EVGRID_SOURCE_DIR) / "tests/integration/bad_scenarios")) {
    if (e.path().extension() != ".toml") continue;
    Case c;
    c.file = e.path();
    std::ifstream f(e.path());
    std::string l;
    while (std::getline(f, l) && l.rfind("# ", 0) == 0) {
      if (l.rfind("# expect-line: ", 0) == 0) c.line = std::stoi(l.substr(15));
      if (l.rfind("# expect: ", 0) == 0) c.expect = l.substr(10);
    }
    out.push_back(c);
  }
  std::sort(out.begin(), out.end(), [](const Case& a, const Case& b) { return a.file < b.file; });
  return out;
}

void PrintTo(const Case& c, std::ostream* os) { *os << c.file.filename().string(); }

class BadScenario : public ::testing::TestWithParam<Case> {};

TEST_P(BadScenario, FailsWithFileLineAndMessage) {
  const Case& c = GetParam();
  ASSERT_FALSE(c.expect.empty()) << c.file << " has no '# expect:' line";
  try {
    evgrid::Scenario sc = evgrid::load_scenario(c.file);
    evgrid::Simulation sim(sc);  // some errors surface only when the plugins are created
    FAIL() << c.file << ": expected an InputError, the scenario was accepted";
  } catch (const evgrid::InputError& e) {
    const std::string prefix = c.file.string() + ":" + std::to_string(c.line) + ": ";
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(prefix, 0), 0u) << "message: " << what << "\nexpected prefix: " << prefix;
    EXPECT_NE(what.find(c.expect), std::string::npos) << "message: " << what << "\nexpected to contain: " << c.expect;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadScenario, ::testing::ValuesIn(cases()),
                         [](const auto& info) { return info.param.file.stem().string().substr(3); });

TEST(BadScenarioSet, HasAtLeastTenCases) { EXPECT_GE(cases().size(), 10u); }

TEST(Scenario, MissingFileIsAnError) {
  EXPECT_THROW(evgrid::load_scenario("no/such/scenario.toml"), evgrid::InputError);
}

TEST(Scenario, DefaultScenarioIsValidAndResolved) {
  evgrid::Scenario sc = evgrid::load_scenario(fs::path(EVGRID_SOURCE_DIR) / "scenarios/default.toml");
  EXPECT_EQ(sc.name, "default");
  EXPECT_EQ(sc.utc_offset_min, 120);
  EXPECT_DOUBLE_EQ(sc.start_s, 1684101600.0);  // 2023-05-14T22:00:00Z
  EXPECT_EQ(sc.control_steps(), 2880);
  EXPECT_EQ(sc.phys_per_ctrl(), 6);
  EXPECT_EQ(sc.ctrl_per_period(), 10);
  ASSERT_EQ(sc.devices.size(), 1u);
  EXPECT_EQ(sc.devices[0].ref.params.number("scale"), 1.0);
  EXPECT_FALSE(sc.devices[0].ref.params.given("scale"));
  EXPECT_NE(sc.resolved_toml.find("zip_p = [ 0.0, 0.0, 1.0 ]"), std::string::npos) << sc.resolved_toml;
  // The realistic defaults (docs/scenarios.md, "Actuation", "Measurements"): 0.1 s from decision
  // to device; no instruments unless declared.
  EXPECT_DOUBLE_EQ(sc.actuation.latency_s, 0.1);
  EXPECT_NE(sc.resolved_toml.find("latency_s = 0.1"), std::string::npos) << sc.resolved_toml;
  EXPECT_TRUE(sc.measurements.pmu_buses.empty());
  EXPECT_DOUBLE_EQ(sc.measurements.voltage.gain_std, 0.0005);
  EXPECT_DOUBLE_EQ(sc.measurements.current.gain_std, 0.001);
}

}  // namespace
