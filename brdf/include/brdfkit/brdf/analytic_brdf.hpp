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

/// A material as a Brdf: the sum of its lobes (Material). Sampling mixes a cosine lobe for kd
/// and each specular lobe, chosen with probability proportional to max(kd) and each max(ks). The
/// Gaussian D has no closed-form inverse CDF for D(h)(h.n): D-sampling draws theta_h from a
/// truncated Rayleigh density (sample_gaussian_d), whose weight against D(h)(h.n) is bounded.
/// Visible-normal sampling of the Gaussian uses the Beckmann visible normals of the same alpha as a
/// proposal (the pdf is the proposal's, not D's).
class AnalyticBrdf : public Brdf, public MicrofacetView {
 public:
  /// Throws std::invalid_argument for invalid parameters (see validate()).
  explicit AnalyticBrdf(Material m, SpecularSampling s = SpecularSampling::automatic);

  std::string name() const override { return material_.name; }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override;
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override;
  BrdfSample sample_direction(const Vec3<double>& wo, const Vec2<double>& u) const override;
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override;
  /// The microfacet terms of a one-lobe Cook-Torrance material; nullptr for Lambert and for
  /// several lobes (the D, G1 and composition checks are checks of one lobe).
  const MicrofacetView* microfacet() const override {
    return material_.params.model == Model::cook_torrance && material_.lobes.empty() ? this
                                                                                     : nullptr;
  }
  bool claims_isotropy() const override {
    bool iso = material_.params.isotropic();
    for (const MaterialParams<double>& l : material_.lobes) iso = iso && l.isotropic();
    return iso;
  }

  double d(const Vec3<double>& m) const override;
  double g1(const Vec3<double>& w, const Vec3<double>& m) const override;
  /// The smallest alpha of any lobe.
  double width() const override;
  /// alpha_x, alpha_y of the one lobe (microfacet() is this only for one lobe)
  Vec2<double> widths() const override {
    return {material_.params.alpha_x, material_.params.alpha_y};
  }
  /// Walter et al. 2007's stated bound (0.35%) for the rational Smith G1, else 0.
  double g1_tolerance() const override;
  /// kd / pi + ks F(wi.h) d(h) G2 / (denominator cos_i cos_o) with G2 = min(G1i, G1o)
  /// (V-cavity), G1i G1o (separable Smith) or 1 / (1/G1i + 1/G1o - 1) (height-correlated
  /// Smith: Lambda = 1/G1 - 1), h and wi.h by normalising wi + wo and a dot product.
  Rgb<double> composed(const Vec3<double>& wi, const Vec3<double>& wo) const override;
  /// composed() plus, for several lobes, each further lobe's specular term composed the same
  /// way: the sum of the single-lobe compositions. NaN for Lambert (no microfacet view).
  Rgb<double> composition(const Vec3<double>& wi, const Vec3<double>& wo) const override;

  const Material& material() const { return material_; }
  /// The first lobe's sampler (automatic resolves per lobe).
  SpecularSampling sampling() const { return sampling_; }

 private:
  /// One lobe's specular term, ks F D G2 / (c cos_i cos_o), composed from microfacet_d() and
  /// microfacet_g1() (what d() and g1() return for the first lobe)
  static Rgb<double> composed_lobe(const MaterialParams<double>& p, const Vec3<double>& wi,
                                   const Vec3<double>& wo);
  double specular_pdf(std::size_t lobe, const Vec3<double>& wo, const Vec3<double>& wi) const;
  const MaterialParams<double>& lobe(std::size_t i) const;

  Material material_;
  SpecularSampling sampling_;
  double p_spec_ = 0;                            ///< the probability of sampling any specular lobe
  std::vector<double> p_lobe_;                   ///< each lobe's (they sum to p_spec_)
  std::vector<SpecularSampling> lobe_sampling_;  ///< each lobe's sampler
};

}  // namespace brdfkit
