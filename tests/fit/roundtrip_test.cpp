// measure -> fit recovers the generating parameters within k of the fit's own 1-sigma, at 1%
// multiplicative noise, on ASTM-like and MERL sampling; and the fitted material passes the
// property checks. The sigma is calibrated by coverage_test.cpp; k is the two-sided Gaussian
// quantile that keeps the family-wise false-alarm rate of a TEST at 1% over all its
// comparisons (Sidak): 3.8 for the 72 of AstmLikeSamplingRecoversEveryModel.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <random>
#include <vector>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fresnel/nk_table.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/montecarlo/checks.hpp"
#include "brdfkit/montecarlo/special.hpp"
#include "mutants.hpp"
#include "sanitized.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

// Every free parameter of every lobe fitted within k sigma of the truth, and determined by the
// data (sigma < 5% of max(1, |truth|)); k: the two-sided 1% level, Sidak-corrected over `fits`
// fits x the free parameters (the calling TEST's family of comparisons).
void expect_within_sigma(const Material& truth, const FitResult& r, int fits,
                         const std::string& what) {
  const Structure lobes = lobes_of(truth);
  ASSERT_EQ(lobes_of(r.material).size(), lobes.size());
  const std::vector<double> want = pack(lobes), got = pack(lobes_of(r.material));
  const std::vector<bool> free = free_parameters(lobes);
  const int comparisons = fits * static_cast<int>(std::count(free.begin(), free.end(), true));
  const double z = montecarlo::normal_quantile(1 - montecarlo::sidak(0.01, comparisons) / 2);
  double max_z = 0;
  for (std::size_t k = 0; k < want.size(); ++k) {
    if (!free[k]) continue;
    const std::string name = parameter_name(static_cast<int>(k));
    ASSERT_TRUE(r.sigma.contains(name)) << name << " " << r.sigma.dump();
    const double s = r.sigma[name].get<double>();
    max_z = std::max(max_z, std::abs(got[k] - want[k]) / s);
    EXPECT_LT(s, 0.05 * std::max(1.0, std::abs(want[k]))) << what << ": " << name;
    EXPECT_NEAR(got[k], want[k], z * s) << what << ": " << name << " sigma " << s << ", k " << z;
  }
  std::printf("%s: largest |fitted - true| / sigma %.2f (k = %.2f, %d comparisons)\n", what.c_str(),
              max_z, z, comparisons);
}

// fits: how many round trips the calling TEST makes (its family of comparisons); missing: the
// fraction of the grid's samples dropped at random; perturb_fresnel: the template's Fresnel
// parameters start 25% off as well
void round_trip(const std::string& json, const std::string& grid, std::uint64_t seed, int fits,
                double missing = 0, bool perturb_fresnel = false) {
  const Material truth = test_support::material(json);
  const AnalyticBrdf f(truth);
  measured::GonioOptions go = measured::parse_grid(grid);
  go.noise = 0.01;
  go.seed = seed;
  go.missing = missing;
  const measured::Table data = measured::measure(f, go, "truth");
  // start from a perturbed template: the numbers of the template are only a starting point
  Material templ = truth;
  templ.params.alpha_x *= 1.7;
  templ.params.alpha_y *= 1.7;
  if (perturb_fresnel) {
    templ.params.eta = templ.params.eta * 1.25;
    templ.params.k = templ.params.k * 0.75;
    templ.params.f0 = templ.params.f0 * 0.75;
    templ.params.f82_tint = templ.params.f82_tint * 0.9;
  }
  FitOptions o;
  o.loss = Loss::log;
  const FitResult r = fit::fit(data, templ, o);
  expect_within_sigma(truth, r, fits, json + " on " + grid);
  EXPECT_EQ(r.quality, "good") << r.metrics.rel_rmse;
  montecarlo::CheckOptions co;
  co.samples = 1 << 14;
  co.albedo_sigma = 1e-3;
  const montecarlo::CheckReport rep = montecarlo::run_checks(AnalyticBrdf(r.material), co);
  for (const auto& c : rep.checks) EXPECT_TRUE(c.ok()) << json << ": " << c.name << " " << c.detail;
}

