// Lambertian diffuse reflection.
#pragma once

#include "brdfkit/brdf/conventions.hpp"

namespace brdfkit {

/// f = kd / pi for both directions above the horizon, else 0. Lambert 1760, "Photometria".
template <class T>
inline Rgb<T> lambert(const Rgb<T>& kd, const Vec3<T>& wi, const Vec3<T>& wo) {
  const auto valid = core::both_positive(wi.z, wo.z);
  const T s = core::select(valid, T(core::kInvPi), T(0));
  return kd * s;
}

/// Cosine-weighted hemisphere sample by Shirley & Chiu 1997's concentric disk map
/// ("A Low Distortion Map Between Disk and Square"); pdf = cos(theta) / pi.
template <class T>
inline Vec3<T> sample_cosine_hemisphere(const Vec2<T>& u) {
  const T a = T(2) * u.x - T(1), b = T(2) * u.y - T(1);
  const T pi4 = T(core::kPi / 4);
  T r, phi;
  if (a == T(0) && b == T(0)) {
    r = T(0);
    phi = T(0);
  } else if (a * a > b * b) {
    r = a;
    phi = pi4 * (b / a);
  } else {
    r = b;
    phi = T(2) * pi4 - pi4 * (a / b);
  }
  const T x = r * core::cos(phi), y = r * core::sin(phi);
  return {x, y, core::safe_sqrt(T(1) - x * x - y * y)};
}

template <class T>
inline T cosine_hemisphere_pdf(const Vec3<T>& w) {
  return core::max(w.z, T(0)) * T(core::kInvPi);
}

}  // namespace brdfkit
