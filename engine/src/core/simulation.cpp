#include "evgrid/engine/simulation.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "evgrid/engine/grid_backend.hpp"
#include "evgrid/engine/observer.hpp"
#include "evgrid/io/timeseries.hpp"
#include "evgrid/sdk.hpp"
#include "recorder.hpp"
#include "report.hpp"

namespace evgrid {

namespace fs = std::filesystem;

namespace {

std::uint64_t splitmix(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

/// Seed of one plugin instance: the scenario seed mixed with the instance's table name, so that
/// adding a device does not change the others' random streams.
std::uint64_t instance_seed(std::uint64_t seed, const std::string& table) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : table) h = (h ^ c) * 1099511628211ULL;
  return splitmix(seed ^ h);
}

class Traces final : public TraceStore {
 public:
  const io::TimeSeries& trace(const std::string& name) const override {
    auto it = series_.find(name);
    if (it == series_.end()) throw Error("no trace named '" + name + "' in the scenario");
    return it->second;
  }
  std::map<std::string, io::TimeSeries> series_;
};

struct Stats {
  std::vector<double> ms;
  double median() const { return quantile(0.5); }
  double quantile(double q) const {
    if (ms.empty()) return 0.0;
    std::vector<double> v = ms;
    std::size_t i = static_cast<std::size_t>(std::ceil(q * static_cast<double>(v.size()))) ;
    i = std::min(v.size() - 1, i == 0 ? 0 : i - 1);
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
    return v[i];
  }
  double max() const { return ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()); }
};

}  // namespace

struct Simulation::Impl {
  Scenario sc;
  Traces traces;
  RunInfo info;
  std::vector<DeviceDescription> descs;
  std::vector<PluginInstance<Device>> devices;
  std::vector<std::vector<std::string>> channels;
  std::vector<std::vector<double>> channel_buf;
  std::vector<PluginInstance<Forecaster>> forecasters;
  PluginInstance<Planner> planner;
  PluginInstance<Estimator> estimator;
  PluginInstance<Controller> controller;
  std::unique_ptr<GridBackend> grid;

  // Run state.
  std::int64_t k = 0;
  std::vector<double> plan;                  // current day's plan, kW
  int plan_day = -1;
  std::vector<std::vector<double>> day_plans;  // every day's plan so far
  /// Set for the no-control counterfactual: the controlled run's plans, used instead of the planner.
  const std::vector<std::vector<double>>* replay_plans = nullptr;
  std::vector<double> gcp_period;            // measured GCP P of elapsed control steps in period
  Measurements meas;
  GridState estimate;
  std::vector<Forecast> fc;
  ControllerOutput out;
  ControllerOutput requested;                // before clipping, for observers
  bool new_plan = false;
  LinearGridModel lin;
  std::vector<std::string> columns;          // timeseries.csv columns after "time"
  std::vector<double> row;
  std::vector<RunObserver*> observers;
  std::vector<PortVoltage> voltages;
  std::vector<PhasePower> last_power;
  GridSolveResult last_solve;
  double ctrl_p_sum = 0, ctrl_q_sum = 0;     // accumulators over the current control step

  // Metrics.
  double e_gcp = 0, e_dev = 0, e_loss = 0, e_import = 0, e_export = 0;
  std::vector<double> e_device;
  double period_e = 0;                       // GCP energy in the current dispatch period (kWh)
  double sum_sq = 0, aee = 0, mae = 0;
  std::int64_t periods_done = 0;
  std::vector<double> period_errors;
  std::int64_t clippings = 0;
  double e_netload = 0;                      // energy of the grid file's own loads
  std::vector<double> soc_lo, soc_hi, throughput;
  struct GridStats {
    double v_min_pu = kInf, v_max_pu = -kInf, max_loading = 0;
    std::int64_t voltage_violations = 0, current_violations = 0;
  } gs;
  double lin_err_max = 0, lin_err_sq = 0;
  std::vector<double> lin_x, lin_v;
  std::int64_t lin_err_n = 0;
  std::vector<double> period_disp, period_mean;
  // Per control step, for report.html.
  std::vector<double> rep_t_h;
  std::vector<std::vector<double>> rep_p, rep_soc;  // [device][step]
  std::int64_t ev_sessions = 0, ev_met = 0;
  double ev_unmet_kwh = 0;
  std::int64_t phys_steps = 0;
  Stats ctrl_ms;
  Stats solve_ms;
  std::int64_t solver_failures = 0;
  int max_grid_iterations = 0;

  // Outputs.
  bool outputs = false;
  std::unique_ptr<Recorder> rec;
  std::unique_ptr<EventLog> events;

  explicit Impl(const Scenario& s) : sc(s) {}

  void setup();
  void begin(bool write_outputs);
  void control_step();
  void clip(std::size_t d, const std::vector<PointStatus>& st, std::vector<Setpoint>& sp, double t);
  double time_of(std::int64_t step) const { return sc.start_s + static_cast<double>(step) * sc.dt_ctrl_s; }
  void write_sessions();
  void event(double t, const std::string& source, const std::string& kind, const std::string& detail);
  nlohmann::ordered_json section() const;
  nlohmann::ordered_json metrics_json(const std::string& status, const std::string& error,
                                      double wall_s, const nlohmann::ordered_json* no_control) const;
  void loop(const std::function<void(double)>& progress);
  void write_tracking(const Impl* no_control) const;
  void write_report(const std::string& metrics_text, const Impl* no_control) const;
};

