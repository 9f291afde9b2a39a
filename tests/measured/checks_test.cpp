#include "brdfkit/measured/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <tuple>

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
  // the README's count: the bound exceeds 1 at 3 of the 8 incidences, 10-30 deg (noise-free, so
  // exact); the true energy is 1.19-1.29 at all eight
  int above = 0;
  for (const auto& e : rows) above += e.above_one;
  EXPECT_EQ(rows.size(), 8u);
  EXPECT_EQ(above, 3);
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
    const montecarlo::CheckResult r =
        find(check_table(measure(bent, g, "bent"), TableCheckOptions{}), "reciprocity");
    EXPECT_FALSE(r.skipped) << r.detail;
    run.failed += !r.passed;
    run.worst_p = std::min(run.worst_p, r.value);
  }
  return run;
}

TEST(MeasuredChecks, ReciprocityEstimatesItsNoiseFromThePairs) {
  // false alarms at d = 0, significance 0.01: the count over n seeds is Binomial(n, <= 0.01) (the
  // test is exact for Gaussian noise, and conservative over the correlated channels); over 50
  // seeds 4 or more has probability 0.002, over 25 seeds 3 or more 0.002. The sanitizer job
  // (tests/common/sanitized.hpp) runs the first 10 seeds of each, at most 1.
  const bool small_run = test_support::kSanitized;
  for (const auto& [noise, seeds, allowed] :
       {std::tuple{0.01, small_run ? 10 : 50, small_run ? 1 : 3},
        std::tuple{0.05, small_run ? 10 : 25, small_run ? 1 : 2}}) {
    const ReciprocityRun null = reciprocity_over_seeds(0, noise, seeds);
    std::printf("reciprocity, d = 0, noise %.2f: %d false alarms in %d seeds\n", noise, null.failed,
                seeds);
    EXPECT_LE(null.failed, allowed) << noise;
  }
  const int power_seeds = small_run ? 2 : 5;
  const ReciprocityRun bent = reciprocity_over_seeds(0.05, 0.01, power_seeds);
  std::printf("reciprocity, d = 0.05, noise 0.01: %d of %d seeds fail (largest p %.3g)\n",
              bent.failed, power_seeds, bent.worst_p);
  EXPECT_EQ(bent.failed, power_seeds);
  // the smallest defect: d = 0.005 at 1% noise fails at every seed, a tenth of it at few
  const ReciprocityRun small = reciprocity_over_seeds(0.005, 0.01, power_seeds),
                       tenth = reciprocity_over_seeds(0.0005, 0.01, power_seeds);
  std::printf("reciprocity at 1%% noise: d = 0.005 fails %d of %d seeds, d = 0.0005 %d\n",
              small.failed, power_seeds, tenth.failed);
  EXPECT_EQ(small.failed, power_seeds);
  EXPECT_LE(tenth.failed, power_seeds / 2);
}

// The lower bound holds: on the ASTM-like grid, noise-free, it is below the true energy (Monte
// Carlo, sigma 1e-3) at every incidence and channel of every built-in material, so the check
// never FAILs one that conserves energy. With each cell bounded by its 4 nearest neighbours
// instead of its Voronoi neighbours, copper_v_cavity's bound was 1.13 at 70 deg (true 0.87) and
// brushed_aluminium's 1.12-1.93 at 60-80 deg: both FAILed.
TEST(MeasuredChecks, EnergyLowerBoundIsBelowTheTrueEnergyOfEveryBuiltInMaterial) {
  int materials = 0;
  for (const auto& file :
       std::filesystem::directory_iterator(std::string(BRDFKIT_DATA_DIR) + "/materials")) {
    if (file.path().extension() != ".json") continue;
    const AnalyticBrdf f(load_material(file.path()));
    std::vector<IncidenceEnergy> rows;
    const auto r =
        check_table(measure(f, parse_grid("astm-like"), "m"), TableCheckOptions{}, &rows);
    EXPECT_NE(find(r, "energy").state(), "FAIL") << file.path() << find(r, "energy").detail;
    ASSERT_EQ(rows.size(), 8u);
    double margin = 1e9;
    for (const auto& e : rows) {
      const double t = e.theta_deg * core::kPi / 180;
      const auto truth = montecarlo::adaptive_energy(f, {std::sin(t), 0, std::cos(t)}, 1e-3, 7);
      for (int c = 0; c < 3; ++c) {
        EXPECT_LE(e.lower[c], truth.value[c] + 3 * truth.std_error[c])
            << file.path() << " theta_i " << e.theta_deg << " channel " << c;
        margin = std::min(margin, truth.value[c] - e.lower[c]);
      }
    }
    std::printf("%s: smallest true energy - lower bound %.4f\n", file.path().filename().c_str(),
                margin);
    ++materials;
  }
  EXPECT_GE(materials, 9);
}

