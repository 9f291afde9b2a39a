// Many evaluations at once, structure-of-arrays: the fast path for integrators, fitting
// residuals and benchmarks. The terms are the scalar path's own bodies (cook_torrance.hpp),
// instantiated with SIMD vectors of lanes in place of the scalar (Google Highway; see
// core/include/brdfkit/core/lanes-inl.h) and compiled for AVX-512, AVX2, SSE4 and a portable
// fallback, the best one the CPU runs chosen at the first call. A tile of pairs goes through
// short loops, one per term or per stage of a term (for a pair with sum forms, Beckmann +
// V-cavity, one fused loop, sum_specular(), two divisions instead of four), then one for Fresnel
// and the sum, so every
// table entry is one instantiation per loop. Two exceptions, float lanes on AVX-512 and AVX2:
// Beckmann's exact Lambda, and in batches of 2048 pairs or more the exact Fresnel terms, come
// from tables of polynomials built from the double formulas and tested against them (detail::
// below; README, "What the proofs rest on").
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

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
void eval_batch(const MaterialParams<float>& p, DirectionsSoA<float> wi, DirectionsSoA<float> wo,
                RgbSoA<float> f);
void eval_batch(const MaterialParams<double>& p, DirectionsSoA<double> wi, DirectionsSoA<double> wo,
                RgbSoA<double> f);

/// A material with several specular lobes: the sum of each lobe's eval_batch (lobes_of(Material),
/// each cast to the scalar: the further lobes carry kd = 0). Throws std::invalid_argument for
/// no lobes or spans of different lengths.
void eval_batch(std::span<const MaterialParams<float>> lobes, DirectionsSoA<float> wi,
                DirectionsSoA<float> wo, RgbSoA<float> f);
void eval_batch(std::span<const MaterialParams<double>> lobes, DirectionsSoA<double> wi,
                DirectionsSoA<double> wo, RgbSoA<double> f);

/// An instruction set the batch evaluator was compiled for (a Highway target).
struct BatchTarget {
  std::string name;  ///< "AVX3" (AVX-512), "AVX2", "SSE4", "EMU128" (portable)
  std::int64_t bits;
};
/// The targets this CPU can run, best first; eval_batch uses the first.
std::vector<BatchTarget> batch_targets();
/// Restricts eval_batch to the targets in `bits` (tests run every target); 0 undoes it.
void pin_batch_target(std::int64_t bits);
/// The name of the target eval_batch runs now.
std::string batch_target_in_use();

namespace detail {
/// core::rsqrt on float lanes of the target in use, out[j] = rsqrt(x[j]) (for the tests).
void rsqrt_lanes(std::span<const float> x, std::span<float> out);

/// The float batch's exact Fresnel (dielectric, conductor) comes from a table of polynomials
/// in cos_d, built per material and used only where its own test finds it within 2^-21 of the
/// double formula (brdf/src/segment_table.hpp). Its build for p, uncached: the largest relative
/// error the test measured (inf where there is no table) and whether eval_batch would use it;
/// degree below 6: a weaker table, for the tests.
struct TableReport {
  double worst_error;
  bool usable;
};
TableReport fresnel_table_report(const MaterialParams<float>& p, int degree = 6);
/// F of the three channels at the cosines c from p's table, on the target in use, as eval_batch
/// reads it (c.size() a multiple of 64); false, out untouched, where the target reads no table
/// (fewer than 8 float lanes) or p has none.
bool fresnel_table_lanes(const MaterialParams<float>& p, std::span<const float> c,
                         RgbSoA<float> out);

/// The float batch's exact Beckmann Lambda (the exact Smith form, Beckmann and Gaussian D) comes
/// from a table of polynomials in its argument a on [0, 4), built once and used only where its
/// own test finds Lambda within 2^-22 (1 + Lambda) of the double formula (segment_table.hpp).
/// Its build, uncached (degree below 5: a weaker table, for the tests).
TableReport lambda_table_report(int degree = 5);
/// The ratio {num[j], den[j]} of Lambda at arguments a[j] from that table on the target in use,
/// as eval_batch reads it (a.size() a multiple of 64); false where the target reads no table.
bool lambda_table_lanes(std::span<const float> a, std::span<float> num, std::span<float> den);
}  // namespace detail

}  // namespace brdfkit
