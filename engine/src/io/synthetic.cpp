#include "evgrid/io/synthetic.hpp"

#include <algorithm>
#include <cmath>

#include "evgrid/errors.hpp"

namespace evgrid::io {

double Rng::uniform() { return static_cast<double>(g_() >> 11) * 0x1.0p-53; }

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u1 = 0;
  while (u1 <= 0) u1 = uniform();
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * M_PI * u2);
  has_spare_ = true;
  return r * std::cos(2.0 * M_PI * u2);
}

int Rng::poisson(double mean) {
  if (!(mean >= 0) || mean > 700) throw Error("poisson mean must be in [0, 700], got " + std::to_string(mean));
  const double l = std::exp(-mean);
  int k = 0;
  double p = 1;
  do {
    ++k;
    p *= uniform();
  } while (p > l);
  return k - 1;
}

std::size_t Rng::index(std::size_t n) {
  return std::min(n - 1, static_cast<std::size_t>(uniform() * static_cast<double>(n)));
}

bool is_weekend(double t, int offset_min) {
  const double local = t + offset_min * 60.0;
  const auto days = static_cast<std::int64_t>(std::floor(local / 86400.0));
  const unsigned wd = weekday_from_days(days);
  return wd == 0 || wd == 6;
}

namespace {

double smoothstep(double x, double a, double b) {
  if (x <= a) return 0;
  if (x >= b) return 1;
  return 0.5 - 0.5 * std::cos(M_PI * (x - a) / (b - a));
}

double local_hour(double t, int offset_min) {
  double local = t + offset_min * 60.0;
  double h = std::fmod(local, 86400.0) / 3600.0;
  return h < 0 ? h + 24 : h;
}

double local_midnight(double t, int offset_min) {
  const double local = t + offset_min * 60.0;
  return std::floor(local / 86400.0) * 86400.0 - offset_min * 60.0;
}

/// Appends one day's sessions in arrival order, numbered on from the sessions already there.
void append_day(std::vector<EvSession>& out, std::vector<EvSession>& today, const std::string& station) {
  std::sort(today.begin(), today.end(), [](const EvSession& a, const EvSession& b) { return a.arrival_s < b.arrival_s; });
  for (EvSession& s : today) {
    s.session_id = station + "-" + std::to_string(out.size() + 1);
    out.push_back(std::move(s));
  }
}
}  // namespace

TimeSeries synth_office_load(double start_s, int days, const OfficeLoadOptions& o) {
  if (days < 1) throw Error("synth_office_load: days must be >= 1");
  if (!(o.peak_kw > 0) || o.base_fraction < 0 || o.base_fraction > 1 || o.weekend_fraction < 0 ||
      o.power_factor <= 0 || o.power_factor > 1 || !(o.step_s > 0) || o.ramp_h <= 0 ||
      o.departure_h - o.arrival_h < o.ramp_h) {
    throw Error("synth_office_load: inconsistent options (peak_kw > 0, fractions in [0, 1], "
                "0 < power_factor <= 1, step_s > 0, departure_h - arrival_h >= ramp_h expected)");
  }
  Rng rng(o.seed);
  const auto n = static_cast<std::size_t>(std::llround(days * 86400.0 / o.step_s)) + 1;
  std::vector<double> t(n), p(n), q(n);
  const double a = std::exp(-o.step_s / o.noise_tau_s);
  const double sd = o.noise_fraction * o.peak_kw;
  double x = sd * rng.normal();
  const double qf = std::sqrt(1 - o.power_factor * o.power_factor) / o.power_factor;
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = start_s + static_cast<double>(i) * o.step_s;
    const double h = local_hour(t[i], o.utc_offset_min);
    const bool we = is_weekend(t[i], o.utc_offset_min);
    const double plateau = o.peak_kw * (we ? o.weekend_fraction : 1.0);
    const double base = o.peak_kw * o.base_fraction;
    const double occ = smoothstep(h, o.arrival_h - o.ramp_h / 2, o.arrival_h + o.ramp_h / 2) *
                       (1 - smoothstep(h, o.departure_h - o.ramp_h / 2, o.departure_h + o.ramp_h / 2));
    const double lunch = we ? 0.0 : o.lunch_dip * std::exp(-std::pow((h - 12.5) / 0.6, 2));
    const double mean = base + std::max(0.0, plateau - base) * occ * (1 - lunch);
    if (i > 0) x = a * x + std::sqrt(1 - a * a) * sd * rng.normal();
    p[i] = std::max(0.0, mean + x);
    q[i] = p[i] * qf;
  }
  return TimeSeries(std::move(t), {"p_kw", "q_kvar"}, {std::move(p), std::move(q)},
                    Extrapolation::error, "synthetic office load");
}