const char* kModels[] = {
    R"({"model":"cook_torrance","distribution":"beckmann","alpha":%A,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":[0.4,0.2,0.1],"ks":[0.5,0.5,0.5]})",
    R"({"model":"cook_torrance","distribution":"beckmann","alpha":%A,"masking":"v_cavity","fresnel":{"type":"schlick","f0":0.5},"kd":[0.05,0.1,0.2],"ks":[0.9,0.7,0.5]})",
    R"({"model":"cook_torrance","distribution":"gaussian","alpha":%A,"masking":"v_cavity","fresnel":{"type":"dielectric","eta":1.8},"kd":0.3,"ks":0.6})",
};

std::string with_alpha(const char* t, double a) {
  std::string s = t;
  s.replace(s.find("%A"), 2, std::to_string(a));
  return s;
}

TEST(FitRoundTrip, AstmLikeSamplingRecoversEveryModel) {
  std::uint64_t seed = 1;
  for (const char* m : kModels)
    for (double alpha : {0.05, 0.2, 0.8}) round_trip(with_alpha(m, alpha), "astm-like", seed++, 9);
}

// Under the sanitizers (tests/common/sanitized.hpp) the MERL round trips keep a random 5% of the
// grid's bins, still the MERL grid's directions: the fit's path is the same, and the Release
// suite fits the whole grid and a fifth of it.
constexpr double kSanitizedMissing = 0.95;

TEST(FitRoundTrip, MerlGridSampling) {
  const double missing = test_support::kSanitized ? kSanitizedMissing : 0;
  round_trip(with_alpha(kModels[0], 0.15), "merl", 11, 2, missing);
  round_trip(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.4,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":0.22,"k":3.2},"kd":0,"ks":[1,0.8,0.4]})",
      "merl", 12, 2, missing);
}

// Per-channel Fresnel (a template's [r, g, b] Fresnel parameter is fitted per channel): gold and
// copper, n and k at 612 / 549 / 465 nm from data/nk (Johnson and Christy), measured on the
// MERL grid (a random fifth of its bins, to keep the test quick) at 1% noise, recovered from a
// template 25% off in n and k and 1.7x off in alpha: every one of n_r, n_g, n_b, k_r, k_g, k_b
// within k sigma (and the sigma below 5% of the value: the colour is determined by the data).
std::string metal(const char* table, double alpha, const char* masking) {
  const auto nk = read_nk_table(std::string(BRDFKIT_DATA_DIR) + "/nk/" + table + ".yml");
  std::string eta, k;
  for (double nm : {612.0, 549.0, 465.0}) {
    const NkSample s = nk_at(nk, nm);
    eta += (eta.empty() ? "" : ",") + std::to_string(s.n);
    k += (k.empty() ? "" : ",") + std::to_string(s.k);
  }
  return R"({"model":"cook_torrance","distribution":"beckmann","alpha":)" + std::to_string(alpha) +
         R"(,"masking":")" + masking + R"(","fresnel":{"type":"conductor","eta":[)" + eta +
         R"(],"k":[)" + k + R"(]},"kd":0.02,"ks":1})";
}

TEST(FitRoundTrip, PerChannelConductorsRecoverTheirNkOnTheMerlGrid) {
  const double missing = test_support::kSanitized ? kSanitizedMissing : 0.8;
  round_trip(metal("Au_Johnson", 0.25, "smith_correlated"), "merl", 31, 2, missing, true);
  round_trip(metal("Cu_Johnson", 0.12, "v_cavity"), "merl", 32, 2, missing, true);
}

// Schlick's f0 per channel (a coloured specular as Schlick users write it), from a template
// 25% off, on 20,000 random directions
TEST(FitRoundTrip, PerChannelSchlickF0) {
  round_trip(
      R"({"model":"cook_torrance","distribution":"ggx","alpha":0.15,"masking":"smith_correlated","fresnel":{"type":"schlick","f0":[0.9,0.6,0.25]},"kd":0.05,"ks":1})",
      "random:20000", 33, 1, 0, true);
}

// OpenPBR's F82-tint per channel (f0 and the tint, as a metal's template gives them), from a
// template 25% off in f0 and 10% in the tint, on 20,000 random directions
TEST(FitRoundTrip, PerChannelF82Tint) {
  round_trip(
      R"({"model":"cook_torrance","distribution":"ggx","alpha":0.15,"masking":"smith_correlated","fresnel":{"type":"f82_tint","f0":[0.95,0.64,0.54],"f82_tint":[0.99,0.9,0.8]},"kd":0.05,"ks":1})",
      "random:20000", 34, 1, 0, true);
}

