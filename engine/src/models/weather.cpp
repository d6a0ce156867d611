// Synthetic weather: Ineichen–Perez clear sky times a day-type clear-sky index; air temperature.
#include "evgrid/models/weather.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>

#include "evgrid/errors.hpp"
#include "evgrid/io/time.hpp"
#include "evgrid/io/timeseries.hpp"
#include "evgrid/models/solar.hpp"

namespace evgrid::models {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// Uniform and normal variates from mt19937_64 words, independent of <random>'s distributions.
class Rng {
 public:
  explicit Rng(std::uint64_t seed) : g_(seed) {}
  /// Uniform in (0, 1): the top 53 bits of a word, offset by half a unit.
  double uniform() { return (static_cast<double>(g_() >> 11) + 0.5) * 0x1p-53; }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Standard normal, Box–Muller; the second variate of each pair is kept for the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform())), a = 2.0 * kPi * uniform();
    spare_ = r * std::sin(a);
    has_spare_ = true;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 g_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// First-order autoregressive noise with standard deviation sigma and correlation time tau.
struct Ar1 {
  double phi, scale, x = 0.0;
  Ar1(double sigma, double tau_s, double dt_s)
      : phi(std::exp(-dt_s / tau_s)), scale(sigma * std::sqrt(1.0 - phi * phi)) {}
  double next(Rng& rng) { return x = phi * x + scale * rng.normal(); }
};

void check(bool ok, const std::string& field, double v, const std::string& expected) {
  if (!ok) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", v);
    throw Error("weather generator: " + field + " = " + b + ": expected " + expected);
  }
}

}  // namespace

std::string to_string(DayType type) {
  switch (type) {
    case DayType::sunny: return "sunny";
    case DayType::cloudy: return "cloudy";
    case DayType::rainy: return "rainy";
  }
  return "?";
}

DayType day_type_from_string(std::string_view name) {
  if (name == "sunny") return DayType::sunny;
  if (name == "cloudy") return DayType::cloudy;
  if (name == "rainy") return DayType::rainy;
  throw Error("unknown day type '" + std::string(name) + "'; expected one of: sunny, cloudy, rainy");
}

double ineichen_ghi(double apparent_zenith_deg, double dni_extra_wm2, double altitude_m,
                    double linke_turbidity) {
  if (!(apparent_zenith_deg < 90.0)) return 0.0;
  const double h = altitude_m;
  const double am = relative_airmass(apparent_zenith_deg) * pressure_from_altitude_hpa(h) / 1013.25;
  const double cg1 = 5.09e-5 * h + 0.868, cg2 = 3.92e-5 * h + 0.0387;
  const double fh1 = std::exp(-h / 8000.0), fh2 = std::exp(-h / 1250.0);
  const double cz = std::cos(apparent_zenith_deg * kPi / 180.0);
  return std::fmax(0.0, cg1 * dni_extra_wm2 * cz *
                            std::exp(-cg2 * am * (fh1 + fh2 * (linke_turbidity - 1.0))));
}

