// Pack<L>: a SIMD vector of float or double lanes that the term bodies (cook_torrance.hpp and
// the headers it includes) accept as their scalar T, so the batch evaluator (brdf/src/batch.cpp)
// and the fitter's Jacobian lanes (fit/src/shape_lanes.cpp) run the same bodies as the scalar
// path, one Highway vector at a time (core::Lanes in scalar.hpp states what a T must provide;
// the includer links hwy::hwy). Google Highway's per-target idiom: foreach_target.h re-includes
// this header once per instruction set (the guard below toggles), each inside HWY_NAMESPACE.
//
// Every function here is `inline`, not always_inline: the term bodies that call them are
// defined outside Highway's target region, and GCC refuses to inline an always_inline AVX-512
// function into a baseline one. The kernels that use Pack are __attribute__((flatten)), which
// inlines the term bodies into them first and then these, so no call is left.
//
// Transcendentals: float exp and erfc are brdfkit's own bodies (core::detail::exp_nonpositive_f32,
// erfc_f32), the ones the scalar float path and the GLSL run; double exp is Highway's
// (hwy/contrib/math, 1 ulp), double erfc erfc_f64() below, atan2 Highway's atan with the
// quadrant fixed. (SLEEF's vector erfc was tried twice: Clang rejects calling its AVX2 and
// AVX-512 entry points, whose vector arguments change the ABI, from Highway's per-function
// targets; and with GCC, in a fit, its 1.5-ulp erfc took as long as glibc's lane by lane.)
#if defined(BRDFKIT_BRDF_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef BRDFKIT_BRDF_LANES_INL_H_
#undef BRDFKIT_BRDF_LANES_INL_H_
#else
#define BRDFKIT_BRDF_LANES_INL_H_
#endif

#include <hwy/contrib/math/math-inl.h>
#include <hwy/highway.h>

#include <cmath>
#include <cstddef>
#include <initializer_list>

#include "brdfkit/core/erfc_chebyshev.hpp"
#include "brdfkit/core/scalar.hpp"

HWY_BEFORE_NAMESPACE();
namespace brdfkit::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

template <class L>
struct PackMask {
  hn::Mask<hn::ScalableTag<L>> m;
};

template <class L>
struct Pack {
  using lane_type = L;
  using mask_type = PackMask<L>;
  using D = hn::ScalableTag<L>;
  using V = hn::Vec<D>;
  V v;

  Pack() = default;
  inline Pack(V x) : v(x) {}  // NOLINT: implicit, so that Highway results convert
  inline explicit Pack(double c) : v(hn::Set(D(), static_cast<L>(c))) {}
  static std::size_t size() { return hn::Lanes(D()); }
  static inline Pack load(const L* p) { return hn::LoadU(D(), p); }
  inline void store(L* p) const { hn::StoreU(v, D(), p); }

