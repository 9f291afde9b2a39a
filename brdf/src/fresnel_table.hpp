// The float batch's exact Fresnel (dielectric, conductor) as a table of polynomials in cos_d,
// built per material from the double formula and refused unless it matches it. Private to the
// batch evaluator (batch.cpp); the tests reach it through batch.hpp's detail hooks.
#pragma once

#include <cstddef>

#include "brdfkit/brdf/model.hpp"

namespace brdfkit::detail {

/// Segments of cos_d in [0, 1] (uniform: the 16 lanes of one AVX-512 permutation) and the
/// polynomial's degree in each.
inline constexpr int kFresnelSegments = 16;
inline constexpr int kFresnelDegree = 7;
/// The largest error a table may have against the double formula, relative: 2^-21, 4 ulp of
/// a float near 1 (the float formula itself is within ~2^-21 at most cosines).
inline constexpr double kFresnelTableTolerance = 1.0 / (1 << 21);

/// F of channel ch at cosine c, for c in [0, 1]: with u = 16 c, the segment i = round(min(u -
/// 1/2, 15)) (u - i in [0, 1]), x = 2 (u - i) - 1 in [-1, 1] and
/// F = sum_m coef[ch][m][i] x^m by Horner's scheme with fused multiply-adds in float. The vector
/// loop and fresnel_table_at() compute exactly this, operation for operation.
struct FresnelTable {
  alignas(64) float coef[3][kFresnelDegree + 1][kFresnelSegments];
  int channels = 3;        ///< 1 where one F serves the three channels
  double worst_error = 0;  ///< the largest relative error the build's test measured (inf: none)
  bool usable = false;     ///< worst_error <= kFresnelTableTolerance
};

/// The table for an exact-Fresnel material (dielectric or conductor), usable only where it is
/// within kFresnelTableTolerance at every cosine the build tests (17 per segment, its ends
/// included, and the Chebyshev nodes it was built from): not where TIR's kink falls inside a
/// segment, F nears 0 (eta ~ 1, k ~ 0) or a parameter is not finite and positive. Chebyshev
/// interpolation at the degree + 1 nodes of each segment, in double, converted to powers of x
/// and rounded to float; the test runs the float evaluation below. A lower degree is the tests'
/// weaker table (its test must refuse it).
FresnelTable build_fresnel_table(const MaterialParams<float>& p, bool one_f,
                                 int degree = kFresnelDegree);

/// The table for p from a small per-thread cache of recent materials (4 entries), built on a
/// miss; nullptr where build_fresnel_table refused it.
const FresnelTable* cached_fresnel_table(const MaterialParams<float>& p, bool one_f);

/// fresnel_table's F in float as the vector loop computes it (the build's test and the tests').
float fresnel_table_at(const FresnelTable& t, int ch, float c);

}  // namespace brdfkit::detail
