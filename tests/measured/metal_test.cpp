// The metals' F82-tint parameters (measured/metal.hpp): the CIE integration and its white
// balance on a spectrally flat n, k, where the answer is known in closed form, and the shipped
// tables as `brdfkit metals` prints them.
#include "brdfkit/measured/metal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>

#include "brdfkit/brdf/named_metals.hpp"
#include "brdfkit/fresnel/conductor.hpp"
#include "brdfkit/fresnel/f82_tint.hpp"
#include "brdfkit/fresnel/schlick.hpp"
#include "temp.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;

const measured::Colorimetry& cie() {
  static const measured::Colorimetry c =
      measured::Colorimetry::load(std::filesystem::path(BRDFKIT_DATA_DIR) / "cie");
  return c;
}

// A refractiveindex.info table with the same n, k at 300 and 900 nm (flat in between)
std::string flat_table(const std::string& name, double n, double k) {
  const std::string path = test_support::temp_path(name + ".yml").string();
  std::ofstream(path) << "DATA:\n  - type: tabulated nk\n    data: |\n        0.3 " << n << " " << k
                      << "\n        0.9 " << n << " " << k << "\n";
  return path;
}

// A flat spectrum keeps its value in every channel once white-balanced: f0 is the conductor's
// F(1) and the tint F(1/7) / Schlick(1/7, f0), in each channel, to the rounding of the sums
// (1e-12); the F82 error is that of the curve against the one-wavelength conductor. Without the
// white balance a flat 1 maps 4.0e-4 away from (1, 1, 1) in its worst channel (the IEC matrix's
// 4 digits and the 1 nm sums), 4e8 times the tolerance.
TEST(MetalF82, AFlatSpectrumGivesTheConductorsOwnValuesInEveryChannel) {
  for (const auto& [n, k] : {std::pair{0.2, 3.2}, {1.5, 7.6}, {3.0, 3.3}}) {
    const std::string file = flat_table("flat", n, k);
    const measured::MetalF82 m = measured::metal_f82(file, cie());
    const double f0 = fresnel_conductor(1.0, n, k);
    const double tint = fresnel_conductor(kF82Cosine, n, k) / fresnel_schlick(kF82Cosine, f0);
    double worst = 0;
    for (int j = 0; j <= 1024; ++j) {
      const double mu = j / 1024.0;
      worst =
          std::max(worst, std::abs(fresnel_f82_tint(mu, f0, tint) - fresnel_conductor(mu, n, k)));
    }
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(m.f0[c], f0, 1e-12) << n << " " << k;
      EXPECT_NEAR(m.tint[c], tint, 1e-12) << n << " " << k;
    }
    EXPECT_NEAR(m.max_error, worst, 1e-12);
    // the unbalanced sRGB of a flat 1 is not (1, 1, 1): the balance is what makes the test pass
    std::vector<double> nm, one;
    for (int w = measured::kMetalFirstNm; w <= measured::kMetalLastNm; ++w)
      nm.push_back(w), one.push_back(1);
    const Rgb<double> white = measured::xyz_to_linear_srgb(cie().xyz(nm, one));
    EXPECT_GT(std::max({std::abs(white.x - 1), std::abs(white.y - 1), std::abs(white.z - 1)}),
              1e-4);
  }
}

// A table that does not cover 380-780 nm is refused, naming the file.
TEST(MetalF82, ATableShortOfTheVisibleIsRefused) {
  const std::string path = test_support::temp_path("short.yml").string();
  std::ofstream(path) << "DATA:\n  - type: tabulated nk\n    data: |\n        0.4 0.2 3\n"
                         "        0.9 0.2 3\n";
  try {
    measured::metal_f82(path, cie());
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("short.yml"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("380-780"), std::string::npos) << e.what();
  }
}

// The shipped metals: every F82 curve within 0.026 of the CIE-integrated exact conductor
// Fresnel (the largest, chromium's, is 0.0251; silver's is 0.0020), F(1) and F(1/7) on the
// integrated values by construction, and gold's red f0 outside [0, 1] (gold lies outside the
// sRGB gamut), which `brdfkit metals` reports.
TEST(MetalF82, TheShippedMetalsAreWithinTheirStatedErrors) {
  const auto tables = measured::metal_tables();
  ASSERT_EQ(tables.size(), 9u);
  for (const std::string& t : tables) {
    const measured::MetalF82 m = measured::metal_f82(t, cie());
    EXPECT_LT(m.max_error, 0.026) << m.name;
    EXPECT_GT(m.max_error, 1e-3) << m.name;  // F82 is an approximation: never exact
    const auto nk = read_nk_table(t);
    const Rgb<double> at1 = measured::metal_reflectance_rgb(nk, cie(), 1.0, t);
    const Rgb<double> at_mb = measured::metal_reflectance_rgb(nk, cie(), kF82Cosine, t);
    const Rgb<double> f = fresnel_f82_tint(kF82Cosine, m.f0, m.tint);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(m.f0[c], at1[c], 1e-15) << m.name;
      EXPECT_NEAR(f[c], at_mb[c], 1e-12) << m.name;
    }
    const bool gold = m.name == "Au_Johnson";
    EXPECT_EQ(m.f0.x > 1, gold) << m.name << " f0_r " << m.f0.x;
  }
}

