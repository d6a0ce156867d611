#include "summary.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "evgrid/errors.hpp"
#include "files.hpp"
#include "runner.hpp"
#include "stats.hpp"

namespace fs = std::filesystem;
using nlohmann::json;

namespace evgrid::study {

using detail::read_text;
using detail::write_atomic;

namespace {


/// The sections of metrics.json whose numeric leaves are metrics (the run's descriptors,
/// e.g. seed, days, control_steps, are not).
const std::set<std::string> kSections = {"controller", "no_control", "improvement", "no_control_paper",
                                         "improvement_paper", "timing"};

void flatten(const json& j, const std::string& prefix, std::map<std::string, double>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) flatten(it.value(), prefix + "." + it.key(), out);
  } else if (j.is_number()) {
    out[prefix] = j.get<double>();
  }
}

struct ArmRuns {
  std::size_t finished = 0, failed = 0, interrupted = 0, pending = 0;
  /// Per replicate: its metrics (empty if it did not finish).
  std::vector<std::map<std::string, double>> metrics;
  std::vector<bool> ok;
  std::vector<double> abs_err;  ///< every 5-min |p0 - p_disp| of the finished runs, kW
};

json num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json describe_json(const std::vector<double>& x, std::uint64_t seed) {
  const Describe d = describe(x, seed);
  return {{"n", d.n}, {"mean", num(d.mean)}, {"std", num(d.std)}, {"median", num(d.median)},
          {"ci95", {num(d.ci_lo), num(d.ci_hi)}}};
}

/// The 5-min errors of a run (tracking_errors.csv, column error_kw).
void read_errors(const fs::path& file, std::vector<double>& out) {
  std::ifstream in(file);
  std::string line;
  if (!std::getline(in, line)) return;
  std::vector<std::string> head;
  {
    std::stringstream ss(line);
    std::string c;
    while (std::getline(ss, c, ',')) head.push_back(c);
  }
  const auto col = std::find(head.begin(), head.end(), "error_kw") - head.begin();
  if (col == static_cast<long>(head.size())) return;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string c;
    for (long i = 0; std::getline(ss, c, ','); ++i)
      if (i == col && !c.empty()) out.push_back(std::fabs(std::stod(c)));
  }
}

// ---------------------------------------------------------------------------------------------
// report.html

const char* kColors[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd",
                         "#8c564b", "#17becf", "#7f7f7f", "#e377c2", "#bcbd22"};

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string fmt(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return "–";
  char b[40];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  if (v.empty()) return NAN;
  const double h = q * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(h));
  return i + 1 < v.size() ? v[i] + (h - static_cast<double>(i)) * (v[i + 1] - v[i]) : v[i];
}

/// A y axis (linear, or log10 when every value is positive and they span > 2 decades).
struct Axis {
  bool log = false;
  double lo = 0, hi = 1;
  double map(double v, double px0, double px1) const {
    const double t = log ? (std::log10(v) - lo) / (hi - lo) : (v - lo) / (hi - lo);
    return px0 + t * (px1 - px0);
  }
};

Axis make_axis(const std::vector<double>& all) {
  Axis a;
  if (all.empty()) return a;
  const double mn = *std::min_element(all.begin(), all.end()), mx = *std::max_element(all.begin(), all.end());
  if (mn > 0 && mx / mn > 100) {
    a.log = true;
    a.lo = std::floor(std::log10(mn));
    a.hi = std::ceil(std::log10(mx));
    if (a.hi <= a.lo) a.hi = a.lo + 1;
    return a;
  }
  const double pad = mx > mn ? 0.05 * (mx - mn) : (mn != 0 ? 0.05 * std::fabs(mn) : 1);
  a.lo = mn - pad;
  a.hi = mx + pad;
  return a;
}

