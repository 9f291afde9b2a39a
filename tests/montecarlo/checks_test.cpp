// Every check rejects a deliberately broken model, and passes its physically correct
// counterpart.
#include "brdfkit/montecarlo/checks.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "mutants.hpp"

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
  const AnalyticBrdf notes(material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
    "masking":"smith_correlated","fresnel":{"type":"schlick","f0":0.04,"cosine":"n_dot_wo"}})"));
  const AnalyticBrdf physical(material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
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
  EXPECT_TRUE(good.passed) << good.value << " +- " << good.std_error;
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
  const AnalyticBrdf aniso(material(R"({"model":"cook_torrance","distribution":"beckmann","alpha_x":0.3,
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
  const AnalyticBrdf vcav(material(R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,
    "masking":"v_cavity","fresnel":{"type":"none"}})"));
  const test_support::BrokenMicrofacet bad(good, false);
  EXPECT_TRUE(check_white_furnace(good, fast()).passed);
  EXPECT_TRUE(check_white_furnace(vcav, fast()).passed);
  EXPECT_FALSE(check_white_furnace(bad, fast()).passed);
}

TEST(FiniteCheck, RejectsNanAtGrazing) {
  const AnalyticBrdf good(material(kSmith));
  const test_support::NanAtGrazing bad(good);
  EXPECT_TRUE(check_finite_nonnegative(good, fast()).passed);
  EXPECT_FALSE(check_finite_nonnegative(bad, fast()).passed);
}

TEST(CheckSuite, EveryBuiltInPhysicalMaterialPasses) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(BRDFKIT_DATA_DIR) + "/materials")) {
    if (e.path().extension() != ".json") continue;
    const AnalyticBrdf f(load_material(e.path()));
    const CheckReport r = run_checks(f, fast());
    for (const auto& c : r.checks) EXPECT_TRUE(c.ok()) << e.path() << ": " << c.name << " " << c.detail;
    ++n;
  }
  EXPECT_GE(n, 5);
}

TEST(CheckSuite, CourseNotesMaterialsFailWhereTheNotesSimplify) {
  const std::string dir = std::string(BRDFKIT_DATA_DIR) + "/materials/course_notes/";
  auto failed = [&](const std::string& file) {
    const AnalyticBrdf f(load_material(dir + file));
    const CheckReport r = run_checks(f, fast());
    EXPECT_FALSE(r.ok()) << file;
    std::vector<std::string> names;
    for (const auto& c : r.checks)
      if (!c.ok()) names.push_back(c.name);
    return names;
  };
  EXPECT_EQ(failed("notes_cook_torrance.json"), std::vector<std::string>{"reciprocity"});
  EXPECT_EQ(failed("notes_schlick_n_dot_wo.json"), std::vector<std::string>{"reciprocity"});
  EXPECT_EQ(failed("notes_pi_denominator.json"), std::vector<std::string>{"energy"});
}

}  // namespace