  // what core:: asks of a Lanes (scalar.hpp)
  static inline Pack select(mask_type c, Pack a, Pack b) { return hn::IfThenElse(c.m, a.v, b.v); }
  // core::min and core::max as the scalar code spells them, a < b ? a : b and a < b ? b : a,
  // NaN included: max(NaN, c) is NaN, as for a double or a Jet (hn::Max(a, b), x86's max
  // instruction, returned c: a NaN model value reached the fit's loss as its floor). x86's min
  // and max return their second operand where either is NaN (or both are zero), so Min(a, b)
  // and Max(b, a) are exactly those, one instruction each; a compare and a blend instead cost
  // the float batch 4-7% (bench_eval). Elsewhere (EMU128) the compare and blend.
#if HWY_ARCH_X86 && HWY_TARGET != HWY_EMU128 && HWY_TARGET != HWY_SCALAR
  static inline Pack min(Pack a, Pack b) {
    return hn::Min(a.v, b.v);
  }
  static inline Pack max(Pack a, Pack b) {
    return hn::Max(b.v, a.v);
  }
#else
  static inline Pack min(Pack a, Pack b) {
    return hn::IfThenElse(hn::Lt(a.v, b.v), a.v, b.v);
  }
  static inline Pack max(Pack a, Pack b) {
    return hn::IfThenElse(hn::Lt(a.v, b.v), b.v, a.v);
  }
#endif
  static inline Pack pow2_integral(Pack nf) {  // float lanes holding integers in [-126, 127]
    static_assert(sizeof(L) == 4);
    // nf + 2^23 + 127 is exact and holds nf + 127 in its low mantissa bits, which the shift
    // moves into the exponent field: one add and one shift, where ConvertTo would add Highway's
    // four-instruction overflow fix-up
    const hn::RebindToSigned<D> di;
    const auto biased = hn::BitCast(di, hn::Add(nf.v, hn::Set(D(), L(8388608.0f + 127.0f))));
    return hn::BitCast(D(), hn::ShiftLeft<23>(biased));
  }
  // core::all_of and core::rescale_rsqrt
  static inline bool all(mask_type c) {
    return hn::AllTrue(D(), c.m);
  }
  static inline Pack approx_rsqrt(Pack x) {
    return hn::ApproximateReciprocalSqrt(hn::Max(x.v, hn::Set(D(), std::numeric_limits<L>::min())));
  }
  /// core::rsqrt for float lanes: 1 / sqrt(x) for x > 0 (below the smallest normal x is
  /// taken as that), within 2 ulp (tests/brdf/batch_test.cpp). AVX-512's estimate (within
  /// 2^-14) takes one Newton step y (1.5 - 0.5 x y^2); the others' (AVX2 and SSE4: 1.5 x 2^-12;
  /// the portable EMU128 and SCALAR targets' ~2e-3) take two. On this Zen 5 core an AVX-512 square
  /// root takes the time of ~9 FMAs, a division ~5, the estimate at most 1.5 (bench_eval
  /// --benchmark_filter=Issue512).
  static inline Pack rsqrt(Pack x) {
    static_assert(sizeof(L) == 4);
    const V half = hn::Mul(x.v, hn::Set(D(), L(0.5)));
    V y = approx_rsqrt(x).v;
    const auto step = [&](V r) {
      return hn::Mul(r, hn::NegMulAdd(hn::Mul(half, r), r, hn::Set(D(), L(1.5))));
    };
    y = step(y);
#if !(HWY_ARCH_X86 && HWY_TARGET <= HWY_AVX3)
    y = step(y);
#endif
    return y;
  }
  static inline Pack exp_nonpositive(Pack x) {
    if constexpr (sizeof(L) == 4)
      return core::detail::exp_nonpositive_f32(x);
    else
      return hn::Exp(D(), x.v);
  }
};

