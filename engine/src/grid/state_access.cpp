// The load-flow state as a vector (set_state, node_voltages) and the admittance model a state
// estimator works with (see evgrid/grid/power_flow.hpp).
#include <cmath>
#include <map>
#include <stdexcept>

#include "evgrid/grid/power_flow.hpp"
#include "power_flow_impl.hpp"

namespace evgrid::grid {

std::vector<Complex> PowerFlow::node_voltages() const {
  const auto& I = *impl_;
  return std::vector<Complex>(I.v.begin(), I.v.begin() + I.n);
}
std::size_t PowerFlow::node_bus(std::size_t node) const { return impl_->node_bus.at(node); }
int PowerFlow::node_number(std::size_t node) const { return impl_->node_num.at(node); }
double PowerFlow::node_base_volts(std::size_t node) const { return impl_->vbase.at(node); }

void PowerFlow::set_state(std::span<const Complex> v) {
  auto& I = *impl_;
  if (v.size() != static_cast<std::size_t>(I.n))
    throw std::invalid_argument("set_state: expected " + std::to_string(I.n) + " node voltages, got " + std::to_string(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i].real()) || !std::isfinite(v[i].imag()))
      throw std::invalid_argument("set_state: node voltage " + std::to_string(i) + " is not finite");
    I.v[i] = v[i];
  }
  I.factor_valid = false;
  I.status = SolveStatus{};
  I.status.converged = true;
  I.status.message = "state set by set_state()";
}

Complex PowerFlow::network_side_source_power_kva() const {
  const auto& I = *impl_;
  const auto& src = I.stamps[I.source_stamp];
  Complex cur[3] = {};
  // Currents into the network elements (every stamp but the source) at the source bus nodes.
  for (std::size_t si = 0; si < I.stamps.size(); ++si) {
    if (si == I.source_stamp) continue;
    const auto& st = I.stamps[si];
    bool touches = false;
    for (int nd : st.nodes)
      for (std::size_t k = 3; k < 6; ++k) touches = touches || nd == src.nodes[k];
    if (!touches) continue;
    const auto c = I.stamp_currents(st);
    for (std::size_t j = 0; j < st.nodes.size(); ++j)
      for (std::size_t k = 3; k < 6; ++k)
        if (st.nodes[j] == src.nodes[k]) cur[k - 3] += c[j];
  }
  // Loads and ports at the source bus.
  for (const auto& inj : I.injections) {
    Complex i, A, B;
    I.eval_injection(inj, i, A, B);
    for (std::size_t k = 3; k < 6; ++k) {
      if (inj.a == src.nodes[k]) cur[k - 3] += i;
      if (inj.b == src.nodes[k]) cur[k - 3] -= i;
    }
  }
  Complex s{};
  for (std::size_t k = 3; k < 6; ++k) s += I.node_v(src.nodes[k]) * std::conj(cur[k - 3]);
  return s / 1000.0;
}

AdmittanceModel admittance_model(const PowerFlow& pf) {
  const auto& I = pf.impl();
  AdmittanceModel m;
  std::map<std::pair<int, int>, Complex> acc;
  for (std::size_t si = 0; si < I.stamps.size(); ++si) {
    if (si == I.source_stamp) continue;
    const auto& st = I.stamps[si];
    for (std::size_t r = 0; r < st.nodes.size(); ++r) {
      if (st.nodes[r] < 0 || st.nodes[r] >= I.n) continue;
      for (std::size_t c = 0; c < st.nodes.size(); ++c) {
        if (st.nodes[c] < 0 || st.nodes[c] >= I.n) continue;
        acc[{st.nodes[r], st.nodes[c]}] += st.y(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
      }
    }
  }
  for (const auto& [rc, y] : acc) m.y.push_back({rc.first, rc.second, y});
  for (const auto& br : I.branches) {
    AdmittanceModel::Branch b;
    const auto& st = I.stamps[br.stamp];
    b.name = br.name;
    b.from_bus = br.from_bus;
    b.to_bus = br.to_bus;
    b.terminals = st.nodes;
    for (int& t : b.terminals)
      if (t >= I.n) t = -1;  // never: branches do not touch the source's internal nodes
    b.n_from = br.n_from;
    b.from_nodes = br.from_nodes;
    b.to_nodes = br.to_nodes;
    const auto k = st.nodes.size();
    b.y.resize(k * k);
    for (std::size_t r = 0; r < k; ++r)
      for (std::size_t c = 0; c < k; ++c) b.y[r * k + c] = st.y(static_cast<Eigen::Index>(r), static_cast<Eigen::Index>(c));
    b.rating_amps = br.rating;
    m.branches.push_back(std::move(b));
  }
  const auto& src = I.stamps[I.source_stamp];
  for (std::size_t k = 3; k < 6; ++k) m.source_nodes.push_back(src.nodes[k] < I.n ? src.nodes[k] : -1);
  m.source_y.resize(9);
  for (Eigen::Index r = 0; r < 3; ++r)
    for (Eigen::Index c = 0; c < 3; ++c) m.source_y[static_cast<std::size_t>(r * 3 + c)] = src.y(r, c);
  m.has_load.assign(static_cast<std::size_t>(I.n), false);
  for (const auto& inj : I.injections) {
    if (inj.load < 0) continue;
    if (inj.a >= 0) m.has_load[static_cast<std::size_t>(inj.a)] = true;
    if (inj.b >= 0) m.has_load[static_cast<std::size_t>(inj.b)] = true;
  }
  for (const auto& port : I.ports) {
    std::vector<int> nodes;
    for (std::size_t k : port.injections) nodes.push_back(I.injections[k].a);
    m.port_nodes.push_back(std::move(nodes));
  }
  return m;
}

}  // namespace evgrid::grid
