#include "brdfkit/montecarlo/random.hpp"

#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <set>

namespace {

using namespace brdfkit::montecarlo;

TEST(Sobol, FirstPointsOfBothDimensions) {
  const double k = 0x1.0p-32;
  const double d0[] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};
  // natural (not Gray-code) order: x_i = xor of the direction numbers 0.5, 0.75, 0.625 selected by
  // i's bits
  const double d1[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};
  for (std::uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_dim0(i) * k, d0[i]);
    EXPECT_EQ(sobol_dim1(i) * k, d1[i]);
  }
}

// Every elementary interval of size 2^-a x 2^-(m-a) holds exactly one of the 2^m points.
bool is_02_net(const std::vector<brdfkit::Vec2<double>>& pts, int m) {
  for (int a = 0; a <= m; ++a) {
    const int nx = 1 << a, ny = 1 << (m - a);
    std::set<long> cells;
    for (const auto& p : pts)
      cells.insert(static_cast<long>(p.x * nx) * ny + static_cast<long>(p.y * ny));
    if (cells.size() != pts.size()) return false;
  }
  return true;
}

TEST(OwenSobol, ScrambledPointsStayA02Net) {
  for (std::uint64_t seed : {1u, 2u, 99u})
    for (int m : {4, 8, 10}) {
      const auto pts = generate_points(PointSet::sobol_owen, std::size_t{1} << m, seed);
      EXPECT_TRUE(is_02_net(pts, m)) << "seed " << seed << " m " << m;
    }
  // Different seeds give different point sets.
  EXPECT_NE(generate_points(PointSet::sobol_owen, 16, 1)[3].x,
            generate_points(PointSet::sobol_owen, 16, 2)[3].x);
}

// The scramble runs on SIMD lanes (owen_lanes.cpp) with a scalar tail: every point, at sizes
// with and without a tail on every vector width, is owen_scramble() of the Gray-order Sobol
// point, bit for bit, on every Highway target this CPU has and owen_lanes.cpp compiles (it leaves
// out SSSE3 and AVX3_DL, whose dispatch slots are empty). Smallest defect caught: one flipped
// digit of one point.
TEST(OwenSobol, EveryPointIsTheScalarScrambleOfItsSobolPoint) {
  const double k = 0x1.0p-32;
  for (const std::int64_t target : hwy::SupportedAndGeneratedTargets()) {
    if (target & (HWY_SSSE3 | HWY_AVX3_DL)) continue;
    hwy::SetSupportedTargetsForTest(target);
    SCOPED_TRACE(hwy::TargetName(target));
    for (std::uint64_t seed : {1u, 7u})
      for (std::size_t n : {1u, 3u, 4u, 5u, 15u, 16u, 17u, 33u, 1000u}) {
        const auto pts = generate_points(PointSet::sobol_owen, n, seed);
        const std::uint64_t h = derive_seed(seed, 3);
        std::size_t wrong = 0;
        for (std::uint32_t i = 0; i < n; ++i) {
          const std::uint32_t g = i ^ (i >> 1);  // Gray-code order
          const double x = owen_scramble(sobol_dim0(g), static_cast<std::uint32_t>(h)) * k;
          const double y = owen_scramble(sobol_dim1(g), static_cast<std::uint32_t>(h >> 32)) * k;
          wrong += pts[i].x != x || pts[i].y != y;
        }
        EXPECT_EQ(wrong, 0u) << "seed " << seed << ", n " << n;
      }
  }
  hwy::SetSupportedTargetsForTest(0);
}

TEST(Stratified, OnePointPerCell) {
  const auto pts = generate_points(PointSet::stratified, 12, 5);  // 3 x 4 grid
  std::set<int> cells;
  for (const auto& p : pts) cells.insert(static_cast<int>(p.x * 3) * 4 + static_cast<int>(p.y * 4));
  EXPECT_EQ(cells.size(), 12u);
}

TEST(Pcg32, DeterministicAndInUnitInterval) {
  Pcg32 a(7), b(7);
  for (int i = 0; i < 1000; ++i) {
    const double x = a.next_double();
    EXPECT_EQ(x, b.next_double());
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
}

}  // namespace