std::vector<EvSession> resample_sessions(const std::vector<EvSession>& rec, double start_s,
                                         int days, const SessionResampleOptions& o) {
  if (rec.empty()) throw Error("resample_sessions: no recorded sessions to sample from");
  // Recorded sessions by day type, and the number of recorded days of each type.
  std::vector<const EvSession*> pool[2];
  std::vector<std::int64_t> seen[2];
  for (const EvSession& s : rec) {
    const int w = is_weekend(s.arrival_s, o.utc_offset_min) ? 1 : 0;
    pool[w].push_back(&s);
    seen[w].push_back(static_cast<std::int64_t>(std::floor((s.arrival_s + o.utc_offset_min * 60.0) / 86400.0)));
  }
  // Days of each type spanned by the record (first to last session date), for the mean count.
  double first = rec.front().arrival_s, last = rec.front().arrival_s;
  for (const EvSession& s : rec) {
    first = std::min(first, s.arrival_s);
    last = std::max(last, s.arrival_s);
  }
  double ndays[2] = {0, 0};
  for (double d = local_midnight(first, o.utc_offset_min); d <= last; d += 86400.0) {
    ndays[is_weekend(d + 43200.0, o.utc_offset_min) ? 1 : 0] += 1;
  }
  double mean[2];
  for (int w = 0; w < 2; ++w) mean[w] = ndays[w] > 0 ? static_cast<double>(pool[w].size()) / ndays[w] : 0.0;
  mean[0] *= o.weekday_scale;
  mean[1] *= o.weekend_scale;

  Rng rng(o.seed);
  std::vector<EvSession> out;
  for (int d = 0; d < days; ++d) {
    const double day0 = local_midnight(start_s + d * 86400.0 + 43200.0, o.utc_offset_min);
    const int w = is_weekend(day0 + 43200.0, o.utc_offset_min) ? 1 : 0;
    if (pool[w].empty()) continue;
    const int n = rng.poisson(mean[w]);
    std::vector<EvSession> today;
    for (int i = 0; i < n; ++i) {
      const EvSession& src = *pool[w][rng.index(pool[w].size())];
      EvSession s = src;
      const double tod = src.arrival_s - local_midnight(src.arrival_s, o.utc_offset_min);
      const double stay = src.departure_s - src.arrival_s;
      s.arrival_s = day0 + std::round(std::clamp(tod + rng.uniform(-o.jitter_s, o.jitter_s), 0.0, 86399.0));
      s.departure_s = s.arrival_s + stay;
      s.station = o.station;
      if (!o.keep_plug) s.plug.clear();
      today.push_back(s);
    }
    append_day(out, today, o.station);
  }
  return out;
}

namespace {
/// The on-board charger's phases: above 7.4 kW it is three-phase (one phase carries at most
/// 32 A x 230 V), below 4.14 kW single-phase (three phases at the 6 A pilot minimum of IEC
/// 61851-1 already draw 4.14 kW, so such an EV could never charge); in between the draw decides.
int obc_phases(double kw, bool single) {
  if (kw > 7.4 + 1e-9) return 3;
  if (kw < 4.14) return 1;
  return single ? 1 : 3;
}
}  // namespace

