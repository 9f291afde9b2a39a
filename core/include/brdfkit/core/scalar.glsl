// brdfkit::core::one_minus_pow5 (scalar.hpp): (1 - c)^5 by multiplication, 1 - c in [0, 1] (no pow)
float bk_one_minus_pow5(float c) {
  float m = clamp(1.0 - c, 0.0, 1.0);
  float m2 = m * m;
  return m2 * m2 * m;
}
