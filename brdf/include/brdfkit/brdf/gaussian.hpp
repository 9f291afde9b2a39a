// The course notes' Gaussian microfacet distribution, D = k exp(-(theta_h / m)^2), theta_h the
// angle between n and h (Torrance & Sparrow 1967; Blinn 1977). brdfkit calls m "alpha".
#pragma once

#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/gauss_legendre.hpp"

namespace brdfkit {

/// theta_h = atan2(|n x h|, n.h): accurate near the normal, where acos(n.h) is not. Exactly
/// at the normal it returns 0 without taking sqrt(0), whose derivative a Jet cannot carry.
template <class T>
inline T theta_of(const Vec3<T>& h) {
  using math::select;
  const T s2 = h.x * h.x + h.y * h.y;
  const bool at_normal = !(s2 > T(0));
  return select(at_normal, T(0), math::atan2(math::sqrt(select(at_normal, T(1), s2)), h.z));
}

/// The k that makes the notes' D a distribution: 1 / (2 pi integral_0^{pi/2} exp(-(t/m)^2)
/// cos t sin t dt). Computed by Gauss-Legendre in s = t/m over [0, min(pi/(2m), 10)]
/// (exp(-100) is far below double precision), four 16-point panels: the integrand is smooth, so
/// this is exact to rounding for every m in [1e-4, 100]. Templated so a fit can differentiate k.
template <class T>
inline T gaussian_d_norm(T m) {
  using math::select;
  const T s_max = math::min(T(math::kPi / 2) / m, T(10));
  T integral = T(0);
  for (int p = 0; p < 4; ++p) {
    const T a = s_max * T(p / 4.0), b = s_max * T((p + 1) / 4.0);
    integral += gauss_legendre_integrate<16>(
        [&](const T& s) {
          return math::exp(-s * s) * math::sin(m * s) * math::cos(m * s);
        },
        a, b);
  }
  return T(1) / (T(2 * math::kPi) * m * integral);
}

/// D(h) = k exp(-(theta_h / alpha)^2) for h above the horizon; k from gaussian_d_norm(alpha).
template <class T>
inline T gaussian_d(const Vec3<T>& h, T alpha, T k) {
  const T t = theta_of(h) / alpha;
  return math::select(h.z > T(0), k * math::exp(-t * t), T(0));
}

}  // namespace brdfkit
