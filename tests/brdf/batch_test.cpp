#include "brdfkit/brdf/batch.hpp"

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/brdf/material.hpp"
#include "brdfkit/fresnel/conductor.hpp"
#include "brdfkit/fresnel/dielectric.hpp"
#include "sanitized.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <random>
#include <vector>

namespace {

using namespace brdfkit;

// Variants 0-239: every combination with Beckmann or the Gaussian; 240-479: the same with GGX
// (whose Lambda has only the exact form).
constexpr int kVariants = 480;
MaterialParams<double> variant(int v) {
  const bool ggx = v >= 240;
  const int i = v % 240;
  MaterialParams<double> p;
  p.kd = {0.2, 0.3, 0.1};
  p.ks = {0.9, 0.8, 1.0};
  p.distribution = ggx     ? Distribution::ggx
                   : i % 2 ? Distribution::gaussian
                           : Distribution::beckmann;
  p.masking = static_cast<Masking>((i / 2) % 3);
  p.smith_form = (i / 6) % 2 && !ggx ? SmithForm::rational : SmithForm::exact;
  p.fresnel = static_cast<FresnelType>((i / 12) % 5);
  p.schlick_cosine = (i / 60) % 2 ? SchlickCosine::n_dot_wo : SchlickCosine::h_dot_wi;
  p.denominator = (i / 120) % 2 ? Denominator::pi : Denominator::four;
  p.eta = {1.5, 1.6, 1.7};
  if (p.fresnel == FresnelType::conductor) p.eta = {0.2, 0.43, 1.33}, p.k = {3.2, 2.46, 1.87};
  p.f0 = {0.04, 0.5, 0.9};
  p.f82_tint = {0.9, 0.8, 0.7};
  // every second masking step: the same Fresnel parameters in the three channels, which the
  // batch evaluates once per pair ((i / 2) % 2 against the masking's (i / 2) % 3: both kinds
  // for every masking and Fresnel type, fused kernels included)
  if ((i / 2) % 2) {
    p.eta = Rgb<double>(p.eta.y);
    p.k = Rgb<double>(p.k.y);
    p.f0 = Rgb<double>(p.f0.y);
    p.f82_tint = Rgb<double>(p.f82_tint.y);
  }
  p.alpha_x = 0.25;
  p.alpha_y = p.distribution != Distribution::gaussian && i % 3 == 0 ? 0.1 : 0.25;
  update_derived(p);
  return p;
}

struct Pairs {
  std::vector<double> d[6];
  std::vector<float> f[6];
};

Pairs random_pairs(std::size_t n) {
  Pairs p;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i)
    for (int w = 0; w < 2; ++w) {
      const double z = u(rng) * 1.1 - 0.1, r = std::sqrt(std::max(0.0, 1 - z * z)),
                   phi = 6.283185307 * u(rng);
      // normalise in float so both precisions see the same unit vectors
      float v[3] = {static_cast<float>(r * std::cos(phi)), static_cast<float>(r * std::sin(phi)),
                    static_cast<float>(z)};
      for (int k = 0; k < 3; ++k) {
        p.f[3 * w + k].push_back(v[k]);
        p.d[3 * w + k].push_back(v[k]);
      }
    }
  return p;
}

// Runs f once per instruction set the batch evaluator was compiled for and this CPU runs
// (AVX-512, AVX2, SSE4, the portable EMU128), with eval_batch pinned to it.
template <class F>
void for_each_target(F f) {
  const std::vector<BatchTarget> targets = batch_targets();
  ASSERT_FALSE(targets.empty());
  for (const BatchTarget& t : targets) {
    pin_batch_target(t.bits);
    ASSERT_EQ(batch_target_in_use(), t.name);
    SCOPED_TRACE("batch target " + t.name);
    f(t);
  }
  pin_batch_target(0);
}

TEST(BatchEval, EveryTargetCanBePinnedAndThePortableOneIsAmongThem) {
  const std::vector<BatchTarget> targets = batch_targets();
  std::cout << "batch targets on this CPU:";
  for (const BatchTarget& t : targets) std::cout << " " << t.name;
  std::cout << "\n";
  const bool portable = std::any_of(targets.begin(), targets.end(), [](const BatchTarget& t) {
    return t.name == "EMU128" || t.name == "SCALAR";
  });
  EXPECT_TRUE(portable);
  for_each_target([](const BatchTarget&) {});              // asserts that each pin takes effect
  EXPECT_EQ(batch_target_in_use(), targets.front().name);  // unpinned: the best
}

