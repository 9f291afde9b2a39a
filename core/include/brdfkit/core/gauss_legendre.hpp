// Gauss-Legendre nodes and weights, computed once per order by Newton's method on P_n.
#pragma once

#include <array>
#include <cmath>

namespace brdfkit::core {

template <int N>
struct GaussLegendre {
  std::array<double, N> x{};  ///< nodes on [-1, 1]
  std::array<double, N> w{};  ///< weights, summing to 2

  static const GaussLegendre& get() {
    static const GaussLegendre rule = make();
    return rule;
  }

 private:
  static GaussLegendre make() {
    GaussLegendre r;
    for (int i = 0; i < (N + 1) / 2; ++i) {
      // Tricomi's initial guess, then Newton on the three-term recurrence.
      double z = std::cos(3.14159265358979323846 * (i + 0.75) / (N + 0.5));
      double dp = 1;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int k = 2; k <= N; ++k) {
          const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
          p0 = p1;
          p1 = p2;
        }
        dp = N * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      r.x[i] = -z;
      r.x[N - 1 - i] = z;
      r.w[i] = r.w[N - 1 - i] = 2 / ((1 - z * z) * dp * dp);
    }
    return r;
  }
};

/// Integral of f over [a, b] with an N-point rule (T may be a Jet: only f sees it).
template <int N, class T, class F>
inline T gauss_legendre_integrate(F&& f, T a, T b) {
  const auto& rule = GaussLegendre<N>::get();
  const T half = T(0.5) * (b - a), mid = T(0.5) * (b + a);
  T sum = T(0);
  for (int i = 0; i < N; ++i) sum += T(rule.w[i]) * f(mid + half * T(rule.x[i]));
  return sum * half;
}

}  // namespace brdfkit::core
