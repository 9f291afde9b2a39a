// The batch evaluator: the term bodies of cook_torrance.hpp, instantiated with T = Wide<L>
// (two Highway vectors of float or double lanes side by side, lanes-inl.h), compiled once per
// instruction set (AVX-512, AVX2, SSE4 and Highway's portable EMU128), the best one chosen at
// run time (HWY_DYNAMIC_DISPATCH). No term is written here (float lanes on AVX-512 and AVX2 read
// two terms from polynomial tables instead, segment_table.hpp): a tile of pairs goes through two
// loops, the microfacet part D G / (cos_i cos_o) with the Fresnel cosine, then Fresnel and the
// sum with the diffuse part, each loop one instantiation per table entry (visit(), model.hpp),
// so the number of kernels grows with the sum of the entries, not their product.
#include "brdfkit/brdf/batch.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

// Highway's SSSE3 target gains nothing over SSE4 here, and AVX3_DL (VNNI, VBMI2) nothing over
// AVX3 for float math: left out, they would only cost build time.
#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_AVX3_DL)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "batch.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

#include "brdfkit/core/lanes-inl.h"
#include "segment_table.hpp"

HWY_BEFORE_NAMESPACE();
namespace brdfkit::HWY_NAMESPACE {
namespace {

constexpr std::size_t kTile = 256;

/// The loops' vector: two Highway vectors side by side (Pack2, lanes-inl.h), so that each
/// iteration issues two independent dependency chains interleaved (bench_eval, float: 3-9%
/// faster than one vector on every Beckmann + Smith variant in one loop per term, 2-4% once the
/// terms' stages had loops of their own).
template <class L>
using Wide = Pack2<L>;

#define BK_KERNEL __attribute__((flatten)) inline

template <class L>
struct In {
  const L *ix, *iy, *iz, *ox, *oy, *oz;
};
template <class L>
struct Out {
  L *r, *g, *b;
};
/// A tile's intermediate terms, one array each.
template <class L>
struct TileTerms {
  alignas(64) L hx[kTile], hy[kTile], hz[kTile];   ///< the half vector ((0, 0, 1) if invalid)
  alignas(64) L cos_d[kTile];                      ///< wi.h (0 if invalid)
  alignas(64) L d[kTile], g[kTile];                ///< D and G
  alignas(64) L lambda_i[kTile], lambda_o[kTile];  ///< Smith's Lambda of wi and wo
  alignas(64) L den_i[kTile], den_o[kTile];        ///< its denominators, where it is a ratio
  alignas(64) L f[3][kTile];                       ///< Fresnel per channel (staged)
  alignas(64) L inv_hz2[kTile];                    ///< 1 / hz^2 (Beckmann D, staged)
  alignas(64) L s[kTile];  ///< D G / (cos_i cos_o), 0 if invalid (Beckmann + V-cavity only)
};

template <class L>
inline Vec3<Wide<L>> load3(const L* x, const L* y, const L* z, std::size_t j) {
  using P = Wide<L>;
  return {P::load(x + j), P::load(y + j), P::load(z + j)};
}

// One loop per term, each the table entry's body (cook_torrance.hpp) on Wide<L>, composed as
// material_terms() composes them. Short loops, not one fused loop: a Smith + conductor
// iteration was ~450 instructions with a latency chain through two erfc (double's exact Lambda
// still has them), which one iteration fills the reorder buffer with, and its loop ran at ~1
// instruction per cycle; split, the iterations of each loop overlap. With float's one-exp Lambda
// the fused loop (specular_loop) was still 4-9% slower on every Beckmann + Smith variant.
// The same holds inside a term: where its body has two stages (Beckmann's D, the exact Lambda's
// argument and ratio: d_exponent_term, lambda_argument_term in cook_torrance.hpp), each stage
// has a loop of its own. These loops are bound by their dependency chains (a square root, a
// division, an exp's polynomial in series), not by the FMA pipes or the divider: at ~200 FP
// instructions waiting in the scheduler, the next iteration cannot start, so a shorter chain per
// loop lets more iterations run at once (bench_eval, float, exact Smith + Schlick: 20.1 us per
// 8192 pairs in one loop for both Lambdas and G, 16.0 in three; 15.5 with D's two stages).

template <class L>
BK_KERNEL void geometry_loop(In<L> in, TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const HalfVector<P> g =
        half_vector(load3(in.ix, in.iy, in.iz, j), load3(in.ox, in.oy, in.oz, j));
    g.h.x.store(t.hx + j);
    g.h.y.store(t.hy + j);
    g.h.z.store(t.hz + j);
    g.cos_d.store(t.cos_d + j);
  }
}

template <class L, class DTag>
BK_KERNEL void d_loop(DTag dist, const Lobe<L>& lobe, TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  const Lobe<P> l{P(lobe.alpha_x), P(lobe.alpha_y), P(lobe.gaussian_k)};
  // where the entry has D in two stages (d_exponent_term, beckmann.hpp)
  if constexpr (requires { d_exponent_term(dist, l, load3(t.hx, t.hy, t.hz, 0)); }) {
    for (std::size_t j = 0; j < n; j += P::size()) {
      const BeckmannExponent<P> x = d_exponent_term(dist, l, load3(t.hx, t.hy, t.hz, j));
      x.e.store(t.d + j);
      x.inv_hz2.store(t.inv_hz2 + j);
    }
    for (std::size_t j = 0; j < n; j += P::size())
      d_of_exponent_term(dist, l, BeckmannExponent<P>{P::load(t.d + j), P::load(t.inv_hz2 + j)})
          .store(t.d + j);
    return;
  }
  for (std::size_t j = 0; j < n; j += P::size())
    d_term(dist, l, load3(t.hx, t.hy, t.hz, j)).store(t.d + j);
}

/// Smith's Lambda of the directions w[j]
template <class L, class DTag, class STag>
BK_KERNEL void lambda_loop(DTag dist, STag form, const Lobe<L>& lobe, const L* x, const L* y,
                           const L* z, L* lambda, std::size_t n) {
  using P = Wide<L>;
  const Lobe<P> l{P(lobe.alpha_x), P(lobe.alpha_y), P(lobe.gaussian_k)};
  for (std::size_t j = 0; j < n; j += P::size())
    lambda_term(dist, form, l, load3(x, y, z, j)).store(lambda + j);
}

/// G from the Lambdas, as g_term() composes it for the Smith forms
template <class L, class MTag>
BK_KERNEL void smith_loop(MTag, In<L> in, TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const Vec3<P> wi = load3(in.ix, in.iy, in.iz, j), wo = load3(in.ox, in.oy, in.oz, j);
    const Vec3<P> h = load3(t.hx, t.hy, t.hz, j);
    const P li = P::load(t.lambda_i + j), lo = P::load(t.lambda_o + j);
    g_of_lambdas_term(MTag{}, wi, wo, h, li, lo).store(t.g + j);
  }
}

