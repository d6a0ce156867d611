// ac_mpc/ac_network.cpp — see ac_network.hpp.
#include "ac_network.hpp"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <unordered_map>

#include <evgrid/errors.hpp>

namespace evgrid::ac_mpc {

namespace {

// A bus is eliminated while it has at most this many neighbouring buses: 2 keeps the reduced
// network as sparse as the original (measured: eliminating 3-neighbour junctions too kept 252
// instead of 330 of the European LV feeder's 2721 nodes, but the fill made Ipopt's solves fail).
constexpr std::size_t kMaxDegree = 2;

/// Adds c * g to f (merging equal nodes).
void add_scaled(std::map<int, Complex>& f, const LinearMap& g, Complex c) {
  for (std::size_t t = 0; t < g.node.size(); ++t) f[g.node[t]] += c * g.coef[t];
}

LinearMap to_map(const std::map<int, Complex>& f) {
  LinearMap m;
  for (const auto& [k, c] : f) {
    if (c == Complex{}) continue;
    m.node.push_back(k);
    m.coef.push_back(c);
  }
  return m;
}

}  // namespace

Complex evaluate(const LinearMap& f, const std::vector<Complex>& v_kept) {
  Complex s{};
  for (std::size_t t = 0; t < f.node.size(); ++t) s += f.coef[t] * v_kept[static_cast<std::size_t>(f.node[t])];
  return s;
}

ReducedNetwork reduce(const NetworkModel& m) {
  const int n = static_cast<int>(m.nodes.size());
  if (n == 0) throw Error("ac_mpc: the grid has no nodes");
  std::vector<bool> is_source(static_cast<std::size_t>(n), false);
  for (int s : m.source_nodes) {
    if (s < 0) continue;
    if (s >= n) throw Error("ac_mpc: source node out of range");
    is_source[static_cast<std::size_t>(s)] = true;
  }
  if (m.source_nodes[0] < 0 && m.source_nodes[1] < 0 && m.source_nodes[2] < 0)
    throw Error("ac_mpc: the grid model has no source nodes");
  const std::string& src_bus = m.nodes[static_cast<std::size_t>(
      *std::find_if(m.source_nodes.begin(), m.source_nodes.end(), [](int s) { return s >= 0; }))].bus;
  for (const auto& dn : m.device_nodes)
    for (int x : dn)
      if (x >= 0 && m.nodes[static_cast<std::size_t>(x)].bus == src_bus)
        throw Error("ac_mpc: a device is connected at the source bus " + src_bus +
                    " (expected devices behind the GCP: the source's power is the GCP power)");

  // Scaled admittance (pu): Yhat_ab = base_a base_b Y_ab / 1000.
  auto base = [&](int i) { return m.nodes[static_cast<std::size_t>(i)].base_volts; };
  std::vector<std::unordered_map<int, Complex>> Y(static_cast<std::size_t>(n));
  for (const auto& e : m.y) {
    if (e.row < 0 || e.row >= n || e.col < 0 || e.col >= n) throw Error("ac_mpc: admittance entry out of range");
    Y[static_cast<std::size_t>(e.row)][e.col] += e.y * base(e.row) * base(e.col) / 1000.0;
  }

  // Buses and which of them may be eliminated (every node without injection, not the source).
  std::map<std::string, int> bus_id;
  std::vector<int> node_bus(static_cast<std::size_t>(n));
  std::vector<std::vector<int>> bus_nodes;
  for (int i = 0; i < n; ++i) {
    const auto [it, added] = bus_id.emplace(m.nodes[static_cast<std::size_t>(i)].bus, static_cast<int>(bus_nodes.size()));
    if (added) bus_nodes.emplace_back();
    node_bus[static_cast<std::size_t>(i)] = it->second;
    bus_nodes[static_cast<std::size_t>(it->second)].push_back(i);
  }
  const int nb = static_cast<int>(bus_nodes.size());
  std::vector<bool> candidate(static_cast<std::size_t>(nb), true), gone(static_cast<std::size_t>(n), false);
  for (int i = 0; i < n; ++i)
    if (!m.nodes[static_cast<std::size_t>(i)].zero_injection || is_source[static_cast<std::size_t>(i)])
      candidate[static_cast<std::size_t>(node_bus[static_cast<std::size_t>(i)])] = false;
  auto neighbour_buses = [&](int b) {
    std::set<int> s;
    for (int i : bus_nodes[static_cast<std::size_t>(b)])
      for (const auto& [k, y] : Y[static_cast<std::size_t>(i)]) {
        const int bk = node_bus[static_cast<std::size_t>(k)];
        if (bk != b) s.insert(bk);
      }
    return s;
  };

  // Elimination record: V_e = sum_k coef v_k over the nodes adjacent at elimination time.
  std::vector<int> order;
  std::vector<std::vector<std::pair<int, Complex>>> back(static_cast<std::size_t>(n));
  auto eliminate_node = [&](int e) -> bool {
    auto& row = Y[static_cast<std::size_t>(e)];
    const auto self = row.find(e);
    double scale = 0;
    for (const auto& [k, y] : row) scale = std::max(scale, std::abs(y));
    if (self == row.end() || std::abs(self->second) <= 1e-10 * scale) return false;
    const Complex p = self->second;
    std::vector<std::pair<int, Complex>> nb_e;
    for (const auto& [k, y] : row)
      if (k != e) nb_e.emplace_back(k, y);
    for (const auto& [k, y] : nb_e) back[static_cast<std::size_t>(e)].emplace_back(k, -y / p);
    for (const auto& [a, ya] : nb_e) {
      auto& ra = Y[static_cast<std::size_t>(a)];
      const Complex yae = ra[e];
      for (const auto& [b, yeb] : nb_e) ra[b] -= yae * yeb / p;
      ra.erase(e);
    }
    row.clear();
    gone[static_cast<std::size_t>(e)] = true;
    order.push_back(e);
    return true;
  };
  std::deque<int> queue;
  for (int b = 0; b < nb; ++b)
    if (candidate[static_cast<std::size_t>(b)]) queue.push_back(b);
  std::vector<bool> done(static_cast<std::size_t>(nb), false);
  while (!queue.empty()) {
    const int b = queue.front();
    queue.pop_front();
    if (done[static_cast<std::size_t>(b)] || !candidate[static_cast<std::size_t>(b)]) continue;
    const std::set<int> nbrs = neighbour_buses(b);
    if (nbrs.size() > kMaxDegree) continue;  // a junction (for now): may become a chain later
    bool all = true;
    for (int i : bus_nodes[static_cast<std::size_t>(b)])
      if (!gone[static_cast<std::size_t>(i)]) all = eliminate_node(i) && all;
    done[static_cast<std::size_t>(b)] = true;
    if (!all) candidate[static_cast<std::size_t>(b)] = false;
    for (int x : nbrs)
      if (candidate[static_cast<std::size_t>(x)] && !done[static_cast<std::size_t>(x)]) queue.push_back(x);
  }

  ReducedNetwork r;
  r.kept_index.assign(static_cast<std::size_t>(n), -1);
  for (int i = 0; i < n; ++i)
    if (!gone[static_cast<std::size_t>(i)]) {
      r.kept_index[static_cast<std::size_t>(i)] = static_cast<int>(r.kept.size());
      r.kept.push_back(i);
      r.kind.push_back(is_source[static_cast<std::size_t>(i)] ? ReducedNetwork::Kind::Source
                       : m.nodes[static_cast<std::size_t>(i)].zero_injection ? ReducedNetwork::Kind::ZeroInjection
                                                                             : ReducedNetwork::Kind::Injection);
    }
  r.eliminated = n - static_cast<int>(r.kept.size());
  r.y.resize(r.kept.size());
  for (std::size_t a = 0; a < r.kept.size(); ++a) {
    for (const auto& [k, y] : Y[static_cast<std::size_t>(r.kept[a])]) {
      if (y == Complex{}) continue;
      r.y[a].emplace_back(r.kept_index[static_cast<std::size_t>(k)], y);
    }
    std::sort(r.y[a].begin(), r.y[a].end(), [](const auto& x, const auto& z) { return x.first < z.first; });
  }
  // Node maps: kept nodes are themselves; eliminated ones by back-substitution in reverse order.
  r.node_map.resize(static_cast<std::size_t>(n));
  for (std::size_t a = 0; a < r.kept.size(); ++a) r.node_map[static_cast<std::size_t>(r.kept[a])] = {{static_cast<int>(a)}, {Complex(1.0, 0.0)}};
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    std::map<int, Complex> f;
    for (const auto& [k, c] : back[static_cast<std::size_t>(*it)]) add_scaled(f, r.node_map[static_cast<std::size_t>(k)], c);
    r.node_map[static_cast<std::size_t>(*it)] = to_map(f);
  }
  // Branch currents, A: sum_j y_tj V_j with V_j = base_j v_j.
  r.branch_map.resize(m.branches.size());
  for (std::size_t bi = 0; bi < m.branches.size(); ++bi) {
    const auto& br = m.branches[bi];
    const std::size_t k = br.terminals.size();
    r.branch_map[bi].resize(k);
    for (std::size_t t = 0; t < k; ++t) {
      std::map<int, Complex> f;
      for (std::size_t j = 0; j < k; ++j) {
        const int nd = br.terminals[j];
        if (nd < 0) continue;
        add_scaled(f, r.node_map[static_cast<std::size_t>(nd)], br.y[t * k + j] * base(nd));
      }
      r.branch_map[bi][t] = to_map(f);
    }
  }
  // Source: kept indices and the scaled Thevenin admittance.
  for (std::size_t p = 0; p < 3; ++p) {
    const int s = m.source_nodes[p];
    r.source[p] = s >= 0 ? r.kept_index[static_cast<std::size_t>(s)] : -1;
  }
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = 0; b < 3; ++b) {
      const int sa = m.source_nodes[a], sb = m.source_nodes[b];
      if (sa < 0 || sb < 0) continue;
      r.ysc[a * 3 + b] = m.source_y[a * 3 + b] * base(sa) * base(sb) / 1000.0;
    }
  return r;
}

}  // namespace evgrid::ac_mpc
