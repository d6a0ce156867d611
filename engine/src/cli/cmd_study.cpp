// `evgrid study run|run-task|report|slurm`: controller comparisons and Monte Carlo runs over many
// replicates, on this machine or a Slurm cluster (docs/studies.md).
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cctype>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../study/runner.hpp"
#include "../study/study.hpp"
#include "../study/summary.hpp"
#include "commands.hpp"
#include "evgrid/errors.hpp"

namespace fs = std::filesystem;

namespace evgrid::cli {

namespace {

std::string self_exe() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) fail("cannot find the evgrid executable (/proc/self/exe): " + ec.message(), 1);
  return p.string();
}

/// Loads the study, makes `out` absolute and goes to the study file's folder (relative paths of
/// `set` values are relative to it, for the runner and every run alike).
study::Study load_or_fail(const std::string& file, fs::path& out) {
  try {
    out = fs::absolute(out).lexically_normal();
    study::Study s = study::load_study(file);
    if (chdir(s.file.parent_path().c_str()) != 0) fail("cannot enter " + s.file.parent_path().string(), 1);
    return s;
  } catch (const Error& e) {
    fail(e.what(), 2);
  }
}

/// The study a prepared folder holds (its study-info.json), and into the study file's folder.
study::Study study_of_folder_or_fail(const fs::path& out) {
  try {
    study::Study s = study::study_of_output(out);
    if (chdir(s.file.parent_path().c_str()) != 0) fail("cannot enter " + s.file.parent_path().string(), 1);
    return s;
  } catch (const Error& e) {
    fail(e.what(), 2);
  }
}

/// The hashes of the given runs (the others ""), each resolved as `evgrid run` would.
std::vector<std::string> hashes_of(const study::Study& s, const std::vector<study::RunSpec>& runs,
                                   const std::vector<std::size_t>& only, const fs::path& out) {
  std::vector<std::string> h(runs.size());
  try {
    if (only.empty())
      h = study::resolve_all(s, runs, out);
    else
      for (std::size_t i : only) h[i] = study::scenario_hash(study::resolve(s, runs[i], out));
  } catch (const Error& e) {
    fail(e.what(), 2);
  }
  return h;
}

/// Takes DIR/study.lock (flock `mode`: LOCK_EX for `study run`, LOCK_SH for `run-task`), held
/// until the process ends and not inherited by the runs; else fails naming `holder`.
void lock_folder(const fs::path& out, int mode, const std::string& holder) {
  const int lock = open((out / "study.lock").c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (lock < 0 || flock(lock, mode | LOCK_NB) != 0)
    fail(holder + " works in " + out.string() + " (" + (out / "study.lock").string() +
             " is locked): wait for it or stop it", 2);
}

void remove_summary(const fs::path& out) {
  for (const char* f : {"summary.json", "summary.csv", "report.html"}) fs::remove(out / f);
}

int report(const study::Study& s, const fs::path& out) {
  std::string text;
  try {
    text = study::write_summary(s, out, EVGRID_VERSION);
  } catch (const Error& e) {
    fail(e.what(), 1);
  }
  std::printf("%s\n", study::summary_table(text).c_str());
  std::printf("summary: %s, %s; report: %s\n", (out / "summary.json").c_str(), (out / "summary.csv").c_str(),
              (out / "report.html").c_str());
  const auto j = nlohmann::json::parse(text);
  return j["study"]["complete"].get<bool>() ? 0 : 1;
}

}  // namespace

