// Planner plugin `robust_plan`: a day-ahead plan computed at the start of every simulated day
// from a forecast ensemble and the batteries' SoC measured then (docs/planning.md, "Planning
// every day"): the mean of the members' GCP power plus the robust BESS offset of evgrid plan.
#include <evgrid/io/time.hpp>
#include <evgrid/io/timeseries.hpp>
#include <evgrid/plan/offset.hpp>
#include <evgrid/sdk.hpp>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <cstdio>
#include <memory>
#include <string>

namespace {

namespace p = evgrid::param;

class RobustPlan final : public evgrid::Planner {
 public:
  static std::vector<evgrid::ParamSpec> parameters() {
    return {
        p::path("members", "Forecast ensemble: CSV time,member_0,member_1,... of GCP power per dispatch period (kW, load "
                           "convention, batteries idle), as written by `evgrid plan ... --members-csv`."),
        p::string("quantile", "auto", "",
                  "Scenarios the batteries must hold: auto (the widest of every member, q = 0.05, 0.10, ... that "
                  "fits), 0 (every member) or q in (0, 0.5) (the q and 1-q quantiles of the cumulative energy)."),
        p::string("scenarios", "envelope", "envelope|members",
                  "With quantile 0 (and the first try of auto): envelope = the lowest and highest cumulative energy "
                  "of the members in every period (a small LP); members = one scenario per member (a large LP)."),
        p::number("soc_target", "1", -1.0, -1.0, 1.0,
                  "Aggregate SoC the point forecast returns to at the day's end; -1: the batteries' aggregate SoC at "
                  "the start of the first simulated day."),
        p::number("soc_end_tol", "1", 0.02, 0.0, 0.99, "Allowed |SoC_end - target| of the point forecast."),
        p::number("offset_weight", "1/kWh", 1e-3, 0.0, 1e6, "Cost per kWh of |offset| (1 per kWh of worst margin)."),
        p::number("balance_weight", "1", 0.1, 0.0, 0.999, "Reward of the mean per-period SoC margin."),
        p::number("peak_weight", "1/kW", 0.01, 0.0, 1e6, "Cost per kW of the offset's peak |F|."),
    };
  }

