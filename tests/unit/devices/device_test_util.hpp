// Helpers to drive a device plugin directly: load it through the plugin host, validate its
// parameters as a scenario would, and step it.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "evgrid/engine/plugin_host.hpp"
#include "evgrid/engine/scenario.hpp"
#include "evgrid/sdk.hpp"

namespace evgrid::test {

inline constexpr double kStart = 1684101600.0;  // 2023-05-15T00:00:00+02:00

struct DeviceUnderTest {
  PluginInstance<Device> dev;
  RunInfo run;
  double t = kStart;

  PhasePower step(double dt) {
    PhasePower p = dev->step(t, dt, PortVoltage{});
    t += dt;
    return p;
  }
  /// Runs `seconds` with a physics step dt and returns the grid energy, kWh.
  double run_for(double seconds, double dt = 5.0) {
    double e = 0;
    for (double s = 0; s < seconds - 1e-9; s += dt) e += step(dt).p_total_kw() * dt / 3600.0;
    return e;
  }
  void set(std::vector<Setpoint> sp) { dev->apply(sp); }
};

inline DeviceUnderTest make_device(const std::string& plugin, const std::string& params,
                                   const std::string& phases = "abc", const std::string& name = "dev") {
  static PluginHost host({std::filesystem::path(EVGRID_PLUGIN_DIR)});
  auto lib = host.find(PluginKind::Device, plugin);
  DeviceUnderTest d;
  d.dev = PluginHost::create<Device>(lib, parse_plugin_params(*lib, params, "test.toml"));
  d.run.start_s = kStart;
  d.run.days = 1;
  d.run.dt_phys_s = 5;
  d.run.dt_ctrl_s = 30;
  d.dev->init(d.run, DeviceDescription{name, lib->role(), plugin, "", phases});
  return d;
}

inline std::string write_temp(const std::string& name, const std::string& body) {
  auto p = std::filesystem::temp_directory_path() / ("evgrid-devtest-" + std::to_string(getpid()) + "-" + name);
  std::ofstream(p) << body;
  return p.string();
}

}  // namespace evgrid::test