/// G straight from g_term where Lambda is a ratio: both directions and G over one division,
/// where the Lambda loops and smith_loop took five (height-correlated) or six (separable)
template <class L, class DTag, class MTag, class STag>
BK_KERNEL void ratio_g_loop(DTag dist, MTag m, STag form, const Lobe<L>& lobe, In<L> in,
                            TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  const Lobe<P> l{P(lobe.alpha_x), P(lobe.alpha_y), P(lobe.gaussian_k)};
  for (std::size_t j = 0; j < n; j += P::size()) {
    const Vec3<P> wi = load3(in.ix, in.iy, in.iz, j), wo = load3(in.ox, in.oy, in.oz, j);
    g_term(m, dist, form, l, wi, wo, load3(t.hx, t.hy, t.hz, j)).store(t.g + j);
  }
}

/// Where Lambda has an argument (kLambdaHasArgument): its first stage for wi and wo, into
/// lambda_i and lambda_o
template <class L, class DTag, class STag>
BK_KERNEL void lambda_argument_loop(DTag dist, STag form, const Lobe<L>& lobe, In<L> in,
                                    TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  const Lobe<P> l{P(lobe.alpha_x), P(lobe.alpha_y), P(lobe.gaussian_k)};
  for (std::size_t j = 0; j < n; j += P::size()) {
    lambda_argument_term(dist, form, l, load3(in.ix, in.iy, in.iz, j)).store(t.lambda_i + j);
    lambda_argument_term(dist, form, l, load3(in.ox, in.oy, in.oz, j)).store(t.lambda_o + j);
  }
}
/// and its second, in place: the ratio's num into lambda_*, den into den_*
template <class L, class DTag, class STag>
BK_KERNEL void lambda_ratio_of_argument_loop(DTag dist, STag form, TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const LambdaRatio<P> ri = lambda_ratio_of_argument_term(dist, form, P::load(t.lambda_i + j));
    const LambdaRatio<P> ro = lambda_ratio_of_argument_term(dist, form, P::load(t.lambda_o + j));
    ri.num.store(t.lambda_i + j);
    ri.den.store(t.den_i + j);
    ro.num.store(t.lambda_o + j);
    ro.den.store(t.den_o + j);
  }
}

/// G from the two directions' Lambda ratios, as g_term() composes it
template <class L, class MTag>
BK_KERNEL void ratio_smith_loop(MTag, In<L> in, TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const Vec3<P> wi = load3(in.ix, in.iy, in.iz, j), wo = load3(in.ox, in.oy, in.oz, j);
    const Vec3<P> h = load3(t.hx, t.hy, t.hz, j);
    const LambdaRatio<P> li{P::load(t.lambda_i + j), P::load(t.den_i + j)};
    const LambdaRatio<P> lo{P::load(t.lambda_o + j), P::load(t.den_o + j)};
    g_of_lambdas_term(MTag{}, wi, wo, h, li, lo).store(t.g + j);
  }
}

/// G of a masking that reads no distribution and no Smith form (its entry's smith is false: the
/// V-cavity), from the half vector: one instantiation.
template <class L, class MTag>
BK_KERNEL void unread_distribution_g_loop(MTag m, In<L> in, TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const Vec3<P> wi = load3(in.ix, in.iy, in.iz, j), wo = load3(in.ox, in.oy, in.oz, j);
    g_term(m, kUnreadDistribution, Tag<SmithForm::exact>{}, Lobe<P>{}, wi, wo,
           load3(t.hx, t.hy, t.hz, j))
        .store(t.g + j);
  }
}

/// A pair with sum forms (kSumForm, cook_torrance.hpp: the Beckmann D with the V-cavity G):
/// sum_specular(), which the scalar path runs too, takes D, G and 1 / (cos_i cos_o) from wi + wo
/// with two divisions instead of four.
template <class L, class DTag, class MTag>
BK_KERNEL void sum_form_loop(DTag d, MTag m, const Lobe<L>& lobe, In<L> in, TileTerms<L>& t,
                             std::size_t n) {
  using P = Wide<L>;
  const P iax(L(1) / lobe.alpha_x), iay(L(1) / lobe.alpha_y);
  for (std::size_t j = 0; j < n; j += P::size()) {
    const SumSpecular<P> b =
        sum_specular(d, m, load3(in.ix, in.iy, in.iz, j), load3(in.ox, in.oy, in.oz, j), iax, iay);
    (b.d * b.g * b.inv_cos).store(t.s + j);
    b.cos_d.store(t.cos_d + j);
  }
}

