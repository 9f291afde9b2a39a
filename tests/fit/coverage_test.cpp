// The fit's 1-sigma is a claim about repeated measurements: over many noisy re-measurements of
// one known material, each free parameter should land within its own 1-sigma of the truth about
// 68.3% of the time and within 2-sigma about 95.4% of the time. These tests re-measure a
// material with the virtual gonioreflectometer (the same directions, fresh log-normal noise
// each time), fit every table, and count z = (fitted - true) / sigma over all free parameters
// of all fits. The band asked of the fraction within 1-sigma is [0.6, 0.76], within 2-sigma
// >= 0.9.
//
// How wide the band is in standard errors: over n independent trials a fraction p has the
// binomial standard error sqrt(p (1 - p) / n): 0.021 at p = 0.683, n = 480 (60 fits x 8 free
// parameters), so [0.6, 0.76] is -3.9 ... +3.6 of them, and 0.9 is 5.6 standard errors
// (0.0096) below 0.954. The 8 parameters of one fit are not independent trials, though (kd_r,
// kd_g, kd_b see the same noise, ks and alpha trade off): the spread of the per-fit fractions
// between fits gives the honest standard error, which the test prints (0.04 for 60 fits, so
// the quick test's 1-sigma band is about +-2 of those; the wide one's 300 fits make it +-4.5).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "mutants.hpp"
#include "sanitized.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

struct Coverage {
  std::vector<std::vector<double>> z;  // per fit, per free parameter
  std::map<std::string, std::vector<double>> by_name;

  std::size_t count() const { return z.size() * z.front().size(); }
  // fraction of |z| <= k when every sigma is multiplied by scale
  double within(double k, double scale = 1) const {
    std::size_t n = 0;
    for (const auto& f : z)
      for (double v : f) n += std::abs(v) <= k * scale;
    return static_cast<double>(n) / static_cast<double>(count());
  }
  static double binomial(double p, std::size_t n) {
    return std::sqrt(p * (1 - p) / static_cast<double>(n));
  }
  // standard error of the 1-sigma fraction from the spread of the per-fit fractions
  double between_fits() const {
    std::vector<double> per;
    for (const auto& f : z) {
      double in = 0;
      for (double v : f) in += std::abs(v) <= 1;
      per.push_back(in / static_cast<double>(f.size()));
    }
    double m = 0, v = 0;
    for (double f : per) m += f;
    m /= static_cast<double>(per.size());
    for (double f : per) v += (f - m) * (f - m);
    return std::sqrt(v / static_cast<double>(per.size() - 1) / static_cast<double>(per.size()));
  }
  void print(const char* what) const {
    std::printf(
        "%s: %zu parameters (%zu fits): within 1 sigma %.3f (binomial s.e. %.3f, between-fit s.e. "
        "%.3f), "
        "within 2 sigma %.3f (binomial s.e. %.4f)\n",
        what, count(), z.size(), within(1), binomial(0.683, count()), between_fits(), within(2),
        binomial(0.954, count()));
    std::printf(
        "  mutants: sigma x 0.7: within 1 sigma %.3f, within 2 sigma %.3f; sigma x 1.3: within 1 "
        "sigma %.3f\n",
        within(1, 0.7), within(2, 0.7), within(1, 1.3));
    for (const auto& [name, v] : by_name) {
      double m = 0, ss = 0;
      for (double x : v) m += x, ss += x * x;
      std::printf("  %-12s mean z %+.2f, rms z %.2f\n", name.c_str(),
                  m / static_cast<double>(v.size()), std::sqrt(ss / static_cast<double>(v.size())));
    }
  }
};

Coverage coverage(const std::string& json, const std::string& grid, double noise, int fits) {
  const Material truth = test_support::material(json);
  const AnalyticBrdf f(truth);
  const std::vector<double> want = pack(lobes_of(truth));
  const std::vector<bool> free = free_parameters(lobes_of(truth));
  Coverage c;
  for (int k = 0; k < fits; ++k) {
    measured::GonioOptions go = measured::parse_grid(grid);
    go.noise = noise;
    go.seed = 1000 + static_cast<std::uint64_t>(k);
    const measured::Table data = measured::measure(f, go, "truth");
    FitOptions o;
    o.threads = 1;
    o.starts = 1;  // the template is the truth: every start ends at the same minimum
    const FitResult r = fit::fit(data, truth, o);
    EXPECT_TRUE(r.at_bound.empty()) << json << ": a parameter at a limit has no Gaussian sigma";
    // these sigmas are calibrated (the rates below), so the fit must not call any of them no
    // error bar: the false-alarm side of SigmaDrift (closed_loop_test.cpp has the other)
    for (const SigmaDrift& d : r.sigma_drift)
      EXPECT_LE(d.factor, FitResult::kSigmaDriftLimit) << json << ": " << d.parameter;
    const std::vector<double> got = pack(lobes_of(r.material));
    std::vector<double> zs;
    for (std::size_t p = 0; p < want.size(); ++p) {
      if (!free[p]) continue;
      const std::string name = parameter_name(static_cast<int>(p));
      const double z = (got[p] - want[p]) / r.sigma.at(name).get<double>();
      zs.push_back(z);
      c.by_name[name].push_back(z);
    }
    c.z.push_back(zs);
  }
  return c;
}

