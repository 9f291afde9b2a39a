// Every check rejects a deliberately broken model, and passes its physically correct
// counterpart.
#include "brdfkit/montecarlo/checks.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <array>
#include <chrono>
#include <filesystem>
#include <functional>
#include <iostream>
#include <vector>

#include "brdfkit/montecarlo/random.hpp"
#include "mutants.hpp"
#include "sanitized.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::montecarlo;
using brdfkit::test_support::material;

const char* kSmith = R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
  "masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":0.4,"ks":0.6})";

CheckOptions fast() {
  CheckOptions o;
  o.samples = 1 << 16;
  return o;
}

// The check table's margin: how far inside its criterion a value lies, in sigma (its distance
// from the bound less the sigmas the criterion keeps), for each kind of bound; none for an exact
// check (sigma 0).
TEST(CheckResult, MarginIsTheDistanceInsideTheBoundInSigma) {
  CheckResult r;
  r.value = 0.92;
  r.std_error = 0.02;
  r.threshold = 1;
  EXPECT_NEAR(r.margin_sigma(), 4, 1e-12);  // value <= threshold
  r.bound = CheckResult::Bound::near_one;
  r.value = 1.00002;
  r.std_error = 1e-6;
  r.threshold = 1e-4;
  EXPECT_NEAR(r.margin_sigma(), 80, 1e-6);  // |value - 1| <= threshold
  r.value = 0.9998;
  EXPECT_NEAR(r.margin_sigma(), -100, 1e-6);  // outside: negative
  r.bound = CheckResult::Bound::at_least;
  r.value = 0.05;
  r.std_error = 0.01;
  r.threshold = 0.01;
  EXPECT_NEAR(r.margin_sigma(), 4, 1e-12);  // value >= threshold
  r.k_sigma = 3;  // "p - 3 sigma >= threshold": 4 sigma from the bound is 1 inside it
  EXPECT_NEAR(r.margin_sigma(), 1, 1e-12);
  r.std_error = 0;
  EXPECT_TRUE(std::isnan(r.margin_sigma()));
}

TEST(Chi2Check, RejectsASamplerWhosePdfIsFivePercentHigh) {
  const AnalyticBrdf good(material(kSmith));
  const test_support::PdfTimes105 bad(good);
  EXPECT_TRUE(check_sampling(good, fast()).first.passed);
  const auto [chi, w] = check_sampling(bad, fast());
  EXPECT_FALSE(chi.passed) << chi.detail;
  EXPECT_TRUE(w.passed);  // the mutant is self-consistent: only chi2 can see it
}

TEST(SampleWeightCheck, RejectsAWrongWeight) {
  const AnalyticBrdf good(material(kSmith));
  const test_support::WeightTimes101 bad(good);
  EXPECT_TRUE(check_sampling(good, fast()).second.passed);
  EXPECT_FALSE(check_sampling(bad, fast()).second.passed);
}

TEST(ReciprocityCheck, RejectsTheCourseNotesSchlickAtNDotWo) {
  const AnalyticBrdf notes(
      material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
    "masking":"smith_correlated","fresnel":{"type":"schlick","f0":0.04,"cosine":"n_dot_wo"}})"));
  const AnalyticBrdf physical(
      material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
    "masking":"smith_correlated","fresnel":{"type":"schlick","f0":0.04,"cosine":"h_dot_wi"}})"));
  EXPECT_FALSE(check_reciprocity(notes, fast()).passed);
  EXPECT_TRUE(check_reciprocity(physical, fast()).passed);
}

