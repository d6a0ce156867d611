// rt_mpc/ipopt_ldl.cpp — sparse LDL^T (constrained minimum-degree ordering, no pivoting) behind Ipopt's MA27 interface.
// See ipopt_ldl.hpp for what Ipopt expects and why. The factorization is the up-looking LDL^T of
// T. A. Davis ("Algorithm 849: A concise sparse Cholesky factorization package", ACM TOMS 2005),
// written here from its description.
//
// Array layout (all indices 0-based inside, Ipopt's IRN/ICN are 1-based):
//   IKEEP (3n ints, set by MA27AD, kept by Ipopt): [perm n][class n][unused n],
//         perm[k] = original index of the k-th pivot, class: see order() below.
//   IW    (set by MA27BD, read by MA27CD): [magic, n, nnz(L), 0][perm n][Lp n+1][Li nnz(L)]
//   A     (input: the nz values; output): [Lx nnz(L)][D n]
#include "ipopt_ldl.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <vector>

#include <suitesparse/camd.h>

// Ipopt's HSL loader (ThirdParty/HSL/loadHSL.c, exported by libipopt but not in its installed
// headers). Weak: an Ipopt built without the loader leaves it null and MUMPS stays in use.
extern "C" {
using Ma27ad = void (*)(int*, int*, const int*, const int*, int*, int*, int*, int*, int*, int*, int*, double*,
                        int*, double*);
using Ma27bd = void (*)(int*, int*, const int*, const int*, double*, int*, int*, int*, int*, int*, int*, int*,
                        int*, double*, int*);
using Ma27cd = void (*)(int*, double*, int*, int*, int*, double*, int*, double*, int*, int*, int*, double*);
using Ma27id = void (*)(int*, double*);
void LSL_setMA27(Ma27ad, Ma27bd, Ma27cd, Ma27id) __attribute__((weak));
}

