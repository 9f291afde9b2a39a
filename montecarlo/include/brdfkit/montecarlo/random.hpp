// Random numbers and point sets on the unit square: independent random, stratified (jittered)
// and Owen-scrambled Sobol. All are deterministic functions of an explicit seed.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit::montecarlo {

/// 64-bit finaliser (Stafford's "mix13" variant of the splitmix64 output function); used to
/// derive independent seeds from (seed, stream) pairs.
inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}
inline std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream) {
  return mix64(seed * 0x9e3779b97f4a7c15ULL + mix64(stream + 0x632be59bd9b4e019ULL));
}

/// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
/// Algorithms for Random Number Generation", XSH-RR 64/32).
class Pcg32 {
 public:
  explicit Pcg32(std::uint64_t seed, std::uint64_t stream = 0x14057b7ef767814fULL) {
    inc_ = (stream << 1u) | 1u;
    state_ = 0;
    next_u32();
    state_ += seed;
    next_u32();
  }
  std::uint32_t next_u32() {
    const std::uint64_t old = state_;
    state_ = old * 6364136223846793005ULL + inc_;
    const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
    const auto rot = static_cast<std::uint32_t>(old >> 59u);
    return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
  }
  /// Uniform double in [0, 1) with 53 random bits.
  double next_double() {
    const std::uint64_t hi = next_u32(), lo = next_u32();
    return static_cast<double>(((hi << 32) | lo) >> 11) * 0x1.0p-53;
  }
  Vec2<double> next_2d() {
    const double a = next_double();
    return {a, next_double()};
  }

 private:
  std::uint64_t state_ = 0, inc_ = 0;
};

/// The first two dimensions of the Sobol sequence as 32-bit integers: dimension 0 is the van
/// der Corput sequence, dimension 1 has direction numbers v_k = v_{k-1} xor (v_{k-1} >> 1)
/// (the Pascal-matrix recurrence; no direction-number table is needed).
inline std::uint32_t sobol_dim0(std::uint32_t i) {
  std::uint32_t x = i;
  x = (x << 16) | (x >> 16);
  x = ((x & 0x00ff00ffu) << 8) | ((x & 0xff00ff00u) >> 8);
  x = ((x & 0x0f0f0f0fu) << 4) | ((x & 0xf0f0f0f0u) >> 4);
  x = ((x & 0x33333333u) << 2) | ((x & 0xccccccccu) >> 2);
  x = ((x & 0x55555555u) << 1) | ((x & 0xaaaaaaaau) >> 1);
  return x;
}
inline std::uint32_t sobol_dim1(std::uint32_t i) {
  std::uint32_t v = 1u << 31, x = 0;
  for (; i; i >>= 1, v ^= v >> 1)
    if (i & 1u) x ^= v;
  return x;
}

/// 32-bit integer hash (Wellons' "lowbias32": xorshift-multiply, two rounds).
inline std::uint32_t hash32(std::uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352du;
  x ^= x >> 15;
  x *= 0x846ca68bu;
  x ^= x >> 16;
  return x;
}

/// The flip of digit `bit` (31 = most significant) of a nested uniform scramble: a hash of the
/// digits above it, so that points sharing those digits get the same permutation (Owen 1995,
/// "Randomly permuted (t,m,s)-nets and (t,s)-sequences"). A marker bit keeps prefixes of
/// different lengths apart.
inline std::uint32_t owen_flip(std::uint32_t x, int bit, std::uint32_t seed) {
  const std::uint32_t prefix = bit == 31 ? 0u : x >> (bit + 1);
  const std::uint32_t key = prefix | (1u << (31 - bit));
  return hash32((key * 0x9e3779b9u) ^ seed) >> 31;
}

/// Owen's nested uniform scramble of a 32-bit fixed-point coordinate, one hashed random flip
/// per digit. Exact Owen scrambling: cheaper hashed permutations (Laine-Karras) measured a
/// convergence slope of -1.39 here where this gives -1.5 (tests/montecarlo/convergence_test.cpp).
inline std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  std::uint32_t out = 0;
  for (int b = 31; b >= 0; --b) out |= (((x >> b) & 1u) ^ owen_flip(x, b, seed)) << b;
  return out;
}

enum class PointSet {
  random,      ///< independent uniform points (PCG32)
  stratified,  ///< one jittered point per cell of an a x b grid, a b = n, a ~ b
  sobol_owen,  ///< Owen-scrambled Sobol (0,2)-sequence, in Gray-code order (the first 2^m
               ///< points are the same net as in natural order)
};
std::string to_string(PointSet p);
PointSet point_set_from_string(const std::string& s);  ///< throws std::invalid_argument

/// n points in [0, 1)^2 from the given family. Distinct seeds give independent randomisations.
std::vector<Vec2<double>> generate_points(PointSet kind, std::size_t n, std::uint64_t seed);

}  // namespace brdfkit::montecarlo
