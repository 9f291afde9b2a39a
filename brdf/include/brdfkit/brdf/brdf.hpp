// The interface the property checks and integrators work on. Analytic materials implement it
// (analytic_brdf.hpp), so do measured tables, and so can a user's own BRDF type: implement
// eval(), and optionally sample()/pdf() and microfacet().
#pragma once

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
  /// Stated relative error of g1() when it approximates an exact masking function (0 when
  /// exact). The weak white furnace allows this much.
  virtual double g1_tolerance() const { return 0; }
};

class Brdf {
 public:
  virtual ~Brdf() = default;
  virtual std::string name() const = 0;
  /// f(wi, wo) per channel, cosine excluded, local frame (conventions.hpp).
  virtual Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const = 0;
  /// Draw wi given wo. The default is cosine-weighted hemisphere sampling.
  virtual BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const;
  /// Density of sample(wo, .) at wi, per solid angle; 0 below the horizon.
  virtual double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const;
  /// nullptr unless the BRDF is a microfacet model.
  virtual const MicrofacetView* microfacet() const { return nullptr; }
  /// Whether the model claims isotropy (the isotropy check then expects invariance).
  virtual bool claims_isotropy() const { return true; }
  /// Many evaluations at once; the default loops over eval().
  virtual void eval_many(std::span<const Vec3<double>> wi, std::span<const Vec3<double>> wo,
                         std::span<Rgb<double>> f) const;
};

}  // namespace brdfkit
