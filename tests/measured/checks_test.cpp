#include "brdfkit/measured/checks.hpp"

#include <gtest/gtest.h>

#include "brdfkit/brdf/material.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "mutants.hpp"
#include "sanitized.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::measured;
using test_support::material;

const montecarlo::CheckResult& find(const montecarlo::CheckReport& r, const std::string& name) {
  for (const auto& c : r.checks)
    if (c.name == name) return c;
  throw std::runtime_error("no check " + name);
}

TEST(MeasuredChecks, EnergyFlagsTheIncidencesAboveOne) {
  const AnalyticBrdf bright(material(R"({"model":"lambert","kd":[1.1,0.5,0.5]})"));
  const AnalyticBrdf fine(material(R"({"model":"lambert","kd":[0.9,0.5,0.5]})"));
  GonioOptions o = parse_grid("astm-like");
  std::vector<IncidenceEnergy> rows;
  const auto bad = check_table(measure(bright, o, "bright"), TableCheckOptions{}, &rows);
  EXPECT_FALSE(find(bad, "energy").passed);
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& e : rows) {
    EXPECT_TRUE(e.above_one) << e.theta_deg;
    EXPECT_NEAR(e.energy.x, 1.1, 0.01);  // the Voronoi quadrature of a constant
  }
  EXPECT_TRUE(find(check_table(measure(fine, o, "fine"), TableCheckOptions{}), "energy").passed);
}

// An excess that lives in a glossy peak (alpha 0.3, ks 1.3: E ~ 1.2-1.3): the lower bound
// (each cell at sqrt(f x the least f of its 4 nearest neighbours)) still exceeds 1, where
// dropping the largest term used to excuse it. A physical lobe (alpha 0.4, ks 1) passes. A lobe the
// astm-like grid does not resolve (alpha 0.2, ks 1: its Voronoi sum is 1.35 at 80 deg, the
// true energy 0.93) is inconclusive, not a pass and not a fail.
TEST(MeasuredChecks, EnergyRejectsAnExcessInAGlossyPeak) {
  auto lobe = [](double alpha, double ks) {
    return AnalyticBrdf(material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":)" +
                                 std::to_string(alpha) +
                                 R"(,"masking":"v_cavity","fresnel":{"type":"none"},"kd":0,"ks":)" +
                                 std::to_string(ks) + "}"));
  };
  const GonioOptions o = parse_grid("astm-like");
  std::vector<IncidenceEnergy> rows;
  const auto bad = check_table(measure(lobe(0.3, 1.3), o, "bright"), TableCheckOptions{}, &rows);
  EXPECT_FALSE(find(bad, "energy").passed) << find(bad, "energy").detail;
  EXPECT_FALSE(find(bad, "energy").inconclusive);
  // the README's count: the bound exceeds 1 at 5 of the 8 incidences (noise-free, so exact)
  int above = 0;
  for (const auto& e : rows) above += e.above_one;
  EXPECT_EQ(rows.size(), 8u);
  EXPECT_EQ(above, 5);
  const auto good = check_table(measure(lobe(0.4, 1.0), o, "physical"), TableCheckOptions{});
  EXPECT_TRUE(find(good, "energy").passed) << find(good, "energy").detail;
  const auto narrow = check_table(measure(lobe(0.2, 1.0), o, "narrow"), TableCheckOptions{});
  EXPECT_TRUE(find(narrow, "energy").inconclusive) << find(narrow, "energy").detail;
}

TEST(MeasuredChecks, ReciprocityOnMatchedPairsRejectsTheNotesSchlick) {
  const std::string base =
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","kd":0.2,"fresnel":{"type":"schlick","f0":0.04,"cosine":)";
  const AnalyticBrdf notes(material(base + R"("n_dot_wo"}})")),
      physical(material(base + R"("h_dot_wi"}})"));
  const GonioOptions o = parse_grid("astm-like");
  const auto rn = check_table(measure(notes, o, "notes"), TableCheckOptions{});
  const auto rp = check_table(measure(physical, o, "physical"), TableCheckOptions{});
  EXPECT_FALSE(find(rn, "reciprocity").passed) << find(rn, "reciprocity").detail;
  EXPECT_TRUE(find(rp, "reciprocity").passed) << find(rp, "reciprocity").detail;
}

