// The robust BESS offset of the day-ahead plan (evgrid/plan/offset.hpp) on small constructed
// ensembles: every member's SoC stays in the window, the point forecast returns to its target,
// the power limits hold, infeasible cases are reported, bad input is refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "evgrid/plan/offset.hpp"

using namespace evgrid::plan;
using ::testing::HasSubstr;

namespace {

// 24 periods of 1 h; base prosumption 20 kW; members m add a[m] kW between 06:00 and 12:00
// and take it back between 12:00 and 18:00 (a timing error: the same energy over the day).
std::vector<std::vector<double>> ensemble(const std::vector<double>& a) {
  std::vector<std::vector<double>> m;
  for (double ai : a) {
    m.emplace_back(24, 20.0);
    for (int y = 6; y < 12; ++y) m.back()[y] += ai;
    for (int y = 12; y < 18; ++y) m.back()[y] -= ai;
  }
  return m;
}

// Members that differ by a[m] kW from 06:00 to 18:00: an energy error that lasts to the day's end.
std::vector<std::vector<double>> energy_ensemble(const std::vector<double>& a) {
  std::vector<std::vector<double>> m;
  for (double ai : a) {
    m.emplace_back(24, 20.0);
    for (int y = 6; y < 18; ++y) m.back()[y] += ai;
  }
  return m;
}

Battery battery(double cap = 100.0, double pmax = 50.0) {
  Battery b;
  b.name = "b";
  b.capacity_kwh = cap;
  b.p_max_kw = pmax;
  b.soc_min = 0.2;
  b.soc_max = 0.9;
  b.soc_init = 0.55;
  b.eta_charge = 0.95;
  b.eta_discharge = 0.95;
  return b;
}

OffsetOptions hourly() {
  OffsetOptions o;
  o.period_h = 1.0;
  o.periods_per_day = 24;
  o.soc_end_tol = 0.02;
  return o;
}

std::vector<double> mean(const std::vector<std::vector<double>>& m) {
  std::vector<double> p(m[0].size(), 0.0);
  for (const auto& x : m)
    for (std::size_t y = 0; y < p.size(); ++y) p[y] += x[y] / static_cast<double>(m.size());
  return p;
}

// Battery power of member m in real time when the plan is point + offset: B = F + P̂ − P_m.
std::vector<double> member_power(const std::vector<std::vector<double>>& m, std::size_t k,
                                 const std::vector<double>& offset) {
  const std::vector<double> p = mean(m);
  std::vector<double> b(p.size());
  for (std::size_t y = 0; y < p.size(); ++y) b[y] = offset[y] + p[y] - m[k][y];
  return b;
}

// Asymmetric spread: eight members slightly below the mean, two well above it (more load:
// the battery discharges). With no offset the high members empty the battery below soc_min.
const std::vector<double> kSkewed = {-2, -2, -2, -2, -2, -2, -2, -2, 6, 8};

}  // namespace

TEST(RobustOffset, WithoutOffsetTheConstructedEnsembleLeavesTheWindow) {
  // The premise of the next test: F = 0 is not enough.
  const auto m = ensemble(kSkewed);
  double lowest = 1.0;
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto soc = simulate_soc(battery(), member_power(m, k, std::vector<double>(24, 0.0)), 1.0);
    lowest = std::min(lowest, *std::min_element(soc.begin(), soc.end()));
  }
  EXPECT_LT(lowest, 0.2);
}

TEST(RobustOffset, EveryMemberStaysInTheWindowAndThePointForecastReturnsToTheStart) {
  const auto m = ensemble(kSkewed);
  const Battery b = battery();
  const OffsetResult r = robust_offset(m, {b}, hourly());
  ASSERT_TRUE(r.feasible) << r.message;
  ASSERT_EQ(r.offset_kw.size(), 24u);
  EXPECT_GT(r.margin_kwh, 0.0);
  EXPECT_EQ(r.scenarios, 10);
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto bk = member_power(m, k, r.offset_kw);
    const auto soc = simulate_soc(b, bk, 1.0);
    for (std::size_t y = 0; y < 24; ++y) {
      EXPECT_GE(soc[y], 0.2 + r.margin_kwh / 100.0 - 1e-6) << "member " << k << " period " << y;
      EXPECT_LE(soc[y], 0.9 - r.margin_kwh / 100.0 + 1e-6) << "member " << k << " period " << y;
      EXPECT_LE(std::abs(bk[y]), 50.0 + 1e-6) << "member " << k << " period " << y;
    }
  }
  // The point forecast (battery power = the offset) ends within the tolerance of soc_init.
  const auto soc = simulate_soc(b, r.offset_kw, 1.0);
  EXPECT_NEAR(soc.back(), 0.55, 0.02 + 1e-6);
  EXPECT_NEAR(r.soc_point.back(), soc.back(), 1e-12);
  // The high members need room below: the offset charges before noon (the envelope is 17 kWh
  // below the window there without offset) and gives it back after.
  double before = 0.0;
  for (int y = 0; y < 12; ++y) before += r.offset_kw[y];
  EXPECT_GT(before, 15.0);
}