void Simulation::Impl::setup() {
  for (const TraceSpec& t : sc.traces) {
    io::TraceReadOptions o;
    o.required_columns = t.columns;
    o.fill = io::fill_policy_from_string(t.fill);
    o.time_column = t.time_column;
    traces.series_.emplace(t.name, io::read_timeseries_csv(t.file, o));
  }
  info.start_s = sc.start_s;
  info.utc_offset_min = sc.utc_offset_min;
  info.days = sc.days;
  info.dt_phys_s = sc.dt_phys_s;
  info.dt_ctrl_s = sc.dt_ctrl_s;
  info.dispatch_period_s = sc.dispatch_period_s;
  info.traces = &traces;

  auto with_seed = [&](const std::string& table) {
    RunInfo r = info;
    r.seed = instance_seed(sc.seed, table);
    return r;
  };

  for (const DeviceSpec& d : sc.devices) {
    descs.push_back({d.name, d.ref.library->role(), d.ref.library->name(), d.bus, d.phases});
  }
  for (std::size_t i = 0; i < sc.devices.size(); ++i) {
    const DeviceSpec& d = sc.devices[i];
    devices.push_back(PluginHost::create<Device>(d.ref.library, d.ref.params));
    devices.back()->init(with_seed(d.ref.table), descs[i]);
    const IChannels* ch = capability<IChannels>(*devices.back());
    channels.push_back(ch ? ch->channels() : std::vector<std::string>{});
    channel_buf.emplace_back(channels.back().size(), 0.0);
  }
  for (const ForecasterSpec& f : sc.forecasters) {
    forecasters.push_back(PluginHost::create<Forecaster>(f.ref.library, f.ref.params));
    forecasters.back()->init(with_seed(f.ref.table), descs[static_cast<std::size_t>(f.device_index)]);
  }
  columns = {"gcp.p_kw", "gcp.q_kvar", "dispatch.p_kw", "grid.losses_kw"};
  for (std::size_t i = 0; i < descs.size(); ++i) {
    columns.push_back(descs[i].name + ".p_kw");
    columns.push_back(descs[i].name + ".q_kvar");
    for (const std::string& c : channels[i]) columns.push_back(descs[i].name + "." + c);
  }
  planner = PluginHost::create<Planner>(sc.planner.library, sc.planner.params);
  planner->init(with_seed("planner"));
  estimator = PluginHost::create<Estimator>(sc.estimator.library, sc.estimator.params);
  estimator->init(with_seed("estimator"));
  controller = PluginHost::create<Controller>(sc.controller.library, sc.controller.params);
  controller->init(with_seed("controller"), descs);

  if (sc.grid.model == "copper_plate") {
    grid = make_copper_plate(devices.size());
  } else {
    grid = make_ac_grid(sc);
  }
}

void Simulation::Impl::begin(bool write_outputs) {
  outputs = write_outputs;
  k = 0;
  plan_day = -1;
  day_plans.clear();
  const std::size_t n = devices.size();
  voltages.assign(n, PortVoltage{});
  last_power.assign(n, PhasePower{});
  e_device.assign(n, 0.0);
  soc_lo.assign(n, kNaN);
  soc_hi.assign(n, kNaN);
  throughput.assign(n, 0.0);
  fc.assign(forecasters.size(), Forecast{});
  lin = LinearGridModel{};
  for (const auto& d : descs) lin.ports.push_back(d.name);
  out.setpoints.assign(n, {});
  meas.devices.assign(n, {});
  estimate = GridState{};
  // Initial state: the grid with no device power.
  for (std::size_t i = 0; i < n; ++i) grid->set_device_power(i, PhasePower{});
  grid->set_time(sc.start_s);
  last_solve = grid->solve();
  if (!last_solve.ok) throw RunError("initial grid solve failed: " + last_solve.message);
  for (std::size_t i = 0; i < n; ++i) voltages[i] = grid->device_voltage(i);
  meas.grid.gcp_p_kw = last_solve.gcp_p_kw;
  meas.grid.gcp_q_kvar = last_solve.gcp_q_kvar;

  if (outputs) {
    fs::create_directories(sc.output.dir);
    fs::remove(sc.output.dir / "metrics.json");
    {
      std::ofstream f(sc.output.dir / "scenario.toml");
      f << sc.resolved_toml;
      if (!f) throw RunError("cannot write " + (sc.output.dir / "scenario.toml").string());
    }
    events = std::make_unique<EventLog>(sc.output.dir / "events.csv", sc.utc_offset_min);
    if (sc.output.timeseries) {
      rec = std::make_unique<Recorder>(sc.output.dir / "timeseries.csv", columns, sc.utc_offset_min);
    }
  }
  row.assign(columns.size(), 0.0);
  RunStart rs;
  rs.scenario = &sc;
  rs.devices = descs;
  rs.columns = columns;
  for (RunObserver* o : observers) o->on_start(rs);
}

