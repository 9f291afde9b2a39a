// Compiled with -fno-math-errno -fno-trapping-math (see brdf/CMakeLists.txt): sqrt must not
// set errno and selects must be free to compute both sides, or nothing vectorises
// (performance.md §2). Two more things GCC 12 needs, found by -fopt-info-vec: no
// `#pragma omp simd` (with it fewer of these loops vectorised), and select masks that are one
// comparison, not the && of two (hence core::both_positive() in the terms).
#include "brdfkit/brdf/batch.hpp"

#include <algorithm>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#endif

namespace brdfkit {
namespace {

constexpr std::size_t kTile = 256;

#define BK_INLINE inline __attribute__((always_inline))
#define BK_R __restrict

// The inputs of one tile (the caller's arrays) and its intermediates.
template <class T>
struct In {
  const T *BK_R ix, *BK_R iy, *BK_R iz, *BK_R ox, *BK_R oy, *BK_R oz;
};
template <class T>
struct Tile {
  alignas(64) T hx[kTile], hy[kTile], hz[kTile], cd[kTile];
  alignas(64) T d[kTile], g[kTile];
  alignas(64) T f[3][kTile];
};

template <class T>
BK_INLINE void tile_geometry(In<T> in, T* BK_R hx, T* BK_R hy, T* BK_R hz, T* BK_R cd,
                             std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    const HalfVector<T> g =
        half_vector(Vec3<T>(in.ix[j], in.iy[j], in.iz[j]), Vec3<T>(in.ox[j], in.oy[j], in.oz[j]));
    hx[j] = g.h.x;
    hy[j] = g.h.y;
    hz[j] = g.h.z;
    cd[j] = g.cos_d;
  }
}

// Each term's loop is the table entry's own body (cook_torrance.hpp), chosen once per tile by
// visit() (model.hpp), so inside the loop every choice is a compile-time tag and the body's
// parameters (a Lobe, or eta, k, f0) are loop-invariant values. The loops are functions of their
// own, with __restrict arrays: in the body of visit()'s lambda, captured pointers lose
// __restrict.
template <class T, class DTag>
BK_INLINE void tile_d_loop(DTag dist, const Lobe<T> l, const T* BK_R hx, const T* BK_R hy,
                           const T* BK_R hz, T* BK_R d, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) d[j] = d_term(dist, l, Vec3<T>(hx[j], hy[j], hz[j]));
}
template <class T>
BK_INLINE void tile_d(const MaterialParams<T>& p, const T* BK_R hx, const T* BK_R hy,
                      const T* BK_R hz, T* BK_R d, std::size_t n) {
  visit(p.distribution,
        [&](auto dist) BRDFKIT_INLINE_LAMBDA { tile_d_loop(dist, lobe_of(p), hx, hy, hz, d, n); });
}

template <class T, class MTag, class DTag, class STag>
BK_INLINE void tile_g_loop(MTag m, DTag dist, STag form, const Lobe<T> l, In<T> in,
                           const T* BK_R hx, const T* BK_R hy, const T* BK_R hz, T* BK_R g,
                           std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3<T> wi(in.ix[j], in.iy[j], in.iz[j]), wo(in.ox[j], in.oy[j], in.oz[j]);
    g[j] = g_term(m, dist, form, l, wi, wo, Vec3<T>(hx[j], hy[j], hz[j]));
  }
}
template <class T>
BK_INLINE void tile_g(const MaterialParams<T>& p, In<T> in, const Tile<T>& t, T* BK_R g,
                      std::size_t n) {
  visit_masking(p, [&](auto m, auto dist, auto form) BRDFKIT_INLINE_LAMBDA {
    tile_g_loop(m, dist, form, lobe_of(p), in, t.hx, t.hy, t.hz, g, n);
  });
}

// channel c of the Fresnel term, at the cosine the material's entry reads (cosine[j])
template <class T, class FTag>
BK_INLINE void tile_f_loop(FTag f, T eta, T k, T f0, const T* BK_R cosine, T* BK_R out,
                           std::size_t n) {
  for (std::size_t j = 0; j < n; ++j)
    out[j] = f_term(f, eta, k, f0, SchlickCosine::h_dot_wi, cosine[j], cosine[j]);
}
template <class T>
BK_INLINE void tile_f_channel(const MaterialParams<T>& p, const T* BK_R cosine, T* BK_R out, int c,
                              std::size_t n) {
  visit(p.fresnel, [&](auto f) BRDFKIT_INLINE_LAMBDA {
    tile_f_loop(f, p.eta[c], p.k[c], p.f0[c], cosine, out, n);
  });
}

