// Floating-point operations per evaluation, counted by running the term bodies with Counted: a
// float that counts each add, subtract, multiply, divide and square root as one flop (an FMA is
// two, as in the FMA peak), and nothing for comparisons, selects, min/max, negation and abs
// (no arithmetic). It satisfies core::Lanes, so the bodies take the branches the batch
// evaluator's Pack takes (float exp and erfc are brdfkit's polynomial bodies, counted op by op).
#pragma once

#include <cmath>
#include <cstdint>

#include "brdfkit/brdf/batch.hpp"
#include "brdfkit/brdf/cook_torrance.hpp"

namespace brdfkit::bench {

inline std::uint64_t g_flops = 0;

struct Counted {
  using lane_type = float;
  struct Mask {
    bool b;
    friend Mask operator!(Mask m) { return {!m.b}; }
  };
  using mask_type = Mask;
  float v = 0;

  Counted() = default;
  explicit Counted(double c) : v(static_cast<float>(c)) {}
  static Counted make(float x) {
    Counted c;
    c.v = x;
    return c;
  }
  static Counted select(Mask c, Counted a, Counted b) { return c.b ? a : b; }
  static Counted min(Counted a, Counted b) { return a.v < b.v ? a : b; }
  static Counted max(Counted a, Counted b) { return a.v < b.v ? b : a; }
  static Counted pow2_integral(Counted nf) {  // Pack: one add and one shift
    ++g_flops;
    return make(std::ldexp(1.0f, static_cast<int>(nf.v)));
  }
  static bool all(Mask c) { return c.b; }
  static Counted approx_rsqrt(Counted x) {  // Pack: one estimate instruction
    ++g_flops;
    return make(1.0f / std::sqrt(x.v));
  }
  // Pack (AVX-512): the estimate, then Newton's step (three products and an FMA)
  static Counted rsqrt(Counted x) {
    g_flops += 6;
    return make(1.0f / std::sqrt(x.v));
  }
  static Counted exp_nonpositive(Counted x) { return core::detail::exp_nonpositive_f32(x); }
};

#define BRDFKIT_COUNTED_OP(op)                       \
  inline Counted operator op(Counted a, Counted b) { \
    ++g_flops;                                       \
    return Counted::make(a.v op b.v);                \
  }
BRDFKIT_COUNTED_OP(+)
BRDFKIT_COUNTED_OP(-)
BRDFKIT_COUNTED_OP(*)
BRDFKIT_COUNTED_OP(/)
#undef BRDFKIT_COUNTED_OP
inline Counted operator-(Counted a) {
  return Counted::make(-a.v);
}
inline Counted& operator+=(Counted& a, Counted b) {
  return a = a + b;
}
inline Counted& operator-=(Counted& a, Counted b) {
  return a = a - b;
}
inline Counted& operator*=(Counted& a, Counted b) {
  return a = a * b;
}
inline Counted& operator/=(Counted& a, Counted b) {
  return a = a / b;
}
inline Counted::Mask operator<(Counted a, Counted b) {
  return {a.v < b.v};
}
inline Counted::Mask operator>(Counted a, Counted b) {
  return {a.v > b.v};
}
inline Counted::Mask operator<=(Counted a, Counted b) {
  return {a.v <= b.v};
}
inline Counted::Mask operator>=(Counted a, Counted b) {
  return {a.v >= b.v};
}
inline Counted::Mask operator==(Counted a, Counted b) {
  return {a.v == b.v};
}
inline Counted sqrt(Counted x) {
  ++g_flops;
  return Counted::make(std::sqrt(x.v));
}
inline Counted abs(Counted x) {
  return Counted::make(std::abs(x.v));
}
inline Counted erfc(Counted x) {
  return core::detail::erfc_f32(x);
}
inline Counted exp(Counted x) {
  return core::detail::exp_nonpositive_f32(x);
}
inline Counted atan2(Counted y, Counted x) {  // Highway's atan: a degree-8 polynomial and fix-ups
  g_flops += 20;
  return Counted::make(std::atan2(y.v, x.v));
}

/// Flops of one evaluation of p, composed as the batch evaluator composes it (brdf/src/batch.cpp:
/// a pair with sum forms, Beckmann + V-cavity, through sum_specular(), else half vector, D, G from
/// the Lambdas, then Fresnel per channel and the sum). Operations the bodies compute from
/// parameters alone (1 / alpha inside beckmann_d, for one) are counted too, though the compiler
/// hoists them out of the batch's loops: the count is an upper bound on the flops the batch
/// executes.
///
/// The float batch (on AVX-512 and AVX2) reads two terms from polynomial tables instead
/// (brdf/src/segment_table.hpp), counted as its loops compute them: Beckmann's exact Lambda in
/// place of its formula's second stage, per direction the segment and x (7 flops), Horner of
/// degree 5 (10) and 2 sqrt(pi) a (1); and, in batches of 2048 pairs or more where the
/// material's table passes its test, an exact Fresnel term: the segment and x from
/// u = c (24 - 8 c) (9), then Horner of degree 6 per channel (12).
inline double batch_flops_per_eval(const MaterialParams<double>& pd, const Vec3<double>& wid,
                                   const Vec3<double>& wod) {
  using C = Counted;
  const MaterialParams<C> p = cast_params<C>(pd);
  const Vec3<C> wi(C(wid.x), C(wid.y), C(wid.z)), wo(C(wod.x), C(wod.y), C(wod.z));
  if (p.model == Model::lambert) return 0;  // a constant per channel, selected: no arithmetic
  const C iax = C(1) / p.alpha_x, iay = C(1) / p.alpha_y;  // per tile in the batch
  g_flops = 0;
  C s, cos_d;
  if (sum_form_pair(pd.distribution, pd.masking)) {
    visit(pd.distribution, [&](auto d) {
      visit(pd.masking, [&](auto m) {
        if constexpr (kSumForm<double, std::remove_cvref_t<decltype(d)>::value,
                               std::remove_cvref_t<decltype(m)>::value>) {
          const SumSpecular<C> b = sum_specular(d, m, wi, wo, iax, iay);
          s = b.d * b.g * b.inv_cos;
          cos_d = b.cos_d;
        }
      });
    });
  } else {
    const HalfVector<C> g = half_vector(wi, wo);
    const C d = microfacet_d(p, g.h), gm = microfacet_g(p, wi, wo, g.h);
    s = core::select(g.valid, d * gm / (wi.z * wo.z), C(0));
    cos_d = g.cos_d;
    if (pd.distribution != Distribution::ggx && pd.smith_form == SmithForm::exact &&
        pd.masking != Masking::v_cavity && detail::lambda_table_report().usable) {
      // the formula's second stage of both directions out (its flops: the argument and the
      // ratio, less the argument's), the table's in
      const std::uint64_t before = g_flops;
      for (const Vec3<C>* w : {&wi, &wo})
        (void)lambda_ratio_of_argument_term(Tag<Distribution::beckmann>{}, Tag<SmithForm::exact>{},
                                            beckmann_smith_a(*w, p.alpha_x, p.alpha_y));
      const std::uint64_t both = g_flops;
      for (const Vec3<C>* w : {&wi, &wo}) (void)beckmann_smith_a(*w, p.alpha_x, p.alpha_y);
      const std::uint64_t stage = (both - before) - (g_flops - both);
      g_flops = before - stage + 2 * 18;
    }
  }
  // the batch's conductor loop leaves out the range test where every channel is proven in range
  const bool proven =
      pd.fresnel == FresnelType::conductor && conductor_in_float_range(pd.eta, pd.k);
  // and computes one F for the three channels where their Fresnel parameters agree
  const bool one_f = fresnel_same_in_every_channel(pd);
  const bool table =
      term(pd.fresnel).table_backed && detail::fresnel_table_report(cast_params<float>(pd)).usable;
  if (table) g_flops += 9;
  C f;
  for (int c = 0; c < 3; ++c) {
    if (c == 0 || !one_f) {
      if (table)
        g_flops += 12;
      else
        f = proven ? fresnel_conductor<C, ConductorRange::proven>(cos_d, p.eta[c], p.k[c])
                   : fresnel_channel(p, c, cos_d, wo.z);
    }
    (void)(p.kd[c] * C(1) + p.ks[c] * f * s);
  }
  return static_cast<double>(g_flops);
}

}  // namespace brdfkit::bench