TEST(FitRoundTrip, AnisotropicOnScatteredSampling) {
  round_trip(
      R"({"model":"cook_torrance","distribution":"beckmann","alpha_x":0.4,"alpha_y":0.1,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":0.1,"ks":0.8})",
      "random:20000", 13, 1);
}

TEST(FitRoundTrip, Lambert) {
  round_trip(R"({"model":"lambert","kd":[0.2,0.5,0.7]})", "astm-like", 21, 1);
}

TEST(FitOptions, RobustScaleMustBePositive) {
  const Material m = test_support::material(R"({"model":"lambert","kd":0.5})");
  measured::Table t =
      measured::measure(AnalyticBrdf(m), measured::parse_grid("astm-like"), "lambert");
  FitOptions o;
  o.robust = {Robust::Kind::huber, 0};
  EXPECT_THROW(fit::fit(t, m, o), std::invalid_argument);
  o.robust = {Robust::Kind::cauchy, std::nan("")};
  EXPECT_THROW(fit::fit(t, m, o), std::invalid_argument);
}

// A robust loss acts on single residuals: with 3% of the samples corrupted (x4, as from
// specks or interreflections), the Cauchy fit stays near the truth where the plain fit is
// pulled away. The scale is 3x the RMS log difference the clean data has at the truth.
TEST(FitRoundTrip, RobustLossResistsOutliers) {
  const Material truth = test_support::material(with_alpha(kModels[0], 0.15));
  measured::GonioOptions go = measured::parse_grid("astm-like");
  go.noise = 0.01;
  go.seed = 9;
  measured::Table data = measured::measure(AnalyticBrdf(truth), go, "truth");
  const Metrics clean = evaluate(select_samples(data, 80), truth.params);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  int corrupted = 0;
  for (auto& s : data.samples)
    if (u(rng) < 0.03) s.value = s.value * 4.0, ++corrupted;
  ASSERT_GT(corrupted, 50);
  Material templ = truth;
  templ.params.alpha_x = templ.params.alpha_y = 0.3;
  FitOptions o;
  const FitResult plain = fit::fit(data, templ, o);
  o.robust = {Robust::Kind::cauchy,
              3 * clean.log};  // in the loss's units: 3x the clean RMS difference
  const FitResult robust = fit::fit(data, templ, o);
  auto err = [&](const FitResult& r) {
    double e = std::abs(r.material.params.alpha_x / 0.15 - 1);
    for (int c = 0; c < 3; ++c)
      e = std::max({e, std::abs(r.material.params.kd[c] - truth.params.kd[c]) / truth.params.kd[c],
                    std::abs(r.material.params.ks[c] - truth.params.ks[c]) / truth.params.ks[c]});
    return e;
  };
  EXPECT_LT(err(robust), 0.02) << "robust alpha " << robust.material.params.alpha_x;
  EXPECT_GT(err(plain), 4 * err(robust)) << "plain alpha " << plain.material.params.alpha_x
                                         << ", robust " << robust.material.params.alpha_x;
}

// Two specular lobes (Material::lobes): measured on the MERL grid (a random fifth of its bins)
// at 1% noise and fitted from a template with each alpha 1.6x off and the Fresnel parameters
// 25% off: every free parameter of both lobes within k sigma. One material has lobes of
// different forms (GGX + dielectric, Beckmann + Schlick); the other two Beckmann lobes of the
// same form, which the fit orders by alpha (the template lists them the other way round).
void two_lobe_round_trip(const std::string& json, std::uint64_t seed, bool swap_template,
                         int fits) {
  const Material truth = test_support::material(json);
  measured::GonioOptions go = measured::parse_grid("merl");
  go.noise = 0.01;
  go.seed = seed;
  go.missing = 0.8;
  const measured::Table data = measured::measure(AnalyticBrdf(truth), go, "truth");
  Material templ = truth;
  for (MaterialParams<double>* l : {&templ.params, &templ.lobes[0]}) {
    l->alpha_x = l->alpha_y = l->alpha_x * 1.6;
    l->eta = l->eta * 1.25;
    l->f0 = l->f0 * 0.75;
    l->ks = Rgb<double>(0.5);
  }
  if (swap_template) {
    std::swap(templ.params.alpha_x, templ.lobes[0].alpha_x);
    std::swap(templ.params.alpha_y, templ.lobes[0].alpha_y);
  }
  const FitResult r = fit::fit(data, templ, FitOptions{});
  ASSERT_EQ(r.material.lobes.size(), 1u);
  expect_within_sigma(truth, r, fits, "two lobes: " + json);
  EXPECT_EQ(r.quality, "good");
  EXPECT_TRUE(r.at_bound.empty());
}

