// The fitter's specular shapes and their Jacobians on SIMD lanes: the term bodies of
// cook_torrance.hpp composed as specular_shapes_at() (residual.hpp) composes them for the
// scalar blocks, instantiated with T = Dual<N> (dual-inl.h: a Jet whose value and derivatives
// are Highway vectors of doubles), or with T = Pack<double> without derivatives. No term is
// written here.
//
// Compiled for AVX2 (4 double lanes) and AVX-512 (Highway's AVX3: 8), the best one the CPU has
// chosen at run time; a CPU without AVX2 runs the scalar Jets (shapes_lanes_enabled() is false
// there). Both are tested on an AVX-512 machine: ctest's quick.fit_lanes_on_avx2 runs the lanes'
// tests again with AVX-512 switched off.
#include "shape_lanes.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#ifndef HWY_DISABLED_TARGETS
#define HWY_DISABLED_TARGETS (HWY_SSSE3 | HWY_SSE4 | HWY_AVX3_DL)
#endif
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shape_lanes.cpp"
#include <hwy/foreach_target.h>  // re-includes this file once per target
#include <hwy/highway.h>

#include "dual-inl.h"

// the targets that compute the shapes: AVX2 (4 double lanes) and AVX-512 (8)
#ifndef BK_FIT_LANES
#define BK_FIT_LANES (HWY_TARGET == HWY_AVX2 || HWY_TARGET == HWY_AVX3)
#endif

