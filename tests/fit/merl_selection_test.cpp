// Merl::to_table with a cut-off (the CLI's MERL path) must hold exactly the samples that
// fit::select_samples keeps of the full table, in the same order, bit for bit, weights included
// once both are normalised; at every cut-off the CLI accepts, on a table with missing bins.
#include <gtest/gtest.h>

#include <random>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/measured/merl.hpp"

namespace {

using namespace brdfkit;

TEST(MerlCutoffTable, HoldsTheSamplesSelectSamplesKeeps) {
  measured::Merl m;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < measured::kMerlSize; ++i) {
    if (u(rng) < 0.1) continue;  // a tenth of the bins missing, as a default Merl has them
    m.set(i, Rgb<double>(u(rng), u(rng), u(rng)));
  }
  const measured::Table all = m.to_table("random");
  for (double cutoff : {80.0, 90.0, 45.0, 1.0}) {
    const measured::Table want = fit::select_samples(all, cutoff);
    measured::Table got = m.to_table("random", cutoff);
    EXPECT_EQ(got.samples.size(), want.samples.size()) << cutoff;
    fit::select_samples_in_place(got, cutoff);  // normalises the weights; drops nothing
    ASSERT_EQ(got.samples.size(), want.samples.size()) << cutoff;
    std::size_t off = 0;
    for (std::size_t i = 0; i < got.samples.size(); ++i) {
      const measured::Sample &g = got.samples[i], &w = want.samples[i];
      off += !(g.wi == w.wi && g.wo == w.wo && g.value == w.value && g.valid == w.valid &&
               g.weight == w.weight);
    }
    EXPECT_EQ(off, 0u) << "samples that differ at cut-off " << cutoff;
    EXPECT_EQ(got.format, "merl");
  }
  EXPECT_THROW(m.to_table("random", 91), std::invalid_argument);
  EXPECT_THROW(m.to_table("random", std::nan("")), std::invalid_argument);
}

}  // namespace