// core::rsqrt on float lanes (the exact Smith's a = wz / sqrt(s2) takes it): the estimate and
// Newton's step, within 2 ulp of the correctly rounded 1 / sqrt(x) on every target, for x from
// the smallest normal float to the largest (4 random mantissas per binade), and finite below.
TEST(BatchEval, RsqrtOfFloatLanesIsWithinTwoUlp) {
  std::vector<float> x;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> m(1.0f, 2.0f);
  for (int e = -126; e <= 127; ++e)
    for (int k = 0; k < 4; ++k) x.push_back(std::ldexp(k == 0 ? 1.0f : m(rng), e));
  x.push_back(std::numeric_limits<float>::max());
  for (const float tiny : {0.0f, std::numeric_limits<float>::denorm_min(), 1e-40f})
    x.push_back(tiny);
  x.resize((x.size() + 63) / 64 * 64, 1.0f);
  std::vector<float> out(x.size());
  for_each_target([&](const BatchTarget&) {
    detail::rsqrt_lanes(x, out);
    double worst = 0;
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (!(x[j] >= std::numeric_limits<float>::min())) {
        EXPECT_TRUE(std::isfinite(out[j]) && out[j] > 1e18f) << x[j] << " -> " << out[j];
        continue;
      }
      const float ref = static_cast<float>(1.0 / std::sqrt(static_cast<double>(x[j])));
      const double ulp = std::nextafter(ref, INFINITY) - ref;
      worst = std::max(worst, std::abs(static_cast<double>(out[j]) - ref) / ulp);
      EXPECT_LE(std::abs(static_cast<double>(out[j]) - ref), 2 * ulp) << x[j];
    }
    std::cout << batch_target_in_use() << ": rsqrt worst " << worst << " ulp\n";
  });
}

TEST(BatchEval, MatchesScalarEvaluationForEveryVariant) {
  for_each_target([](const BatchTarget&) {
    const std::size_t n = 1000;  // not a multiple of the tile size
    Pairs in = random_pairs(n);
    for (int i = 0; i < kVariants; ++i) {
      const MaterialParams<double> pd = variant(i);
      const MaterialParams<float> pf = cast_params<float>(pd);
      std::vector<double> rd(n), gd(n), bd(n);
      std::vector<float> rf(n), gf(n), bf(n);
      eval_batch(pd, {in.d[0], in.d[1], in.d[2]}, {in.d[3], in.d[4], in.d[5]}, {rd, gd, bd});
      eval_batch(pf, {in.f[0], in.f[1], in.f[2]}, {in.f[3], in.f[4], in.f[5]}, {rf, gf, bf});
      for (std::size_t j = 0; j < n; ++j) {
        const Vec3<double> wi(in.d[0][j], in.d[1][j], in.d[2][j]),
            wo(in.d[3][j], in.d[4][j], in.d[5][j]);
        const Rgb<double> ref = eval_material(pd, wi, wo);
        const double tol = 1e-12 * std::max(1.0, std::abs(ref.x));
        EXPECT_NEAR(rd[j], ref.x, tol) << "variant " << i << " pair " << j;
        EXPECT_NEAR(bd[j], ref.z, 1e-12 * std::max(1.0, std::abs(ref.z))) << "variant " << i;
        // float batch against the double reference: 1e-5 relative with a 1e-6 absolute floor;
        // grazing pairs where float cannot represent the cosine product are covered by the stress
        // test instead
        if (wi.z > 1e-3 && wo.z > 1e-3) {
          EXPECT_NEAR(rf[j], ref.x, 1e-6 + 2e-5 * std::abs(ref.x))
              << "variant " << i << " pair " << j;
          EXPECT_NEAR(gf[j], ref.y, 1e-6 + 2e-5 * std::abs(ref.y))
              << "variant " << i << " pair " << j;
          EXPECT_NEAR(bf[j], ref.z, 1e-6 + 2e-5 * std::abs(ref.z))
              << "variant " << i << " pair " << j;
        }
        EXPECT_TRUE(std::isfinite(rf[j]) && rf[j] >= 0);
      }
    }
  });
}