WeatherSeries generate_weather(const WeatherConfig& c) {
  check(!c.days.empty(), "days", 0, "at least one day");
  check(c.latitude_deg >= -90 && c.latitude_deg <= 90, "latitude_deg", c.latitude_deg, "[-90, 90]");
  check(c.longitude_deg >= -180 && c.longitude_deg <= 180, "longitude_deg", c.longitude_deg, "[-180, 180]");
  check(c.altitude_m >= -500 && c.altitude_m <= 9000, "altitude_m", c.altitude_m, "[-500, 9000] m");
  check(c.linke_turbidity >= 1 && c.linke_turbidity <= 10, "linke_turbidity", c.linke_turbidity, "[1, 10]");
  check(c.step_s > 0 && c.step_s <= 3600, "step_s", c.step_s, "(0, 3600] s");
  check(std::isfinite(c.start_s), "start_s", c.start_s, "a finite UTC time");
  check(std::isfinite(c.t_mean_c), "t_mean_c", c.t_mean_c, "a finite temperature");
  for (double r : {c.t_range_sunny_k, c.t_range_cloudy_k, c.t_range_rainy_k}) {
    check(r >= 0 && r <= 40, "t_range_*_k", r, "[0, 40] K");
  }

  const int days = static_cast<int>(c.days.size());
  const double dt = c.step_s;
  const auto n = static_cast<std::size_t>(std::ceil(days * 86400.0 / dt - 1e-9)) + 1;
  WeatherSeries w;
  w.start_s = c.start_s;
  w.step_s = dt;
  w.ghi_wm2.resize(n);
  w.ghi_clear_wm2.resize(n);
  w.kc.resize(n);
  w.temp_air_c.resize(n);

  Rng rng(c.seed);
  // Day parameters, drawn first so that the temperature of a day does not depend on how many
  // random numbers its clouds used.
  std::vector<double> level(days), t_mean(days), t_range(days);
  for (int d = 0; d < days; ++d) {
    switch (c.days[d]) {
      case DayType::sunny:
        level[d] = rng.uniform(0.95, 1.02);
        t_mean[d] = c.t_mean_c + c.t_offset_sunny_k;
        t_range[d] = c.t_range_sunny_k;
        break;
      case DayType::cloudy:
        level[d] = 1.05;
        t_mean[d] = c.t_mean_c;
        t_range[d] = c.t_range_cloudy_k;
        break;
      case DayType::rainy:
        level[d] = rng.uniform(0.12, 0.30);
        t_mean[d] = c.t_mean_c + c.t_offset_rainy_k;
        t_range[d] = c.t_range_rainy_k;
        break;
    }
    t_mean[d] += rng.normal();  // day-to-day spread of the mean, 1 K
  }

  SolarOptions so;
  so.pressure_hpa = pressure_from_altitude_hpa(c.altitude_m);
  so.temperature_c = c.t_mean_c;
  Ar1 sunny_noise(0.015, 600.0, dt), cloud_noise(0.04, 30.0, dt), rain_noise(0.25, 900.0, dt),
      temp_noise(0.3, 3600.0, dt);
  const double edge = 1.0 - std::exp(-dt / 15.0);
  const double p_leave_clear = 1.0 - std::exp(-dt / 240.0), p_leave_cloud = 1.0 - std::exp(-dt / 420.0);
  bool in_cloud = false;
  double cloud_kc = 0.4, smooth = 1.0;
  int day_of_state = -1;

  for (std::size_t i = 0; i < n; ++i) {
    const double t = w.time(i);
    const int d = std::min(days - 1, static_cast<int>(std::floor((t - c.start_s) / 86400.0)));
    double kc = 1.0;
    switch (c.days[d]) {
      case DayType::sunny:
        kc = level[d] + sunny_noise.next(rng);
        break;
      case DayType::cloudy: {
        if (day_of_state != d) {  // a new cloudy day starts in a random state
          in_cloud = rng.uniform() < 420.0 / 660.0;
          cloud_kc = rng.uniform(0.2, 0.6);
          smooth = in_cloud ? cloud_kc : level[d];
        }
        if (in_cloud ? rng.uniform() < p_leave_cloud : rng.uniform() < p_leave_clear) {
          in_cloud = !in_cloud;
          if (in_cloud) cloud_kc = rng.uniform(0.2, 0.6);
        }
        smooth += ((in_cloud ? cloud_kc : level[d]) - smooth) * edge;
        kc = smooth + cloud_noise.next(rng);
        break;
      }
      case DayType::rainy:
        kc = level[d] * (1.0 + rain_noise.next(rng));
        break;
    }
    day_of_state = d;
    kc = std::clamp(kc, 0.03, 1.35);

    const SolarPosition sun = solar_position(t, c.latitude_deg, c.longitude_deg, so);
    const double clear = ineichen_ghi(sun.apparent_zenith_deg, sun.dni_extra_wm2, c.altitude_m,
                                      c.linke_turbidity);
    w.kc[i] = kc;
    w.ghi_clear_wm2[i] = clear;
    w.ghi_wm2[i] = kc * clear;

    // Temperature: day mean and range blended between the middles of consecutive days.
    const double x = (t - c.start_s) / 86400.0 - 0.5;  // in days, 0 at the first day's middle
    const int d0 = std::clamp(static_cast<int>(std::floor(x)), 0, days - 1);
    const int d1 = std::min(d0 + 1, days - 1);
    const double f = std::clamp(x - d0, 0.0, 1.0);
    const double tm = t_mean[d0] + f * (t_mean[d1] - t_mean[d0]);
    const double tr = t_range[d0] + f * (t_range[d1] - t_range[d0]);
    const double solar_hour = std::fmod(t / 3600.0 + c.longitude_deg / 15.0, 24.0);
    w.temp_air_c[i] = tm + 0.5 * tr * std::cos(2.0 * kPi * (solar_hour - 15.0) / 24.0) +
                      temp_noise.next(rng);
  }
  return w;
}

