// brdfkit::fresnel_f82_tint (fresnel/f82_tint.hpp), OpenPBR's F82-tint: Schlick's curve less
// a mu (1 - mu)^6, with a set so that F(1/7) = tint x Schlick's F(1/7)
vec3 bk_fresnel_f82_tint(float cos_theta, vec3 f0, vec3 tint) {
  float m = clamp(1.0 - cos_theta, 0.0, 1.0);
  float m2 = m * m;
  float m5 = m2 * m2 * m;
  vec3 a = (f0 + (vec3(1.0) - f0) * 0.462664366) * (vec3(1.0) - tint) * 17.6513846;
  return f0 + (vec3(1.0) - f0) * m5 - a * ((1.0 - m) * m5 * m);
}
