// brdfkit::smith_g1 (brdf/smith.hpp): chi+(w.h) / (1 + Lambda(w))
// needs: bk_smith_lambda_FORM
float bk_smith_g1_FORM(vec3 w, vec3 h, float alpha_x, float alpha_y) {
  bool front = min(dot(w, h), w.z) > 0.0;
  float g = 1.0 / (1.0 + bk_smith_lambda_FORM(w, alpha_x, alpha_y));
  return front ? g : 0.0;
}

// brdfkit::smith_g_separable (brdf/smith.hpp): G1(wi) G1(wo)
// needs: bk_smith_g1_FORM
float bk_smith_g_separable_FORM(vec3 wi, vec3 wo, vec3 h, float alpha_x, float alpha_y) {
  return bk_smith_g1_FORM(wi, h, alpha_x, alpha_y) * bk_smith_g1_FORM(wo, h, alpha_x, alpha_y);
}

// brdfkit::smith_g_correlated (brdf/smith.hpp): 1 / (1 + (Lambda(wi) + Lambda(wo)))
// needs: bk_smith_lambda_FORM
float bk_smith_g_correlated_FORM(vec3 wi, vec3 wo, vec3 h, float alpha_x, float alpha_y) {
  bool front = min(min(dot(wi, h), dot(wo, h)), min(wi.z, wo.z)) > 0.0;
  float g = 1.0 / (1.0 + (bk_smith_lambda_FORM(wi, alpha_x, alpha_y) + bk_smith_lambda_FORM(wo, alpha_x, alpha_y)));
  return front ? g : 0.0;
}
