// The statistics of a study (`evgrid study report DIR`, also at the end of `study run`):
// DIR/summary.json, DIR/summary.csv and DIR/report.html (docs/studies.md).
//
// Metrics are the numeric leaves of every finished run's metrics.json under its sections
// (controller, no_control, improvement, ..., timing), as dotted keys, e.g.
// "controller.tracking.rmse_kw". Runs that did not finish (failed, interrupted, pending) are
// counted, never averaged. Timing metrics ("timing.*" and "*.solver.*_ms": wall-clock times
// that differ between two runs of the same scenario) are kept apart from the deterministic ones,
// so the deterministic part of summary.json is the same for any --jobs, order or machine.
//
// summary.json:
//   {"study": {"name", "replicates", "seed", "baseline", "arms": [...], "evgrid_version", "runs": {"total",
//     "finished", "failed", "interrupted", "pending"}, "complete": bool},
//    "arms": {ARM: {"finished": n, "failed": n, "interrupted": n, "pending": n,
//                   "metrics": {KEY: {"n", "mean", "std", "median", "ci95": [lo, hi]}},
//                   "timing": {KEY: {... the same}}}},
//    "paired": {ARM: {KEY: {"n", "mean_diff", "ci95": [lo, hi], "p_value"}}}}
// "paired" holds every arm but the baseline, against the baseline, over the replicates that
// finished in both (deterministic metrics only). Undefined values (n < 2) are null.
#pragma once

#include <filesystem>
#include <string>

#include "study.hpp"

namespace evgrid::study {

/// True for a wall-clock metric key (kept apart from the deterministic ones).
bool is_timing_metric(const std::string& key);

/// Computes the statistics of the study's runs in `out` and writes summary.json, summary.csv,
/// runs.csv (one row per run: arm, replicate, seed, start, status, every deterministic metric)
/// and report.html there; `version` (the evgrid that wrote it) goes into summary.json's
/// "study". Returns the summary.json text.
std::string write_summary(const Study& s, const std::filesystem::path& out, const std::string& version = "");

/// A markdown table of the headline metrics (mean [95 % CI] per arm; with a baseline, the paired
/// mean difference and p-value of the tracking RMSE) from a summary.json text, for the terminal.
std::string summary_table(const std::string& summary_json);

}  // namespace evgrid::study