TEST(RobustOffset, TheEnvelopeKeepsEveryMemberInTheWindowWithTwoScenarios) {
  // The members of this ensemble never cross (each one's cumulative deviation keeps its rank), so
  // the envelope's paths are members and the LP must give the member LP's worst margin.
  const auto m = ensemble(kSkewed);
  const Battery b = battery();
  OffsetOptions o = hourly();
  const OffsetResult every = robust_offset(m, {b}, o);
  o.envelope = true;
  const OffsetResult r = robust_offset(m, {b}, o);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_EQ(r.scenarios, 2);
  EXPECT_NEAR(r.margin_kwh, every.margin_kwh, 1e-6);
  for (std::size_t k = 0; k < m.size(); ++k) {
    const auto soc = simulate_soc(b, member_power(m, k, r.offset_kw), 1.0);
    for (std::size_t y = 0; y < 24; ++y) {
      EXPECT_GE(soc[y], 0.2 - 1e-6) << "member " << k << " period " << y;
      EXPECT_LE(soc[y], 0.9 + 1e-6) << "member " << k << " period " << y;
    }
  }
}

TEST(RobustOffset, TheOffsetReturnsTheSocToAnotherTarget) {
  const auto m = ensemble({-0.5, 0.0, 0.5});
  OffsetOptions o = hourly();
  o.soc_target = 0.75;
  o.soc_end_tol = 0.005;
  const OffsetResult r = robust_offset(m, {battery()}, o);
  ASSERT_TRUE(r.feasible) << r.message;
  const auto soc = simulate_soc(battery(), r.offset_kw, 1.0);
  EXPECT_NEAR(soc.back(), 0.75, 0.005 + 1e-6);
  // Lossless: the offset's energy is exactly the change of stored energy.
  o.efficiencies = false;
  const OffsetResult l = robust_offset(m, {battery()}, o);
  ASSERT_TRUE(l.feasible) << l.message;
  double e = 0.0;
  for (double f : l.offset_kw) e += f;
  EXPECT_NEAR(e, 20.0, 0.5 + 1e-6);  // (0.75 - 0.55) x 100 kWh, +- 0.005 x 100
}

TEST(RobustOffset, EveryDayOfAMultiDayPlanEndsAtTheTarget) {
  auto m = ensemble(kSkewed);
  for (auto& x : m) x.insert(x.end(), x.begin(), x.end());  // two days
  const OffsetResult r = robust_offset(m, {battery()}, hourly());
  ASSERT_TRUE(r.feasible) << r.message;
  const auto soc = simulate_soc(battery(), r.offset_kw, 1.0);
  EXPECT_NEAR(soc[23], 0.55, 0.02 + 1e-6);
  EXPECT_NEAR(soc[47], 0.55, 0.02 + 1e-6);
}

TEST(RobustOffset, ASymmetricEnsembleThatFitsNeedsNoOffset) {
  // Lossless, the envelope is centred on the start already: the flattest, smallest offset is zero.
  OffsetOptions o = hourly();
  o.efficiencies = false;
  const OffsetResult r = robust_offset(ensemble({-3, -1, 0, 1, 3}), {battery()}, o);
  ASSERT_TRUE(r.feasible) << r.message;
  for (double f : r.offset_kw) EXPECT_NEAR(f, 0.0, 1e-6);
}

TEST(RobustOffset, TwoBatteriesAreAggregated) {
  Battery a = battery(80.0, 40.0), b = battery(20.0, 10.0);
  b.soc_init = 0.3;
  const Battery g = aggregate({a, b});
  EXPECT_DOUBLE_EQ(g.capacity_kwh, 100.0);
  EXPECT_DOUBLE_EQ(g.p_max_kw, 50.0);
  EXPECT_DOUBLE_EQ(g.soc_init, (0.55 * 80 + 0.3 * 20) / 100.0);
  const OffsetResult r = robust_offset(ensemble(kSkewed), {a, b}, hourly());
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_NEAR(r.soc_point.back(), g.soc_init, 0.02 + 1e-6);  // the default target: the start
}