TEST(EnergyCheck, RejectsThePiDenominatorAtLowAlpha) {
  const std::string base = R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.05,
    "masking":"v_cavity","fresnel":{"type":"none"},"denominator":)";
  const AnalyticBrdf pi(material(base + R"("pi"})")), four(material(base + R"("4"})"));
  const CheckResult bad = check_energy(pi, fast()), good = check_energy(four, fast());
  EXPECT_FALSE(bad.passed);
  EXPECT_NEAR(bad.value, 4 / M_PI, 0.01);  // E(mu = 1) -> 4/pi for F = G = 1 at low alpha
  // the 4 denominator with F = G = 1 (V-cavity) loses almost nothing: E = 1 - 1.1e-6 at
  // 15-60 deg, inside the default resolution (3e-4), so the check may not prove it below the
  // bound 1 + 1e-6: it is a pass or inconclusive, never a FAIL
  EXPECT_FALSE(!good.passed && !good.inconclusive) << good.value << " +- " << good.std_error;
  EXPECT_LT(good.value, 1) << good.detail;
}

TEST(EnergyCheck, RejectsLambertAboveOne) {
  const AnalyticBrdf bad(material(R"({"model":"lambert","kd":[1.02,0.5,0.5]})"));
  const AnalyticBrdf white(material(R"({"model":"lambert","kd":1})"));
  EXPECT_FALSE(check_energy(bad, fast()).passed);
  const CheckResult w = check_energy(white, fast());
  EXPECT_TRUE(w.passed);
  EXPECT_NEAR(w.value, 1.0, 1e-12);
}

TEST(IsotropyCheck, RejectsAnisotropicBeckmann) {
  const AnalyticBrdf aniso(
      material(R"({"model":"cook_torrance","distribution":"beckmann","alpha_x":0.3,
    "alpha_y":0.1,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5}})"));
  const AnalyticBrdf iso(material(kSmith));
  const CheckResult a = check_isotropy(aniso, fast());
  EXPECT_FALSE(a.passed);
  EXPECT_FALSE(a.expected_pass);  // the material declares its anisotropy...
  EXPECT_TRUE(a.ok());            // ...so the suite counts this failure as expected
  const test_support::ClaimsIsotropy liar(aniso);
  EXPECT_FALSE(check_isotropy(liar, fast()).ok());
  EXPECT_TRUE(check_isotropy(iso, fast()).passed);
  EXPECT_TRUE(check_anisotropic_symmetry(aniso, fast()).passed);
}

TEST(DNormalizationCheck, RejectsUnnormalisedBeckmann) {
  const AnalyticBrdf good(material(kSmith));
  const test_support::BrokenMicrofacet bad(good, true);
  const CheckResult g = check_d_normalization(good, fast());
  EXPECT_TRUE(g.passed);
  EXPECT_NEAR(g.value, 1.0, 1e-6);
  const CheckResult b = check_d_normalization(bad, fast());
  EXPECT_FALSE(b.passed);
  EXPECT_NEAR(b.value, M_PI, 1e-5);
}

TEST(WhiteFurnaceCheck, RejectsMissingMasking) {
  const AnalyticBrdf good(material(kSmith));
  const AnalyticBrdf vcav(
      material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
    "masking":"v_cavity","fresnel":{"type":"none"}})"));
  const test_support::BrokenMicrofacet bad(good, false);
  EXPECT_TRUE(check_white_furnace(good, fast()).passed);
  EXPECT_TRUE(check_white_furnace(vcav, fast()).passed);
  EXPECT_FALSE(check_white_furnace(bad, fast()).passed);
}