// Hidden friends of a class template would lose Highway's target attributes in GCC 12 (they
// are instantiated outside the target region): the operators are templates at namespace
// scope, found by argument-dependent lookup all the same.
template <class L>
inline PackMask<L> operator!(PackMask<L> a) {
  return {hn::Not(a.m)};
}
template <class L>
inline Pack<L> operator+(Pack<L> a, Pack<L> b) {
  return hn::Add(a.v, b.v);
}
template <class L>
inline Pack<L> operator-(Pack<L> a, Pack<L> b) {
  return hn::Sub(a.v, b.v);
}
template <class L>
inline Pack<L> operator*(Pack<L> a, Pack<L> b) {
  return hn::Mul(a.v, b.v);
}
template <class L>
inline Pack<L> operator/(Pack<L> a, Pack<L> b) {
  return hn::Div(a.v, b.v);
}
template <class L>
inline Pack<L> operator-(Pack<L> a) {
  return hn::Neg(a.v);
}
template <class L>
inline Pack<L>& operator+=(Pack<L>& a, Pack<L> b) {
  return a = a + b;
}
template <class L>
inline Pack<L>& operator-=(Pack<L>& a, Pack<L> b) {
  return a = a - b;
}
template <class L>
inline Pack<L>& operator*=(Pack<L>& a, Pack<L> b) {
  return a = a * b;
}
template <class L>
inline Pack<L>& operator/=(Pack<L>& a, Pack<L> b) {
  return a = a / b;
}
template <class L>
inline PackMask<L> operator<(Pack<L> a, Pack<L> b) {
  return {hn::Lt(a.v, b.v)};
}
template <class L>
inline PackMask<L> operator>(Pack<L> a, Pack<L> b) {
  return {hn::Gt(a.v, b.v)};
}
template <class L>
inline PackMask<L> operator<=(Pack<L> a, Pack<L> b) {
  return {hn::Le(a.v, b.v)};
}
template <class L>
inline PackMask<L> operator>=(Pack<L> a, Pack<L> b) {
  return {hn::Ge(a.v, b.v)};
}
template <class L>
inline PackMask<L> operator==(Pack<L> a, Pack<L> b) {
  return {hn::Eq(a.v, b.v)};
}
template <class L>
inline Pack<L> exp(Pack<L> x) {
  return hn::Exp(typename Pack<L>::D(), x.v);
}
template <class L>
inline Pack<L> sqrt(Pack<L> x) {
  return hn::Sqrt(x.v);
}
template <class L>
inline Pack<L> abs(Pack<L> x) {
  return hn::Abs(x.v);
}
/// Highway's log and log1p (hwy/contrib/math: 4 and 2 ulp at most)
template <class L>
inline Pack<L> log(Pack<L> x) {
  return hn::Log(typename Pack<L>::D(), x.v);
}
template <class L>
inline Pack<L> log1p(Pack<L> x) {
  return hn::Log1p(typename Pack<L>::D(), x.v);
}
/// cbrt (Highway has none): for |x| in [1e-280, 1e280] (float: [1e-30, 1e30]), y = exp(log|x| / 3)
/// from Highway's log and exp (a few hundred ulp at most, the exponent's 1/3 rounded), then one
/// Newton step on y^3 = |x| whose residual y^2 y - |x| is one FMA: within an ulp of std::cbrt.
/// A vector with any lane outside that range (0, denormals, inf, NaN) goes lane by lane through
/// std::cbrt. Glibc's cbrt lane by lane was 4% of a MERL fit's CPU time (its metrics).
template <class L>
inline Pack<L> cbrt(Pack<L> x) {
  using D = typename Pack<L>::D;
  const D d;
  const auto ax = hn::Abs(x.v);
  constexpr L lo = sizeof(L) == 8 ? L(1e-280) : L(1e-30), hi = L(1) / lo;
  // NaN compares false: it takes the lane-by-lane path
  if (!hn::AllTrue(d, hn::And(hn::Ge(ax, hn::Set(d, lo)), hn::Le(ax, hn::Set(d, hi))))) {
    HWY_ALIGN L lanes[hn::MaxLanes(D())];
    hn::Store(x.v, d, lanes);
    for (std::size_t i = 0; i < hn::Lanes(d); ++i) lanes[i] = std::cbrt(lanes[i]);
    return hn::Load(d, lanes);
  }
  const auto y0 = hn::Exp(d, hn::Mul(hn::Log(d, ax), hn::Set(d, L(1) / L(3))));
  const auto y2 = hn::Mul(y0, y0);
  const auto r = hn::MulSub(y2, y0, ax);  // y0^3 - |x|, y2's rounding included
  const auto y = hn::Sub(y0, hn::Div(r, hn::Mul(hn::Set(d, L(3)), y2)));
  return hn::CopySignToAbs(y, x.v);
}
/// erfc of double lanes given e = exp(-x^2) (core::erfc_given_exp): e erfcx(|x|), the Chebyshev
/// series of erfc_f64(), without its exponential; 2 - that for x < 0.
inline Pack<double> erfc_given_exp(Pack<double> xp, Pack<double> ep) {
  using Table = core::detail::ErfcxChebyshev;
  const hn::ScalableTag<double> d;
  const Table& t = core::detail::erfcx_chebyshev();
  const auto x = xp.v, ax = hn::Abs(x);
  const auto r = hn::Div(hn::Set(d, 1.0), hn::Add(ax, hn::Set(d, Table::kScale)));
  const auto s = hn::NegMulAdd(hn::Set(d, 2 * Table::kScale), r, hn::Set(d, 1.0));
  const auto s2 = hn::Add(s, s);
  auto b1 = hn::Zero(d), b2 = hn::Zero(d);
  for (int j = Table::kTerms - 1; j >= 1; --j) {  // Clenshaw
    const auto b0 = hn::MulAdd(s2, b1, hn::Sub(hn::Set(d, t.c[j]), b2));
    b2 = b1;
    b1 = b0;
  }
  const auto h = hn::MulAdd(s, b1, hn::Sub(hn::Set(d, t.c[0]), b2));
  const auto erfcx = hn::Mul(hn::Mul(h, hn::Set(d, Table::kScale)), r);
  const auto y = hn::Mul(ep.v, erfcx);
  return hn::IfThenElse(hn::Lt(x, hn::Zero(d)), hn::Sub(hn::Set(d, 2.0), y), y);
}

