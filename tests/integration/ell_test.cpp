// The ELL-like reference scenarios on the AC load flow: the checks of issue 5's "done when".
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "evgrid/engine/simulation.hpp"

namespace fs = std::filesystem;

namespace {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  std::size_t col(const std::string& n) const {
    auto it = std::find(header.begin(), header.end(), n);
    if (it == header.end()) throw std::runtime_error("no column " + n);
    return static_cast<std::size_t>(it - header.begin());
  }
};

Table read_csv(const fs::path& p) {
  Table t;
  std::ifstream f(p);
  std::string line;
  std::getline(f, line);
  std::stringstream hs(line);
  for (std::string c; std::getline(hs, c, ',');) t.header.push_back(c);
  while (std::getline(f, line)) {
    std::stringstream ss(line);
    std::vector<double> r;
    std::string c;
    std::getline(ss, c, ',');  // time
    r.push_back(0);
    while (std::getline(ss, c, ',')) r.push_back(c == "nan" ? NAN : std::stod(c));
    t.rows.push_back(r);
  }
  return t;
}

// Runs scenarios/<name>.toml into a fresh temporary directory; returns its metrics.json (the
// directory stays for the caller to read and remove).
nlohmann::json run_scenario(const std::string& name, const fs::path& out, evgrid::Scenario* scenario = nullptr) {
  fs::remove_all(out);
  evgrid::ScenarioOverrides o;
  o.output_dir = out;
  evgrid::Scenario sc = evgrid::load_scenario(fs::path(EVGRID_SOURCE_DIR) / "scenarios" / (name + ".toml"), o);
  if (scenario != nullptr) *scenario = sc;
  evgrid::Simulation sim(sc);
  sim.run();
  std::ifstream mf(out / "metrics.json");
  return nlohmann::json::parse(mf);
}

class EllScenario : public ::testing::TestWithParam<std::string> {};

TEST_P(EllScenario, RunsOnTheAcLoadFlowWithinTheDeviceLimitsAndBalancesEnergy) {
  const fs::path out = fs::temp_directory_path() / ("evgrid-test-" + GetParam() + "-" + std::to_string(getpid()));
  evgrid::Scenario sc;
  const nlohmann::json m = run_scenario(GetParam(), out, &sc);
  ASSERT_EQ(sc.grid.model, "file");
  ASSERT_EQ(m["status"], "finished");
  ASSERT_EQ(m["grid"], "ell.toml");
  const auto& e = m["controller"]["energy"];
  // GCP energy = devices + grid losses (+ the grid's own loads: none in the ELL grid).
  EXPECT_NEAR(e["gcp_kwh"].get<double>(), e["devices_kwh"].get<double>() + e["losses_kwh"].get<double>(), 0.01);
  EXPECT_GT(e["losses_kwh"].get<double>(), 0.0);

  const Table ts = read_csv(out / "timeseries.csv");
  ASSERT_EQ(ts.rows.size(), static_cast<std::size_t>(sc.days) * 17280u);
  for (const char* b : {"bess1.soc", "bess2.soc"}) {
    const std::size_t c = ts.col(b);
    for (const auto& r : ts.rows) {
      ASSERT_GE(r[c], 0.2 - 1e-12) << b;
      ASSERT_LE(r[c], 0.9 + 1e-12) << b;
    }
  }
  for (const char* s : {"evcs1.delivering", "evcs2.delivering"}) {
    const std::size_t c = ts.col(s);
    for (const auto& r : ts.rows) ASSERT_LE(r[c], 2.0) << s;  // both stations: at most 2 at once
  }
  // Every plug column sums to its station's power.
  const std::size_t st = ts.col("evcs1.p_kw");
  for (std::size_t i = 0; i < ts.rows.size(); i += 97) {
    double sum = 0;
    for (const char* p : {"ccs1", "ccs2", "chademo", "t2_43", "t2_22"}) sum += ts.rows[i][ts.col(std::string("evcs1.") + p + ".p_kw")];
    ASSERT_NEAR(sum, ts.rows[i][st], 1e-9);
  }
  // sessions.csv has one row per session.
  std::ifstream sf(out / "sessions.csv");
  std::size_t n = 0;
  for (std::string l; std::getline(sf, l);) ++n;
  EXPECT_EQ(n - 1, m["controller"]["ev"]["sessions"].get<std::size_t>());
  fs::remove_all(out);
}

// Issue 6's "done when" on the two ELL days with rt_mpc (the scenarios' Clp backend): RMSE, AEE and
// MAE each at least tenfold below no control on the same traces, no voltage or current violation
// in the AC ground truth, no solver failure, most EV sessions at their targets.
class EllDay : public ::testing::TestWithParam<std::string> {};

TEST_P(EllDay, RtMpcTracksTenfoldBetterThanNoControlWithinTheGridLimits) {
  const fs::path out = fs::temp_directory_path() / ("evgrid-test-dw-" + GetParam() + "-" + std::to_string(getpid()));
  const nlohmann::json m = run_scenario(GetParam(), out);
  ASSERT_EQ(m["status"], "finished");
  ASSERT_EQ(m["controller_plugin"], "rt_mpc");
  const auto& c = m["controller"];
  const auto& n = m["no_control"];
  for (const char* k : {"rmse_kw", "aee_kwh", "mae_kw"}) {
    const double with = c["tracking"][k].get<double>(), without = n["tracking"][k].get<double>();
    EXPECT_LE(10.0 * with, without) << k << ": rt_mpc " << with << ", no control " << without;
  }
  EXPECT_EQ(c["grid"]["voltage_violations"].get<int>(), 0);
  EXPECT_EQ(c["grid"]["current_violations"].get<int>(), 0);
  EXPECT_EQ(c["solver"]["failures"].get<int>(), 0);
  EXPECT_EQ(c["solver"]["solves"].get<int>(), m["control_steps"].get<int>());
  const int sessions = c["ev"]["sessions"].get<int>(), met = c["ev"]["target_met"].get<int>();
  EXPECT_GT(sessions, 0);
  EXPECT_GT(2 * met, sessions) << met << " of " << sessions << " EV sessions met their targets";
  fs::remove_all(out);
}

INSTANTIATE_TEST_SUITE_P(Days, EllDay, ::testing::Values("ell-day1", "ell-day2"), [](const auto& info) {
  std::string s = info.param;
  std::replace(s.begin(), s.end(), '-', '_');
  return s;
});

INSTANTIATE_TEST_SUITE_P(Scenarios, EllScenario, ::testing::Values("ell-day1", "ell-day2", "ell-multiday"),
                         [](const auto& info) {
                           std::string s = info.param;
                           std::replace(s.begin(), s.end(), '-', '_');
                           return s;
                         });

}  // namespace
