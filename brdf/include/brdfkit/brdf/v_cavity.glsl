// brdfkit::v_cavity_g (brdf/v_cavity.hpp), Cook & Torrance 1982: min(1, Gs, Gm)
float bk_v_cavity_g(vec3 wi, vec3 wo, vec3 h) {
  float vh = 0.5 * (dot(wo, h) + dot(wi, h));
  float cmin = min(wi.z, wo.z);
  bool front = min(min(vh, cmin), h.z) > 0.0;
  float g = 2.0 * h.z * cmin / (front ? vh : 1.0);
  return front ? min(1.0, g) : 0.0;
}