void Simulation::Impl::event(double t, const std::string& source, const std::string& kind,
                             const std::string& detail) {
  if (events) events->add(t, source, kind, detail);
  for (RunObserver* o : observers) o->on_event(t, source, kind, detail);
}

void Simulation::Impl::clip(std::size_t d, const std::vector<PointStatus>& st,
                            std::vector<Setpoint>& sp, double t) {
  auto note = [&](const std::string& what) {
    ++clippings;
    event(t, descs[d].name, "clipped", what);
  };
  if (sp.size() != st.size()) {
    throw RunError("controller returned " + std::to_string(sp.size()) + " setpoints for device '" +
                   descs[d].name + "', which has " + std::to_string(st.size()) + " control points");
  }
  for (std::size_t i = 0; i < sp.size(); ++i) {
    Setpoint& s = sp[i];
    const PointStatus& p = st[i];
    const std::string point = p.name.empty() ? "" : "." + p.name;
    char buf[160];
    if (!std::isnan(s.p_kw)) {
      if (!p.controllable_p) {
        note("p" + point + ": not controllable, setpoint dropped");
        s.p_kw = kNaN;
      } else if (s.p_kw < p.p_min_kw || s.p_kw > p.p_max_kw) {
        double c = std::clamp(s.p_kw, p.p_min_kw, p.p_max_kw);
        std::snprintf(buf, sizeof buf, "p%s: %.6g kW outside [%.6g, %.6g], set to %.6g",
                      point.c_str(), s.p_kw, p.p_min_kw, p.p_max_kw, c);
        note(buf);
        s.p_kw = c;
      }
    }
    if (!std::isnan(s.q_kvar)) {
      if (!p.controllable_q) {
        note("q" + point + ": not controllable, setpoint dropped");
        s.q_kvar = kNaN;
      } else if (s.q_kvar < p.q_min_kvar || s.q_kvar > p.q_max_kvar) {
        double c = std::clamp(s.q_kvar, p.q_min_kvar, p.q_max_kvar);
        std::snprintf(buf, sizeof buf, "q%s: %.6g kvar outside [%.6g, %.6g], set to %.6g",
                      point.c_str(), s.q_kvar, p.q_min_kvar, p.q_max_kvar, c);
        note(buf);
        s.q_kvar = c;
      }
    }
    if (std::isfinite(p.s_max_kva) && (!std::isnan(s.p_kw) || !std::isnan(s.q_kvar))) {
      double pp = std::isnan(s.p_kw) ? p.p_kw : s.p_kw;
      double qq = std::isnan(s.q_kvar) ? p.q_kvar : s.q_kvar;
      double smag = std::hypot(pp, qq);
      if (smag > p.s_max_kva * (1 + 1e-12)) {
        // Keep the active power where possible; reduce reactive power first, then scale.
        double pmax = std::min(std::fabs(pp), p.s_max_kva);
        double qmax = std::sqrt(std::max(0.0, p.s_max_kva * p.s_max_kva - pmax * pmax));
        double np = std::copysign(pmax, pp), nq = std::clamp(qq, -qmax, qmax);
        std::snprintf(buf, sizeof buf, "s%s: |%.6g + j%.6g| kVA above %.6g kVA, set to %.6g + j%.6g",
                      point.c_str(), pp, qq, p.s_max_kva, np, nq);
        note(buf);
        if (!std::isnan(s.p_kw)) s.p_kw = np;
        if (!std::isnan(s.q_kvar) || nq != qq) s.q_kvar = nq;
      }
    }
  }
}

