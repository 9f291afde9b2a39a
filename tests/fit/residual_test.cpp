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
  };
}

TEST(BlockResidual, JacobianMatchesNumericDifferentiation) {
  for (const auto& js : structures())
    for (Loss loss : {Loss::ngan_l2, Loss::log, Loss::cube_root}) {
      const Material m = test_support::material(js);
      const std::vector<Prepared> data = samples(m.params, loss, 40);
      std::unique_ptr<ceres::CostFunction> cf(make_block_cost(m.params, loss, data.data(), data.size()));
      std::vector<double> x = pack(m.params);
      for (double& v : x) v *= 1.03;  // away from the data's optimum
      const double* params[] = {x.data()};
      ceres::NumericDiffOptions nd;
      nd.relative_step_size = 1e-7;
      const ceres::GradientChecker checker(cf.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
      ceres::GradientChecker::ProbeResults res;
      // central differences of cbrt near 0 are good to ~1e-3 only (its curvature grows as
      // v^-5/3); the exact comparison for the cube-root loss is the naive-residual test below
      const double precision = loss == Loss::cube_root ? 5e-3 : 1e-5;
      EXPECT_TRUE(checker.Probe(params, precision, &res)) << js << " loss " << to_string(loss) << "\n" << res.error_log;
    }
}

TEST(BlockResidual, AgreesWithTheNaiveAutomaticResidual) {
  for (const auto& js : structures())
    for (Loss loss : {Loss::ngan_l2, Loss::log, Loss::cube_root}) {
      const Material m = test_support::material(js);
      const std::vector<Prepared> data = samples(m.params, loss, 25);
      std::unique_ptr<ceres::CostFunction> block(make_block_cost(m.params, loss, data.data(), data.size()));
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
            EXPECT_NEAR(a, b, 1e-9 * std::max(1.0, std::abs(b))) << js << " parameter " << parameter_names()[k];
          }
        }
      }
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
    const ceres::GradientChecker checker(cf.get(), static_cast<const std::vector<const ceres::Manifold*>*>(nullptr), nd);
    ceres::GradientChecker::ProbeResults res;
    EXPECT_TRUE(checker.Probe(params, 1e-5, &res)) << res.error_log;
  }
}

}  // namespace
