// brdfkit::fresnel_dielectric (fresnel/dielectric.hpp), Walter et al. 2007, eq. 22 (g form), either side
float bk_fresnel_dielectric(float cos_theta_i, float eta) {
  bool inside = cos_theta_i < 0.0;
  float c = min(inside ? -cos_theta_i : cos_theta_i, 1.0);
  float e = inside ? 1.0 / eta : eta;
  float e2m1 = (e - 1.0) * (e + 1.0);
  float g2 = e2m1 + c * c;
  bool tir = g2 < 0.0;
  float g = g2 > 0.0 ? sqrt(g2) : 0.0;
  float s = g + c;
  bool interface_ = s > 0.0;
  float s_safe = interface_ ? s : 1.0;
  float d = e2m1 / s_safe;
  float a = d / s_safe;
  float b = (c * s - 1.0) / (c * d + 1.0);
  float f = 0.5 * a * a * (1.0 + b * b);
  return tir ? 1.0 : (interface_ ? f : 0.0);
}
vec3 bk_fresnel_dielectric(float cos_theta_i, vec3 eta) {
  return vec3(bk_fresnel_dielectric(cos_theta_i, eta.x), bk_fresnel_dielectric(cos_theta_i, eta.y),
              bk_fresnel_dielectric(cos_theta_i, eta.z));
}
