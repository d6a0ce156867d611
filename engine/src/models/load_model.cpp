// The day-type load model: evaluation, its TOML file and its day-ahead forecast. Compiled into
// evgrid_models (libevgrid), not evgrid_calib: the engine's generated traces (`load_forecast`)
// evaluate it, and only the fit needs Ceres.
#include "evgrid/calib/load_model.hpp"

#include <fstream>
#include <sstream>

#include <toml++/toml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "evgrid/errors.hpp"
#include "evgrid/io/time.hpp"

namespace evgrid::calib {

namespace {
/// Shortest text that reads back as v (as evgrid_calib's detail::num).
std::string num(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  if (std::isnan(v)) return "nan";
  char b[40];
  for (int prec = 6; prec <= 17; ++prec) {
    std::snprintf(b, sizeof b, "%.*g", prec, v);
    if (std::strtod(b, nullptr) == v) break;
  }
  return b;
}
}  // namespace

DayKind day_kind(double wall_s) {
  const auto day = static_cast<std::int64_t>(std::floor(wall_s / 86400.0));
  const unsigned wd = io::weekday_from_days(day);
  return (wd == 0 || wd == 6) ? DayKind::weekend : DayKind::weekday;
}

double hour_of_day(double wall_s) {
  const double s = wall_s - 86400.0 * std::floor(wall_s / 86400.0);
  return s / 3600.0;
}

double LoadModel::evaluate(const LoadComponent& c, double wall_s, double temp_air_c) const {
  const auto& prof = c.profile[static_cast<std::size_t>(day_kind(wall_s))];
  double v = fourier_profile(prof.data(), harmonics, hour_of_day(wall_s));
  if (temperature_ref_c) v += c.temp_coeff_per_c * (temp_air_c - *temperature_ref_c);
  return v;
}

void validate_load_model(const LoadModel& m, const std::string& what) {
  if (m.harmonics < 0 || m.harmonics > 24) {
    throw Error(what + ": model.harmonics = " + std::to_string(m.harmonics) + ": must be an integer in [0, 24]");
  }
  if (m.temperature_ref_c && !std::isfinite(*m.temperature_ref_c)) {
    throw Error(what + ": model.temperature_ref_c: must be a finite number");
  }
  const std::size_t n = static_cast<std::size_t>(2 * m.harmonics + 1);
  auto check = [&](const LoadComponent& c, const std::string& name) {
    const char* kinds[2] = {"weekday", "weekend"};
    for (int d = 0; d < 2; ++d) {
      if (c.profile[static_cast<std::size_t>(d)].size() != n) {
        throw Error(what + ": " + name + "." + kinds[d] + ": " + std::to_string(c.profile[static_cast<std::size_t>(d)].size()) +
                    " coefficients: expected 2 x harmonics + 1 = " + std::to_string(n));
      }
      for (double v : c.profile[static_cast<std::size_t>(d)])
        if (!std::isfinite(v)) throw Error(what + ": " + name + "." + kinds[d] + ": a coefficient is not finite");
    }
    if (!std::isfinite(c.temp_coeff_per_c)) throw Error(what + ": " + name + ".temp_coeff_per_c: must be finite");
    if (!(c.residual_std >= 0.0 && std::isfinite(c.residual_std))) {
      throw Error(what + ": " + name + ".residual_std = " + num(c.residual_std) + ": must be a finite number >= 0");
    }
  };
  check(m.p, "p_kw");
  if (m.q) check(*m.q, "q_kvar");
}

namespace {

int line_of(const toml::node& n) { return static_cast<int>(n.source().begin.line); }

double number(const std::filesystem::path& path, const toml::node& n, const std::string& key) {
  double v;
  if (n.is_integer()) v = static_cast<double>(n.as_integer()->get());
  else if (n.is_floating_point()) v = n.as_floating_point()->get();
  else throw InputError(path, line_of(n), key + ": expected a number");
  if (!std::isfinite(v)) throw InputError(path, line_of(n), key + " = " + num(v) + ": expected a finite number");
  return v;
}

LoadComponent read_component(const std::filesystem::path& path, const toml::table& t, const std::string& name,
                             int harmonics, bool has_temp, int table_line) {
  LoadComponent c;
  const std::size_t n = static_cast<std::size_t>(2 * harmonics + 1);
  bool seen[2] = {false, false}, seen_beta = false;
  for (const auto& [k, node] : t) {
    const std::string key(k.str()), full = name + "." + key;
    if (key == "weekday" || key == "weekend") {
      const int d = key == "weekday" ? 0 : 1;
      const toml::array* a = node.as_array();
      if (a == nullptr) throw InputError(path, line_of(node), full + ": expected an array of " + std::to_string(n) + " numbers");
      if (a->size() != n) {
        throw InputError(path, line_of(node), full + ": " + std::to_string(a->size()) + " numbers: expected 2 x harmonics + 1 = " +
                                                  std::to_string(n) + " (c0, a1, b1, ..., aK, bK)");
      }
      for (std::size_t i = 0; i < a->size(); ++i)
        c.profile[static_cast<std::size_t>(d)].push_back(number(path, *a->get(i), full + "[" + std::to_string(i) + "]"));
      seen[d] = true;
    } else if (key == "temp_coeff_per_c") {
      if (!has_temp) {
        throw InputError(path, line_of(node), full + ": a temperature coefficient needs model.temperature_ref_c");
      }
      c.temp_coeff_per_c = number(path, node, full);
      seen_beta = true;
    } else if (key == "residual_std") {
      c.residual_std = number(path, node, full);
      if (c.residual_std < 0) throw InputError(path, line_of(node), full + " = " + num(c.residual_std) + ": must be >= 0");
    } else {
      throw InputError(path, line_of(node), "unknown key '" + full + "'; [" + name +
                                                "] has: weekday, weekend, temp_coeff_per_c, residual_std");
    }
  }
  for (int d = 0; d < 2; ++d) {
    if (!seen[d]) throw InputError(path, table_line, "[" + name + "] has no " + (d == 0 ? "weekday" : "weekend") + " profile");
  }
  if (has_temp && !seen_beta) {
    throw InputError(path, table_line, "[" + name + "] has no temp_coeff_per_c: required with model.temperature_ref_c");
  }
  return c;
}

}  // namespace

LoadModel read_load_model_file(const std::filesystem::path& path) {
  toml::table root;
  try {
    root = toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    throw InputError(path, static_cast<int>(e.source().begin.line),
                     std::string("not a valid TOML load model file: ") + std::string(e.description()));
  }
  const toml::node* fmt = root.get("format");
  if (fmt == nullptr || !fmt->is_string() || fmt->as_string()->get() != "evgrid-load-model-1") {
    throw InputError(path, fmt ? line_of(*fmt) : 0, "expected format = \"evgrid-load-model-1\" at the top of a load model file");
  }
  for (const auto& [k, node] : root) {
    const std::string key(k.str());
    if (key != "format" && key != "calibration" && key != "model" && key != "p_kw" && key != "q_kvar") {
      throw InputError(path, line_of(node), "unknown key '" + key +
                                                "'; a load model file has format, [model], [p_kw], [q_kvar], [calibration]");
    }
    if (key != "format" && !node.is_table()) throw InputError(path, line_of(node), "'" + key + "' must be a table");
  }
  LoadModel m;
  const toml::table* model = root["model"].as_table();
  if (model == nullptr) throw InputError(path, 0, "no [model] table: expected harmonics (and temperature_ref_c)");
  bool have_k = false;
  for (const auto& [k, node] : *model) {
    const std::string key(k.str());
    if (key == "harmonics") {
      if (!node.is_integer()) throw InputError(path, line_of(node), "model.harmonics: expected an integer in [0, 24]");
      const auto v = node.as_integer()->get();
      if (v < 0 || v > 24) {
        throw InputError(path, line_of(node), "model.harmonics = " + std::to_string(v) + ": must be in [0, 24]");
      }
      m.harmonics = static_cast<int>(v);
      have_k = true;
    } else if (key == "temperature_ref_c") {
      m.temperature_ref_c = number(path, node, "model.temperature_ref_c");
    } else {
      throw InputError(path, line_of(node), "unknown key 'model." + key + "'; [model] has: harmonics, temperature_ref_c");
    }
  }
  if (!have_k) throw InputError(path, line_of(*model), "[model] has no harmonics: expected an integer in [0, 24]");
  const toml::table* p = root["p_kw"].as_table();
  if (p == nullptr) throw InputError(path, 0, "no [p_kw] table: expected the active-power model");
  m.p = read_component(path, *p, "p_kw", m.harmonics, m.temperature_ref_c.has_value(), line_of(*p));
  if (const toml::table* q = root["q_kvar"].as_table()) {
    m.q = read_component(path, *q, "q_kvar", m.harmonics, m.temperature_ref_c.has_value(), line_of(*q));
  }
  return m;
}

void write_load_model_file(const std::filesystem::path& path, const LoadModel& m, const std::string& calibration_toml) {
  validate_load_model(m);
  std::ostringstream os;
  os << "# evgrid day-type load model (docs/calibration.md): per profile [c0, a1, b1, ..., aK, bK],\n"
        "# x = c0 + sum_k a_k cos(2 pi k h / 24) + b_k sin(2 pi k h / 24) + temp_coeff (T - T_ref)\n"
        "format = \"evgrid-load-model-1\"\n\n[model]\nharmonics = "
     << m.harmonics << "\n";
  if (m.temperature_ref_c) os << "temperature_ref_c = " << num(*m.temperature_ref_c) << "\n";
  auto component = [&](const LoadComponent& c, const char* name, const char* unit) {
    os << "\n[" << name << "]\n";
    const char* kinds[2] = {"weekday", "weekend"};
    for (int d = 0; d < 2; ++d) {
      os << kinds[d] << " = [";
      const auto& v = c.profile[static_cast<std::size_t>(d)];
      for (std::size_t i = 0; i < v.size(); ++i) os << (i ? ", " : "") << num(v[i]);
      os << "]  # " << unit << "\n";
    }
    if (m.temperature_ref_c) os << "temp_coeff_per_c = " << num(c.temp_coeff_per_c) << "  # " << unit << "/C\n";
    os << "residual_std = " << num(c.residual_std) << "  # " << unit << "\n";
  };
  component(m.p, "p_kw", "kW");
  if (m.q) component(*m.q, "q_kvar", "kvar");
  if (!calibration_toml.empty()) os << "\n[calibration]\n" << calibration_toml << "\n";
  std::ofstream f(path);
  if (!f || !(f << os.str()) || !f.flush()) throw Error(path.string() + ": cannot write the load model file");
}

io::TimeSeries load_forecast(const LoadModel& m, double start_s, int days, double step_s, int utc_offset_min,
                             const io::TimeSeries* temperature) {
  if (days < 1) throw Error("load forecast: days = " + std::to_string(days) + ": expected at least 1");
  if (!(step_s >= 1.0 && step_s <= 3600.0)) throw Error("load forecast: step_s = " + num(step_s) + ": expected [1, 3600] s");
  std::size_t tcol = 0;
  if (m.temperature_ref_c) {
    if (temperature == nullptr)
      throw Error("load forecast: the model has a temperature term; expected a temperature (temp_air_c) forecast");
    tcol = temperature->column("temp_air_c");
  }
  const auto n = static_cast<std::size_t>(std::llround(days * 86400.0 / step_s)) + 1;
  std::vector<double> t(n), p(n), q(n);
  for (std::size_t i = 0; i < n; ++i) {
    t[i] = start_s + static_cast<double>(i) * step_s;
    const double ta = m.temperature_ref_c ? temperature->value_at(tcol, t[i]) : 0.0;
    p[i] = m.p_kw_at(t[i], utc_offset_min, ta);
    q[i] = m.q ? m.q_kvar(t[i] + 60.0 * utc_offset_min, ta) : 0.0;
  }
  return io::TimeSeries(std::move(t), {"p_kw", "q_kvar"}, {std::move(p), std::move(q)}, io::Extrapolation::error,
                        "load forecast");
}

}  // namespace evgrid::calib