std::string axis_ticks(const Axis& a, double x0, double x1, double y0, double y1) {
  std::string o;
  std::vector<double> ticks;
  if (a.log) {
    for (double e = a.lo; e <= a.hi + 1e-9; e += 1) ticks.push_back(std::pow(10.0, e));
  } else {
    const double span = a.hi - a.lo, raw = span / 5, p = std::pow(10.0, std::floor(std::log10(raw))), f = raw / p;
    const double step = p * (f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10);
    for (double t = std::ceil(a.lo / step) * step; t <= a.hi + 1e-12; t += step) ticks.push_back(std::fabs(t) < step * 1e-9 ? 0 : t);
  }
  for (double t : ticks) {
    const double y = a.map(t, y0, y1);
    o += "<line x1='" + fmt(x0) + "' x2='" + fmt(x1) + "' y1='" + fmt(y) + "' y2='" + fmt(y) +
         "' stroke='#ddd'/><text x='" + fmt(x0 - 4) + "' y='" + fmt(y + 4) + "' text-anchor='end' font-size='11'>" +
         fmt(t, "%g") + "</text>";
  }
  return o;
}

std::string label_of(const std::string& k);

/// Box (quartiles, whiskers at min/max) and strip (every replicate) plot of one metric by arm,
/// with the mean and its 95 % CI.
std::string strip_plot(const std::string& key, const std::vector<std::string>& arms,
                       const std::vector<std::vector<double>>& values, const json& stats) {
  const double W = 120 + 90.0 * static_cast<double>(arms.size()), H = 300, x0 = 70, x1 = W - 20, y0 = 250, y1 = 30;
  std::vector<double> all;
  for (const auto& v : values) all.insert(all.end(), v.begin(), v.end());
  const Axis ax = make_axis(all);
  std::string o = "<svg class='strip' data-metric='" + esc(key) + "' xmlns='http://www.w3.org/2000/svg' width='" +
                  fmt(W) + "' height='" + fmt(H) + "'>";
  o += "<text x='" + fmt(x0) + "' y='18' font-size='13' font-weight='bold'>" + esc(label_of(key)) +
       (ax.log ? " (log scale)" : "") + "</text>";
  if (all.empty()) return o + "<text x='80' y='150'>no finished run</text></svg>";
  o += axis_ticks(ax, x0, x1, y0, y1);
  const double slot = (x1 - x0) / static_cast<double>(arms.size());
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const double cx = x0 + slot * (static_cast<double>(a) + 0.5);
    const std::string col = kColors[a % 10];
    o += "<text x='" + fmt(cx) + "' y='" + fmt(y0 + 18) + "' text-anchor='middle' font-size='11'>" + esc(arms[a]) + "</text>";
    const auto& v = values[a];
    if (v.empty()) continue;
    const double q1 = quantile(v, 0.25), q2 = quantile(v, 0.5), q3 = quantile(v, 0.75);
    const double mn = *std::min_element(v.begin(), v.end()), mx = *std::max_element(v.begin(), v.end());
    const double bw = std::min(40.0, slot * 0.5);
    auto Y = [&](double y) { return fmt(ax.map(y, y0, y1)); };
    o += "<line class='whisker' x1='" + fmt(cx) + "' x2='" + fmt(cx) + "' y1='" + Y(mn) + "' y2='" + Y(mx) +
         "' stroke='" + col + "'/>";
    o += "<rect class='box' x='" + fmt(cx - bw / 2) + "' width='" + fmt(bw) + "' y='" + Y(q3) + "' height='" +
         fmt(std::max(0.5, ax.map(q1, y0, y1) - ax.map(q3, y0, y1))) + "' fill='" + col +
         "' fill-opacity='0.15' stroke='" + col + "'/>";
    o += "<line x1='" + fmt(cx - bw / 2) + "' x2='" + fmt(cx + bw / 2) + "' y1='" + Y(q2) + "' y2='" + Y(q2) +
         "' stroke='" + col + "' stroke-width='2'/>";
    for (std::size_t i = 0; i < v.size(); ++i) {
      // Deterministic jitter: the replicate's position in a fixed pattern.
      const double jx = cx + bw * 0.8 * ((static_cast<double>((i * 37) % 17) / 16.0) - 0.5);
      o += "<circle class='pt' cx='" + fmt(jx) + "' cy='" + Y(v[i]) + "' r='2.5' fill='" + col + "' fill-opacity='0.7'/>";
    }
    const json& st = stats[arms[a]];
    if (st.contains("mean") && st["mean"].is_number() && st["ci95"][0].is_number() && st["ci95"][1].is_number() &&
        (!ax.log || (st["ci95"][0].get<double>() > 0))) {
      const double mx2 = cx + bw / 2 + 8;
      o += "<line class='ci' x1='" + fmt(mx2) + "' x2='" + fmt(mx2) + "' y1='" + Y(st["ci95"][0].get<double>()) +
           "' y2='" + Y(st["ci95"][1].get<double>()) + "' stroke='black' stroke-width='1.5'/>";
      o += "<rect x='" + fmt(mx2 - 2.5) + "' y='" + fmt(ax.map(st["mean"].get<double>(), y0, y1) - 2.5) +
           "' width='5' height='5' fill='black'><title>mean " + fmt(st["mean"].get<double>()) + ", 95 % CI [" +
           fmt(st["ci95"][0].get<double>()) + ", " + fmt(st["ci95"][1].get<double>()) + "]</title></rect>";
    }
  }
  return o + "</svg>";
}

