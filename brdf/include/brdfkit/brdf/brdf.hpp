// The interface the property checks and integrators work on. Analytic materials implement it
// (analytic_brdf.hpp), so do measured tables, and so can a user's own BRDF type: implement
// eval(), and optionally sample()/pdf() and microfacet().
#pragma once

#include <cmath>
#include <span>
#include <string>

#include "brdfkit/brdf/conventions.hpp"

namespace brdfkit {

/// One importance sample of wi for a given wo.
struct BrdfSample {
  Vec3<double> wi{0, 0, 1};
  double pdf = 0;               ///< per solid angle of wi
  Rgb<double> weight{0, 0, 0};  ///< f(wi, wo) cos_i / pdf
  bool valid = false;           ///< false when the sampler produced nothing usable (e.g. below
                                ///< the horizon); such samples still count toward N
};

/// The microfacet statistics of a BRDF, when it has them: enables the D-normalisation and the
/// weak-white-furnace checks.
class MicrofacetView {
 public:
  virtual ~MicrofacetView() = default;
  /// D(m), normalised so that integral D(m)(m.n) dm = 1.
  virtual double d(const Vec3<double>& m) const = 0;
  /// Masking G1(w, m).
  virtual double g1(const Vec3<double>& w, const Vec3<double>& m) const = 0;
  /// Width of the lobe in radians of theta_m (used to place quadrature panels).
  virtual double width() const = 0;
  /// The lobe's widths along x and y (alpha_x, alpha_y): the quadrature checks stretch the
  /// hemisphere by their ratio, so that an anisotropic lobe is as round in their variables as
  /// an isotropic one (an exact change of variables; only the cost depends on it). Default: width()
  /// both ways.
  virtual Vec2<double> widths() const { return {width(), width()}; }
  /// Stated relative error of g1() when it approximates an exact masking function (0 when
  /// exact). The weak white furnace allows this much.
  virtual double g1_tolerance() const { return 0; }
  /// f(wi, wo) rebuilt by the general composition from d() and g1() (G2 from the two G1s
  /// by the masking model's rule) and the Fresnel term: the reference that eval() and every
  /// fast path must match, so that the quadrature checks of d() and g1() speak for eval().
  /// The default returns NaN: a BRDF without it has its composition check skipped.
  virtual Rgb<double> composed(const Vec3<double>& wi, const Vec3<double>& wo) const;
};

class Brdf {
 public:
  virtual ~Brdf() = default;
  virtual std::string name() const = 0;
  /// f(wi, wo) per channel, cosine excluded, local frame (conventions.hpp).
  virtual Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const = 0;
  /// Draw wi given wo. The default is cosine-weighted hemisphere sampling.
  virtual BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const;
  /// sample() with its weight left 0: wi, pdf and valid as sample(wo, u) gives them, without
  /// the evaluation of f the weight costs. For the Monte Carlo integrators, which evaluate f
  /// in their own argument order. The default calls sample(), so a BRDF that overrides only
  /// sample() is sampled by its own sample(); AnalyticBrdf, MerlBrdf and NeuralBrdf override
  /// both, and a class derived from them that changes sample() must override this too.
  virtual BrdfSample sample_direction(const Vec3<double>& wo, const Vec2<double>& u) const {
    return sample(wo, u);
  }
  /// Density of sample(wo, .) at wi, per solid angle; 0 below the horizon.
  virtual double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const;
  /// nullptr unless the BRDF is a microfacet model.
  virtual const MicrofacetView* microfacet() const { return nullptr; }
  /// Whether the model claims isotropy (the isotropy check then expects invariance).
  virtual bool claims_isotropy() const { return true; }
  /// f(wi, wo) rebuilt by the general composition, the reference that eval() and sample()'s
  /// weight must match (the composition and sample-weight checks): a microfacet model's
  /// MicrofacetView::composed(), a BRDF of several lobes the sum of its lobes' compositions.
  /// The default is microfacet()->composed(), or NaN without a view: a BRDF without one has
  /// its composition check skipped.
  virtual Rgb<double> composition(const Vec3<double>& wi, const Vec3<double>& wo) const;

 protected:
  /// The default sample() without its weight: a BRDF that keeps that sample() overrides
  /// sample_direction() with this.
  static BrdfSample cosine_sample_direction(const Vec3<double>& wo, const Vec2<double>& u);
};

/// Whether f provides composition() (the default returns NaN without a microfacet view).
inline bool has_composition(const Brdf& f) {
  return !std::isnan(f.composition({0, 0, 1}, {0, 0, 1}).x);
}

/// The condition number of the composed f at (wi, wo), for tolerances of paths that must
/// agree with it: the largest over channels of the componentwise condition number (the sum
/// over the six input components x_j of |d ln f / d ln x_j|, by forward differences of
/// relative size 1e-7) plus |ln f| (an exponential's rounding error relative to its value
/// grows with its argument, which the inputs' condition does not show). 0 where f is 0.
double composition_condition(const Brdf& f, const Vec3<double>& wi, const Vec3<double>& wo);

}  // namespace brdfkit