void register_study_command(CLI::App& app) {
  auto* study = app.add_subcommand("study", "Controller comparisons and Monte Carlo runs: many runs, statistics (docs/studies.md)");
  study->require_subcommand(1);

  {
    auto* cmd = study->add_subcommand("run", "Run every run of a study (resumable) and write its statistics");
    auto file = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto jobs = std::make_shared<int>(1);
    cmd->add_option("study", *file, "Study TOML file")->required();
    cmd->add_option("-o,--output", *out, "Study folder (runs/, summary.json, report.html)")->required();
    cmd->add_option("-j,--jobs", *jobs, "Runs at once (worker processes)")->check(CLI::Range(1, 1024));
    cmd->callback([=] {
      fs::path o = *out;
      const study::Study s = load_or_fail(*file, o);
      const auto runs = study::expand(s);
      std::fprintf(stderr, "study %s: checking %zu runs (%zu arms x %d replicates)\n", s.name.c_str(), runs.size(),
                   s.arms.size(), s.replicates);
      const auto hashes = hashes_of(s, runs, {}, o);
      // One `study run` per folder at a time (Slurm tasks share a folder but not runs; they take
      // no lock). Held until this process ends; not inherited by the runs.
      std::error_code ec;
      fs::create_directories(o, ec);
      lock_folder(o, LOCK_EX, "another evgrid study run");
      try {
        study::prepare_output(s, o, runs.size(), EVGRID_VERSION);
      } catch (const Error& e) {
        fail(e.what(), 2);
      }
      remove_summary(o);  // a summary of an earlier state must not pass for this one
      study::RunnerOptions ro;
      ro.jobs = *jobs;
      ro.exe = self_exe();
      ro.label = "study " + s.name;
      ro.version = EVGRID_VERSION;
      const study::RunnerResult r = study::run_runs(s, runs, hashes, o, ro);
      if (r.stopped) {
        std::fprintf(stderr, "study %s: stopped; no summary written (run the same command to resume)\n", s.name.c_str());
        throw CLI::RuntimeError(128 + r.signal);
      }
      const int code = report(s, o);
      if (code != 0) throw CLI::RuntimeError(code);
    });
  }
  {
    auto* cmd = study->add_subcommand("run-task", "Run one task's share of a prepared study (a Slurm array task)");
    auto dir = std::make_shared<std::string>();
    auto index = std::make_shared<int>(-1);
    auto tasks = std::make_shared<int>(1);
    auto jobs = std::make_shared<int>(1);
    cmd->add_option("dir", *dir, "Study folder prepared by `evgrid study slurm` (or `study run`)")->required();
    cmd->add_option("--index", *index, "This task's index, 0 .. tasks-1 (e.g. $SLURM_ARRAY_TASK_ID)")->required();
    cmd->add_option("--tasks", *tasks, "Number of tasks the runs are shared among (run i goes to task i mod tasks)")
        ->check(CLI::Range(1, 1000000));
    cmd->add_option("-j,--jobs", *jobs, "Runs at once in this task")->check(CLI::Range(1, 1024));
    cmd->callback([=] {
      if (*index < 0 || *index >= *tasks)
        fail("--index " + std::to_string(*index) + ": expected 0 .. " + std::to_string(*tasks - 1) + " (--tasks " +
                 std::to_string(*tasks) + ")", 2);
      const fs::path o = fs::absolute(*dir).lexically_normal();
      const study::Study s = study_of_folder_or_fail(o);
      const auto runs = study::expand(s);
      std::vector<std::size_t> only;
      for (std::size_t i = static_cast<std::size_t>(*index); i < runs.size(); i += static_cast<std::size_t>(*tasks))
        only.push_back(i);
      if (only.empty()) {
        std::fprintf(stderr, "study %s task %d/%d: no run (the study has %zu)\n", s.name.c_str(), *index, *tasks,
                     runs.size());
        return;
      }
      // Tasks share the folder (each its own runs); a `study run` there excludes them.
      lock_folder(o, LOCK_SH, "an evgrid study run");
      const auto hashes = hashes_of(s, runs, only, o);
      study::RunnerOptions ro;
      ro.jobs = *jobs;
      ro.exe = self_exe();
      ro.only = only;
      ro.version = EVGRID_VERSION;
      ro.label = "study " + s.name + " task " + std::to_string(*index) + "/" + std::to_string(*tasks);
      const study::RunnerResult r = study::run_runs(s, runs, hashes, o, ro);
      if (r.stopped) throw CLI::RuntimeError(128 + r.signal);
      if (r.failed > 0) throw CLI::RuntimeError(1);
    });
  }
  {
    auto* cmd = study->add_subcommand("report", "Statistics of a study folder: summary.json, summary.csv, report.html");
    auto dir = std::make_shared<std::string>();
    cmd->add_option("dir", *dir, "Study folder")->required();
    cmd->callback([=] {
      const fs::path o = fs::absolute(*dir).lexically_normal();
      const study::Study s = study_of_folder_or_fail(o);
      const int code = report(s, o);
      if (code != 0) throw CLI::RuntimeError(code);
    });
  }
  {
    auto* cmd = study->add_subcommand("slurm", "Prepare a study as a Slurm job array (and submit it)");
    auto file = std::make_shared<std::string>();
    auto out = std::make_shared<std::string>();
    auto tasks = std::make_shared<int>(0);
    auto partition = std::make_shared<std::string>();
    auto time = std::make_shared<std::string>();
    auto submit = std::make_shared<bool>(false);
    auto wait = std::make_shared<bool>(false);
    auto extra = std::make_shared<std::vector<std::string>>();
    auto per_task = std::make_shared<int>(1);
    cmd->add_option("study", *file, "Study TOML file")->required();
    cmd->add_option("-o,--output", *out, "Study folder (on a file system every node sees)")->required();
    cmd->add_option("--tasks", *tasks, "Array tasks (default: one per run)")->check(CLI::Range(1, 100000));
    cmd->add_option("--partition", *partition, "Slurm partition (#SBATCH --partition)");
    cmd->add_option("--time", *time, "Time limit of a task (#SBATCH --time, e.g. 02:00:00)");
    cmd->add_option("--jobs-per-task", *per_task, "Runs at once in a task (#SBATCH --cpus-per-task)")
        ->check(CLI::Range(1, 1024));
    cmd->add_option("--sbatch", *extra, "A further #SBATCH option for both jobs, e.g. --sbatch=--mem=4G (repeatable)")
        ->type_name("OPTION");
    cmd->add_flag("--submit", *submit, "Submit the array, and the report job that runs after it (sbatch)");
    cmd->add_flag("--wait", *wait, "With --submit: wait until the report job ended (sbatch --wait)");
    cmd->callback([=] {
      // Values written into the job scripts: plain Slurm words only (no spaces, quotes, $ or `).
      auto plain = [](const std::string& opt, const std::string& v) {
        for (char c : v)
          if (!(std::isalnum(static_cast<unsigned char>(c)) || std::string("-_=:.,/+%@").find(c) != std::string::npos))
            fail(opt + " " + v + ": expected a Slurm value of letters, digits and - _ = : . , / + % @ (no spaces, quotes or $)", 2);
      };
      if (!partition->empty()) plain("--partition", *partition);
      if (!time->empty()) plain("--time", *time);
      for (const auto& e : *extra) {
        plain("--sbatch", e);
        if (e.rfind("--", 0) != 0) fail("--sbatch " + e + ": expected an sbatch option such as --mem=4G", 2);
      }
      fs::path o = *out;
      const study::Study s = load_or_fail(*file, o);
      const auto runs = study::expand(s);
      hashes_of(s, runs, {}, o);  // every run checked before anything is submitted
      try {
        study::prepare_output(s, o, runs.size(), EVGRID_VERSION);
      } catch (const Error& e) {
        fail(e.what(), 2);
      }
      remove_summary(o);
      const int k = *tasks > 0 ? std::min<int>(*tasks, static_cast<int>(runs.size())) : static_cast<int>(runs.size());
      if (*tasks > static_cast<int>(runs.size()))
        std::fprintf(stderr, "study %s: --tasks %d: the study has %zu runs, so %d tasks\n", s.name.c_str(), *tasks,
                     runs.size(), k);
      const fs::path dir = o / "slurm";
      fs::create_directories(dir);
      const std::string exe = self_exe();
      const auto& quote = study::shell_quote;
      auto header = [&](std::ostream& f, const std::string& job) {
        f << "#!/bin/bash\n# Written by `evgrid study slurm` for study " << s.name << " (" << s.file.string() << ").\n";
        f << "#SBATCH --job-name=" << job << "\n";
        if (!partition->empty()) f << "#SBATCH --partition=" << *partition << "\n";
        if (!time->empty()) f << "#SBATCH --time=" << *time << "\n";
        for (const auto& e : *extra) f << "#SBATCH " << e << "\n";
      };
      {
        std::ofstream f(dir / "study.sbatch");
        header(f, "evgrid-" + s.name);
        f << "#SBATCH --array=0-" << (k - 1) << "\n#SBATCH --cpus-per-task=" << *per_task << "\n#SBATCH --ntasks=1\n";
        f << "#SBATCH --output=" << (dir / "task-%a.out").string() << "\n";
        f << "# Task i runs the study's runs i, i+" << k << ", i+" << 2 * k
          << ", ... (resumable: a finished run is not run again).\n";
        f << "export SUMO_HOME=\"${SUMO_HOME:-/usr/share/sumo}\"\n";
        f << "exec " << quote(exe) << " study run-task " << quote(o.string())
          << " --index \"$SLURM_ARRAY_TASK_ID\" --tasks " << k << " --jobs \"${SLURM_CPUS_PER_TASK:-1}\"\n";
        if (!f.flush()) fail("cannot write " + (dir / "study.sbatch").string(), 1);
      }
      {
        std::ofstream f(dir / "report.sbatch");
        header(f, "evgrid-" + s.name + "-report");
        f << "#SBATCH --cpus-per-task=1\n#SBATCH --ntasks=1\n#SBATCH --output=" << (dir / "report.out").string() << "\n";
        f << "exec " << quote(exe) << " study report " << quote(o.string()) << "\n";
        if (!f.flush()) fail("cannot write " + (dir / "report.sbatch").string(), 1);
      }
      std::printf("study %s: %zu runs in %d array tasks: %s (then %s)\n", s.name.c_str(), runs.size(), k,
                  (dir / "study.sbatch").c_str(), (dir / "report.sbatch").c_str());
      if (!*submit) {
        std::printf("submit with: jid=$(sbatch --parsable %s) && sbatch --dependency=afterany:$jid %s\n",
                    (dir / "study.sbatch").c_str(), (dir / "report.sbatch").c_str());
        return;
      }
      auto sbatch = [&](const std::string& args) {
        const std::string cmdline = "sbatch --parsable " + args;
        FILE* p = popen(cmdline.c_str(), "r");
        if (p == nullptr) fail("cannot run sbatch", 1);
        char buf[256] = {0};
        std::string outp;
        while (std::fgets(buf, sizeof buf, p) != nullptr) outp += buf;
        const int rc = pclose(p);
        if (rc != 0) fail("`" + cmdline + "` failed (exit " + std::to_string(WEXITSTATUS(rc)) + "): " + outp, 1);
        while (!outp.empty() && (outp.back() == '\n' || outp.back() == '\r')) outp.pop_back();
        return outp.substr(0, outp.find(';'));
      };
      const std::string array = sbatch(quote((dir / "study.sbatch").string()));
      std::printf("submitted array job %s\n", array.c_str());
      std::fflush(stdout);
      const std::string rep = sbatch(std::string(*wait ? "--wait " : "") + "--dependency=afterany:" + array + " " +
                                     quote((dir / "report.sbatch").string()));
      std::printf("report job %s %s (%s)\n", rep.c_str(), *wait ? "ended" : "submitted",
                  (dir / "report.out").c_str());
    });
  }
}

}  // namespace evgrid::cli
