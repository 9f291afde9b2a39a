// Deterministic quadrature for reference values: tensor Gauss-Legendre over the sampling
// square, and a lobe-adapted product rule over the hemisphere. Each returns its own error
// estimate (the difference between two resolutions) in std_error, so checks built on it get a
// threshold from the method's error, not a bare epsilon.
#pragma once

#include <functional>
#include <vector>

#include "brdfkit/brdf/brdf.hpp"
#include "brdfkit/montecarlo/estimate.hpp"

namespace brdfkit::montecarlo {

/// Integral of g(u) over [0,1]^2 by an n x n Gauss-Legendre rule (n in {16, 32, 64, 128}), the
/// error estimated against the n/2 rule. Used with u -> direction maps: pass g = f / pdf.
Estimate square_quadrature(const std::function<double(const Vec2<double>&)>& g, int n = 64);

/// Breakpoints in phi (radians) for a given theta, where the integrand has a kink or a jump.
using PhiBreaks = std::function<std::vector<double>(double theta)>;

/// Integral over the hemisphere of g(w) dw, for integrands concentrated around the pole on
/// the angular scale `width`: theta panels at width * 2^k (k = -5 ...), 16-point (coarse: 8)
/// Gauss-Legendre per panel, phi by the trapezoid rule (spectrally accurate for a smooth
/// periodic integrand) or by Gauss-Legendre panels between the given breakpoints.
/// theta_breaks: extra panel edges where the integrand has a kink or jump along theta.
/// refine: each theta panel and each phi segment split in 2^refine (the trapezoid's points
/// multiplied by 2^refine), for an integrand the base panels do not resolve; the cost grows
/// 4^refine.
RgbEstimate pole_quadrature(const std::function<Rgb<double>(const Vec3<double>&)>& g, double width,
                            const PhiBreaks& breaks = {},
                            const std::vector<double>& theta_breaks = {}, int refine = 0);

/// Directional albedo integral f(wi, wo) cos_i dwi by quadrature over the half vector
/// (wi = reflect(wo, h), dwi = 4 |wo.h| dh), with phi panels split where wi crosses the
/// horizon, so the lobe of any microfacet model is resolved. width: the lobe width (alpha).
RgbEstimate albedo_quadrature(const Brdf& f, const Vec3<double>& wo, double width);

/// The same for the reflected-energy integral f(wi, wo) cos_o dwo at fixed wi.
RgbEstimate energy_quadrature(const Brdf& f, const Vec3<double>& wi, double width);

}  // namespace brdfkit::montecarlo