// The white furnace's theta_o grid (0 and 0.5, 1.5, ..., 89.5 deg, furnace_grid) puts every
// theta within 0.5 deg of an angle it integrates at, with phi_o by the golden angle. Issue 32's
// surviving mutant: GGX's Lambda 1% high in a smooth bump over 87-89 deg (fwhm 1 deg, centred
// on 88, between two grid angles), which the former grid {0, 30, 60, 80, 89} at phi 0.4 let
// through, as this test shows; it fails gold and the anisotropic brushed aluminium now.
TEST(WhiteFurnaceCheck, CatchesAOnePercentLambdaBumpAtGrazing) {
  for (const char* name : {"gold_ggx", "brushed_aluminium_ggx"}) {
    const AnalyticBrdf good(
        load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/" + name + ".json"));
    const test_support::LambdaBump bad(good, 88, 1, 0.01);
    const CheckResult g = check_white_furnace(good, fast());
    EXPECT_TRUE(g.passed) << name << ": " << g.detail;
    const CheckResult b = check_white_furnace(bad, fast());
    EXPECT_EQ(b.state(), "FAIL") << name << ": " << b.detail;
    CheckOptions old = fast();
    old.furnace_theta_deg = {0, 30, 60, 80, 89};
    EXPECT_TRUE(check_white_furnace(bad, old).passed) << name << " on the former grid";
    std::cout << name << ": Lambda bump at 88 deg: " << b.state() << ", value " << b.value << " at "
              << b.detail << "\n";
  }
}

// What the grid resolves: a bump of G1 itself of full width at half maximum 1 deg, placed
// halfway between two grid angles (the worst place: it is seen at half its height), of height
// 4e-5, fails wherever it is; at a tenth of that (4e-6, seen at 2e-6 against the band's 1e-5)
// it passes. gold_ggx: exact Smith G1, band 1 +- 1e-5.
TEST(WhiteFurnaceCheck, ResolvesAG1BumpOfOneDegreeAtEveryAngle) {
  const AnalyticBrdf good(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/gold_ggx.json"));
  // the sanitizer job (tests/common/sanitized.hpp) places the bump at the two ends only
  const std::vector<double> centres = test_support::kSanitized
                                          ? std::vector<double>{1.0, 89.0}
                                          : std::vector<double>{1.0, 30.0, 63.0, 86.0, 89.0};
  for (double centre : centres) {
    const CheckResult b =
        check_white_furnace(test_support::LambdaBump(good, centre, 1, -4e-5, true), fast());
    EXPECT_EQ(b.state(), "FAIL") << "bump at " << centre << " deg: " << b.detail;
    const CheckResult t =
        check_white_furnace(test_support::LambdaBump(good, centre, 1, -4e-6, true), fast());
    EXPECT_TRUE(t.passed) << "a tenth of the bump at " << centre << " deg: " << t.detail;
  }
}

TEST(FiniteCheck, RejectsNanAtGrazing) {
  const AnalyticBrdf good(material(kSmith));
  const test_support::NanAtGrazing bad(good);
  EXPECT_TRUE(check_finite_nonnegative(good, fast()).passed);
  EXPECT_FALSE(check_finite_nonnegative(bad, fast()).passed);
}

// The fused Beckmann + V-cavity path (what eval() runs for such materials) 2% low: the checks
// that integrate or compare eval() alone (reciprocity, energy, the quadratures of d() and
// g1(), chi2) still pass; the two that compare eval() with the general composition fail.
// The composition check catches a defect of 1e-10 relative.
TEST(CompositionCheck, RejectsADefectInTheFusedPathThatNoOtherCheckSees) {
  const AnalyticBrdf copper(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/copper_v_cavity.json"));
  EXPECT_TRUE(check_composition(copper, fast()).passed);
  const test_support::SpecularScaled low(copper, 0.98);
  const CheckReport r = run_checks(low, fast());
  for (const auto& c : r.checks) {
    if (c.name == "composition" || c.name == "sample_weights")
      EXPECT_FALSE(c.passed) << c.name << ": " << c.detail;
    else
      EXPECT_TRUE(c.ok()) << c.name << ": " << c.detail;
  }
  for (double defect : {1e-6, 1e-10}) {
    const test_support::SpecularScaled tiny(copper, 1 - defect);
    EXPECT_FALSE(check_composition(tiny, fast()).passed) << defect;
  }
}

// Several lobes have a composition too: the sum of each lobe's, composed from that lobe's own
// D, G1 and F. The lacquer's equals kd / pi plus the compositions of its two lobes each taken
// as a one-lobe material; it passes the composition and sample-weight checks. A defect in
// eval() (carried into sample()'s weight, as AnalyticBrdf builds it) fails composition at 1e-10
// and sample_weights at 1e-8. Before the lobes had a composition, composition skipped them and
// sample_weights compared eval() with eval(), which no defect fails.
TEST(CompositionCheck, SeveralLobesAreTheSumOfTheirLobesCompositions) {
  const AnalyticBrdf lacquer(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/multi_lobe/two_lobe_lacquer.json"));
  ASSERT_EQ(lacquer.microfacet(), nullptr);
  ASSERT_TRUE(has_composition(lacquer));
  std::vector<AnalyticBrdf> alone;
  for (const MaterialParams<double>& l : lobes_of(lacquer.material())) {
    Material one;
    one.params = l;
    one.params.kd = Rgb<double>(0);
    alone.emplace_back(one);
  }
  const Rgb<double> diffuse = lacquer.material().params.kd / M_PI;
  Pcg32 rng(5);
  for (int i = 0; i < 1000; ++i) {
    const Vec3<double> wi = sample_cosine_hemisphere(rng.next_2d()),
                       wo = sample_cosine_hemisphere(rng.next_2d());
    Rgb<double> sum = diffuse;
    for (const AnalyticBrdf& a : alone) sum += a.composed(wi, wo);
    const Rgb<double> c = lacquer.composition(wi, wo);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(c[k], sum[k], 4e-16 * sum[k]) << i;
  }
  const CheckResult ok = check_composition(lacquer, fast());
  EXPECT_FALSE(ok.skipped);
  EXPECT_LT(ok.value, 0.5) << ok.detail;
  EXPECT_TRUE(check_sampling(lacquer, fast()).second.passed);
  EXPECT_FALSE(check_composition(test_support::SpecularScaled(lacquer, 1 - 1e-10), fast()).passed);
  // sample_weights' threshold is 1e-9 relative, and the defect scales the specular part only
  const CheckResult weights =
      check_sampling(test_support::SpecularScaled(lacquer, 1 - 1e-8), fast()).second;
  EXPECT_FALSE(weights.passed) << weights.detail;
}

TEST(CompositionCheck, PassesEveryBuiltInMaterialWithMargin) {
  for (const auto& e : std::filesystem::recursive_directory_iterator(std::string(BRDFKIT_DATA_DIR) +
                                                                     "/materials")) {
    if (e.path().extension() != ".json") continue;
    const AnalyticBrdf f(load_material(e.path()));
    const CheckResult c = check_composition(f, fast());
    if (c.skipped) continue;
    EXPECT_LT(c.value, 0.5) << e.path() << ": " << c.detail;  // the ratio to the tolerance
  }
}

TEST(EnergyCheck, RejectsAOnePercentExcessWithNonzeroVariance) {
  const test_support::KnownEnergy over(1.01), under(0.99);
  const CheckResult bad = check_energy(over, fast()), good = check_energy(under, fast());
  EXPECT_FALSE(bad.passed);
  EXPECT_FALSE(bad.inconclusive);
  EXPECT_GT(bad.std_error, 0);  // the mutant's estimates do have a spread
  EXPECT_NEAR(bad.value, 1.01, 5 * bad.std_error + 1e-12);
  EXPECT_TRUE(good.passed) << good.detail;
}

// The decision's power, at the stated resolution 3 sigma_target: over 100 seeds an excess of
// 3 sigma_target is caught at least 99 times and never passes, and a material 3 sigma_target
// below 1 passes at least 99 times and never fails (the rest may be inconclusive: at the
// resolution the interval can still straddle 1). One incidence angle keeps it fast; the rule is
// the same.
TEST(EnergyCheck, CatchesAThreeSigmaExcessAndPassesThreeSigmaBelow) {
  CheckOptions o = fast();
  o.energy_theta_deg = {30};
  const double s = o.albedo_sigma;
  const test_support::KnownEnergy over(1 + 3 * s), under(1 - 3 * s);
  int caught = 0, passed = 0, wrong = 0;
  double max_sigma = 0;
  for (std::uint64_t seed = 1; seed <= 100; ++seed) {
    o.seed = seed;
    const CheckResult a = check_energy(over, o), b = check_energy(under, o);
    caught += !a.passed && !a.inconclusive;
    passed += b.passed;
    wrong += a.passed + (!b.passed && !b.inconclusive);
    max_sigma = std::max({max_sigma, a.std_error, b.std_error});
  }
  EXPECT_GE(caught, 99);
  EXPECT_GE(passed, 99);
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(max_sigma, 0.1 * energy_sigma_required(o));  // the test runs near its sigma, not at 0
}

// The issue's case: an estimate far below 1 is a pass at once, whatever the resolution asked
// for (--sigma 1e-7 ran 69.5 s and said inconclusive at 0.66429338 +- 1.6e-7), after the first
// look (16 x 4096 samples per angle).
TEST(EnergyCheck, AnEstimateFarFromTheBoundIsDecidedAtTheFirstLook) {
  CheckOptions o = fast();
  o.albedo_sigma = 1e-7;
  const test_support::KnownEnergy low(0.9), high(1.5);
  const CheckResult a = check_energy(low, o), b = check_energy(high, o);
  EXPECT_TRUE(a.passed) << a.detail;
  EXPECT_FALSE(a.inconclusive);
  EXPECT_EQ(a.samples, o.energy_theta_deg.size() * 16 * 4096);
  EXPECT_FALSE(b.passed);
  EXPECT_FALSE(b.inconclusive);
  EXPECT_EQ(b.samples, o.energy_theta_deg.size() * 16 * 4096);
  // and a built-in material at its default resolution the same
  const AnalyticBrdf red(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/red_plastic.json"));
  const CheckResult c = check_energy(red, o);
  EXPECT_TRUE(c.passed) << c.detail;
  EXPECT_LE(c.samples, 2 * o.energy_theta_deg.size() * 16 * 4096) << c.detail;
}

// Inconclusive only while the interval straddles the bound: an energy just below 1 with a
// budget too small to separate it.
TEST(EnergyCheck, InconclusiveOnlyWhenTheIntervalStraddlesTheBound) {
  CheckOptions o = fast();
  o.albedo_sigma = 1e-7;
  o.energy_budget = 4096;
  const test_support::KnownEnergy f(1 - 1e-5);
  const CheckResult r = check_energy(f, o);
  EXPECT_TRUE(r.inconclusive) << r.detail;
  EXPECT_FALSE(r.passed);
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.state(), "inconclusive");
  // the interval does straddle: value within k sigma of the bound
  const double k = energy_quantile(o);
  EXPECT_LT(r.value - k * r.std_error, r.threshold);
  EXPECT_GT(r.value + k * r.std_error, r.threshold);
  EXPECT_EQ(energy_looks(o), 1);
}

// The sequential rule's error rate (check_energy's comment proves it <= significance by a union
// bound over angles, channels and looks). Measured where a wrong decision is most likely: an
// energy exactly at the bound (every FAIL is wrong) and just above it (every pass is wrong),
// with a budget of 3 looks and no resolution stop, so that an undecided run uses all of them.
// 100 seeds each at significance 0.05: the stated rate allows 5 wrong decisions in each set.
TEST(EnergyCheck, SequentialDecisionsErrAtMostAtTheStatedRate) {
  CheckOptions o = fast();
  o.energy_theta_deg = {30};
  o.significance = 0.05;
  o.albedo_sigma = 1e-9;  // never stop for resolution: only decisions and the budget stop it
  o.energy_budget = 4096 * 4;
  ASSERT_EQ(energy_looks(o), 3);
  const test_support::KnownEnergy at(1 + 1e-6), above(1 + 1e-6 + 1e-9);
  int wrong_fail = 0, wrong_pass = 0, decided = 0;
  // the sanitizer job (tests/common/sanitized.hpp) runs the first 25 seeds, at most one wrong
  const int seeds = test_support::kSanitized ? 25 : 100, allowed = seeds / 20;
  for (std::uint64_t seed = 1; seed <= static_cast<std::uint64_t>(seeds); ++seed) {
    o.seed = seed;
    const CheckResult a = check_energy(at, o), b = check_energy(above, o);
    wrong_fail += !a.passed && !a.inconclusive;
    wrong_pass += b.passed;
    decided += !a.inconclusive + !b.inconclusive;
  }
  EXPECT_LE(wrong_fail, allowed);
  EXPECT_LE(wrong_pass, allowed);
  std::printf(
      "energy sequential rule at significance 0.05, 3 looks, %d seeds: %d wrong FAIL at "
      "E = bound, %d wrong pass just above it (%d of %d decided)\n",
      seeds, wrong_fail, wrong_pass, decided, 2 * seeds);
}

// The course notes' Gaussian D with the Beckmann Smith G: with a Beckmann proposal its energy
// estimate had sigma 5e-3 and passed at 1.0199; with the Gaussian's own sampler the estimate
// reaches its sigma and shows the excess.
TEST(EnergyCheck, GaussianDWithBeckmannSmithExceedsOne) {
  const AnalyticBrdf f(material(R"({"model":"cook_torrance","distribution":"gaussian","alpha":0.5,
    "masking":"smith_correlated","fresnel":{"type":"none"},"kd":0,"ks":1})"));
  const CheckResult r = check_energy(f, fast());
  EXPECT_FALSE(r.inconclusive);
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.value - energy_quantile(fast()) * r.std_error, r.threshold);  // decided: wholly above
  EXPECT_GT(r.value, 1.02);
}

TEST(AnisotropicSymmetryCheck, RejectsARotatedFrameAndAnOddTerm) {
  const AnalyticBrdf aniso(
      material(R"({"model":"cook_torrance","distribution":"beckmann","alpha_x":0.3,
    "alpha_y":0.1,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5}})"));
  EXPECT_TRUE(check_anisotropic_symmetry(aniso, fast()).passed);
  for (double angle : {0.1, 1e-6}) {
    const test_support::RotatedFrame rotated(aniso, angle);  // breaks y -> -y
    EXPECT_FALSE(check_anisotropic_symmetry(rotated, fast()).passed) << angle;
  }
  for (double eps : {0.01, 1e-6}) {
    const test_support::OddInX odd(aniso, eps);  // breaks phi -> phi + pi
    EXPECT_FALSE(check_anisotropic_symmetry(odd, fast()).passed) << eps;
  }
}

TEST(CheckSuite, EveryBuiltInPhysicalMaterialPasses) {
  int n = 0;
  for (const auto& e :
       std::filesystem::directory_iterator(std::string(BRDFKIT_DATA_DIR) + "/materials")) {
    if (e.path().extension() != ".json") continue;
    const AnalyticBrdf f(load_material(e.path()));
    const CheckReport r = run_checks(f, fast());
    for (const auto& c : r.checks)
      EXPECT_TRUE(c.ok()) << e.path() << ": " << c.name << " " << c.detail;
    ++n;
  }
  EXPECT_GE(n, 5);
}

// A material with several lobes goes through the whole suite (the microfacet checks, which
// are one lobe's, skip); its energy is the lobes' sum, and the chi-square test sees a sampler
// that gives one lobe's probability to the other.
TEST(CheckSuite, TwoLobeMaterialPasses) {
  const AnalyticBrdf f(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/multi_lobe/two_lobe_lacquer.json"));
  const CheckReport r = run_checks(f, fast());
  int run = 0;
  for (const auto& c : r.checks) {
    EXPECT_TRUE(c.ok()) << c.name << " " << c.detail;
    run += !c.skipped;
  }
  EXPECT_GE(run, 6);
}

TEST(EnergyCheck, RejectsTwoLobesWhoseSumExceedsOne) {
  // each lobe alone conserves energy (ks 0.6, F = 1); together they reflect ~1.15
  auto two = [](double ks) {
    const std::string lobe =
        R"("masking": "smith_correlated", "fresnel": {"type": "none"}, "ks": )" +
        std::to_string(ks);
    return AnalyticBrdf(material(R"({"model": "cook_torrance", "kd": 0, "lobes": [
      {"distribution": "ggx", "alpha": 0.1, )" +
                                 lobe + R"(},
      {"distribution": "beckmann", "alpha": 0.2, )" +
                                 lobe + "}]}"));
  };
  const CheckResult bad = check_energy(two(0.6), fast()), good = check_energy(two(0.45), fast());
  EXPECT_FALSE(bad.passed) << bad.value;
  EXPECT_GT(bad.value, 1.1);
  EXPECT_TRUE(good.passed) << good.value << " +- " << good.std_error;
}

// A mixture sampler of a diffuse and two specular lobes: sample() picks the lobes with the
// probabilities `pick`, pdf() states the mixture with the probabilities `p`, and a sample's pdf
// and weight are pdf()'s (as in AnalyticBrdf). With pick != p the sampler draws from another
// density than it states: the bug of a lobe selection that disagrees with its pdf.
class Mixture : public Brdf {
 public:
  Mixture(const Brdf& diffuse, const Brdf& a, const Brdf& b, std::array<double, 3> p,
          std::array<double, 3> pick)
      : d_(diffuse), a_(a), b_(b), p_(p), pick_(pick) {}
  std::string name() const override { return "mixture"; }
  Rgb<double> eval(const Vec3<double>& wi, const Vec3<double>& wo) const override {
    return d_.eval(wi, wo) + a_.eval(wi, wo) + b_.eval(wi, wo);
  }
  double pdf(const Vec3<double>& wo, const Vec3<double>& wi) const override {
    return p_[0] * d_.pdf(wo, wi) + p_[1] * a_.pdf(wo, wi) + p_[2] * b_.pdf(wo, wi);
  }
  BrdfSample sample(const Vec3<double>& wo, const Vec2<double>& u) const override {
    const int i = u.x < pick_[0] ? 0 : u.x < pick_[0] + pick_[1] ? 1 : 2;
    const double lo = i == 0 ? 0 : i == 1 ? pick_[0] : pick_[0] + pick_[1];
    const Brdf& which = i == 0 ? d_ : i == 1 ? a_ : b_;
    BrdfSample s = which.sample(wo, {std::min((u.x - lo) / pick_[i], 0.999999999), u.y});
    if (!s.valid) return s;
    s.pdf = pdf(wo, s.wi);
    s.weight = eval(s.wi, wo) * (s.wi.z / s.pdf);
    return s;
  }
  const MicrofacetView* microfacet() const override { return nullptr; }
  bool claims_isotropy() const override { return true; }

 private:
  const Brdf &d_, &a_, &b_;
  std::array<double, 3> p_, pick_;
};

// How small a selection error chi-square sees: the lobes' probabilities 0.5 : 0.3 picked as
// 0.45 : 0.35 (a tenth of the first lobe's moved to the second).
TEST(Chi2Check, RejectsATwoLobeSamplerWhoseLobeSelectionDisagreesWithItsPdf) {
  const std::string l1 = R"("distribution": "ggx", "alpha": 0.08, "masking": "smith_correlated",
    "fresnel": {"type": "none"})";
  const std::string l2 = R"("distribution": "beckmann", "alpha": 0.4, "masking":
    "smith_correlated", "fresnel": {"type": "none"})";
  const AnalyticBrdf two(
      material(R"({"model": "cook_torrance", "kd": 0.2, "lobes": [{"ks": 0.5, )" + l1 +
               R"(}, {"ks": 0.3, )" + l2 + "}]}"));
  const AnalyticBrdf d(material(R"({"model": "lambert", "kd": 0.2})"));
  const AnalyticBrdf a(material(R"({"model": "cook_torrance", "kd": 0, "ks": 0.5, )" + l1 + "}"));
  const AnalyticBrdf b(material(R"({"model": "cook_torrance", "kd": 0, "ks": 0.3, )" + l2 + "}"));
  const std::array<double, 3> p{0.2, 0.5, 0.3};  // max(kd) : ks_1 : ks_2, as AnalyticBrdf
  EXPECT_TRUE(check_sampling(two, fast()).first.passed);
  EXPECT_TRUE(check_sampling(Mixture(d, a, b, p, p), fast()).first.passed);
  for (const std::array<double, 3>& pick :
       {std::array<double, 3>{0.2, 0.3, 0.5}, std::array<double, 3>{0.2, 0.45, 0.35}}) {
    const auto chi = check_sampling(Mixture(d, a, b, p, pick), fast()).first;
    EXPECT_FALSE(chi.passed) << pick[1] << ": " << chi.detail;
  }
}

}  // namespace

