#include "report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "evgrid/errors.hpp"

namespace evgrid {

namespace {

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b", "#17becf", "#7f7f7f"};

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

std::string num(double v, const char* fmt = "%g") {
  char b[32];
  std::snprintf(b, sizeof b, fmt, v);
  return b;
}

/// "Nice" tick step for a range.
double tick_step(double span) {
  if (!(span > 0)) return 1;
  const double raw = span / 6, p = std::pow(10.0, std::floor(std::log10(raw))), f = raw / p;
  return p * (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10);
}

std::string svg(const ReportPlot& pl) {
  const double W = 860, H = 300, L = 70, R = 160, T = 30, B = 45;
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const auto& s : pl.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  std::string o = "<svg xmlns='http://www.w3.org/2000/svg' width='" + num(W) + "' height='" + num(H) + "'>";
  o += "<text x='" + num(L) + "' y='18' font-size='14' font-weight='bold'>" + esc(pl.title) + "</text>";
  if (!(x1 > x0)) return o + "<text x='80' y='150'>no data</text></svg>";
  if (!(y1 > y0)) {
    y0 -= 1;
    y1 += 1;
  }
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto X = [&](double x) { return L + (x - x0) / (x1 - x0) * (W - L - R); };
  auto Y = [&](double y) { return H - B - (y - y0) / (y1 - y0) * (H - T - B); };
  o += "<rect x='" + num(L) + "' y='" + num(T) + "' width='" + num(W - L - R) + "' height='" + num(H - T - B) +
       "' fill='none' stroke='#999'/>";
  const double xs = tick_step(x1 - x0), ys = tick_step(y1 - y0);
  for (double x = std::ceil(x0 / xs) * xs; x <= x1 + 1e-9; x += xs) {
    o += "<line x1='" + num(X(x)) + "' x2='" + num(X(x)) + "' y1='" + num(T) + "' y2='" + num(H - B) + "' stroke='#eee'/>";
    o += "<text x='" + num(X(x)) + "' y='" + num(H - B + 15) + "' font-size='11' text-anchor='middle'>" + num(x) + "</text>";
  }
  for (double y = std::ceil(y0 / ys) * ys; y <= y1 + 1e-9; y += ys) {
    o += "<line x1='" + num(L) + "' x2='" + num(W - R) + "' y1='" + num(Y(y)) + "' y2='" + num(Y(y)) + "' stroke='#eee'/>";
    o += "<text x='" + num(L - 5) + "' y='" + num(Y(y) + 4) + "' font-size='11' text-anchor='end'>" + num(y) + "</text>";
  }
  o += "<text x='" + num((L + W - R) / 2) + "' y='" + num(H - 8) + "' font-size='12' text-anchor='middle'>" + esc(pl.x_label) + "</text>";
  o += "<text x='14' y='" + num((T + H - B) / 2) + "' font-size='12' text-anchor='middle' transform='rotate(-90 14 " +
       num((T + H - B) / 2) + ")'>" + esc(pl.y_label) + "</text>";
  for (std::size_t k = 0; k < pl.series.size(); ++k) {
    const auto& s = pl.series[k];
    const char* c = kColors[k % 8];
    std::string d;
    bool pen = false;
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.y[i])) {
        pen = false;
        continue;
      }
      if (pl.step && pen) d += "H" + num(X(s.x[i]), "%.1f");
      d += (pen ? "L" : "M") + num(X(s.x[i]), "%.1f") + "," + num(Y(s.y[i]), "%.1f");
      pen = true;
    }
    o += "<path d='" + d + "' fill='none' stroke='" + c + "' stroke-width='1.3'/>";
    o += "<line x1='" + num(W - R + 10) + "' x2='" + num(W - R + 30) + "' y1='" + num(T + 12 + 16 * k) + "' y2='" +
         num(T + 12 + 16 * k) + "' stroke='" + c + "' stroke-width='2'/>";
    o += "<text x='" + num(W - R + 34) + "' y='" + num(T + 16 + 16 * k) + "' font-size='11'>" + esc(s.name) + "</text>";
  }
  return o + "</svg>";
}

}  // namespace

}  // namespace evgrid

#include <nlohmann/json.hpp>

