// Fits to data no one here wrote: the Cornell ASTM measurements (glossy materials a
// Cook-Torrance model should explain) and the CEA retro-reflective tapes (which it cannot).
#include <gtest/gtest.h>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/measured/formats.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

std::string data(const std::string& f) {
  return std::string(BRDFKIT_DATA_DIR) + "/measured/" + f;
}

TEST(FitRealData, CornellFitsAgreeAcrossStartsAndBeatLambert) {
  for (const char* f : {"acryl_blue.astm", "cayman.astm"}) {
    const measured::Table t = measured::read_table(data(f));
    FitOptions o;
    o.starts = 4;
    const FitResult r = fit::fit(t, default_template("cook-torrance"), o);
    // Starts that reach the best cost converge to the same alpha, within 5% (0.05 in log alpha).
    // (Not within its 1-sigma: on these sparse grids a few peak samples carry alpha, and the
    // leverage-corrected sigma of log alpha is 0.5-1.4, which would make the check empty.)
    double best = 1e300;
    for (const auto& s : r.starts) best = std::min(best, s.cost);
    int at_best = 0;
    for (const auto& s : r.starts)
      if (s.cost <= best * (1 + 1e-6)) {
        ++at_best;
        EXPECT_NEAR(s.params[6], std::log(r.material.params.alpha_x), 0.05) << f;
      }
    EXPECT_GE(at_best, 2) << f << ": fewer than two starts reach the same minimum";
    // Stated margin: Cook-Torrance's log loss is at most half of a Lambert-only fit's.
    EXPECT_LT(r.gain_over_lambert, 0.5) << f;
    // (their grade, on the whole lobe, is in quality_test.cpp: the peak is right, the rest not)
  }
}

TEST(FitRealData, RetroReflectorsAreReportedAsPoorFits) {
  for (const char* f : {"retro-gray-tape.dat", "retro-3M-jaune.dat"}) {
    const measured::Table t = measured::read_table(data(f));
    FitOptions o;
    o.starts = 2;
    const FitResult r = fit::fit(t, default_template("cook-torrance"), o);
    EXPECT_EQ(r.quality, "poor") << f << " relative RMSE " << r.metrics.rel_rmse;
    EXPECT_GT(r.gain_over_lambert, 0.7) << f << ": barely better than Lambert";
  }
}

}  // namespace
