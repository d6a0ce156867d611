// evgrid/grid/estimation_model.hpp — the grid as estimators see it (evgrid/network_model.hpp),
// built from a PowerFlow, and the measurement channels of PMUs and power meters placed at buses.
//
// Failure modes: throws evgrid::Error naming the bus for an unknown bus, or a power meter at a
// bus without a device.
#pragma once

#include <complex>
#include <span>
#include <string>
#include <vector>

#include "evgrid/grid/power_flow.hpp"
#include "evgrid/network_model.hpp"

namespace evgrid::grid {

/// The network model of `pf` with one device per port in `device_ports` (wye ports; the port's
/// injections are phases device_phases[d][k], 0 = a, 1 = b, 2 = c, in order).
NetworkModel build_network_model(const PowerFlow& pf, const std::vector<PortId>& device_ports,
                                 const std::vector<std::vector<int>>& device_phases);

/// Standard uncertainty of an instrument, for MeasurementChannel::std_rel / std_abs.
struct ChannelAccuracy {
  double std_rel = 0.0;
  double std_abs = 0.0;
};

/// A PMU at `bus`: the voltage phasor of each phase node, then the current phasor of each phase
/// conductor of every branch end at the bus ("pmu.BUS.v.a", "pmu.BUS.i.line.l3.a").
std::vector<MeasurementChannel> pmu_channels(const NetworkModel& model, const std::string& bus, ChannelAccuracy voltage,
                                             ChannelAccuracy current);

/// A power meter at `bus`: the total power drawn at each phase node of the bus where something
/// draws power (devices, the grid file's loads; "meter.BUS.s.a"). Throws if nothing does.
std::vector<MeasurementChannel> meter_channels(const NetworkModel& model, const std::string& bus, ChannelAccuracy power);

/// The value a channel measures at the node voltages v (V, NetworkModel order), without error:
/// a voltage or current phasor (V, A); for a power channel, the power the node draws from the
/// network, -V_i conj((Y V)_i) / 1000 (kVA, load convention: at a load-flow solution, the
/// devices' power there).
std::complex<double> channel_value(const NetworkModel& model, const MeasurementChannel& channel,
                                   std::span<const std::complex<double>> v);

}  // namespace evgrid::grid
