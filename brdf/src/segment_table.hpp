// Tables of polynomials on 16 segments, the float batch's form of two exact terms (batch.cpp):
// a material's exact Fresnel (dielectric, conductor) in cos_d, built per material, and
// Beckmann's exact Smith Lambda in its argument a, built once. Each is built in double from the
// double formula, rounded to float and tested in float against the formula; a table that fails
// its test is not used, and the formula runs. Private to the batch evaluator; the tests reach
// it through batch.hpp's detail hooks.
#pragma once

#include <cstddef>

#include "brdfkit/brdf/model.hpp"

namespace brdfkit::detail {

/// Segments (uniform: the 16 lanes of one AVX-512 permutation) and the largest degree.
inline constexpr int kSegments = 16;
inline constexpr int kMaxDegree = 7;

/// p(u) for u in [0, 16], channel ch: the segment i = round(min(u - 1/2, 15)) (so u - i is in
/// [0, 1]), x = 2 (u - i) - 1 in [-1, 1] and p = sum_m coef[ch][m][i] x^m for m <= degree, by
/// Horner's scheme with fused multiply-adds in float. The vector loops and segment_table_at()
/// compute exactly this, operation for operation.
struct SegmentTable {
  alignas(64) float coef[3][kMaxDegree + 1][kSegments] = {};
  int channels = 3;  ///< 1 where one F serves the three channels
  int degree = kMaxDegree;
  double worst_error = 0;  ///< the largest error the build's test measured (inf: no table)
  bool usable = false;     ///< worst_error within the table's bound
};

float segment_table_at(const SegmentTable& t, int ch, float u);

// ---------------------------------------------------------------------------------------------
// Fresnel: u = 16 w(c), w(c) = c (3 - c) / 2 for c = clamp(cos_d, 0, 1), degree 6, error
// relative to F. w's slope is 1.5 at c = 0 and 0.5 at c = 1, so segments are narrower towards
// grazing, where F changes fastest (a metal of high k, a dielectric of eta near 1), and w is
// invertible with an analytic inverse on [0, 1] (c = 3/2 - sqrt(9/4 - 2 w)).

/// The bound, relative: 2^-21, 4 ulp of a float near 1 (the float formula itself is within
/// ~2^-21 at most cosines).
inline constexpr double kFresnelTableTolerance = 1.0 / (1 << 21);
inline constexpr int kFresnelDegree = 6;

/// The table for an exact-Fresnel material (dielectric or conductor), usable only where it is
/// within kFresnelTableTolerance at every cosine the build tests (17 per segment, its ends
/// included, and the Chebyshev nodes it was built from): not where TIR's kink falls inside a
/// segment, F nears 0 (eta ~ 1, k ~ 0) or a parameter is not finite and positive. Chebyshev
/// interpolation at the degree + 1 nodes of each segment, in double, converted to powers of x
/// and rounded to float; the test runs the float evaluation. A lower degree is the tests'
/// weaker table (its test must refuse it).
SegmentTable build_fresnel_table(const MaterialParams<float>& p, bool one_f,
                                 int degree = kFresnelDegree);

/// The table for p from a small per-thread cache of recent materials (4 entries), built on a
/// miss; nullptr where build_fresnel_table refused it.
const SegmentTable* cached_fresnel_table(const MaterialParams<float>& p, bool one_f);

/// F of channel ch from the table at cosine c, as the vector loop computes it.
float fresnel_table_at(const SegmentTable& t, int ch, float c);

// ---------------------------------------------------------------------------------------------
// Beckmann's exact Smith Lambda: u = min(4 a, 16), degree 5, one channel.

/// g(a) = 2 sqrt(pi) a Lambda(a) = exp(-a^2) - sqrt(pi) a erfc(a) (Heitz 2014, eq. 69), which
/// falls from 1 at a = 0; Lambda = g / (2 sqrt(pi) a) as a ratio {g, 2 sqrt(pi) a}, as the
/// float formula gives it (beckmann_lambda_exact_ratio_a). From a = 4 on Lambda < 3e-10 (the
/// formula's ratio is {0, 1} from a = 8 on; between, it is below float's half ulp of 1 + Lambda).
inline constexpr float kLambdaTableEnd = 4;
inline constexpr int kLambdaDegree = 5;
/// The bound: the error of Lambda relative to 1 + Lambda, the error G = 1 / (1 + Lambda_i +
/// Lambda_o) and G1 inherit, 2^-22 (|g error| / (g + 2 sqrt(pi) a)).
inline constexpr double kLambdaTableTolerance = 1.0 / (1 << 22);

/// The table (built at the first call, thread-safe); usable unless its test failed.
const SegmentTable& beckmann_lambda_table();
/// Its build, for the tests: degree below 5 gives the weaker table its test must refuse.
SegmentTable build_beckmann_lambda_table(int degree = kLambdaDegree);
/// g(a) from the table, for a in [0, 4), as the vector loop computes it.
float lambda_table_at(const SegmentTable& t, float a);

}  // namespace brdfkit::detail
