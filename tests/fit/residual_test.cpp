// Every residual functor's Jacobian against numeric differentiation (ceres::GradientChecker),
// and the fast block residual against the naive, fully automatic one (an independent
// implementation of the same residuals over eval_material).
#include "brdfkit/fit/residual.hpp"

#include <gtest/gtest.h>

#include <random>

#include "mutants.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

std::vector<Prepared> samples(const MaterialParams<double>& truth, Loss loss, int n) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  measured::Table t;
  for (int i = 0; i < n; ++i) {
    measured::Sample s;
    auto dir = [&] {
      const double z = 0.1 + 0.85 * u(rng), r = std::sqrt(1 - z * z), p = 6.2831853 * u(rng);
      return Vec3<double>(r * std::cos(p), r * std::sin(p), z);
    };
    // wi anywhere, wo in the specular lobe (h from the D-sampling of alpha = 0.3), so every
    // derivative is well above rounding
    s.wi = dir();
    const Vec3<double> h = sample_beckmann_d({u(rng), u(rng)}, 0.3, 0.3);
    s.wo = reflect_about(s.wi, h);
    if (s.wo.z < 0.05) s.wo = Vec3<double>(-s.wi.x, -s.wi.y, s.wi.z);
    s.value = eval_material(truth, s.wi, s.wo) * (1 + 0.05 * (u(rng) - 0.5));
    s.weight = 1.0 / n;
    t.samples.push_back(s);
  }
  return prepare(t, loss);
}

std::vector<std::string> structures() {
  return {
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.3,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.6},"kd":0.2,"ks":0.7})",
      R"({"model":"cook_torrance","distribution":"beckmann","alpha_x":0.4,"alpha_y":0.15,"masking":"smith_separable","smith_form":"rational","fresnel":{"type":"conductor","eta":0.3,"k":3.0},"kd":0.1,"ks":0.9})",
      R"({"model":"cook_torrance","distribution":"gaussian","alpha":0.25,"masking":"v_cavity","fresnel":{"type":"schlick","f0":0.3},"kd":0.3,"ks":0.5})",
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"none"},"kd":0.3,"ks":0.5,"denominator":"pi"})",
      R"({"model":"lambert","kd":[0.2,0.4,0.6]})",
      // per-channel Fresnel (a parameter given as [r, g, b] is fitted per channel)
      R"({"model":"cook_torrance","distribution":"ggx","alpha_x":0.3,"alpha_y":0.12,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":[0.22,0.43,1.33],"k":[3.2,2.46,1.87]},"kd":0.05,"ks":1})",
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"schlick","f0":[0.9,0.6,0.3]},"kd":0.1,"ks":0.8})",
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.35,"masking":"smith_correlated","fresnel":{"type":"conductor","eta":[0.3,0.9,1.2],"k":2.5},"kd":0.1,"ks":0.9})",
  };
}

