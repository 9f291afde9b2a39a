// The scaled complementary error function erfcx(x) = exp(x^2) erfc(x), x >= 0, as one
// Chebyshev series, for the double SIMD lanes' erfc (lanes-inl.h), which has no library to call:
// Highway has no erfc, and SLEEF's vector erfc (1.5 ulp) was measured no faster than glibc's,
// lane by lane, in a fit. With s = (x - 3) / (x + 3), which maps [0, inf) onto [-1, 1),
// h(s) = erfcx(x) (1 + x / 3) is analytic on [-1, 1] (erfcx ~ 1 / (x sqrt(pi)) as x -> inf), so
// 24 terms reach the rounding of double: erfc then stays within 4.1 ulp of glibc's over
// [0, 26] (tests/fit/shape_lanes_test.cpp measures the lanes' version). The coefficients are not
// typed in: they are computed once, at first use, from the C library's long double erfc and exp
// at the Chebyshev nodes (the asymptotic series where exp(x^2) would overflow).
#pragma once

#include <cmath>

namespace brdfkit::core::detail {

struct ErfcxChebyshev {
  static constexpr int kTerms = 24;
  static constexpr double kScale = 3;  ///< s = (x - kScale) / (x + kScale)
  double c[kTerms];                    ///< of T_j(s), c[0] already halved
};

inline const ErfcxChebyshev& erfcx_chebyshev() {
  static const ErfcxChebyshev table = [] {
    ErfcxChebyshev t{};
    constexpr int n = ErfcxChebyshev::kTerms;
    const long double pi = 3.141592653589793238462643383279502884L, k = ErfcxChebyshev::kScale;
    long double f[n];
    for (int i = 0; i < n; ++i) {  // the nodes s_i = cos(pi (i + 1/2) / n)
      const long double s = std::cos(pi * (i + 0.5L) / n), x = k * (1 + s) / (1 - s);
      long double erfcx;
      if (x < 100) {
        erfcx = std::exp(x * x) * std::erfc(x);
      } else {  // 1 / (x sqrt(pi)) (1 - q + 3 q^2 - 15 q^3 + 105 q^4), q = 1 / (2 x^2): 1e-19
        const long double q = 1 / (2 * x * x);
        erfcx = (1 - q * (1 - q * (3 - q * (15 - q * 105)))) / (x * std::sqrt(pi));
      }
      f[i] = erfcx * (1 + x / k);
    }
    for (int j = 0; j < n; ++j) {
      long double sum = 0;
      for (int i = 0; i < n; ++i) sum += f[i] * std::cos(pi * j * (i + 0.5L) / n);
      t.c[j] = static_cast<double>(sum * (j == 0 ? 1.0L : 2.0L) / n);
    }
    return t;
  }();
  return table;
}

}  // namespace brdfkit::core::detail