// Several lobes: the batch sum of the lobes against the scalar eval_material of the material,
// on 10,000 pairs (more than two of the lobe sum's 4096-pair tiles), double to 1e-12 and float
// to the tolerance above; a material whose second lobe is dropped differs.
TEST(BatchEval, SeveralLobesSumLikeTheScalarMaterial) {
  Material m;
  m.params = variant(5);
  m.lobes = {variant(250), variant(77)};
  for (MaterialParams<double>& l : m.lobes) l.kd = Rgb<double>(0);
  const std::vector<MaterialParams<double>> ld = lobes_of(m);
  std::vector<MaterialParams<float>> lf;
  for (const auto& l : ld) lf.push_back(cast_params<float>(l));
  const std::size_t n = 10000;
  Pairs in = random_pairs(n);
  std::vector<double> rd(n), gd(n), bd(n);
  std::vector<float> rf(n), gf(n), bf(n), r1(n), g1(n), b1(n);
  eval_batch(std::span<const MaterialParams<double>>(ld), {in.d[0], in.d[1], in.d[2]},
             {in.d[3], in.d[4], in.d[5]}, {rd, gd, bd});
  eval_batch(std::span<const MaterialParams<float>>(lf), {in.f[0], in.f[1], in.f[2]},
             {in.f[3], in.f[4], in.f[5]}, {rf, gf, bf});
  eval_batch(std::span<const MaterialParams<float>>(lf.data(), 2), {in.f[0], in.f[1], in.f[2]},
             {in.f[3], in.f[4], in.f[5]}, {r1, g1, b1});
  std::size_t differ = 0;
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3<double> wi(in.d[0][j], in.d[1][j], in.d[2][j]),
        wo(in.d[3][j], in.d[4][j], in.d[5][j]);
    const Rgb<double> ref = eval_material(m, wi, wo);
    EXPECT_NEAR(rd[j], ref.x, 1e-12 * std::max(1.0, std::abs(ref.x))) << j;
    EXPECT_NEAR(gd[j], ref.y, 1e-12 * std::max(1.0, std::abs(ref.y))) << j;
    EXPECT_NEAR(bd[j], ref.z, 1e-12 * std::max(1.0, std::abs(ref.z))) << j;
    if (wi.z > 1e-3 && wo.z > 1e-3) {
      EXPECT_NEAR(rf[j], ref.x, 1e-6 + 2e-5 * std::abs(ref.x)) << j;
      EXPECT_NEAR(bf[j], ref.z, 1e-6 + 2e-5 * std::abs(ref.z)) << j;
      differ += std::abs(r1[j] - ref.x) > 1e-6 + 2e-5 * std::abs(ref.x);
    }
  }
  EXPECT_GT(differ, n / 4);  // without the third lobe the comparison fails
  std::vector<float> a(4);
  EXPECT_THROW(
      eval_batch(std::span<const MaterialParams<float>>(), {a, a, a}, {a, a, a}, {a, a, a}),
      std::invalid_argument);
}

TEST(BatchEval, RejectsMismatchedLengths) {
  std::vector<float> a(4), b(3);
  MaterialParams<float> p;
  EXPECT_THROW(eval_batch(p, {a, a, a}, {a, a, b}, {a, a, a}), std::invalid_argument);
}

// The conductor's float range (fresnel_conductor): its division-free terms are ~big^4 in the
// denominator, so float lanes either prove eta and k in range (conductor_in_float_range, at
// the edges of which the first material sits) or test the lanes and rescale. Materials from
// |eta + i k| ~ 1e-9 (underflow without the rescaling) to 1e6 (overflow), through the fused
// Beckmann + V-cavity loop and the general one, on every target, against the double scalar
// path to the tolerance above. Mutants: always taking the proven path fails the second, third
// and fourth materials; a proof bound of 1e12 instead of 1e8 fails the second.
TEST(BatchEval, ConductorStaysInFloatRangeFromTinyToHugeIndices) {
  struct Case {
    Rgb<double> eta, k;
    bool proven;
  };
  const Case cases[] = {{{7000, 2e-4, 1.0}, {0, 1e-4, 1e-4}, true},
                        {{1e5, 3e5, 3}, {3, 0, 2e5}, false},
                        {{1e6, 1e6, 3}, {1e6, 0, 1e6}, false},
                        {{1e-8, 2e-8, 1e-9}, {0, 1e-8, 0}, false},
                        {{0.5, 0.01, 1e-3}, {0, 0, 1e-9}, false}};
  // 5000 pairs: above the float batch's Fresnel-table length (2048), so each case runs the table
  // where its build's test accepts one, the formula where it refuses (as below 2048 pairs)
  Pairs in = random_pairs(5000);
  // and the retro-reflection at the normal, where cos_d = 1 and s^2 = 0: there the tiny
  // indices' big is eta^2 and their denominator ~eta^6 (below float's range for eta < 1e-7)
  for (int c = 0; c < 6; ++c) {
    in.f[c].push_back(c % 3 == 2 ? 1.0f : 0.0f);
    in.d[c].push_back(c % 3 == 2 ? 1.0 : 0.0);
  }
  const std::size_t n = in.f[0].size();
  for (const Case& cs : cases)
    for (auto masking : {Masking::v_cavity, Masking::smith_correlated}) {
      MaterialParams<double> pd;
      pd.kd = Rgb<double>(0);
      pd.ks = {1, 1, 1};
      pd.masking = masking;
      pd.fresnel = FresnelType::conductor;
      pd.eta = cs.eta;
      pd.k = cs.k;
      pd.alpha_x = pd.alpha_y = 0.3;
      update_derived(pd);
      const MaterialParams<float> pf = cast_params<float>(pd);
      bool proven = true;
      for (int c = 0; c < 3; ++c) proven = proven && conductor_in_float_range(pf.eta[c], pf.k[c]);
      EXPECT_EQ(proven, cs.proven) << cs.eta.x;
      for_each_target([&](const BatchTarget&) {
        std::vector<float> rf(n), gf(n), bf(n);
        eval_batch(pf, {in.f[0], in.f[1], in.f[2]}, {in.f[3], in.f[4], in.f[5]}, {rf, gf, bf});
        for (std::size_t j = 0; j < n; ++j) {
          const Vec3<double> wi(in.d[0][j], in.d[1][j], in.d[2][j]),
              wo(in.d[3][j], in.d[4][j], in.d[5][j]);
          if (wi.z <= 1e-3 || wo.z <= 1e-3) continue;
          const Rgb<double> ref = eval_material(pd, wi, wo);
          const float got[3] = {rf[j], gf[j], bf[j]};
          // near eta < 1's critical angle F's slope in cos_d is unbounded: the tolerance adds
          // the error that float's cos_d (~3e-7, a few ulp of its dot product) carries into f
          const Vec3<double> hs = wi + wo;
          const double cd = (wi.x * hs.x + wi.y * hs.y + wi.z * hs.z) /
                            std::sqrt(hs.x * hs.x + hs.y * hs.y + hs.z * hs.z);
          const double dc = 1e-7;
          for (int c = 0; c < 3; ++c) {
            const double fc = fresnel_conductor(cd, pd.eta[c], pd.k[c]);
            const double slope =
                std::abs(fresnel_conductor(std::min(1.0, cd + dc), pd.eta[c], pd.k[c]) -
                         fresnel_conductor(cd - dc, pd.eta[c], pd.k[c])) /
                (std::min(1.0, cd + dc) - (cd - dc));
            const double carried = fc > 0 ? std::abs(ref[c]) / fc * slope * 3e-7 : 0;
            ASSERT_NEAR(got[c], ref[c], 1e-6 + 2e-5 * std::abs(ref[c]) + carried)
                << "eta " << pd.eta[c] << " k " << pd.k[c] << " pair " << j;
          }
        }
      });
    }
}