void write_weather_csv(const std::filesystem::path& path, const WeatherSeries& s, int utc_offset_min,
                       const std::string& comment) {
  std::ofstream f(path);
  if (!f) throw Error(path.string() + ": cannot open for writing the weather trace");
  f << "# " << comment << "\ntime,ghi_wm2,temp_air_c,ghi_clear_wm2,kc\n";
  char b[96];
  for (std::size_t i = 0; i < s.size(); ++i) {
    std::snprintf(b, sizeof b, ",%.3f,%.3f,%.3f,%.5f\n", s.ghi_wm2[i], s.temp_air_c[i],
                  s.ghi_clear_wm2[i], s.kc[i]);
    f << io::format_iso8601(s.time(i), utc_offset_min) << b;
  }
  if (!f.flush()) throw Error(path.string() + ": write failed for the weather trace");
}

WeatherSeries day_ahead_forecast(const WeatherSeries& r, const DayAheadWeatherConfig& c) {
  check(c.smoothing_h >= 1 && c.smoothing_h <= 24, "smoothing_h", c.smoothing_h, "a value in [1, 24]");
  check(c.kc_bias_std >= 0 && c.kc_bias_std <= 1, "kc_bias_std", c.kc_bias_std, "a value in [0, 1]");
  check(c.kc_noise_std >= 0 && c.kc_noise_std <= 1, "kc_noise_std", c.kc_noise_std, "a value in [0, 1]");
  check(c.kc_noise_tau_h > 0 && c.kc_noise_tau_h <= 48, "kc_noise_tau_h", c.kc_noise_tau_h, "a value in (0, 48]");
  check(c.t_bias_std_k >= 0 && c.t_bias_std_k <= 10, "t_bias_std_k", c.t_bias_std_k, "a value in [0, 10]");
  check(c.t_noise_std_k >= 0 && c.t_noise_std_k <= 10, "t_noise_std_k", c.t_noise_std_k, "a value in [0, 10]");
  check(c.step_s > 0 && c.step_s <= 3600, "step_s", c.step_s, "a value in (0, 3600]");
  const double span = r.size() > 1 ? r.time(r.size() - 1) - r.start_s : 0.0;
  if (span < 3600.0 || r.ghi_clear_wm2.size() != r.size() || r.kc.size() != r.size() || r.temp_air_c.size() != r.size())
    throw Error("day-ahead weather forecast: the realisation must span at least an hour with ghi, clear-sky ghi, kc and temperature");
  // Hourly means of the realisation: kc as sum GHI / sum clear-sky GHI (1 where the sun is down),
  // temperature as the plain mean.
  const auto hours = static_cast<std::size_t>(std::ceil(span / 3600.0 - 1e-9));
  std::vector<double> g(hours, 0.0), gc(hours, 0.0), ts(hours, 0.0), kc(hours, 1.0), t(hours, 0.0);
  std::vector<int> n(hours, 0);
  for (std::size_t i = 0; i + 1 < r.size(); ++i) {
    const auto h = std::min(hours - 1, static_cast<std::size_t>((r.time(i) - r.start_s) / 3600.0));
    g[h] += r.ghi_wm2[i];
    gc[h] += r.ghi_clear_wm2[i];
    ts[h] += r.temp_air_c[i];
    ++n[h];
  }
  for (std::size_t h = 0; h < hours; ++h) {
    kc[h] = gc[h] > 1e-6 * n[h] ? g[h] / gc[h] : 1.0;
    t[h] = n[h] > 0 ? ts[h] / n[h] : (h > 0 ? t[h - 1] : 0.0);
  }
  // Centred moving average over smoothing_h hours (kc weighted by the clear-sky energy).
  const int half = static_cast<int>(std::floor(c.smoothing_h / 2.0));
  std::vector<double> kcs(hours, 1.0);
  for (std::size_t h = 0; h < hours; ++h) {
    double num = 0, den = 0;
    for (int k = -half; k <= half; ++k) {
      const long j = static_cast<long>(h) + k;
      if (j < 0 || j >= static_cast<long>(hours)) continue;
      num += g[static_cast<std::size_t>(j)];
      den += gc[static_cast<std::size_t>(j)];
    }
    kcs[h] = den > 1e-6 ? num / den : 1.0;
  }
  // Errors: a bias per day and AR(1) noise over the hours.
  Rng rng(c.seed);
  Ar1 ek(c.kc_noise_std, c.kc_noise_tau_h * 3600.0, 3600.0), et(c.t_noise_std_k, c.kc_noise_tau_h * 3600.0, 3600.0);
  ek.x = c.kc_noise_std * rng.normal();
  et.x = c.t_noise_std_k * rng.normal();
  std::vector<double> kf(hours), tf(hours);
  double bk = 0, bt = 0;
  for (std::size_t h = 0; h < hours; ++h) {
    if (h % 24 == 0) {
      bk = c.kc_bias_std * rng.normal();
      bt = c.t_bias_std_k * rng.normal();
    }
    kf[h] = std::clamp(kcs[h] + bk + (h == 0 ? ek.x : ek.next(rng)), 0.03, 1.2);
    tf[h] = t[h] + bt + (h == 0 ? et.x : et.next(rng));
  }
  // Samples: the hourly values at the hours' centres, linear in between (held at the ends).
  auto at = [&](const std::vector<double>& v, double since_s) {
    const double x = since_s / 3600.0 - 0.5;
    if (x <= 0) return v.front();
    const auto i = static_cast<std::size_t>(x);
    if (i + 1 >= v.size()) return v.back();
    const double f = x - static_cast<double>(i);
    return v[i] * (1 - f) + v[i + 1] * f;
  };
  auto clear_at = [&](double tt) {
    const double x = (tt - r.start_s) / r.step_s;
    const auto i = std::min(r.size() - 2, static_cast<std::size_t>(std::max(0.0, x)));
    const double f = std::clamp(x - static_cast<double>(i), 0.0, 1.0);
    return r.ghi_clear_wm2[i] * (1 - f) + r.ghi_clear_wm2[i + 1] * f;
  };
  WeatherSeries out;
  out.start_s = r.start_s;
  out.step_s = c.step_s;
  const auto m = static_cast<std::size_t>(std::floor(span / c.step_s + 1e-9)) + 1;
  for (std::size_t i = 0; i < m; ++i) {
    const double since = static_cast<double>(i) * c.step_s;
    const double clear = clear_at(r.start_s + since);
    const double k = at(kf, since);
    out.kc.push_back(k);
    out.ghi_clear_wm2.push_back(clear);
    out.ghi_wm2.push_back(k * clear);
    out.temp_air_c.push_back(at(tf, since));
  }
  return out;
}

WeatherSeries read_weather_csv(const std::filesystem::path& path) {
  io::TraceReadOptions o;
  o.required_columns = {"ghi_wm2", "temp_air_c", "ghi_clear_wm2", "kc"};
  const io::TimeSeries ts = io::read_timeseries_csv(path, o);
  WeatherSeries w;
  if (ts.size() < 2) throw InputError(path, 0, "a weather trace needs at least two samples");
  w.start_s = ts.first_time();
  w.step_s = ts.times()[1] - ts.times()[0];
  for (std::size_t i = 1; i < ts.size(); ++i)
    if (std::fabs(ts.times()[i] - ts.times()[i - 1] - w.step_s) > 1e-6)
      throw InputError(path, 0, "the samples are not evenly spaced (at sample " + std::to_string(i + 1) +
                                    "); expected a trace written by evgrid synth weather");
  w.ghi_wm2 = ts.values(ts.column("ghi_wm2"));
  w.temp_air_c = ts.values(ts.column("temp_air_c"));
  w.ghi_clear_wm2 = ts.values(ts.column("ghi_clear_wm2"));
  w.kc = ts.values(ts.column("kc"));
  return w;
}

}  // namespace evgrid::models