// Reciprocity with the noise taken from the data (issue 32, item 6): red plastic on the ASTM-like
// grid at 1% log-normal noise, made non-reciprocal by f x (1 + d (cos theta_i - cos theta_o)).
// d = 0.05 fails at every seed (the former rule, 3 sqrt(2) x an assumed 5% noise, passed it at
// 0.111 and failed only at d = 0.15); d = 0 passes at the stated rate; at 5% noise the test
// estimates the larger noise itself and d = 0 still passes at that rate.
struct ReciprocityRun {
  int failed = 0;
  double worst_p = 1;
};
ReciprocityRun reciprocity_over_seeds(double d, double noise, int seeds) {
  const AnalyticBrdf plastic(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/red_plastic.json"));
  const test_support::Factor bent(plastic, [d](const Vec3<double>& wi, const Vec3<double>& wo) {
    return 1 + d * (wi.z - wo.z);
  });
  ReciprocityRun run;
  for (int seed = 1; seed <= seeds; ++seed) {
    GonioOptions g = parse_grid("astm-like");
    g.noise = noise;
    g.seed = static_cast<std::uint64_t>(seed);
    const auto& r = find(check_table(measure(bent, g, "bent"), TableCheckOptions{}), "reciprocity");
    EXPECT_FALSE(r.skipped) << r.detail;
    run.failed += !r.passed;
    run.worst_p = std::min(run.worst_p, r.value);
  }
  return run;
}

TEST(MeasuredChecks, ReciprocityEstimatesItsNoiseFromThePairs) {
  // false alarms at d = 0: at significance 0.01 the count over 100 seeds is Binomial(100, <= 0.01)
  // (the test is exact for Gaussian noise, and conservative over the correlated channels); 5 or
  // more has probability 0.003 at the full rate. The sanitizer job (tests/common/sanitized.hpp)
  // runs seeds 1-25, at most 2.
  const int seeds = test_support::kSanitized ? 25 : 100, allowed = test_support::kSanitized ? 2 : 4;
  for (double noise : {0.01, 0.05}) {
    const ReciprocityRun null = reciprocity_over_seeds(0, noise, seeds);
    std::printf("reciprocity, d = 0, noise %.2f: %d false alarms in %d seeds\n", noise, null.failed,
                seeds);
    EXPECT_LE(null.failed, allowed) << noise;
  }
  const ReciprocityRun bent = reciprocity_over_seeds(0.05, 0.01, 10);
  std::printf("reciprocity, d = 0.05, noise 0.01: %d of 10 seeds fail (largest p %.3g)\n",
              bent.failed, bent.worst_p);
  EXPECT_EQ(bent.failed, 10);
  // the smallest defect: d = 0.005 at 1% noise fails at every seed of 10, a tenth of it at few
  const ReciprocityRun small = reciprocity_over_seeds(0.005, 0.01, 10),
                       tenth = reciprocity_over_seeds(0.0005, 0.01, 10);
  std::printf("reciprocity at 1%% noise: d = 0.005 fails %d of 10 seeds, d = 0.0005 %d of 10\n",
              small.failed, tenth.failed);
  EXPECT_EQ(small.failed, 10);
  EXPECT_LE(tenth.failed, 5);
}

TEST(MeasuredChecks, MerlEnergyByMonteCarlo) {
  const AnalyticBrdf pi(material(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.05,"masking":"v_cavity","fresnel":{"type":"none"},"denominator":"pi"})"));
  const AnalyticBrdf four(material(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,"masking":"v_cavity","fresnel":{"type":"none"}})"));
  TableCheckOptions o;
  o.mc.albedo_sigma = 2e-3;
  o.mc.energy_theta_deg = {0, 30, 60};
  EXPECT_FALSE(
      find(check_merl(MerlBrdf(measure_merl(pi, GonioOptions{}), "pi"), o), "energy").passed);
  EXPECT_TRUE(
      find(check_merl(MerlBrdf(measure_merl(four, GonioOptions{}), "four"), o), "energy").passed);
}

TEST(MeasuredChecks, NegativeMeasurementsAreReported) {
  Table t = measure(AnalyticBrdf(material(R"({"model":"lambert","kd":0.5})")),
                    parse_grid("random:100"), "neg");
  t.samples[7].value = {0.1, -0.01, 0.1};
  const auto r = check_table(t, TableCheckOptions{});
  EXPECT_FALSE(find(r, "finite_nonnegative").passed);
  EXPECT_EQ(find(r, "finite_nonnegative").value, 1.0);
}

TEST(Gonio, NoiseMissingAndCutOff) {
  const AnalyticBrdf f(material(R"({"model":"lambert","kd":0.5})"));
  GonioOptions o = parse_grid("random:40000");
  o.noise = 0.05;
  o.missing = 0.2;
  o.max_theta_deg = 70;
  const Table t = measure(f, o, "n");
  double sum = 0, sum2 = 0;
  std::size_t valid = 0, beyond = 0;
  const double c70 = std::cos(70 * M_PI / 180);
  for (const auto& s : t.samples) {
    if (s.wi.z < c70 || s.wo.z < c70) {
      beyond += s.valid;
      continue;
    }
    if (!s.valid) continue;
    const double r = s.value.x / (0.5 / M_PI);
    sum += r, sum2 += r * r, ++valid;
  }
  EXPECT_EQ(beyond, 0u);
  const double mean = sum / valid, sd = std::sqrt(sum2 / valid - mean * mean);
  EXPECT_NEAR(mean, 1.0, 4 * 0.05 / std::sqrt(double(valid)));  // log-normal noise keeps the mean
  EXPECT_NEAR(sd, 0.05, 0.003);
  const double inside = (1 - c70) * (1 - c70);  // fraction of uniform pairs within the cut-off
  EXPECT_NEAR(valid / (40000.0 * inside), 0.8, 0.02);
  EXPECT_THROW(parse_grid("random:abc"), std::invalid_argument);
  EXPECT_THROW(parse_grid("merl2"), std::invalid_argument);
}

}  // namespace