// The sigma is a standard error: red plastic at 1% noise over seeds, (E - E without noise) / sigma
// at each incidence has a standard deviation near 1 (the noise taken from the reciprocal pairs)
TEST(MeasuredChecks, EnergySigmaIsTheNoiseStandardError) {
  const AnalyticBrdf plastic(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/red_plastic.json"));
  std::vector<IncidenceEnergy> clean;
  check_table(measure(plastic, parse_grid("astm-like"), "clean"), TableCheckOptions{}, &clean);
  const int seeds = test_support::kSanitized ? 10 : 40;  // tests/common/sanitized.hpp
  double sum2 = 0;
  int n = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    GonioOptions g = parse_grid("astm-like");
    g.noise = 0.01;
    g.seed = static_cast<std::uint64_t>(seed);
    std::vector<IncidenceEnergy> rows;
    check_table(measure(plastic, g, "noisy"), TableCheckOptions{}, &rows);
    ASSERT_EQ(rows.size(), clean.size());
    for (std::size_t k = 0; k < rows.size(); ++k) {
      ASSERT_GT(rows[k].sigma.x, 0);
      const double z = (rows[k].energy.x - clean[k].energy.x) / rows[k].sigma.x;
      sum2 += z * z;
      ++n;
    }
  }
  const double sd = std::sqrt(sum2 / n);
  std::printf("energy sigma: sd of (E - E_clean) / sigma over %d estimates %.3f\n", n, sd);
  // the sd of n standard normals is within 1 +- 3 / sqrt(2 n)
  EXPECT_NEAR(sd, 1, 3 / std::sqrt(2.0 * n));
}

// Red plastic scaled on the ASTM-like grid at 1% noise: x 1 passes; x 1.6 is inconclusive, and
// must not fail: its true energy at the grid's highest incidence, 80 deg, is 0.925 (it exceeds 1
// only from about 86 deg, where the grid measures nothing), while the Voronoi sum there is 1.05,
// the grid's quadrature error of a Fresnel-brightened lobe at grazing; x 2.5 fails.
TEST(MeasuredChecks, ScaledRedPlasticPassesIsUndecidedAndFails) {
  const Material plastic =
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/red_plastic.json");
  GonioOptions g = parse_grid("astm-like");
  g.noise = 0.01;
  auto state = [&](double scale, double* truth80) {
    Material m = plastic;
    m.params.kd = m.params.kd * scale;
    m.params.ks = m.params.ks * scale;
    const AnalyticBrdf f(m);
    if (truth80) {
      const double t = 80 * core::kPi / 180;
      *truth80 = montecarlo::adaptive_energy(f, {std::sin(t), 0, std::cos(t)}, 1e-4, 7).value.x;
    }
    return find(check_table(measure(f, g, "scaled"), TableCheckOptions{}), "energy").state();
  };
  double truth = 0;
  EXPECT_EQ(state(1.0, nullptr), "pass");
  EXPECT_EQ(state(1.6, &truth), "inconclusive");
  EXPECT_LT(truth, 0.93);
  EXPECT_EQ(state(2.5, nullptr), "FAIL");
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