void Simulation::Impl::control_step() {
  const double t = time_of(k);
  const int per_period = sc.ctrl_per_period();
  const std::int64_t steps_per_day = static_cast<std::int64_t>(std::llround(86400.0 / sc.dt_ctrl_s));
  const int day = static_cast<int>(k / steps_per_day);
  const int periods = static_cast<int>(std::llround(86400.0 / sc.dispatch_period_s));
  const int step_in_period = static_cast<int>(k % per_period);
  const int period_in_day = static_cast<int>((k % steps_per_day) / per_period);

  // 1. measurements
  meas.t_s = t;
  meas.grid.device_voltages = voltages;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    meas.devices[i] = devices[i]->status(t);
    for (const PointStatus& s : meas.devices[i]) {
      if (std::isnan(s.soc) || descs[i].role != DeviceRole::Storage) continue;
      soc_lo[i] = std::isnan(soc_lo[i]) ? s.soc : std::min(soc_lo[i], s.soc);
      soc_hi[i] = std::isnan(soc_hi[i]) ? s.soc : std::max(soc_hi[i], s.soc);
    }
  }

  // 2. dispatch plan, at the day's first step (after the measurements: a planner may plan from
  // the devices' states). The no-control counterfactual replays the controlled run's plans.
  if (day != plan_day) {
    plan.assign(static_cast<std::size_t>(periods), 0.0);
    if (replay_plans != nullptr) {
      if (static_cast<std::size_t>(day) >= replay_plans->size() ||
          (*replay_plans)[static_cast<std::size_t>(day)].size() != plan.size())
        throw RunError("no-control counterfactual: no plan of the controlled run for day " + std::to_string(day));
      plan = (*replay_plans)[static_cast<std::size_t>(day)];
    } else {
      PlannerInput pin;
      pin.day_start_s = sc.start_s + day * 86400.0;
      pin.day_index = day;
      pin.periods = periods;
      pin.period_s = sc.dispatch_period_s;
      pin.devices = descs;
      pin.status = meas.devices;
      std::vector<PlannerEvent> planner_events;
      pin.events = &planner_events;
      planner->plan(pin, plan);
      for (const PlannerEvent& e : planner_events) event(t, "planner", e.kind, e.detail);
      for (std::size_t i = 0; i < plan.size(); ++i) {
        if (!std::isfinite(plan[i])) {
          throw RunError("planner '" + sc.planner.library->name() + "' returned a non-finite value for period " +
                         std::to_string(i) + " of day " + std::to_string(day));
        }
      }
    }
    if (day_plans.size() <= static_cast<std::size_t>(day)) day_plans.resize(static_cast<std::size_t>(day) + 1);
    day_plans[static_cast<std::size_t>(day)] = plan;
    plan_day = day;
    new_plan = true;
  } else {
    new_plan = false;
  }
  if (step_in_period == 0) gcp_period.clear();
  const double p_disp = plan[static_cast<std::size_t>(period_in_day)];

  // 3. estimation
  estimator->estimate(meas, estimate);

  // 4. forecasts, to the end of the dispatch period
  for (std::size_t f = 0; f < forecasters.size(); ++f) {
    ForecastRequest req;
    req.t0_s = t;
    req.dt_s = sc.dt_ctrl_s;
    req.steps = per_period - step_in_period;
    req.measured = &meas;
    req.device_index = sc.forecasters[f].device_index;
    req.device = devices[static_cast<std::size_t>(req.device_index)].get();
    fc[f].device = sc.forecasters[f].device;
    fc[f].t0_s = t;
    fc[f].dt_s = sc.dt_ctrl_s;
    fc[f].p_kw.clear();
    fc[f].q_kvar.clear();
    forecasters[f]->forecast(req, fc[f]);
  }

  // 6. control
  for (std::size_t i = 0; i < devices.size(); ++i) out.setpoints[i].assign(meas.devices[i].size(), Setpoint{});
  out.events.clear();
  out.solve_ms = kNaN;
  out.solver_failed = false;
  ControllerInput in;
  in.k = k;
  in.t_s = t;
  in.dt_s = sc.dt_ctrl_s;
  in.steps_per_period = per_period;
  in.step_in_period = step_in_period;
  in.p_disp_kw = p_disp;
  in.plan_kw = plan;
  in.period_in_day = period_in_day;
  in.gcp_p_period_kw = gcp_period;
  in.grid = &estimate;
  in.devices = descs;
  in.status = meas.devices;
  in.forecasts = fc;
  // 5. linearized grid model at the operating point of the last solve
  lin.valid = false;
  std::string why;
  grid->linearize(lin, why);
  if (!lin.valid && !why.empty()) event(t, "grid", "linearization_failed", why);
  if (lin.valid) {
    // Line currents at the operating point (exact there) against their ampacity.
    const std::size_t c = lin.cols();
    for (std::size_t r = 0; r < lin.i_rows.size(); ++r) {
      double i = lin.b_i[r];
      for (std::size_t j = 0; j < c; ++j) i += lin.A_i[r * c + j] * lin.x0[j];
      if (lin.i_max_a[r] > 0) {
        gs.max_loading = std::max(gs.max_loading, i / lin.i_max_a[r]);
        gs.current_violations += i > lin.i_max_a[r] * (1 + 1e-9) ? 1 : 0;
      }
    }
  }
  in.grid_model = &lin;
  auto c0 = std::chrono::steady_clock::now();
  controller->compute(in, out);
  ctrl_ms.ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count());
  if (out.setpoints.size() != devices.size()) {
    throw RunError("controller '" + sc.controller.library->name() + "' resized the setpoint table");
  }
  if (!std::isnan(out.solve_ms)) solve_ms.ms.push_back(out.solve_ms);
  solver_failures += out.solver_failed ? 1 : 0;
  for (const auto& e : out.events) event(t, "controller", e.kind, e.detail);

  // 7. actuation
  if (!observers.empty()) requested = out;
  for (std::size_t i = 0; i < devices.size(); ++i) clip(i, meas.devices[i], out.setpoints[i], t);

  if (!observers.empty()) {
    ControlStepRecord cr;
    cr.k = k;
    cr.t_s = t;
    cr.p_disp_kw = p_disp;
    cr.plan_kw = plan;
    cr.new_plan = new_plan;
    cr.measured = &meas;
    cr.estimate = &estimate;
    cr.forecasts = fc;
    cr.requested = &requested;
    cr.applied = out.setpoints;
    cr.controller_ms = ctrl_ms.ms.back();
    for (RunObserver* o : observers) o->on_control_step(cr);
  }

  // 8. apply and advance the physics
  for (std::size_t i = 0; i < devices.size(); ++i) devices[i]->apply(out.setpoints[i]);
  const int nphys = sc.phys_per_ctrl();
  ctrl_p_sum = ctrl_q_sum = 0;
  const double dt_h = sc.dt_phys_s / 3600.0;
  for (int s = 0; s < nphys; ++s) {
    const double tp = t + s * sc.dt_phys_s;
    for (std::size_t i = 0; i < devices.size(); ++i) {
      PhasePower p = devices[i]->step(tp, sc.dt_phys_s, voltages[i]);
      for (int ph = 0; ph < kPhases; ++ph) {
        if (!std::isfinite(p.p_kw[ph]) || !std::isfinite(p.q_kvar[ph])) {
          throw RunError("device '" + descs[i].name + "' returned a non-finite power at step " + std::to_string(phys_steps));
        }
      }
      last_power[i] = p;
      grid->set_device_power(i, p);
      e_device[i] += p.p_total_kw() * dt_h;
      throughput[i] += std::fabs(p.p_total_kw()) * dt_h;
    }
    grid->set_time(tp);
    last_solve = grid->solve();
    if (!last_solve.ok) {
      throw RunError("grid solve failed at physics step " + std::to_string(phys_steps) + ": " + last_solve.message);
    }
    max_grid_iterations = std::max(max_grid_iterations, last_solve.iterations);
    for (std::size_t i = 0; i < devices.size(); ++i) voltages[i] = grid->device_voltage(i);
    const double p0 = last_solve.gcp_p_kw;
    ctrl_p_sum += p0;
    ctrl_q_sum += last_solve.gcp_q_kvar;
    e_gcp += p0 * dt_h;
    (p0 >= 0 ? e_import : e_export) += std::fabs(p0) * dt_h;
    e_loss += last_solve.losses_kw * dt_h;
    e_netload += last_solve.network_load_kw * dt_h;
    gs.v_min_pu = std::min(gs.v_min_pu, last_solve.v_min_pu);
    gs.v_max_pu = std::max(gs.v_max_pu, last_solve.v_max_pu);
    gs.voltage_violations += last_solve.voltage_violations;
    gs.max_loading = std::max(gs.max_loading, last_solve.max_loading);
    gs.current_violations += last_solve.current_violations;
    period_e += p0 * dt_h;

    if ((rec || !observers.empty()) && (phys_steps % sc.output.record_every) == 0) {
      std::size_t c = 0;
      row[c++] = p0;
      row[c++] = last_solve.gcp_q_kvar;
      row[c++] = p_disp;
      row[c++] = last_solve.losses_kw;
      for (std::size_t i = 0; i < devices.size(); ++i) {
        row[c++] = last_power[i].p_total_kw();
        row[c++] = last_power[i].q_total_kvar();
        if (!channels[i].empty()) {
          capability<IChannels>(*devices[i])->channel_values(channel_buf[i]);
          for (double v : channel_buf[i]) row[c++] = v;
        }
      }
      if (rec) {
        rec->begin_row(tp);
        for (double v : row) rec->value(v);
        rec->end_row();
      }
      if (!observers.empty()) {
        PhysicsStepRecord pr;
        pr.t_s = tp;
        pr.values = row;
        pr.grid_iterations = last_solve.iterations;
        for (RunObserver* o : observers) o->on_physics_step(pr);
      }
    }
    ++phys_steps;
  }
  // Linearization error: the model of this step's start, evaluated at the powers the devices had
  // at its end, against the AC load flow there.
  if (lin.valid && !lin.v_rows.empty()) {
    const std::size_t n = devices.size(), c = lin.cols();
    lin_x.resize(c);
    for (std::size_t d = 0; d < n; ++d) {
      lin_x[d] = last_power[d].p_total_kw();
      lin_x[n + d] = last_power[d].q_total_kvar();
    }
    grid->row_voltages(lin, lin_v);
    for (std::size_t r = 0; r < lin.v_rows.size(); ++r) {
      double v = lin.b_v[r];
      for (std::size_t j = 0; j < c; ++j) v += lin.A_v[r * c + j] * lin_x[j];
      const double e = std::fabs(v - lin_v[r]);
      lin_err_max = std::max(lin_err_max, e);
      lin_err_sq += e * e;
      ++lin_err_n;
    }
  }
  if (outputs) {
    rep_t_h.push_back((t - sc.start_s) / 3600.0);
    rep_p.resize(devices.size());
    rep_soc.resize(devices.size());
    for (std::size_t d = 0; d < devices.size(); ++d) {
      rep_p[d].push_back(last_power[d].p_total_kw());
      const auto& st = meas.devices[d];
      rep_soc[d].push_back(st.size() == 1 ? st[0].soc : kNaN);
    }
  }
  meas.grid.gcp_p_kw = ctrl_p_sum / nphys;
  meas.grid.gcp_q_kvar = ctrl_q_sum / nphys;
  gcp_period.push_back(meas.grid.gcp_p_kw);

  // Tracking error of the dispatch period that ends with this control step.
  if (step_in_period == per_period - 1) {
    const double period_h = sc.dispatch_period_s / 3600.0;
    const double err = period_e / period_h - p_disp;  // mean p0 over the period minus p_disp
    sum_sq += err * err;
    aee += std::fabs(err) * period_h;
    mae = std::max(mae, std::fabs(err));
    period_errors.push_back(err);
    period_disp.push_back(p_disp);
    period_mean.push_back(err + p_disp);
    ++periods_done;
    period_e = 0;
  }
  ++k;
}

