// The Beckmann microfacet distribution: D, Smith's Lambda, and sampling with pdfs.
// Isotropic when alpha_x == alpha_y; alpha_x is the RMS slope along the tangent (+x).
#pragma once

#include <cmath>
#include <limits>

#include "brdfkit/brdf/conventions.hpp"
#include "brdfkit/brdf/model.hpp"
#include "brdfkit/core/erfinv.hpp"

namespace brdfkit {

/// Exponent of the Beckmann D beyond which D is treated as exactly 0: e^-80 = 1.8e-35, which is
/// representable in float, so D never produces a denormal, and the dropped tail is at most
/// ~1e-29 for any alpha in [1e-4, 100] (it also keeps 1/cos^4 finite at grazing half vectors).
inline constexpr double kBeckmannMaxExponent = 80.0;

/// Beckmann D(h), normalised: integral of D(m)(m.n) dm = 1.
/// Walter et al. 2007, "Microfacet Models for Refraction through Rough Surfaces", eq. 25, with
/// the anisotropic slope scaling of Heitz 2014, "Understanding the Masking-Shadowing Function",
/// eq. 82. tan^2(theta) is taken from the components, (hx^2 + hy^2) / hz^2 = |n x h|^2 / hz^2,
/// never from 1 - cos^2, which costs 2e-3 relative error at alpha = 0.01 in float.
/// Written with one division per call (the reciprocals of alpha are loop-invariant and hoisted).
/// The two halves of beckmann_d, which the batch evaluator runs in two loops (a shorter
/// dependency chain in each): the exponent tan^2(theta) / alpha^2 (beyond the cut-off below the
/// horizon) with 1 / hz^2, then D from them. iax, iay: 1 / alpha_x, 1 / alpha_y.
template <class T>
struct BeckmannExponent {
  T e, inv_hz2;
};
template <class T>
inline BeckmannExponent<T> beckmann_d_exponent(const Vec3<T>& h, T iax, T iay) {
  using core::select;
  const T s = core::sqr(h.x * iax) + core::sqr(h.y * iay);  // tan^2 / alpha^2 * hz^2
  const auto up = h.z > T(0);
  const T inv_hz2 = T(1) / select(up, h.z * h.z, T(1));
  // below the horizon the exponent is set beyond the cut-off, so one comparison decides
  return {select(up, s * inv_hz2, T(2 * kBeckmannMaxExponent)), inv_hz2};
}
template <class T>
inline T beckmann_d_of_exponent(BeckmannExponent<T> x, T iax, T iay) {
  using core::select;
  const auto keep = x.e < T(kBeckmannMaxExponent);
  const T d = core::exp_nonpositive(-select(keep, x.e, T(0))) * (T(core::kInvPi) * iax * iay) *
              x.inv_hz2 * x.inv_hz2;
  return select(keep, d, T(0));
}
template <class T>
inline T beckmann_d(const Vec3<T>& h, T alpha_x, T alpha_y) {
  const T iax = T(1) / alpha_x, iay = T(1) / alpha_y;
  return beckmann_d_of_exponent(beckmann_d_exponent(h, iax, iay), iax, iay);
}

/// The argument a = 1 / (alpha(phi) tan theta) of Smith's Lambda for direction w, with the
/// anisotropic projected alpha (Heitz 2014, eq. 80). Floored at 1e-30 so that a direction on
/// the horizon gives a huge finite Lambda (G1 ~ 0) rather than inf.
template <class T>
inline T beckmann_smith_a(const Vec3<T>& w, T alpha_x, T alpha_y) {
  using core::select;
  const T s2 = core::sqr(alpha_x * w.x) + core::sqr(alpha_y * w.y);  // (alpha tan * cos)^2
  const auto along_normal = s2 <= T(0);
  const T a = core::max(w.z, T(0)) * core::rsqrt(select(along_normal, T(1), s2));
  return select(along_normal, T(std::numeric_limits<float>::max()), core::max(a, T(1e-30)));
}

/// Float's exact Smith Lambda for Beckmann as a ratio {num, den}, Lambda = num / den, for
/// a >= 0 (a of float range: float, or Lanes of floats). Heitz 2014, eq. 69, rearranged without
/// approximation: Lambda(a) = exp(-a^2) h(a) / (2 sqrt(pi) a), h(a) = 1 - sqrt(pi) a erfcx(a),
/// erfcx(a) = exp(a^2) erfc(a); h falls from 1 at a = 0 to ~1 / (2 a^2), and erfc's
/// cancellation in (erf(a) - 1) / 2 + exp(-a^2) / (2 a sqrt(pi)) is inside h. h = P(a) / Q(a),
/// degrees 4 and 6, within 4.2e-9 relative on [0, 9.5] (4.6e-8 with the coefficients rounded to
/// float; scripts/fit-beckmann-lambda.py derives them), all coefficients positive, so Horner
/// cannot cancel. One exp, no erfc, no division: the float form before it took erfcc's exp,
/// two divisions, and lost ~2 a^2 x 1.2e-7 of Lambda's relative accuracy to the cancellation.
/// It keeps subnormals out of a^2, of its values and of the products G takes of them for
/// directions above the horizon's last ~1e-12 (with them the vector path ran 1.5x slower:
/// bench_eval, float, exact Smith + conductor 44.9 -> 29.5 us per 8192 pairs once they were
/// gone, the same as with the CPU flushing them): beyond a = 8 it is {0, 1} (Lambda(8) < 5e-32,
/// nothing beside G's 1); on and below the horizon (beckmann_smith_a's floor, a <= 1e-30)
/// {1, 0}, G1 = 0; exp takes max(a, 1e-18)^2, where exp(-a^2) is 1 in float anyway.
template <class T>
inline LambdaRatio<T> beckmann_lambda_exact_ratio_a(T a) {
  static_assert(core::narrow_range<T>, "double and Jets take the erfc form");
  using core::select;
  const auto tail = a > T(8), horizon = a <= T(1e-30);
  const T as = select(tail, T(1), a);
  const T ae = core::max(as, T(1e-18f));  // keeps a^2 normal: exp(-a^2) = 1 below
  const T e = core::exp_nonpositive(-ae * ae);
  const T p = T(1) + as * (T(0.956030155f) +
                           as * (T(0.467885589f) + as * (T(0.126039458f) + as * T(0.0162305852f))));
  const T q =
      T(1) +
      as * (T(2.72848370f) +
            as * (T(3.30400407f) +
                  as * (T(2.29766368f) +
                        as * (T(0.983743580f) + as * (T(0.252119320f) + as * T(0.0324601740f))))));
  const T num = select(tail, T(0), select(horizon, T(1), e * p));
  const T den = select(tail, T(1), select(horizon, T(0), T(2 * core::kSqrtPi) * as * q));
  return {num, den};
}

/// Exact Smith Lambda for Beckmann. Heitz 2014, eq. 69:
/// Lambda(a) = (erf(a) - 1)/2 + exp(-a^2)/(2 a sqrt(pi)), written with erfc, because erf(a) - 1
/// cancels completely for large a (Lambda(3) would lose all digits in float). In float, the
/// ratio above (FLT_MAX where it is {1, 0}).
template <class T>
inline T beckmann_lambda_exact_a(T a) {
  using core::select;
  if constexpr (core::narrow_range<T>) {
    const LambdaRatio<T> r = beckmann_lambda_exact_ratio_a(a);
    const auto pos = r.den > T(0);
    return select(pos, r.num / select(pos, r.den, T(1)), T(std::numeric_limits<float>::max()));
  } else {
    const auto tiny = a > T(9);  // Lambda(9) < 1e-37: zero in every precision
    const T as = select(tiny, T(1), a);
    const T e = core::exp_nonpositive(-as * as);
    const T l = T(0.5) * (e / (as * T(core::kSqrtPi)) - core::erfc_given_exp(as, e));
    return select(tiny, T(0), core::max(l, T(0)));
  }
}

/// Float's exact Lambda of direction w as a ratio (beckmann_lambda_exact_ratio_a): {0, 1} along
/// the normal, {1, 0} on and below the horizon.
template <class T>
inline LambdaRatio<T> beckmann_lambda_exact_ratio(const Vec3<T>& w, T alpha_x, T alpha_y) {
  return beckmann_lambda_exact_ratio_a(beckmann_smith_a(w, alpha_x, alpha_y));
}

/// Rational approximation of the Beckmann Lambda: Walter et al. 2007, eq. 27 (its G1), the
/// same expression Heitz 2014 gives below eq. 69. Within 0.35% of the exact G1. Clamped at 0:
/// just below a = 1.6 the fit overshoots G1 = 1 by 6e-5.
template <class T>
inline T beckmann_lambda_rational_a(T a) {
  using core::select;
  const auto tail = a >= T(1.6);
  const T as = select(tail, T(1), a);
  const T l = (T(1) - T(1.259) * as + T(0.396) * as * as) / (T(3.535) * as + T(2.181) * as * as);
  return select(tail, T(0), core::max(l, T(0)));
}

/// The rational Lambda of direction w as a ratio: with a = wz / q, q^2 = (ax wx)^2 + (ay wy)^2,
/// numerator and denominator times q^2 are q^2 - 1.259 wz q + 0.396 wz^2 and
/// 3.535 wz q + 2.181 wz^2: no division for a or Lambda. {0, 1} from a = 1.6 on (and along
/// the normal); the numerator clamped at 0 as above; wz clamped at 0 (a = 0: G1 = 0).
template <class T>
inline LambdaRatio<T> beckmann_lambda_rational_ratio(const Vec3<T>& w, T alpha_x, T alpha_y) {
  using core::select;
  const T q2 = core::sqr(alpha_x * w.x) + core::sqr(alpha_y * w.y);
  const T z = core::max(w.z, T(0));
  const auto tail = z * z >= T(1.6 * 1.6) * q2;  // a >= 1.6, q2 = 0 included
  const T q = core::sqrt(select(tail, T(1), q2));
  const T num = core::max(q2 - T(1.259) * z * q + T(0.396) * z * z, T(0));
  const T den = T(3.535) * z * q + T(2.181) * z * z;
  return {select(tail, T(0), num), select(tail, T(1), den)};
}

/// The rational Lambda of direction w, from its ratio (FLT_MAX at and below the horizon).
template <class T>
inline T beckmann_lambda_rational(const Vec3<T>& w, T alpha_x, T alpha_y) {
  const LambdaRatio<T> r = beckmann_lambda_rational_ratio(w, alpha_x, alpha_y);
  const auto pos = r.den > T(0);
  return core::select(pos, r.num / core::select(pos, r.den, T(1)),
                      T(std::numeric_limits<float>::max()));
}

template <class T>
inline T beckmann_lambda(const Vec3<T>& w, T alpha_x, T alpha_y) {
  return beckmann_lambda_exact_a(beckmann_smith_a(w, alpha_x, alpha_y));
}

// ---------------------------------------------------------------------------------------------
// Sampling (double precision; these are used by the Monte Carlo checks, not by shaders).

/// Microfacet normal from the distribution of normals, D(h) (h.n): Walter et al. 2007,
/// eq. 28-29, with the anisotropic azimuth of the stretched Gaussian slopes.
/// pdf of h = beckmann_d(h) * h.z.
inline Vec3<double> sample_beckmann_d(const Vec2<double>& u, double alpha_x, double alpha_y) {
  // Slopes are Gaussian with std alpha/sqrt(2) per axis: radius^2 = -ln(1 - u1), phi = 2 pi u2.
  const double r = std::sqrt(-std::log1p(-u.x));
  const double phi = 2.0 * core::kPi * u.y;
  const double sx = alpha_x * r * std::cos(phi), sy = alpha_y * r * std::sin(phi);
  return normal_from_slopes(sx, sy);
}

/// Density of sample_beckmann_d per unit solid angle of h: D(h) h.z.
inline double beckmann_d_sampling_pdf(const Vec3<double>& h, double alpha_x, double alpha_y) {
  return h.z > 0 ? beckmann_d(h, alpha_x, alpha_y) * h.z : 0.0;
}

/// Visible-normal sampling: h drawn with density G1(wo, h) max(0, wo.h) D(h) / wo.z
/// (Heitz & d'Eon 2014, "Importance Sampling Microfacet-Based BSDFs using the Distribution of
/// Visible Normals": stretch, sample the alpha = 1 visible slopes, rotate, unstretch).
/// For alpha = 1 the visible x-slope has density proportional to exp(-x^2)(1 - x tan theta) on
/// x < cot theta, with CDF
///   C(x) = (erfc(-x) + tan theta exp(-x^2) / sqrt(pi)) / (erfc(-cot) + tan theta exp(-cot^2) /
///   sqrt(pi)), C'(x) = 2 exp(-x^2) (1 - x tan theta) / (sqrt(pi) * denominator),
/// inverted by Halley steps safeguarded by bisection (Jakob 2014, "An Improved Visible Normal
/// Sampling Routine for the Beckmann Distribution", inverts the same CDF). The start is the
/// smaller of two upper bounds on the solution, each close where its term dominates C:
/// C >= norm erfc(-x) gives x <= erfinv(u / norm - 1) (near the normal), and
/// C >= norm tan theta exp(-x^2) / sqrt(pi) gives x <= -sqrt(ln(norm tan theta / (sqrt(pi) u)))
/// where u < norm tan theta / sqrt(pi) (< C(0), so the solution is negative there; near
/// grazing). The steps stop when |C(x) - u| < 1e-14, or after a step below 1e-6 of x, whose
/// error is cubic in the step's. Per sample (bench_checks, BM_SampleBeckmannVisible at alpha
/// 0.25) that takes 2-5 evaluations of C where Newton from erfinv(2u - 1) took 4-8.
/// The y-slope is an independent Gaussian.
inline Vec3<double> sample_beckmann_visible(const Vec3<double>& wo, const Vec2<double>& u,
                                            double alpha_x, double alpha_y) {
  // 1. stretch
  Vec3<double> ws(alpha_x * wo.x, alpha_y * wo.y, wo.z);
  ws /= std::sqrt(ws.x * ws.x + ws.y * ws.y + ws.z * ws.z);
  const double sin_t = std::sqrt(ws.x * ws.x + ws.y * ws.y);
  const double cos_t = ws.z;
  const double cos_phi = sin_t > 0 ? ws.x / sin_t : 1.0;
  const double sin_phi = sin_t > 0 ? ws.y / sin_t : 0.0;
  // 2. sample the x-slope by inverting C(x)
  const double u1 = std::min(std::max(u.x, 1e-12), 1.0 - 1e-12);
  double slope_x;
  if (sin_t > 1e-12) {
    const double tan_t = sin_t / cos_t, cot_t = cos_t / sin_t;
    const double k = tan_t / core::kSqrtPi;
    const double norm = 1.0 / (std::erfc(-cot_t) + k * std::exp(-cot_t * cot_t));
    double lo = -10.0, hi = cot_t;
    double start = core::erfinv_approx(std::min(u1 / norm - 1.0, 1.0 - 1e-16));
    if (u1 < norm * k) start = std::min(start, -std::sqrt(std::log(norm * k / u1)));
    double x = std::min(start, hi - 1e-3 * (hi - lo));
    for (int it = 0; it < 64; ++it) {
      const double ex = std::exp(-x * x);
      const double value = norm * (std::erfc(-x) + k * ex) - u1;
      if (std::abs(value) < 1e-14) break;
      (value > 0 ? hi : lo) = x;
      // C' = norm (2 / sqrt(pi)) exp(-x^2) q and C'' / C' = -2 x - tan / q, q = 1 - x tan
      const double q = 1.0 - x * tan_t;
      const double step = value / (norm * (2.0 / core::kSqrtPi) * ex * q);
      double next = x - step / (1.0 + 0.5 * step * (2.0 * x + tan_t / q));
      if (!(next > lo && next < hi)) {
        next = 0.5 * (lo + hi);
      } else if (std::abs(next - x) <= 1e-6 * std::max(1.0, std::abs(next))) {
        x = next;
        break;
      }
      if (hi - lo < 1e-15 * std::max(1.0, std::abs(x))) break;
      x = next;
    }
    slope_x = x;
  } else {
    slope_x = core::erfinv(2.0 * u1 - 1.0);
  }
  const double slope_y = core::erfinv(2.0 * std::min(std::max(u.y, 1e-12), 1.0 - 1e-12) - 1.0);
  // 3. rotate and 4. unstretch
  const double sx = alpha_x * (cos_phi * slope_x - sin_phi * slope_y);
  const double sy = alpha_y * (sin_phi * slope_x + cos_phi * slope_y);
  return normal_from_slopes(sx, sy);
}

/// Density of sample_beckmann_visible per unit solid angle of h:
/// G1(wo, h) max(0, wo.h) D(h) / wo.z, G1 the exact Smith masking 1 / (1 + Lambda(wo)).
inline double beckmann_visible_pdf(const Vec3<double>& wo, const Vec3<double>& h, double alpha_x,
                                   double alpha_y) {
  return visible_normal_pdf(wo, h, beckmann_d(h, alpha_x, alpha_y),
                            beckmann_lambda(wo, alpha_x, alpha_y));
}

// The table entry's bodies (model.hpp, Distribution::beckmann), as overloads on its tag: visit()
// picks them. A distribution's entry must bring each of these: one that lacks a body does not
// compile, never falls back to another's.
template <class T>
inline T d_term(Tag<Distribution::beckmann>, const Lobe<T>& l, const Vec3<T>& h) {
  return beckmann_d(h, l.alpha_x, l.alpha_y);
}
/// D in its two stages (beckmann_d_exponent, beckmann_d_of_exponent), which the batch evaluator
/// runs in two loops where an entry has them (bench_eval, float, exact Smith + Schlick: 16.6 ->
/// 15.5 us per 8192 pairs). beckmann_d is the two composed.
template <class T>
inline BeckmannExponent<T> d_exponent_term(Tag<Distribution::beckmann>, const Lobe<T>& l,
                                           const Vec3<T>& h) {
  return beckmann_d_exponent(h, T(1) / l.alpha_x, T(1) / l.alpha_y);
}
template <class T>
inline T d_of_exponent_term(Tag<Distribution::beckmann>, const Lobe<T>& l,
                            const BeckmannExponent<T>& x) {
  return beckmann_d_of_exponent(x, T(1) / l.alpha_x, T(1) / l.alpha_y);
}
/// D of a reflection pair from its sum form (HalfSum, conventions.hpp), without normalising h:
///   tan^2(theta_h) / alpha^2 = ((sx/ax)^2 + (sy/ay)^2) / sz^2     (from components, as beckmann_d)
///   1 / hz^4 = (|s|^2 / sz^2)^2,   1 / sz^2 = u |s|^2
/// with the inverse alphas (loop invariants in the batch). Same cut-off as beckmann_d (exponent
/// >= 80: D = 0); where sz^2 |s|^2 underflows (both cosines below ~2e-10 in float, ~1e-77 in
/// double) D is 0, where beckmann_d may still give a finite value.
template <class T>
inline T d_of_sum_term(Tag<Distribution::beckmann>, T inv_alpha_x, T inv_alpha_y,
                       const HalfSum<T>& s) {
  using core::select;
  const T inv_sz2 = s.u * s.len2;
  const T t2 = core::sqr(s.sx * inv_alpha_x) + core::sqr(s.sy * inv_alpha_y);
  const T cut = T(kBeckmannMaxExponent);
  const T e = select(s.valid, t2 * inv_sz2, T(2) * cut);
  const auto keep = e < cut;     // false for NaN (underflowed u)
  const T q = s.len2 * inv_sz2;  // 1 / hz^2
  const T d = core::exp_nonpositive(-select(keep, e, T(0))) *
              (T(core::kInvPi) * inv_alpha_x * inv_alpha_y) * q * q;
  return select(keep, d, T(0));
}
/// What depends on alpha: nothing here (the Gaussian's k, gaussian.hpp).
template <class T>
inline void update_derived_term(Tag<Distribution::beckmann>, MaterialParams<T>&) {}

/// Smith's Lambda: the erfc form's two stages (kLambdaHasArgument, model.hpp), the ratio
/// (where kLambdaIsRatio), and Lambda itself, in both Smith forms. They serve every entry whose
/// lambda_source() is Beckmann: its own, and the Gaussian's (its entry's lambda_of).
template <Distribution D>
concept BeckmannLambda = lambda_source(D)
== Distribution::beckmann;

template <class T, Distribution D, SmithForm S>
requires BeckmannLambda<D>
inline T lambda_argument_term(Tag<D>, Tag<S>, const Lobe<T>& l, const Vec3<T>& w) {
  static_assert(kLambdaHasArgument<T, D, S>);
  return beckmann_smith_a(w, l.alpha_x, l.alpha_y);
}
template <class T, Distribution D, SmithForm S>
requires BeckmannLambda<D>
inline LambdaRatio<T> lambda_ratio_of_argument_term(Tag<D>, Tag<S>, T a) {
  static_assert(kLambdaHasArgument<T, D, S>);
  return beckmann_lambda_exact_ratio_a(a);
}
template <class T, Distribution D, SmithForm S>
requires BeckmannLambda<D>
inline LambdaRatio<T> lambda_ratio_term(Tag<D> d, Tag<S> s, const Lobe<T>& l, const Vec3<T>& w) {
  static_assert(kLambdaIsRatio<T, D, S>);
  if constexpr (S == SmithForm::rational)
    return beckmann_lambda_rational_ratio(w, l.alpha_x, l.alpha_y);
  else
    return lambda_ratio_of_argument_term(d, s, lambda_argument_term(d, s, l, w));
}
template <class T, Distribution D, SmithForm S>
requires BeckmannLambda<D>
inline T lambda_term(Tag<D>, Tag<S>, const Lobe<T>& l, const Vec3<T>& w) {
  if constexpr (S == SmithForm::exact)
    return beckmann_lambda_exact_a(beckmann_smith_a(w, l.alpha_x, l.alpha_y));
  else
    return beckmann_lambda_rational(w, l.alpha_x, l.alpha_y);
}

/// The samplers and their pdfs per solid angle of h (analytic_brdf.cpp).
inline Vec3<double> sample_d(Tag<Distribution::beckmann>, const Lobe<double>& l,
                             const Vec2<double>& u) {
  return sample_beckmann_d(u, l.alpha_x, l.alpha_y);
}
inline double d_pdf(Tag<Distribution::beckmann>, const Lobe<double>& l, const Vec3<double>& h) {
  return beckmann_d_sampling_pdf(h, l.alpha_x, l.alpha_y);
}
inline Vec3<double> sample_visible(Tag<Distribution::beckmann>, const Lobe<double>& l,
                                   const Vec3<double>& wo, const Vec2<double>& u) {
  return sample_beckmann_visible(wo, u, l.alpha_x, l.alpha_y);
}
inline double visible_pdf(Tag<Distribution::beckmann>, const Lobe<double>& l,
                          const Vec3<double>& wo, const Vec3<double>& h) {
  return beckmann_visible_pdf(wo, h, l.alpha_x, l.alpha_y);
}

}  // namespace brdfkit
