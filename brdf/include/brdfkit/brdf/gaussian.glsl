// brdfkit::theta_of (brdf/gaussian.hpp): atan2(|n x h|, n.h), exact near the normal. The
// driver's atan is not used: llvmpipe's is good to about 1e-6, which exp(-(theta/alpha)^2) turns
// into 2e-5 of D at theta = 3 alpha. Two half-angle steps tan(x/2) = t / (1 + sqrt(1 + t^2))
// bring t below tan(pi/16) = 0.199, where the odd series to t^11 is exact to float rounding.
float bk_theta_of(vec3 h) {
  float s = sqrt(h.x * h.x + h.y * h.y);
  float c = max(h.z, 0.0);
  bool swap = s > c;
  float den = swap ? s : c;
  float t = (swap ? c : s) / (den > 0.0 ? den : 1.0);
  t = t / (1.0 + sqrt(1.0 + t * t));
  t = t / (1.0 + sqrt(1.0 + t * t));
  float t2 = t * t;
  float a = 4.0 * t * (1.0 + t2 * (-0.333333333 + t2 * (0.2 + t2 * (-0.142857143 + t2 * (0.111111111 + t2 * -0.0909090909)))));
  return swap ? 1.57079633 - a : a;
}

// brdfkit::gaussian_d (brdf/gaussian.hpp): the course notes' k exp(-(theta_h / alpha)^2)
// needs: bk_theta_of
float bk_gaussian_d(vec3 h, float alpha, float k) {
  float t = bk_theta_of(h) / alpha;
  return h.z > 0.0 ? k * exp(-t * t) : 0.0;
}