// The float batch's Fresnel table (brdf/src/segment_table.hpp), for batches of 2048 pairs and
// more: on every target that reads one (AVX-512, AVX2), F of six metals' RGB n, k and four
// dielectrics at 65536 cosines in [0, 1] (the table's test saw 17 per segment) within 2^-21
// (4 float ulp near 1) of the double formula at the same float cosine. Refused where the
// polynomials cannot follow F (TIR's kink, eta 1.01's fall near grazing, F = 0 at normal
// incidence for eta = 1), and there the batch of 4096 pairs is bit for bit the formula's (the
// same pairs in calls of 1024, below the table's length). The test's power: a table of degree 4
// instead of 6 (2.3x the bound for aluminium) is refused by the build's own test, and
// fresnel_table_lanes runs fresnel_table_loop, the batch's own loop (its output x 1.0001 fails
// here on every usable case).
TEST(BatchEval, FresnelTableIsWithinFourUlpOfTheFormulaOrRefused) {
  struct Case {
    const char* name;
    FresnelType type;
    Rgb<double> eta, k;
  };
  const Case usable[] = {{"Au", FresnelType::conductor, {0.18, 0.42, 1.37}, {3.42, 2.35, 1.77}},
                         {"Ag", FresnelType::conductor, {0.15, 0.14, 0.13}, {3.47, 2.6, 2.3}},
                         {"Al", FresnelType::conductor, {1.50, 0.96, 0.62}, {7.6, 6.7, 5.4}},
                         {"Cu", FresnelType::conductor, {0.27, 0.68, 1.22}, {3.6, 2.6, 2.4}},
                         {"Cr", FresnelType::conductor, {3.1, 3.0, 2.2}, {3.3, 3.3, 3.2}},
                         {"Ti", FresnelType::conductor, {2.7, 2.5, 2.2}, {3.8, 3.4, 3.0}},
                         {"water", FresnelType::dielectric, Rgb<double>(1.33), Rgb<double>(0)},
                         {"glass", FresnelType::dielectric, Rgb<double>(1.5), Rgb<double>(0)},
                         {"diamond", FresnelType::dielectric, Rgb<double>(2.42), Rgb<double>(0)},
                         {"RGB glass", FresnelType::dielectric, {1.5, 1.6, 1.7}, Rgb<double>(0)}};
  const Case refused[] = {
      {"eta 0.7 (TIR)", FresnelType::dielectric, Rgb<double>(0.7), Rgb<double>(0)},
      // F falls from 1 at grazing to ~2.5e-5 by cos = 0.14 (82 degrees): degree 6 misses the
      // bound there
      {"eta 1.01", FresnelType::dielectric, Rgb<double>(1.01), Rgb<double>(0)},
      {"eta 1", FresnelType::dielectric, Rgb<double>(1), Rgb<double>(0)},
      {"conductor eta 1, k 0", FresnelType::conductor, {1, 1.5, 1.5}, {0, 1, 1}}};
  const auto params = [](const Case& cs) {
    MaterialParams<double> pd;
    pd.kd = {0.1, 0.2, 0.3};
    pd.ks = {1, 1, 1};
    pd.masking = Masking::smith_correlated;
    pd.fresnel = cs.type;
    pd.eta = cs.eta;
    pd.k = cs.k;
    pd.alpha_x = pd.alpha_y = 0.3;
    update_derived(pd);
    return pd;
  };
  const std::size_t n = 65536;
  std::vector<float> c(n), r(n), g(n), b(n);
  for (std::size_t j = 0; j < n; ++j) c[j] = static_cast<float>(double(j) / double(n - 1));
  const double tol = 1.0 / (1 << 21);
  const auto worst_of = [&](const MaterialParams<float>& pf) {
    double worst = 0;
    for (std::size_t j = 0; j < n; ++j)
      for (int ch = 0; ch < 3; ++ch) {
        const double want = pf.fresnel == FresnelType::conductor
                                ? fresnel_conductor<double>(c[j], pf.eta[ch], pf.k[ch])
                                : fresnel_dielectric<double>(c[j], pf.eta[ch]);
        const double got = (ch == 0 ? r : ch == 1 ? g : b)[j];
        worst = std::max(worst, std::abs(got - want) / want);
      }
    return worst;
  };
  for (const Case& cs : usable) {
    const MaterialParams<float> pf = cast_params<float>(params(cs));
    const detail::TableReport rep = detail::fresnel_table_report(pf);
    EXPECT_TRUE(rep.usable) << cs.name << ": build's worst " << rep.worst_error;
    for_each_target([&](const BatchTarget& t) {
      const bool read = detail::fresnel_table_lanes(pf, c, {r, g, b});
      EXPECT_EQ(read, t.name == "AVX3" || t.name == "AVX2") << cs.name;
      if (!read) return;
      const double worst = worst_of(pf);
      EXPECT_LE(worst, tol) << cs.name;
      std::cout << t.name << " " << cs.name << ": table within " << worst / tol
                << " of 2^-21 (build's test " << rep.worst_error / tol << ")\n";
    });
  }
  for (const Case& cs : refused) {
    const MaterialParams<double> pd = params(cs);
    const MaterialParams<float> pf = cast_params<float>(pd);
    EXPECT_FALSE(detail::fresnel_table_report(pf).usable) << cs.name;
    EXPECT_FALSE(detail::fresnel_table_lanes(pf, c, {r, g, b})) << cs.name;
    const Pairs in = random_pairs(4096);
    std::vector<float> whole[3], parts[3];
    for (auto* v : {whole, parts})
      for (int ch = 0; ch < 3; ++ch) v[ch].assign(4096, 0);
    eval_batch(pf, {in.f[0], in.f[1], in.f[2]}, {in.f[3], in.f[4], in.f[5]},
               {whole[0], whole[1], whole[2]});
    for (std::size_t s = 0; s < 4096; s += 1024) {
      const auto sub = [&](const std::vector<float>& v) {
        return std::span<const float>(v.data() + s, 1024);
      };
      const auto out = [&](std::vector<float>& v) { return std::span<float>(v.data() + s, 1024); };
      eval_batch(pf, {sub(in.f[0]), sub(in.f[1]), sub(in.f[2])},
                 {sub(in.f[3]), sub(in.f[4]), sub(in.f[5])},
                 {out(parts[0]), out(parts[1]), out(parts[2])});
    }
    for (int ch = 0; ch < 3; ++ch) EXPECT_EQ(whole[ch], parts[ch]) << cs.name;
  }
  // power: aluminium's table at degree 4
  const MaterialParams<float> al = cast_params<float>(params(usable[2]));
  const detail::TableReport weak = detail::fresnel_table_report(al, 4);
  EXPECT_FALSE(weak.usable) << weak.worst_error;
  std::cout << "Al at degree 4: build's test measures " << weak.worst_error / tol
            << " of 2^-21 and refuses it\n";
}

