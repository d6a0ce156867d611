// The estimators' network model and the channels of PMUs and meters (see
// evgrid/grid/estimation_model.hpp).
#include "evgrid/grid/estimation_model.hpp"

#include "evgrid/errors.hpp"

namespace evgrid::grid {

NetworkModel build_network_model(const PowerFlow& pf, const std::vector<PortId>& device_ports,
                                 const std::vector<std::vector<int>>& device_phases) {
  const AdmittanceModel a = admittance_model(pf);
  const std::size_t n = pf.num_nodes();
  std::vector<bool> injection(a.has_load);
  for (const auto& pn : a.port_nodes)
    for (int id : pn)
      if (id >= 0) injection[static_cast<std::size_t>(id)] = true;
  for (int id : a.source_nodes)
    if (id >= 0) injection[static_cast<std::size_t>(id)] = true;
  NetworkModel m;
  for (std::size_t i = 0; i < n; ++i)
    m.nodes.push_back({pf.bus_name(pf.node_bus(i)), pf.node_number(i), pf.node_base_volts(i), !injection[i]});
  for (const auto& e : a.y) m.y.push_back({e.row, e.col, e.y});
  for (const auto& b : a.branches)
    m.branches.push_back({b.name, b.from_bus, b.to_bus, b.terminals, b.n_from, b.from_nodes, b.to_nodes, b.y, b.rating_amps});
  for (std::size_t k = 0; k < 3 && k < a.source_nodes.size(); ++k) m.source_nodes[k] = a.source_nodes[k];
  for (std::size_t k = 0; k < 9 && k < a.source_y.size(); ++k) m.source_y[k] = a.source_y[k];
  for (std::size_t d = 0; d < device_ports.size(); ++d) {
    std::array<int, 3> nodes{-1, -1, -1};
    const auto& pn = a.port_nodes.at(device_ports[d]);
    for (std::size_t k = 0; k < device_phases[d].size() && k < pn.size(); ++k)
      nodes[static_cast<std::size_t>(device_phases[d][k])] = pn[k];
    m.device_nodes.push_back(nodes);
  }
  return m;
}

namespace {
bool same_bus(const std::string& a, const std::string& b) { return to_lower(a) == to_lower(b); }
char phase(int number) { return static_cast<char>('a' + number - 1); }

std::string bus_name_of(const NetworkModel& m, const std::string& bus) {
  for (const auto& nd : m.nodes)
    if (same_bus(nd.bus, bus)) return nd.bus;
  throw Error("bus '" + bus + "' is not in the grid");
}
}  // namespace

std::vector<MeasurementChannel> pmu_channels(const NetworkModel& m, const std::string& bus, ChannelAccuracy v,
                                             ChannelAccuracy i) {
  const std::string name = bus_name_of(m, bus);
  std::vector<MeasurementChannel> out;
  for (std::size_t k = 0; k < m.nodes.size(); ++k) {
    const auto& nd = m.nodes[k];
    if (!same_bus(nd.bus, name) || nd.number < 1 || nd.number > 3) continue;
    MeasurementChannel ch;
    ch.kind = MeasurementChannel::Kind::Voltage;
    ch.name = "pmu." + name + ".v." + phase(nd.number);
    ch.node = static_cast<int>(k);
    ch.std_rel = v.std_rel;
    ch.std_abs = v.std_abs;
    out.push_back(ch);
  }
  for (std::size_t bi = 0; bi < m.branches.size(); ++bi) {
    const auto& br = m.branches[bi];
    for (int end = 0; end < 2; ++end) {
      if (!same_bus(end == 0 ? br.from_bus : br.to_bus, name)) continue;
      const auto& nums = end == 0 ? br.from_numbers : br.to_numbers;
      for (std::size_t c = 0; c < nums.size(); ++c) {
        if (nums[c] < 1 || nums[c] > 3) continue;
        MeasurementChannel ch;
        ch.kind = MeasurementChannel::Kind::Current;
        ch.name = "pmu." + name + ".i." + br.name + "." + phase(nums[c]);
        ch.branch = static_cast<int>(bi);
        ch.terminal = static_cast<int>(end == 0 ? c : br.n_from + c);
        ch.std_rel = i.std_rel;
        ch.std_abs = i.std_abs;
        out.push_back(ch);
      }
    }
  }
  return out;
}

std::vector<MeasurementChannel> meter_channels(const NetworkModel& m, const std::string& bus, ChannelAccuracy s) {
  const std::string name = bus_name_of(m, bus);
  std::vector<MeasurementChannel> out;
  for (std::size_t k = 0; k < m.nodes.size(); ++k) {
    const auto& nd = m.nodes[k];
    if (!same_bus(nd.bus, name) || nd.number < 1 || nd.number > 3) continue;
    if (nd.zero_injection) continue;  // nothing draws power there
    MeasurementChannel ch;
    ch.kind = MeasurementChannel::Kind::Power;
    ch.name = "meter." + name + ".s." + phase(nd.number);
    ch.node = static_cast<int>(k);
    ch.std_rel = s.std_rel;
    ch.std_abs = s.std_abs;
    out.push_back(ch);
  }
  if (out.empty()) throw Error("bus '" + bus + "' has no device, no load and no source; expected buses where power is drawn (a meter reads the node's total)");
  return out;
}

std::complex<double> channel_value(const NetworkModel& m, const MeasurementChannel& c, std::span<const std::complex<double>> v) {
  using Kind = MeasurementChannel::Kind;
  if (c.kind == Kind::Voltage) return v[static_cast<std::size_t>(c.node)];
  if (c.kind == Kind::Current) {
    const auto& br = m.branches[static_cast<std::size_t>(c.branch)];
    const std::size_t k = br.terminals.size(), t = static_cast<std::size_t>(c.terminal);
    std::complex<double> i{};
    for (std::size_t j = 0; j < k; ++j)
      if (br.terminals[j] >= 0) i += br.y[t * k + j] * v[static_cast<std::size_t>(br.terminals[j])];
    return i;
  }
  std::complex<double> inj{};
  for (const auto& e : m.y)
    if (e.row == c.node) inj += e.y * v[static_cast<std::size_t>(e.col)];
  return -v[static_cast<std::size_t>(c.node)] * std::conj(inj) / 1000.0;
}

}  // namespace evgrid::grid