// The band, and two mutants it must reject: the same fits with every sigma 30% too small and
// 30% too large (a 0.7 sigma holds 52% of a Gaussian, 1.3 sigma 81%).
void expect_calibrated(const Coverage& c) {
  EXPECT_GE(c.within(1), 0.6);
  EXPECT_LE(c.within(1), 0.76);
  EXPECT_GE(c.within(2), 0.9);
  EXPECT_TRUE(c.within(1, 0.7) < 0.6 || c.within(2, 0.7) < 0.9) << "sigma x 0.7 is not rejected";
  EXPECT_GT(c.within(1, 1.3), 0.76) << "sigma x 1.3 is not rejected";
}

const char* kPlastic =
    R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":[0.4,0.2,0.1],"ks":[0.5,0.5,0.5]})";
const char* kSchlickVCavity =
    R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.08,"masking":"v_cavity","fresnel":{"type":"schlick","f0":0.5},"kd":[0.05,0.1,0.2],"ks":[0.9,0.7,0.5]})";

// Gold with per-channel conductor Fresnel (data/materials/gold_beckmann_smith.json's n, k):
// 13 free parameters: kd and ks per channel, alpha, and the six n, k.
const char* kGoldPerChannel =
    R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.25,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":[0.2211,0.4283,1.3319],"k":[3.2154,2.4599,1.8693]},"kd":0.02,"ks":1})";

TEST(FitSigmaCoverage, PerChannelConductorSigmasAtTheGaussianRates) {
  const Coverage c = coverage(kGoldPerChannel, "random:20000", 0.01, 24);
  c.print("gold, per-channel n and k, 20000 random directions, 1% noise");
  expect_calibrated(c);
}

// Two specular lobes (data/materials/multi_lobe/two_lobe_lacquer.json: a GGX clear coat over a
// broad Beckmann lobe, 13 free parameters): the same sandwich sigma, the same band. 72 fits:
// with 24 (as for gold) the spread between fits (s.e. 0.054 of the 1-sigma fraction) left the
// sigma x 1.3 mutant inside the band (0.747), so the test could not tell a calibrated sigma
// from one 30% too large; with 72 the between-fit s.e. is 0.028 and both mutants fall out.
const char* kTwoLobes = R"({"model": "cook_torrance", "kd": [0.18, 0.05, 0.03], "lobes": [
    {"ks": 0.9, "distribution": "ggx", "alpha": 0.06, "masking": "smith_correlated",
     "fresnel": {"type": "dielectric", "eta": 1.5}},
    {"ks": [0.5, 0.25, 0.2], "distribution": "beckmann", "alpha": 0.35,
     "masking": "smith_separable", "fresnel": {"type": "schlick", "f0": 0.04}}]})";

// The sanitizer build (sanitized.hpp) runs 8 of the 72 fits, each checked for a finite z and no
// parameter at a bound: the rates need all 72, and are decided in the Release suite.
TEST(FitSigmaCoverage, TwoLobeSigmasAtTheGaussianRates) {
  if (test_support::kSanitized) {
    const Coverage c = coverage(kTwoLobes, "random:20000", 0.01, 8);
    for (const auto& f : c.z)
      for (double z : f) EXPECT_TRUE(std::isfinite(z));
    std::printf("sanitizer build: 8 of the 72 fits (the rates are decided in the Release suite)\n");
    return;
  }
  const Coverage c = coverage(kTwoLobes, "random:20000", 0.01, 72);
  c.print("two lobes (GGX + Beckmann), 20000 random directions, 1% noise");
  expect_calibrated(c);
}

TEST(FitSigmaCoverage, WithinOneAndTwoSigmaAtTheGaussianRates) {
  const Coverage c = coverage(kPlastic, "astm-like", 0.01, 60);
  c.print("plastic, astm-like grid, 1% noise");
  expect_calibrated(c);
}

// wide (ctest -L wide): 300 fits of the plastic, 100 of a glossier Schlick material.
TEST(FitSigmaCoverage, DISABLED_WideManyFitsTwoMaterials) {
  const Coverage c = coverage(kPlastic, "astm-like", 0.01, 300);
  c.print("plastic, astm-like grid, 1% noise");
  expect_calibrated(c);
  const Coverage s = coverage(kSchlickVCavity, "astm-like", 0.02, 100);
  s.print("Schlick + V-cavity, alpha 0.08, astm-like grid, 2% noise");
  expect_calibrated(s);
}

}  // namespace
