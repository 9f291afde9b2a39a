// An analytic material behind the Brdf interface, with importance sampling.
#pragma once

#include "brdfkit/brdf/brdf.hpp"
#include "brdfkit/brdf/material.hpp"

namespace brdfkit {

/// How the specular lobe is importance-sampled.
enum class SpecularSampling {
  automatic,  ///< visible normals for Smith masking, D-sampling otherwise
  d,          ///< microfacet normals from D(h)(h.n) (Walter et al. 2007, eq. 28)
  visible,    ///< visible normals (Heitz & d'Eon 2014); pdf uses the exact Smith G1
};

std::string to_string(SpecularSampling s);

/// A material as a Brdf. Sampling mixes a cosine lobe for kd and the specular lobe, chosen
/// with probability proportional to max(kd) and max(ks). The Gaussian D has no closed-form
/// inverse CDF: its lobe is sampled with a Beckmann proposal of the same alpha (tan t ~ t),
/// which is a valid importance sampler (the pdf is the proposal's, not D's).
class AnalyticBrdf : public Brdf, public MicrofacetView {
 public:
  /// Throws std::invalid_argument for invalid parameters (see validate()).
  explicit AnalyticBrdf(Material m, SpecularSampling s = SpecularSampling::automatic);

  std::string name() const override { return material_.name; }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override;
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override;
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override;
  const MicrofacetView* microfacet() const override {
    return material_.params.model == Model::cook_torrance ? this : nullptr;
  }
  bool claims_isotropy() const override { return material_.params.isotropic(); }

  double d(const Vec3<double>& m) const override;
  double g1(const Vec3<double>& w, const Vec3<double>& m) const override;
  double width() const override;
  /// Walter et al. 2007's stated bound (0.35%) for the rational Smith G1, else 0.
  double g1_tolerance() const override;

  const Material& material() const { return material_; }
  SpecularSampling sampling() const { return sampling_; }
  double specular_probability() const { return p_spec_; }

 private:
  double specular_pdf(const Vec3<double>& wo, const Vec3<double>& wi) const;

  Material material_;
  SpecularSampling sampling_;
  double p_spec_ = 0;
};

}  // namespace brdfkit
