// Scalar helpers shared by every brdfkit module (brdfkit::core, the bottom module).
//
// Every physical term in brdfkit is one function body templated on the scalar T, instantiated
// for float (what the GPU computes), double (the reference) and ceres::Jet (fitting). The rules
// that make one body serve all three:
//   * transcendentals go through brdfkit::core:: (double -> std::, Jet -> found by ADL,
//     float -> the branch-free, vectorisable versions below, which the generated GLSL mirrors);
//   * choices are made with core::select(), never with early returns, so the batch kernels
//     vectorise and Jets keep their derivatives.
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#ifndef GLM_FORCE_XYZW_ONLY
#error \
    "brdfkit needs GLM_FORCE_XYZW_ONLY (set by the brdfkit::core target): Vec3<ceres::Jet> needs plain members"
#endif
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace brdfkit::core {

template <class T>
using Vec3 = glm::vec<3, T, glm::defaultp>;
template <class T>
using Vec2 = glm::vec<2, T, glm::defaultp>;
/// One value per colour channel (linear RGB). Every colour quantity in brdfkit is per channel.
template <class T>
using Rgb = glm::vec<3, T, glm::defaultp>;

namespace detail {
// Unqualified calls below see the std:: overloads through the using-declarations and the
// ceres:: overloads for Jets through argument-dependent lookup.
using std::abs;
using std::acos;
using std::asin;
using std::atan;
using std::atan2;
using std::cos;
using std::erf;
using std::erfc;
using std::exp;
using std::log;
using std::sin;
using std::sqrt;
using std::tan;
template <class T>
inline T adl_abs(const T& x) {
  return abs(x);
}
template <class T>
inline T adl_acos(const T& x) {
  return acos(x);
}
template <class T>
inline T adl_asin(const T& x) {
  return asin(x);
}
template <class T>
inline T adl_atan(const T& x) {
  return atan(x);
}
template <class T>
inline T adl_atan2(const T& y, const T& x) {
  return atan2(y, x);
}
template <class T>
inline T adl_cos(const T& x) {
  return cos(x);
}
template <class T>
inline T adl_erf(const T& x) {
  return erf(x);
}
template <class T>
inline T adl_erfc(const T& x) {
  return erfc(x);
}
template <class T>
inline T adl_exp(const T& x) {
  return exp(x);
}
template <class T>
inline T adl_log(const T& x) {
  return log(x);
}
template <class T>
inline T adl_sin(const T& x) {
  return sin(x);
}
template <class T>
inline T adl_sqrt(const T& x) {
  return sqrt(x);
}
template <class T>
inline T adl_tan(const T& x) {
  return tan(x);
}
}  // namespace detail

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInvPi = 0.31830988618379067154;
inline constexpr double kSqrtPi = 1.77245385090551602730;

/// A SIMD vector of float or double lanes: the batch evaluator instantiates the term bodies
/// with one (brdf/src/lanes-inl.h, on Google Highway). Comparisons give its mask_type, and it
/// provides the static select, min, max, pow2_integral and exp_nonpositive used below, plus
/// sqrt, abs, erfc, atan2 and exp in its own namespace (found by argument-dependent lookup).
template <class T>
concept Lanes = requires {
  typename T::lane_type;
  typename T::mask_type;
};

/// What a comparison of two T gives: bool, or a Lanes' mask.
template <class T>
using Mask = decltype(std::declval<const T&>() > std::declval<const T&>());

/// Branch-free choice: `c ? a : b`. One spelling for float, double, Jet and Lanes; the
/// auto-vectorised loops rely on it being if-converted into a blend. A term's condition is
/// `auto` (bool, or a Lanes mask), never `bool`.
template <class T>
inline T select(bool c, const T& a, const T& b) {
  return c ? a : b;
}
template <Lanes T>
inline T select(const typename T::mask_type& c, const T& a, const T& b) {
  return T::select(c, a, b);
}
template <class T>
inline T min(const T& a, const T& b) {
  return a < b ? a : b;
}
template <Lanes T>
inline T min(const T& a, const T& b) {
  return T::min(a, b);
}
template <class T>
inline T max(const T& a, const T& b) {
  return a < b ? b : a;
}
template <Lanes T>
inline T max(const T& a, const T& b) {
  return T::max(a, b);
}
/// Whether c, a comparison of T, holds in every lane (for a scalar T: c), for a branch that
/// the whole vector takes.
template <class T>
inline bool all_of(const Mask<T>& c) {
  if constexpr (Lanes<T>)
    return T::all(c);
  else
    return c;
}
/// True where T has float's exponent range (float, or Lanes of float): term bodies that
/// rescale their intermediates to stay inside it test this.
template <class T>
inline constexpr bool narrow_range = [] {
  if constexpr (Lanes<T>)
    return sizeof(typename T::lane_type) == 4;
  else
    return std::is_same_v<T, float>;
}();
/// For x > 0 of narrow range: a factor near 1 / sqrt(x), to rescale a ratio of homogeneous
/// terms, whose value it leaves as it is (on Lanes the instruction's estimate, within 2^-12;
/// x below the smallest normal is taken as that).
template <class T>
inline T rescale_rsqrt(const T& x) {
  static_assert(narrow_range<T>);
  if constexpr (Lanes<T>)
    return T::approx_rsqrt(x);
  else
    return T(1) / std::sqrt(x < std::numeric_limits<T>::min() ? std::numeric_limits<T>::min() : x);
}
/// The smallest normal number of T's precision (for a Lanes, of its lanes).
template <class T>
inline T smallest_normal() {
  if constexpr (Lanes<T>)
    return T(std::numeric_limits<typename T::lane_type>::min());
  else
    return std::numeric_limits<T>::min();
}
template <class T>
inline T clamp(const T& x, const T& lo, const T& hi) {
  return min(max(x, lo), hi);
}
template <class T>
inline T sqr(const T& x) {
  return x * x;
}

/// a > 0 && b > 0 as one comparison: GCC 12 does not vectorise a loop whose select mask is
/// the && (or &) of two comparisons, so the hot terms test min(a, b) > 0 instead.
template <class T>
inline auto both_positive(const T& a, const T& b) {
  return min(a, b) > T(0);
}
template <class T>
inline auto all_positive(const T& a, const T& b, const T& c) {
  return min(min(a, b), c) > T(0);
}

#define BRDFKIT_FORWARD_UNARY(name)                              \
  inline double name(double x) {                                 \
    return std::name(x);                                         \
  }                                                              \
  template <class T>                                             \
  requires(!std::is_arithmetic_v<T>) inline T name(const T& x) { \
    return detail::adl_##name(x);                                \
  }

// float: acos/asin/atan/cos/sin/tan/log/sqrt/abs go to std:: (sqrt and abs vectorise with
// -fno-math-errno); exp and erfc have float versions of their own below.
#define BRDFKIT_FORWARD_UNARY_WITH_FLOAT(name) \
  inline float name(float x) {                 \
    return std::name(x);                       \
  }                                            \
  BRDFKIT_FORWARD_UNARY(name)

BRDFKIT_FORWARD_UNARY_WITH_FLOAT(abs)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(acos)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(asin)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(atan)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(cos)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(erf)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(log)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(sin)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(sqrt)
BRDFKIT_FORWARD_UNARY_WITH_FLOAT(tan)
BRDFKIT_FORWARD_UNARY(exp)
BRDFKIT_FORWARD_UNARY(erfc)
#undef BRDFKIT_FORWARD_UNARY_WITH_FLOAT
#undef BRDFKIT_FORWARD_UNARY

/// 1 / sqrt(x) for x > 0. Scalars, Jets and double lanes: 1 / sqrt(x). Float lanes: the
/// type's rsqrt(), the instruction's estimate refined by Newton's step (lanes-inl.h), within
/// 2 ulp of 1 / sqrt(x), where a square root and a division would take the divider twice.
template <class T>
inline T rsqrt(const T& x) {
  if constexpr (Lanes<T> && narrow_range<T>)
    return T::rsqrt(x);
  else
    return T(1) / sqrt(x);
}

inline float atan2(float y, float x) {
  return std::atan2(y, x);
}
inline double atan2(double y, double x) {
  return std::atan2(y, x);
}
template <class T>
requires(!std::is_arithmetic_v<T>) inline T atan2(const T& y, const T& x) {
  return detail::adl_atan2(y, x);
}

/// The constants of the float exp (one copy: exp(), and exp_nonpositive_f32(), which the scalar
/// path and the batch evaluator both run).
namespace float_exp {
inline constexpr float kLog2e = 1.44269504088896341f;
inline constexpr float kLn2Hi = 0.693359375f;  // few mantissa bits, so n * kLn2Hi is exact
inline constexpr float kLn2Lo = -2.12194440e-4f;
inline constexpr float kLo = -87.3365447f;    // ln(FLT_MIN)
inline constexpr float kHi = 88.7228394f;     // ln(FLT_MAX)
inline constexpr float kRound = 12582912.0f;  // 1.5 * 2^23: adding and subtracting rounds
/// Taylor coefficients of e^r, 1/7! down to 1/0!, in Horner order.
inline constexpr float kTaylor[8] = {1.0f / 5040.0f, 1.0f / 720.0f, 1.0f / 120.0f, 1.0f / 24.0f,
                                     1.0f / 6.0f,    0.5f,          1.0f,          1.0f};
}  // namespace float_exp

namespace detail {
/// e^r for |r| <= ln2/2 by the degree-7 Taylor polynomial (Horner). T is float or a Lanes of
/// floats: the scalar float path and the batch evaluator run this one body.
template <class T>
inline T exp_taylor(const T& r) {
  using float_exp::kTaylor;
  T p = T(kTaylor[0]);
  p = p * r + T(kTaylor[1]);
  p = p * r + T(kTaylor[2]);
  p = p * r + T(kTaylor[3]);
  p = p * r + T(kTaylor[4]);
  p = p * r + T(kTaylor[5]);
  p = p * r + T(kTaylor[6]);
  p = p * r + T(kTaylor[7]);
  return p;
}
/// Keeps -ffast-math in a consumer's translation unit from folding (x + c) - c away.
inline float assoc_barrier(float x) {
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 12
  return __builtin_assoc_barrier(x);
#else
  return x;
#endif
}
template <Lanes T>
inline T assoc_barrier(const T& x) {  // Highway's operations are not reassociated
  return x;
}
/// 2^n for a float nf holding an integer n in [-126, 127], by building the exponent bits.
inline float pow2_integral(float nf) {
  return std::bit_cast<float>(static_cast<std::int32_t>((static_cast<int>(nf) + 127) << 23));
}
template <Lanes T>
inline T pow2_integral(const T& nf) {
  return T::pow2_integral(nf);
}

/// exp_nonpositive(float)'s body, for float and a Lanes of floats.
template <class T>
inline T exp_nonpositive_f32(const T& x) {
  using namespace float_exp;
  const T lo(kLo);
  const T xc = select(x > lo, x, lo);
  // round to nearest by adding and subtracting 1.5 * 2^23 (see exp() below)
  const T nf = assoc_barrier(xc * T(kLog2e) + T(kRound)) - T(kRound);
  const T r = (xc - nf * T(kLn2Hi)) - nf * T(kLn2Lo);
  const T p = exp_taylor(r);
  return select(x < lo, T(0), p * pow2_integral(nf));
}

/// erfc(float)'s body, for float and a Lanes of floats.
template <class T>
inline T erfc_f32(const T& x) {
  const T z = select(x < T(0), -x, x);
  const T t = T(1) / (T(1) + T(0.5f) * z);
  T p = T(0.17087277f);
  p = p * t - T(0.82215223f);
  p = p * t + T(1.48851587f);
  p = p * t - T(1.13520398f);
  p = p * t + T(0.27886807f);
  p = p * t - T(0.18628806f);
  p = p * t + T(0.09678418f);
  p = p * t + T(0.37409196f);
  p = p * t + T(1.00002368f);
  p = p * t - T(1.26551223f);
  const T r = t * exp_nonpositive_f32(-z * z + p);  // the exponent is <= 3e-8 (at z = 0)
  return select(x >= T(0), r, T(2) - r);
}
}  // namespace detail

inline float exp_taylor(float r) {
  return detail::exp_taylor(r);
}

/// e^x in float, branch-free so that loops over it vectorise (std::expf blocks SIMD without
/// -ffast-math; performance.md §2). Cody-Waite reduction x = n ln2 + r, |r| <= ln2/2, then the
/// degree-7 Taylor polynomial: truncation error r^8/8! < 5e-9, below float's 6e-8 epsilon.
/// Results below FLT_MIN (x < -87.34) are flushed to 0 on purpose: denormals make the vector
/// path 1.8x slower and no BRDF term is that small and still visible.
inline float exp(float x) {
  using namespace float_exp;
  // Clamp with min/max patterns (one instruction each); a NaN becomes kLo here and is
  // restored at the end. Every select below tests one comparison, so the vectoriser emits a
  // single mask per select (chains of dependent selects made it shuffle masks through
  // general registers, at twice the cost).
  float xc = x > kLo ? x : kLo;
  xc = xc < kHi ? xc : kHi;
  // Round to nearest by adding and subtracting 1.5 * 2^23 (|xc log2 e| < 2^22): two adds that
  // vectorise and need no SSE4.1 (std::nearbyint is a library call on baseline x86-64, and
  // lrint or a truncate-and-fix stops GCC 12 vectorising).
  const float nf = detail::assoc_barrier(xc * kLog2e + kRound) - kRound;
  const int n = static_cast<int>(nf);
  const float r = (xc - nf * kLn2Hi) - nf * kLn2Lo;
  const float p = exp_taylor(r);
  // 2^n as 2^(n/2) 2^(n - n/2), so both factors stay normal for every n in [-126, 128].
  const int n1 = n >> 1, n2 = n - n1;
  const float s1 = std::bit_cast<float>(static_cast<std::int32_t>((n1 + 127) << 23));
  const float s2 = std::bit_cast<float>(static_cast<std::int32_t>((n2 + 127) << 23));
  float y = p * s1 * s2;
  y = x < kLo ? 0.0f : y;
  y = x > kHi ? INFINITY : y;
  return x == x ? y : x;
}

/// e^x for the arguments BRDF terms pass, x <= 0 (exp(-tan^2/alpha^2), exp(-a^2)): the same
/// polynomial as exp() without its overflow split and NaN/Inf handling, half the instructions.
/// Results below FLT_MIN (x < -87.34) are 0. Exact as well for 0 < x < 88; not for NaN or Inf.
inline float exp_nonpositive(float x) {
  return detail::exp_nonpositive_f32(x);
}
inline double exp_nonpositive(double x) {
  return std::exp(x);
}
/// Jets: their exp. Lanes: the type's own exp_nonpositive (for float lanes the body above).
template <class T>
requires(!std::is_arithmetic_v<T>) inline T exp_nonpositive(const T& x) {
  if constexpr (requires { T::exp_nonpositive(x); })
    return T::exp_nonpositive(x);
  else
    return detail::adl_exp(x);
}

/// erfc(x) in float with fractional error below 1.2e-7 everywhere: the Chebyshev fit of
/// Press et al., "Numerical Recipes" (2nd ed.), §6.2, function erfcc. GLSL has no erf, so the
/// generated shaders use the same formula and this is their C++ reference.
inline float erfc(float x) {
  return detail::erfc_f32(x);
}

namespace detail {
template <class T>
inline T erfc_given_exp(const T& x, const T&) {
  return core::erfc(x);
}
template <class T>
inline T adl_erfc_given_exp(const T& x, const T& e) {
  return erfc_given_exp(x, e);
}
}  // namespace detail
/// erfc(x), given e = exp(-x^2) that the caller has computed anyway (Smith's Beckmann Lambda):
/// double SIMD lanes and their duals, whose erfc computes that exponential itself (and a dual's
/// derivative once more), overload it to use e; everything else ignores e.
template <class T>
inline T erfc_given_exp(const T& x, const T& e) {
  return detail::adl_erfc_given_exp(x, e);
}

/// (1 - c)^5 by multiplication, with 1 - c kept in [0, 1] (pow of a negative base is
/// undefined in GLSL, and c can exceed 1 by an ulp after normalisation).
template <class T>
inline T one_minus_pow5(const T& c) {
  const T m = clamp(T(1) - c, T(0), T(1));
  const T m2 = m * m;
  return m2 * m2 * m;
}

/// sqrt of a quantity that is >= 0 in exact arithmetic but may round below it; 0 for x <= 0
/// without evaluating sqrt(0), whose derivative is infinite (a Jet would carry NaN).
template <class T>
inline T safe_sqrt(const T& x) {
  const auto pos = x > T(0);
  return select(pos, sqrt(select(pos, x, T(1))), T(0));
}

}  // namespace brdfkit::core

namespace brdfkit {
// The vector vocabulary of every module: brdfkit::Vec3 is brdfkit::core::Vec3.
using core::Rgb;
using core::Vec2;
using core::Vec3;
}  // namespace brdfkit
