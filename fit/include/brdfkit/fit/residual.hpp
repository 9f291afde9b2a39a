// The Ceres residual functors (internal; included by the fitter, its tests and benchmarks).
#pragma once

#include <memory>
#include <vector>

#include <ceres/ceres.h>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/layout.hpp"
#include "brdfkit/fit/options.hpp"
#include "brdfkit/measured/table.hpp"

namespace brdfkit::fit {

/// One sample, precomputed: its directions, the square root of its weight, and the transformed
/// data. The half vector is not kept: it is recomputed where it is used, from wi and wo by
/// half_vector(), as it would be computed here (the same bits). Kept, it made a MERL fit's
/// 909,696 samples 136 bytes each instead of 80: 51 MB more of fresh memory, whose first touch
/// costs ~1.4 ms a MB on the VM this was measured on, and of memory read by every pass.
struct Prepared {
  Vec3<double> wi, wo;
  double sw = 1;  ///< sqrt(weight)
  double y[3];    ///< data transformed by the loss (y cos, log(1 + y cos), cbrt(y cos))
};

std::vector<Prepared> prepare(const measured::Table& selected, Loss loss);

/// The fitter's solver settings, shared with the benchmark's naive baseline so that the two
/// differ only in how the residuals are built: Levenberg-Marquardt, DENSE_NORMAL_CHOLESKY,
/// `threads` threads, function and parameter tolerance `tolerance`, gradient tolerance 1e-12.
ceres::Solver::Options solver_options(int threads, int max_iterations, double tolerance);
/// The relative cost change that ends the LM starts, and the polish on all samples (fit.cpp).
inline constexpr double kStartTolerance = 1e-8, kPolishTolerance = 1e-9;
/// FitOptions::threads with 0 resolved to the number of cores.
int resolved_threads(const FitOptions& o);

/// 1-sigma of every free parameter at the optimum x, by name (parameter_name()), from the
/// cluster-robust sandwich covariance (covariance.cpp); {"error": why} where it is not defined.
/// jtj: J^T J at x in every slot (row-major, as BlockTap holds it), if known: the first of the
/// two passes over the samples is then skipped.
nlohmann::json sandwich_sigma(const Structure& structure, const std::vector<Prepared>& all,
                              const std::vector<double>& x, const FitOptions& o,
                              const std::vector<double>* jtj = nullptr);

/// How far each parameter's sigma holds: every free parameter's linearised profile (that
/// parameter moved by t sigma either way, the others to their best values under J^T J) taken
/// to both ends, and J^T J formed again there; a parameter's `factor` is the most its sigma
/// changes at any of those ends, max(s1/s0, s0/s1). sigma describes the cost's valley over t
/// sigma only where the factor is near 1.
/// sigma_drift() returns one per free parameter with a finite sigma, except the slots in
/// `skip` (those at a bound); a factor is infinite where J^T J is singular at an end. Over at
/// most kSigmaDriftSamples samples, evenly strided: the factor is a ratio of two sums over the
/// same samples.
inline constexpr std::size_t kSigmaDriftSamples = 16384;
std::vector<SigmaDrift> sigma_drift(const Structure& structure, const std::vector<Prepared>& all,
                                    const std::vector<double>& x, const nlohmann::json& sigma,
                                    const std::vector<int>& skip, const FitOptions& o, double t);

/// D G F / denom per channel at the geometry of one sample, denom = c cos_i cos_o != 0: the
/// composition of specular_shapes(). The fitter's SIMD Jacobians (shape_lanes.cpp) compose the
/// same term bodies in the same order, dg = D G / denom then dg F_c, one loop per term: they
/// cannot call this (a runtime visit() inside a flattened kernel left the bodies out of line;
/// see there), and SimdShapes.AgreeWithTheScalarJetsOnEveryTableEntry holds the two equal. F is
/// computed once for all three channels unless a Fresnel parameter is fitted per channel
/// (MaterialParams::fresnel_rgb), then once per channel.
template <class T>
void specular_shapes_at(const MaterialParams<T>& p, const Vec3<T>& wi, const Vec3<T>& wo,
                        const Vec3<T>& h, const T& denom, const T& cos_d, const T& cos_o,
                        T out[3]) {
  const T dg = microfacet_d(p, h) * microfacet_g(p, wi, wo, h) / denom;
  out[0] = dg * fresnel_channel(p, 0, cos_d, cos_o);
  if (p.fresnel_rgb == 0) {  // the channels share F
    out[1] = out[2] = out[0];
    return;
  }
  out[1] = dg * fresnel_channel(p, 1, cos_d, cos_o);
  out[2] = dg * fresnel_channel(p, 2, cos_d, cos_o);
}

/// The specular shapes S_c with f_c = kd_c / pi + ks_c S_c, for any scalar (double or Jet): the
/// same terms as eval_material, on geometry computed in double from the sample's directions.
template <class T>
void specular_shapes(const MaterialParams<T>& p, const Prepared& s, T out[3]) {
  const HalfVector<double> g = half_vector(s.wi, s.wo);
  if (p.model == Model::lambert || !g.valid) {
    out[0] = out[1] = out[2] = T(0);
    return;
  }
  const Vec3<T> h(T(g.h.x), T(g.h.y), T(g.h.z));
  const Vec3<T> wi(T(s.wi.x), T(s.wi.y), T(s.wi.z)), wo(T(s.wo.x), T(s.wo.y), T(s.wo.z));
  const double denom = denominator_constant<double>(p.denominator) * g.cos_i * g.cos_o;
  specular_shapes_at(p, wi, wo, h, T(denom), T(g.cos_d), T(g.cos_o), out);
}

/// A block of samples, analytic in kd and ks, automatic (Jet) in the nonlinear parameters (alpha
/// and Fresnel), whose derivatives are computed once per sample (per channel only for a
/// per-channel Fresnel).
/// `robust` acts on every residual, not on the block: on the unweighted loss difference
/// u = t(f) - t(y), as sqrt(w) sign(u) sqrt(rho(u^2)), so its scale is in the loss's units.
/// compressed = false: 3 residuals per sample (one per channel), the plain least-squares rows.
/// compressed = true: kParams + 1 residuals for the whole block with the same cost, gradient
/// and normal matrix J^T J (see residual.cpp), so Levenberg-Marquardt takes the same steps;
/// the fitter uses this form, tests and the covariance use the plain one.
ceres::CostFunction* make_block_cost(const MaterialParams<double>& structure, Loss loss,
                                     const Prepared* samples, std::size_t count,
                                     const Robust& robust = {}, bool compressed = false);
/// What a compressed block saw at its last evaluation with a Jacobian: the point, and the
/// block's J^T J in every slot (row-major, slot_count x slot_count) before its compression. The
/// polish's last such evaluation is usually at its optimum, where the covariance needs the
/// same sum (fit.cpp: sandwich_sigma then skips one pass over the samples).
struct BlockTap {
  std::vector<double> x, jtj;
};

/// The same for several lobes (slot_count(structure) parameters; compressed: that + 1 rows).
/// tap (compressed only, may be null): written at every evaluation with a Jacobian; it and the
/// samples must outlive the block.
ceres::CostFunction* make_block_cost(const Structure& structure, Loss loss, const Prepared* samples,
                                     std::size_t count, const Robust& robust = {},
                                     bool compressed = false, BlockTap* tap = nullptr);

/// One sample per block, everything by AutoDiffCostFunction<., 3, kParams> over the full
/// eval_material: the naive reference setup, for tests and the benchmark.
ceres::CostFunction* make_naive_cost(const MaterialParams<double>& structure, Loss loss,
                                     const Prepared& sample);

}  // namespace brdfkit::fit
