// brdfkit::ggx_d (brdf/ggx.hpp), Walter et al. 2007, eq. 33; Heitz 2014, eq. 85 (anisotropic)
float bk_ggx_d(vec3 h, float alpha_x, float alpha_y) {
  float iax = 1.0 / alpha_x;
  float iay = 1.0 / alpha_y;
  float s = (h.x * iax) * (h.x * iax) + (h.y * iay) * (h.y * iay) + h.z * h.z;
  bool up = h.z > 0.0;
  float su = up ? s : 1.0;
  float d = (0.318309886 * iax * iay) / (su * su);
  return up ? d : 0.0;
}

// brdfkit::ggx_lambda (brdf/ggx.hpp), Heitz 2014, eq. 86, as t / (2 (1 + sqrt(1 + t)))
float bk_ggx_lambda(vec3 w, float alpha_x, float alpha_y) {
  float s2 = (alpha_x * w.x) * (alpha_x * w.x) + (alpha_y * w.y) * (alpha_y * w.y);
  bool above = w.z > 0.0;
  float t = s2 / (above ? max(w.z * w.z, 1.17549435e-38) : 1.0);
  float l = t / (2.0 * (1.0 + sqrt(1.0 + t)));
  return above ? l : 3.4028235e38;
}

// brdfkit::ggx_lambda (brdf/ggx.hpp) as a Smith Lambda
// needs: bk_ggx_lambda
float bk_smith_lambda_ggx(vec3 w, float alpha_x, float alpha_y) {
  return bk_ggx_lambda(w, alpha_x, alpha_y);
}