TEST(BlockResidual, JacobianMatchesNumericDifferentiation) {
  for (const auto& js : structures())
    for (Loss loss : {Loss::ngan_l2, Loss::log, Loss::cube_root}) {
      const Material m = test_support::material(js);
      const std::vector<Prepared> data = samples(m.params, loss, 40);
      std::unique_ptr<ceres::CostFunction> cf(
          make_block_cost(m.params, loss, data.data(), data.size()));
      std::vector<double> x = pack(m.params);
      for (double& v : x) v *= 1.03;  // away from the data's optimum
      const double* params[] = {x.data()};
      ceres::NumericDiffOptions nd;
      nd.relative_step_size = 1e-7;
      const ceres::GradientChecker checker(
          cf.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
      ceres::GradientChecker::ProbeResults res;
      // central differences of cbrt near 0 are good to ~1e-3 only (its curvature grows as
      // v^-5/3); the exact comparison for the cube-root loss is the naive-residual test below
      const double precision = loss == Loss::cube_root ? 5e-3 : 1e-5;
      EXPECT_TRUE(checker.Probe(params, precision, &res))
          << js << " loss " << to_string(loss) << "\n"
          << res.error_log;
    }
}

TEST(BlockResidual, AgreesWithTheNaiveAutomaticResidual) {
  for (const auto& js : structures())
    for (Loss loss : {Loss::ngan_l2, Loss::log, Loss::cube_root}) {
      const Material m = test_support::material(js);
      const std::vector<Prepared> data = samples(m.params, loss, 25);
      std::unique_ptr<ceres::CostFunction> block(
          make_block_cost(m.params, loss, data.data(), data.size()));
      std::vector<double> x = pack(m.params);
      for (double& v : x) v *= 0.97;
      const double* params[] = {x.data()};
      std::vector<double> rb(3 * data.size()), jb(3 * data.size() * kParams);
      double* jbs[] = {jb.data()};
      ASSERT_TRUE(block->Evaluate(params, rb.data(), jbs));
      const std::vector<bool> free = free_parameters(m.params);
      for (std::size_t j = 0; j < data.size(); ++j) {
        std::unique_ptr<ceres::CostFunction> naive(make_naive_cost(m.params, loss, data[j]));
        double rn[3], jn[3 * kParams];
        double* jns[] = {jn};
        ASSERT_TRUE(naive->Evaluate(params, rn, jns));
        for (int c = 0; c < 3; ++c) {
          EXPECT_NEAR(rb[3 * j + c], rn[c], 1e-12 * std::max(1.0, std::abs(rn[c]))) << js;
          for (int k = 0; k < kParams; ++k) {
            if (!free[static_cast<std::size_t>(k)]) continue;
            const double a = jb[(3 * j + c) * kParams + k], b = jn[c * kParams + k];
            EXPECT_NEAR(a, b, 1e-9 * std::max(1.0, std::abs(b)))
                << js << " parameter " << parameter_names()[k];
          }
        }
      }
    }
}

// Two lobes: the block's residuals are sqrt(w) (t(f cos_i) - t(y cos_i)) with f the sum of the
// lobes (eval_material of the unpacked material, computed here), its Jacobian matches numeric
// differentiation, and its compressed form has the dense form's cost, gradient and J^T J. The
// second structure frees 14 nonlinear slots (per-channel n and k in both lobes).
TEST(BlockResidual, TwoLobesMatchTheSumOfTheLobesAndNumericDifferentiation) {
  const char* kTwo[] = {
      R"({"model": "cook_torrance", "kd": [0.2, 0.1, 0.05], "lobes": [
        {"ks": 0.8, "distribution": "ggx", "alpha": 0.1, "masking": "smith_correlated",
         "fresnel": {"type": "dielectric", "eta": 1.5}},
        {"ks": [0.4, 0.3, 0.2], "distribution": "beckmann", "alpha": 0.4, "masking": "v_cavity",
         "fresnel": {"type": "schlick", "f0": [0.04, 0.05, 0.06]}}]})",
      R"({"model": "cook_torrance", "kd": 0.05, "lobes": [
        {"ks": 1, "distribution": "beckmann", "alpha": 0.15, "masking": "smith_separable",
         "fresnel": {"type": "conductor", "eta": [0.22, 0.43, 1.33], "k": [3.2, 2.46, 1.87]}},
        {"ks": 0.5, "distribution": "ggx", "alpha": 0.5, "masking": "smith_correlated",
         "fresnel": {"type": "conductor", "eta": [1.1, 0.9, 0.7], "k": [2.0, 2.5, 3.0]}}]})"};
  for (const char* js : kTwo)
    for (Loss loss : {Loss::ngan_l2, Loss::log}) {
      const Material m = test_support::material(js);
      const Structure st = lobes_of(m);
      const int n = slot_count(st);
      ASSERT_EQ(n, 2 * kParams);
      measured::Table t;  // the samples' geometry, values from the two-lobe material itself
      {
        const std::vector<Prepared> g = samples(m.params, loss, 30);
        for (const Prepared& p : g) {
          measured::Sample smp;
          smp.wi = p.wi, smp.wo = p.wo, smp.weight = 1.0 / 30;
          smp.value = eval_material(m, p.wi, p.wo) * 1.02;
          t.samples.push_back(smp);
        }
      }
      const std::vector<Prepared> data = prepare(t, loss);
      std::unique_ptr<ceres::CostFunction> cf(make_block_cost(st, loss, data.data(), data.size()));
      ASSERT_EQ(cf->parameter_block_sizes().front(), n);
      std::vector<double> x = pack(st);
      for (double& v : x) v *= 1.03;
      const double* params[] = {x.data()};
      std::vector<double> r(3 * data.size());
      ASSERT_TRUE(cf->Evaluate(params, r.data(), nullptr));
      const Material at = unpack_material(m, x);
      const LossTransform tr{loss};
      for (std::size_t j = 0; j < data.size(); ++j) {
        const Rgb<double> f = eval_material(at, data[j].wi, data[j].wo);
        for (int c = 0; c < 3; ++c) {
          const double want = data[j].sw * (tr(f[c] * data[j].wi.z) - data[j].y[c]);
          EXPECT_NEAR(r[3 * j + c], want, 1e-12 * std::max(1.0, std::abs(want))) << js;
        }
      }
      ceres::NumericDiffOptions nd;
      nd.relative_step_size = 1e-7;
      const ceres::GradientChecker checker(
          cf.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
      ceres::GradientChecker::ProbeResults res;
      EXPECT_TRUE(checker.Probe(params, 1e-5, &res)) << js << "\n" << res.error_log;
      // the compressed form: same cost, gradient and normal matrix
      std::unique_ptr<ceres::CostFunction> comp(
          make_block_cost(st, loss, data.data(), data.size(), {}, true));
      ASSERT_EQ(comp->num_residuals(), n + 1);
      std::vector<double> jd(r.size() * n), rc(n + 1), jc((n + 1) * n);
      double* jds[] = {jd.data()};
      double* jcs[] = {jc.data()};
      ASSERT_TRUE(cf->Evaluate(params, r.data(), jds));
      ASSERT_TRUE(comp->Evaluate(params, rc.data(), jcs));
      double cd = 0, cc = 0;
      for (double v : r) cd += v * v;
      for (double v : rc) cc += v * v;
      EXPECT_NEAR(cc, cd, 1e-12 * cd);
      // each entry against the scale of its row and column (Cauchy-Schwarz: |A_uv| <=
      // sqrt(A_uu A_vv)), where the dense entry is 0 (channels that share no parameter)
      std::vector<double> diag(static_cast<std::size_t>(n), 0);
      for (int u = 0; u < n; ++u)
        for (std::size_t i = 0; i < r.size(); ++i) diag[u] += jd[i * n + u] * jd[i * n + u];
      int coupling_seen = 0;
      for (int u = 0; u < n; ++u) {
        double gd = 0, gc = 0;
        for (std::size_t i = 0; i < r.size(); ++i) gd += jd[i * n + u] * r[i];
        for (int i = 0; i <= n; ++i) gc += jc[i * n + u] * rc[i];
        EXPECT_NEAR(gc, gd, 1e-9 * std::sqrt(diag[u] * cd) + 1e-300) << parameter_name(u);
        for (int v = 0; v < n; ++v) {
          double ad = 0, ac = 0;
          for (std::size_t i = 0; i < r.size(); ++i) ad += jd[i * n + u] * jd[i * n + v];
          for (int i = 0; i <= n; ++i) ac += jc[i * n + u] * jc[i * n + v];
          const double tol = 1e-9 * std::sqrt(diag[u] * diag[v]) + 1e-300;
          EXPECT_NEAR(ac, ad, tol) << parameter_name(u) << ", " << parameter_name(v);
          // the mutant: a compressed form that lost the coupling of the two lobes (J^T J's
          // entries between a slot of lobe 1 and one of lobe 2 zero)
          if ((u < kParams) != (v < kParams) && std::abs(ad) > tol) ++coupling_seen;
        }
      }
      // the tolerance sees the coupling: many cross-lobe entries are far above it
      EXPECT_GT(coupling_seen, 20) << js;
    }
}

