// rt_mpc/synthetic.cpp — see synthetic.hpp.
#include "synthetic.hpp"

#include <random>

namespace evgrid::rt_mpc {

MpcInstance make_ell_like_instance(std::uint64_t seed, const SyntheticOptions& opt) {
  std::mt19937_64 rng(seed);
  auto U = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  MpcInstance x;
  x.k = opt.k;
  x.horizon = opt.horizon;
  x.dt_s = 30.0;
  // ports: 0 bess1, 1 bess2, 2 evcs1, 3 evcs2, 4 office_a, 5 office_b, 6 pv14, 7 pv16
  x.n_ports = 8;
  const int n = x.n_ports, H = x.horizon, c = x.cols();
  x.fixed_p.assign(static_cast<std::size_t>(n * H), 0.0);
  x.fixed_q.assign(static_cast<std::size_t>(n * H), 0.0);
  const double base[4] = {20.0, 5.0, -8.0, -20.0};
  for (int d = 4; d < 8; ++d) {
    const double b = base[d - 4] * U(0.7, 1.3);
    for (int j = 0; j < H; ++j) {
      x.fixed_p[static_cast<std::size_t>(d * H + j)] = b * (1.0 + U(-0.05, 0.05));
      x.fixed_q[static_cast<std::size_t>(d * H + j)] = d < 6 ? 0.3 * b : 0.0;
    }
  }
  BessPoint b1;
  b1.port = 0; b1.device = 0; b1.point = 0;
  b1.soc = U(0.3, 0.8); b1.soc_min = 0.2; b1.soc_max = 0.9; b1.capacity_kwh = 300;
  b1.eta_c = 0.95; b1.eta_d = 0.95; b1.p_min = -150; b1.p_max = 150; b1.q_min = -150; b1.q_max = 150;
  b1.s_max = 150; b1.p_meas = U(-20, 20);
  BessPoint b2 = b1;
  b2.port = 1; b2.device = 1;
  b2.soc = U(0.3, 0.8); b2.capacity_kwh = 25; b2.p_min = -25; b2.p_max = 25; b2.q_min = -25; b2.q_max = 25;
  b2.s_max = 25; b2.p_meas = U(-5, 5);
  x.bess = {b1, b2};
  x.station_plugs = {5, 3};
  x.station_p_max = {172, 32};  // EVCS1 and EVCS2 of the ELL grid
  const double pmax1[5] = {43, 22, 150, 150, 150}, pmax2[3] = {22, 22, 10};
  for (int s = 0; s < 2; ++s) {
    const int L = x.station_plugs[static_cast<std::size_t>(s)];
    for (int l = 0; l < L; ++l) {
      EvPoint e;
      e.port = 2 + s; e.device = 2 + s; e.point = l; e.station = s;
      e.connected = U(0, 1) < 0.8;
      e.soc = U(0.1, 0.7);
      e.capacity_kwh = U(30, 90);
      e.eta_c = 0.95;
      e.p_min = 0;
      e.p_max = e.connected ? (s == 0 ? pmax1[l] : pmax2[l]) * U(0.5, 1.0) : 0.0;
      e.soc_target_h = e.connected ? e.soc + U(0.0, 0.03) : kNaN;
      e.p_meas = e.connected ? e.p_max * U(0.2, 0.8) : 0.0;
      e.priority = e.connected ? U(0.0, 1.0) : 0.0;
      x.evs.push_back(e);
    }
  }
  // Operating point: the ports' powers at the previous solve.
  std::vector<double> xs(static_cast<std::size_t>(c), 0.0);
  for (int d = 4; d < 8; ++d) {
    xs[static_cast<std::size_t>(d)] = x.fixed_p[static_cast<std::size_t>(d * H)];
    xs[static_cast<std::size_t>(n + d)] = x.fixed_q[static_cast<std::size_t>(d * H)];
  }
  xs[2] = 60;
  xs[3] = 15;
  x.grid_valid = true;
  x.n_v = 60;
  x.n_i = 60;
  x.A_v.assign(static_cast<std::size_t>(x.n_v * c), 0.0);
  for (int r = 0; r < x.n_v; ++r) {
    double v0 = U(0.975, 1.02), ax = 0.0;
    for (int d = 0; d < n; ++d) {
      const double sp = -U(0.2, 2.0) * 1e-4, sq = -U(0.1, 1.0) * 1e-4;
      x.A_v[static_cast<std::size_t>(r * c + d)] = sp;
      x.A_v[static_cast<std::size_t>(r * c + n + d)] = sq;
      ax += sp * xs[static_cast<std::size_t>(d)] + sq * xs[static_cast<std::size_t>(n + d)];
    }
    x.b_v.push_back(v0 - ax);
    x.v_min.push_back(opt.tight && r % 15 == 0 ? v0 - 0.004 : 0.95);
    x.v_max.push_back(1.05);
  }
  x.A_i.assign(static_cast<std::size_t>(x.n_i * c), 0.0);
  for (int r = 0; r < x.n_i; ++r) {
    double ax = 0.0;
    for (int d = 0; d < n; ++d) {
      if (U(0, 1) < 0.5) continue;  // ports upstream of the line do not load it
      const double sp = U(0.5, 1.6), sq = U(0.1, 0.6);
      x.A_i[static_cast<std::size_t>(r * c + d)] = sp;
      x.A_i[static_cast<std::size_t>(r * c + n + d)] = sq;
      ax += sp * xs[static_cast<std::size_t>(d)] + sq * xs[static_cast<std::size_t>(n + d)];
    }
    const double i0 = U(20, 120);
    x.b_i.push_back(i0 - ax);
    x.i_max.push_back(opt.tight && r % 20 == 3 ? i0 + 8.0 : i0 + U(150, 400));
  }
  x.A_0.assign(static_cast<std::size_t>(2 * c), 0.0);
  double p0s = 0.0;
  for (int d = 0; d < n; ++d) {
    x.A_0[static_cast<std::size_t>(d)] = 1.0 + U(0.0, 0.03);
    x.A_0[static_cast<std::size_t>(c + n + d)] = 1.0 + U(0.0, 0.05);
    x.A_0[static_cast<std::size_t>(c + d)] = U(0.0, 0.02);
    p0s += x.A_0[static_cast<std::size_t>(d)] * xs[static_cast<std::size_t>(d)];
  }
  x.b_0 = {U(0.5, 2.0), U(-1.0, 1.0)};
  x.s_max_kva = 400;
  x.p_disp_kw = p0s + x.b_0[0] + U(-40, 40);
  x.past_error_kwh = (10 - H) * 30.0 / 3600.0 * U(-20, 20);
  return x;
}

}  // namespace evgrid::rt_mpc