/// D G / (cos_i cos_o) and wi.h in one loop, for distributions whose D and Lambda are plain
/// arithmetic (GGX: no exp, no erfc), where one short iteration beats three loops' loads and
/// stores (bench_eval, min of 10 alternated runs: GGX + Smith + Schlick 9.7 -> 9.0 us per
/// 8192 pairs).
template <class L, class DTag, class MTag, class STag>
BK_KERNEL void specular_loop(DTag dist, MTag m, STag form, const Lobe<L>& lobe, In<L> in,
                             TileTerms<L>& t, std::size_t n) {
  using P = Wide<L>;
  const Lobe<P> l{P(lobe.alpha_x), P(lobe.alpha_y), P(lobe.gaussian_k)};
  for (std::size_t j = 0; j < n; j += P::size()) {
    const Vec3<P> wi = load3(in.ix, in.iy, in.iz, j), wo = load3(in.ox, in.oy, in.oz, j);
    const HalfVector<P> g = half_vector(wi, wo);
    const P d = d_term(dist, l, g.h), gm = g_term(m, dist, form, l, wi, wo, g.h);
    const P denom = core::select(g.valid, g.cos_i * g.cos_o, P(1));
    core::select(g.valid, d * gm / denom, P(0)).store(t.s + j);
    g.cos_d.store(t.cos_d + j);
  }
}

/// The exact Fresnel terms (dielectric, conductor) of the three channels, at the cosines c[j],
/// into t.f, a loop before the sum (staged_combine_loop): their square roots and division are
/// a chain that the sum's own loads and products would lengthen (bench_eval, float, medians of
/// 3: exact Smith + dielectric 17.8 -> 17.2 us per 8192 pairs, V-cavity + dielectric 8.8 -> 8.4;
/// the conductor variants within 1%).
template <ConductorRange R, bool kOneF, class L, class FTag>
BK_KERNEL void fresnel_loop(FTag ft, const MaterialParams<L>& p, const L* c, TileTerms<L>& t,
                            std::size_t n) {
  using P = Wide<L>;
  const Rgb<L>&a = fresnel_param<FTag::value, 0>(p), &b = fresnel_param<FTag::value, 1>(p);
  const P a0(a[0]), a1(a[1]), a2(a[2]), b0(b[0]), b1(b[1]), b2(b[2]);
  for (std::size_t j = 0; j < n; j += P::size()) {
    const P cj = P::load(c + j);
    f_term<R>(ft, a0, b0, SchlickCosine::h_dot_wi, cj, cj).store(t.f[0] + j);
    if constexpr (!kOneF) {
      f_term<R>(ft, a1, b1, SchlickCosine::h_dot_wi, cj, cj).store(t.f[1] + j);
      f_term<R>(ft, a2, b2, SchlickCosine::h_dot_wi, cj, cj).store(t.f[2] + j);
    }
  }
}

/// Whether this target reads segment tables (segment_table.hpp: the exact Fresnel terms and
/// Beckmann's exact Lambda in float): float lanes, 8 or 16 to a vector (AVX2, AVX-512), where a
/// segment's coefficient is one or two permutations away.
template <class L>
inline constexpr bool kTableLanes =
    hn::MaxLanes(hn::ScalableTag<float>()) >= 8 && std::is_same_v<L, float>;

/// The table's polynomials of channels [0, kChannels) at u in [0, 16] (segment_table_at(), lane
/// by lane): the segment's index and x from u, each coefficient by permutation from its row of
/// 16 (on AVX2 two rows of 8 and a blend), Horner's scheme in fused multiply-adds.
template <int kChannels, int kDegree>
inline void table_poly(const detail::SegmentTable& tab, hn::Vec<hn::ScalableTag<float>> u,
                       Pack<float> (&f)[3]) {
  using D = hn::ScalableTag<float>;
  const D d;
  const hn::RebindToSigned<D> di;
  constexpr std::size_t kN = hn::MaxLanes(D());
  static_assert(kChannels > 0 && (kN == 8 || kN == 16));  // dependent: checked where used
  // round to nearest by adding 1.5 2^23, where float's spacing is 1: r's low mantissa bits hold
  // the segment
  const auto r =
      hn::Add(hn::Min(hn::Sub(u, hn::Set(d, 0.5f)), hn::Set(d, float(detail::kSegments - 1))),
              hn::Set(d, 12582912.0f));
  const auto fi = hn::Sub(r, hn::Set(d, 12582912.0f));
  const auto x = hn::MulAdd(hn::Sub(u, fi), hn::Set(d, 2.0f), hn::Set(d, -1.0f));
  const auto idx = hn::IndicesFromVec(d, hn::And(hn::BitCast(di, r), hn::Set(di, int(kN) - 1)));
  [[maybe_unused]] const auto upper = hn::Gt(fi, hn::Set(d, 7.5f));
  const auto at = [&](const float* row) {
    if constexpr (kN == 16)
      return hn::TableLookupLanes(hn::LoadU(d, row), idx);
    else
      return hn::IfThenElse(upper, hn::TableLookupLanes(hn::LoadU(d, row + 8), idx),
                            hn::TableLookupLanes(hn::LoadU(d, row), idx));
  };
  for (int ch = 0; ch < kChannels; ++ch) {
    auto acc = at(tab.coef[ch][kDegree]);
    for (int m = kDegree - 1; m >= 0; --m) acc = hn::MulAdd(acc, x, at(tab.coef[ch][m]));
    f[ch] = acc;
  }
}

