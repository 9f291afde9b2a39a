// brdfkit::beckmann_d (brdf/beckmann.hpp), Walter et al. 2007, eq. 25: tan^2 from the components,
// not from 1 - cos^2 (2e-3 relative error at alpha = 0.01 in fp32); 0 beyond exp(-80)
float bk_beckmann_d(vec3 h, float alpha_x, float alpha_y) {
  float iax = 1.0 / alpha_x;
  float iay = 1.0 / alpha_y;
  float s = (h.x * iax) * (h.x * iax) + (h.y * iay) * (h.y * iay);
  bool up = h.z > 0.0;
  float inv_hz2 = 1.0 / (up ? h.z * h.z : 1.0);
  float e = up ? s * inv_hz2 : 160.0;
  bool keep = e < 80.0;
  float d = exp(-(keep ? e : 0.0)) * (0.318309886 * iax * iay) * inv_hz2 * inv_hz2;
  return keep ? d : 0.0;
}

// brdfkit::beckmann_smith_a (brdf/beckmann.hpp): a = 1 / (alpha(phi) tan theta), floored at 1e-30
float bk_beckmann_smith_a(vec3 w, float alpha_x, float alpha_y) {
  float s2 = (alpha_x * w.x) * (alpha_x * w.x) + (alpha_y * w.y) * (alpha_y * w.y);
  bool along_normal = s2 <= 0.0;
  float a = max(w.z, 0.0) / sqrt(along_normal ? 1.0 : s2);
  return along_normal ? 3.4028235e38 : max(a, 1.0e-30);
}

// brdfkit::beckmann_lambda_exact_a (brdf/beckmann.hpp) in float, Heitz 2014, eq. 69, as
// exp(-a^2) h(a) / (2 sqrt(pi) a), h = 1 - sqrt(pi) a erfcx(a) = P(a) / Q(a) within 4.2e-9
float bk_beckmann_lambda_exact_a(float a) {
  bool tail = a > 8.0;
  bool horizon = a <= 1.0e-30;
  float as = tail ? 1.0 : a;
  float ae = max(as, 1.0e-18);
  float p = 1.0 + as * (0.956030155 + as * (0.467885589 + as * (0.126039458 + as * 0.0162305852)));
  float q = 1.0 + as * (2.72848370 + as * (3.30400407 + as * (2.29766368 + as * (0.983743580 +
      as * (0.252119320 + as * 0.0324601740)))));
  float l = exp(-ae * ae) * p / (3.5449077 * as * q);
  return tail ? 0.0 : (horizon ? 3.4028235e38 : l);
}

// brdfkit::beckmann_lambda_rational_a (brdf/beckmann.hpp), Walter et al. 2007, eq. 27
float bk_beckmann_lambda_rational_a(float a) {
  bool tail = a >= 1.6;
  float as = tail ? 1.0 : a;
  float l = (1.0 - 1.259 * as + 0.396 * as * as) / (3.535 * as + 2.181 * as * as);
  return tail ? 0.0 : max(l, 0.0);
}

// brdfkit::smith_lambda (brdf/smith.hpp), FORM form
// needs: bk_beckmann_smith_a bk_beckmann_lambda_FORM_a
float bk_smith_lambda_FORM(vec3 w, float alpha_x, float alpha_y) {
  return bk_beckmann_lambda_FORM_a(bk_beckmann_smith_a(w, alpha_x, alpha_y));
}