// The float batch's exact Beckmann Lambda table (segment_table.hpp): on every target that reads
// it, Lambda = num / den at 2^16 arguments in [0, 4.5] and at 0, the horizon's floor 1e-30 and
// FLT_MAX (along the normal) within 2^-22 (1 + Lambda) of the double formula
// (beckmann_lambda_exact_a in double: its erfc form), the bound G and G1 inherit. Power: a
// table of degree 3 instead of 5 (errors ~5e-6) is refused by the build's own test.
TEST(BatchEval, LambdaTableIsWithinTwoToTheMinus22OfTheFormula) {
  const detail::TableReport rep = detail::lambda_table_report();
  EXPECT_TRUE(rep.usable) << rep.worst_error;
  const double tol = 1.0 / (1 << 22);
  std::vector<float> a;
  for (int j = 0; j < 65536 - 64; ++j) a.push_back(static_cast<float>(4.5 * j / (65536 - 65)));
  for (float v : {0.0f, 1e-30f, 1e-20f, 1e-6f, 3.999999f, 4.0f, 8.0f, 1e10f,
                  std::numeric_limits<float>::max()})
    a.push_back(v);
  while (a.size() % 64) a.push_back(2.0f);
  std::vector<float> num(a.size()), den(a.size());
  for_each_target([&](const BatchTarget& t) {
    const bool read = detail::lambda_table_lanes(a, num, den);
    EXPECT_EQ(read, t.name == "AVX3" || t.name == "AVX2");
    if (!read) return;
    double worst = 0;
    for (std::size_t j = 0; j < a.size(); ++j) {
      const double want = beckmann_lambda_exact_a(static_cast<double>(std::max(a[j], 1e-30f)));
      if (a[j] <= 1e-30f) {  // the horizon: {1, 0}, G1 = 0
        EXPECT_EQ(num[j], 1.0f);
        EXPECT_EQ(den[j], 0.0f);
        continue;
      }
      ASSERT_GT(den[j], 0.0f) << a[j];
      const double got = double(num[j]) / double(den[j]);
      const double e = std::abs(got - want) / (1 + want);
      worst = std::max(worst, e);
      EXPECT_LE(e, tol) << "a " << a[j] << ": " << got << " against " << want;
    }
    std::cout << t.name << ": Lambda table within " << worst / tol << " of 2^-22 (1 + Lambda)"
              << " (build's test " << rep.worst_error / tol << ")\n";
  });
  const detail::TableReport weak = detail::lambda_table_report(3);
  EXPECT_FALSE(weak.usable) << weak.worst_error;
  std::cout << "degree 3: build's test measures " << weak.worst_error / tol
            << " of 2^-22 and refuses it\n";
}