/// F of the Fresnel table's channels at the cosines c of one vector (fresnel_table_at())
template <int kChannels>
inline void table_f(const detail::SegmentTable& tab, Pack<float> c, Pack<float> (&f)[3]) {
  using D = hn::ScalableTag<float>;
  const D d;
  const auto cc = hn::Min(hn::Max(c.v, hn::Zero(d)), hn::Set(d, 1.0f));
  table_poly<kChannels, detail::kFresnelDegree>(
      tab, hn::Mul(cc, hn::MulAdd(hn::Set(d, -8.0f), cc, hn::Set(d, 24.0f))), f);  // 16 w(c)
}

/// Beckmann's exact Lambda as the ratio {num, den} of argument a, from the Lambda table: {g(a),
/// 2 sqrt(pi) a} below a = 4 (lambda_table_at()), {0, 1} from there on (along the normal too,
/// where a is FLT_MAX), {1, 0} on and below the horizon (a <= 1e-30), as
/// beckmann_lambda_exact_ratio_a gives them.
template <class L>  // float
inline LambdaRatio<Pack<L>> table_lambda(const detail::SegmentTable& tab, Pack<L> a) {
  using D = hn::ScalableTag<L>;
  using H = Pack<L>;
  const D d;
  H g[3];
  table_poly<1, detail::kLambdaDegree>(
      tab, hn::Min(hn::Mul(a.v, hn::Set(d, 4.0f)), hn::Set(d, float(detail::kSegments))), g);
  const auto tail = a >= H(detail::kLambdaTableEnd), horizon = a <= H(1e-30);
  return {core::select(tail, H(0), core::select(horizon, H(1), g[0])),
          core::select(tail, H(1), core::select(horizon, H(0), H(2 * core::kSqrtPi) * a))};
}

/// The exact Lambda's second stage from the Lambda table, both directions, and G from the
/// ratios, as lambda_ratio_of_argument_loop and ratio_smith_loop compute them, in one loop: the
/// table's 6 permutations and 5 FMAs per direction, where the formula takes an exp and
/// polynomials of degree 4 and 6, leave a chain short enough to share a loop with G's division
/// (bench_eval, float, medians of 3: exact Smith + Schlick 15.4 -> 12.6 us per 8192 pairs with
/// the table in a loop of its own, 12.2 in G's; exact Smith + conductor 16.3 -> 15.3)
template <class L, class MTag>
BK_KERNEL void table_smith_loop(MTag, const detail::SegmentTable& tab, In<L> in, TileTerms<L>& t,
                                std::size_t n) {
  using P = Wide<L>;
  using H = Pack<L>;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const Vec3<P> wi = load3(in.ix, in.iy, in.iz, j), wo = load3(in.ox, in.oy, in.oz, j);
    const Vec3<P> h = load3(t.hx, t.hy, t.hz, j);
    const P ai = P::load(t.lambda_i + j), ao = P::load(t.lambda_o + j);
    const LambdaRatio<H> ria = table_lambda(tab, ai.a), rib = table_lambda(tab, ai.b);
    const LambdaRatio<H> roa = table_lambda(tab, ao.a), rob = table_lambda(tab, ao.b);
    const LambdaRatio<P> li{P(ria.num, rib.num), P(ria.den, rib.den)};
    const LambdaRatio<P> lo{P(roa.num, rob.num), P(roa.den, rob.den)};
    g_of_lambdas_term(MTag{}, wi, wo, h, li, lo).store(t.g + j);
  }
}

/// The exact Fresnel of the three channels from the material's table, into t.f (as
/// fresnel_loop): no square root or division, 21 permutations and 19 FMAs per vector for three
/// channels (bench_eval, float, medians of 3: V-cavity + conductor 15.2 -> 9.2 us per 8192
/// pairs, rational Smith + conductor 18.5 -> 12.8; the table's build is not in these, see
/// eval_batch).
template <bool kOneF>
BK_KERNEL void fresnel_table_loop(const detail::SegmentTable& tab, const float* c,
                                  TileTerms<float>& t, std::size_t n) {
  using P = Wide<float>;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const P cj = P::load(c + j);
    Pack<float> fa[3], fb[3];
    table_f<kOneF ? 1 : 3>(tab, cj.a, fa);
    table_f<kOneF ? 1 : 3>(tab, cj.b, fb);
    for (int ch = 0; ch < (kOneF ? 1 : 3); ++ch) P(fa[ch], fb[ch]).store(t.f[ch] + j);
  }
}