HWY_BEFORE_NAMESPACE();
namespace brdfkit::HWY_NAMESPACE {
namespace {

using fit::Prepared;
using fit::detail::kShapeTile;

#if BK_FIT_LANES

/// A tile's geometry, one plane per quantity, padded with invalid samples to whole vectors.
struct Geometry {
  alignas(64) double ix[kShapeTile], iy[kShapeTile], iz[kShapeTile];
  alignas(64) double ox[kShapeTile], oy[kShapeTile], oz[kShapeTile];
  alignas(64) double hx[kShapeTile], hy[kShapeTile], hz[kShapeTile];
  alignas(64) double denom[kShapeTile];  ///< c cos_i cos_o; 1 where invalid
  alignas(64) double cos_d[kShapeTile], cos_o[kShapeTile];
  alignas(64) double valid[kShapeTile];  ///< 1 or 0
};

// One loop per term, each the table entry's body on T = Dual<N> (or Pack<double> without
// derivatives), then their product, as specular_shapes_at() composes them: dg = D G / denom,
// S_c = dg F_c. Not one loop over specular_shapes_at(): its runtime visit() of the entries
// inside a __attribute__((flatten)) kernel left the term bodies out of line (GCC: "SSA form
// does not match"), compiled for the baseline target with AVX2 vectors, which crashed. Split
// as in brdf/src/batch.cpp, the number of kernels is the sum of the entries, not their product.

/// A T in planes: the value at plane 0, derivative k at plane k + 1 (stride kShapeTile).
template <class T>
inline constexpr int kPlanes = 1;
template <int N>
inline constexpr int kPlanes<Dual<N>> = N + 1;

template <class T>
inline T load(const double* planes, std::size_t j) {
  if constexpr (std::is_same_v<T, Pack<double>>) {
    return Pack<double>::load(planes + j);
  } else {
    T r;
    r.a = Pack<double>::load(planes + j);
    for (int k = 0; k < kPlanes<T> - 1; ++k)
      r.v[k] = Pack<double>::load(planes + (k + 1) * kShapeTile + j);
    return r;
  }
}
template <class T>
inline void store(const T& x, double* planes, std::size_t j) {
  if constexpr (std::is_same_v<T, Pack<double>>) {
    x.store(planes + j);
  } else {
    x.a.store(planes + j);
    for (int k = 0; k < kPlanes<T> - 1; ++k) x.v[k].store(planes + (k + 1) * kShapeTile + j);
  }
}
/// geometry (no derivatives) as a T
template <class T>
inline T lift(const double* plane, std::size_t j) {
  if constexpr (std::is_same_v<T, Pack<double>>)
    return Pack<double>::load(plane + j);
  else
    return T(Pack<double>::load(plane + j));
}
template <class T>
inline Vec3<T> lift3(const double* x, const double* y, const double* z, std::size_t j) {
  return {lift<T>(x, j), lift<T>(y, j), lift<T>(z, j)};
}

#define BK_KERNEL __attribute__((flatten)) inline

// A tile's directions into planes, and their half vectors and cosines from them on lanes, by
// half_vector() as specular_shapes() computes them. Flattened, or every Pack operation of
// half_vector() is a call (0.05 s of a gold fit); without contraction, so that the squared length
// rounds as the scalar code's (baseline x86-64: no FMA) does, bit for bit: contracted into FMAs it
// moved cos_d by an ulp, which dF/deta near a critical angle magnified to 6.5e-13 relative
// (SimdShapes.AgreeWithTheScalarJetsOnEveryTableEntry's bound is 512 ulps, 1.1e-13).
#pragma GCC push_options
#pragma GCC optimize("fp-contract=off")
BK_KERNEL void gather(Denominator d, const Prepared* s, std::size_t count, std::size_t padded,
                      Geometry& g) {
  using P = Pack<double>;
  for (std::size_t j = 0; j < padded; ++j) {
    if (j < count) {
      const Prepared& p = s[j];
      g.ix[j] = p.wi.x, g.iy[j] = p.wi.y, g.iz[j] = p.wi.z;
      g.ox[j] = p.wo.x, g.oy[j] = p.wo.y, g.oz[j] = p.wo.z;
    } else {  // padding: an invalid pair
      g.ix[j] = g.iy[j] = g.ox[j] = g.oy[j] = 0;
      g.iz[j] = g.oz[j] = -1;
    }
  }
  // the half vector and cosines as specular_shapes() computes them (half_vector()), on lanes
  const P c(denominator_constant<double>(d)), zero(0.0), one(1.0);
  for (std::size_t j = 0; j < padded; j += P::size()) {
    const Vec3<P> wi = lift3<P>(g.ix, g.iy, g.iz, j), wo = lift3<P>(g.ox, g.oy, g.oz, j);
    const HalfVector<P> h = half_vector(wi, wo);
    // what specular_shapes() sees of an invalid pair never reaches the output: a benign
    // geometry there (both directions at the normal)
    const auto ok = h.valid;
    P::select(ok, wi.x, zero).store(g.ix + j), P::select(ok, wi.y, zero).store(g.iy + j);
    P::select(ok, wi.z, one).store(g.iz + j);
    P::select(ok, wo.x, zero).store(g.ox + j), P::select(ok, wo.y, zero).store(g.oy + j);
    P::select(ok, wo.z, one).store(g.oz + j);
    h.h.x.store(g.hx + j), h.h.y.store(g.hy + j), h.h.z.store(g.hz + j);
    P::select(ok, c * h.cos_i * h.cos_o, one).store(g.denom + j);  // as specular_shapes() rounds it
    P::select(ok, h.cos_d, one).store(g.cos_d + j);
    P::select(ok, h.cos_o, one).store(g.cos_o + j);
    P::select(ok, one, zero).store(g.valid + j);
  }
}
#pragma GCC pop_options

template <class T, class DTag>
BK_KERNEL void d_loop(DTag dist, const Lobe<T>& l, const Geometry& g, std::size_t n, double* d) {
  for (std::size_t j = 0; j < n; j += Pack<double>::size())
    store(d_term(dist, l, lift3<T>(g.hx, g.hy, g.hz, j)), d, j);
}

template <class T, class MTag, class DTag, class STag>
BK_KERNEL void g_loop(MTag m, DTag dist, STag form, const Lobe<T>& l, const Geometry& g,
                      std::size_t n, double* out) {
  for (std::size_t j = 0; j < n; j += Pack<double>::size())
    store(g_term(m, dist, form, l, lift3<T>(g.ix, g.iy, g.iz, j), lift3<T>(g.ox, g.oy, g.oz, j),
                 lift3<T>(g.hx, g.hy, g.hz, j)),
          out, j);
}

template <class T, class FTag>
BK_KERNEL void f_loop(FTag f, const T& a, const T& b, SchlickCosine cosine, const Geometry& g,
                      std::size_t n, double* out) {
  for (std::size_t j = 0; j < n; j += Pack<double>::size())
    store(f_term(f, a, b, cosine, lift<T>(g.cos_d, j), lift<T>(g.cos_o, j)), out, j);
}

/// S_c = (D G / denom) F_c where the pair is valid, else 0
template <class T>
BK_KERNEL void product_loop(const Geometry& g, std::size_t n, const double* d, const double* gm,
                            const double* const f[3], double* shape, double* ds) {
  using P = Pack<double>;
  constexpr int N = kPlanes<T> - 1;
  for (std::size_t j = 0; j < n; j += P::size()) {
    const T dg = load<T>(d, j) * load<T>(gm, j) / lift<T>(g.denom, j);
    const auto valid = P::load(g.valid + j) > P(0.0);
    for (int c = 0; c < 3; ++c) {
      const T r = core::select(valid, dg * load<T>(f[c], j), T(0.0));
      if constexpr (N == 0) {
        store(r, shape + c * kShapeTile, j);
      } else {
        r.a.store(shape + c * kShapeTile + j);
        for (int k = 0; k < N; ++k) r.v[k].store(ds + (c * N + k) * kShapeTile + j);
      }
    }
  }
}

/// What the term loops read of a lobe, as T: no MaterialParams<T> (or Vec3<T>) is built outside
/// the flattened loops. Its glm members' constructors, taking a Pack by value out of line in
/// the baseline target, crashed GCC 12 in the -O2 sanitizer build (internal compiler error in
/// convert_move); in the loops everything is inlined.
template <class T>
struct TermParams {
  Lobe<T> lobe;
  T fresnel[2][3];  ///< the Fresnel entry's parameters 0 and 1 (f_term's a, b), per channel
};
template <class T, class S>
TermParams<T> term_params(const MaterialParams<S>& p) {
  TermParams<T> q;
  q.lobe.alpha_x = T(p.alpha_x), q.lobe.alpha_y = T(p.alpha_y);
  q.lobe.gaussian_k = T(p.gaussian_k);
  for (int i = 0; i < 2; ++i) {
    const ParamSpec* spec = term(p.fresnel).params[static_cast<std::size_t>(i)];
    const Rgb<S>& v = spec ? *p.colour(spec->json) : p.f0;  // f_term ignores an unused one
    const S* c3[3] = {&v.x, &v.y, &v.z};
    for (int c = 0; c < 3; ++c) q.fresnel[i][c] = T(*c3[c]);
  }
  return q;
}

/// T = Pack<double> (values; ds unused) or Dual<N>; p gives the entries, q their parameters
template <class T, class S>
void shapes_tile(const MaterialParams<S>& p, const TermParams<T>& q, const Geometry& g,
                 std::size_t n, double* shape, double* ds) {
  constexpr std::size_t kP = kPlanes<T> * kShapeTile;
  alignas(64) double d[kP], gm[kP], f[3][kP];
  visit(p.distribution, [&](auto dist) { d_loop(dist, q.lobe, g, n, d); });
  visit_masking(p, [&](auto m, auto dist, auto form) { g_loop(m, dist, form, q.lobe, g, n, gm); });
  const int channels = p.fresnel_rgb == 0 ? 1 : 3;  // the channels share F
  visit(p.fresnel, [&](auto ft) {
    for (int c = 0; c < channels; ++c)
      f_loop(ft, q.fresnel[0][c], q.fresnel[1][c], p.schlick_cosine, g, n, f[c]);
  });
  const double* fc[3] = {f[0], f[channels == 3 ? 1 : 0], f[channels == 3 ? 2 : 0]};
  product_loop<T>(g, n, d, gm, fc, shape, ds);
}

template <int N>
void shapes_jets(const void* params, const Prepared* s, std::size_t count, double* shape,
                 double* ds) {
  const auto& pj = *static_cast<const MaterialParams<ceres::Jet<double, N>>*>(params);
  const std::size_t padded =
      (count + Pack<double>::size() - 1) / Pack<double>::size() * Pack<double>::size();
  Geometry g;
  gather(pj.denominator, s, count, padded, g);
  shapes_tile(pj, term_params<Dual<N>>(pj), g, padded, shape, ds);
}

#endif  // BK_FIT_LANES

}  // namespace

/// 1 where this target computes the shapes (AVX2, AVX3), 0 where it does not (the scalar Jets)
int lanes_compiled() {
  return BK_FIT_LANES;
}

const char* lanes_target_name_target() {
  return hwy::TargetName(HWY_TARGET);
}

// n: the Jets' size, or 0 for values; params: MaterialParams<Jet<double, n>> or <double>
void shapes_lanes_target(int n, const void* params, const Prepared* s, std::size_t count,
                         double* shape, double* ds) {
#if BK_FIT_LANES
  switch (n) {
    case 0: {
      const auto& p = *static_cast<const MaterialParams<double>*>(params);
      const std::size_t padded =
          (count + Pack<double>::size() - 1) / Pack<double>::size() * Pack<double>::size();
      Geometry g;
      gather(p.denominator, s, count, padded, g);
      shapes_tile(p, term_params<Pack<double>>(p), g, padded, shape, ds);
      return;
    }
    case 1:
      return shapes_jets<1>(params, s, count, shape, ds);
    case 2:
      return shapes_jets<2>(params, s, count, shape, ds);
    case 3:
      return shapes_jets<3>(params, s, count, shape, ds);
    case 4:
      return shapes_jets<4>(params, s, count, shape, ds);
    case fit::kMaxNonlinear:
      return shapes_jets<fit::kMaxNonlinear>(params, s, count, shape, ds);
    default:
      std::abort();  // no such block (make_block_cost)
  }
#else
  (void)n, (void)params, (void)s, (void)count, (void)shape, (void)ds;
  std::abort();  // shapes_lanes_enabled() is false on this target
#endif
}

// out[i] = LossTransform{loss}(v[i]) (loss -1: log(v[i]), -2: erfc(v[i])), i < n; the tail through
// a padded vector, so that every value goes through the same code
void transform_lanes_target(int loss, const double* v, double* out, std::size_t n) {
#if BK_FIT_LANES
  using P = Pack<double>;
  auto one = [&](P x) {
    return loss == -2 ? erfc(x) : loss < 0 ? log(x) : fit::LossTransform{fit::Loss(loss)}(x);
  };
  std::size_t i = 0;
  for (; i + P::size() <= n; i += P::size()) one(P::load(v + i)).store(out + i);
  if (i < n) {
    HWY_ALIGN double pad[hn::MaxLanes(P::D())];
    for (std::size_t k = 0; k < P::size(); ++k) pad[k] = i + k < n ? v[i + k] : 1.0;
    one(P::load(pad)).store(pad);
    std::copy(pad, pad + (n - i), out + i);
  }
#else
  (void)loss, (void)v, (void)out, (void)n;
  std::abort();  // shapes_lanes_enabled() is false on this target
#endif
}

// see accumulate_lanes (shape_lanes.hpp): each sum a dot product over two vector accumulators,
// the tail shorter than a vector added lane by lane
void accumulate_target(const double* val, int m, const double* r, std::size_t n, double* a,
                       int stride, double* b, double* ss) {
#if BK_FIT_LANES
  const hn::ScalableTag<double> d;
  const std::size_t L = hn::Lanes(d);
  auto dot = [&](const double* x, const double* y) {
    auto s0 = hn::Zero(d), s1 = hn::Zero(d);
    std::size_t j = 0;
    for (; j + 2 * L <= n; j += 2 * L) {
      s0 = hn::MulAdd(hn::LoadU(d, x + j), hn::LoadU(d, y + j), s0);
      s1 = hn::MulAdd(hn::LoadU(d, x + j + L), hn::LoadU(d, y + j + L), s1);
    }
    if (j + L <= n) {
      s0 = hn::MulAdd(hn::LoadU(d, x + j), hn::LoadU(d, y + j), s0);
      j += L;
    }
    double t = hn::GetLane(hn::SumOfLanes(d, hn::Add(s0, s1)));
    for (; j < n; ++j) t += x[j] * y[j];
    return t;
  };
  for (int u = 0; u < m; ++u) {
    const double* vu = val + static_cast<std::size_t>(u) * kShapeTile;
    b[u] += dot(vu, r);
    for (int v = u; v < m; ++v)
      a[u * stride + v] += dot(vu, val + static_cast<std::size_t>(v) * kShapeTile);
  }
  *ss += dot(r, r);
#else
  (void)val, (void)m, (void)r, (void)n, (void)a, (void)stride, (void)b, (void)ss;
  std::abort();  // shapes_lanes_enabled() is false on this target
#endif
}

}  // namespace brdfkit::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace brdfkit {
HWY_EXPORT(lanes_compiled);
HWY_EXPORT(lanes_target_name_target);
HWY_EXPORT(shapes_lanes_target);
HWY_EXPORT(transform_lanes_target);
HWY_EXPORT(accumulate_target);