// The conductor fit on a flat spectrum, whose white-balanced reflectance is the one-wavelength
// conductor's own curve in every channel: the fit finds that (eta, k). Its grid ends at a step of
// 5.6e-5 in log eta and 8.1e-5 in log k (metal.cpp: the 61-point grid's step over six
// quarterings), so each lands within half a step, a relative 1e-4, of the truth, and the curve
// within (|dF/dlog eta| + |dF/dlog k|) times half a step: 3e-5 where those slopes stay below 0.5
// (they do on these three).
TEST(MetalConductor, AFlatSpectrumGivesItsOwnEtaAndKInEveryChannel) {
  for (const auto& [n, k] : {std::pair{0.2, 3.0}, std::pair{1.5, 0.5}, std::pair{2.9, 3.3}}) {
    const measured::MetalConductor m = measured::metal_conductor(flat_table("flat", n, k), cie());
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(m.eta[c], n, 1e-4 * n) << "n " << n << " k " << k << " channel " << c;
      EXPECT_NEAR(m.k[c], k, 1e-4 * k) << "n " << n << " k " << k << " channel " << c;
    }
    EXPECT_LT(m.max_error, 3e-5) << "n " << n << " k " << k;
  }
}

// The shipped metals as the conductor, within the errors the README states: gold's red falls
// short of its 1.038 at normal incidence, which no conductor reaches (0.0377, under 0.038);
// every other metal within 0.0031 (copper's 0.0030 the largest).
TEST(MetalConductor, TheShippedMetalsAreWithinTheirStatedErrors) {
  for (const std::string& t : measured::metal_tables()) {
    const measured::MetalConductor m = measured::metal_conductor(t, cie());
    const bool gold = m.name == "Au_Johnson";
    EXPECT_LT(m.max_error, gold ? 0.038 : 0.0031) << m.name;
    if (gold) {
      EXPECT_EQ(m.max_error_channel, 0);
    }
  }
}

// The compiled-in table of named metals (brdf/named_metals.hpp) is what the method gives today,
// for every shipped table and no other. f0 and the tint are sums, to the 9 digits they are
// written with (1e-8 relative); eta and k are the best point of a grid search, which a change of
// the last bit in a sum may move by a step: within two final steps (1.2e-4 relative for eta,
// 1.7e-4 for k: metal.cpp's 5.6e-5 and 8.1e-5 in their logs); the errors move with them, within
// 1e-5.
TEST(MetalTable, TheNamedMetalsAreWhatTheMethodGivesToday) {
  const auto tables = measured::metal_tables();
  std::string rows;
  bool same = tables.size() == std::size(kNamedMetals);
  auto g = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.9g", v);
    return std::string(b);
  };
  auto close = [](double a, double b, double rel) {
    return std::abs(a - b) <= rel * std::max(1.0, std::abs(b));
  };
  for (std::size_t i = 0; i < tables.size(); ++i) {
    const measured::MetalConductor mc = measured::metal_conductor(tables[i], cie());
    const measured::MetalF82 mf = measured::metal_f82(tables[i], cie());
    auto rgb = [&](const Rgb<double>& v) {
      return "{" + g(v.x) + ", " + g(v.y) + ", " + g(v.z) + "}";
    };
    rows += "    {\"" + mc.name + "\", " + rgb(mc.eta) + ", " + rgb(mc.k) + ", " + g(mc.max_error) +
            ", " + rgb(mf.f0) + ", " + rgb(mf.tint) + ", " + g(mf.max_error) + "},\n";
    if (!same) continue;
    const NamedMetal& n = kNamedMetals[i];
    same = n.name == mc.name && std::abs(n.conductor_error - mc.max_error) <= 1e-5 &&
           close(n.f82_error, mf.max_error, 1e-8);
    for (int c = 0; c < 3; ++c)
      same = same && std::abs(n.eta[c] - mc.eta[c]) <= 1.2e-4 * mc.eta[c] &&
             std::abs(n.k[c] - mc.k[c]) <= 1.7e-4 * mc.k[c] && close(n.f0[c], mf.f0[c], 1e-8) &&
             close(n.tint[c], mf.tint[c], 1e-8);
  }
  EXPECT_TRUE(same) << "brdf/include/brdfkit/brdf/named_metals.hpp: kNamedMetals should be\n"
                    << rows;
}

}  // namespace
