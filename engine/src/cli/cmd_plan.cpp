// `evgrid plan`: a day-ahead dispatch plan from a forecast run. It runs a scenario built on
// day-ahead forecast traces (uncontrolled, batteries idle) once per ensemble member, takes the
// mean GCP power of each dispatch period over the members as the point forecast of the
// prosumption, adds an offset profile and writes the plan as `time,p_kw,...` for the `csv_plan`
// planner, with each device's day-ahead forecast (period means) in further columns for the
// `dayahead_persistence` forecaster. Offsets: `--offset none` (plus an optional constant
// `--offset-kw`), or `--offset robust`: the BESS offset profile that keeps the batteries' stored
// energy inside their SoC window for the spread of the members and returns it to its target at
// the end of each day (evgrid/plan/offset.hpp, docs/planning.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "commands.hpp"
#include "evgrid/engine/plugin_host.hpp"
#include "evgrid/engine/simulation.hpp"
#include "evgrid/io/time.hpp"
#include "evgrid/plan/offset.hpp"

namespace evgrid::cli {

namespace {

/// Means per dispatch period of the GCP power and of every device's p and q.
class PeriodMeans final : public RunObserver {
 public:
  explicit PeriodMeans(const Scenario& sc) : sc_(sc) {}
  void on_start(const RunStart& s) override {
    member_.emplace_back();       // a new ensemble member
    if (!names_.empty()) return;  // later ensemble members: same layout
    // Columns: gcp.p_kw first, then <device>.p_kw and <device>.q_kvar.
    names_ = {"p_kw"};
    index_ = {0};
    for (std::size_t c = 0; c < s.columns.size(); ++c) {
      for (const DeviceDescription& d : s.devices) {
        if (s.columns[c] == d.name + ".p_kw" || s.columns[c] == d.name + ".q_kvar") {
          names_.push_back(s.columns[c]);
          index_.push_back(c);
        }
      }
    }
  }
  void on_physics_step(const PhysicsStepRecord& r) override {
    const auto y = static_cast<std::size_t>(std::floor((r.t_s - sc_.start_s) / sc_.dispatch_period_s + 1e-9));
    if (sum_.size() <= y) {
      sum_.resize(y + 1, std::vector<double>(index_.size(), 0.0));
      n_.resize(y + 1, 0);
    }
    for (std::size_t i = 0; i < index_.size(); ++i) sum_[y][i] += r.values[index_[i]];
    n_[y] += 1;
    auto& m = member_.back();
    if (m.size() <= y) m.resize(y + 1, {0.0, 0});
    m[y].first += r.values[index_[0]];
    m[y].second += 1;
  }
  /// The GCP power of each member, period means: [member][period].
  std::vector<std::vector<double>> member_gcp() const {
    std::vector<std::vector<double>> out;
    for (const auto& m : member_) {
      out.emplace_back();
      for (const auto& [sum, n] : m) out.back().push_back(sum / n);
    }
    return out;
  }
  const std::vector<std::string>& names() const { return names_; }
  double mean(std::size_t y, std::size_t col) const { return sum_[y][col] / n_[y]; }
  std::size_t periods() const { return sum_.size(); }