/// kd / pi where the pair is valid, plus ks F D G / (denominator cos_i cos_o), per channel, F
/// from t.f; with kFused the specular factor D G / (cos_i cos_o) is t.s.
template <bool kFused, bool kOneF, class L>
BK_KERNEL void staged_combine_loop(const MaterialParams<L>& p, In<L> in, const TileTerms<L>& t,
                                   Out<L> out, std::size_t n) {
  using P = Wide<L>;
  const L inv_pi = L(core::kInvPi), inv_denom = inverse_denominator_constant<L>(p.denominator);
  const P kdr(p.kd.x * inv_pi), kdg(p.kd.y * inv_pi), kdb(p.kd.z * inv_pi);
  const P ksr(p.ks.x * inv_denom), ksg(p.ks.y * inv_denom), ksb(p.ks.z * inv_denom);
  for (std::size_t j = 0; j < n; j += P::size()) {
    const P iz = P::load(in.iz + j), oz = P::load(in.oz + j);
    const auto valid = core::both_positive(iz, oz);
    P s;
    if constexpr (kFused)
      s = P::load(t.s + j);
    else
      s = core::select(valid, P::load(t.d + j) * P::load(t.g + j) / (iz * oz), P(0));
    const P diff = core::select(valid, P(1), P(0));
    const P fr = P::load(t.f[0] + j);
    P fg = fr, fb = fr;
    if constexpr (!kOneF) {
      fg = P::load(t.f[1] + j);
      fb = P::load(t.f[2] + j);
    }
    (kdr * diff + ksr * fr * s).store(out.r + j);
    (kdg * diff + ksg * fg * s).store(out.g + j);
    (kdb * diff + ksb * fb * s).store(out.b + j);
  }
}

/// Fresnel at the cosines c[j] (already the one the entry reads) and the sum. The exact terms
/// (dielectric, conductor) first in a loop of their own into t.f, from the material's table
/// where there is one, else fresnel_loop: their square roots and division are a chain that the
/// sum's own loads and products would lengthen. Schlick and none inside the sum: the three
/// channels' bodies inlined side by side, so what they share (Schlick's (1 - c)^5) is computed
/// once and F is never stored (bench_eval, float, medians of 3, alternated: V-cavity + Schlick
/// 7.85 -> 6.6 us per 8192 pairs, GGX + Smith + Schlick 8.3 -> 7.4). With kOneF
/// (fresnel_same_in_every_channel) the red channel's F serves all three. The sum is written
/// twice, here and in staged_combine_loop: one loop taking F from a callable (std::array of
/// the three channels) ran 6-10% slower on every Schlick variant and 7% on V-cavity +
/// dielectric (bench_eval, float, alternated with the binary before: V-cavity + Schlick 6.5 ->
/// 7.0 us, GGX + Smith + Schlick 7.0 -> 7.6).
template <bool kFused, ConductorRange R, bool kOneF, class L, class FTag>
BK_KERNEL void fresnel_combine_loop(FTag ft, const MaterialParams<L>& p,
                                    const detail::SegmentTable* table, In<L> in, const L* c,
                                    TileTerms<L>& t, Out<L> out, std::size_t n) {
  using P = Wide<L>;
  if constexpr (term(FTag::value).table_backed) {
    if constexpr (kTableLanes<L>) {
      if (table)
        fresnel_table_loop<kOneF>(*table, c, t, n);
      else
        fresnel_loop<R, kOneF>(ft, p, c, t, n);
    } else {
      fresnel_loop<R, kOneF>(ft, p, c, t, n);
    }
    staged_combine_loop<kFused, kOneF>(p, in, t, out, n);
    return;
  }
  const L inv_pi = L(core::kInvPi), inv_denom = inverse_denominator_constant<L>(p.denominator);
  const P kdr(p.kd.x * inv_pi), kdg(p.kd.y * inv_pi), kdb(p.kd.z * inv_pi);
  const P ksr(p.ks.x * inv_denom), ksg(p.ks.y * inv_denom), ksb(p.ks.z * inv_denom);
  const Rgb<L>&a = fresnel_param<FTag::value, 0>(p), &b = fresnel_param<FTag::value, 1>(p);
  const P a0(a[0]), a1(a[1]), a2(a[2]), b0(b[0]), b1(b[1]), b2(b[2]);
  for (std::size_t j = 0; j < n; j += P::size()) {
    const P iz = P::load(in.iz + j), oz = P::load(in.oz + j);
    const auto valid = core::both_positive(iz, oz);
    P s;
    if constexpr (kFused)
      s = P::load(t.s + j);
    else
      s = core::select(valid, P::load(t.d + j) * P::load(t.g + j) / (iz * oz), P(0));
    const P cj = P::load(c + j);
    const P diff = core::select(valid, P(1), P(0));
    const P fr = f_term<R>(ft, a0, b0, SchlickCosine::h_dot_wi, cj, cj);
    P fg = fr, fb = fr;
    if constexpr (!kOneF) {
      fg = f_term<R>(ft, a1, b1, SchlickCosine::h_dot_wi, cj, cj);
      fb = f_term<R>(ft, a2, b2, SchlickCosine::h_dot_wi, cj, cj);
    }
    (kdr * diff + ksr * fr * s).store(out.r + j);
    (kdg * diff + ksg * fg * s).store(out.g + j);
    (kdb * diff + ksb * fb * s).store(out.b + j);
  }
}

template <class L>
BK_KERNEL void lambert_loop(const MaterialParams<L>& p, In<L> in, Out<L> out, std::size_t n) {
  using P = Wide<L>;
  const L inv_pi = L(core::kInvPi);
  const P kr(p.kd.x * inv_pi), kg(p.kd.y * inv_pi), kb(p.kd.z * inv_pi);
  for (std::size_t j = 0; j < n; j += P::size()) {
    const auto valid = core::both_positive(P::load(in.iz + j), P::load(in.oz + j));
    core::select(valid, kr, P(0)).store(out.r + j);
    core::select(valid, kg, P(0)).store(out.g + j);
    core::select(valid, kb, P(0)).store(out.b + j);
  }
}
#undef BK_KERNEL