namespace evgrid::rt_mpc {

namespace {

constexpr int kMagic = 0x4c444c32;  // "LDL2"

// The permuted upper triangle of the symmetric matrix given by the triplets (either triangle,
// duplicates allowed, summed by the factorization), in CSC: column k holds the entries (i, k),
// i <= k, of P K P^T.
struct Upper {
  std::vector<int> p, i, src;  // src: index of the triplet
};

Upper permuted_upper(int n, int nz, const int* irn, const int* icn, const int* pinv) {
  Upper u;
  u.p.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int t = 0; t < nz; ++t) {
    const int a = pinv[irn[t] - 1], b = pinv[icn[t] - 1];
    ++u.p[std::max(a, b) + 1];
  }
  for (int k = 0; k < n; ++k) u.p[k + 1] += u.p[k];
  u.i.resize(static_cast<std::size_t>(nz));
  u.src.resize(static_cast<std::size_t>(nz));
  std::vector<int> next(u.p.begin(), u.p.end() - 1);
  for (int t = 0; t < nz; ++t) {
    const int a = pinv[irn[t] - 1], b = pinv[icn[t] - 1];
    const int q = next[std::max(a, b)]++;
    u.i[q] = std::min(a, b);
    u.src[q] = t;
  }
  return u;
}

std::vector<int> inverse(int n, const int* perm) {
  std::vector<int> pinv(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) pinv[perm[k]] = k;
  return pinv;
}

bool indices_valid(int n, int nz, const int* irn, const int* icn) {
  for (int t = 0; t < nz; ++t)
    if (irn[t] < 1 || irn[t] > n || icn[t] < 1 || icn[t] > n) return false;
  return true;
}

// Node classes of the elimination order. Ipopt's augmented system of an LP (no Hessian entries)
// is [D_x 0 Jc^T Jd^T; 0 D_s 0 -I; Jc 0 -dc 0; Jd -I 0 -dc] in the order x, s, y_c, y_d: its
// off-diagonal graph is bipartite between primal (x, s) and dual (y) nodes, and in every
// connected component the dual nodes have the larger indices. Eliminating the primal nodes
// first (pivots D > 0, no fill among them) and the duals after them is the normal-equations
// order: the duals' Schur complement -(dc + J D^-1 J^T) is negative definite, so LDL^T without
// pivoting is stable. A free primal variable has D = 0 (or delta_w): it is eliminated last,
// after its duals, where its pivot is positive. Classes: 0 primal, 1 dual, 2 free primal.
// A graph that is not bipartite (not an LP's system) gets one class: plain minimum degree.
void classify(int n, int nz, const int* irn, const int* icn, int* cls) {
  std::vector<int> deg(static_cast<std::size_t>(n) + 1, 0);
  for (int t = 0; t < nz; ++t)
    if (irn[t] != icn[t]) {
      ++deg[irn[t]];
      ++deg[icn[t]];
    }
  for (int i = 0; i < n; ++i) deg[i + 1] += deg[i];
  std::vector<int> adj(static_cast<std::size_t>(deg[n]));
  {
    std::vector<int> next(deg.begin(), deg.end() - 1);
    for (int t = 0; t < nz; ++t)
      if (irn[t] != icn[t]) {
        adj[next[irn[t] - 1]++] = icn[t] - 1;
        adj[next[icn[t] - 1]++] = irn[t] - 1;
      }
  }
  std::vector<int> color(static_cast<std::size_t>(n), -1), component;
  std::fill(cls, cls + n, 0);
  for (int root = 0; root < n; ++root) {
    if (color[root] >= 0) continue;
    component.assign(1, root);
    color[root] = 0;
    int max_index[2] = {root, -1};
    for (std::size_t h = 0; h < component.size(); ++h) {
      const int v = component[h];
      for (int p = deg[v]; p < deg[v + 1]; ++p) {
        const int w = adj[p];
        if (color[w] < 0) {
          color[w] = 1 - color[v];
          max_index[color[w]] = std::max(max_index[color[w]], w);
          component.push_back(w);
        } else if (color[w] == color[v]) {
          std::fill(cls, cls + n, 0);  // odd cycle: not an LP's augmented system
          return;
        }
      }
      max_index[color[v]] = std::max(max_index[color[v]], v);
    }
    const int dual_color = max_index[1] > max_index[0] ? 1 : 0;
    if (component.size() == 1) continue;  // an isolated node: primal
    for (int v : component) cls[v] = color[v] == dual_color ? 1 : 0;
  }
}

// CAMD on the pattern of K + K^T with the classes as constraint sets (class 0 first).
void order(int n, int nz, const int* irn, const int* icn, const int* cls, int* perm) {
  std::vector<int> cp(static_cast<std::size_t>(n) + 1, 0), ci(static_cast<std::size_t>(nz));
  for (int t = 0; t < nz; ++t) ++cp[icn[t]];
  for (int j = 0; j < n; ++j) cp[j + 1] += cp[j];
  {
    std::vector<int> next(cp.begin(), cp.end() - 1);
    for (int t = 0; t < nz; ++t) ci[next[icn[t] - 1]++] = irn[t] - 1;
  }
  const int st = camd_order(n, cp.data(), ci.data(), perm, nullptr, nullptr, cls);
  if (st != CAMD_OK && st != CAMD_OK_BUT_JUMBLED) {
    for (int k = 0; k < n; ++k) perm[k] = k;  // out of memory: natural order
  }
}

// Elimination tree and column counts of L for the order perm (Davis's ldl_symbolic); returns nnz(L).
long long symbolic(int n, int nz, const int* irn, const int* icn, const int* perm, std::vector<int>& parent,
                   std::vector<int>& counts) {
  const std::vector<int> pinv = inverse(n, perm);
  const Upper u = permuted_upper(n, nz, irn, icn, pinv.data());
  parent.assign(static_cast<std::size_t>(n), -1);
  counts.assign(static_cast<std::size_t>(n), 0);
  std::vector<int> flag(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    flag[k] = k;
    for (int p = u.p[k]; p < u.p[k + 1]; ++p) {
      for (int i = u.i[p]; i < k && flag[i] != k; i = parent[i]) {
        if (parent[i] == -1) parent[i] = k;
        ++counts[i];
        flag[i] = k;
      }
    }
  }
  long long nnz_l = 0;
  for (int k = 0; k < n; ++k) nnz_l += counts[k];
  return nnz_l;
}

// A fresh stamp for every symbolic analysis (MA27AD, or a reorder in MA27BD), kept in IKEEP[2n]:
// the symbolic data cached in IW by MA27BD are reused only if IW carries the same stamp (IW may
// be a new, uninitialized array, or one that held another problem's factors).
int new_stamp() {
  static std::atomic<unsigned> counter{0x5eed0000u};
  return static_cast<int>(counter.fetch_add(1, std::memory_order_relaxed) & 0x7fffffffu) | 1;
}

// Work arrays of one factorization, kept per thread so that a factorization allocates nothing.
struct Scratch {
  std::vector<double> y, ax, diag;
  std::vector<int> pattern, flag, lnz, pinv;
};
Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

// Layout of IW after MA27BD (offsets in ints):
//   [0] kMagic if the factors are valid, [1] n, [2] nnz(L), [3] stamp of the cached symbolic
//   data, [4] nz, [5] offset of Lp, [6] offset of Li, [7] 0,
//   then the symbolic data of the order, computed once per stamp: perm (n), parent (n), Lp (n+1),
//   Up (n+1), Ui (nz), Usrc (nz) — the elimination tree, L's column pointers and the permuted
//   upper triangle of K with the triplet of each entry — and last the numeric pattern Li (nnz(L)).
constexpr int kHeaderInts = 8;

// Pivot given to a dual node whose pivot is exactly zero: a huge negative pivot sets that
// component of the solution to 0 and decouples the row from the rest (the "infinite pivot" of
// Cholesky-based interior-point codes for dependent rows, S. J. Wright 1999). Counted as
// negative, so the inertia is that of the full-rank system. Ipopt's iterative refinement and its
// convergence test on the true KKT residuals still apply.
constexpr double kDependentPivot = -1e100;
// At most this many per factorization (on the stored ell-day1 problems, 2-4 avoid nearly all
// MUMPS fallbacks; more let some solves stall, see README "Performance").
constexpr int kMaxDependent = 4;
long long iw_needed(int n, int nz, long long nnz_l) {
  return kHeaderInts + 4LL * n + 2 + 2LL * nz + nnz_l;
}

}  // namespace

