#include "brdfkit/montecarlo/quadrature.hpp"

#include <gtest/gtest.h>

#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/brdf/lambert.hpp"
#include "brdfkit/montecarlo/integrate.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::montecarlo;

TEST(SquareQuadrature, IntegratesSmoothFunctionsToRounding) {
  const Estimate e =
      square_quadrature([](const Vec2<double>& u) { return std::exp(u.x) * std::cos(u.y); }, 32);
  EXPECT_NEAR(e.value, (M_E - 1) * std::sin(1.0), 1e-14);
  EXPECT_LT(e.std_error, 1e-12);
}

TEST(SquareQuadrature, CosineMappedLambertIsExact) {
  // integral over the hemisphere of cos / pi = 1, through the cosine map: g = f / pdf = 1
  const Estimate e = square_quadrature(
      [](const Vec2<double>& u) {
        const Vec3<double> w = sample_cosine_hemisphere(u);
        return w.z > 0 ? (w.z / M_PI) / cosine_hemisphere_pdf(w) : 0.0;
      },
      16);
  EXPECT_NEAR(e.value, 1.0, 1e-14);
}

TEST(PoleQuadrature, ResolvesNarrowAndWideBeckmannLobes) {
  for (double alpha : {1e-4, 1e-3, 0.01, 0.3, 3.0, 30.0}) {
    const RgbEstimate e = pole_quadrature(
        [&](const Vec3<double>& h) { return Rgb<double>(beckmann_d(h, alpha, alpha) * h.z); },
        alpha);
    EXPECT_NEAR(e.value.x, 1.0, 1e-8) << alpha;
    EXPECT_LT(e.std_error.x, 1e-7) << alpha;
  }
}

}  // namespace
