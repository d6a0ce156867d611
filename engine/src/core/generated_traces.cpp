// The traces a scenario draws inside the run (evgrid/engine/generated_traces.hpp).
#include "evgrid/engine/generated_traces.hpp"

#include <charconv>
#include <fstream>

#include "evgrid/calib/load_model.hpp"
#include "evgrid/errors.hpp"
#include "evgrid/io/synthetic.hpp"
#include "evgrid/io/time.hpp"
#include "evgrid/models/weather.hpp"

namespace evgrid {

namespace {

/// An independent stream of a trace's seed (0: day types, 1: the weather, 2: forecast errors).
std::uint64_t stream(std::uint64_t seed, int k) { return instance_seed(seed, "stream" + std::to_string(k)); }

io::TimeSeries weather_series(const models::WeatherSeries& w, const std::string& source) {
  std::vector<double> t(w.size());
  for (std::size_t i = 0; i < w.size(); ++i) t[i] = w.time(i);
  return io::TimeSeries(std::move(t), {"ghi_wm2", "temp_air_c", "ghi_clear_wm2", "kc"},
                        {w.ghi_wm2, w.temp_air_c, w.ghi_clear_wm2, w.kc}, io::Extrapolation::error, source);
}

std::string shortest(double v) {
  char b[40];
  auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, static_cast<std::size_t>(r.ptr - b));
}

std::string types_text(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

}  // namespace

std::vector<models::DayType> weather_day_types(const TraceGenerator& g, int days) {
  if (!g.day_types.empty()) return g.day_types;
  if (g.day_type_weights.size() != 3) throw Error("weather trace: expected three day-type weights (sunny, cloudy, rainy)");
  const double sum = g.day_type_weights[0] + g.day_type_weights[1] + g.day_type_weights[2];
  io::Rng rng(stream(g.seed, 0));
  std::vector<models::DayType> out;
  for (int d = 0; d < days; ++d) {
    // Cumulative weights: u in [0, sum) falls in the type's interval; a zero weight has none.
    const double u = rng.uniform() * sum;
    const double* w = g.day_type_weights.data();
    int k = u < w[0] ? 0 : u < w[0] + w[1] ? 1 : 2;
    while (w[k] == 0.0) k = (k + 2) % 3;  // u rounded up to the sum: the last type with a weight
    out.push_back(static_cast<models::DayType>(k));
  }
  return out;
}

std::map<std::string, GeneratedTrace> generate_traces(const Scenario& sc) {
  std::map<std::string, GeneratedTrace> out;
  auto find = [&](const std::string& name) -> const TraceSpec& {
    for (const TraceSpec& t : sc.traces)
      if (t.name == name) return t;
    throw Error("no trace named '" + name + "'");
  };
  auto weather_config = [&](const TraceGenerator& g, std::uint64_t seed) {
    models::WeatherConfig c = g.weather;
    c.start_s = sc.start_s;
    c.days = weather_day_types(g, sc.days);
    c.seed = seed;
    return c;
  };
  auto names = [](const std::vector<models::DayType>& v) {
    std::vector<std::string> s;
    for (models::DayType d : v) s.push_back(models::to_string(d));
    return s;
  };
  // Weather first: a forecast reads its `of` trace's day types.
  for (int pass = 0; pass < 2; ++pass) {
    for (const TraceSpec& t : sc.traces) {
      if (!t.generator) continue;
      const TraceGenerator& g = *t.generator;
      if ((pass == 0) != (g.kind != "weather_forecast")) continue;
      const std::string src = "traces." + t.name + " (generate = \"" + g.kind + "\")";
      try {
        if (g.kind == "weather") {
          const models::WeatherConfig c = weather_config(g, stream(g.seed, 1));
          GeneratedTrace r{weather_series(models::generate_weather(c), src), names(c.days), ""};
          r.summary = "weather, seed " + std::to_string(g.seed) + ", day types " + types_text(r.day_types) +
                      (g.day_types.empty() ? " (drawn from day_type_weights)" : " (given)");
          out.emplace(t.name, std::move(r));
        } else if (g.kind == "weather_forecast") {
          const TraceSpec& of = find(g.of);
          // The regime of `of` (its day types), an independent realisation of it with this
          // trace's seed, and the forecast process on that realisation: `of`'s values are never read.
          const models::WeatherConfig c = weather_config(*of.generator, stream(g.seed, 1));
          models::DayAheadWeatherConfig fc = g.forecast;
          fc.seed = stream(g.seed, 2);
          GeneratedTrace r{weather_series(models::day_ahead_forecast(models::generate_weather(c), fc), src), names(c.days), ""};
          r.summary = "weather_forecast of " + g.of + ", seed " + std::to_string(g.seed) + ", day types " +
                      types_text(r.day_types) + " (those of " + g.of + "; its values are not read)";
          out.emplace(t.name, std::move(r));
        } else if (g.kind == "office_load") {
          io::OfficeLoadOptions o = g.office;
          o.utc_offset_min = sc.utc_offset_min;
          o.seed = g.seed;
          io::TimeSeries s = io::synth_office_load(sc.start_s, sc.days, o);
          GeneratedTrace r{io::TimeSeries(s.times(), s.column_names(), {s.values(0), s.values(1)}, io::Extrapolation::error, src),
                           {}, "office_load, seed " + std::to_string(g.seed) + ", peak " + shortest(o.peak_kw) + " kW"};
          out.emplace(t.name, std::move(r));
        } else if (g.kind == "load_forecast") {
          const calib::LoadModel m = calib::read_load_model_file(g.model);
          io::TimeSeries s = calib::load_forecast(m, sc.start_s, sc.days, g.step_s, sc.utc_offset_min);
          GeneratedTrace r{io::TimeSeries(s.times(), s.column_names(), {s.values(0), s.values(1)}, io::Extrapolation::error, src),
                           {}, "load_forecast of the model " + g.model.string()};
          out.emplace(t.name, std::move(r));
        } else {
          throw Error("unknown kind '" + g.kind + "'");
        }
      } catch (const InputError&) {
        throw;
      } catch (const std::exception& e) {
        throw Error(src + ": " + e.what());
      }
    }
  }
  return out;
}

void write_trace_csv(const std::filesystem::path& path, const io::TimeSeries& s, int utc_offset_min,
                     const std::string& comment) {
  std::ofstream f(path);
  if (!f) throw Error("cannot write " + path.string());
  std::string text;
  std::size_t start = 0;
  while (start <= comment.size()) {
    const std::size_t nl = comment.find('\n', start);
    f << "# " << comment.substr(start, nl == std::string::npos ? std::string::npos : nl - start) << "\n";
    if (nl == std::string::npos) break;
    start = nl + 1;
  }
  f << "time";
  for (const std::string& n : s.column_names()) f << "," << n;
  f << "\n";
  char b[40];
  for (std::size_t i = 0; i < s.size(); ++i) {
    f << io::format_iso8601(s.times()[i], utc_offset_min);
    for (std::size_t c = 0; c < s.num_columns(); ++c) {
      auto r = std::to_chars(b, b + sizeof b, s.values(c)[i]);
      f << ',' << std::string_view(b, static_cast<std::size_t>(r.ptr - b));
    }
    f << '\n';
  }
  if (!f.flush()) throw Error("cannot write " + path.string());
}

}  // namespace evgrid