TEST(FitRoundTrip, TwoLobesRecoverEveryParameterOfBoth) {
  two_lobe_round_trip(R"({"model": "cook_torrance", "kd": [0.18, 0.05, 0.03], "lobes": [
      {"ks": 0.9, "distribution": "ggx", "alpha": 0.06, "masking": "smith_correlated",
       "fresnel": {"type": "dielectric", "eta": 1.5}},
      {"ks": [0.5, 0.25, 0.2], "distribution": "beckmann", "alpha": 0.35,
       "masking": "smith_separable", "fresnel": {"type": "schlick", "f0": 0.04}}]})",
                      41, false, 2);
  two_lobe_round_trip(R"({"model": "cook_torrance", "kd": [0.1, 0.1, 0.2], "lobes": [
      {"ks": 0.6, "distribution": "beckmann", "alpha": 0.05, "masking": "smith_correlated",
       "fresnel": {"type": "dielectric", "eta": 1.6}},
      {"ks": [0.6, 0.4, 0.3], "distribution": "beckmann", "alpha": 0.3,
       "masking": "smith_correlated", "fresnel": {"type": "dielectric", "eta": 1.6}}]})",
                      42, true, 2);
}

// The covariance takes J^T J from the polish's last evaluation (FitOptions::reuse_polish_jtj):
// the fit is the same to the bit, and every sigma the same as with J^T J computed anew, up to
// the order of the sums (1e-9 relative; keeping the polish's first evaluation's J^T J instead of
// its last moves them by up to 1e-3 relative and fails), for one lobe and for two.
TEST(FitCovariance, TakesThePolishsJtJAtTheOptimum) {
  const std::string two = R"({"model": "cook_torrance", "kd": [0.18, 0.05, 0.03], "lobes": [
      {"ks": 0.9, "distribution": "ggx", "alpha": 0.06, "masking": "smith_correlated",
       "fresnel": {"type": "dielectric", "eta": 1.5}},
      {"ks": [0.5, 0.25, 0.2], "distribution": "beckmann", "alpha": 0.35,
       "masking": "smith_separable", "fresnel": {"type": "schlick", "f0": 0.04}}]})";
  for (const std::string& json : {with_alpha(kModels[0], 0.15), two}) {
    const Material truth = test_support::material(json);
    measured::GonioOptions go = measured::parse_grid("merl");
    go.noise = 0.01;
    go.seed = 5;
    go.missing = 0.8;
    const measured::Table data = measured::measure(AnalyticBrdf(truth), go, "truth");
    Material templ = truth;
    templ.params.alpha_x = templ.params.alpha_y = truth.params.alpha_x * 1.6;
    FitOptions o;
    const FitResult reused = fit::fit(data, templ, o);
    o.reuse_polish_jtj = false;
    const FitResult anew = fit::fit(data, templ, o);
    EXPECT_TRUE(reused.jtj_from_polish) << json;
    EXPECT_FALSE(anew.jtj_from_polish);
    EXPECT_EQ(pack(lobes_of(reused.material)), pack(lobes_of(anew.material)));
    ASSERT_EQ(reused.sigma.size(), anew.sigma.size());
    ASSERT_FALSE(anew.sigma.contains("error")) << anew.sigma.dump();
    for (const auto& [name, s] : anew.sigma.items())
      EXPECT_NEAR(reused.sigma[name].get<double>(), s.get<double>(), 1e-9 * s.get<double>())
          << json << ": " << name;
  }
}