  explicit RobustPlan(const evgrid::ParamSet& ps) : file_(ps.path("members")) {
    evgrid::io::TraceReadOptions o;
    series_ = std::make_unique<evgrid::io::TimeSeries>(evgrid::io::read_timeseries_csv(file_, o));
    for (std::size_t c = 0; c < series_->num_columns(); ++c)
      if (series_->column_names()[c].rfind("member_", 0) == 0) members_.push_back(c);
    if (members_.size() < 2)
      throw evgrid::InputError(file_, 1, "found " + std::to_string(members_.size()) +
                                             " member_<i> columns; expected at least 2 ensemble members");
    const std::string q = ps.string("quantile");
    if (q == "auto") {
      widest_ = true;
    } else {
      std::size_t used = 0;
      double v = NAN;
      try {
        v = std::stod(q, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != q.size() || !(v >= 0.0 && v < 0.5))
        ps.fail("quantile", "expected auto, 0 or a value in (0, 0.5); got '" + q + "'");
      options_.quantile = v;
    }
    options_.envelope = ps.string("scenarios") == "envelope";
    soc_target_ = ps.number("soc_target");
    options_.soc_end_tol = ps.number("soc_end_tol");
    options_.w_offset = ps.number("offset_weight");
    options_.w_balance = ps.number("balance_weight");
    options_.w_peak = ps.number("peak_weight");
  }

  void init(const evgrid::RunInfo& run) override { utc_offset_min_ = run.utc_offset_min; }

  void plan(const evgrid::PlannerInput& in, std::span<double> out) override {
    const std::string day = "day " + std::to_string(in.day_index) + " (" +
                            evgrid::io::format_iso8601(in.day_start_s, utc_offset_min_).substr(0, 10) + ")";
    // The day's rows of the ensemble.
    const auto& t = series_->times();
    std::vector<std::vector<double>> members(members_.size(), std::vector<double>(static_cast<std::size_t>(in.periods)));
    for (int y = 0; y < in.periods; ++y) {
      const double ty = in.day_start_s + y * in.period_s;
      auto it = std::lower_bound(t.begin(), t.end(), ty - 1e-6);
      if (it == t.end() || std::fabs(*it - ty) > 1e-6)
        throw evgrid::InputError(file_, 0,
                                 "no ensemble row for the dispatch period starting " +
                                     evgrid::io::format_iso8601(ty, utc_offset_min_) + " (" + day + ", period " + std::to_string(y) +
                                     "); expected one row per period, stamped with its start");
      const std::size_t row = static_cast<std::size_t>(it - t.begin());
      for (std::size_t m = 0; m < members_.size(); ++m)
        members[m][static_cast<std::size_t>(y)] = series_->values(members_[m])[row];
    }
    // The batteries, as measured now.
    std::vector<evgrid::plan::Battery> batteries;
    for (std::size_t d = 0; d < in.devices.size() && d < in.status.size(); ++d) {
      if (in.devices[d].role != evgrid::DeviceRole::Storage) continue;
      for (const evgrid::PointStatus& s : in.status[d]) {
        try {
          batteries.push_back(evgrid::plan::battery_from_status(in.devices[d].name, s));
        } catch (const std::invalid_argument& e) {
          throw evgrid::Error("robust_plan: " + day + ": " + e.what());
        }
      }
    }
    if (batteries.empty())
      throw evgrid::Error("robust_plan: the scenario has no storage device; expected at least one battery to plan with");
    const evgrid::plan::Battery agg = evgrid::plan::aggregate(batteries);
    if (first_soc_ < 0.0) first_soc_ = agg.soc_init;
    evgrid::plan::OffsetOptions o = options_;
    o.period_h = in.period_s / 3600.0;
    o.periods_per_day = in.periods;
    o.soc_target = soc_target_ >= 0.0 ? soc_target_ : first_soc_;
    evgrid::plan::OffsetResult r;
    try {
      r = widest_ ? evgrid::plan::robust_offset_widest(members, batteries, o) : evgrid::plan::robust_offset(members, batteries, o);
    } catch (const std::invalid_argument& e) {
      throw evgrid::Error("robust_plan: " + day + ": " + e.what());
    }
    if (!r.feasible)
      throw evgrid::Error("robust_plan: " + day + " (aggregate SoC " + std::to_string(agg.soc_init) + "): " + r.message);
    if (in.events != nullptr) {
      char line[400];
      std::snprintf(line, sizeof line,
                    "%s: quantiles %.2f-%.2f of %zu members (%d scenarios), worst margin %.1f kWh; aggregate SoC %.3f "
                    "at the start, point forecast %.3f at the end (target %.3f), envelope [%.3f, %.3f]",
                    day.c_str(), r.quantile, 1.0 - r.quantile, members.size(), r.scenarios, r.margin_kwh,
                    r.soc_start, r.soc_point.back(), r.soc_target,
                    *std::min_element(r.soc_low.begin(), r.soc_low.end()),
                    *std::max_element(r.soc_high.begin(), r.soc_high.end()));
      in.events->push_back({"plan", line});
    }
    for (int y = 0; y < in.periods; ++y) {
      double mean = 0.0;
      for (const auto& m : members) mean += m[static_cast<std::size_t>(y)];
      out[static_cast<std::size_t>(y)] = mean / static_cast<double>(members.size()) + r.offset_kw[static_cast<std::size_t>(y)];
    }
  }

 private:
  std::filesystem::path file_;
  std::unique_ptr<evgrid::io::TimeSeries> series_;
  std::vector<std::size_t> members_;
  evgrid::plan::OffsetOptions options_;
  bool widest_ = false;
  double soc_target_ = -1.0;
  double first_soc_ = -1.0;
  int utc_offset_min_ = 0;
};

}  // namespace

EVGRID_PLUGIN(RobustPlan, planner, "robust_plan", "1.0.0",
              "Day-ahead plan every day from a forecast ensemble and the measured battery SoC (robust BESS offset)")