/// erfc of double lanes (Highway has none): exp(-x^2) erfcx(x), erfcx from the Chebyshev series
/// of erfc_chebyshev.hpp in s = 1 - 6 / (|x| + 3), exp(-x^2) with x^2 split into its rounded
/// value and the FMA's remainder; 2 - erfc(-x) for x < 0. Within 4.1 ulp of std::erfc where
/// erfc > 1e-290 (|x| < 26); 0 at +inf, 2 at -inf, NaN for NaN.
inline Pack<double> erfc_f64(Pack<double> xp) {
  const hn::ScalableTag<double> d;
  const auto ax = hn::Abs(xp.v);
  // x^2 = hi + lo exactly; lo left out where exp(-x^2) is 0 anyway (it is inf - inf at inf)
  const auto hi = hn::Mul(ax, ax);
  const auto lo = hn::IfThenElseZero(hn::Lt(ax, hn::Set(d, 30.0)), hn::MulSub(ax, ax, hi));
  const auto e = hn::Mul(hn::Exp(d, hn::Neg(hi)), hn::Sub(hn::Set(d, 1.0), lo));
  return erfc_given_exp(xp, e);
}

template <class L>
inline Pack<L> erfc(Pack<L> x) {
  if constexpr (sizeof(L) == 4)
    return core::detail::erfc_f32(x);
  else
    return erfc_f64(x);
}
template <class L>
/// atan2(y, x) for y >= 0 (theta_of's use: y = |n x h|), from Highway's atan.
inline Pack<L> atan2(Pack<L> y, Pack<L> x) {
  const typename Pack<L>::D d;
  const typename Pack<L>::V ax = hn::Abs(x.v);
  const auto x_zero = hn::Eq(ax, hn::Zero(d));
  const typename Pack<L>::V t =
      hn::Atan(d, hn::Div(y.v, hn::IfThenElse(x_zero, hn::Set(d, L(1)), ax)));
  const typename Pack<L>::V pi = hn::Set(d, static_cast<L>(core::kPi));
  const typename Pack<L>::V r = hn::IfThenElse(hn::Lt(x.v, hn::Zero(d)), hn::Sub(pi, t), t);
  return hn::IfThenElse(x_zero, hn::Set(d, static_cast<L>(core::kPi / 2)), r);
}

/// Two vectors as one: every operation is issued on both halves side by side, so a loop over
/// Pack2 runs two independent dependency chains interleaved in the instruction stream.
template <class L>
struct Pack2Mask {
  PackMask<L> a, b;
};
template <class L>
inline Pack2Mask<L> operator!(Pack2Mask<L> m) {
  return {!m.a, !m.b};
}

template <class L>
struct Pack2 {
  using lane_type = L;
  using mask_type = Pack2Mask<L>;
  using Half = Pack<L>;
  Half a, b;