nlohmann::ordered_json Simulation::Impl::section() const {
  nlohmann::ordered_json j;
  const double rmse = periods_done ? std::sqrt(sum_sq / static_cast<double>(periods_done)) : 0.0;
  j["tracking"] = {{"periods", periods_done}, {"rmse_kw", rmse}, {"aee_kwh", aee}, {"mae_kw", mae}};
  nlohmann::ordered_json dev;
  for (std::size_t i = 0; i < descs.size() && i < e_device.size(); ++i) dev[descs[i].name] = {{"energy_kwh", e_device[i]}};
  j["energy"] = {{"gcp_kwh", e_gcp},           {"gcp_import_kwh", e_import},
                 {"gcp_export_kwh", e_export}, {"devices_kwh", e_dev},
                 {"losses_kwh", e_loss},       {"network_loads_kwh", e_netload},
                 {"balance_residual_kwh", e_gcp - e_dev - e_loss - e_netload}};
  j["devices"] = dev;
  j["ev"] = {{"sessions", ev_sessions}, {"target_met", ev_met}, {"unmet_kwh", ev_unmet_kwh}};
  double smin = kNaN, smax = kNaN, thr = 0;
  for (std::size_t i = 0; i < descs.size(); ++i) {
    if (descs[i].role != DeviceRole::Storage) continue;
    smin = std::isnan(smin) ? soc_lo[i] : std::min(smin, soc_lo[i]);
    smax = std::isnan(smax) ? soc_hi[i] : std::max(smax, soc_hi[i]);
    thr += throughput[i];
  }
  auto num = [](double v) { return std::isnan(v) ? nlohmann::ordered_json() : nlohmann::ordered_json(v); };
  j["bess"] = {{"soc_min", num(smin)}, {"soc_max", num(smax)}, {"throughput_kwh", thr}};
  j["grid"] = {{"v_min_pu", gs.v_min_pu},
               {"v_max_pu", gs.v_max_pu},
               {"voltage_violations", gs.voltage_violations},
               {"max_loading", gs.max_loading},
               {"current_violations", gs.current_violations},
               {"linearization_error_max_pu", num(lin_err_n ? lin_err_max : kNaN)},
               {"linearization_error_rms_pu", num(lin_err_n ? std::sqrt(lin_err_sq / static_cast<double>(lin_err_n)) : kNaN)},
               {"max_solver_iterations", max_grid_iterations}};
  j["actuation"] = {{"clippings", clippings}};
  j["solver"] = {{"solves", solve_ms.ms.size()},
                 {"failures", solver_failures},
                 {"median_ms", solve_ms.median()},
                 {"p99_ms", solve_ms.quantile(0.99)},
                 {"max_ms", solve_ms.max()}};
  return j;
}

