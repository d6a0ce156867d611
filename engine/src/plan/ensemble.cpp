// The day-ahead forecast ensemble (evgrid/plan/ensemble.hpp).
#include "evgrid/plan/ensemble.hpp"

#include <unistd.h>

#include <charconv>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "evgrid/engine/plugin_host.hpp"
#include "evgrid/engine/simulation.hpp"
#include "evgrid/io/time.hpp"
#include "evgrid/io/timeseries.hpp"
#include "evgrid/sdk.hpp"

namespace evgrid::plan {

namespace fs = std::filesystem;

namespace {

/// Means per dispatch period of the GCP power and of every device's p and q, per member.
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
  Ensemble result() const {
    Ensemble e;
    e.start_s = sc_.start_s;
    e.period_s = sc_.dispatch_period_s;
    e.utc_offset_min = sc_.utc_offset_min;
    e.names = names_;
    for (std::size_t y = 0; y < sum_.size(); ++y) {
      e.means.emplace_back();
      for (std::size_t c = 0; c < names_.size(); ++c) e.means.back().push_back(sum_[y][c] / n_[y]);
    }
    for (const auto& m : member_) {
      e.members.emplace_back();
      for (const auto& [sum, n] : m) e.members.back().push_back(sum / n);
    }
    return e;
  }

 private:
  const Scenario& sc_;
  std::vector<std::string> names_;
  std::vector<std::size_t> index_;
  std::vector<std::vector<double>> sum_;
  std::vector<int> n_;
  std::vector<std::vector<std::pair<double, int>>> member_;
};

struct Hash {
  std::uint64_t a = 1469598103934665603ULL, b = 0x84222325cbf29ce4ULL;
  void add(const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) {
      a = (a ^ p[i]) * 1099511628211ULL;
      b = (b ^ p[i]) * 0x100000001b3ULL + 0x9e3779b97f4a7c15ULL;
    }
  }
  void add(const std::string& s) {
    const std::uint64_t n = s.size();
    add(&n, sizeof n);
    add(s.data(), s.size());
  }
  void add_file(const fs::path& p) {
    std::ifstream f(p, std::ios::binary);
    if (!f) throw InputError(p, 0, "cannot read the file to key the ensemble cache");
    std::ostringstream os;
    os << f.rdbuf();
    add(p.string());
    add(os.str());
  }
  std::string hex() const {
    char out[33];
    std::snprintf(out, sizeof out, "%016" PRIx64 "%016" PRIx64, a, b);
    return out;
  }
};

void add_plugin(Hash& h, const PluginRef& ref) {
  h.add(ref.table + "|" + ref.library->name() + "|" + ref.library->version());
  for (const ParamSpec& s : ref.library->parameters()) {
    if (s.type != ParamType::Path) continue;
    const fs::path p = ref.params.path(s.name);
    if (!p.empty() && fs::is_regular_file(p)) h.add_file(p);
  }
}

std::string shortest(double v) {
  char b[40];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, static_cast<std::size_t>(r.ptr - b));
}

}  // namespace

Ensemble run_ensemble(const Scenario& sc_in, int members) {
  if (members < 1) throw std::invalid_argument("run_ensemble: members = " + std::to_string(members) + ": expected >= 1");
  Scenario sc = sc_in;
  PeriodMeans pm(sc_in);
  for (int k = 0; k < members; ++k) {
    sc.seed = sc_in.seed + static_cast<std::uint64_t>(k);
    Simulation sim(sc);
    sim.add_observer(&pm);
    RunOptions ro;
    ro.write_outputs = false;
    ro.no_control_counterfactual = false;
    sim.run(ro);
  }
  return pm.result();
}

void write_members_csv(const fs::path& path, const Ensemble& e, const std::string& comment) {
  std::ofstream f(path);
  if (!comment.empty()) f << "# " << comment << "\n";
  f << "time";
  for (std::size_t k = 0; k < e.members.size(); ++k) f << ",member_" << k;
  f << "\n";
  for (std::size_t y = 0; y < e.periods(); ++y) {
    f << io::format_iso8601(e.start_s + static_cast<double>(y) * e.period_s, e.utc_offset_min);
    for (const auto& m : e.members) f << ',' << (y < m.size() ? shortest(m[y]) : std::string("nan"));
    f << '\n';
  }
  if (!f.flush()) throw InputError(path, 0, "cannot write the ensemble members file");
}

