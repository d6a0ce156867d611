#include <gtest/gtest.h>

#include <cmath>

#include "evgrid/errors.hpp"
#include "evgrid/io/desl.hpp"
#include "evgrid/io/synthetic.hpp"

using namespace evgrid::io;

namespace {

const double kMonday = 1684101600.0;  // 2023-05-15T00:00:00+02:00

TEST(SynthOfficeLoad, IsDeterministicAndFollowsTheDayTypes) {
  OfficeLoadOptions o;
  o.utc_offset_min = 120;
  o.seed = 7;
  TimeSeries a = synth_office_load(kMonday, 7, o), b = synth_office_load(kMonday, 7, o);
  EXPECT_EQ(a.values(0), b.values(0));
  o.seed = 8;
  EXPECT_NE(synth_office_load(kMonday, 7, o).values(0), a.values(0));
  ASSERT_EQ(a.size(), 7u * 1440u + 1u);
  auto mean = [&](double day, double h0, double h1) { return a.mean_over(0, kMonday + day * 86400 + h0 * 3600, kMonday + day * 86400 + h1 * 3600); };
  EXPECT_NEAR(mean(0, 10, 12), 20.0, 2.0);      // Monday office hours: the peak
  EXPECT_NEAR(mean(0, 1, 5), 6.0, 1.5);         // night base 0.3 x 20
  EXPECT_NEAR(mean(5, 10, 12), 8.0, 1.5);       // Saturday: 0.4 x 20
  EXPECT_LT(mean(0, 12.3, 12.7), mean(0, 10, 11));  // lunch dip
  for (double q : a.values(1)) EXPECT_GE(q, 0.0);
  EXPECT_NEAR(a.values(1)[100] / a.values(0)[100], std::sqrt(1 - 0.95 * 0.95) / 0.95, 1e-12);
}

TEST(SynthOfficeLoad, RejectsInconsistentOptions) {
  OfficeLoadOptions o;
  o.power_factor = 0;
  EXPECT_THROW(synth_office_load(kMonday, 1, o), evgrid::Error);
}

TEST(ResampleSessions, MatchesTheRecordedDailyMeansAndIsDeterministic) {
  auto rec = import_desl_evcs1(EVGRID_SOURCE_DIR "/traces/desl-evcs1/sessions.csv").sessions;
  SessionResampleOptions o;
  o.utc_offset_min = 120;
  o.seed = 3;
  auto a = resample_sessions(rec, kMonday, 140, o);
  auto b = resample_sessions(rec, kMonday, 140, o);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].arrival_s, b[i].arrival_s);
  // The record's mean sessions per day, both day types together.
  double first = 1e300, last = -1e300;
  for (const auto& s : rec) {
    first = std::min(first, s.arrival_s);
    last = std::max(last, s.arrival_s);
  }
  const double per_day = static_cast<double>(rec.size()) / ((last - first) / 86400.0);
  EXPECT_NEAR(static_cast<double>(a.size()) / 140.0, per_day, 0.15 * per_day);
  for (const auto& s : a) {
    EXPECT_NO_THROW(validate_session(s));
    EXPECT_EQ(s.station, "EVCS1");
    EXPECT_TRUE(s.plug.empty());
    EXPECT_GE(s.arrival_s, kMonday);
  }
}

TEST(CommuterSessions, OnlyOnWeekdaysWithLongStays) {
  CommuterOptions o;
  o.utc_offset_min = 120;
  auto s = synth_commuter_sessions(kMonday, 14, o);
  ASSERT_GT(s.size(), 20u);
  for (const auto& e : s) {
    EXPECT_FALSE(is_weekend(e.arrival_s, 120)) << e.session_id;
    EXPECT_GE(e.departure_s - e.arrival_s, 3 * 3600.0);
    EXPECT_LE(e.departure_s - e.arrival_s, 10 * 3600.0);
    EXPECT_NO_THROW(validate_session(e));
  }
}

TEST(ResidentialSessions, EveningArrivalsOvernightStaysEveryDay) {
  ResidentialOptions o;
  o.utc_offset_min = 120;
  o.plug_in_probability = 0.6;
  const auto s = synth_residential_sessions(kMonday, 200, o);
  EXPECT_NEAR(static_cast<double>(s.size()) / 200.0, 0.6, 0.08);
  int weekend = 0, single = 0;
  double arr = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const auto& e = s[i];
    EXPECT_NO_THROW(validate_session(e));
    const double arr_h = std::fmod(e.arrival_s + 7200.0, 86400.0) / 3600.0, dep_h = std::fmod(e.departure_s + 7200.0, 86400.0) / 3600.0;
    EXPECT_GE(arr_h, 14.0 - 1e-9);
    EXPECT_LE(arr_h, 23.5 + 1e-9);
    EXPECT_GE(dep_h, 5.0 - 1e-9);
    EXPECT_LE(dep_h, 11.0 + 1e-9);
    EXPECT_GT(e.departure_s - e.arrival_s, 5.5 * 3600.0);  // overnight
    if (i > 0) {
      EXPECT_GE(e.arrival_s, s[i - 1].departure_s);  // one EV per home: no overlap
    }
    weekend += is_weekend(e.arrival_s, 120) ? 1 : 0;
    single += e.ev_phases == 1 ? 1 : 0;
    arr += arr_h;
  }
  EXPECT_GT(weekend, 30);  // every day, weekends included
  EXPECT_NEAR(arr / static_cast<double>(s.size()), 18.0, 0.3);
  EXPECT_NEAR(static_cast<double>(single) / static_cast<double>(s.size()), 0.4, 0.1);
  // Deterministic for a seed; another seed is another draw.
  EXPECT_EQ(synth_residential_sessions(kMonday, 10, o).front().arrival_s, s.front().arrival_s);
  o.seed = 2;
  EXPECT_NE(synth_residential_sessions(kMonday, 10, o).front().arrival_s, s.front().arrival_s);
  o.plug_in_probability = 1.5;
  EXPECT_THROW(synth_residential_sessions(kMonday, 1, o), evgrid::Error);
}

TEST(IsWeekend, UsesTheLocalDate) {
  EXPECT_FALSE(is_weekend(kMonday, 120));
  EXPECT_TRUE(is_weekend(kMonday - 1, 120));      // Sunday 23:59:59 local
  EXPECT_TRUE(is_weekend(kMonday - 1, 0));        // 2023-05-14T21:59:59Z is a Sunday in UTC too
  EXPECT_FALSE(is_weekend(kMonday + 5 * 86400 - 1, 120));  // Friday 23:59:59 local
  EXPECT_TRUE(is_weekend(kMonday + 5 * 86400 - 1, 180));   // ... which is Saturday at +03:00
}

}  // namespace
