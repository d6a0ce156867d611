// evgrid/plan/ensemble.hpp — the day-ahead forecast ensemble of a forecast scenario: the scenario
// (the run's grid and devices on day-ahead forecast traces, no control, batteries idle) run once
// per member, and the GCP power of each member averaged over each dispatch period. Shared by
// `evgrid plan` and the `robust_plan` planner (docs/planning.md).
//
// Member m runs the scenario with seed `sc.seed + m` (every plugin instance's seed is derived from
// it: EV sessions resampled from data differ between members); nothing else changes. Units: kW,
// load convention (> 0 import); periods of sc.dispatch_period_s from sc.start_s, stamped with
// their start.
//
// Library evgrid_plan (linked by `evgrid` and by robust_plan). Failure modes: a member run that
// fails throws its evgrid::Error (RunError, InputError); a cache folder that cannot be created or
// written, or a cache file that does not read back, is an evgrid::InputError naming it.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "evgrid/engine/scenario.hpp"
#include "evgrid/plan/offset.hpp"

namespace evgrid::plan {

struct Ensemble {
  double start_s = 0.0;      ///< UTC s, the first period's start
  double period_s = 300.0;   ///< dispatch period, s
  int utc_offset_min = 0;    ///< for the time stamps written
  /// Columns of `means`: "p_kw" (the GCP power), then "<device>.p_kw", "<device>.q_kvar" of
  /// every device (timeseries.csv order). Only "p_kw" for an ensemble read from a cache file.
  std::vector<std::string> names;
  /// means[period][column]: the mean over the members of each column's period mean.
  std::vector<std::vector<double>> means;
  /// members[m][period]: member m's GCP power, period means, kW.
  std::vector<std::vector<double>> members;
  std::size_t periods() const { return means.size(); }
};

/// Runs `sc` once per member (members >= 1), outputs and counterfactual off. Throws
/// std::invalid_argument for members < 1.
Ensemble run_ensemble(const Scenario& sc, int members);

/// Writes `time,member_0,…,member_{N−1}`, one row per period (the format robust_plan's
/// `members` parameter reads), numbers in the shortest text that reads back exactly.
void write_members_csv(const std::filesystem::path& path, const Ensemble& e, const std::string& comment = "");

/// The cache key of run_ensemble(sc, members): a 128-bit hash (32 hex digits) of everything the
/// ensemble depends on: the resolved scenario (clock, start, days, seed, every parameter, absolute
/// paths), the contents of its grid file, trace files, provided traces (their samples) and every
/// file a plugin parameter names, each plugin's name and version, and the member count. Not in
/// it: the code of evgrid itself beyond the plugins' versions (use a fresh cache folder after
/// changing the engine or a plugin without raising its version).
std::string ensemble_cache_key(const Scenario& sc, int members);

struct CachedEnsemble {
  Ensemble ensemble;               ///< names = {"p_kw"} and means of the GCP power only
  bool hit = false;                ///< read from the cache (false: computed, then written)
  std::filesystem::path file;      ///< cache_dir/ensemble-<key>.csv
};

/// run_ensemble through a cache: reads cache_dir/ensemble-<key>.csv if it exists, else runs the
/// ensemble and writes that file (to a temporary file first, then renamed: concurrent runs that
/// compute the same ensemble each write a complete file, and readers never see a partial one).
/// Creates cache_dir. The members read back are bit-identical to those computed.
CachedEnsemble run_ensemble_cached(const Scenario& sc, int members, const std::filesystem::path& cache_dir);

/// The scenario's storage devices (role Storage, whatever their plugin) as batteries for the
/// offset: each is created from its parameters and asked for its status at the run's start.
/// Throws evgrid::InputError naming the scenario and device for a status the offset cannot use.
std::vector<Battery> scenario_batteries(const Scenario& sc);

}  // namespace evgrid::plan