template <class T>
BK_INLINE void combine(const MaterialParams<T>& p, In<T> in, const Tile<T>& t, T* BK_R r, T* BK_R g,
                       T* BK_R b, std::size_t n) {
  const T inv_pi = T(core::kInvPi);
  const T inv_denom = inverse_denominator_constant<T>(p.denominator);
  const T kdr = p.kd.x * inv_pi, kdg = p.kd.y * inv_pi, kdb = p.kd.z * inv_pi;
  const T ksr = p.ks.x * inv_denom, ksg = p.ks.y * inv_denom, ksb = p.ks.z * inv_denom;
  for (std::size_t j = 0; j < n; ++j) {
    const bool valid = core::both_positive(in.iz[j], in.oz[j]);
    const T s = t.d[j] * t.g[j] / (valid ? in.iz[j] * in.oz[j] : T(1));
    const T diff = valid ? T(1) : T(0);
    const T spec = valid ? s : T(0);
    r[j] = kdr * diff + ksr * t.f[0][j] * spec;
    g[j] = kdg * diff + ksg * t.f[1][j] * spec;
    b[j] = kdb * diff + ksb * t.f[2][j] * spec;
  }
}

template <class T>
BK_INLINE void lambert_only(const MaterialParams<T>& p, In<T> in, T* BK_R r, T* BK_R g, T* BK_R b,
                            std::size_t n) {
  const T inv_pi = T(core::kInvPi);
  const T kdr = p.kd.x * inv_pi, kdg = p.kd.y * inv_pi, kdb = p.kd.z * inv_pi;
  for (std::size_t j = 0; j < n; ++j) {
    const bool valid = core::both_positive(in.iz[j], in.oz[j]);
    r[j] = valid ? kdr : T(0);
    g[j] = valid ? kdg : T(0);
    b[j] = valid ? kdb : T(0);
  }
}

// Beckmann D with the V-cavity G, the research baseline and the commonest fitted model, in one
// pass: beckmann_v_cavity() (cook_torrance.hpp, the scalar path's own function) takes D, G and
// the cosine denominator from s = wi + wo with two divisions instead of four.
template <class T, FresnelType F, bool NDotWo>
BK_INLINE void beckmann_vcavity(const MaterialParams<T>& p, In<T> in, T* BK_R r, T* BK_R g,
                                T* BK_R b, std::size_t n) {
  const T inv_pi = T(core::kInvPi);
  const T inv_denom = inverse_denominator_constant<T>(p.denominator);
  const T kdr = p.kd.x * inv_pi, kdg = p.kd.y * inv_pi, kdb = p.kd.z * inv_pi;
  const T ksr = p.ks.x * inv_denom, ksg = p.ks.y * inv_denom, ksb = p.ks.z * inv_denom;
  const T iax = T(1) / p.alpha_x, iay = T(1) / p.alpha_y;
  const T e0 = p.eta.x, e1 = p.eta.y, e2 = p.eta.z, k0 = p.k.x, k1 = p.k.y, k2 = p.k.z;
  const T f00 = p.f0.x, f01 = p.f0.y, f02 = p.f0.z;
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3<T> wi(in.ix[j], in.iy[j], in.iz[j]), wo(in.ox[j], in.oy[j], in.oz[j]);
    const BeckmannVCavity<T> bv = beckmann_v_cavity(wi, wo, iax, iay);
    const T spec = bv.d * bv.g * bv.inv_cos;
    const T c = NDotWo ? wo.z : bv.cos_d;
    constexpr SchlickCosine at_c = SchlickCosine::h_dot_wi;  // c is already the right cosine
    const T fr = f_term(Tag<F>{}, e0, k0, f00, at_c, c, c),
            fg = f_term(Tag<F>{}, e1, k1, f01, at_c, c, c),
            fb = f_term(Tag<F>{}, e2, k2, f02, at_c, c, c);
    const T diff = bv.valid ? T(1) : T(0);
    r[j] = kdr * diff + ksr * fr * spec;
    g[j] = kdg * diff + ksg * fg * spec;
    b[j] = kdb * diff + ksb * fb * spec;
  }
}