/// One tile of n pairs, n a multiple of the vector length.
template <class L>
void tile(const MaterialParams<L>& p, const detail::SegmentTable* table, In<L> in, Out<L> out,
          TileTerms<L>& t, std::size_t n) {
  if (p.model == Model::lambert) return lambert_loop(p, in, out, n);
  const Lobe<L> lobe = lobe_of(p);
  [[maybe_unused]] const detail::SegmentTable* lambda_table = nullptr;
  if constexpr (kTableLanes<L>)
    if (const detail::SegmentTable& lt = detail::beckmann_lambda_table(); lt.usable)
      lambda_table = &lt;
  // one loop for the specular factor where its terms are cheap (a pair with sum forms, the
  // Beckmann D with the V-cavity G; GGX, whose table entry costs plain arithmetic), else one
  // loop per term
  const bool sum_form = sum_form_pair(p.distribution, p.masking);
  const bool fused = sum_form || term(p.distribution).cost == Cost::arithmetic;
  // plain lambdas: BRDFKIT_INLINE_LAMBDA's always_inline would have GCC inline this target's
  // code into visit(), which is compiled for the baseline
  if (sum_form) {
    visit(p.distribution, [&](auto d) {
      visit(p.masking, [&](auto m) {
        constexpr Distribution D = std::remove_cvref_t<decltype(d)>::value;
        constexpr Masking M = std::remove_cvref_t<decltype(m)>::value;
        if constexpr (kSumForm<double, D, M>) {  // sum_form_pair's choice
          static_assert(kSumForm<Wide<L>, D, M>, "a pair's sum forms must take the batch's lanes");
          sum_form_loop(d, m, lobe, in, t, n);
        }
      });
    });
  } else if (fused) {
    visit(p.distribution, [&](auto d) {
      if constexpr (term(std::remove_cvref_t<decltype(d)>::value).cost == Cost::arithmetic)
        visit(p.masking, [&](auto m) {
          // the V-cavity and GGX read no Smith form: one instantiation
          specular_loop(d, m, Tag<SmithForm::exact>{}, lobe, in, t, n);
        });
    });
  } else {
    geometry_loop(in, t, n);
    visit(p.distribution, [&](auto d) {
      if constexpr (term(std::remove_cvref_t<decltype(d)>::value).cost != Cost::arithmetic) {
        d_loop(d, lobe, t, n);
        visit(p.masking, [&](auto m) {
          if constexpr (!term(std::remove_cvref_t<decltype(m)>::value).smith) {
            unread_distribution_g_loop(m, in, t, n);
          } else {
            visit(p.smith_form, [&](auto form) {
              using DT = std::remove_cvref_t<decltype(d)>;
              using FT = std::remove_cvref_t<decltype(form)>;
              if constexpr (kLambdaHasArgument<Wide<L>, DT::value, FT::value>) {
                lambda_argument_loop(d, form, lobe, in, t, n);
                if constexpr (kTableLanes<L>) {
                  if (lambda_table) {
                    table_smith_loop(m, *lambda_table, in, t, n);
                  } else {
                    lambda_ratio_of_argument_loop(d, form, t, n);
                    ratio_smith_loop(m, in, t, n);
                  }
                } else {
                  lambda_ratio_of_argument_loop(d, form, t, n);
                  ratio_smith_loop(m, in, t, n);
                }
              } else if constexpr (kLambdaIsRatio<Wide<L>, DT::value, FT::value>) {
                ratio_g_loop(d, m, form, lobe, in, t, n);
              } else {
                lambda_loop(d, form, lobe, in.ix, in.iy, in.iz, t.lambda_i, n);
                lambda_loop(d, form, lobe, in.ox, in.oy, in.oz, t.lambda_o, n);
                smith_loop(m, in, t, n);
              }
            });
          }
        });
      }
    });
  }
  const L* cosine = term(p.fresnel).cosine_option && p.schlick_cosine == SchlickCosine::n_dot_wo
                        ? in.oz
                        : t.cos_d;
  // float lanes: the conductor's range test (fresnel_conductor) leaves the loop where every
  // channel's eta and k are proven inside float's range; the test in the loop cost ~10%
  // (bench_eval, float, V-cavity + conductor: 17.6 us per 8192 pairs with it, 15.9 without).
  // One F for the three channels where their Fresnel parameters agree (bench_eval, float,
  // V-cavity + dielectric with one eta: 12.8-13.0 -> 8.8-9.1 us per 8192 pairs).
  const bool one_f = fresnel_same_in_every_channel(p);
  const auto combine = [&](auto f, auto fused_tag, auto range_tag) {
    constexpr bool kFused = decltype(fused_tag)::value;
    constexpr ConductorRange kRange = decltype(range_tag)::value;
    one_f ? fresnel_combine_loop<kFused, kRange, true>(f, p, table, in, cosine, t, out, n)
          : fresnel_combine_loop<kFused, kRange, false>(f, p, table, in, cosine, t, out, n);
  };
  using Checked = std::integral_constant<ConductorRange, ConductorRange::checked>;
  using Proven = std::integral_constant<ConductorRange, ConductorRange::proven>;
  visit(p.fresnel, [&](auto f) {
    const auto in_fused = [&](auto range_tag) {
      fused ? combine(f, std::true_type{}, range_tag) : combine(f, std::false_type{}, range_tag);
    };
    constexpr FresnelType F = std::remove_cvref_t<decltype(f)>::value;
    if constexpr (kHasRangeTest<F, L> && core::narrow_range<Wide<L>>) {
      f_params_in_float_range(f, fresnel_param<F, 0>(p), fresnel_param<F, 1>(p))
          ? in_fused(Proven{})
          : in_fused(Checked{});
    } else {
      in_fused(Checked{});
    }
  });
}

