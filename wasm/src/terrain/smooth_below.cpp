#include "smooth_below.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rigless {
namespace {

// Solves the symmetric pentadiagonal system (d main, e first and g second off-diagonal) in
// place of b by an LDL^T factorisation; the matrix is positive definite here (identity plus a
// positive semidefinite smoothness term plus non-negative penalties).
void solve_pentadiagonal(std::vector<double> d, std::vector<double> e, std::vector<double> g, std::vector<double>& b) {
  const int n = static_cast<int>(d.size());
  // L has unit diagonal and sub-diagonals l1 (= e / D) and l2 (= g / D), computed in place.
  for (int i = 0; i < n; ++i) {
    if (i >= 1) d[i] -= e[i - 1] * e[i - 1] * d[i - 1];
    if (i >= 2) d[i] -= g[i - 2] * g[i - 2] * d[i - 2];
    if (i + 1 < n) {
      if (i >= 1) e[i] -= e[i - 1] * g[i - 1] * d[i - 1];
      e[i] /= d[i];
    }
    if (i + 2 < n) g[i] /= d[i];
  }
  for (int i = 0; i < n; ++i) {
    if (i >= 1) b[i] -= e[i - 1] * b[i - 1];
    if (i >= 2) b[i] -= g[i - 2] * b[i - 2];
  }
  for (int i = n - 1; i >= 0; --i) {
    b[i] /= d[i];
    if (i + 1 < n) b[i] -= e[i] * b[i + 1];
    if (i + 2 < n) b[i] -= g[i] * b[i + 2];
  }
}

}  // namespace

std::vector<float> smooth_below(const std::vector<float>& target, const std::vector<float>& ceiling, double stiffness) {
  const int n = static_cast<int>(target.size());
  if (static_cast<int>(ceiling.size()) != n) return {};
  std::vector<float> out(n);
  if (n == 0) return out;
  // The smoothness term K^T K of the second differences, as bands.
  std::vector<double> d0(n, 1.0), e0(std::max(n - 1, 0), 0.0), g0(std::max(n - 2, 0), 0.0);
  for (int i = 1; i + 1 < n; ++i) {
    const int f[3] = {i - 1, i, i + 1};
    const double k[3] = {1.0, -2.0, 1.0};
    for (int a = 0; a < 3; ++a) {
      d0[f[a]] += stiffness * k[a] * k[a];
      if (a + 1 < 3) e0[f[a]] += stiffness * k[a] * k[a + 1];
      if (a + 2 < 3) g0[f[a]] += stiffness * k[a] * k[a + 2];
    }
  }
  // Active constraints are held by a penalty far stiffer than the smoothness term.
  const double penalty = 1e6 * (1.0 + 16.0 * stiffness);
  const double tolerance = 1e-7;  // metres over a ceiling that count as a violation
  std::vector<uint8_t> active(n, 0);
  std::vector<double> y(n);
  for (int round = 0; round < 200; ++round) {
    std::vector<double> d = d0, b(n);
    for (int f = 0; f < n; ++f) {
      b[f] = target[f];
      if (active[f]) {
        d[f] += penalty;
        b[f] += penalty * ceiling[f];
      }
    }
    solve_pentadiagonal(d, e0, g0, b);
    y.swap(b);
    bool changed = false;
    for (int f = 0; f < n; ++f) {
      // A held frame under its ceiling is held by a pull up: released. A free frame over its
      // ceiling is held.
      if (active[f] && y[f] < ceiling[f]) active[f] = 0, changed = true;
      else if (!active[f] && y[f] > ceiling[f] + tolerance) active[f] = 1, changed = true;
    }
    if (!changed) break;
  }
  for (int f = 0; f < n; ++f) out[f] = std::min(static_cast<float>(y[f]), ceiling[f]);
  return out;
}

}  // namespace rigless
