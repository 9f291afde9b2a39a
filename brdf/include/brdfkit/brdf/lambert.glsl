// brdfkit::lambert (brdf/lambert.hpp)
vec3 bk_lambert(vec3 kd, vec3 wi, vec3 wo) {
  return min(wi.z, wo.z) > 0.0 ? kd * 0.318309886 : vec3(0.0);
}
