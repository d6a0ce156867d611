#include <gtest/gtest.h>

#include <unistd.h>

#include "device_test_util.hpp"

using namespace evgrid;
using evgrid::test::kStart;
using evgrid::test::make_device;
using evgrid::test::write_temp;

namespace {

std::string at(double hours) {
  // Local times of the test day (+02:00).
  int m = static_cast<int>(hours * 60 + 0.5);
  char b[64];
  std::snprintf(b, sizeof b, "2023-05-15T%02d:%02d:00+02:00", m / 60, m % 60);
  return b;
}

std::string sessions(const std::vector<std::string>& rows) {
  std::string s = "session_id,station,plug,arrival,departure,capacity_kwh,soc_arrival,soc_target,max_kw,ev_phases\n";
  for (const auto& r : rows) s += r + "\n";
  return write_temp("sessions" + std::to_string(rows.size()) + std::to_string(std::hash<std::string>{}(s)) + ".csv", s);
}

std::string station(const std::string& sessions_file, const std::string& extra = "") {
  return "plugs = [{name = \"ccs1\", current = \"dc\", p_max_kw = 150},\n"
         "         {name = \"ccs2\", current = \"dc\", p_max_kw = 150},\n"
         "         {name = \"t2\", current = \"ac\", p_max_kw = 22, phases = 3}]\n"
         "station_p_max_kw = 172\nsessions = \"" + sessions_file + "\"\n" + extra;
}

TEST(Evcs, AnAcEvFollowsANewPilotCurrentAfterItsResponseDelay) {
  // One EV on the AC plug t2 (3 phases, 22 kW), charging at the most; then a lower pilot.
  auto f = sessions({"a,dev,t2," + at(0) + "," + at(6) + ",60,0.2,0.9,22,3"});
  auto d = make_device("evcs", station(f, "ac_response_delay_s = 3\n"));
  const double full = d.step(5).p_total_kw();
  ASSERT_GT(full, 20.0);
  const double low = 3 * 230.0 * 10.0 / 1000.0;  // 10 A on 3 phases
  d.set({Setpoint{}, Setpoint{}, Setpoint{low, kNaN}});
  // The next 5-s step: 3 s at the old current, 2 s at the new one.
  EXPECT_NEAR(d.step(5).p_total_kw(), (3 * full + 2 * low) / 5, 1e-6);
  EXPECT_NEAR(d.step(5).p_total_kw(), low, 1e-9);
  std::vector<double> ch(capability<IChannels>(*d.dev)->channels().size());
  capability<IChannels>(*d.dev)->channel_values(ch);
  EXPECT_NEAR(ch[8], low, 1e-12);  // t2.p_set_kw: the command it follows
  // Without a delay it follows at once; DC plugs always do.
  auto g = make_device("evcs", station(f, "ac_response_delay_s = 0\n"));
  g.step(5);
  g.set({Setpoint{}, Setpoint{}, Setpoint{low, kNaN}});
  EXPECT_NEAR(g.step(5).p_total_kw(), low, 1e-9);
}

TEST(Evcs, TaperMakesTheEvTakeLessThanItsSetpoint) {
  auto f = sessions({"a,dev,ccs1," + at(0) + "," + at(6) + ",50,0.7,1.0,100,3"});
  auto d = make_device("evcs", station(f, "taper_soc = 0.8\ncharge_efficiency = 1\n"));
  auto s = d.dev->status(d.t);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_TRUE(s[0].connected);
  EXPECT_DOUBLE_EQ(s[0].p_max_kw, 100.0);  // EV max below the plug rating
  EXPECT_FALSE(s[1].connected);
  d.set({{150.0, kNaN}, {}, {}});
  EXPECT_NEAR(d.step(5).p_total_kw(), 100.0, 1e-9);
  d.run_for(3 * 3600);
  s = d.dev->status(d.t);
  EXPECT_GT(s[0].soc, 0.95);
  EXPECT_LT(s[0].soc, 1.0);
  // In the taper the acceptance is 100 kW x (1 - soc) / 0.2.
  EXPECT_NEAR(s[0].p_max_kw, 100.0 * (1 - s[0].soc) / 0.2, 1e-9);
  EXPECT_LT(d.step(5).p_total_kw(), 25.0);
}

TEST(Evcs, EnergyDrawnEqualsStoredEnergyOverEfficiency) {
  auto f = sessions({"a,dev,ccs1," + at(0) + "," + at(1) + ",60,0.2,0.9,50,3"});
  auto d = make_device("evcs", station(f, "charge_efficiency = 0.9\n"));
  const double e = d.run_for(3600);
  auto recs = capability<ISessionLog>(*d.dev)->session_records();
  ASSERT_EQ(recs.size(), 1u);
  EXPECT_NEAR(recs[0].energy_kwh, e, 1e-9);
  EXPECT_NEAR((recs[0].soc_departure - 0.2) * 60.0, 0.9 * e, 1e-9);
}

TEST(Evcs, AcPlugsAreCommandedInWholeAmperesFrom6To32) {
  auto f = sessions({"a,dev,t2," + at(0) + "," + at(6) + ",60,0.2,0.9,22,3",
                     "b,dev,ccs1," + at(0) + "," + at(6) + ",60,0.2,0.9,50,3"});
  auto d = make_device("evcs", station(f, "ac_response_delay_s = 0\n"));
  // 3 phases x 230 V = 0.69 kW per ampere.
  d.set({{}, {}, {5.0, kNaN}});
  d.dev->status(d.t);
  EXPECT_NEAR(d.dev->status(d.t)[2].p_max_kw, 22 * 0.0 + 31 * 0.69, 1e-9);  // floor(22 / 0.69) = 31 A
  d.set({{0.0, kNaN}, {}, {5.0, kNaN}});
  EXPECT_NEAR(d.step(5).p_total_kw(), 7 * 0.69, 1e-9);  // 7.25 A -> 7 A
  d.set({{0.0, kNaN}, {}, {3.0, kNaN}});
  EXPECT_EQ(d.step(5).p_total_kw(), 0.0);  // 4.3 A: below 6 A the plug pauses
  d.set({{0.0, kNaN}, {}, {4.2, kNaN}});
  EXPECT_NEAR(d.step(5).p_total_kw(), 6 * 0.69, 1e-9);
}

TEST(Evcs, SinglePhaseEvLoadsOnePhaseOnly) {
  auto f = sessions({"a,dev,t2," + at(0) + "," + at(6) + ",40,0.2,0.9,11,1"});
  auto d = make_device("evcs", station(f));
  PhasePower p = d.step(5);
  // 32 A x 230 V on one phase: 7.36 kW (the EV's 11 kW is out of reach on one phase).
  EXPECT_NEAR(p.p_total_kw(), 7.36, 1e-9);
  EXPECT_EQ(std::count_if(p.p_kw.begin(), p.p_kw.end(), [](double x) { return x > 0; }), 1);
}

TEST(Evcs, NoMoreThanMaxActivePlugsDeliverFirstComeFirstServed) {
  auto f = sessions({"a,dev,ccs1," + at(0) + "," + at(1) + ",60,0.2,0.9,30,3",
                     "b,dev,ccs2," + at(0.1) + "," + at(3) + ",60,0.2,0.9,30,3",
                     "c,dev,t2," + at(0.2) + "," + at(3) + ",60,0.2,0.9,11,3"});
  auto d = make_device("evcs", station(f, "max_active_plugs = 2\n"));
  d.run_for(0.5 * 3600);
  auto s = d.dev->status(d.t);
  EXPECT_TRUE(s[0].connected && s[1].connected && s[2].connected);
  EXPECT_GT(s[0].p_max_kw, 0);
  EXPECT_GT(s[1].p_max_kw, 0);
  EXPECT_EQ(s[2].p_max_kw, 0.0);  // the third arrival waits for a slot
  std::vector<double> ch(capability<IChannels>(*d.dev)->channels().size());
  for (int i = 0; i < 500; ++i) {
    d.step(5);
    capability<IChannels>(*d.dev)->channel_values(ch);
    ASSERT_LE(ch.back(), 2.0) << "more than 2 plugs delivering at step " << i;
  }
  // After "a" left at 01:00, "c" gets the slot.
  EXPECT_GT(d.dev->status(d.t)[2].p_max_kw, 0.0);
  EXPECT_GT(ch[6], 0.0);  // t2.p_kw (each plug: p_kw, soc, p_set_kw)
}

TEST(Evcs, StationLimitIsSharedInArrivalOrder) {
  auto f = sessions({"a,dev,ccs1," + at(0) + "," + at(2) + ",100,0.1,0.9,150,3",
                     "b,dev,ccs2," + at(0) + "," + at(2) + ",100,0.1,0.9,150,3"});
  auto d = make_device("evcs", station(f));
  PhasePower p = d.step(5);
  EXPECT_NEAR(p.p_total_kw(), 172.0, 1e-9);
  std::vector<double> ch(capability<IChannels>(*d.dev)->channels().size());
  capability<IChannels>(*d.dev)->channel_values(ch);
  EXPECT_NEAR(ch[0], 150.0, 1e-9);  // ccs1.p_kw: first in the file, same arrival
  EXPECT_NEAR(ch[3], 22.0, 1e-9);   // ccs2.p_kw: what is left (each plug: p_kw, soc, p_set_kw)
}

TEST(Evcs, DepartureBeforeTheTargetIsRecordedAsUnmet) {
  auto f = sessions({"a,dev,ccs1," + at(0) + "," + at(0.25) + ",80,0.1,0.9,50,3"});
  auto d = make_device("evcs", station(f, "charge_efficiency = 1\n"));
  d.run_for(3600);
  auto r = capability<ISessionLog>(*d.dev)->session_records();
  ASSERT_EQ(r.size(), 1u);
  EXPECT_NEAR(r[0].energy_kwh, 12.5, 1e-9);
  EXPECT_NEAR(r[0].soc_departure, 0.1 + 12.5 / 80, 1e-12);
  EXPECT_FALSE(r[0].target_met);
  EXPECT_NEAR(r[0].unmet_kwh, (0.9 - r[0].soc_departure) * 80, 1e-9);
  EXPECT_EQ(r[0].plug, "ccs1");
  EXPECT_FALSE(d.dev->status(d.t)[0].connected);
}

TEST(Evcs, AnEvFindingNoFreePlugIsNotServed) {
  auto f = sessions({"a,dev,," + at(0) + "," + at(2) + ",60,0.2,0.9,30,3",
                     "b,dev,," + at(0) + "," + at(2) + ",60,0.2,0.9,30,3",
                     "c,dev,," + at(0) + "," + at(2) + ",60,0.2,0.9,30,3",
                     "d,dev,," + at(0.5) + "," + at(2) + ",60,0.2,0.9,30,3"});
  auto d = make_device("evcs", station(f));
  d.run_for(3600);
  auto r = capability<ISessionLog>(*d.dev)->session_records();
  ASSERT_EQ(r.size(), 4u);
  EXPECT_EQ(r[0].plug, "ccs1");
  EXPECT_EQ(r[1].plug, "ccs2");
  EXPECT_EQ(r[2].plug, "t2");
  EXPECT_EQ(r[3].plug, "");
  EXPECT_EQ(r[3].note, "no free plug");
  EXPECT_EQ(r[3].energy_kwh, 0.0);
}

TEST(Evcs, ASessionForAnUnknownPlugIsAnError) {
  auto f = sessions({"a,dev,ccs9," + at(0) + "," + at(2) + ",60,0.2,0.9,30,3"});
  try {
    make_device("evcs", station(f));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("session 'a' asks for plug 'ccs9', which station 'dev' does not have (plugs: ccs1, ccs2, t2)"),
              std::string::npos) << e.what();
  }
}

