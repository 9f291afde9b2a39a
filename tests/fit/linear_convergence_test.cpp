// LinearConvergence (fit/linear_convergence.hpp) driven with made-up paths, as Ceres would drive it
// with update_state_every_iteration: the callback reads the parameter block after each iteration.
// It must end a path whose steps shrink by a steady ratio along one direction, with the limit of
// the geometric series, and leave every other path alone.
#include "brdfkit/fit/linear_convergence.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

namespace {

using brdfkit::fit::LinearConvergence;

constexpr int kN = 3;

struct Outcome {
  int ended_at = -1;  ///< the iteration whose callback ended the solve, -1 if none did
  std::vector<double> limit;
};

/// Feeds the points of `path` (successful steps unless `failed[k]`) to a fresh callback.
Outcome drive(const std::vector<std::array<double, kN>>& path,
              const std::vector<bool>& failed = {}) {
  std::array<double, kN> x = path[0];
  LinearConvergence lc(x.data(), kN);
  Outcome r;
  for (std::size_t k = 0; k < path.size(); ++k) {
    x = path[k];
    ceres::IterationSummary it;
    it.iteration = static_cast<int>(k);
    it.step_is_successful = k >= failed.size() || !failed[k];
    if (lc(it) == ceres::SOLVER_TERMINATE_SUCCESSFULLY) {
      r.ended_at = static_cast<int>(k);
      r.limit = lc.limit;
      return r;
    }
  }
  return r;
}

const std::array<double, kN> kStar = {0.3, -1.2, 2.0}, kDir = {0.6, 0.0, -0.8};

/// A path of steps along -d whose lengths are 1, r_0, r_0 r_1, ... (ratios r), from
/// x* + d / (1 - r_0): with every r_k = q, its limit is x*. `turn` rotates each step by that
/// angle (radians, about the axis normal to d and y) from the one before.
std::vector<std::array<double, kN>> path_of(const std::vector<double>& ratios, double turn = 0) {
  std::array<double, kN> x;
  for (int i = 0; i < kN; ++i) x[i] = kStar[i] + kDir[i] / (1 - ratios[0]);
  std::vector<std::array<double, kN>> p{x};
  double len = 1, angle = 0;
  for (std::size_t k = 0; k <= ratios.size(); ++k) {
    const double c = std::cos(angle), s = std::sin(angle);
    const std::array<double, kN> d = {c * kDir[0] + s * kDir[2], kDir[1],
                                      -s * kDir[0] + c * kDir[2]};
    for (int i = 0; i < kN; ++i) x[i] -= len * d[i];
    p.push_back(x);
    if (k < ratios.size()) len *= ratios[k];
    angle += turn;
  }
  return p;
}

TEST(LinearConvergence, EndsAGeometricPathAtItsLimit) {
  // the lacquer's ratio: each step 0.64 of the one before
  const Outcome r = drive(path_of({0.64, 0.64, 0.64, 0.64}));
  ASSERT_EQ(r.ended_at, 3) << "three steps (four points) show the ratio twice";
  // the limit is x* itself (a formula with 1 / (1 - q) instead of q / (1 - q) overshoots by the
  // last step, 0.64^2 = 0.41 of the first)
  for (int i = 0; i < kN; ++i) EXPECT_NEAR(r.limit[i], kStar[i], 1e-12) << i;
}

TEST(LinearConvergence, FailedStepsAreNotPartOfThePath) {
  // Ceres reports a rejected step with the parameters where they were: the path is the same
  std::vector<std::array<double, kN>> p = path_of({0.64, 0.64});
  p.insert(p.begin() + 2, p[1]);
  const Outcome r = drive(p, {false, false, true, false, false});
  ASSERT_EQ(r.ended_at, 4);
  for (int i = 0; i < kN; ++i) EXPECT_NEAR(r.limit[i], kStar[i], 1e-12) << i;
}

TEST(LinearConvergence, TheRatioMustBeSteadyToFivePercent) {
  // 0.60 then 0.624 (4% apart) is steady; 0.60 then 0.64 (6.3%) is not, and no later pair is
  EXPECT_EQ(drive(path_of({0.6, 0.624})).ended_at, 3);
  EXPECT_EQ(drive(path_of({0.6, 0.64, 0.68, 0.72, 0.76})).ended_at, -1);
  // the first pair is compared too: 0.5 then steady 0.64 ends one point later, not at once
  EXPECT_EQ(drive(path_of({0.5, 0.64, 0.64})).ended_at, 4);
}

TEST(LinearConvergence, TheStepsMustKeepTheirDirection) {
  // a steady ratio along a turning path is not a line search's crawl: cosine 0.9950 (5.7 deg
  // per step) still passes 0.99, cosine 0.9848 (10 deg) does not
  EXPECT_EQ(drive(path_of({0.64, 0.64}, 0.1)).ended_at, 3);
  EXPECT_EQ(drive(path_of({0.64, 0.64, 0.64, 0.64, 0.64}, 10 * M_PI / 180)).ended_at, -1);
}

TEST(LinearConvergence, LeavesFastAndVerySlowConvergenceAlone) {
  // q <= 0.2: the solver converges on its own; q >= 0.9: q / (1 - q) >= 9 steps ahead, too far
  // to trust
  EXPECT_EQ(drive(path_of(std::vector<double>(8, 0.15))).ended_at, -1);
  EXPECT_EQ(drive(path_of(std::vector<double>(8, 0.92))).ended_at, -1);
  EXPECT_EQ(drive(path_of(std::vector<double>(8, 0.85))).ended_at, 3);
  // a path that stands still has no ratio
  EXPECT_EQ(drive(std::vector<std::array<double, kN>>(6, kStar)).ended_at, -1);
}

}  // namespace