template <class L>
void eval_batch_lanes(const MaterialParams<L>& p, const detail::SegmentTable* table,
                      DirectionsSoA<L> wi, DirectionsSoA<L> wo, RgbSoA<L> f) {
  const std::size_t n = f.size(), lanes = Wide<L>::size();
  TileTerms<L> t;
  for (std::size_t base = 0; base < n; base += kTile) {
    const std::size_t m = std::min(kTile, n - base);
    In<L> in{wi.x.data() + base, wi.y.data() + base, wi.z.data() + base,
             wo.x.data() + base, wo.y.data() + base, wo.z.data() + base};
    Out<L> out{f.r.data() + base, f.g.data() + base, f.b.data() + base};
    if (m % lanes == 0) {
      tile(p, table, in, out, t, m);
      continue;
    }
    // the last, partial vector: through zero-padded copies (a zero direction is below the
    // horizon, so the padding evaluates to 0 without a division by zero)
    alignas(64) L pad_in[6][kTile] = {}, pad_out[3][kTile];
    const L* src[6] = {in.ix, in.iy, in.iz, in.ox, in.oy, in.oz};
    for (int c = 0; c < 6; ++c) std::copy(src[c], src[c] + m, pad_in[c]);
    const std::size_t padded = (m + lanes - 1) / lanes * lanes;
    tile(p, table, {pad_in[0], pad_in[1], pad_in[2], pad_in[3], pad_in[4], pad_in[5]},
         {pad_out[0], pad_out[1], pad_out[2]}, t, padded);
    std::copy(pad_out[0], pad_out[0] + m, out.r);
    std::copy(pad_out[1], pad_out[1] + m, out.g);
    std::copy(pad_out[2], pad_out[2] + m, out.b);
  }
}
}  // namespace

void eval_batch_float(const MaterialParams<float>& p, const detail::SegmentTable* table,
                      DirectionsSoA<float> wi, DirectionsSoA<float> wo, RgbSoA<float> f) {
  eval_batch_lanes(p, table, wi, wo, f);
}
void eval_batch_double(const MaterialParams<double>& p, DirectionsSoA<double> wi,
                       DirectionsSoA<double> wo, RgbSoA<double> f) {
  eval_batch_lanes(p, nullptr, wi, wo, f);
}
const char* target_name() {
  return hwy::TargetName(HWY_TARGET);
}
void rsqrt_float(const float* x, float* out, std::size_t n) {
  using P = Wide<float>;
  for (std::size_t j = 0; j + P::size() <= n; j += P::size())
    core::rsqrt(P::load(x + j)).store(out + j);
}

/// detail::fresnel_table_lanes: fresnel_table_loop itself, the loop the batch runs, tile by
/// tile into a TileTerms of its own (with one channel, the red channel's F copied to the others)
bool fresnel_table_float(const detail::SegmentTable& tab, const float* c, float* r, float* g,
                         float* b, std::size_t n) {
  if constexpr (kTableLanes<float>) {
    const auto t = std::make_unique<TileTerms<float>>();
    const bool one = tab.channels == 1;
    for (std::size_t j = 0; j < n; j += kTile) {
      const std::size_t m = std::min(kTile, n - j);
      if (one)
        fresnel_table_loop<true>(tab, c + j, *t, m);
      else
        fresnel_table_loop<false>(tab, c + j, *t, m);
      float* out[3] = {r + j, g + j, b + j};
      for (int ch = 0; ch < 3; ++ch) std::copy_n(t->f[one ? 0 : ch], m, out[ch]);
    }
    return true;
  } else {
    return false;
  }
}

bool lambda_table_float(const detail::SegmentTable& tab, const float* a, float* num, float* den,
                        std::size_t n) {
  if constexpr (kTableLanes<float>) {
    using H = Pack<float>;
    for (std::size_t j = 0; j + H::size() <= n; j += H::size()) {
      const LambdaRatio<H> r = table_lambda(tab, H::load(a + j));
      r.num.store(num + j);
      r.den.store(den + j);
    }
    return true;
  } else {
    return false;
  }
}

}  // namespace brdfkit::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace brdfkit {

HWY_EXPORT(eval_batch_float);
HWY_EXPORT(eval_batch_double);
HWY_EXPORT(target_name);
HWY_EXPORT(rsqrt_float);
HWY_EXPORT(fresnel_table_float);
HWY_EXPORT(lambda_table_float);

namespace {
/// The float batch takes an exact Fresnel term (dielectric, conductor) from a table of
/// polynomials (segment_table.hpp) where the batch has at least this many pairs: the table
/// (within 2^-21 of the double formula, else refused) costs ~44 us to build for a conductor's
/// three channels, ~14 for one dielectric channel (bench_eval --benchmark_filter=TableBuild),
/// once per material per thread (a cache of the last 4), and saves ~0.75 ns per pair on a
/// conductor (three channels), ~0.15 on a dielectric (one).
/// The choice depends on the call's length alone, never on what ran before, so one call gives
/// the same numbers every time.
constexpr std::size_t kFresnelTableMinPairs = 2048;

const detail::SegmentTable* fresnel_table_for(const MaterialParams<float>& p, std::size_t n) {
  if (n < kFresnelTableMinPairs || p.model == Model::lambert || !term(p.fresnel).table_backed)
    return nullptr;
  return detail::cached_fresnel_table(p, fresnel_same_in_every_channel(p));
}

template <class T>
void check_lengths(DirectionsSoA<T> wi, DirectionsSoA<T> wo, RgbSoA<T> f) {
  const std::size_t n = f.size();
  if (wi.size() != n || wo.size() != n || wi.y.size() != n || wi.z.size() != n ||
      wo.y.size() != n || wo.z.size() != n || f.g.size() != n || f.b.size() != n)
    throw std::invalid_argument("eval_batch: all arrays must have the same length");
}
}  // namespace