// Grazing and degenerate pairs through the batch kernels (the fused Beckmann + V-cavity float
// loop included): cosines of 0, 1e-8, 1e-6 and 1e-3, below the horizon, alpha from 1e-4 to
// 10. Every value finite and >= 0; every channel against the double scalar path within 1e-4
// (with a tiny absolute floor) wherever both cosines are >= 1e-6, where float still represents
// the geometry.
TEST(BatchEval, GrazingAndDegeneratePairsStayFiniteAndAgree) {
  const double zs[] = {0.0, 1e-8, 1e-6, 1e-3, 0.3, 1.0, -1e-8, -0.5};
  const double phis[] = {0.0, 0.7, 3.14159265358979, 4.0};
  std::vector<float> c[6];
  for (double zi : zs)
    for (double zo : zs)
      for (double pi : phis)
        for (double po : {0.0, 1.3, 3.14159265358979}) {
          const double ri = std::sqrt(1 - zi * zi), ro = std::sqrt(1 - zo * zo);
          const double v[6] = {ri * std::cos(pi),      ri * std::sin(pi),      zi,
                               ro * std::cos(pi + po), ro * std::sin(pi + po), zo};
          for (int k = 0; k < 6; ++k) c[k].push_back(static_cast<float>(v[k]));
        }
  const std::size_t n = c[0].size();
  for (double alpha : {1e-4, 0.01, 0.3, 1.0, 10.0})
    for (int i = 0; i < kVariants; ++i) {
      MaterialParams<double> pd = variant(i);
      pd.alpha_x = pd.alpha_y = alpha;
      update_derived(pd);
      const MaterialParams<float> pf = cast_params<float>(pd);
      std::vector<Rgb<double>> ref(n);
      for (std::size_t j = 0; j < n; ++j)
        ref[j] = eval_material(pd, Vec3<double>(c[0][j], c[1][j], c[2][j]),
                               Vec3<double>(c[3][j], c[4][j], c[5][j]));
      for_each_target([&](const BatchTarget&) {
        std::vector<float> r(n), g(n), b(n);
        eval_batch(pf, {c[0], c[1], c[2]}, {c[3], c[4], c[5]}, {r, g, b});
        for (std::size_t j = 0; j < n; ++j) {
          ASSERT_TRUE(std::isfinite(r[j]) && r[j] >= 0 && std::isfinite(g[j]) && g[j] >= 0 &&
                      std::isfinite(b[j]) && b[j] >= 0)
              << "variant " << i << " alpha " << alpha << " pair " << j << ": " << r[j];
          if (c[2][j] >= 1e-6f && c[5][j] >= 1e-6f) {
            // per pair: float rounding of the inputs and of cos_i cos_o, plus an absolute floor at
            // 1e-7 of the pair's diffuse part (the mirror pairs at cos 1e-6 reach f ~ 1e11)
            const float got[3] = {r[j], g[j], b[j]};
            for (int ch = 0; ch < 3; ++ch)
              EXPECT_NEAR(got[ch], ref[j][ch], 1e-4 * ref[j][ch] + 1e-7 * pd.kd[ch] + 1e-12)
                  << "variant " << i << " alpha " << alpha << " channel " << ch << " cos "
                  << c[2][j] << ", " << c[5][j];
          }
        }
      });
    }
}