// The compressed block (kParams + 1 rows) has the dense block's cost, gradient J^T r and normal
// matrix J^T J, so Levenberg-Marquardt takes the same steps on either; and without a Jacobian
// request the same cost.
TEST(BlockResidual, CompressedFormKeepsCostGradientAndNormalMatrix) {
  for (const auto& js : structures())
    for (const bool robust_on : {false, true}) {
      const Material m = test_support::material(js);
      const std::vector<Prepared> data = samples(m.params, Loss::log, 300);
      // Cauchy with a scale of half the typical |u| at the test point (1.05 x the truth), so
      // most residuals are in its robust regime
      Robust robust;
      if (robust_on) {
        std::vector<double> x0 = pack(m.params), r0(3 * data.size());
        for (double& v : x0) v *= 1.05;
        const double* p0[] = {x0.data()};
        std::unique_ptr<ceres::CostFunction> plain(
            make_block_cost(m.params, Loss::log, data.data(), data.size()));
        ASSERT_TRUE(plain->Evaluate(p0, r0.data(), nullptr));
        double ms = 0;
        for (std::size_t i = 0; i < r0.size(); ++i) ms += std::pow(r0[i] / data[i / 3].sw, 2);
        robust = {Robust::Kind::cauchy, 0.5 * std::sqrt(ms / static_cast<double>(r0.size()))};
      }
      std::unique_ptr<ceres::CostFunction> dense(
          make_block_cost(m.params, Loss::log, data.data(), data.size(), robust));
      std::unique_ptr<ceres::CostFunction> comp(
          make_block_cost(m.params, Loss::log, data.data(), data.size(), robust, true));
      ASSERT_EQ(comp->num_residuals(), kParams + 1);
      std::vector<double> x = pack(m.params);
      for (double& v : x) v *= 1.05;
      const double* params[] = {x.data()};
      const std::size_t nd = 3 * data.size();
      std::vector<double> rd(nd), jd(nd * kParams), rc(kParams + 1), jc((kParams + 1) * kParams),
          rc0(kParams + 1);
      double* jds[] = {jd.data()};
      double* jcs[] = {jc.data()};
      ASSERT_TRUE(dense->Evaluate(params, rd.data(), jds));
      ASSERT_TRUE(comp->Evaluate(params, rc.data(), jcs));
      ASSERT_TRUE(comp->Evaluate(params, rc0.data(), nullptr));
      auto sq = [](const std::vector<double>& v) {
        double s = 0;
        for (double e : v) s += e * e;
        return s;
      };
      EXPECT_NEAR(sq(rc), sq(rd), 1e-12 * sq(rd)) << js;
      EXPECT_NEAR(sq(rc0), sq(rd), 1e-12 * sq(rd)) << js;
      double scale = 0;
      for (int u = 0; u < kParams; ++u)
        for (std::size_t i = 0; i < nd; ++i)
          scale = std::max(scale, jd[i * kParams + u] * jd[i * kParams + u]);
      for (int u = 0; u < kParams; ++u) {
        double gd = 0, gc = 0;
        for (std::size_t i = 0; i < nd; ++i) gd += jd[i * kParams + u] * rd[i];
        for (int i = 0; i <= kParams; ++i) gc += jc[i * kParams + u] * rc[i];
        EXPECT_NEAR(gc, gd, 1e-9 * std::sqrt(scale * sq(rd)))
            << js << " gradient " << parameter_names()[u];
        for (int v = 0; v < kParams; ++v) {
          double ad = 0, ac = 0;
          for (std::size_t i = 0; i < nd; ++i) ad += jd[i * kParams + u] * jd[i * kParams + v];
          for (int i = 0; i <= kParams; ++i) ac += jc[i * kParams + u] * jc[i * kParams + v];
          EXPECT_NEAR(ac, ad, 1e-9 * scale * static_cast<double>(nd))
              << js << " J^T J " << u << "," << v;
        }
      }
    }
}