/// Empirical CDF of the 5-min |tracking error| of every arm (pooled over its finished runs).
std::string cdf_plot(const std::vector<std::string>& arms, const std::vector<std::vector<double>>& errs) {
  const double W = 720, H = 360, x0 = 60, x1 = W - 170, y0 = 320, y1 = 30;
  std::vector<double> pos;
  for (const auto& e : errs)
    for (double v : e)
      if (v > 0) pos.push_back(v);
  std::string o = "<svg class='cdf' xmlns='http://www.w3.org/2000/svg' width='" + fmt(W) + "' height='" + fmt(H) + "'>";
  o += "<text x='" + fmt(x0) + "' y='18' font-size='13' font-weight='bold'>CDF of the 5-minute |p0 - p_disp| (kW, log scale)</text>";
  if (pos.empty()) return o + "<text x='80' y='150'>no finished run</text></svg>";
  double lo = std::floor(std::log10(*std::min_element(pos.begin(), pos.end())));
  double hi = std::ceil(std::log10(*std::max_element(pos.begin(), pos.end())));
  lo = std::max(lo, hi - 8);
  if (hi <= lo) hi = lo + 1;
  auto X = [&](double v) { return x0 + (std::log10(std::max(v, std::pow(10.0, lo))) - lo) / (hi - lo) * (x1 - x0); };
  for (double e = lo; e <= hi + 1e-9; e += 1) {
    const double x = X(std::pow(10.0, e));
    o += "<line x1='" + fmt(x) + "' x2='" + fmt(x) + "' y1='" + fmt(y0) + "' y2='" + fmt(y1) +
         "' stroke='#ddd'/><text x='" + fmt(x) + "' y='" + fmt(y0 + 16) + "' text-anchor='middle' font-size='11'>" +
         fmt(std::pow(10.0, e), "%g") + "</text>";
  }
  for (double p = 0; p <= 1.0001; p += 0.25) {
    const double y = y0 + p * (y1 - y0);
    o += "<line x1='" + fmt(x0) + "' x2='" + fmt(x1) + "' y1='" + fmt(y) + "' y2='" + fmt(y) +
         "' stroke='#ddd'/><text x='" + fmt(x0 - 4) + "' y='" + fmt(y + 4) + "' text-anchor='end' font-size='11'>" +
         fmt(p, "%g") + "</text>";
  }
  for (std::size_t a = 0; a < arms.size(); ++a) {
    std::vector<double> v = errs[a];
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    std::string pts;
    const std::size_t n = v.size(), step = std::max<std::size_t>(1, n / 400);
    for (std::size_t i = 0; i < n; i += step) {
      const double p = static_cast<double>(i + 1) / static_cast<double>(n);
      pts += fmt(X(v[i])) + "," + fmt(y0 + p * (y1 - y0)) + " ";
    }
    pts += fmt(X(v.back())) + "," + fmt(y1);
    // Dashes as well as colours: arms that track alike still show as separate lines.
    static const char* kDash[] = {"", "6,3", "2,2", "8,3,2,3"};
    const std::string dash = kDash[a % 4];
    o += "<polyline class='cdf-line' data-arm='" + esc(arms[a]) + "' fill='none' stroke='" + kColors[a % 10] +
         "' stroke-width='1.5'" + (dash.empty() ? "" : " stroke-dasharray='" + dash + "'") + " points='" + pts + "'/>";
    const double ly = y1 + 16 * static_cast<double>(a) + 10;
    o += "<line x1='" + fmt(x1 + 10) + "' x2='" + fmt(x1 + 30) + "' y1='" + fmt(ly) + "' y2='" + fmt(ly) +
         "' stroke='" + kColors[a % 10] + "' stroke-width='2'" + (dash.empty() ? "" : " stroke-dasharray='" + dash + "'") +
         "/><text x='" + fmt(x1 + 35) + "' y='" + fmt(ly + 4) +
         "' font-size='11'>" + esc(arms[a]) + "</text>";
  }
  return o + "</svg>";
}

