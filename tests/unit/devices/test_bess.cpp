#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>

#include "device_test_util.hpp"

using namespace evgrid;
using evgrid::test::make_device;

namespace {

const std::string kBessBase = "capacity_kwh = 300\ns_max_kva = 150\n";
// The converter following at once (the default response_time_s is 0.3 s), for the tests of
// everything else.
const std::string kBess = kBessBase + "response_time_s = 0\n";

TEST(Bess, FirstOrderResponseIsTheExactMeanAndIndependentOfThePhysicsStep) {
  const std::string lag = kBessBase + "eta_charge = 1\neta_discharge = 1\nresponse_time_s = 2\n";
  auto a = make_device("bess", lag), b = make_device("bess", lag), none = make_device("bess", kBess);
  for (auto* d : {&a, &b, &none}) d->set({{100.0, kNaN}});
  // One 5-s step from 0 kW towards 100 kW: mean = 100 (1 - tau/dt (1 - e^{-dt/tau})).
  EXPECT_NEAR(a.step(5.0).p_total_kw(), 100.0 * (1.0 - 0.4 * (1.0 - std::exp(-2.5))), 1e-9);
  // The same 5 s in ten steps of 0.5 s draw the same energy, and the lag then reaches the setpoint.
  double e = 0;
  for (int i = 0; i < 10; ++i) e += b.step(0.5).p_total_kw() * 0.5;
  EXPECT_NEAR(e, 5.0 * 100.0 * (1.0 - 0.4 * (1.0 - std::exp(-2.5))), 1e-9);
  EXPECT_NEAR(a.step(60.0).p_total_kw(), 100.0, 100.0 * 2.0 / 60.0);
  EXPECT_DOUBLE_EQ(none.step(5.0).p_total_kw(), 100.0);  // response_time_s = 0: at once
  // The default: 0.3 s (95 % within 1 s).
  auto def = make_device("bess", kBessBase + "eta_charge = 1\neta_discharge = 1\n");
  def.set({{100.0, kNaN}});
  EXPECT_NEAR(def.step(5.0).p_total_kw(), 100.0 * (1.0 - 0.06 * (1.0 - std::exp(-5.0 / 0.3))), 1e-9);
}

TEST(Bess, EnergyIsConservedWithTheEfficiencies) {
  auto d = make_device("bess", kBess + "eta_charge = 0.9\neta_discharge = 0.8\n");
  d.set({{50.0, kNaN}});
  const double e_in = d.run_for(3600);
  EXPECT_NEAR(e_in, 50.0, 1e-9);
  const double soc1 = d.dev->status(d.t)[0].soc;
  EXPECT_NEAR(soc1, 0.5 + 0.9 * 50.0 / 300.0, 1e-12);  // stored = eta_c x drawn
  d.set({{-40.0, kNaN}});
  const double e_out = d.run_for(1800);
  EXPECT_NEAR(e_out, -20.0, 1e-9);
  EXPECT_NEAR(d.dev->status(d.t)[0].soc, soc1 - 20.0 / (0.8 * 300.0), 1e-12);  // taken = delivered / eta_d
}

TEST(Bess, StaysInsideItsSocWindowAndStopsOnTheBound) {
  auto d = make_device("bess", kBess + "soc_min = 0.2\nsoc_max = 0.9\neta_charge = 1\neta_discharge = 1\n");
  d.set({{150.0, kNaN}});
  const double e = d.run_for(4 * 3600);
  auto s = d.dev->status(d.t)[0];
  EXPECT_DOUBLE_EQ(s.soc, 0.9);
  EXPECT_NEAR(e, 0.4 * 300.0, 1e-9);  // exactly the room that was left
  EXPECT_DOUBLE_EQ(s.p_max_kw, 0.0);
  EXPECT_DOUBLE_EQ(s.p_min_kw, -150.0);
  d.set({{-150.0, kNaN}});
  d.run_for(4 * 3600);
  s = d.dev->status(d.t)[0];
  EXPECT_DOUBLE_EQ(s.soc, 0.2);
  EXPECT_DOUBLE_EQ(s.p_min_kw, 0.0);
}

TEST(Bess, StatusRangeKeepsTheNextControlStepInsideTheWindow) {
  auto d = make_device("bess", kBess + "soc_init = 0.8999\neta_charge = 1\n");  // soc_max 0.9
  auto s = d.dev->status(d.t)[0];
  // 0.0001 x 300 kWh in 30 s = 3.6 kW.
  EXPECT_NEAR(s.p_max_kw, 3.6, 1e-9);
  EXPECT_TRUE(s.controllable_p);
  EXPECT_TRUE(s.controllable_q);
  EXPECT_DOUBLE_EQ(s.s_max_kva, 150.0);
}

TEST(Bess, ConverterCircleLimitsReactivePower) {
  auto d = make_device("bess", kBess);
  d.set({{120.0, 120.0}});
  PhasePower p = d.step(5);
  EXPECT_NEAR(p.p_total_kw(), 120.0, 1e-9);
  EXPECT_NEAR(p.q_total_kvar(), 90.0, 1e-9);  // sqrt(150^2 - 120^2)
  EXPECT_NEAR(p.p_kw[0], 40.0, 1e-9);        // balanced over three phases
}

TEST(Bess, RampLimitsTheChangeOfActivePower) {
  auto d = make_device("bess", kBess + "ramp_kw_per_s = 2\n");
  d.set({{100.0, kNaN}});
  EXPECT_NEAR(d.step(5).p_total_kw(), 10.0, 1e-12);
  EXPECT_NEAR(d.step(5).p_total_kw(), 20.0, 1e-12);
  auto s = d.dev->status(d.t)[0];
  EXPECT_NEAR(s.p_max_kw, 20.0 + 2 * 30, 1e-12);
  EXPECT_NEAR(s.p_min_kw, 20.0 - 2 * 30, 1e-12);
}

TEST(Bess, IdlesWithoutSetpointAndOnOnePhase) {
  auto d = make_device("bess", kBess, "b");
  EXPECT_EQ(d.step(5).p_total_kw(), 0.0);
  d.set({{9.0, kNaN}});
  PhasePower p = d.step(5);
  EXPECT_EQ(p.p_kw[0], 0.0);
  EXPECT_EQ(p.p_kw[1], 9.0);
  EXPECT_EQ(p.p_kw[2], 0.0);
}

TEST(Bess, InconsistentParametersNameTheKey) {
  try {
    make_device("bess", kBess + "soc_min = 0.9\nsoc_max = 0.2\n");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("test.toml:4: test.toml (plugin bess): soc_min: must be below soc_max"),
              std::string::npos) << e.what();
  }
}

}  // namespace
