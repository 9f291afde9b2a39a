// Compiled with -fno-math-errno -fno-trapping-math (see brdf/CMakeLists.txt): sqrt must not
// set errno and selects must be free to compute both sides, or nothing vectorises
// (performance.md §2). Two more things GCC 12 needs, found by -fopt-info-vec: no
// `#pragma omp simd` (with it fewer of these loops vectorised), and select masks that are one
// comparison, not the && of two (hence math::both_positive() in the terms).
#include "brdfkit/brdf/batch.hpp"

#include <algorithm>
#include <stdexcept>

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
BK_INLINE void tile_geometry(In<T> in, T* BK_R hx, T* BK_R hy, T* BK_R hz, T* BK_R cd, std::size_t n) {
  for (std::size_t j = 0; j < n; ++j) {
    const HalfVector<T> g = half_vector(Vec3<T>(in.ix[j], in.iy[j], in.iz[j]),
                                        Vec3<T>(in.ox[j], in.oy[j], in.oz[j]));
    hx[j] = g.h.x;
    hy[j] = g.h.y;
    hz[j] = g.h.z;
    cd[j] = g.cos_d;
  }
}

template <class T>
BK_INLINE void tile_d(const MaterialParams<T>& p, const T* BK_R hx, const T* BK_R hy,
                      const T* BK_R hz, T* BK_R d, std::size_t n) {
  if (p.distribution == Distribution::beckmann) {
    const T ax = p.alpha_x, ay = p.alpha_y;
    for (std::size_t j = 0; j < n; ++j) d[j] = beckmann_d(Vec3<T>(hx[j], hy[j], hz[j]), ax, ay);
  } else {
    const T a = p.alpha_x, k = p.gaussian_k;
    for (std::size_t j = 0; j < n; ++j) d[j] = gaussian_d(Vec3<T>(hx[j], hy[j], hz[j]), a, k);
  }
}

template <class T, Masking M, SmithForm S>
BK_INLINE void tile_g_loop(const MaterialParams<T>& p, In<T> in, const T* BK_R hx,
                           const T* BK_R hy, const T* BK_R hz, T* BK_R g, std::size_t n) {
  const T ax = p.alpha_x, ay = p.alpha_y;
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3<T> wi(in.ix[j], in.iy[j], in.iz[j]), wo(in.ox[j], in.oy[j], in.oz[j]);
    const Vec3<T> h(hx[j], hy[j], hz[j]);
    if constexpr (M == Masking::v_cavity)
      g[j] = v_cavity_g(wi, wo, h);
    else if constexpr (M == Masking::smith_separable)
      g[j] = smith_g_separable(wi, wo, h, ax, ay, S);
    else
      g[j] = smith_g_correlated(wi, wo, h, ax, ay, S);
  }
}

template <class T>
BK_INLINE void tile_g(const MaterialParams<T>& p, In<T> in, const Tile<T>& t, T* BK_R g, std::size_t n) {
  const bool exact = p.smith_form == SmithForm::exact;
  switch (p.masking) {
    case Masking::v_cavity:
      return tile_g_loop<T, Masking::v_cavity, SmithForm::exact>(p, in, t.hx, t.hy, t.hz, g, n);
    case Masking::smith_separable:
      return exact ? tile_g_loop<T, Masking::smith_separable, SmithForm::exact>(p, in, t.hx, t.hy, t.hz, g, n)
                   : tile_g_loop<T, Masking::smith_separable, SmithForm::rational>(p, in, t.hx, t.hy, t.hz, g, n);
    case Masking::smith_correlated:
      return exact ? tile_g_loop<T, Masking::smith_correlated, SmithForm::exact>(p, in, t.hx, t.hy, t.hz, g, n)
                   : tile_g_loop<T, Masking::smith_correlated, SmithForm::rational>(p, in, t.hx, t.hy, t.hz, g, n);
  }
}

template <class T>
BK_INLINE void tile_f_channel(const MaterialParams<T>& p, const T* BK_R cosine, T* BK_R out, int c,
                              std::size_t n) {
  switch (p.fresnel) {
    case FresnelType::dielectric: {
      const T eta = p.eta[c];
      for (std::size_t j = 0; j < n; ++j) out[j] = fresnel_dielectric(cosine[j], eta);
      return;
    }
    case FresnelType::conductor: {
      const T eta = p.eta[c], k = p.k[c];
      for (std::size_t j = 0; j < n; ++j) out[j] = fresnel_conductor(cosine[j], eta, k);
      return;
    }
    case FresnelType::schlick: {
      const T f0 = p.f0[c];
      for (std::size_t j = 0; j < n; ++j) out[j] = fresnel_schlick(cosine[j], f0);
      return;
    }
    case FresnelType::none:
      for (std::size_t j = 0; j < n; ++j) out[j] = T(1);
      return;
  }
}

template <class T>
BK_INLINE void combine(const MaterialParams<T>& p, In<T> in, const Tile<T>& t, T* BK_R r, T* BK_R g,
                       T* BK_R b, std::size_t n) {
  const T inv_pi = T(math::kInvPi);
  const T inv_denom = p.denominator == Denominator::four ? T(0.25) : inv_pi;
  const T kdr = p.kd.x * inv_pi, kdg = p.kd.y * inv_pi, kdb = p.kd.z * inv_pi;
  const T ksr = p.ks.x * inv_denom, ksg = p.ks.y * inv_denom, ksb = p.ks.z * inv_denom;
  for (std::size_t j = 0; j < n; ++j) {
    const bool valid = math::both_positive(in.iz[j], in.oz[j]);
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
  const T inv_pi = T(math::kInvPi);
  const T kdr = p.kd.x * inv_pi, kdg = p.kd.y * inv_pi, kdb = p.kd.z * inv_pi;
  for (std::size_t j = 0; j < n; ++j) {
    const bool valid = math::both_positive(in.iz[j], in.oz[j]);
    r[j] = valid ? kdr : T(0);
    g[j] = valid ? kdg : T(0);
    b[j] = valid ? kdb : T(0);
  }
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
    tile_geometry(in, t.hx, t.hy, t.hz, t.cd, m);
    tile_d(p, t.hx, t.hy, t.hz, t.d, m);
    tile_g(p, in, t, t.g, m);
    const T* cosine =
        p.fresnel == FresnelType::schlick && p.schlick_cosine == SchlickCosine::n_dot_wo ? in.oz : t.cd;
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