// The robust loss acts on every residual: the block's cost is 1/2 sum w_i rho(u_i^2) of the
// unweighted loss differences u_i = r_i / sqrt(w_i) (checked against Ceres' own loss functions
// one residual at a time), and its
// Jacobian matches central differences (except within 1% of Huber's kink at |r| = a,
// where central differences straddle the jump of rho'').
TEST(BlockResidual, RobustLossActsOnEveryResidual) {
  const Material m = test_support::material(structures()[0]);
  const std::vector<Prepared> data = samples(m.params, Loss::ngan_l2, 60);
  std::vector<double> x = pack(m.params);
  for (double& v : x) v *= 1.1;
  const double* params[] = {x.data()};
  std::unique_ptr<ceres::CostFunction> plain(
      make_block_cost(m.params, Loss::ngan_l2, data.data(), data.size()));
  std::vector<double> r(3 * data.size()), rr(3 * data.size()), u(3 * data.size());
  ASSERT_TRUE(plain->Evaluate(params, r.data(), nullptr));
  double rms = 0;
  for (std::size_t i = 0; i < r.size(); ++i) {
    u[i] = r[i] / data[i / 3].sw;  // the unweighted loss difference the robust loss sees
    rms += u[i] * u[i];
  }
  rms = std::sqrt(rms / static_cast<double>(r.size()));
  const double a = 0.5 * rms;  // a scale inside the residuals' range, so both regimes occur
  const std::pair<Robust::Kind, ceres::LossFunction*> kinds[] = {
      {Robust::Kind::huber, new ceres::HuberLoss(a)},
      {Robust::Kind::cauchy, new ceres::CauchyLoss(a)},
      {Robust::Kind::soft_l1, new ceres::SoftLOneLoss(a)}};
  for (const auto& [kind, loss] : kinds) {
    std::unique_ptr<ceres::LossFunction> rho(loss);
    std::unique_ptr<ceres::CostFunction> cf(
        make_block_cost(m.params, Loss::ngan_l2, data.data(), data.size(), {kind, a}));
    ASSERT_TRUE(cf->Evaluate(params, rr.data(), nullptr));
    double want = 0, got = 0;
    int outside = 0;
    for (std::size_t i = 0; i < r.size(); ++i) {
      double v[3];
      rho->Evaluate(u[i] * u[i], v);
      want += data[i / 3].sw * data[i / 3].sw * v[0];  // w rho(u^2)
      got += rr[i] * rr[i];
      EXPECT_GE(rr[i] * r[i], 0) << "the sign of the residual is kept";
      outside += std::abs(u[i]) > a;
    }
    EXPECT_GT(outside, 10);
    EXPECT_LT(outside, static_cast<int>(r.size()) - 10);
    EXPECT_NEAR(got, want, 1e-12 * want);
    // central differences, h = 1e-6 (ceres::GradientChecker's numeric Jacobian disagrees with
    // both this and the analytic one by up to 2e-3 on these transformed residuals)
    std::vector<double> jac(r.size() * kParams), r0(r.size());
    double* js[] = {jac.data()};
    ASSERT_TRUE(cf->Evaluate(params, r0.data(), js));
    const std::vector<bool> free = free_parameters(m.params);
    int near_kink = 0;
    for (int k = 0; k < kParams; ++k) {
      if (!free[static_cast<std::size_t>(k)]) continue;
      const double h = 1e-6;
      std::vector<double> xp = x, xm = x, rp(r.size()), rm(r.size());
      xp[k] += h, xm[k] -= h;
      const double* pp[] = {xp.data()};
      const double* pm[] = {xm.data()};
      ASSERT_TRUE(cf->Evaluate(pp, rp.data(), nullptr));
      ASSERT_TRUE(cf->Evaluate(pm, rm.data(), nullptr));
      for (std::size_t i = 0; i < r.size(); ++i) {
        if (kind == Robust::Kind::huber && std::abs(std::abs(u[i]) / a - 1) < 0.01) {
          ++near_kink;
          continue;
        }
        const double fd = (rp[i] - rm[i]) / (2 * h), an = jac[i * kParams + k];
        EXPECT_NEAR(an, fd, 1e-6 * std::max(std::abs(fd), 1e-3))
            << "robust " << static_cast<int>(kind) << " row " << i << " parameter "
            << parameter_names()[k];
      }
    }
    EXPECT_LT(near_kink, 10 * kParams);  // (row, parameter) pairs skipped
  }
}

TEST(NaiveResidual, JacobianMatchesNumericDifferentiation) {
  const Material m = test_support::material(structures()[0]);
  const std::vector<Prepared> data = samples(m.params, Loss::log, 5);
  std::vector<double> x = pack(m.params);
  const double* params[] = {x.data()};
  for (const auto& d : data) {
    std::unique_ptr<ceres::CostFunction> cf(make_naive_cost(m.params, Loss::log, d));
    ceres::NumericDiffOptions nd;
    const ceres::GradientChecker checker(
        cf.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
    ceres::GradientChecker::ProbeResults res;
    EXPECT_TRUE(checker.Probe(params, 1e-5, &res)) << res.error_log;
  }
}

}  // namespace
