// OpenPBR's F82-tint Fresnel for metals (Adobe Standard Material, MaterialX): Schlick's curve
// with a term that sets F at mu = 1/7 (theta = 81.8 degrees) to tint x Schlick's value there.
#pragma once

#include <string>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit {

/// mu_bar = 1/7, the cosine where the tint applies (OpenPBR Surface, "Metal"; Kutz et al. 2021,
/// "Novel aspects of the Adobe Standard Material"), and the two constants of a:
/// (1 - mu_bar)^5 = 6^5 / 7^5 and 1 / (mu_bar (1 - mu_bar)^6) = 7^7 / 6^6.
inline constexpr double kF82Cosine = 1.0 / 7.0;
inline constexpr double kF82OneMinusMuPow5 = 7776.0 / 16807.0;
inline constexpr double kF82InvDenominator = 823543.0 / 46656.0;

/// a = [f0 + (1 - f0)(1 - mu_bar)^5] (1 - t) / [mu_bar (1 - mu_bar)^6], so that
/// F(mu_bar) = t x F_Schlick(mu_bar).
template <class T>
inline T f82_tint_a(const T& f0, const T& tint) {
  return (f0 + (T(1) - f0) * T(kF82OneMinusMuPow5)) * (T(1) - tint) * T(kF82InvDenominator);
}

/// F(mu) = f0 + (1 - f0)(1 - mu)^5 - a mu (1 - mu)^6, with 1 - mu kept in [0, 1] as Schlick's
/// (core::one_minus_pow5). f0 is in [0, 1] and the tint t >= 0; a pair whose curve leaves [0, 1]
/// is refused by f82_tint_curve_valid().
template <class T>
inline T fresnel_f82_tint(const T& cos_theta, const T& f0, const T& tint) {
  const T m = core::clamp(T(1) - cos_theta, T(0), T(1));
  const T m2 = m * m, m5 = m2 * m2 * m;
  return f0 + (T(1) - f0) * m5 - f82_tint_a(f0, tint) * ((T(1) - m) * m5 * m);
}

template <class T>
inline Rgb<T> fresnel_f82_tint(const T& cos_theta, const Rgb<T>& f0, const Rgb<T>& tint) {
  const T m = core::clamp(T(1) - cos_theta, T(0), T(1));
  const T m2 = m * m, m5 = m2 * m2 * m, w = (T(1) - m) * m5 * m;
  Rgb<T> f;
  for (int c = 0; c < 3; ++c) f[c] = f0[c] + (T(1) - f0[c]) * m5 - f82_tint_a(f0[c], tint[c]) * w;
  return f;
}

/// Whether the curve of (f0, tint) is a reflectance, in [0, 1] for every mu in [0, 1], in every
/// channel, tested at the 1025 cosines j / 1024 (F is a polynomial of degree 7 in mu); else why
/// not, in `why`. A tint below 1 (a > 0) keeps F below Schlick's curve, so below 1, and far below
/// 1 with a small f0 takes it below 0 (t = 0 makes F(1/7) = 0, where F crosses 0); a tint above 1
/// can take it above 1.
inline bool f82_tint_curve_valid(const Rgb<double>& f0, const Rgb<double>& tint, std::string& why) {
  for (int c = 0; c < 3; ++c)
    for (int j = 0; j <= 1024; ++j) {
      const double mu = j / 1024.0, f = fresnel_f82_tint(mu, f0[c], tint[c]);
      if (f < 0 || f > 1) {
        why = "the F82-tint curve of f0 " + std::to_string(f0[c]) + " and f82_tint " +
              std::to_string(tint[c]) + " is " + (f < 0 ? "below 0" : "above 1") +
              " at cos theta = " + std::to_string(mu) + " (channel " + "rgb"[c] +
              "): " + (f < 0 ? "raise the tint or f0" : "lower the tint");
        return false;
      }
    }
  return true;
}

}  // namespace brdfkit