/// What a headline metric is, for people (the key stays beside it).
std::string label_of(const std::string& k) {
  static const std::map<std::string, std::string> labels = {
      {"controller.tracking.rmse_kw", "Tracking RMSE (5-min), kW"},
      {"controller.tracking.aee_kwh", "Tracking absolute energy error, kWh"},
      {"controller.tracking.mae_kw", "Tracking worst 5-min error (MAE), kW"},
      {"controller.ev.unmet_kwh", "EV energy unmet at departure, kWh"},
      {"controller.grid.voltage_violations", "Voltage violations, node-steps"},
      {"controller.grid.current_violations", "Current violations, line-steps"},
      {"controller.grid.v_min_pu", "Lowest voltage, pu"},
      {"controller.bess.throughput_kwh", "BESS throughput, kWh"},
      {"controller.energy.losses_kwh", "Grid losses, kWh"},
      {"controller.actuation.clippings", "Setpoints clipped"},
      {"timing.controller_median_ms", "Controller time per step (median), ms"}};
  auto it = labels.find(k);
  return it == labels.end() ? k : it->second;
}

/// The metrics a report shows as plots (those present).
const std::vector<std::string> kHeadline = {
    "controller.tracking.rmse_kw",        "controller.tracking.aee_kwh",   "controller.tracking.mae_kw",
    "controller.ev.unmet_kwh",            "controller.grid.voltage_violations", "controller.grid.current_violations",
    "controller.grid.v_min_pu",           "controller.bess.throughput_kwh", "controller.energy.losses_kwh",
    "controller.actuation.clippings",     "timing.controller_median_ms"};