nlohmann::ordered_json Simulation::Impl::metrics_json(const std::string& status,
                                                      const std::string& error, double wall_s,
                                                      const nlohmann::ordered_json* no_control) const {
  nlohmann::ordered_json j;
  j["status"] = status;
  if (!error.empty()) j["error"] = error;
  j["scenario"] = sc.file.string();
  j["name"] = sc.name;
  j["controller_plugin"] = sc.controller.library->name();
  j["grid"] = grid ? grid->name() : "";
  j["days"] = sc.days;
  j["seed"] = sc.seed;
  j["control_steps"] = k;
  j["physics_steps"] = phys_steps;
  j["controller"] = section();
  if (no_control) {
    j["no_control"] = *no_control;
    auto ratio = [&](const char* key) {
      const double c = j["controller"]["tracking"][key], n = (*no_control)["tracking"][key];
      return c > 0 ? nlohmann::ordered_json(n / c) : nlohmann::ordered_json();
    };
    j["improvement"] = {{"rmse", ratio("rmse_kw")}, {"aee", ratio("aee_kwh")}, {"mae", ratio("mae_kw")}};
  }
  // Wall-clock figures (and controller.solver.*_ms): what differs between identical runs.
  j["timing"] = {{"wall_s", wall_s},
                 {"controller_median_ms", ctrl_ms.median()},
                 {"controller_p99_ms", ctrl_ms.quantile(0.99)},
                 {"controller_max_ms", ctrl_ms.max()}};
  return j;
}