namespace {

// The README's "smallest defect caught" column, asserted: for every deterministic check, its
// mutant at the column's size d fails the check, and at d / 10 passes it (the column is the
// smallest decade caught; the property_checks notebook measures it on the same materials). A
// loosened threshold (isotropy 1e-8 -> 1e-3, the d_normalization band 1e-6 -> 1e-3, the white
// furnace's 1e-5 -> 1e-2, sample weights 1e-9 -> 1e-3) fails here.
TEST(PowerColumn, EveryCheckCatchesItsSmallestDefectAndNotATenthOfIt) {
  using test_support::Factor;
  using test_support::ScaledView;
  using test_support::WeightScaled;
  CheckOptions o;
  o.samples = 1 << 17;
  const std::string base =
      R"({"model":"cook_torrance","distribution":"beckmann","masking":"smith_correlated",
    "fresnel":{"type":"dielectric","eta":1.5},"kd":0.2,"ks":0.8,)";
  const AnalyticBrdf iso(material(base + R"("alpha":0.3})"));
  const AnalyticBrdf aniso(material(base + R"("alpha_x":0.3,"alpha_y":0.1})"));
  const AnalyticBrdf copper(
      load_material(std::string(BRDFKIT_DATA_DIR) + "/materials/copper_v_cavity.json"));
  struct Row {
    const char* check;
    double d;  // the column's smallest defect caught
    std::function<bool(double)> fails;
  };
  const Row rows[] = {
      {"reciprocity", 1e-10,
       [&](double d) {
         return !check_reciprocity(
                     Factor(iso, [d](auto& a, auto& b) { return 1 + d * (a.z - b.z); }), o)
                     .passed;
       }},
      {"composition", 1e-13,
       [&](double d) {
         return !check_composition(test_support::SpecularScaled(copper, 1 - d), o).passed;
       }},
      {"isotropy", 1e-8,
       [&](double d) {
         return !check_isotropy(Factor(iso, [d](auto& a, auto& b) { return 1 + d * (a.x + b.x); }),
                                o)
                     .passed;
       }},
      {"anisotropic_symmetry (rotation)", 1e-11,
       [&](double d) {
         return !check_anisotropic_symmetry(test_support::RotatedFrame(aniso, d), o).passed;
       }},
      {"anisotropic_symmetry (odd in x)", 1e-10,
       [&](double d) {
         return !check_anisotropic_symmetry(test_support::OddInX(aniso, d), o).passed;
       }},
      {"d_normalization", 1e-5,
       [&](double d) { return !check_d_normalization(ScaledView(iso, d, 0), o).passed; }},
      // 2e-5: the band is 1 +- 1e-5, so G1 x (1 - 1e-5) sits on its edge (the notebook's
      // decade search reports 1e-5 from there, after every angle's finest refinement)
      {"white_furnace", 2e-5,
       [&](double d) { return !check_white_furnace(ScaledView(iso, 0, d), o).passed; }},
      {"sample_weights", 1e-9,
       [&](double d) {
         // the weight defect is the same on every sample: 2^12 of them see it as 2^17 do
         CheckOptions few = o;
         few.samples = 1 << 12;
         return !check_sampling(WeightScaled(iso, d), few).second.passed;
       }},
  };
  for (const Row& r : rows) {
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_TRUE(r.fails(r.d)) << r.check << ": a defect of " << r.d << " is not caught";
    EXPECT_FALSE(r.fails(r.d / 10))
        << r.check << ": a defect of " << r.d / 10 << " is caught, below the column's smallest";
    std::cout << r.check << ": " << r.d << " caught, " << r.d / 10 << " passes ("
              << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()
              << " s)\n";
  }
}

}  // namespace