void eval_batch(const MaterialParams<float>& p, DirectionsSoA<float> wi, DirectionsSoA<float> wo,
                RgbSoA<float> f) {
  check_lengths(wi, wo, f);
  HWY_DYNAMIC_DISPATCH(eval_batch_float)(p, fresnel_table_for(p, f.size()), wi, wo, f);
}
void eval_batch(const MaterialParams<double>& p, DirectionsSoA<double> wi, DirectionsSoA<double> wo,
                RgbSoA<double> f) {
  check_lengths(wi, wo, f);
  HWY_DYNAMIC_DISPATCH(eval_batch_double)(p, wi, wo, f);
}

namespace {
// The first lobe into f, each further lobe into a scratch tile and added: f is the lobes' sum.
template <class T>
void eval_lobes(std::span<const MaterialParams<T>> lobes, DirectionsSoA<T> wi, DirectionsSoA<T> wo,
                RgbSoA<T> f) {
  check_lengths(wi, wo, f);
  if (lobes.empty()) throw std::invalid_argument("eval_batch: no lobes");
  eval_batch(lobes[0], wi, wo, f);
  if (lobes.size() == 1) return;
  constexpr std::size_t kTile = 4096;
  std::vector<T> r(kTile), g(kTile), b(kTile);
  for (std::size_t begin = 0; begin < wi.size(); begin += kTile) {
    const std::size_t n = std::min(kTile, wi.size() - begin);
    const DirectionsSoA<T> ti{wi.x.subspan(begin, n), wi.y.subspan(begin, n),
                              wi.z.subspan(begin, n)};
    const DirectionsSoA<T> to{wo.x.subspan(begin, n), wo.y.subspan(begin, n),
                              wo.z.subspan(begin, n)};
    for (std::size_t l = 1; l < lobes.size(); ++l) {
      eval_batch(lobes[l], ti, to,
                 RgbSoA<T>{std::span<T>(r.data(), n), std::span<T>(g.data(), n),
                           std::span<T>(b.data(), n)});
      for (std::size_t j = 0; j < n; ++j) {
        f.r[begin + j] += r[j];
        f.g[begin + j] += g[j];
        f.b[begin + j] += b[j];
      }
    }
  }
}
}  // namespace

void eval_batch(std::span<const MaterialParams<float>> lobes, DirectionsSoA<float> wi,
                DirectionsSoA<float> wo, RgbSoA<float> f) {
  eval_lobes(lobes, wi, wo, f);
}
void eval_batch(std::span<const MaterialParams<double>> lobes, DirectionsSoA<double> wi,
                DirectionsSoA<double> wo, RgbSoA<double> f) {
  eval_lobes(lobes, wi, wo, f);
}

std::vector<BatchTarget> batch_targets() {
  std::vector<BatchTarget> r;
  for (const std::int64_t t : hwy::SupportedAndGeneratedTargets())
    r.push_back({hwy::TargetName(t), t});
  return r;
}

void pin_batch_target(std::int64_t bits) {
  hwy::SetSupportedTargetsForTest(bits);
}

std::string batch_target_in_use() {
  return HWY_DYNAMIC_DISPATCH(target_name)();
}

void detail::rsqrt_lanes(std::span<const float> x, std::span<float> out) {
  if (x.size() != out.size() || x.size() % 64 != 0)
    throw std::invalid_argument("rsqrt_lanes: equal lengths, a multiple of 64");
  HWY_DYNAMIC_DISPATCH(rsqrt_float)(x.data(), out.data(), x.size());
}

detail::TableReport detail::fresnel_table_report(const MaterialParams<float>& p, int degree) {
  const SegmentTable t = build_fresnel_table(p, fresnel_same_in_every_channel(p), degree);
  return {t.worst_error, t.usable};
}

bool detail::fresnel_table_lanes(const MaterialParams<float>& p, std::span<const float> c,
                                 RgbSoA<float> out) {
  if (out.size() != c.size() || out.g.size() != c.size() || out.b.size() != c.size() ||
      c.size() % 64 != 0)
    throw std::invalid_argument("fresnel_table_lanes: equal lengths, a multiple of 64");
  const SegmentTable* t = cached_fresnel_table(p, fresnel_same_in_every_channel(p));
  return t && HWY_DYNAMIC_DISPATCH(fresnel_table_float)(*t, c.data(), out.r.data(), out.g.data(),
                                                        out.b.data(), c.size());
}

detail::TableReport detail::lambda_table_report(int degree) {
  const SegmentTable t = build_beckmann_lambda_table(degree);
  return {t.worst_error, t.usable};
}

bool detail::lambda_table_lanes(std::span<const float> a, std::span<float> num,
                                std::span<float> den) {
  if (num.size() != a.size() || den.size() != a.size() || a.size() % 64 != 0)
    throw std::invalid_argument("lambda_table_lanes: equal lengths, a multiple of 64");
  const SegmentTable& t = beckmann_lambda_table();
  return t.usable &&
         HWY_DYNAMIC_DISPATCH(lambda_table_float)(t, a.data(), num.data(), den.data(), a.size());
}

}  // namespace brdfkit
#endif  // HWY_ONCE