 private:
  const Scenario& sc_;
  std::vector<std::string> names_;
  std::vector<std::size_t> index_;
  std::vector<std::vector<double>> sum_;
  std::vector<int> n_;
  std::vector<std::vector<std::pair<double, int>>> member_;
};

/// The scenario's storage devices (role Storage, whatever their plugin) as batteries for the
/// offset: each is created from its parameters and asked for its status at the run's start.
std::vector<plan::Battery> scenario_batteries(const Scenario& sc) {
  std::vector<plan::Battery> out;
  const RunInfo run = run_info_of(sc);
  for (const DeviceSpec& d : sc.devices) {
    if (d.ref.library->role() != DeviceRole::Storage) continue;
    auto dev = PluginHost::create<Device>(d.ref.library, d.ref.params);
    dev->init(run, DeviceDescription{d.name, DeviceRole::Storage, d.ref.library->name(), d.bus, d.phases});
    for (const PointStatus& st : dev->status(sc.start_s)) {
      try {
        out.push_back(plan::battery_from_status(d.name, st));
      } catch (const std::invalid_argument& e) {
        fail(sc.file.string() + ": [devices." + d.name + "]: " + e.what(), 2);
      }
    }
  }
  return out;
}

}  // namespace

void register_plan_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plan", "Day-ahead dispatch plan from a forecast scenario (for csv_plan)");
  auto file = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto offset = std::make_shared<double>(0.0);
  auto members = std::make_shared<int>(1);
  auto mode = std::make_shared<std::string>("none");
  auto soc_target = std::make_shared<double>(-1.0);
  auto soc_tol = std::make_shared<double>(0.02);
  auto quantile_s = std::make_shared<std::string>("0");
  auto w_offset = std::make_shared<double>(1e-3);
  auto w_balance = std::make_shared<double>(0.1);
  auto w_peak = std::make_shared<double>(0.01);
  auto lossless = std::make_shared<bool>(false);
  auto envelope = std::make_shared<bool>(false);
  auto members_csv = std::make_shared<std::string>();
  cmd->add_option("forecast_scenario", *file, "Scenario on day-ahead forecast traces")->required();
  cmd->add_option("-o,--output", *out, "Plan CSV to write")->required();
  cmd->add_option("--offset", *mode,
                  "BESS offset profile: none (the point forecast, plus --offset-kw) or robust (keeps every "
                  "member's SoC inside the window of the scenario's bess devices, returns it to --soc-target)")
      ->check(CLI::IsMember({"none", "robust"}));
  cmd->add_option("--offset-kw", *offset, "--offset none: a constant added to every period, kW");
  cmd->add_option("--members", *members, "Ensemble: run the forecast scenario with seeds seed .. seed+N-1 and average")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--soc-target", *soc_target,
                  "--offset robust: aggregate SoC at the end of each day for the point forecast (default: the "
                  "batteries' initial SoC)");
  cmd->add_option("--soc-end-tol", *soc_tol, "--offset robust: allowed |SoC_end - target|, fraction (default 0.02)");
  cmd->add_option("--quantile", *quantile_s,
                  "--offset robust: 0 = every member must fit (default); q in (0, 0.5): the q and 1-q quantiles of "
                  "the members' cumulative energy must fit; auto: the widest of 0, 0.05, 0.10, ... that fits");
  cmd->add_option("--offset-weight", *w_offset,
                  "--offset robust: cost per kWh of |offset| against 1 per kWh of SoC margin (default 1e-3)");
  cmd->add_option("--balance-weight", *w_balance,
                  "--offset robust: reward of the mean per-period SoC margin against 1 for the worst one (default 0.1)");
  cmd->add_option("--peak-weight", *w_peak,
                  "--offset robust: cost per kW of the offset's peak |F| against 1 per kWh of SoC margin (default 0.01)");
  cmd->add_flag("--lossless", *lossless, "--offset robust: neglect the batteries' efficiencies (eta = 1)");
  cmd->add_flag("--envelope", *envelope,
                "--offset robust: with quantile 0, the envelope of the members' cumulative energy (2 scenarios) "
                "instead of every member (one scenario each: a large LP for many members or days)");
  cmd->add_option("--members-csv", *members_csv,
                  "Also write every member's GCP power (period means, kW) to this CSV: time,member_0,...");
  cmd->callback([=] {
    Scenario sc;  // NOLINT: seed changed per member below
    try {
      sc = load_scenario(*file);
    } catch (const Error& e) {
      fail(e.what(), 2);
    }
    const bool robust = *mode == "robust";
    auto quantile = std::make_shared<double>(0.0);
    std::vector<plan::Battery> batteries;
    if (robust) {
      if (*offset != 0.0) fail("--offset-kw: only with --offset none; --offset robust computes the offset", 2);
      if (*members < 2)
        fail("--members: --offset robust needs at least 2 ensemble members (their spread); got " +
                 std::to_string(*members), 2);
      if (!(*soc_tol >= 0.0 && *soc_tol < 1.0)) fail("--soc-end-tol: expected a fraction in [0, 1)", 2);
      if (*quantile_s != "auto") {
        std::size_t used = 0;
        try {
          *quantile = std::stod(*quantile_s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != quantile_s->size() || !(*quantile >= 0.0 && *quantile < 0.5))
          fail("--quantile: expected 0, a value in (0, 0.5) or auto; got '" + *quantile_s + "'", 2);
      }
      if (!(*w_offset >= 0.0) || !std::isfinite(*w_offset)) fail("--offset-weight: expected a number >= 0", 2);
      if (!(*w_balance >= 0.0 && *w_balance < 1.0)) fail("--balance-weight: expected a number in [0, 1)", 2);
      if (!(*w_peak >= 0.0) || !std::isfinite(*w_peak)) fail("--peak-weight: expected a number >= 0", 2);
      if (*soc_target >= 0.0 && *soc_target > 1.0) fail("--soc-target: expected a SoC fraction in [0, 1]", 2);
      batteries = scenario_batteries(sc);
      if (batteries.empty())
        fail(sc.file.string() + ": --offset robust needs the batteries: expected at least one device of role "
             "storage (e.g. plugin = \"bess\"; its declared capacity, SoC window, initial SoC, efficiencies and "
             "power rating are used; the uncontrolled forecast run leaves it idle)", 2);
    } else if (*soc_target >= 0.0 || *quantile_s != "0" || *lossless || *envelope) {
      fail("--soc-target, --quantile, --lossless and --envelope: only with --offset robust", 2);
    }
    // One forecast run per ensemble member (seeded devices such as resampled EV sessions differ
    // between members); the plan is the mean over the members.
    PeriodMeans pm(sc);
    const std::uint64_t seed0 = sc.seed;
    for (int k = 0; k < *members; ++k) {
      sc.seed = seed0 + static_cast<std::uint64_t>(k);
      try {
        Simulation sim(sc);
        sim.add_observer(&pm);
        RunOptions ro;
        ro.write_outputs = false;
        ro.no_control_counterfactual = false;
        sim.run(ro);
      } catch (const Error& e) {
        fail(e.what(), 1);
      }
    }
    if (!members_csv->empty()) {
      const auto mg = pm.member_gcp();
      std::ofstream mf(*members_csv);
      mf << "time";
      for (std::size_t k = 0; k < mg.size(); ++k) mf << ",member_" << k;
      mf << "\n";
      char b[32];
      for (std::size_t y = 0; y < pm.periods(); ++y) {
        mf << io::format_iso8601(sc.start_s + static_cast<double>(y) * sc.dispatch_period_s, sc.utc_offset_min);
        for (const auto& m : mg) {
          std::snprintf(b, sizeof b, ",%.4f", y < m.size() ? m[y] : NAN);
          mf << b;
        }
        mf << "\n";
      }
      if (!mf) fail("--members-csv: cannot write " + *members_csv);
    }
    std::vector<double> add(pm.periods(), *offset);
    plan::OffsetResult res;
    if (robust) {
      plan::OffsetOptions o;
      o.period_h = sc.dispatch_period_s / 3600.0;
      o.periods_per_day = static_cast<int>(86400.0 / sc.dispatch_period_s + 0.5);
      o.soc_target = *soc_target;
      o.soc_end_tol = *soc_tol;
      o.quantile = *quantile;
      o.w_offset = *w_offset;
      o.w_balance = *w_balance;
      o.w_peak = *w_peak;
      o.efficiencies = !*lossless;
      o.envelope = *envelope;
      try {
        res = *quantile_s == "auto" ? plan::robust_offset_widest(pm.member_gcp(), batteries, o)
                                    : plan::robust_offset(pm.member_gcp(), batteries, o);
      } catch (const std::invalid_argument& e) {
        fail(std::string("--offset robust: ") + e.what(), 2);
      }
      if (!res.feasible) fail("--offset robust: " + res.message + "; no plan written", 3);
      add = res.offset_kw;
      std::printf("robust offset: quantile %.2f, %d scenarios, %zu batteries (%.0f kWh, %.0f kW), %s; point-forecast SoC %.3f -> "
                  "%.3f (target %.3f), envelope [%.3f, %.3f] in window [%.3f, %.3f]\n",
                  res.quantile, res.scenarios, batteries.size(), plan::aggregate(batteries).capacity_kwh, res.p_max_kw,
                  res.message.c_str(), res.soc_start, res.soc_point.back(), res.soc_target,
                  *std::min_element(res.soc_low.begin(), res.soc_low.end()),
                  *std::max_element(res.soc_high.begin(), res.soc_high.end()), res.soc_min, res.soc_max);
    }
    std::ofstream f(*out);
    f << "# day-ahead dispatch plan: evgrid plan " << *file << " --members " << *members << " --offset " << *mode;
    if (robust) {
      f << " --soc-end-tol " << *soc_tol << " --quantile " << *quantile_s << " (used " << res.quantile << ")"
        << " --offset-weight " << *w_offset << " --balance-weight " << *w_balance << " --peak-weight " << *w_peak
        << (*lossless ? " --lossless" : "") << (*envelope ? " --envelope" : "");
      if (*soc_target >= 0.0) f << " --soc-target " << *soc_target;
    } else {
      f << " --offset-kw " << *offset;
    }
    f << "\n# p_kw: the plan (mean forecast GCP power per dispatch period plus the offset), kW,"
         " load convention; <device>.p_kw/q_kvar: the devices' day-ahead forecasts, period means";
    if (robust)
      f << "\n# plan.offset_kw: the BESS offset; plan.soc_point/soc_low/soc_high: the batteries' aggregate SoC at the"
           " period's end for the point forecast and the lowest/highest over the forecast scenarios";
    f << "\ntime";
    for (const std::string& n : pm.names()) f << "," << n;
    if (robust) f << ",plan.offset_kw,plan.soc_point,plan.soc_low,plan.soc_high";
    f << "\n";
    char buf[48];
    for (std::size_t y = 0; y < pm.periods(); ++y) {
      f << io::format_iso8601(sc.start_s + static_cast<double>(y) * sc.dispatch_period_s, sc.utc_offset_min);
      for (std::size_t c = 0; c < pm.names().size(); ++c) {
        std::snprintf(buf, sizeof buf, ",%.4f", pm.mean(y, c) + (c == 0 ? add[y] : 0.0));
        f << buf;
      }
      if (robust) {
        std::snprintf(buf, sizeof buf, ",%.4f,%.5f,%.5f,%.5f", add[y], res.soc_point[y], res.soc_low[y],
                      res.soc_high[y]);
        f << buf;
      }
      f << "\n";
    }
    if (!f) fail("cannot write " + *out);
    std::printf("wrote %s: %zu dispatch periods\n", out->c_str(), pm.periods());
  });
}

}  // namespace evgrid::cli