std::string ensemble_cache_key(const Scenario& sc, int members) {
  Hash h;
  h.add("evgrid-ensemble-1|members=" + std::to_string(members));
  // The resolved scenario minus its first comment line (the path the scenario was loaded from).
  const std::size_t nl = sc.resolved_toml.find('\n');
  h.add(nl == std::string::npos ? sc.resolved_toml : sc.resolved_toml.substr(nl + 1));
  if (!sc.grid.file.empty()) h.add_file(sc.grid.file);
  for (const TraceSpec& t : sc.traces) {
    h.add("trace|" + t.name);
    if (!t.file.empty()) h.add_file(t.file);
    if (t.provided) {
      const io::TimeSeries& s = *t.provided;
      h.add(s.times().data(), s.times().size() * sizeof(double));
      for (std::size_t c = 0; c < s.num_columns(); ++c) {
        h.add(s.column_names()[c]);
        h.add(s.values(c).data(), s.values(c).size() * sizeof(double));
      }
    }
    if (t.generator && t.generator->kind == "load_forecast") h.add_file(t.generator->model);
  }
  for (const DeviceSpec& d : sc.devices) add_plugin(h, d.ref);
  for (const ForecasterSpec& f : sc.forecasters) add_plugin(h, f.ref);
  add_plugin(h, sc.planner);
  add_plugin(h, sc.estimator);
  add_plugin(h, sc.controller);
  return h.hex();
}

CachedEnsemble run_ensemble_cached(const Scenario& sc, int members, const fs::path& cache_dir) {
  CachedEnsemble out;
  out.file = cache_dir / ("ensemble-" + ensemble_cache_key(sc, members) + ".csv");
  std::error_code ec;
  if (fs::is_regular_file(out.file, ec)) {
    io::TraceReadOptions o;
    const io::TimeSeries s = io::read_timeseries_csv(out.file, o);
    if (static_cast<int>(s.num_columns()) != members)
      throw InputError(out.file, 0, "ensemble cache file with " + std::to_string(s.num_columns()) + " members; expected " +
                                        std::to_string(members) + " (delete it to recompute)");
    Ensemble& e = out.ensemble;
    e.start_s = s.first_time();
    e.period_s = sc.dispatch_period_s;
    e.utc_offset_min = sc.utc_offset_min;
    e.names = {"p_kw"};
    for (std::size_t m = 0; m < s.num_columns(); ++m) e.members.push_back(s.values(m));
    for (std::size_t y = 0; y < s.size(); ++y) {
      double sum = 0.0;
      for (const auto& m : e.members) sum += m[y];
      e.means.push_back({sum / static_cast<double>(members)});
    }
    out.hit = true;
    return out;
  }
  Ensemble full = run_ensemble(sc, members);
  fs::create_directories(cache_dir, ec);
  if (ec) throw InputError(cache_dir, 0, "cannot create the ensemble cache folder: " + ec.message());
  const fs::path tmp = out.file.string() + ".tmp" + std::to_string(::getpid());
  write_members_csv(tmp, full, "forecast ensemble of " + sc.file.string() + " (" + std::to_string(members) +
                                   " members, seeds " + std::to_string(sc.seed) + " ...; evgrid/plan/ensemble.hpp)");
  fs::rename(tmp, out.file, ec);
  if (ec) throw InputError(out.file, 0, "cannot write the ensemble cache file: " + ec.message());
  out.ensemble = std::move(full);
  out.ensemble.names = {"p_kw"};
  for (auto& row : out.ensemble.means) row.resize(1);
  return out;
}

std::vector<Battery> scenario_batteries(const Scenario& sc) {
  std::vector<Battery> out;
  const RunInfo run = run_info_of(sc);
  for (const DeviceSpec& d : sc.devices) {
    if (d.ref.library->role() != DeviceRole::Storage) continue;
    auto dev = PluginHost::create<Device>(d.ref.library, d.ref.params);
    dev->init(run, DeviceDescription{d.name, DeviceRole::Storage, d.ref.library->name(), d.bus, d.phases});
    for (const PointStatus& st : dev->status(sc.start_s)) {
      try {
        out.push_back(battery_from_status(d.name, st));
      } catch (const std::invalid_argument& e) {
        throw InputError(sc.file, d.ref.where.line, "[devices." + d.name + "]: " + e.what());
      }
    }
  }
  return out;
}

}  // namespace evgrid::plan
