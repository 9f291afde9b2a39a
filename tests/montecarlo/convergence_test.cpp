// Convergence rates of the point sets, measured: RMSE over 32 randomisations at N = 2^k on a
// smooth integrand over the square, slope fitted over N >= 256.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

#include "brdfkit/montecarlo/random.hpp"

namespace {

using namespace brdfkit::montecarlo;

// Two smooth integrands over the sampling square:
//  * the Lambertian albedo under the uniform hemisphere map (cos / pi over pdf 1 / 2pi = 2 u1),
//    the smooth baseline of performance.md §1.2;
//  * a non-separable one, u1 exp(-u1) (1 + 0.5 sin^2(2 pi u2)) (periodic in u2).
double lambert_uniform(const brdfkit::Vec2<double>& u) {
  return 2 * u.x;
}
double nonseparable(const brdfkit::Vec2<double>& u) {
  const double s = std::sin(2 * M_PI * u.y);
  return u.x * std::exp(-u.x) * (1 + 0.5 * s * s);
}

struct Rate {
  double slope, rmse_4096;
};

Rate measure(PointSet kind, double (*f)(const brdfkit::Vec2<double>&), double exact) {
  std::vector<double> lx, ly;
  double at4096 = 0;
  for (int k = 6; k <= 14; ++k) {
    const std::size_t n = std::size_t{1} << k;
    double se = 0;
    const int reps = 64;
    for (int r = 0; r < reps; ++r) {
      const auto pts = generate_points(kind, n, derive_seed(1234, static_cast<std::uint64_t>(r)));
      double s = 0;
      for (const auto& u : pts) s += f(u);
      se += (s / n - exact) * (s / n - exact);
    }
    const double rmse = std::sqrt(se / reps);
    if (n == 4096) at4096 = rmse;
    if (n >= 256) {
      lx.push_back(std::log(static_cast<double>(n)));
      ly.push_back(std::log(rmse));
    }
  }
  const double mx = std::accumulate(lx.begin(), lx.end(), 0.0) / lx.size();
  const double my = std::accumulate(ly.begin(), ly.end(), 0.0) / ly.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < lx.size(); ++i)
    sxy += (lx[i] - mx) * (ly[i] - my), sxx += (lx[i] - mx) * (lx[i] - mx);
  return {sxy / sxx, at4096};
}

TEST(Convergence, OwenSobolIsNearNToTheMinusThreeHalves) {
  const Rate owen = measure(PointSet::sobol_owen, lambert_uniform, 1.0);
  const Rate rnd = measure(PointSet::random, lambert_uniform, 1.0);
  const Rate strat = measure(PointSet::stratified, lambert_uniform, 1.0);
  std::printf(
      "lambert: slopes random %.3f, stratified %.3f, owen-sobol %.3f; RMSE at 4096 %.3g / %.3g / "
      "%.3g\n",
      rnd.slope, strat.slope, owen.slope, rnd.rmse_4096, strat.rmse_4096, owen.rmse_4096);
  EXPECT_LE(owen.slope, -1.4);
  EXPECT_GE(rnd.rmse_4096 / owen.rmse_4096, 1000.0);
  EXPECT_NEAR(rnd.slope, -0.5, 0.1);
  EXPECT_NEAR(strat.slope, -1.0,
              0.1);  // a 64 x 64 jittered grid: its 1-D projection has only 64 strata
}

TEST(Convergence, OwenSobolOnANonSeparableSmoothIntegrand) {
  const double exact = (1 - 2 / M_E) * 1.25;
  const Rate owen = measure(PointSet::sobol_owen, nonseparable, exact);
  const Rate rnd = measure(PointSet::random, nonseparable, exact);
  const Rate strat = measure(PointSet::stratified, nonseparable, exact);
  std::printf(
      "non-separable: slopes random %.3f, stratified %.3f, owen-sobol %.3f; RMSE at 4096 %.3g / "
      "%.3g / %.3g\n",
      rnd.slope, strat.slope, owen.slope, rnd.rmse_4096, strat.rmse_4096, owen.rmse_4096);
  EXPECT_LE(owen.slope, -1.35);
  EXPECT_GE(rnd.rmse_4096 / owen.rmse_4096, 500.0);
  EXPECT_NEAR(rnd.slope, -0.5, 0.1);
  EXPECT_NEAR(strat.slope, -1.0, 0.15);
}

}  // namespace