std::vector<EvSession> synth_commuter_sessions(double start_s, int days, const CommuterOptions& o) {
  if (o.capacities_kwh.empty() || o.max_kw.empty()) throw Error("synth_commuter_sessions: empty capacity or power list");
  Rng rng(o.seed);
  std::vector<EvSession> out;
  for (int d = 0; d < days; ++d) {
    const double day0 = local_midnight(start_s + d * 86400.0 + 43200.0, o.utc_offset_min);
    if (is_weekend(day0 + 43200.0, o.utc_offset_min)) continue;
    const int n = rng.poisson(o.sessions_per_weekday);
    std::vector<EvSession> today;
    for (int i = 0; i < n; ++i) {
      EvSession s;
      s.station = o.station;
      const double arr_h = std::clamp(rng.normal(o.arrival_h, o.arrival_sd_h), 5.0, 12.0);
      const double stay_h = std::clamp(rng.normal(o.stay_h, o.stay_sd_h), o.min_stay_h, o.max_stay_h);
      s.arrival_s = day0 + std::round(arr_h * 3600.0 / 60.0) * 60.0;
      s.departure_s = s.arrival_s + std::round(stay_h * 3600.0 / 60.0) * 60.0;
      s.soc_arrival = std::round(rng.uniform(o.soc_min, o.soc_max) * 1000.0) / 1000.0;
      s.soc_target = std::round(rng.uniform(o.target_min, o.target_max) * 1000.0) / 1000.0;
      s.capacity_kwh = o.capacities_kwh[rng.index(o.capacities_kwh.size())];
      s.max_kw = o.max_kw[rng.index(o.max_kw.size())];
      s.ev_phases = obc_phases(s.max_kw, rng.uniform() < o.single_phase_share);
      today.push_back(s);
    }
    append_day(out, today, o.station);
  }
  return out;
}


std::vector<EvSession> synth_residential_sessions(double start_s, int days, const ResidentialOptions& o) {
  if (o.capacities_kwh.empty() || o.max_kw.empty()) throw Error("synth_residential_sessions: empty capacity or power list");
  if (!(o.plug_in_probability >= 0 && o.plug_in_probability <= 1))
    throw Error("synth_residential_sessions: plug_in_probability must be in [0, 1]");
  if (o.arrival_min_h > o.arrival_max_h || o.departure_min_h > o.departure_max_h || o.soc_min > o.soc_max ||
      o.target_min > o.target_max)
    throw Error("synth_residential_sessions: a lower bound is above its upper bound");
  Rng rng(o.seed);
  std::vector<EvSession> out;
  for (int d = 0; d < days; ++d) {
    const double day0 = local_midnight(start_s + d * 86400.0 + 43200.0, o.utc_offset_min);
    std::vector<EvSession> today;
    // Draw every variate whether or not the EV plugs in, so that one day's draw does not shift
    // the next day's.
    const bool plugs_in = rng.uniform() < o.plug_in_probability;
    const double arr_h = std::clamp(rng.normal(o.arrival_h, o.arrival_sd_h), o.arrival_min_h, o.arrival_max_h);
    const double dep_h = std::clamp(rng.normal(o.departure_h, o.departure_sd_h), o.departure_min_h, o.departure_max_h);
    const double soc = rng.uniform(o.soc_min, o.soc_max), target = rng.uniform(o.target_min, o.target_max);
    const double cap = o.capacities_kwh[rng.index(o.capacities_kwh.size())];
    const double kw = o.max_kw[rng.index(o.max_kw.size())];
    const bool single = rng.uniform() < o.single_phase_share;
    if (!plugs_in) continue;
    EvSession s;
    s.station = o.station;
    s.arrival_s = day0 + std::round(arr_h * 60.0) * 60.0;
    s.departure_s = day0 + 86400.0 + std::round(dep_h * 60.0) * 60.0;
    s.soc_arrival = std::round(soc * 1000.0) / 1000.0;
    s.soc_target = std::max(s.soc_arrival, std::round(target * 1000.0) / 1000.0);
    s.capacity_kwh = cap;
    s.max_kw = kw;
    s.ev_phases = obc_phases(kw, single);
    today.push_back(s);
    append_day(out, today, o.station);
  }
  return out;
}

}  // namespace evgrid::io