// Every fast path against the general composition (AnalyticBrdf::composed: d(), g1() and F
// put together by the textbook formula, the functions the quadrature checks integrate): the
// scalar double eval() (with its fused Beckmann + V-cavity path), the double batch, and the
// float batch on every instruction set it was compiled for that this CPU runs, for all 480
// variants, isotropic and anisotropic, on random pairs with a fifth of the directions
// grazing (cos in [1e-6, 0.05]) and a tenth below the horizon. Per pair the tolerance is
// C eps_T (1 + kappa), kappa the pair's condition number (brdfkit::composition_condition),
// C = 16 in double and in float (float exp and the Lambda's rational h included; measured worst
// ratios 0.27 scalar, 0.29 double batch, 0.23 float batch). Quick: 1e5 pairs per variant (2e4
// in the sanitizer build, sanitized.hpp: every variant and instruction set, 4e3 grazing pairs
// and 2e3 below the horizon each); BRDFKIT_FAST_PATH_PAIRS sets more (the wide label runs 1e6).
struct PathError {
  double worst = 0;  ///< largest error / tolerance
  std::size_t failed = 0;
};

/// ref.composed() at every pair (computed once per variant, compared with every path)
std::vector<Rgb<double>> composition_at(const AnalyticBrdf& ref, const Pairs& in) {
  std::vector<Rgb<double>> r(in.d[0].size());
  for (std::size_t j = 0; j < r.size(); ++j)
    r[j] = ref.composed({in.d[0][j], in.d[1][j], in.d[2][j]}, {in.d[3][j], in.d[4][j], in.d[5][j]});
  return r;
}

template <class Out>
void compare_with_composition(const AnalyticBrdf& ref, const std::vector<Rgb<double>>& composed,
                              const Pairs& in, const Out& got, double eps, double c, PathError& e) {
  const std::size_t n = in.d[0].size();
  for (std::size_t j = 0; j < n; ++j) {
    const Vec3<double> wi(in.d[0][j], in.d[1][j], in.d[2][j]),
        wo(in.d[3][j], in.d[4][j], in.d[5][j]);
    const Rgb<double>& r = composed[j];
    double d = 0;
    for (int ch = 0; ch < 3; ++ch) {
      const double v = got(j, ch);
      const double s = std::max({std::abs(r[ch]), std::abs(v), 1e-200});
      d = std::max(d,
                   std::isfinite(v) && std::isfinite(r[ch]) ? std::abs(v - r[ch]) / s : INFINITY);
    }
    const double bound = d / (c * eps);
    if (bound <= 1 && bound <= e.worst) continue;  // kappa >= 0 only lowers the ratio
    const double ratio = bound / (1 + composition_condition(ref, wi, wo));
    e.worst = std::max(e.worst, ratio);
    e.failed += !(ratio <= 1);
  }
}

Pairs grazing_pairs(std::size_t n, std::uint64_t seed) {
  Pairs p;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (std::size_t i = 0; i < n; ++i)
    for (int w = 0; w < 2; ++w) {
      const double t = u(rng);
      double z = t < 0.2   ? std::exp(std::log(1e-6) + (std::log(0.05) - std::log(1e-6)) * u(rng))
                 : t < 0.3 ? -u(rng)
                           : u(rng);
      const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 6.283185307179586 * u(rng);
      // double paths get the unit vector, the float batch its rounding (an input error of
      // eps_f / 2 per component, which the tolerance's kappa eps_f covers)
      const double v[3] = {r * std::cos(phi), r * std::sin(phi), z};
      for (int k = 0; k < 3; ++k) {
        p.f[3 * w + k].push_back(static_cast<float>(v[k]));
        p.d[3 * w + k].push_back(v[k]);
      }
    }
  return p;
}