#include "evgrid/engine/scenario.hpp"
#include "evgrid/engine/simulation.hpp"

namespace evgrid {

std::vector<std::vector<std::string>> metrics_table(const std::string& text) {
  const nlohmann::json m = nlohmann::json::parse(text);
  const bool nc = m.contains("no_control");
  std::vector<std::vector<std::string>> t;
  t.push_back({"metric", m.value("controller_plugin", "controller")});
  if (nc) t[0].push_back("no control");
  const bool ncp = m.contains("no_control_paper");
  if (ncp) t[0].push_back("no control (paper)");
  auto row = [&](const char* label, const char* sect, const char* key, const char* fmt) {
    auto get = [&](const char* who) -> std::string {
      if (!m.contains(who) || !m[who].contains(sect) || !m[who][sect].contains(key) || m[who][sect][key].is_null()) return "-";
      // Solve times of a run without an optimizer: none, not zero.
      if (std::string(sect) == "solver" && std::string(key) != "failures" && m[who][sect].value("solves", 0) == 0) return "-";
      return num(m[who][sect][key].get<double>(), fmt);
    };
    t.push_back({label, get("controller")});
    if (nc) t.back().push_back(get("no_control"));
    if (ncp) t.back().push_back(get("no_control_paper"));
  };
  row("tracking RMSE (5-min), kW", "tracking", "rmse_kw", "%.3f");
  row("tracking AEE, kWh", "tracking", "aee_kwh", "%.3f");
  row("tracking MAE (5-min), kW", "tracking", "mae_kw", "%.3f");
  row("tracking RMSE (control step), kW", "tracking_30s", "rmse_kw", "%.3f");
  row("tracking MAE (control step), kW", "tracking_30s", "mae_kw", "%.3f");
  row("EV sessions", "ev", "sessions", "%.0f");
  row("EV sessions departed in the run", "ev", "departed", "%.0f");
  row("  of them meeting their target", "ev", "target_met", "%.0f");
  row("  their energy unmet, kWh", "ev", "unmet_kwh", "%.2f");
  row("EV sessions open at the end", "ev", "open", "%.0f");
  row("  their energy short of target, kWh", "ev", "open_short_kwh", "%.2f");
  row("BESS SoC min", "bess", "soc_min", "%.3f");
  row("BESS SoC max", "bess", "soc_max", "%.3f");
  row("BESS throughput, kWh", "bess", "throughput_kwh", "%.1f");
  row("voltage violations (node-steps)", "grid", "voltage_violations", "%.0f");
  row("current violations (line-steps)", "grid", "current_violations", "%.0f");
  row("linearization error max, pu", "grid", "linearization_error_max_pu", "%.2e");
  row("estimation error GCP (RMS), kW", "estimation", "p0_rmse_kw", "%.3f");
  row("estimation error voltage (RMS), pu", "estimation", "v_rmse_pu", "%.2e");
  row("GCP energy, kWh", "energy", "gcp_kwh", "%.2f");
  row("grid losses, kWh", "energy", "losses_kwh", "%.2f");
  row("setpoints clipped", "actuation", "clippings", "%.0f");
  row("solver median, ms", "solver", "median_ms", "%.3f");
  row("solver p99, ms", "solver", "p99_ms", "%.3f");
  row("solver failures", "solver", "failures", "%.0f");
  return t;
}

void write_html_report(const std::filesystem::path& file, const std::string& title,
                       const std::vector<std::vector<std::string>>& table,
                       const std::vector<ReportPlot>& plots) {
  std::string h = "<!DOCTYPE html><html><head><meta charset='utf-8'><title>" + esc(title) +
                  "</title><style>body{font-family:sans-serif;margin:24px}table{border-collapse:collapse}"
                  "td,th{border:1px solid #ccc;padding:3px 10px;text-align:right}td:first-child,th:first-child"
                  "{text-align:left}</style></head><body><h1>" + esc(title) + "</h1><table>";
  for (std::size_t r = 0; r < table.size(); ++r) {
    h += "<tr>";
    for (const std::string& c : table[r]) h += (r == 0 ? "<th>" : "<td>") + esc(c) + (r == 0 ? "</th>" : "</td>");
    h += "</tr>";
  }
  h += "</table>";
  for (const ReportPlot& p : plots) h += "<p>" + svg(p) + "</p>";
  h += "</body></html>\n";
  std::ofstream f(file, std::ios::binary);
  f << h;
  if (!f) throw RunError("cannot write " + file.string());
}

void ReportObserver::on_start(const RunStart& s) {
  devices_.assign(s.devices.begin(), s.devices.end());
  start_s_ = s.scenario->start_s;
  period_s_ = s.scenario->dispatch_period_s;
  pending_ = false;
  t_h_.clear();
  p_.assign(devices_.size(), {});
  soc_.assign(devices_.size(), {});
  last_p_.assign(devices_.size(), 0.0);
}

void ReportObserver::push_power() {
  if (!pending_) return;
  for (std::size_t d = 0; d < devices_.size(); ++d) p_[d].push_back(last_p_[d]);
  pending_ = false;
}

void ReportObserver::on_control_step(const ControlStepRecord& r) {
  push_power();  // the previous control step's power, at its last physics step
  t_h_.push_back((r.t_s - start_s_) / 3600.0);
  for (std::size_t d = 0; d < devices_.size(); ++d) {
    const auto& st = r.measured->devices[d];
    soc_[d].push_back(st.size() == 1 ? st[0].soc : kNaN);
  }
  pending_ = true;
}

void ReportObserver::on_physics_state(const PhysicsState& s) {
  for (std::size_t d = 0; d < devices_.size() && d < s.devices.size(); ++d) last_p_[d] = s.devices[d].p_total_kw();
}

void ReportObserver::on_end(const RunEnd&) { push_power(); }

void ReportObserver::write(const std::filesystem::path& file, const std::string& title, const std::string& controller_name,
                           const std::string& metrics_text, const MetricsObserver& run,
                           const MetricsObserver* nc) const {
  std::vector<ReportPlot> plots;
  const MetricsObserver::Periods& pr = run.periods();
  ReportPlot gcp{"GCP power against the dispatch plan (5-minute means)", "hours since start", "kW", {}, false};
  std::vector<double> th;
  for (std::size_t y = 0; y < pr.mean.size(); ++y) th.push_back((static_cast<double>(y) + 0.5) * period_s_ / 3600.0);
  gcp.series.push_back({"dispatch plan", th, pr.disp});
  gcp.series.push_back({controller_name, th, pr.mean});
  if (nc && nc != &run) gcp.series.push_back({"no control", th, nc->periods().mean});
  plots.push_back(gcp);
  ReportPlot cdf{"CDF of the absolute 5-minute tracking error", "|error|, kW", "probability", {}, false};
  auto add_cdf = [&](const std::string& name, std::vector<double> e) {
    for (double& x : e) x = std::fabs(x);
    std::sort(e.begin(), e.end());
    std::vector<double> p;
    for (std::size_t i = 0; i < e.size(); ++i) p.push_back(static_cast<double>(i + 1) / static_cast<double>(e.size()));
    cdf.series.push_back({name, e, p});
  };
  add_cdf(controller_name, pr.error);
  if (nc && nc != &run) add_cdf("no control", nc->periods().error);
  plots.push_back(cdf);
  ReportPlot soc{"State of charge", "hours since start", "SoC", {}, false};
  ReportPlot ev{"Charging stations", "hours since start", "kW", {}, false};
  ReportPlot bess{"Batteries", "hours since start", "kW", {}, false};
  ReportPlot other{"PV and loads", "hours since start", "kW (load convention)", {}, false};
  for (std::size_t d = 0; d < devices_.size(); ++d) {
    const DeviceRole role = devices_[d].role;
    ReportPlot& pl = role == DeviceRole::EvCharging ? ev : role == DeviceRole::Storage ? bess : other;
    pl.series.push_back({devices_[d].name, t_h_, p_[d]});
    if (role == DeviceRole::Storage) soc.series.push_back({devices_[d].name, t_h_, soc_[d]});
  }
  for (const ReportPlot* p : {&bess, &soc, &ev, &other})
    if (!p->series.empty()) plots.push_back(*p);
  write_html_report(file, title, metrics_table(metrics_text), plots);
}

}  // namespace evgrid
