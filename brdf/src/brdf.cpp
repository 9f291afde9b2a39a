#include "brdfkit/brdf/brdf.hpp"

#include "brdfkit/brdf/lambert.hpp"

namespace brdfkit {

BrdfSample Brdf::sample(const Vec3<double>& wo, const Vec2<double>& u) const {
  BrdfSample s;
  s.wi = sample_cosine_hemisphere(u);
  s.pdf = cosine_hemisphere_pdf(s.wi);
  s.valid = s.pdf > 0 && wo.z > 0;
  if (s.valid) s.weight = eval(s.wi, wo) * (s.wi.z / s.pdf);
  return s;
}

double Brdf::pdf(const Vec3<double>& /*wo*/, const Vec3<double>& wi) const {
  return cosine_hemisphere_pdf(wi);
}

void Brdf::eval_many(std::span<const Vec3<double>> wi, std::span<const Vec3<double>> wo,
                     std::span<Rgb<double>> f) const {
  for (std::size_t i = 0; i < f.size(); ++i) f[i] = eval(wi[i], wo[i]);
}

}  // namespace brdfkit