#if defined(__x86_64__) && defined(__GNUC__)
// The same kernel for Schlick at h.wi, by hand in AVX-512: the two divisions and the square
// root become rcp14 / rsqrt14 with one Newton step each (relative error ~ 4e-9, below float's
// half ulp 6e-8), which GCC emits only under -ffast-math. Every other operation is
// beckmann_v_cavity()'s (cook_torrance.hpp), in the same order, with exp_nonpositive's reduction
// and polynomial (scalar.hpp) and one_minus_pow5's clamp. Held to the double scalar path by the
// same tests.
// GCC 12 reports its own intrinsics' _mm512_undefined_ps() placeholders as maybe-uninitialized
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#define BK_AVX512 __attribute__((target("avx512f"), always_inline)) inline
BK_AVX512 __m512 rcp_nr(__m512 x) {
  const __m512 r = _mm512_rcp14_ps(x);
  return _mm512_fmadd_ps(r, _mm512_fnmadd_ps(x, r, _mm512_set1_ps(1.0f)), r);  // r + r (1 - x r)
}
BK_AVX512 __m512 sqrt_nr(__m512 x) {  // x > 0
  const __m512 y = _mm512_rsqrt14_ps(x);
  const __m512 xy = _mm512_mul_ps(x, y);  // ~ sqrt(x); one Newton step on 1/sqrt: y (3 - x y^2) / 2
  return _mm512_mul_ps(_mm512_mul_ps(xy, _mm512_set1_ps(0.5f)),
                       _mm512_fnmadd_ps(xy, y, _mm512_set1_ps(3.0f)));
}
BK_AVX512 __m512 exp_nonpositive_avx512(__m512 x) {  // core::exp_nonpositive(float), x >= kLo here
  using namespace core::float_exp;
  const __m512 nf = _mm512_sub_ps(
      _mm512_fmadd_ps(x, _mm512_set1_ps(kLog2e), _mm512_set1_ps(kRound)), _mm512_set1_ps(kRound));
  const __m512 r =
      _mm512_fnmadd_ps(nf, _mm512_set1_ps(kLn2Lo), _mm512_fnmadd_ps(nf, _mm512_set1_ps(kLn2Hi), x));
  __m512 p = _mm512_set1_ps(kTaylor[0]);
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(kTaylor[1]));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(kTaylor[2]));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(kTaylor[3]));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(kTaylor[4]));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(kTaylor[5]));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(kTaylor[6]));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(kTaylor[7]));
  const __m512i e =
      _mm512_slli_epi32(_mm512_add_epi32(_mm512_cvttps_epi32(nf), _mm512_set1_epi32(127)), 23);
  return _mm512_mul_ps(p, _mm512_castsi512_ps(e));
}

