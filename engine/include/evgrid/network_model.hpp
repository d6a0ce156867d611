// evgrid/network_model.hpp — the grid as a state estimator knows it, and the measurements the
// site's instruments deliver (scenario table [measurements], docs/scenarios.md).
//
// The engine hands an estimator (RunInfo::network, RunInfo::channels) the network's admittance
// model and the list of measurement channels once, at init; every control step,
// Measurements::channels holds each channel's reading. A reading is what the instrument reports,
// never the truth: the engine adds the instrument's error (a gain and phase error fixed for the
// run, per channel, plus random noise per reading) to the true value averaged over the control
// step (a phasor data concentrator's mean of the PMU frames).
//
// Units and signs: volts, amperes, kVA; phasors are RMS phasors in the source's angle
// reference (the source's phase a at its configured angle). Power channels are LOAD CONVENTION
// (positive = consumption by the devices at the node). Node voltages are phase-to-ground.
//
// Nodes: every unknown node of the load flow (the bus phase nodes and any other conductor node,
// e.g. a neutral that is not solidly grounded), in the order of NetworkModel::nodes; the state an
// estimator returns (GridState::node_v) uses the same order.
#pragma once

#include <array>
#include <complex>
#include <cstdint>
#include <string>
#include <vector>

namespace evgrid {

struct NetworkModel {
  struct Node {
    std::string bus;
    int number = 0;             ///< 1, 2, 3 = phase a, b, c; 4+ other conductors
    double base_volts = 0.0;    ///< the bus's line-to-neutral base, V
    /// No device, no load of the grid file and not the source bus: the current injected there
    /// is zero (an exact "virtual measurement" for an estimator).
    bool zero_injection = false;
  };
  std::vector<Node> nodes;

  /// Bus admittance matrix of the branches and shunt elements (no loads, no devices, no source
  /// impedance), S: the current the source and the devices inject into the network at node i is
  /// sum_j Y_ij V_j. Entries are unique (row, col) pairs.
  struct Entry {
    int row = 0, col = 0;
    std::complex<double> y;
  };
  std::vector<Entry> y;

  /// Lines, switches and transformers. The current flowing into the branch at terminal t is
  /// sum_j y[t * terminals.size() + j] V[terminals[j]] (ground terminals, -1, have V = 0).
  struct Branch {
    std::string name;                ///< "line.l1", "transformer.ta", ...
    std::string from_bus, to_bus;
    std::vector<int> terminals;      ///< node index per conductor, -1 = ground
    std::size_t n_from = 0;          ///< the first n_from terminals are at from_bus
    std::vector<int> from_numbers, to_numbers;  ///< node numbers of the two ends' conductors
    std::vector<std::complex<double>> y;         ///< primitive admittance, row-major, S
    double rating_a = 0.0;           ///< ampacity (0 = unknown)
  };
  std::vector<Branch> branches;

  /// The GCP (source) bus's phase nodes a, b, c (-1 where absent). The GCP power is the power
  /// the source delivers into the network there: sum_k V_k conj((Y V)_k), kVA / 1000.
  std::array<int, 3> source_nodes{-1, -1, -1};
  /// The source's Thevenin equivalent as the grid file states it (the upstream network's
  /// short-circuit impedance): the current the source injects into its bus's phase nodes is
  /// source_y (E - V_source), with E the internal EMF phasors (not given: an operator knows the
  /// impedance, not the upstream voltage; ac_mpc identifies E from the estimated state).
  /// 3 x 3, row-major, S; all zero if the source is ideal or absent.
  std::array<std::complex<double>, 9> source_y{};
  /// Per device (scenario order), the node of phase a, b, c it draws from (-1: not connected).
  std::vector<std::array<int, 3>> device_nodes;
};

/// One instrument channel of the site (scenario [measurements]).
struct MeasurementChannel {
  enum class Kind : std::uint32_t {
    Voltage = 1,  ///< node voltage phasor, V (node)
    Current = 2,  ///< branch current phasor at one end, into the branch, A (branch, terminal)
    Power = 3     ///< power drawn at one node (its devices and the grid file's loads there), kW + j kvar, load convention (node)
  };
  Kind kind = Kind::Voltage;
  std::string name;        ///< "pmu.B04.v.a", "pmu.B04.i.line.l3.a", "meter.B20.s.b"
  int node = -1;           ///< Voltage, Power: index into NetworkModel::nodes
  int branch = -1;         ///< Current: index into NetworkModel::branches
  int terminal = -1;       ///< Current: terminal index into Branch::terminals
  /// The channel's standard uncertainty, as an estimator weights it: each of the real and
  /// imaginary parts has standard deviation std_rel * |reading| + std_abs (the combined gain,
  /// phase and noise errors the scenario declares; units of the reading).
  double std_rel = 0.0;
  double std_abs = 0.0;
};

}  // namespace evgrid
