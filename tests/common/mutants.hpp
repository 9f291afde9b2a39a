// Deliberately broken BRDFs: each property check must reject one of these.
#pragma once

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "brdfkit/brdf/analytic_brdf.hpp"

namespace brdfkit::test_support {

inline Material material(const std::string& json) {
  return parse_material(json, "test.json");
}

/// Forwards everything to a real BRDF; subclasses break one thing.
class Forwarding : public Brdf {
 public:
  explicit Forwarding(const Brdf& b) : b_(b) {}
  std::string name() const override { return "mutant of " + b_.name(); }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    return b_.eval(wi, wo);
  }
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    return b_.sample(wo, u);
  }
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override {
    return b_.pdf(wo, wi);
  }
  const MicrofacetView* microfacet() const override { return b_.microfacet(); }
  bool claims_isotropy() const override { return b_.claims_isotropy(); }
  /// The view's composition where the mutant has a view (its own, if it overrides
  /// microfacet()), else the real BRDF's (a sum of lobes): the reference stays correct.
  Rgb<double> composition(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    const MicrofacetView* m = microfacet();
    return m ? m->composed(wi, wo) : b_.composition(wi, wo);
  }

 protected:
  const Brdf& b_;
};

/// Samples correctly but reports pdf x 1.05 (in sample() and pdf(), consistently).
class PdfTimes105 : public Forwarding {
 public:
  using Forwarding::Forwarding;
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    BrdfSample s = b_.sample(wo, u);
    s.pdf *= 1.05;
    s.weight /= 1.05;
    return s;
  }
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override {
    return 1.05 * b_.pdf(wo, wi);
  }
};

/// sample() returns a weight 1% too high.
class WeightTimes101 : public Forwarding {
 public:
  using Forwarding::Forwarding;
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    BrdfSample s = b_.sample(wo, u);
    s.weight *= 1.01;
    return s;
  }
};

/// Claims isotropy it does not have.
class ClaimsIsotropy : public Forwarding {
 public:
  using Forwarding::Forwarding;
  bool claims_isotropy() const override { return true; }
};

/// NaN at grazing angles.
class NanAtGrazing : public Forwarding {
 public:
  using Forwarding::Forwarding;
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    if (wi.z > 0 && wi.z < 1e-5) return Rgb<double>(std::numeric_limits<double>::quiet_NaN());
    return b_.eval(wi, wo);
  }
};

/// A microfacet view with a broken D (the unnormalised Beckmann, no 1/pi) or a broken G1
/// (G1 = 1: no masking).
class BrokenMicrofacet : public Forwarding, public MicrofacetView {
 public:
  BrokenMicrofacet(const Brdf& b, bool break_d) : Forwarding(b), break_d_(break_d) {}
  const MicrofacetView* microfacet() const override { return this; }
  double d(const Vec3<double>& m) const override {
    return b_.microfacet()->d(m) * (break_d_ ? M_PI : 1.0);
  }
  double g1(const Vec3<double>& w, const Vec3<double>& m) const override {
    return break_d_ ? b_.microfacet()->g1(w, m) : (m.z > 0 ? 1.0 : 0.0);
  }
  double width() const override { return b_.microfacet()->width(); }
  Vec2<double> widths() const override { return b_.microfacet()->widths(); }

 private:
  bool break_d_;
};

/// Smith's Lambda(w) x (1 + height b(theta_w)), b a raised-cosine bump of full width at half
/// maximum `fwhm` degrees centred on `centre` degrees (0 outside centre +- fwhm): G1 = 1 /
/// (1 + Lambda) of every other theta, D and eval() unchanged. With `on_g1` the bump scales G1
/// itself instead. A smooth, narrow defect of the masking term at one band of angles.
class LambdaBump : public Forwarding, public MicrofacetView {
 public:
  LambdaBump(const Brdf& b, double centre, double fwhm, double height, bool on_g1 = false)
      : Forwarding(b), c_(centre), w_(fwhm), h_(height), on_g1_(on_g1) {}
  const MicrofacetView* microfacet() const override { return this; }
  double d(const Vec3<double>& m) const override { return b_.microfacet()->d(m); }
  double g1(const Vec3<double>& w, const Vec3<double>& m) const override {
    const double g = b_.microfacet()->g1(w, m);
    const double t = std::acos(std::min(1.0, std::abs(w.z))) * 180 / M_PI - c_;
    const double bump = std::abs(t) < w_ ? 0.5 * (1 + std::cos(M_PI * t / w_)) : 0.0;
    if (g <= 0 || bump == 0) return g;
    if (on_g1_) return g * (1 + h_ * bump);
    return 1 / (1 + (1 / g - 1) * (1 + h_ * bump));
  }
  double width() const override { return b_.microfacet()->width(); }
  Vec2<double> widths() const override { return b_.microfacet()->widths(); }
  double g1_tolerance() const override { return b_.microfacet()->g1_tolerance(); }

 private:
  double c_, w_, h_;
  bool on_g1_;
};

/// eval()'s specular part scaled by `factor` (a 2% low D in the fused Beckmann + V-cavity
/// path is factor 0.98) while the microfacet view (d, g1, composed) stays correct: a symmetric
/// defect that lowers f, which reciprocity, energy and the quadrature checks cannot see.
class SpecularScaled : public Forwarding {
 public:
  SpecularScaled(const AnalyticBrdf& b, double factor) : Forwarding(b), a_(b), factor_(factor) {}
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    const Rgb<double> f = a_.eval(wi, wo);
    if (!(wi.z > 0 && wo.z > 0)) return f;
    const Rgb<double> diffuse = a_.material().params.kd * (1 / M_PI);
    return diffuse + (f - diffuse) * factor_;
  }
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    BrdfSample s = a_.sample(wo, u);  // the weight from this eval(), as AnalyticBrdf builds it
    if (s.valid) s.weight = eval(s.wi, wo) * (s.wi.z / s.pdf);
    return s;
  }

 private:
  const AnalyticBrdf& a_;
  double factor_;
};