__attribute__((target("avx512f"))) void beckmann_vcavity_schlick_avx512(
    const MaterialParams<float>& p, In<float> in, float* r, float* g, float* b, std::size_t n) {
  const float inv_pi = static_cast<float>(core::kInvPi);
  const float inv_denom = inverse_denominator_constant<float>(p.denominator);
  const __m512 kdr = _mm512_set1_ps(p.kd.x * inv_pi), kdg = _mm512_set1_ps(p.kd.y * inv_pi),
               kdb = _mm512_set1_ps(p.kd.z * inv_pi);
  const __m512 ksr = _mm512_set1_ps(p.ks.x * inv_denom), ksg = _mm512_set1_ps(p.ks.y * inv_denom),
               ksb = _mm512_set1_ps(p.ks.z * inv_denom);
  const float iaxs = 1.0f / p.alpha_x, iays = 1.0f / p.alpha_y;
  const __m512 iax = _mm512_set1_ps(iaxs), iay = _mm512_set1_ps(iays);
  const __m512 dnorm = _mm512_set1_ps(static_cast<float>(core::kInvPi) * iaxs * iays);
  const __m512 f0r = _mm512_set1_ps(p.f0.x), f0g = _mm512_set1_ps(p.f0.y),
               f0b = _mm512_set1_ps(p.f0.z);
  const __m512 one = _mm512_set1_ps(1.0f), zero = _mm512_setzero_ps(),
               cut = _mm512_set1_ps(float(kBeckmannMaxExponent));
  const __m512 tiny = _mm512_set1_ps(std::numeric_limits<float>::min());
  for (std::size_t j = 0; j < n; j += 16) {
    const __mmask16 lanes = n - j >= 16 ? __mmask16(0xFFFF) : __mmask16((1u << (n - j)) - 1);
    const __m512 ix = _mm512_maskz_loadu_ps(lanes, in.ix + j),
                 iy = _mm512_maskz_loadu_ps(lanes, in.iy + j);
    const __m512 iz = _mm512_maskz_loadu_ps(lanes, in.iz + j),
                 ox = _mm512_maskz_loadu_ps(lanes, in.ox + j);
    const __m512 oy = _mm512_maskz_loadu_ps(lanes, in.oy + j),
                 oz = _mm512_maskz_loadu_ps(lanes, in.oz + j);
    const __m512 cmin = _mm512_min_ps(iz, oz);
    const __mmask16 valid = _mm512_cmp_ps_mask(cmin, zero, _CMP_GT_OQ);
    const __m512 sx = _mm512_add_ps(ix, ox), sy = _mm512_add_ps(iy, oy), sz = _mm512_add_ps(iz, oz);
    const __m512 sz2 = _mm512_mul_ps(sz, sz);
    const __m512 len2 = _mm512_fmadd_ps(sx, sx, _mm512_fmadd_ps(sy, sy, sz2));
    const __m512 u = rcp_nr(_mm512_mask_mov_ps(one, valid, _mm512_mul_ps(sz2, len2)));
    const __m512 w =
        rcp_nr(_mm512_mask_mov_ps(one, valid, _mm512_max_ps(_mm512_mul_ps(iz, oz), tiny)));
    const __m512 len = sqrt_nr(_mm512_mask_mov_ps(one, valid, len2));
    const __m512 inv_sz2 = _mm512_mul_ps(u, len2);
    const __m512 ax = _mm512_mul_ps(sx, iax), ay = _mm512_mul_ps(sy, iay);
    const __m512 t2 = _mm512_fmadd_ps(ax, ax, _mm512_mul_ps(ay, ay));
    const __m512 e = _mm512_mask_mov_ps(_mm512_add_ps(cut, cut), valid, _mm512_mul_ps(t2, inv_sz2));
    const __mmask16 keep = _mm512_cmp_ps_mask(e, cut, _CMP_LT_OQ);  // false for NaN
    const __m512 q = _mm512_mul_ps(len2, inv_sz2);
    const __m512 d = _mm512_mul_ps(
        _mm512_mul_ps(exp_nonpositive_avx512(_mm512_maskz_sub_ps(keep, zero, e)), dnorm),
        _mm512_mul_ps(q, q));
    const __m512 gm = _mm512_min_ps(
        one, _mm512_mul_ps(_mm512_mul_ps(_mm512_set1_ps(4.0f), _mm512_mul_ps(sz, cmin)),
                           _mm512_mul_ps(u, sz2)));
    const __m512 spec = _mm512_maskz_mul_ps(keep, _mm512_mul_ps(d, gm), w);
    const __m512 c = _mm512_mul_ps(_mm512_set1_ps(0.5f), len);
    const __m512 m = _mm512_min_ps(_mm512_max_ps(_mm512_sub_ps(one, c), zero), one);
    const __m512 m2 = _mm512_mul_ps(m, m);
    const __m512 m5 = _mm512_mul_ps(_mm512_mul_ps(m2, m2), m);
    const __m512 fr = _mm512_fmadd_ps(_mm512_sub_ps(one, f0r), m5, f0r);
    const __m512 fg = _mm512_fmadd_ps(_mm512_sub_ps(one, f0g), m5, f0g);
    const __m512 fb = _mm512_fmadd_ps(_mm512_sub_ps(one, f0b), m5, f0b);
    const __m512 diff = _mm512_mask_mov_ps(zero, valid, one);
    _mm512_mask_storeu_ps(r + j, lanes,
                          _mm512_fmadd_ps(_mm512_mul_ps(ksr, fr), spec, _mm512_mul_ps(kdr, diff)));
    _mm512_mask_storeu_ps(g + j, lanes,
                          _mm512_fmadd_ps(_mm512_mul_ps(ksg, fg), spec, _mm512_mul_ps(kdg, diff)));
    _mm512_mask_storeu_ps(b + j, lanes,
                          _mm512_fmadd_ps(_mm512_mul_ps(ksb, fb), spec, _mm512_mul_ps(kdb, diff)));
  }
}