namespace ldl_detail {

extern "C" void ldl_ma27id(int* icntl, double* cntl) {
  std::fill(icntl, icntl + 30, 0);
  std::fill(cntl, cntl + 5, 0.0);
  cntl[0] = 0.1;
}

extern "C" void ldl_ma27ad(int* n_, int* nz_, const int* irn, const int* icn, int*, int*, int* ikeep, int*,
                           int* nsteps, int*, int*, double*, int* info, double* ops) {
  const int n = *n_, nz = *nz_;
  std::fill(info, info + 20, 0);
  *nsteps = 1;
  *ops = 0.0;
  if (n <= 0 || nz < 0 || !indices_valid(n, nz, irn, icn)) {
    info[0] = -1;
    return;
  }
  int* perm = ikeep;
  int* cls = ikeep + n;
  std::fill(ikeep + 2 * n, ikeep + 3 * n, 0);
  classify(n, nz, irn, icn, cls);
  order(n, nz, irn, icn, cls, perm);
  ikeep[2 * n] = new_stamp();
  std::vector<int> parent, counts;
  const long long nnz_l = symbolic(n, nz, irn, icn, perm, parent, counts);
  for (int k = 0; k < n; ++k) *ops += static_cast<double>(counts[k]) * counts[k];
  info[4] = static_cast<int>(nnz_l + n);              // reals: Lx, D
  info[5] = static_cast<int>(iw_needed(n, nz, nnz_l));  // ints: header, symbolic data, Li
}

extern "C" void ldl_ma27bd(int* n_, int* nz_, const int* irn, const int* icn, double* a, int* la, int* iw,
                           int* liw, int* ikeep, int*, int* maxfrt, int*, int*, double*, int* info) {
  const int n = *n_, nz = *nz_;
  std::fill(info, info + 20, 0);
  *maxfrt = std::max(1, n);  // MA27CD's work array W: n doubles
  int* perm = ikeep;
  int* cls = ikeep + n;
  Scratch& sc = scratch();
  // A primal node with a zero diagonal is a free variable (delta_w = 0): it moves to class 2 for
  // good (a later delta_w > 0 does not move it back) and the order is recomputed.
  {
    std::vector<double>& diag = sc.diag;
    diag.assign(static_cast<std::size_t>(n), 0.0);
    for (int t = 0; t < nz; ++t)
      if (irn[t] == icn[t]) diag[irn[t] - 1] += a[t];
    bool any_dual = false;
    for (int i = 0; i < n && !any_dual; ++i) any_dual = cls[i] == 1;
    bool moved = false;
    for (int i = 0; i < n && any_dual; ++i)
      if (cls[i] == 0 && diag[i] == 0.0) {
        cls[i] = 2;
        moved = true;
      }
    if (moved) {
      order(n, nz, irn, icn, cls, perm);
      ikeep[2 * n] = new_stamp();
    }
  }
  const int stamp = ikeep[2 * n];
  const int off_perm = kHeaderInts, off_parent = off_perm + n, off_lp = off_parent + n, off_up = off_lp + n + 1,
            off_ui = off_up + n + 1, off_usrc = off_ui + nz, off_li = off_usrc + nz;
  const bool cached = *liw >= off_li && iw[1] == n && iw[3] == stamp && iw[4] == nz && iw[5] == off_lp &&
                      iw[6] == off_li && std::equal(perm, perm + n, iw + off_perm);
  long long nnz_l = 0;
  if (cached) {
    nnz_l = iw[off_lp + n];
  } else {
    std::vector<int> parent, counts;
    nnz_l = symbolic(n, nz, irn, icn, perm, parent, counts);
    const long long need_iw = iw_needed(n, nz, nnz_l);
    if (need_iw > *liw) {
      info[0] = -3;
      info[1] = static_cast<int>(need_iw);
      return;
    }
    if (nnz_l + n > *la) {
      info[0] = -4;
      info[1] = static_cast<int>(nnz_l + n);
      return;
    }
    iw[3] = 0;  // invalid while being written
    std::copy(perm, perm + n, iw + off_perm);
    std::copy(parent.begin(), parent.end(), iw + off_parent);
    iw[off_lp] = 0;
    for (int k = 0; k < n; ++k) iw[off_lp + k + 1] = iw[off_lp + k] + counts[k];
    std::vector<int>& pinv = sc.pinv;
    pinv.resize(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) pinv[perm[k]] = k;
    const Upper u = permuted_upper(n, nz, irn, icn, pinv.data());
    std::copy(u.p.begin(), u.p.end(), iw + off_up);
    std::copy(u.i.begin(), u.i.end(), iw + off_ui);
    std::copy(u.src.begin(), u.src.end(), iw + off_usrc);
    iw[1] = n;
    iw[2] = static_cast<int>(nnz_l);
    iw[4] = nz;
    iw[5] = off_lp;
    iw[6] = off_li;
    iw[7] = 0;
    iw[3] = stamp;
  }
  if (nnz_l + n > *la) {
    info[0] = -4;
    info[1] = static_cast<int>(nnz_l + n);
    return;
  }
  const int* parent = iw + off_parent;
  const int* lp = iw + off_lp;
  const int* up = iw + off_up;
  const int* ui = iw + off_ui;
  const int* usrc = iw + off_usrc;
  int* li = iw + off_li;
  std::vector<double>& ax = sc.ax;
  ax.resize(static_cast<std::size_t>(nz));
  for (int q = 0; q < nz; ++q) ax[q] = a[usrc[q]];  // before a is overwritten
  iw[0] = 0;  // no valid factors until the end
  double* lx = a;
  double* d = a + nnz_l;

  // Davis's ldl_numeric (up-looking). A dual pivot that is exactly zero belongs to a row that is
  // dependent on earlier rows at this iterate (typically two rows sharing a primal whose 1/D
  // swamps their other terms, e.g. the two rows of an absolute value with its auxiliary inside
  // its bounds): it gets kDependentPivot, up to kMaxDependent of them. Any other zero pivot, or
  // more such rows (a rank-deficient block, which Ipopt's regularization handles better): a
  // singular matrix.
  std::vector<double>& y = sc.y;
  y.assign(static_cast<std::size_t>(n), 0.0);
  std::vector<int>& pattern = sc.pattern;
  std::vector<int>& flag = sc.flag;
  std::vector<int>& lnz = sc.lnz;
  pattern.resize(static_cast<std::size_t>(n));
  flag.resize(static_cast<std::size_t>(n));
  lnz.assign(static_cast<std::size_t>(n), 0);
  int negative = 0, singular_at = -1, dependent = 0;
  for (int k = 0; k < n; ++k) {
    int top = n;
    flag[k] = k;
    for (int p = up[k]; p < up[k + 1]; ++p) {
      int i = ui[p];
      y[i] += ax[p];
      int len = 0;
      for (; flag[i] != k; i = parent[i]) {
        pattern[len++] = i;
        flag[i] = k;
      }
      while (len > 0) pattern[--top] = pattern[--len];
    }
    double dk = y[k];
    y[k] = 0.0;
    for (; top < n; ++top) {
      const int i = pattern[top];
      const double yi = y[i];
      y[i] = 0.0;
      const int p2 = lp[i] + lnz[i];
      for (int p = lp[i]; p < p2; ++p) y[li[p]] -= lx[p] * yi;
      const double lki = yi / d[i];
      dk -= lki * yi;
      li[p2] = k;
      lx[p2] = lki;
      ++lnz[i];
    }
    if (dk == 0.0 && cls[perm[k]] == 1 && dependent < kMaxDependent) {
      dk = kDependentPivot;
      ++dependent;
    }
    d[k] = dk;
    if (dk == 0.0 || !std::isfinite(dk)) {
      singular_at = k;
      break;
    }
    if (dk < 0.0) ++negative;
  }
  if (singular_at >= 0) {
    info[0] = 3;  // rank deficient: Ipopt reports a singular system and regularizes
    info[1] = singular_at;
    return;       // iw[0] = 0: no valid factors
  }
  iw[0] = kMagic;
  info[14] = negative;
}

extern "C" void ldl_ma27cd(int* n_, double* a, int*, int* iw, int*, double* w, int*, double* rhs, int*, int*,
                           int*, double*) {
  const int n = *n_;
  if (iw[0] != kMagic || iw[1] != n) {
    std::fill(rhs, rhs + n, std::nan(""));  // no factors: let Ipopt's residual test fail
    return;
  }
  const long long nnz_l = iw[2];
  const int* perm = iw + kHeaderInts;
  const int* lp = iw + iw[5];
  const int* li = iw + iw[6];
  const double* lx = a;
  const double* d = a + nnz_l;
  double* x = w;
  for (int k = 0; k < n; ++k) x[k] = rhs[perm[k]];
  for (int j = 0; j < n; ++j) {
    const double xj = x[j];
    if (xj != 0.0)
      for (int p = lp[j]; p < lp[j + 1]; ++p) x[li[p]] -= lx[p] * xj;
  }
  for (int j = 0; j < n; ++j) x[j] /= d[j];
  for (int j = n - 1; j >= 0; --j) {
    double s = x[j];
    for (int p = lp[j]; p < lp[j + 1]; ++p) s -= lx[p] * x[li[p]];
    x[j] = s;
  }
  for (int k = 0; k < n; ++k) rhs[perm[k]] = x[k];
}

}  // namespace ldl_detail

bool install_ipopt_ldl() {
  static std::once_flag once;
  static bool ok = false;
  std::call_once(once, [] {
    if (LSL_setMA27 == nullptr) return;
    LSL_setMA27(ldl_detail::ldl_ma27ad, ldl_detail::ldl_ma27bd, ldl_detail::ldl_ma27cd, ldl_detail::ldl_ma27id);
    ok = true;
  });
  return ok;
}

}  // namespace evgrid::rt_mpc