std::string report_html(const Study& s, const json& sum, const std::vector<std::string>& arms,
                        const std::vector<ArmRuns>& data) {
  std::string h = "<!DOCTYPE html><html><head><meta charset='utf-8'><title>evgrid study " + esc(s.name) +
                  "</title><style>body{font-family:sans-serif;margin:2em;max-width:1400px}table{border-collapse:"
                  "collapse;font-size:13px}td,th{border:1px solid #ccc;padding:3px 8px;text-align:right}"
                  "th:first-child,td:first-child{text-align:left}.plots svg{margin:6px;border:1px solid #eee}"
                  "</style></head><body>";
  const json& st = sum["study"];
  h += "<h1>Study " + esc(s.name) + "</h1>";
  if (!s.description.empty()) h += "<p>" + esc(s.description) + "</p>";
  h += "<p>Base scenario <code>" + esc(s.base.string()) + "</code>; " + std::to_string(s.replicates) +
       " replicates per arm (study seed " + std::to_string(s.seed) + ")" +
       (s.baseline.empty() ? "" : "; paired differences against <b>" + esc(s.baseline) + "</b>") + ".</p>";
  if (!st["complete"].get<bool>())
    h += "<p style='color:#b00'><b>Incomplete study:</b> not every run finished (see the run counts); the "
         "statistics are over the finished runs only.</p>";
  h += "<h2>Runs</h2><table><tr><th>arm</th><th>finished</th><th>failed</th><th>interrupted</th><th>pending</th></tr>";
  for (const auto& a : arms) {
    const json& x = sum["arms"][a];
    h += "<tr><td>" + esc(a) + "</td><td>" + std::to_string(x["finished"].get<int>()) + "</td><td>" +
         std::to_string(x["failed"].get<int>()) + "</td><td>" + std::to_string(x["interrupted"].get<int>()) +
         "</td><td>" + std::to_string(x["pending"].get<int>()) + "</td></tr>";
  }
  h += "</table>";
  // Headline table: mean [95 % CI] per arm, and the paired difference against the baseline.
  int n_min = s.replicates;
  for (const auto& a : arms) n_min = std::min(n_min, sum["arms"][a]["finished"].get<int>());
  h += "<h2>Headline metrics</h2><p>Mean [95 % BCa bootstrap CI] (n finished replicates)";
  if (!s.baseline.empty())
    h += "; below it, &Delta;: the mean of the paired differences arm &minus; " + esc(s.baseline) +
         " over the replicates both finished (negative: lower than " + esc(s.baseline) +
         ") [95 % CI], and the two-sided Wilcoxon signed-rank p-value";
  h += ". p-values are not corrected for multiple comparisons.</p>";
  if (n_min < 10) {
    char b[160];
    std::snprintf(b, sizeof b, "%.2g", 2.0 / std::pow(2.0, n_min));
    h += "<p style='color:#b00'>Few replicates (n = " + std::to_string(n_min) +
         " in the smallest arm): bootstrap intervals from fewer than about 10 values are too narrow, and the "
         "smallest two-sided exact Wilcoxon p-value with n pairs is 2/2<sup>n</sup> = " + std::string(b) +
         ". Use more replicates for a paper.</p>";
  }
  h += "<table><tr><th>metric</th>";
  for (const auto& a : arms) h += "<th>" + esc(a) + "</th>";
  h += "</tr>";
  for (const std::string& k : kHeadline) {
    const bool timing = is_timing_metric(k);
    bool any = false;
    for (const auto& a : arms) any = any || sum["arms"][a][timing ? "timing" : "metrics"].contains(k);
    if (!any) continue;
    h += "<tr><td>" + esc(label_of(k)) + "<br><small><code>" + esc(k) + "</code></small></td>";
    for (const auto& a : arms) {
      const json& m = sum["arms"][a][timing ? "timing" : "metrics"];
      if (!m.contains(k)) {
        h += "<td>–</td>";
        continue;
      }
      const json& x = m[k];
      auto g = [](const json& v) { return v.is_number() ? v.get<double>() : NAN; };
      std::string cell = fmt(g(x["mean"])) + " [" + fmt(g(x["ci95"][0])) + ", " + fmt(g(x["ci95"][1])) + "] (" +
                         std::to_string(x["n"].get<int>()) + ")";
      if (!timing && sum["paired"].contains(a) && sum["paired"][a].contains(k)) {
        const json& p = sum["paired"][a][k];
        cell += "<br><small>&Delta; " + fmt(g(p["mean_diff"])) + " [" + fmt(g(p["ci95"][0])) + ", " +
                fmt(g(p["ci95"][1])) + "], p = " + fmt(g(p["p_value"]), "%.3g") + "</small>";
      }
      h += "<td>" + cell + "</td>";
    }
    h += "</tr>";
  }
  h += "</table>";
  std::string constant;
  h += "<h2>Distributions by arm</h2><p>Box: quartiles, whiskers: min and max, dots: the replicates, black: the "
       "mean and its 95 % CI.</p><div class='plots'>";
  for (const std::string& k : kHeadline) {
    const bool timing = is_timing_metric(k);
    std::vector<std::vector<double>> vals(arms.size());
    json stats = json::object();
    bool any = false;
    for (std::size_t a = 0; a < arms.size(); ++a) {
      for (std::size_t r = 0; r < data[a].metrics.size(); ++r) {
        auto it = data[a].metrics[r].find(k);
        if (data[a].ok[r] && it != data[a].metrics[r].end() && std::isfinite(it->second)) vals[a].push_back(it->second);
      }
      any = any || !vals[a].empty();
      const json& m = sum["arms"][arms[a]][timing ? "timing" : "metrics"];
      stats[arms[a]] = m.contains(k) ? m[k] : json::object();
    }
    if (!any) continue;
    // A metric with one value in every run of every arm is said, not plotted.
    bool flat = true;
    double v0 = NAN;
    for (const auto& v : vals)
      for (double x : v) {
        if (std::isnan(v0)) v0 = x;
        flat = flat && x == v0;
      }
    if (flat) {
      constant += (constant.empty() ? "" : "; ") + esc(label_of(k)) + " = " + fmt(v0);
      continue;
    }
    h += strip_plot(k, arms, vals, stats);
  }
  h += "</div>";
  if (!constant.empty()) h += "<p>The same in every run of every arm (not plotted): " + constant + ".</p>";
  h += "<h2>5-minute tracking error</h2><div class='plots'>";
  std::vector<std::vector<double>> errs;
  for (const auto& d : data) errs.push_back(d.abs_err);
  h += cdf_plot(arms, errs);
  h += "</div><h2>Every metric</h2><details><summary>mean [95 % CI] (n) of every metric</summary><table><tr><th>metric</th>";
  for (const auto& a : arms) h += "<th>" + esc(a) + "</th>";
  h += "</tr>";
  std::set<std::string> keys;
  for (const auto& a : arms)
    for (const char* part : {"metrics", "timing"})
      for (auto it = sum["arms"][a][part].begin(); it != sum["arms"][a][part].end(); ++it) keys.insert(it.key());
  for (const std::string& k : keys) {
    h += "<tr><td>" + esc(k) + "</td>";
    for (const auto& a : arms) {
      const json& m = sum["arms"][a][is_timing_metric(k) ? "timing" : "metrics"];
      if (!m.contains(k)) {
        h += "<td>–</td>";
        continue;
      }
      auto g = [](const json& v) { return v.is_number() ? v.get<double>() : NAN; };
      h += "<td>" + fmt(g(m[k]["mean"])) + " [" + fmt(g(m[k]["ci95"][0])) + ", " + fmt(g(m[k]["ci95"][1])) + "] (" +
           std::to_string(m[k]["n"].get<int>()) + ")</td>";
    }
    h += "</tr>";
  }
  h += "</table></details>";
  // Marks every plot with its laid-out size (what a headless-browser test checks).
  h += "<script>(function(){var s=document.querySelectorAll('svg'),ok=0;s.forEach(function(e){var r=e."
       "getBoundingClientRect();e.setAttribute('data-rendered',Math.round(r.width)+'x'+Math.round(r.height));"
       "if(r.width>0&&r.height>0)ok++;});document.body.setAttribute('data-plots',s.length);document.body."
       "setAttribute('data-plots-rendered',ok);})();</script>";
  return h + "</body></html>\n";
}

}  // namespace