#undef BK_AVX512
#pragma GCC diagnostic pop

// BRDFKIT_NO_AVX512 (any value) switches the hand-written kernel off (tests use it to run
// the portable kernels on AVX-512 machines too)
bool cpu_has_avx512f() {
  static const bool has = __builtin_cpu_supports("avx512f") && !std::getenv("BRDFKIT_NO_AVX512");
  return has;
}
#endif

// true when the Beckmann + V-cavity kernel handled the tile
template <class T>
BK_INLINE bool beckmann_vcavity_tile(const MaterialParams<T>& p, In<T> in, T* r, T* g, T* b,
                                     std::size_t n) {
  // float only: in double, std::exp (exp_nonpositive(double)) is a call, the fused loop does not
  // vectorise, and the per-term loops are faster
  if (!std::is_same_v<T, float> || p.distribution != Distribution::beckmann ||
      p.masking != Masking::v_cavity)
    return false;
#if defined(__x86_64__) && defined(__GNUC__)
  if constexpr (std::is_same_v<T, float>) {
    if (p.fresnel == FresnelType::schlick && p.schlick_cosine == SchlickCosine::h_dot_wi &&
        cpu_has_avx512f()) {
      beckmann_vcavity_schlick_avx512(p, in, r, g, b, n);
      return true;
    }
  }
#endif
  const bool n_dot_wo =
      p.fresnel == FresnelType::schlick && p.schlick_cosine == SchlickCosine::n_dot_wo;
  visit(p.fresnel, [&](auto f) BRDFKIT_INLINE_LAMBDA {
    if (n_dot_wo)
      beckmann_vcavity<T, decltype(f)::value, true>(p, in, r, g, b, n);
    else
      beckmann_vcavity<T, decltype(f)::value, false>(p, in, r, g, b, n);
  });
  return true;
}

template <class T>
BK_INLINE void eval_batch_impl(const MaterialParams<T>& p, DirectionsSoA<T> wi, DirectionsSoA<T> wo,
                               RgbSoA<T> f) {
  const std::size_t n = f.size();
  if (wi.size() != n || wo.size() != n || wi.y.size() != n || wi.z.size() != n ||
      wo.y.size() != n || wo.z.size() != n || f.g.size() != n || f.b.size() != n)
    throw std::invalid_argument("eval_batch: all arrays must have the same length");
  Tile<T> t;
  for (std::size_t base = 0; base < n; base += kTile) {
    const std::size_t m = std::min(kTile, n - base);
    const In<T> in{wi.x.data() + base, wi.y.data() + base, wi.z.data() + base,
                   wo.x.data() + base, wo.y.data() + base, wo.z.data() + base};
    T* r = f.r.data() + base;
    T* g = f.g.data() + base;
    T* b = f.b.data() + base;
    if (p.model == Model::lambert) {
      lambert_only(p, in, r, g, b, m);
      continue;
    }
    if (beckmann_vcavity_tile(p, in, r, g, b, m)) continue;
    tile_geometry(in, t.hx, t.hy, t.hz, t.cd, m);
    tile_d(p, t.hx, t.hy, t.hz, t.d, m);
    tile_g(p, in, t, t.g, m);
    const T* cosine =
        p.fresnel == FresnelType::schlick && p.schlick_cosine == SchlickCosine::n_dot_wo ? in.oz
                                                                                         : t.cd;
    for (int c = 0; c < 3; ++c) tile_f_channel(p, cosine, t.f[c], c, m);
    combine(p, in, t, r, g, b, m);
  }
}

}  // namespace

#if defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void eval_batch(const MaterialParams<float>& p, DirectionsSoA<float> wi, DirectionsSoA<float> wo,
                RgbSoA<float> f) {
  eval_batch_impl(p, wi, wo, f);
}

#if defined(__x86_64__)
__attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
void eval_batch(const MaterialParams<double>& p, DirectionsSoA<double> wi,
                DirectionsSoA<double> wo, RgbSoA<double> f) {
  eval_batch_impl(p, wi, wo, f);
}

}  // namespace brdfkit
