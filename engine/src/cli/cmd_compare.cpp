// `evgrid compare RUN_DIR...`: one markdown table of the finished runs' metrics (metrics.json),
// a row per run: tracking (5-min RMSE, AEE, MAE and their factors against the run's own no-control
// counterfactual), EV energy unmet, grid violations and extremes in the AC ground truth, solver
// failures and the controller's compute time per control step (wall clock: a noisy measure;
// benchmarks/ has the controlled ones). A run that did not finish is refused, never shown as a row.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "commands.hpp"

namespace evgrid::cli {

namespace {

double num(const nlohmann::json& j, std::initializer_list<const char*> path) {
  const nlohmann::json* p = &j;
  for (const char* k : path) {
    if (!p->is_object() || !p->contains(k)) return NAN;
    p = &(*p)[k];
  }
  return p->is_number() ? p->get<double>() : NAN;
}

std::string fmt(double v, const char* f) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

}  // namespace

void register_compare_command(CLI::App& app) {
  auto dirs = std::make_shared<std::vector<std::string>>();
  auto* c = app.add_subcommand("compare", "Markdown table of finished runs' metrics (controllers side by side)");
  c->add_option("runs", *dirs, "Run directories (each with metrics.json)")->required();
  c->callback([dirs] {
    std::vector<nlohmann::json> all;
    for (const std::string& d : *dirs) {
      const std::filesystem::path f = std::filesystem::path(d) / "metrics.json";
      std::ifstream in(f);
      if (!in) fail("compare: " + f.string() + ": cannot open (not a run directory?)", 2);
      try {
        all.push_back(nlohmann::json::parse(in));
      } catch (const std::exception& e) {
        fail("compare: " + f.string() + ": not valid JSON: " + e.what(), 2);
      }
      if (all.back().value("status", "") != "finished")
        fail("compare: " + f.string() + ": status is '" + all.back().value("status", "") + "'; expected a finished run", 2);
    }
    std::printf("| run | scenario | controller | RMSE, kW | AEE, kWh | MAE, kW | factors (RMSE / AEE / MAE) | EV unmet, kWh (open: short) | "
                "V viol. (node-steps) | V min / max, pu | I viol. (line-steps) | max loading | solver failures | controller median / p99, ms |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (std::size_t r = 0; r < dirs->size(); ++r) {
      const std::string& d = (*dirs)[r];
      const nlohmann::json& m = all[r];
      const auto& ct = m["controller"];
      // EV energy unmet by the sessions that departed; the open ones' shortfall apart.
      auto ev_cell = [&](const nlohmann::json& x) {
        std::string s = fmt(num(x, {"ev", "unmet_kwh"}), "%.2f");
        const double open = num(x, {"ev", "open"});
        if (open > 0) s += " (" + fmt(open, "%.0f") + ": " + fmt(num(x, {"ev", "open_short_kwh"}), "%.1f") + ")";
        return s;
      };
      auto factor = [&](const char* k) {
        const double a = num(ct, {"tracking", k}), b = num(m, {"no_control", "tracking", k});
        return std::isnan(b) || !(a > 0) ? std::string("-") : fmt(b / a, "%.0fx");
      };
      std::printf("| %s | %s | %s | %s | %s | %s | %s / %s / %s | %s | %s | %s / %s | %s | %s | %s | %s / %s |\n",
                  std::filesystem::path(d).filename().string().c_str(), m.value("name", "").c_str(),
                  m.value("controller_plugin", "").c_str(), fmt(num(ct, {"tracking", "rmse_kw"}), "%.3f").c_str(),
                  fmt(num(ct, {"tracking", "aee_kwh"}), "%.2f").c_str(), fmt(num(ct, {"tracking", "mae_kw"}), "%.2f").c_str(),
                  factor("rmse_kw").c_str(), factor("aee_kwh").c_str(), factor("mae_kw").c_str(),
                  ev_cell(ct).c_str(), fmt(num(ct, {"grid", "voltage_violations"}), "%.0f").c_str(),
                  fmt(num(ct, {"grid", "v_min_pu"}), "%.3f").c_str(), fmt(num(ct, {"grid", "v_max_pu"}), "%.3f").c_str(),
                  fmt(num(ct, {"grid", "current_violations"}), "%.0f").c_str(), fmt(num(ct, {"grid", "max_loading"}), "%.3f").c_str(),
                  fmt(num(ct, {"solver", "failures"}), "%.0f").c_str(), fmt(num(m, {"timing", "controller_median_ms"}), "%.4f").c_str(),
                  fmt(num(m, {"timing", "controller_p99_ms"}), "%.4f").c_str());
    }
  });
}

}  // namespace evgrid::cli
