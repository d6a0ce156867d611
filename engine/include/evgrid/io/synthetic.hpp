// evgrid/io/synthetic.hpp — seeded synthetic traces where no measured data exists: office load
// profiles for weekdays and weekends, EV sessions sampled from a recorded set (the DESL EVCS1
// data) and commuter sessions for a workplace station.
//
// Every generator is deterministic: the same options and seed give bit-identical output on any
// machine (std::mt19937_64 with hand-written uniform and normal draws; no libstdc++
// distributions). Times are UTC seconds; day types (weekday / weekend) are decided on the local
// date at `utc_offset_min`. Units as everywhere: kW, kvar, kWh, SoC fractions.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "evgrid/io/sessions.hpp"
#include "evgrid/io/timeseries.hpp"

namespace evgrid::io {

/// A small deterministic random source (the generators' only randomness).
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  double uniform();                               ///< [0, 1)
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  double normal();                                ///< standard normal (Box-Muller)
  double normal(double mean, double sd) { return mean + sd * normal(); }
  int poisson(double mean);                       ///< Knuth's method (mean < ~700)
  std::size_t index(std::size_t n);               ///< uniform in [0, n)

 private:
  std::mt19937_64 g_;
  bool has_spare_ = false;
  double spare_ = 0;
};

/// Office building demand: a night/weekend base, an office-hours plateau with a lunch dip on
/// weekdays (reduced on weekends), and an AR(1) variation around it.
struct OfficeLoadOptions {
  double peak_kw = 20.0;            ///< weekday plateau
  double base_fraction = 0.3;       ///< night base as a fraction of the peak
  double weekend_fraction = 0.4;    ///< weekend plateau as a fraction of the peak
  double arrival_h = 8.0;           ///< local hour at the middle of the morning rise
  double departure_h = 18.0;        ///< local hour at the middle of the evening fall
  double ramp_h = 2.0;              ///< duration of each rise and fall
  double lunch_dip = 0.2;           ///< relative dip at 12:30
  double noise_fraction = 0.05;     ///< standard deviation of the variation, fraction of the peak
  double noise_tau_s = 600.0;       ///< correlation time of the variation
  double power_factor = 0.95;       ///< lagging
  double step_s = 60.0;             ///< sample spacing
  int utc_offset_min = 0;
  std::uint64_t seed = 1;
};

/// Columns p_kw and q_kvar (load convention) from start_s for `days` days, one sample past the
/// end so the last interval is covered. Throws evgrid::Error for inconsistent options.
TimeSeries synth_office_load(double start_s, int days, const OfficeLoadOptions& o);

/// Sessions resampled from a recorded set: each day gets Poisson(mean of the recorded days of
/// its type) sessions, each a copy of a random recorded session of the same day type, moved to
/// that day at its local time of arrival (plus a uniform jitter), keeping its stay, capacity,
/// SoC at arrival, SoC target and maximum power.
struct SessionResampleOptions {
  std::string station = "EVCS1";    ///< station of the generated sessions
  bool keep_plug = false;           ///< keep the recorded plug (false: any free plug)
  double jitter_s = 600.0;          ///< uniform arrival jitter, +- seconds
  double weekday_scale = 1.0;       ///< multiplies the mean number of sessions per weekday
  double weekend_scale = 1.0;
  int utc_offset_min = 0;           ///< day type and time of day (e.g. 120 for Swiss summer)
  std::uint64_t seed = 1;
};
std::vector<EvSession> resample_sessions(const std::vector<EvSession>& recorded, double start_s,
                                         int days, const SessionResampleOptions& o);

/// Commuters at a workplace station: weekdays only, arrival ~ N(arrival_h, sd), stay ~ N(stay_h,
/// sd) clipped to [min_stay_h, max_stay_h], SoC at arrival ~ U[soc_min, soc_max], target ~
/// U[target_min, target_max], capacity and max power drawn from the lists, ev_phases 1 with
/// probability single_phase_share where the charger's power allows both (4.14-7.4 kW; above:
/// three-phase, below: single-phase).
struct CommuterOptions {
  std::string station = "EVCS2";
  double sessions_per_weekday = 4.0;   ///< Poisson mean
  double arrival_h = 8.25, arrival_sd_h = 0.6;
  double stay_h = 8.0, stay_sd_h = 1.0, min_stay_h = 3.0, max_stay_h = 10.0;
  double soc_min = 0.2, soc_max = 0.6;
  double target_min = 0.8, target_max = 1.0;
  std::vector<double> capacities_kwh = {40.0, 58.0, 64.0, 77.0};
  std::vector<double> max_kw = {7.4, 11.0, 11.0, 22.0};
  double single_phase_share = 0.2;
  int utc_offset_min = 0;
  std::uint64_t seed = 1;
};
std::vector<EvSession> synth_commuter_sessions(double start_s, int days, const CommuterOptions& o);

/// Home charging: one EV per home charger, every day (weekends included) plugged in with
/// probability `plug_in_probability`, arriving in the evening ~ N(arrival_h, arrival_sd_h)
/// clamped to [arrival_min_h, arrival_max_h] local time, leaving the next morning ~
/// N(departure_h, departure_sd_h) clamped to [departure_min_h, departure_max_h]; SoC at arrival
/// U[soc_min, soc_max], target U[target_min, target_max], capacity and on-board charger power
/// drawn from the lists, single-phase with probability single_phase_share where the power allows
/// both (4.14-7.4 kW; 11 kW is three-phase, 3.7 kW single-phase). The statistics are
/// ASSUMED, of the shape home-charging trials report (an evening plug-in peak, overnight stays):
/// docs/traces.md, "Residential sessions". Sessions are sorted and numbered per station.
struct ResidentialOptions {
  std::string station = "home";
  double plug_in_probability = 0.6;
  double arrival_h = 18.0, arrival_sd_h = 1.5, arrival_min_h = 14.0, arrival_max_h = 23.5;
  double departure_h = 7.5, departure_sd_h = 1.0, departure_min_h = 5.0, departure_max_h = 11.0;
  double soc_min = 0.2, soc_max = 0.6;
  double target_min = 0.8, target_max = 1.0;
  std::vector<double> capacities_kwh = {40.0, 58.0, 64.0, 77.0};
  std::vector<double> max_kw = {3.7, 7.4, 11.0};
  double single_phase_share = 0.4;
  int utc_offset_min = 0;
  std::uint64_t seed = 1;
};
/// Throws evgrid::Error for an empty list, a probability outside [0, 1] or inverted bounds.
std::vector<EvSession> synth_residential_sessions(double start_s, int days, const ResidentialOptions& o);

/// True if the local date of t (at the offset) is a Saturday or Sunday.
bool is_weekend(double t_utc, int utc_offset_min);

}  // namespace evgrid::io
