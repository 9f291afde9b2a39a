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
/// compiled for it: AVX2 or AVX-512) and they were not switched off with the environment
/// variable BRDFKIT_SCALAR_JACOBIANS=1 (for benchmarks' scalar baseline). If not, shapes_lanes()
/// must not be called; the blocks then run specular_shapes() per sample.
bool shapes_lanes_enabled();
/// The instruction set the shapes run on: Highway's name of the target ("AVX2", "AVX3"), or
/// "scalar" where shapes_lanes_enabled() is false.
const char* lanes_target_name();

/// shape[c * kShapeTile + j] = S_c of samples[j] (specular_shapes()), j < count <= kShapeTile.
void shapes_lanes(const MaterialParams<double>& p, const Prepared* samples, std::size_t count,
                  double* shape);
/// The same on Jets: also ds[(c * N + k) * kShapeTile + j] = component k of S_c's derivative.
template <int N>
void shapes_lanes(const MaterialParams<ceres::Jet<double, N>>& p, const Prepared* samples,
                  std::size_t count, double* shape, double* ds);

/// out[i] = LossTransform{loss}(v[i]), i < n, on SIMD lanes: log1p is Highway's (within 2 ulp
/// of std::log1p), cbrt std::cbrt lane by lane. Only where shapes_lanes_enabled().
void transform_lanes(Loss loss, const double* v, double* out, std::size_t n);
/// out[i] = log(v[i]), i < n, Highway's log (within 4 ulp). Only where shapes_lanes_enabled().
void log_lanes(const double* v, double* out, std::size_t n);
/// out[i] = erfc(v[i]), i < n: the double lanes' erfc (core/lanes-inl.h), for its test.
void erfc_lanes(const double* v, double* out, std::size_t n);

/// A compressed block's sums over one channel of a tile, on SIMD lanes: with val[u * kShapeTile
/// + j] the row entries (u < m) and r[j] the residuals of samples j < n, a[u * stride + v] +=
/// sum_j val_u val_v (u <= v), b[u] += sum_j val_u r and *ss += sum_j r^2. Only where
/// shapes_lanes_enabled().
void accumulate_lanes(const double* val, int m, const double* r, std::size_t n, double* a,
                      int stride, double* b, double* ss);

/// out[i] = t(v[i]), i < n: transform_lanes() where shapes_lanes_enabled(), else t itself, so
/// that the data's transform (prepare(), the metrics) and the model's are the same function
void transform(const LossTransform& t, const double* v, double* out, std::size_t n);
/// out[i] = log(v[i]) the same way
void log(const double* v, double* out, std::size_t n);

}  // namespace brdfkit::fit::detail