namespace fit::detail {

bool shapes_lanes_enabled() {
  static const bool on = [] {
    const char* e = std::getenv("BRDFKIT_SCALAR_JACOBIANS");
    const bool off = e && std::strcmp(e, "0") != 0 && *e != '\0';
    return !off && HWY_DYNAMIC_DISPATCH(lanes_compiled)() != 0;
  }();
  return on;
}

const char* lanes_target_name() {
  return shapes_lanes_enabled() ? HWY_DYNAMIC_DISPATCH(lanes_target_name_target)() : "scalar";
}

namespace {
// Lambert has no specular shape (specular_shapes())
void zero(std::size_t planes, std::size_t count, double* out) {
  for (std::size_t i = 0; i < planes; ++i)
    std::fill(out + i * kShapeTile, out + i * kShapeTile + count, 0.0);
}
}  // namespace

void shapes_lanes(const MaterialParams<double>& p, const Prepared* samples, std::size_t count,
                  double* shape) {
  if (p.model == Model::lambert) return zero(3, count, shape);
  HWY_DYNAMIC_DISPATCH(shapes_lanes_target)(0, &p, samples, count, shape, nullptr);
}

void accumulate_lanes(const double* val, int m, const double* r, std::size_t n, double* a,
                      int stride, double* b, double* ss) {
  HWY_DYNAMIC_DISPATCH(accumulate_target)(val, m, r, n, a, stride, b, ss);
}
void transform_lanes(Loss loss, const double* v, double* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(transform_lanes_target)(static_cast<int>(loss), v, out, n);
}
void log_lanes(const double* v, double* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(transform_lanes_target)(-1, v, out, n);
}
void erfc_lanes(const double* v, double* out, std::size_t n) {
  HWY_DYNAMIC_DISPATCH(transform_lanes_target)(-2, v, out, n);
}

void transform(const LossTransform& t, const double* v, double* out, std::size_t n) {
  if (t.loss == Loss::ngan_l2) {
    std::copy(v, v + n, out);
  } else if (shapes_lanes_enabled()) {
    transform_lanes(t.loss, v, out, n);
  } else {
    for (std::size_t i = 0; i < n; ++i) out[i] = t(v[i]);
  }
}
void log(const double* v, double* out, std::size_t n) {
  if (shapes_lanes_enabled()) {
    log_lanes(v, out, n);
  } else {
    for (std::size_t i = 0; i < n; ++i) out[i] = std::log(v[i]);
  }
}

template <int N>
void shapes_lanes(const MaterialParams<ceres::Jet<double, N>>& p, const Prepared* samples,
                  std::size_t count, double* shape, double* ds) {
  if (p.model == Model::lambert) return zero(3, count, shape), zero(3 * N, count, ds);
  HWY_DYNAMIC_DISPATCH(shapes_lanes_target)(N, &p, samples, count, shape, ds);
}
template void shapes_lanes<1>(const MaterialParams<ceres::Jet<double, 1>>&, const Prepared*,
                              std::size_t, double*, double*);
template void shapes_lanes<2>(const MaterialParams<ceres::Jet<double, 2>>&, const Prepared*,
                              std::size_t, double*, double*);
template void shapes_lanes<3>(const MaterialParams<ceres::Jet<double, 3>>&, const Prepared*,
                              std::size_t, double*, double*);
template void shapes_lanes<4>(const MaterialParams<ceres::Jet<double, 4>>&, const Prepared*,
                              std::size_t, double*, double*);
template void shapes_lanes<kMaxNonlinear>(const MaterialParams<ceres::Jet<double, kMaxNonlinear>>&,
                                          const Prepared*, std::size_t, double*, double*);

}  // namespace fit::detail
}  // namespace brdfkit
#endif  // HWY_ONCE
