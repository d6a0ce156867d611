// ac_mpc/ac_network.hpp — the grid as ac_mpc's optimization sees it: the network's admittance
// model (evgrid/network_model.hpp) with the source's Thevenin equivalent, in per unit, reduced
// EXACTLY by eliminating nodes where no current is injected (Kron reduction), and the linear maps
// that give every eliminated node's voltage and every branch current from the kept nodes.
//
// Units: voltages in pu of each node's L-N base (NetworkModel::Node::base_volts); the scaled
// admittance Yhat_ab = base_a * base_b * Y_ab / 1000 makes v_a * conj(sum_b Yhat_ab v_b) the
// power injected into the network at node a in kVA (generator convention: a load draws -S).
//
// Which nodes are eliminated: all nodes of every bus that has no device, no load and is not the
// source bus, and that has at most two neighbouring buses when it is eliminated (chains of
// cable segments, dead ends), repeatedly. Eliminating such a bus connects its two neighbours
// directly, so the reduced network stays as sparse as the original one (a radial feeder stays a
// tree); junctions with three or more neighbours are kept, with their zero-injection equations.
// The reduction is exact: the kept nodes' voltages satisfy the reduced equations if and only if
// the full network's equations hold with the eliminated voltages of eliminated_voltage().
#pragma once

#include <array>
#include <complex>
#include <string>
#include <vector>

#include <evgrid/network_model.hpp>

namespace evgrid::ac_mpc {

using Complex = std::complex<double>;

/// A linear function of the kept nodes' voltages: sum_t coef[t] * v[node[t]] (pu or A).
struct LinearMap {
  std::vector<int> node;      ///< indices into ReducedNetwork::kept
  std::vector<Complex> coef;
};

struct ReducedNetwork {
  /// Kept nodes: indices into NetworkModel::nodes.
  std::vector<int> kept;
  /// For every node of the network: its index in `kept`, or -1 if eliminated.
  std::vector<int> kept_index;
  /// Reduced scaled admittance among kept nodes, row-wise: row a has (col, Yhat) pairs.
  std::vector<std::vector<std::pair<int, Complex>>> y;
  /// Kind of every kept node.
  enum class Kind { Injection, ZeroInjection, Source };
  std::vector<Kind> kind;
  /// Source: kept indices of phase a, b, c and the scaled short-circuit admittance (3x3,
  /// row-major) between the internal EMF and those nodes: the source injects
  /// sum_b Ysc_ab (e_b - v_b) (pu-scaled like y).
  std::array<int, 3> source{-1, -1, -1};
  std::array<Complex, 9> ysc{};
  /// Every network node's voltage as a map of the kept nodes (kept nodes: themselves).
  std::vector<LinearMap> node_map;
  /// Per branch (NetworkModel::branches) and terminal: the current into the branch at that
  /// terminal, A, as a map of the kept nodes' pu voltages.
  std::vector<std::vector<LinearMap>> branch_map;
  int eliminated = 0;
};

/// Builds the reduced network. Throws evgrid::Error if the model has no source or a device or a
/// load sits on the source bus (ac_mpc's GCP power is the source's; README).
ReducedNetwork reduce(const NetworkModel& m);

/// Evaluates a map at the kept nodes' voltages.
Complex evaluate(const LinearMap& f, const std::vector<Complex>& v_kept);

}  // namespace evgrid::ac_mpc
