// rt_mpc/formulation.hpp — the seed paper's RT-MPC (Section III-B) as an LP, and the reading of
// the LP's solution back into setpoints and predictions. README.md lists every term, constraint
// and reading of an ambiguous formula.
#pragma once

#include <string>
#include <vector>

#include "lp.hpp"
#include "mpc_instance.hpp"

namespace evgrid::rt_mpc {

/// Where the variables of each entity are in the LP (-1: not a variable).
struct Layout {
  int H = 1;
  // per BESS b, step j: index [b * H + j]
  std::vector<int> bess_pc, bess_pd, bess_qp, bess_qn;
  // per EV e, step j: index [e * H + j]; -1 for plugs without variables (fixed power)
  std::vector<int> ev_p;
  std::vector<double> ev_fixed_p;   ///< per EV: its power when it has no variables
  // per port d, step j: [d * H + j]; the port's total controllable P / Q (-1: none)
  std::vector<int> port_p, port_q;
  /// per port d, step j: the constant part of the port's total P / Q (forecasts, fixed plugs);
  /// the total is port_*_const + the port_* column's value (if any).
  std::vector<double> port_p_const, port_q_const;
  std::vector<int> ev_shortfall;    ///< per EV, -1 if no target term
  int disp_abs = -1;                ///< |error| of the current period
  std::vector<int> disp_abs_next;   ///< |error| of each of MpcInstance::next_periods
  std::vector<int> bess_terminal;   ///< per BESS, |SoC_end - soc_ref| (-1: no terminal term)
  std::vector<int> slack;           ///< relaxed problem: the slack columns
  /// p0 prediction: p0_j = p0_const[j] + sum over (p0_cols[j][t], p0_coef[j][t]) x
  std::vector<double> p0_const;
  std::vector<std::vector<int>> p0_cols;
  std::vector<std::vector<double>> p0_coef;
  /// BuildOptions::p0_variables: the free GCP power columns per step (else empty).
  std::vector<int> p0_var, q0_var;
};

struct BuildOptions {
  /// The GCP power p0_j, q0_j of every step is a free column (Layout::p0_var, q0_var) that the
  /// caller ties to the ports by its own (nonlinear) grid model; the LP then has no grid rows
  /// (ac_mpc). false: p0 from the instance's linearized model (or the copper plate).
  bool p0_variables = false;
};

struct Formulation {
  LpProblem lp;
  Layout layout;
  /// The presolve found a grid or device constraint that no control can satisfy (strict problem
  /// only; the relaxed problem puts slack on it instead).
  bool infeasible = false;
  std::string infeasible_detail;
  /// Non-finite data (NaN forecast, NaN sensitivity, ...): the LP cannot be solved.
  bool bad_data = false;
  std::string bad_data_detail;
  int rows_dropped = 0;             ///< grid rows the presolve proved redundant
};

/// Builds the LP. relaxed = true adds penalised slack to every grid row (voltages, currents,
/// GCP polygon).
Formulation build_lp(const MpcInstance& inst, bool relaxed = false, const BuildOptions& opt = {});

/// The solution in physical terms.
struct MpcSolution {
  std::vector<double> bess_p, bess_q;          ///< first step, per BESS
  std::vector<double> ev_p;                    ///< first step, per EV plug
  std::vector<double> p0;                      ///< predicted GCP power per step, kW
  std::vector<std::vector<double>> bess_soc;   ///< per BESS, SoC at the end of each step
  std::vector<std::vector<double>> bess_p_traj, bess_q_traj;
  std::vector<std::vector<double>> ev_soc;     ///< per EV, SoC at the end of each step
  std::vector<std::vector<double>> ev_p_traj;
  /// The current period's eps_hat + eps at the predicted trajectory, kWh (load convention: > 0 =
  /// less energy drawn than planned).
  double residual_error_kwh = 0.0;
  /// Per dispatch period in the horizon (the current one first, then MpcInstance::next_periods):
  /// its predicted energy error over its steps inside the horizon, kWh (the first = residual_error_kwh).
  std::vector<double> period_error_kwh;
  double max_slack = 0.0;                      ///< relaxed problem: largest slack (LP units)
};

MpcSolution extract_solution(const MpcInstance& inst, const Formulation& f, const std::vector<double>& x);

}  // namespace evgrid::rt_mpc