void Simulation::Impl::write_sessions() {
  std::vector<SessionRecord> all;
  for (const auto& d : devices) {
    if (const ISessionLog* log = capability<ISessionLog>(*d)) {
      auto r = log->session_records();
      all.insert(all.end(), r.begin(), r.end());
    }
  }
  ev_sessions = static_cast<std::int64_t>(all.size());
  ev_met = 0;
  ev_unmet_kwh = 0;
  for (const SessionRecord& r : all) {
    ev_met += r.target_met ? 1 : 0;
    ev_unmet_kwh += r.unmet_kwh;
  }
  if (!outputs) return;
  const fs::path p = sc.output.dir / "sessions.csv";
  std::string s =
      "session_id,station,plug,arrival,departure,energy_kwh,soc_arrival,soc_departure,soc_target,"
      "target_met,capacity_kwh,unmet_kwh,note\n";
  for (const SessionRecord& r : all) {
    s += csv_field(r.session_id) + "," + csv_field(r.station) + "," + csv_field(r.plug) + ",";
    append_local_time(s, r.arrival_s, sc.utc_offset_min);
    s += ',';
    append_local_time(s, r.departure_s, sc.utc_offset_min);
    for (double v : {r.energy_kwh, r.soc_arrival, r.soc_departure, r.soc_target}) {
      s += ',';
      append_number(s, v);
    }
    s += r.target_met ? ",true," : ",false,";
    append_number(s, r.capacity_kwh);
    s += ',';
    append_number(s, r.unmet_kwh);
    s += "," + csv_field(r.note) + "\n";
  }
  std::ofstream f(p, std::ios::binary);
  f << s;
  if (!f) throw RunError("cannot write " + p.string());
}

Simulation::Simulation(const Scenario& scenario) : impl_(std::make_unique<Impl>(scenario)) {
  impl_->setup();
}

Simulation::~Simulation() = default;

RunSummary Simulation::run(const RunOptions& options) {
  Impl& m = *impl_;
  auto w0 = std::chrono::steady_clock::now();
  auto wall = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count(); };
  std::unique_ptr<Simulation> nc;
  nlohmann::ordered_json nc_section;
  const bool counterfactual = options.no_control_counterfactual && m.sc.counterfactual.enabled;
  std::string last_metrics;
  auto write_metrics = [&](const std::string& status, const std::string& error) {
    if (!m.outputs) return;
    const fs::path p = m.sc.output.dir / "metrics.json";
    const bool have_nc = status == "finished" && counterfactual;
    last_metrics = m.metrics_json(status, error, wall(), have_nc ? &nc_section : nullptr).dump(2);
    if (status == "finished") m.write_report(last_metrics, nc ? nc->impl_.get() : (have_nc ? &m : nullptr));
    std::ofstream f(p);  // last: a finished metrics.json means a complete run directory
    f << last_metrics << "\n";
    if (!f) throw RunError("cannot write " + p.string());
  };
  try {
    m.begin(options.write_outputs);
    m.loop(options.progress);
    if (m.rec) m.rec->close();
    if (m.events) m.events->close();
    if (counterfactual) {
      if (m.sc.controller.library->file() == m.sc.counterfactual.controller->file()) {
        nc_section = m.section();  // the run is its own counterfactual
      } else {
        // The paper's "without control": the same traces, BESS idle, EVs charging as they request.
        Scenario s = m.sc;
        s.controller.library = s.counterfactual.controller;
        s.controller.params = parse_plugin_params(*s.controller.library, "", "[counterfactual] (plugin " +
                                                                              s.controller.library->name() + ")");
        nc = std::make_unique<Simulation>(s);
        nc->impl_->replay_plans = &m.day_plans;  // the same plans, whatever the planner
        nc->impl_->begin(false);
        nc->impl_->loop({});
        nc_section = nc->impl_->section();
      }
    }
    if (m.outputs) m.write_tracking(nc ? nc->impl_.get() : (counterfactual ? &m : nullptr));
  } catch (const std::exception& e) {
    try {
      if (m.rec) m.rec->close();
      if (m.events) m.events->close();
      write_metrics("failed", e.what());
      for (RunObserver* o : m.observers) o->on_finish("failed", e.what());
    } catch (...) {
    }
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw RunError(std::string("run failed at control step ") + std::to_string(m.k) + ": " + e.what());
  }
  write_metrics("finished", "");
  for (RunObserver* o : m.observers) o->on_finish("finished", "");
  RunSummary s;
  s.run_dir = m.sc.output.dir;
  s.control_steps = m.k;
  s.physics_steps = m.phys_steps;
  s.wall_s = wall();
  s.gcp_energy_kwh = m.e_gcp;
  s.device_energy_kwh = m.e_dev;
  s.losses_kwh = m.e_loss;
  s.tracking_rmse_kw = m.periods_done ? std::sqrt(m.sum_sq / static_cast<double>(m.periods_done)) : 0.0;
  s.tracking_aee_kwh = m.aee;
  s.tracking_mae_kw = m.mae;
  s.clippings = m.clippings;
  s.metrics_json = m.outputs ? last_metrics
                             : m.metrics_json("finished", "", s.wall_s,
                                              counterfactual ? &nc_section : nullptr).dump(2);
  return s;
}

