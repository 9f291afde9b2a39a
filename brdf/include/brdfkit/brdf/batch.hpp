// Many evaluations at once, structure-of-arrays: the fast path for integrators, fitting
// residuals and benchmarks. Each term is evaluated for a tile of pairs in its own tight loop,
// with the material's choices (D, G, F) taken once per tile, so every loop vectorises. The
// terms are the same templated functions as the scalar path (cook_torrance.hpp); for float
// Beckmann + V-cavity materials one fused loop calls beckmann_v_cavity(), which takes D, G and
// the cosine denominator from s = wi + wo with two divisions instead of four. With Schlick at h.wi
// on an AVX-512 CPU the same kernel runs hand-written, with rcp14/rsqrt14 and a Newton step in
// place of the divisions and the square root (BRDFKIT_NO_AVX512=1 switches it off).
#pragma once

#include <cstddef>
#include <span>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace brdfkit {

template <class T>
struct DirectionsSoA {
  std::span<const T> x, y, z;
  std::size_t size() const { return x.size(); }
};

template <class T>
struct RgbSoA {
  std::span<T> r, g, b;
  std::size_t size() const { return r.size(); }
};

/// f(wi[j], wo[j]) for every j, per channel. All spans must have the same length.
/// The float version runs with AVX-512 or AVX2 where the CPU has them (chosen at load time).
void eval_batch(const MaterialParams<float>& p, DirectionsSoA<float> wi, DirectionsSoA<float> wo,
                RgbSoA<float> f);
void eval_batch(const MaterialParams<double>& p, DirectionsSoA<double> wi, DirectionsSoA<double> wo,
                RgbSoA<double> f);

}  // namespace brdfkit