TEST(Evcs, DeslSessionsAreImported) {
  auto d = make_device("evcs",
                       "plugs = [{name = \"CCS1\", current = \"dc\", p_max_kw = 150}, {name = \"CCS2\", current = \"dc\", p_max_kw = 150}]\n"
                       "station_p_max_kw = 172\nsessions_format = \"desl\"\nsessions = \"" EVGRID_SOURCE_DIR "/traces/desl-evcs1/sessions.csv\"\n",
                       "abc", "EVCS1");
  (void)d;
  // 2023-05-15 is covered by the DESL data: check that the day's sessions were taken.
  d.run_for(86400.0, 30.0);
  auto r = capability<ISessionLog>(*d.dev)->session_records();
  EXPECT_GT(r.size(), 0u);
  for (const auto& s : r) {
    EXPECT_TRUE(s.plug == "CCS1" || s.plug == "CCS2" || !s.note.empty()) << s.session_id;
    EXPECT_GE(s.departure_s, kStart);
  }
}

TEST(Evcs, DefaultAcDelayIsTheStandardsFiveSecondsAndDcPlugsRampWhenAsked) {
  auto f = sessions({"a,dev,t2," + at(0) + "," + at(6) + ",60,0.2,0.9,22,3",
                     "b,dev,ccs1," + at(0) + "," + at(6) + ",60,0.2,0.9,150,3"});
  // Default: an AC EV keeps its old current for the whole first 5-s step after a new pilot.
  auto d = make_device("evcs", station(f));
  d.step(5);
  const double low = 3 * 230.0 * 10.0 / 1000.0;
  d.set({Setpoint{}, Setpoint{}, Setpoint{low, kNaN}});
  const double next = d.step(5).p_total_kw();
  const double after = d.step(5).p_total_kw();
  EXPECT_GT(next - after, 0.9 * (22.0 - low) * 0.9) << next << " then " << after;
  // DC ramp: 10 kW/s takes 0 -> 100 kW in 10 s, and back down as fast.
  auto r = make_device("evcs", station(f, "dc_ramp_kw_per_s = 10\nac_response_delay_s = 0\n"));
  r.set({Setpoint{100.0, kNaN}, Setpoint{}, Setpoint{0.0, kNaN}});
  EXPECT_NEAR(r.step(5).p_total_kw(), 50.0, 1e-9);
  EXPECT_NEAR(r.step(5).p_total_kw(), 100.0, 1e-9);
  EXPECT_NEAR(r.step(5).p_total_kw(), 100.0, 1e-9);
  r.set({Setpoint{0.0, kNaN}, Setpoint{}, Setpoint{0.0, kNaN}});
  EXPECT_NEAR(r.step(5).p_total_kw(), 50.0, 1e-9);
  EXPECT_NEAR(r.step(5).p_total_kw(), 0.0, 1e-9);
}

}  // namespace