/// A reciprocal, non-negative BRDF whose reflected energy is exactly `energy` for every
/// incidence, with a sampling weight that varies (so its Monte Carlo sigma is not 0):
///   f = (energy / pi) (1 + b P(wi) P(wo)),  P(w) = [w.z > 1/2] - 3/4,
/// where the integral of P(w) cos over the hemisphere is 0 (the cap z > 1/2 holds 3/4 of
/// the projected solid angle), so the b term integrates to 0. Sampled by the default
/// cosine-weighted sampler; the discontinuity at z = 1/2 keeps the QMC error from vanishing.
class KnownEnergy : public Brdf {
 public:
  explicit KnownEnergy(double energy, double b = 4) : e_(energy), b_(b) {}
  std::string name() const override { return "known_energy"; }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    if (!(wi.z > 0 && wo.z > 0)) return Rgb<double>(0);
    auto p = [](const Vec3<double>& w) { return (w.z > 0.5 ? 1.0 : 0.0) - 0.75; };
    return Rgb<double>(e_ / M_PI * (1 + b_ * p(wi) * p(wo)));
  }

 private:
  double e_, b_;
};

/// An anisotropic material seen in a tangent frame rotated by `angle` about n: it keeps the
/// half-turn symmetry phi -> phi + pi but breaks the mirror y -> -y.
class RotatedFrame : public Forwarding {
 public:
  RotatedFrame(const Brdf& b, double angle)
      : Forwarding(b), c_(std::cos(angle)), s_(std::sin(angle)) {}
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    return b_.eval(r(wi), r(wo));
  }

 private:
  Vec3<double> r(const Vec3<double>& w) const {
    return {c_ * w.x - s_ * w.y, s_ * w.x + c_ * w.y, w.z};
  }
  double c_, s_;
};

/// f x (1 + eps (wi.x + wo.x)): reciprocal, keeps the mirror y -> -y, breaks phi -> phi + pi.
class OddInX : public Forwarding {
 public:
  OddInX(const Brdf& b, double eps) : Forwarding(b), eps_(eps) {}
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    return b_.eval(wi, wo) * (1 + eps_ * (wi.x + wo.x));
  }

 private:
  double eps_;
};

/// Draws from `sampler` but reports the density of `claimed` (e.g. a sampler at 1.1 alpha
/// whose pdf() still uses alpha): a shape defect that integrates to 1.
class SampledFrom : public Forwarding {
 public:
  SampledFrom(const Brdf& claimed, const Brdf& sampler) : Forwarding(claimed), sampler_(sampler) {}
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    BrdfSample s = sampler_.sample(wo, u);
    if (!s.valid) return s;
    s.pdf = b_.pdf(wo, s.wi);
    s.valid = s.pdf > 0;
    s.weight = s.valid ? b_.eval(s.wi, wo) * (s.wi.z / s.pdf) : Rgb<double>(0);
    return s;
  }

 private:
  const Brdf& sampler_;
};

/// pdf() x (1 + delta) on one side of the plane of incidence and x (1 - delta) on the other
/// (a Jacobian wrong on one side of the lobe); the sampler is unchanged. For an isotropic
/// lobe both sides hold the same mass, so the claimed pdf still integrates to 1.
class SkewedPdf : public Forwarding {
 public:
  SkewedPdf(const Brdf& b, double delta) : Forwarding(b), delta_(delta) {}
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override {
    return b_.pdf(wo, wi) * factor(wo, wi);
  }
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    BrdfSample s = b_.sample(wo, u);
    if (!s.valid) return s;
    s.pdf *= factor(wo, s.wi);
    s.weight /= factor(wo, s.wi);
    return s;
  }

 private:
  double factor(const Vec3<double>& wo, const Vec3<double>& wi) const {
    return wo.x * wi.y - wo.y * wi.x > 0 ? 1 + delta_ : 1 - delta_;
  }
  double delta_;
};

// f x g(wi, wo): one-parameter defects for the deterministic checks.
class Factor : public Forwarding {
 public:
  Factor(const Brdf& b, std::function<double(const Vec3<double>&, const Vec3<double>&)> g)
      : Forwarding(b), g_(std::move(g)) {}
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    return b_.eval(wi, wo) * g_(wi, wo);
  }

 private:
  std::function<double(const Vec3<double>&, const Vec3<double>&)> g_;
};

// The microfacet view with D x (1 + dd) and G1 x (1 - dg); eval() unchanged.
class ScaledView : public Forwarding, public MicrofacetView {
 public:
  ScaledView(const Brdf& b, double dd, double dg) : Forwarding(b), dd_(dd), dg_(dg) {}
  const MicrofacetView* microfacet() const override { return this; }
  double d(const Vec3<double>& m) const override { return b_.microfacet()->d(m) * (1 + dd_); }
  double g1(const Vec3<double>& w, const Vec3<double>& m) const override {
    return b_.microfacet()->g1(w, m) * (1 - dg_);
  }
  double width() const override { return b_.microfacet()->width(); }
  Vec2<double> widths() const override { return b_.microfacet()->widths(); }

 private:
  double dd_, dg_;
};

/// sample()'s weight x (1 + d); pdf and eval unchanged.
class WeightScaled : public Forwarding {
 public:
  WeightScaled(const Brdf& b, double d) : Forwarding(b), d_(d) {}
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    BrdfSample s = b_.sample(wo, u);
    s.weight *= 1 + d_;
    return s;
  }

 private:
  double d_;
};

}  // namespace brdfkit::test_support
