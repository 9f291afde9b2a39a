// brdfkit::fresnel_schlick (fresnel/schlick.hpp), Schlick 1994, eq. 24
// needs: bk_one_minus_pow5
vec3 bk_fresnel_schlick(float cos_theta, vec3 f0) {
  return f0 + (vec3(1.0) - f0) * bk_one_minus_pow5(cos_theta);
}
