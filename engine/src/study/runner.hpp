// The study runner: every run of a study (or one Slurm task's share of them) as an `evgrid run`
// child process in its run directory, N at a time, resumable and interruptible.
//
// Each run DIR/runs/<arm>/<replicate>/ gets, besides what `evgrid run` writes:
//   run.log         the child's stdout and stderr;
//   study-run.json  {"arm", "replicate", "seed", "start", "hash", "evgrid_version", "status", "exit_code" | "signal",
//                    "wall_s", "cpu_s", "max_rss_mb" (the child's peak resident memory), "error",
//                    "command"} written by the runner when the child ended.
// A run counts as finished when its metrics.json says "status": "finished" and its
// scenario.toml is the resolved scenario the study expects now (same hash): a run of an older
// version of the study (another parameter, seed, base file) is redone, a finished one is never
// run twice. A run that is started again has its folder emptied first, so nothing of an earlier
// attempt can pass for its result.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "study.hpp"

namespace evgrid::study {

/// The resolved scenario hash of every run (same order as expand()); with `check`, every run is
/// also set up as `evgrid validate` does (resolve()): throws InputError (study file and arm
/// named) before anything runs.
std::vector<std::string> resolve_all(const Study& s, const std::vector<RunSpec>& runs, const std::filesystem::path& out,
                                     bool check = true);

/// "finished" (metrics.json finished and scenario.toml of hash `hash`), else "failed" /
/// "interrupted" (as study-run.json records it) or "pending" (never ended here).
std::string run_status(const std::filesystem::path& out, const RunSpec& r, const std::string& hash);

/// Writes DIR/study.toml (the study's text) and DIR/study-info.json (the study file's absolute
/// path, name, number of runs, the evgrid version) for `run-task` and `report`. Refuses
/// (InputError) a folder that holds another study (another name).
void prepare_output(const Study& s, const std::filesystem::path& out, std::size_t runs, const std::string& version = "");

/// The study a folder holds: its copy DIR/study.toml, read as if it were at the study file's
/// place (study-info.json), so the folder needs neither the study file nor its current version.
/// Throws InputError.
Study study_of_output(const std::filesystem::path& out);

struct RunnerOptions {
  int jobs = 1;
  std::string exe;                    ///< the evgrid executable the children run
  /// Only these runs (indices into expand()); empty = all.
  std::vector<std::size_t> only;
  std::string label = "study";        ///< prefix of the progress lines
  std::string version;                ///< recorded in study-run.json (evgrid_version)
};

struct RunnerResult {
  std::size_t total = 0, skipped = 0, finished = 0, failed = 0, interrupted = 0;
  bool stopped = false;               ///< SIGINT/SIGTERM arrived: not every run was done
  int signal = 0;
};

/// Runs every run that is not finished. A child that fails is recorded (study-run.json, status
/// "failed", its error) and does not stop the others. On SIGINT or SIGTERM the children get
/// SIGTERM, the runner waits for them and returns with `stopped` (finished runs are kept).
RunnerResult run_runs(const Study& s, const std::vector<RunSpec>& runs, const std::vector<std::string>& hashes,
                      const std::filesystem::path& out, const RunnerOptions& o);

}  // namespace evgrid::study
