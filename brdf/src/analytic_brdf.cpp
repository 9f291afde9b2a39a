#include "brdfkit/brdf/analytic_brdf.hpp"

#include <algorithm>

namespace brdfkit {

// The samplers of each distribution entry (model.hpp) and their pdfs per solid angle of h are
// overloads on its tag in the distribution's header (sample_d, d_pdf, sample_visible,
// visible_pdf): one without them does not compile.

std::string to_string(SpecularSampling s) {
  switch (s) {
    case SpecularSampling::d:
      return "d";
    case SpecularSampling::visible:
      return "visible";
    default:
      return "automatic";
  }
}

AnalyticBrdf::AnalyticBrdf(Material m, SpecularSampling s) : material_(std::move(m)) {
  validate(material_);
  update_derived(material_.params);
  for (MaterialParams<double>& l : material_.lobes) update_derived(l);
  const MaterialParams<double>& p = material_.params;
  // automatic: per lobe, visible normals for Smith masking where the distribution has a sampler
  // of its own (its entry's visible_normals), D-sampling otherwise
  auto resolved = [s](const MaterialParams<double>& l) {
    if (s != SpecularSampling::automatic) return s;
    return !term(l.masking).smith || !term(l.distribution).visible_normals
               ? SpecularSampling::d
               : SpecularSampling::visible;
  };
  sampling_ = resolved(p);
  for (const MaterialParams<double>& l : lobes_of(material_)) lobe_sampling_.push_back(resolved(l));
  // the strategies' probabilities: the cosine lobe by max(kd), each specular lobe by its max(ks)
  double total = 0;
  if (p.model != Model::lambert) {
    for (const MaterialParams<double>& l : lobes_of(material_)) {
      const double ks = std::max({l.ks.x, l.ks.y, l.ks.z});
      p_lobe_.push_back(ks);
      total += ks;
    }
  }
  const double kd = std::max({p.kd.x, p.kd.y, p.kd.z});
  if (total > 0) {
    for (double& q : p_lobe_) q /= kd + total;
    p_spec_ = total / (kd + total);
  } else {
    p_lobe_.assign(p_lobe_.size(), 0.0);
    p_spec_ = 0;
  }
}

Rgb<double> AnalyticBrdf::eval(const Vec3<double>& wi, const Vec3<double>& wo) const {
  return eval_material(material_, wi, wo);
}

double AnalyticBrdf::d(const Vec3<double>& m) const {
  return microfacet_d(material_.params, m);
}

double AnalyticBrdf::g1(const Vec3<double>& w, const Vec3<double>& m) const {
  return microfacet_g1(material_.params, w, m);
}

double AnalyticBrdf::width() const {
  double w = std::min(material_.params.alpha_x, material_.params.alpha_y);
  for (const MaterialParams<double>& l : material_.lobes) w = std::min({w, l.alpha_x, l.alpha_y});
  return w;
}

double AnalyticBrdf::g1_tolerance() const {
  const MaterialParams<double>& p = material_.params;
  // the Smith form's own error against the exact Lambda (its entry's g1_error)
  return term(p.masking).smith && term(p.distribution).rational_lambda ? term(p.smith_form).g1_error
                                                                       : 0.0;
}

Rgb<double> AnalyticBrdf::composed(const Vec3<double>& wi, const Vec3<double>& wo) const {
  const MaterialParams<double>& p = material_.params;
  if (!(wi.z > 0 && wo.z > 0)) return Rgb<double>(0);
  const Vec3<double> diffuse = p.kd * core::kInvPi;
  if (p.model == Model::lambert) return diffuse;
  return diffuse + composed_lobe(p, wi, wo);
}

Rgb<double> AnalyticBrdf::composition(const Vec3<double>& wi, const Vec3<double>& wo) const {
  // a Lambert material has no microfacet view: no composition (the Brdf default, NaN)
  if (material_.params.model == Model::lambert) return Brdf::composition(wi, wo);
  Rgb<double> f = composed(wi, wo);
  if (!(wi.z > 0 && wo.z > 0)) return f;
  for (const MaterialParams<double>& l : material_.lobes) f += composed_lobe(l, wi, wo);
  return f;
}

Rgb<double> AnalyticBrdf::composed_lobe(const MaterialParams<double>& p, const Vec3<double>& wi,
                                        const Vec3<double>& wo) {
  Vec3<double> h = wi + wo;
  h /= std::sqrt(h.x * h.x + h.y * h.y + h.z * h.z);
  const double cos_d = wi.x * h.x + wi.y * h.y + wi.z * h.z;
  const double gi = microfacet_g1(p, wi, h), go = microfacet_g1(p, wo, h);
  const double g2 = visit(p.masking, [&](auto m) { return g_of_g1_term(m, gi, go); });
  const double denom = denominator_constant<double>(p.denominator) * wi.z * wo.z;
  return p.ks * fresnel_term(p, cos_d, wo.z) * (microfacet_d(p, h) * g2 / denom);
}

double AnalyticBrdf::specular_pdf(std::size_t i, const Vec3<double>& wo,
                                  const Vec3<double>& wi) const {
  const MaterialParams<double>& p = lobe(i);
  const SpecularSampling sampling = lobe_sampling_[i];
  if (wo.z <= 0 || wi.z <= 0) return 0;
  const HalfVector<double> g = half_vector(wi, wo);
  const double wo_h = wo.x * g.h.x + wo.y * g.h.y + wo.z * g.h.z;
  if (wo_h <= 0) return 0;
  // h's density, times the reflection map's Jacobian 1 / (4 wo.h)
  const double ph = visit(p.distribution, [&](auto d) {
    return sampling == SpecularSampling::visible ? visible_pdf(d, lobe_of(p), wo, g.h)
                                                 : d_pdf(d, lobe_of(p), g.h);
  });
  return ph / (4.0 * wo_h);
}

const MaterialParams<double>& AnalyticBrdf::lobe(std::size_t i) const {
  return i == 0 ? material_.params : material_.lobes[i - 1];
}

BrdfSample AnalyticBrdf::sample(const Vec3<double>& wo, const Vec2<double>& u) const {
  BrdfSample s = sample_direction(wo, u);
  if (s.valid) s.weight = eval(s.wi, wo) * (s.wi.z / s.pdf);
  return s;
}

BrdfSample AnalyticBrdf::sample_direction(const Vec3<double>& wo, const Vec2<double>& u_in) const {
  BrdfSample s;
  if (wo.z <= 0) return s;
  Vec2<double> u = u_in;
  if (u.x < p_spec_) {
    // the lobe whose interval of [0, p_spec) holds u.x, and u.x rescaled to [0, 1) within it
    std::size_t i = 0;
    double lo = 0;
    while (i + 1 < p_lobe_.size() && u.x >= lo + p_lobe_[i]) lo += p_lobe_[i++];
    // u.x in [sum of p_lobe_, p_spec) by rounding, with a last lobe of ks 0: take the last lobe
    // that has a probability
    while (i > 0 && !(p_lobe_[i] > 0)) lo -= p_lobe_[--i];
    u.x = std::clamp((u.x - lo) / p_lobe_[i], 0.0, std::nextafter(1.0, 0.0));
    const MaterialParams<double>& p = lobe(i);
    const Vec3<double> h = visit(p.distribution, [&](auto d) {
      return lobe_sampling_[i] == SpecularSampling::visible ? sample_visible(d, lobe_of(p), wo, u)
                                                            : sample_d(d, lobe_of(p), u);
    });
    s.wi = reflect_about(wo, h);
  } else {
    u.x = p_spec_ > 0 ? std::min((u.x - p_spec_) / (1 - p_spec_), std::nextafter(1.0, 0.0)) : u.x;
    s.wi = sample_cosine_hemisphere(u);
  }
  if (s.wi.z <= 0) return s;
  s.pdf = pdf(wo, s.wi);
  s.valid = s.pdf > 0;
  return s;
}

double AnalyticBrdf::pdf(const Vec3<double>& wo, const Vec3<double>& wi) const {
  if (wi.z <= 0 || wo.z <= 0) return 0;
  double q = (1 - p_spec_) * cosine_hemisphere_pdf(wi);
  for (std::size_t i = 0; i < p_lobe_.size(); ++i)
    if (p_lobe_[i] > 0) q += p_lobe_[i] * specular_pdf(i, wo, wi);
  return q;
}

}  // namespace brdfkit
