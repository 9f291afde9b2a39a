// The specular shapes of a tile of samples and their derivatives, several samples per
// instruction (internal to brdfkit::fit: residual.cpp's blocks and the tests).
#pragma once

#include <cstddef>

#include <ceres/jet.h>

#include "brdfkit/fit/residual.hpp"

namespace brdfkit::fit::detail {

/// Samples per call, and the stride of the output planes.
inline constexpr std::size_t kShapeTile = 256;

/// Whether this CPU runs the SIMD shapes (an instruction set with 4 or more double lanes was
/// compiled for it: AVX2 today) and they were not switched off with the environment variable
/// BRDFKIT_SCALAR_JACOBIANS=1 (for benchmarks' scalar baseline). If not, shapes_lanes() must not
/// be called; the blocks then run specular_shapes() per sample.
bool shapes_lanes_enabled();

/// shape[c * kShapeTile + j] = S_c of samples[j] (specular_shapes()), j < count <= kShapeTile.
void shapes_lanes(const MaterialParams<double>& p, const Prepared* samples, std::size_t count,
                  double* shape);
/// The same on Jets: also ds[(c * N + k) * kShapeTile + j] = component k of S_c's derivative.
template <int N>
void shapes_lanes(const MaterialParams<ceres::Jet<double, N>>& p, const Prepared* samples,
                  std::size_t count, double* shape, double* ds);

}  // namespace brdfkit::fit::detail