  Pack2() = default;
  inline Pack2(Half x, Half y) : a(x), b(y) {}
  inline explicit Pack2(double c) : a(c), b(c) {}
  static std::size_t size() { return 2 * Half::size(); }
  static inline Pack2 load(const L* p) { return {Half::load(p), Half::load(p + Half::size())}; }
  inline void store(L* p) const {
    a.store(p);
    b.store(p + Half::size());
  }
  static inline Pack2 select(mask_type c, Pack2 x, Pack2 y) {
    return {Half::select(c.a, x.a, y.a), Half::select(c.b, x.b, y.b)};
  }
  static inline Pack2 min(Pack2 x, Pack2 y) { return {Half::min(x.a, y.a), Half::min(x.b, y.b)}; }
  static inline Pack2 max(Pack2 x, Pack2 y) { return {Half::max(x.a, y.a), Half::max(x.b, y.b)}; }
  static inline Pack2 pow2_integral(Pack2 nf) {
    return {Half::pow2_integral(nf.a), Half::pow2_integral(nf.b)};
  }
  static inline bool all(mask_type c) { return Half::all(c.a) && Half::all(c.b); }
  static inline Pack2 approx_rsqrt(Pack2 x) {
    return {Half::approx_rsqrt(x.a), Half::approx_rsqrt(x.b)};
  }
  static inline Pack2 rsqrt(Pack2 x) { return {Half::rsqrt(x.a), Half::rsqrt(x.b)}; }
  static inline Pack2 exp_nonpositive(Pack2 x) {
    if constexpr (sizeof(L) == 4)
      return core::detail::exp_nonpositive_f32(x);
    else
      return {Half::exp_nonpositive(x.a), Half::exp_nonpositive(x.b)};
  }
};

#define BRDFKIT_PACK2_BINARY(op)                             \
  template <class L>                                         \
  inline Pack2<L> operator op(Pack2<L> x, Pack2<L> y) {      \
    return {x.a op y.a, x.b op y.b};                         \
  }                                                          \
  template <class L>                                         \
  inline Pack2<L>& operator op##=(Pack2<L>& x, Pack2<L> y) { \
    return x = x op y;                                       \
  }
BRDFKIT_PACK2_BINARY(+)
BRDFKIT_PACK2_BINARY(-)
BRDFKIT_PACK2_BINARY(*)
BRDFKIT_PACK2_BINARY(/)
#undef BRDFKIT_PACK2_BINARY
#define BRDFKIT_PACK2_COMPARE(op)                           \
  template <class L>                                        \
  inline Pack2Mask<L> operator op(Pack2<L> x, Pack2<L> y) { \
    return {x.a op y.a, x.b op y.b};                        \
  }
BRDFKIT_PACK2_COMPARE(<)
BRDFKIT_PACK2_COMPARE(>)
BRDFKIT_PACK2_COMPARE(<=)
BRDFKIT_PACK2_COMPARE(>=)
BRDFKIT_PACK2_COMPARE(==)
#undef BRDFKIT_PACK2_COMPARE
template <class L>
inline Pack2<L> operator-(Pack2<L> x) {
  return {-x.a, -x.b};
}
#define BRDFKIT_PACK2_UNARY(name)    \
  template <class L>                 \
  inline Pack2<L> name(Pack2<L> x) { \
    return {name(x.a), name(x.b)};   \
  }
BRDFKIT_PACK2_UNARY(exp)
BRDFKIT_PACK2_UNARY(sqrt)
BRDFKIT_PACK2_UNARY(abs)
BRDFKIT_PACK2_UNARY(log)
BRDFKIT_PACK2_UNARY(log1p)
BRDFKIT_PACK2_UNARY(erfc)
#undef BRDFKIT_PACK2_UNARY
template <class L>
inline Pack2<L> atan2(Pack2<L> y, Pack2<L> x) {
  return {atan2(y.a, x.a), atan2(y.b, x.b)};
}
inline Pack2<double> erfc_given_exp(Pack2<double> x, Pack2<double> e) {
  return {erfc_given_exp(x.a, e.a), erfc_given_exp(x.b, e.b)};
}

}  // namespace brdfkit::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#endif  // per-target include guard