void Simulation::Impl::loop(const std::function<void(double)>& progress) {
  const std::int64_t n = sc.control_steps();
  for (std::int64_t i = 0; i < n; ++i) {
    control_step();
    if (progress) progress(static_cast<double>(i + 1) / static_cast<double>(n));
  }
  e_dev = 0;
  for (double e : e_device) e_dev += e;
  write_sessions();
}

void Simulation::Impl::write_tracking(const Impl* nc) const {
  // The 5-minute tracking error of every dispatch period, and its empirical CDF.
  std::string s = nc ? "time,p_disp_kw,p_gcp_kw,error_kw,no_control_p_gcp_kw,no_control_error_kw\n"
                     : "time,p_disp_kw,p_gcp_kw,error_kw\n";
  for (std::size_t y = 0; y < period_errors.size(); ++y) {
    append_local_time(s, sc.start_s + static_cast<double>(y) * sc.dispatch_period_s, sc.utc_offset_min);
    for (double v : {period_disp[y], period_mean[y], period_errors[y]}) {
      s += ',';
      append_number(s, v);
    }
    if (nc) {
      s += ',';
      append_number(s, y < nc->period_mean.size() ? nc->period_mean[y] : kNaN);
      s += ',';
      append_number(s, y < nc->period_errors.size() ? nc->period_errors[y] : kNaN);
    }
    s += '\n';
  }
  std::ofstream(sc.output.dir / "tracking_errors.csv", std::ios::binary) << s;
  auto cdf = [](std::vector<double> e) {
    for (double& x : e) x = std::fabs(x);
    std::sort(e.begin(), e.end());
    return e;
  };
  const std::vector<double> a = cdf(period_errors);
  const std::vector<double> b = nc ? cdf(nc->period_errors) : std::vector<double>{};
  s = nc ? "probability,abs_error_kw,no_control_abs_error_kw\n" : "probability,abs_error_kw\n";
  for (std::size_t i = 0; i < a.size(); ++i) {
    append_number(s, static_cast<double>(i + 1) / static_cast<double>(a.size()));
    s += ',';
    append_number(s, a[i]);
    if (nc) {
      s += ',';
      append_number(s, i < b.size() ? b[i] : kNaN);
    }
    s += '\n';
  }
  std::ofstream(sc.output.dir / "tracking_cdf.csv", std::ios::binary) << s;
}

void Simulation::Impl::write_report(const std::string& metrics_text, const Impl* nc) const {
  std::vector<ReportPlot> plots;
  ReportPlot gcp{"GCP power against the dispatch plan (5-minute means)", "hours since start", "kW", {}, false};
  std::vector<double> th;
  for (std::size_t y = 0; y < period_mean.size(); ++y) th.push_back((static_cast<double>(y) + 0.5) * sc.dispatch_period_s / 3600.0);
  gcp.series.push_back({"dispatch plan", th, period_disp});
  gcp.series.push_back({sc.controller.library->name(), th, period_mean});
  if (nc && nc != this) gcp.series.push_back({"no control", th, nc->period_mean});
  plots.push_back(gcp);
  ReportPlot cdf{"CDF of the absolute 5-minute tracking error", "|error|, kW", "probability", {}, false};
  auto add_cdf = [&](const std::string& name, std::vector<double> e) {
    for (double& x : e) x = std::fabs(x);
    std::sort(e.begin(), e.end());
    std::vector<double> pr;
    for (std::size_t i = 0; i < e.size(); ++i) pr.push_back(static_cast<double>(i + 1) / static_cast<double>(e.size()));
    cdf.series.push_back({name, e, pr});
  };
  add_cdf(sc.controller.library->name(), period_errors);
  if (nc && nc != this) add_cdf("no control", nc->period_errors);
  plots.push_back(cdf);
  ReportPlot soc{"State of charge", "hours since start", "SoC", {}, false};
  ReportPlot ev{"Charging stations", "hours since start", "kW", {}, false};
  ReportPlot bess{"Batteries", "hours since start", "kW", {}, false};
  ReportPlot other{"PV and loads", "hours since start", "kW (load convention)", {}, false};
  for (std::size_t d = 0; d < descs.size() && d < rep_p.size(); ++d) {
    const DeviceRole role = descs[d].role;
    ReportPlot& pl = role == DeviceRole::EvCharging ? ev : role == DeviceRole::Storage ? bess : other;
    pl.series.push_back({descs[d].name, rep_t_h, rep_p[d]});
    if (role == DeviceRole::Storage) soc.series.push_back({descs[d].name, rep_t_h, rep_soc[d]});
  }
  for (ReportPlot* p : {&bess, &soc, &ev, &other})
    if (!p->series.empty()) plots.push_back(*p);
  write_html_report(sc.output.dir / "report.html", "evgrid run " + sc.name, metrics_table(metrics_text), plots);
}

void Simulation::prepare_without_outputs() { impl_->begin(false); }

void Simulation::add_observer(RunObserver* o) { impl_->observers.push_back(o); }

void Simulation::advance(std::int64_t n) {
  Impl& m = *impl_;
  const std::int64_t total = m.sc.control_steps();
  for (std::int64_t i = 0; i < n; ++i) {
    if (m.k >= total) m.begin(false);
    m.control_step();
  }
}

}  // namespace evgrid
