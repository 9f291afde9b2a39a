// Independent reference integrators for tests: adaptive Gauss-Kronrod in one dimension, nested
// for two. Deliberately unrelated to the library's own quadrature (montecarlo/quadrature.hpp),
// so a test comparing the two compares two methods.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <vector>

namespace brdfkit::test_support {

/// Adaptive 7-15 Gauss-Kronrod on [a, b] to absolute tolerance tol.
inline double gauss_kronrod(const std::function<double(double)>& f, double a, double b, double tol,
                            int depth = 0) {
  static const double xgk[8] = {0.991455371120812639, 0.949107912342758525, 0.864864423359769073,
                                0.741531185599394440, 0.586087235467691130, 0.405845151377397167,
                                0.207784955007898468, 0.000000000000000000};
  static const double wgk[8] = {0.022935322010529225, 0.063092092629978553, 0.104790010322250184,
                                0.140653259715525919, 0.169004726639267903, 0.190350578064785410,
                                0.204432940075298892, 0.209482141084727828};
  static const double wg[4] = {0.129484966168869693, 0.279705391489276668, 0.381830050505118945,
                               0.417959183673469388};
  const double c = 0.5 * (a + b), h = 0.5 * (b - a);
  const double fc = f(c);
  double k = fc * wgk[7], g = fc * wg[3];
  for (int j = 0; j < 7; ++j) {
    const double x = h * xgk[j];
    const double f1 = f(c - x), f2 = f(c + x);
    k += wgk[j] * (f1 + f2);
    if (j % 2 == 1) g += wg[j / 2] * (f1 + f2);
  }
  k *= h;
  g *= h;
  if (depth > 40 || std::abs(k - g) <= tol) return k;
  return gauss_kronrod(f, a, c, tol / 2, depth + 1) + gauss_kronrod(f, c, b, tol / 2, depth + 1);
}

/// Integral over the hemisphere of g(theta, phi) sin(theta) dtheta dphi, nested adaptive.
/// Optional theta breakpoints split the outer integral (e.g. around a sharp lobe).
inline double hemisphere_integral(const std::function<double(double, double)>& g, double tol,
                                  std::initializer_list<double> theta_breaks = {}) {
  // 64 initial phi panels, so no narrow azimuthal peak (anisotropic lobes) falls between the
  // first rule's nodes.
  auto inner = [&](double theta) {
    double s = 0;
    for (int k = 0; k < 64; ++k)
      s += gauss_kronrod([&](double phi) { return g(theta, phi); }, 2 * M_PI * k / 64,
                         2 * M_PI * (k + 1) / 64, tol * 0.1 / 64);
    return std::sin(theta) * s;
  };
  std::vector<double> breaks(theta_breaks);
  for (int k = 1; k < 16; ++k) breaks.push_back(M_PI / 2 * k / 16);
  std::sort(breaks.begin(), breaks.end());
  double lo = 0, total = 0;
  for (double b : breaks) {
    if (b <= lo + 1e-12 || b >= M_PI / 2) continue;
    total += gauss_kronrod(inner, lo, b, tol / 32);
    lo = b;
  }
  return total + gauss_kronrod(inner, lo, M_PI / 2, tol / 32);
}

}  // namespace brdfkit::test_support