bool is_timing_metric(const std::string& key) {
  if (key.rfind("timing.", 0) == 0) return true;
  const bool ms = key.size() > 3 && key.compare(key.size() - 3, 3, "_ms") == 0;
  return ms && key.find(".solver.") != std::string::npos;
}

std::string write_summary(const Study& s, const fs::path& out, const std::string& version) {
  const std::vector<RunSpec> runs = expand(s);
  const std::vector<std::string> hashes = resolve_all(s, runs, out, false);
  std::vector<std::string> arms;
  for (const Arm& a : s.arms) arms.push_back(a.name);
  std::vector<ArmRuns> data(arms.size());
  for (auto& d : data) {
    d.metrics.resize(static_cast<std::size_t>(s.replicates));
    d.ok.assign(static_cast<std::size_t>(s.replicates), false);
  }
  std::size_t n_fin = 0, n_fail = 0, n_int = 0, n_pend = 0;
  std::vector<std::string> status(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const RunSpec& r = runs[i];
    ArmRuns& d = data[r.arm];
    const std::string& st = status[i] = run_status(out, r, hashes[i]);
    if (st == "finished") {
      ++d.finished;
      ++n_fin;
      const json m = json::parse(read_text(out / r.dir / "metrics.json"));
      auto& mm = d.metrics[static_cast<std::size_t>(r.replicate)];
      for (auto it = m.begin(); it != m.end(); ++it)
        if (kSections.count(it.key())) flatten(it.value(), it.key(), mm);
      d.ok[static_cast<std::size_t>(r.replicate)] = true;
      read_errors(out / r.dir / "tracking_errors.csv", d.abs_err);
    } else if (st == "failed") {
      ++d.failed;
      ++n_fail;
    } else if (st == "interrupted") {
      ++d.interrupted;
      ++n_int;
    } else {
      ++d.pending;
      ++n_pend;
    }
  }
  json sum;
  sum["study"] = {{"name", s.name},
                  {"replicates", s.replicates},
                  {"seed", s.seed},
                  {"baseline", s.baseline},
                  {"arms", arms},
                  {"runs", {{"total", runs.size()}, {"finished", n_fin}, {"failed", n_fail}, {"interrupted", n_int}, {"pending", n_pend}}},
                  {"complete", n_fin == runs.size()}};
  if (!version.empty()) sum["study"]["evgrid_version"] = version;
  sum["arms"] = json::object();
  sum["paired"] = json::object();
  auto values = [&](const ArmRuns& d, const std::string& k) {
    std::vector<double> v;
    for (std::size_t r = 0; r < d.metrics.size(); ++r) {
      auto it = d.metrics[r].find(k);
      if (d.ok[r] && it != d.metrics[r].end() && std::isfinite(it->second)) v.push_back(it->second);
    }
    return v;
  };
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const ArmRuns& d = data[a];
    std::set<std::string> keys;
    for (const auto& m : d.metrics)
      for (const auto& [k, v] : m) keys.insert(k);
    json metrics = json::object(), timing = json::object();
    for (const std::string& k : keys) {
      const json x = describe_json(values(d, k), derive_seed(s.seed, arms[a] + "/" + k));
      (is_timing_metric(k) ? timing : metrics)[k] = x;
    }
    sum["arms"][arms[a]] = {{"finished", d.finished}, {"failed", d.failed}, {"interrupted", d.interrupted},
                            {"pending", d.pending},   {"metrics", metrics}, {"timing", timing}};
  }
  if (!s.baseline.empty()) {
    const std::size_t b = static_cast<std::size_t>(std::find(arms.begin(), arms.end(), s.baseline) - arms.begin());
    for (std::size_t a = 0; a < arms.size(); ++a) {
      if (a == b) continue;
      json p = json::object();
      std::set<std::string> keys;
      for (const auto& m : data[a].metrics)
        for (const auto& [k, v] : m)
          if (!is_timing_metric(k)) keys.insert(k);
      for (const std::string& k : keys) {
        std::vector<double> x, y;
        for (std::size_t r = 0; r < data[a].metrics.size(); ++r) {
          if (!data[a].ok[r] || !data[b].ok[r]) continue;
          auto ia = data[a].metrics[r].find(k), ib = data[b].metrics[r].find(k);
          if (ia == data[a].metrics[r].end() || ib == data[b].metrics[r].end()) continue;
          if (!std::isfinite(ia->second) || !std::isfinite(ib->second)) continue;
          x.push_back(ia->second);
          y.push_back(ib->second);
        }
        if (x.empty()) continue;
        const PairedDiff d = paired(x, y, derive_seed(s.seed, "paired/" + arms[a] + "/" + k));
        p[k] = {{"n", d.n}, {"mean_diff", num(d.mean_diff)}, {"ci95", {num(d.ci_lo), num(d.ci_hi)}}, {"p_value", num(d.p_value)}};
      }
      sum["paired"][arms[a]] = p;
    }
  }
  const std::string text = sum.dump(2) + "\n";
  write_atomic(out / "summary.json", text);

  // summary.csv: one row per arm and metric.
  std::ostringstream csv;
  csv.precision(17);
  csv << "arm,metric,kind,n,mean,std,median,ci95_lo,ci95_hi,paired_n,paired_mean_diff,paired_ci95_lo,paired_ci95_hi,p_value\n";
  auto c = [](const json& v) {
    if (!v.is_number()) return std::string();
    std::ostringstream o;
    o.precision(17);
    o << v.get<double>();
    return o.str();
  };
  for (const auto& a : arms) {
    for (const char* part : {"metrics", "timing"}) {
      const json& m = sum["arms"][a][part];
      for (auto it = m.begin(); it != m.end(); ++it) {
        const json& x = it.value();
        csv << a << ',' << it.key() << ',' << (std::string(part) == "timing" ? "timing" : "deterministic") << ','
            << x["n"].get<int>() << ',' << c(x["mean"]) << ',' << c(x["std"]) << ',' << c(x["median"]) << ','
            << c(x["ci95"][0]) << ',' << c(x["ci95"][1]);
        if (sum["paired"].contains(a) && sum["paired"][a].contains(it.key())) {
          const json& p = sum["paired"][a][it.key()];
          csv << ',' << p["n"].get<int>() << ',' << c(p["mean_diff"]) << ',' << c(p["ci95"][0]) << ','
              << c(p["ci95"][1]) << ',' << c(p["p_value"]);
        } else {
          csv << ",,,,,";
        }
        csv << '\n';
      }
    }
  }
  write_atomic(out / "summary.csv", csv.str());

  // runs.csv: one row per run (arm, replicate, seed, start, status, then every deterministic
  // metric; empty where a run did not finish or does not report it), for one's own analysis.
  {
    std::set<std::string> keys;
    for (const auto& d : data)
      for (const auto& m : d.metrics)
        for (const auto& [k, v] : m)
          if (!is_timing_metric(k)) keys.insert(k);
    std::ostringstream rc;
    rc.precision(17);
    rc << "arm,replicate,seed,start,status";
    for (const auto& k : keys) rc << ',' << k;
    rc << '\n';
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunSpec& r = runs[i];
      const auto& m = data[r.arm].metrics[static_cast<std::size_t>(r.replicate)];
      rc << arms[r.arm] << ',' << r.replicate << ',' << r.seed << ',' << r.start << ',' << status[i];
      for (const auto& k : keys) {
        rc << ',';
        auto it = m.find(k);
        if (data[r.arm].ok[static_cast<std::size_t>(r.replicate)] && it != m.end() && std::isfinite(it->second)) rc << it->second;
      }
      rc << '\n';
    }
    write_atomic(out / "runs.csv", rc.str());
  }
  write_atomic(out / "report.html", report_html(s, sum, arms, data));
  return text;
}

