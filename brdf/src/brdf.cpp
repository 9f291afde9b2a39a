#include "brdfkit/brdf/brdf.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "brdfkit/brdf/lambert.hpp"

namespace brdfkit {

BrdfSample Brdf::cosine_sample_direction(const Vec3<double>& wo, const Vec2<double>& u) {
  BrdfSample s;
  s.wi = sample_cosine_hemisphere(u);
  s.pdf = cosine_hemisphere_pdf(s.wi);
  s.valid = s.pdf > 0 && wo.z > 0;
  return s;
}

BrdfSample Brdf::sample(const Vec3<double>& wo, const Vec2<double>& u) const {
  BrdfSample s = cosine_sample_direction(wo, u);
  if (s.valid) s.weight = eval(s.wi, wo) * (s.wi.z / s.pdf);
  return s;
}

Rgb<double> MicrofacetView::composed(const Vec3<double>&, const Vec3<double>&) const {
  return Rgb<double>(std::numeric_limits<double>::quiet_NaN());
}

Rgb<double> Brdf::composition(const Vec3<double>& wi, const Vec3<double>& wo) const {
  const MicrofacetView* m = microfacet();
  return m ? m->composed(wi, wo) : Rgb<double>(std::numeric_limits<double>::quiet_NaN());
}

double composition_condition(const Brdf& f, const Vec3<double>& wi, const Vec3<double>& wo) {
  constexpr double h = 1e-7;
  const Rgb<double> b = f.composition(wi, wo);
  Rgb<double> k(0);
  for (int j = 0; j < 6; ++j) {
    Vec3<double> pi = wi, po = wo;
    (j < 3 ? pi[j] : po[j - 3]) *= 1 + h;
    const Rgb<double> bp = f.composition(pi, po);
    for (int c = 0; c < 3; ++c)
      if (b[c] > 0) k[c] += std::abs(bp[c] - b[c]) / (b[c] * h);
  }
  double kappa = 0;
  for (int c = 0; c < 3; ++c)
    if (b[c] > 0) kappa = std::max(kappa, k[c] + std::abs(std::log(b[c])));
  return kappa;
}

double Brdf::pdf(const Vec3<double>& /*wo*/, const Vec3<double>& wi) const {
  return cosine_hemisphere_pdf(wi);
}

}  // namespace brdfkit
