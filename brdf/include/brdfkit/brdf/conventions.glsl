// brdfkit::half_vector (brdf/conventions.hpp): cos_d = |wi + wo| / 2 keeps f reciprocal bit for bit
struct bk_half_vector_t {
  vec3 h;
  float cos_i;
  float cos_o;
  float cos_d;
  bool valid;
};
bk_half_vector_t bk_half_vector(vec3 wi, vec3 wo) {
  bk_half_vector_t g;
  g.cos_i = wi.z;
  g.cos_o = wo.z;
  g.valid = min(wi.z, wo.z) > 0.0;
  vec3 s = wi + wo;
  float len2 = dot(s, s);
  float inv = 1.0 / sqrt(g.valid ? len2 : 1.0);
  g.h = g.valid ? s * inv : vec3(0.0, 0.0, 1.0);
  g.cos_d = g.valid ? 0.5 * sqrt(len2) : 0.0;
  return g;
}
