// Deliberately broken BRDFs: each property check must reject one of these.
#pragma once

#include <limits>

#include "brdfkit/brdf/analytic_brdf.hpp"

namespace brdfkit::test_support {

inline Material material(const std::string& json) { return parse_material(json, "test.json"); }

/// Forwards everything to a real BRDF; subclasses break one thing.
class Forwarding : public Brdf {
 public:
  explicit Forwarding(const Brdf& b) : b_(b) {}
  std::string name() const override { return "mutant of " + b_.name(); }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override { return b_.eval(wi, wo); }
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override { return b_.sample(wo, u); }
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override { return b_.pdf(wo, wi); }
  const MicrofacetView* microfacet() const override { return b_.microfacet(); }
  bool claims_isotropy() const override { return b_.claims_isotropy(); }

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
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override { return 1.05 * b_.pdf(wo, wi); }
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
  double d(const Vec3<double>& m) const override { return b_.microfacet()->d(m) * (break_d_ ? M_PI : 1.0); }
  double g1(const Vec3<double>& w, const Vec3<double>& m) const override {
    return break_d_ ? b_.microfacet()->g1(w, m) : (m.z > 0 ? 1.0 : 0.0);
  }
  double width() const override { return b_.microfacet()->width(); }

 private:
  bool break_d_;
};

}  // namespace brdfkit::test_support