TEST(FastPaths, AgreeWithTheGeneralCompositionOnEveryVariant) {
  const char* env = std::getenv("BRDFKIT_FAST_PATH_PAIRS");
  const std::size_t n = env                        ? std::strtoull(env, nullptr, 10)
                        : test_support::kSanitized ? 5000
                                                   : 100000;
  const Pairs in = grazing_pairs(n, 2026);
  PathError scalar, batch_d, batch_f;
  std::vector<double> rd(n), gd(n), bd(n);
  std::vector<float> rf(n), gf(n), bf(n);
  for (int i = 0; i < kVariants; ++i) {
    const MaterialParams<double> pd = variant(i);
    const MaterialParams<float> pf = cast_params<float>(pd);
    const AnalyticBrdf ref(Material{"variant", pd, "", {}, {}});
    const std::vector<Rgb<double>> composed = composition_at(ref, in);
    eval_batch(pd, {in.d[0], in.d[1], in.d[2]}, {in.d[3], in.d[4], in.d[5]}, {rd, gd, bd});
    PathError s, d, f;
    compare_with_composition(
        ref, composed, in,
        [&](std::size_t j, int ch) {
          return ref.eval({in.d[0][j], in.d[1][j], in.d[2][j]},
                          {in.d[3][j], in.d[4][j], in.d[5][j]})[ch];
        },
        std::numeric_limits<double>::epsilon(), 16, s);
    compare_with_composition(
        ref, composed, in,
        [&](std::size_t j, int ch) {
          return (ch == 0 ? rd : ch == 1 ? gd : bd)[j];
        },
        std::numeric_limits<double>::epsilon(), 16, d);
    for_each_target([&](const BatchTarget& t) {
      eval_batch(pf, {in.f[0], in.f[1], in.f[2]}, {in.f[3], in.f[4], in.f[5]}, {rf, gf, bf});
      PathError ft;
      compare_with_composition(
          ref, composed, in,
          [&](std::size_t j, int ch) {
            return static_cast<double>((ch == 0 ? rf : ch == 1 ? gf : bf)[j]);
          },
          std::numeric_limits<float>::epsilon(), 16, ft);
      EXPECT_EQ(ft.failed, 0u) << "float batch (" << t.name << "), variant " << i
                               << ", worst ratio " << ft.worst;
      f.worst = std::max(f.worst, ft.worst);
    });
    EXPECT_EQ(s.failed, 0u) << "scalar eval, variant " << i << ", worst ratio " << s.worst;
    EXPECT_EQ(d.failed, 0u) << "double batch, variant " << i << ", worst ratio " << d.worst;
    for (auto [acc, one] : {std::pair{&scalar, &s}, {&batch_d, &d}, {&batch_f, &f}})
      acc->worst = std::max(acc->worst, one->worst);
  }
  std::cout << n << " pairs x " << kVariants << " variants; worst error / tolerance: scalar "
            << scalar.worst << ", double batch " << batch_d.worst << ", float batch "
            << batch_f.worst << "\n";
}

// The comparison has power: the float batch output with its specular part 2% low (what a
// 2% low D in a fused kernel gives) fails on nearly every pair of a Beckmann + V-cavity
// variant where the lobe is not 0, and a 1e-4 defect still fails wherever the float
// tolerance (which grows with |ln f|, for float exp) is below it: 20% of these pairs.
TEST(FastPaths, TheComparisonRejectsASlightlyWrongKernel) {
  const std::size_t n = 20000;
  const Pairs in = grazing_pairs(n, 7);
  MaterialParams<double> pd = variant(0);
  pd.masking = Masking::v_cavity;
  pd.kd = Rgb<double>(0);
  const MaterialParams<float> pf = cast_params<float>(pd);
  const AnalyticBrdf ref(Material{"variant", pd, "", {}, {}});
  std::vector<float> rf(n), gf(n), bf(n);
  eval_batch(pf, {in.f[0], in.f[1], in.f[2]}, {in.f[3], in.f[4], in.f[5]}, {rf, gf, bf});
  const auto lobe = static_cast<std::size_t>(
      std::count_if(rf.begin(), rf.end(), [](float v) { return v > 1e-30f; }));
  const std::vector<Rgb<double>> composed = composition_at(ref, in);
  for (auto [defect, share] : {std::pair{0.02, 0.95}, {1e-4, 0.15}}) {
    PathError e;
    compare_with_composition(
        ref, composed, in,
        [&](std::size_t j, int ch) {
          return (1 - defect) * (ch == 0 ? rf : ch == 1 ? gf : bf)[j];
        },
        std::numeric_limits<float>::epsilon(), 16, e);
    EXPECT_GT(e.failed, share * lobe) << "defect " << defect << ": " << e.failed << " of " << lobe;
    std::cout << "defect " << defect << ": fails " << e.failed << " of " << lobe
              << " pairs with f > 1e-30\n";
  }
}

}  // namespace
