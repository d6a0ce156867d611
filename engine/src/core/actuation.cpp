#include "actuation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "evgrid/errors.hpp"

namespace evgrid {

void clip_setpoints(const std::string& device, const std::vector<PointStatus>& st, std::vector<Setpoint>& sp,
                    const std::function<void(const std::string&)>& note) {
  if (sp.size() != st.size()) {
    throw RunError("controller returned " + std::to_string(sp.size()) + " setpoints for device '" +
                   device + "', which has " + std::to_string(st.size()) + " control points");
  }
  for (std::size_t i = 0; i < sp.size(); ++i) {
    Setpoint& s = sp[i];
    const PointStatus& p = st[i];
    const std::string point = p.name.empty() ? "" : "." + p.name;
    char buf[160];
    // A quantity the point does not let the controller set is dropped; else it is clamped.
    auto bound = [&](double& v, bool controllable, double lo, double hi, const char* what, const char* unit) {
      if (std::isnan(v)) return;
      if (!controllable) {
        note(what + point + ": not controllable, setpoint dropped");
        v = kNaN;
      } else if (v < lo || v > hi) {
        const double c = std::clamp(v, lo, hi);
        std::snprintf(buf, sizeof buf, "%s%s: %.6g %s outside [%.6g, %.6g], set to %.6g", what, point.c_str(), v,
                      unit, lo, hi, c);
        note(buf);
        v = c;
      }
    };
    bound(s.p_kw, p.controllable_p, p.p_min_kw, p.p_max_kw, "p", "kW");
    bound(s.q_kvar, p.controllable_q, p.q_min_kvar, p.q_max_kvar, "q", "kvar");
    if (std::isfinite(p.s_max_kva) && (!std::isnan(s.p_kw) || !std::isnan(s.q_kvar))) {
      double pp = std::isnan(s.p_kw) ? p.p_kw : s.p_kw;
      double qq = std::isnan(s.q_kvar) ? p.q_kvar : s.q_kvar;
      double smag = std::hypot(pp, qq);
      if (smag > p.s_max_kva * (1 + 1e-12)) {
        // Keep the active power where possible; reduce reactive power first, then scale.
        double pmax = std::min(std::fabs(pp), p.s_max_kva);
        double qmax = std::sqrt(std::max(0.0, p.s_max_kva * p.s_max_kva - pmax * pmax));
        double np = std::copysign(pmax, pp), nq = std::clamp(qq, -qmax, qmax);
        std::snprintf(buf, sizeof buf, "s%s: |%.6g + j%.6g| kVA above %.6g kVA, set to %.6g + j%.6g",
                      point.c_str(), pp, qq, p.s_max_kva, np, nq);
        note(buf);
        if (!std::isnan(s.p_kw)) s.p_kw = np;
        if (!std::isnan(s.q_kvar) || nq != qq) s.q_kvar = nq;
      }
    }
  }
}

}  // namespace evgrid
