// brdfkit::fresnel_conductor (fresnel/conductor.hpp): complex index in real arithmetic, no cancellation;
// a and b^2 as the C++ derives them, with its divisions, which need no float range test here
float bk_fresnel_conductor(float cos_theta_i, float eta, float k) {
  float c = clamp(cos_theta_i, 0.0, 1.0);
  float c2 = c * c;
  float s2 = (1.0 - c) * (1.0 + c);
  float t0 = eta * eta - k * k - s2;
  float ek = eta * k;
  float norm = sqrt(t0 * t0 + 4.0 * ek * ek);
  bool re_pos = t0 >= 0.0;
  float big = 0.5 * (norm + (re_pos ? t0 : -t0));
  float small_ = big > 0.0 ? ek * ek / big : 0.0;
  float a2 = re_pos ? big : small_;
  float b2 = re_pos ? small_ : big;
  float a = a2 > 0.0 ? sqrt(a2) : 0.0;
  float rs_num = (a - c) * (a - c) + b2;
  float rs_den = (a + c) * (a + c) + b2;
  float ac = a * c;
  float rp_num = (ac - s2) * (ac - s2) + b2 * c2;
  float rp_den = (ac + s2) * (ac + s2) + b2 * c2;
  bool ok = min(rs_den, rp_den) > 0.0;
  float rs = rs_num / (ok ? rs_den : 1.0);
  float rp = rs * rp_num / (ok ? rp_den : 1.0);
  return ok ? 0.5 * (rs + rp) : 0.0;
}
vec3 bk_fresnel_conductor(float cos_theta_i, vec3 eta, vec3 k) {
  return vec3(bk_fresnel_conductor(cos_theta_i, eta.x, k.x), bk_fresnel_conductor(cos_theta_i, eta.y, k.y),
              bk_fresnel_conductor(cos_theta_i, eta.z, k.z));
}