// The CLI's MERL path selects the samples in place and fits them as they are (fit_selected): the
// same weights to the bit as select_samples' copy, so the same fit to the bit; a table that
// still holds a sample beyond the cut-off is refused, not fitted.
TEST(FitSelected, IsFitOnTheSamplesSelectedInPlace) {
  const Material truth = test_support::material(with_alpha(kModels[1], 0.2));
  measured::GonioOptions go = measured::parse_grid("astm-like");
  go.noise = 0.01;
  go.seed = 3;
  const measured::Table data = measured::measure(AnalyticBrdf(truth), go, "truth");
  const measured::Table copy = select_samples(data, 80);
  measured::Table in_place = data;
  select_samples_in_place(in_place, 80);
  ASSERT_EQ(in_place.samples.size(), copy.samples.size());
  ASSERT_LT(in_place.samples.size(), data.samples.size()) << "the grid reaches beyond 80 deg";
  for (std::size_t i = 0; i < copy.samples.size(); ++i) {
    ASSERT_EQ(in_place.samples[i].weight, copy.samples[i].weight) << i;
    ASSERT_EQ(in_place.samples[i].wi, copy.samples[i].wi) << i;
  }
  Material templ = truth;
  templ.params.alpha_x = templ.params.alpha_y = 0.35;
  const FitOptions o;
  const FitResult a = fit::fit(data, templ, o), b = fit_selected(in_place, templ, o);
  EXPECT_EQ(pack(lobes_of(a.material)), pack(lobes_of(b.material)));
  EXPECT_EQ(a.sigma.dump(), b.sigma.dump());
  EXPECT_EQ(a.metrics.to_json().dump(), b.metrics.to_json().dump());
  EXPECT_THROW(fit_selected(data, templ, o), std::invalid_argument);
}

}  // namespace

namespace {

// A polish that reaches its iteration budget is not an optimum: it goes on, for up to 4x the
// budget. Here the default polish takes 7 iterations: a budget of 2 (2 + 8) still ends at the
// default fit's optimum (within a hundredth of a sigma); a budget of 1 (1 + 4) ends unconverged and
// says so (the CLI warns).
TEST(FitPolish, AFitThatNeedsMoreIterationsGoesOnToTheOptimumOrSaysItDidNot) {
  const Material truth =
      load_material(std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" / "gold_ggx.json");
  // more samples than the first pass's 20,000, so that the polish has work to do (the iteration
  // counts asserted below hold at this size, not at 30,000 to 60,000)
  measured::GonioOptions go = measured::parse_grid("random:80000");
  go.noise = 0.01;
  const measured::Table data = measured::measure(AnalyticBrdf(truth), go, "truth");
  Material templ = truth;
  templ.params.alpha_x *= 1.7, templ.params.alpha_y *= 1.7;
  const FitResult full = fit::fit(data, templ, FitOptions{});
  ASSERT_EQ(full.termination, "CONVERGENCE");
  ASSERT_GT(full.iterations, 5) << "the case needs no more than a budget of 1 gives";
  ASSERT_LE(full.iterations, 10) << "the case needs more than a budget of 2 gives";
  // the sanitizer job: the budget of 2 only (each fit costs ~17 s there)
  for (int budget : test_support::kSanitized ? std::vector<int>{2} : std::vector<int>{1, 2}) {
    FitOptions o;
    o.polish_iterations = budget;
    const FitResult r = fit::fit(data, templ, o);
    std::printf("default: %d polish iterations; budget %d: %d, %s\n", full.iterations, budget,
                r.iterations, r.termination.c_str());
    if (budget == 1) {
      EXPECT_EQ(r.termination, "NO_CONVERGENCE");
      EXPECT_EQ(r.iterations, 5);
      continue;
    }
    EXPECT_EQ(r.termination, "CONVERGENCE");
    const std::vector<double> a = pack(lobes_of(full.material)), b = pack(lobes_of(r.material));
    // the same optimum, to the solver's tolerance: a hundredth of a sigma
    for (std::size_t k = 0; k < a.size(); ++k) {
      const std::string name = parameter_name(static_cast<int>(k));
      if (full.sigma.contains(name)) {
        EXPECT_NEAR(a[k], b[k], 0.01 * full.sigma[name].get<double>()) << name;
      }
    }
  }
}

}  // namespace