std::string summary_table(const std::string& summary_json) {
  const json j = json::parse(summary_json);
  struct Col {
    const char* key;
    const char* label;
  };
  const std::vector<Col> cols = {{"controller.tracking.rmse_kw", "RMSE, kW"},
                                 {"controller.tracking.aee_kwh", "AEE, kWh"},
                                 {"controller.tracking.mae_kw", "MAE, kW"},
                                 {"controller.ev.unmet_kwh", "EV unmet, kWh"},
                                 {"controller.grid.voltage_violations", "V viol."},
                                 {"controller.grid.current_violations", "I viol."}};
  const std::string base = j["study"].value("baseline", "");
  std::string o = "| arm | runs |";
  for (const auto& c : cols) o += std::string(" ") + c.label + " |";
  if (!base.empty()) o += " RMSE - " + base + ", kW | p |";
  o += "\n|---|---|";
  for (std::size_t i = 0; i < cols.size() + (base.empty() ? 0 : 2); ++i) o += "---|";
  o += "\n";
  auto g = [](const json& v) { return v.is_number() ? v.get<double>() : NAN; };
  for (const auto& a : j["study"]["arms"]) {
    const std::string arm = a.get<std::string>();
    const json& x = j["arms"][arm];
    o += "| " + arm + " | " + std::to_string(x["finished"].get<int>()) +
         (x["failed"].get<int>() > 0 ? " (" + std::to_string(x["failed"].get<int>()) + " failed)" : "") + " |";
    for (const auto& c : cols) {
      if (!x["metrics"].contains(c.key)) {
        o += " – |";
        continue;
      }
      const json& m = x["metrics"][c.key];
      o += " " + fmt(g(m["mean"])) + " [" + fmt(g(m["ci95"][0])) + ", " + fmt(g(m["ci95"][1])) + "] |";
    }
    if (!base.empty()) {
      if (j["paired"].contains(arm) && j["paired"][arm].contains("controller.tracking.rmse_kw")) {
        const json& p = j["paired"][arm]["controller.tracking.rmse_kw"];
        o += " " + fmt(g(p["mean_diff"])) + " [" + fmt(g(p["ci95"][0])) + ", " + fmt(g(p["ci95"][1])) + "] | " +
             fmt(g(p["p_value"]), "%.2g") + " |";
      } else {
        o += " (baseline) | |";
      }
    }
    o += "\n";
  }
  return o;
}


}  // namespace evgrid::study