TEST(RobustOffset, ASpreadLargerThanTheWindowIsInfeasible) {
  // Members 0 and 1 differ by 8 kW for 12 h: 96 kWh, the window holds 70.
  const OffsetResult r = robust_offset(energy_ensemble({-4, 4}), {battery()}, hourly());
  EXPECT_FALSE(r.feasible);
  EXPECT_THAT(r.message, HasSubstr("infeasible"));
  EXPECT_THAT(r.message, HasSubstr("outside the window"));
  EXPECT_LT(r.margin_kwh, 0.0);
}

TEST(RobustOffset, APowerSpreadBeyondTheBatteryIsInfeasible) {
  const OffsetResult r = robust_offset(ensemble({-0.5, 0.5}), {battery(1e4, 0.4)}, hourly());
  EXPECT_FALSE(r.feasible);
  EXPECT_THAT(r.message, HasSubstr("dispatch period 6"));
  EXPECT_THAT(r.message, HasSubstr("more than the batteries' range"));
}

TEST(RobustOffset, AnUnreachableTargetIsInfeasible) {
  OffsetOptions o = hourly();
  o.soc_target = 0.9;  // 35 kWh in 24 h with 1 kW
  o.soc_end_tol = 0.0;
  const OffsetResult r = robust_offset(ensemble({0.0, 0.0}), {battery(100.0, 1.0)}, o);
  EXPECT_FALSE(r.feasible);
  EXPECT_THAT(r.message, HasSubstr("returns the point forecast's SoC"));
}

TEST(RobustOffset, QuantilesIgnoreAnOutlier) {
  // One member far below the others: with every member the spread does not fit.
  std::vector<double> a(20, 0.0);
  for (int i = 0; i < 19; ++i) a[i] = 0.1 * (i - 9);
  a[19] = -7.0;
  const auto m = energy_ensemble(a);
  EXPECT_FALSE(robust_offset(m, {battery()}, hourly()).feasible);
  OffsetOptions o = hourly();
  o.quantile = 0.1;
  const OffsetResult r = robust_offset(m, {battery()}, o);
  ASSERT_TRUE(r.feasible) << r.message;
  EXPECT_EQ(r.scenarios, 2);
  // The widest coverage that fits: not every member, the 5 % quantiles (between the outlier
  // and the next member) already fit.
  const OffsetResult w = robust_offset_widest(m, {battery()}, hourly());
  ASSERT_TRUE(w.feasible) << w.message;
  EXPECT_GT(w.quantile, 0.0);
  EXPECT_LE(w.quantile, 0.1 + 1e-12);
  EXPECT_EQ(robust_offset_widest(ensemble(kSkewed), {battery()}, hourly()).quantile, 0.0);
}

TEST(RobustOffset, BadInputIsRefusedNamingTheField) {
  auto msg = [](auto f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const auto m = ensemble({0.0, 1.0});
  EXPECT_THAT(msg([] { robust_offset({}, {battery()}, hourly()); }), HasSubstr("no forecast member"));
  EXPECT_THAT(msg([&] { robust_offset(m, {}, hourly()); }), HasSubstr("no battery"));
  auto ragged = m;
  ragged[1].pop_back();
  EXPECT_THAT(msg([&] { robust_offset(ragged, {battery()}, hourly()); }), HasSubstr("member 1 has 23 periods; expected 24"));
  auto nan = m;
  nan[0][3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THAT(msg([&] { robust_offset(nan, {battery()}, hourly()); }), HasSubstr("member 0, period 3: non-finite"));
  Battery b = battery();
  b.soc_init = 0.95;
  EXPECT_THAT(msg([&] { robust_offset(m, {b}, hourly()); }), HasSubstr("battery 'b': soc_init must be inside"));
  b = battery();
  b.capacity_kwh = 0.0;
  EXPECT_THAT(msg([&] { robust_offset(m, {b}, hourly()); }), HasSubstr("capacity_kwh must be"));
  OffsetOptions o = hourly();
  o.quantile = 0.5;
  EXPECT_THAT(msg([&] { robust_offset(m, {battery()}, o); }), HasSubstr("quantile must be in [0, 0.5)"));
  o = hourly();
  o.soc_target = 0.95;
  EXPECT_THAT(msg([&] { robust_offset(m, {battery()}, o); }), HasSubstr("outside the aggregate SoC window"));
}
