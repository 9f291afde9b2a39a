// One body for float, double and ceres::Jet: every term compiles for all three, the values
// agree, and the Jet derivatives match finite differences.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include "brdfkit/brdf/cook_torrance.hpp"

namespace {

using namespace brdfkit;
using Jet = ceres::Jet<double, 2>;  // derivatives with respect to alpha and eta

template <class T>
class ScalarTypes : public ::testing::Test {};
using Types = ::testing::Types<float, double, Jet>;
TYPED_TEST_SUITE(ScalarTypes, Types);

double value(double x) {
  return x;
}
double value(float x) {
  return x;
}
double value(const Jet& x) {
  return x.a;
}

template <class T>
MaterialParams<T> params(int v, T alpha, T eta) {  // v in [0, 96): 48-95 are GGX
  const bool ggx = v >= 48;
  const int i = v % 48;
  MaterialParams<T> p;
  p.distribution = ggx     ? Distribution::ggx
                   : i % 2 ? Distribution::gaussian
                           : Distribution::beckmann;
  p.masking = static_cast<Masking>((i / 2) % 3);
  p.smith_form = (i / 6) % 2 && !ggx ? SmithForm::rational : SmithForm::exact;
  p.fresnel = static_cast<FresnelType>((i / 12) % 4);
  p.alpha_x = p.alpha_y = alpha;
  p.eta = Rgb<T>(eta);
  p.k = Rgb<T>(T(2.5));
  p.kd = Rgb<T>(T(0.2));
  update_derived(p);
  return p;
}

TYPED_TEST(ScalarTypes, EveryVariantAgreesWithDouble) {
  using T = TypeParam;
  const Vec3<double> wi(0.3, -0.2, std::sqrt(1 - 0.13)), wo(-0.5, 0.4, std::sqrt(1 - 0.41));
  for (int i = 0; i < 96; ++i) {
    const Rgb<double> ref = eval_material(params<double>(i, 0.3, 1.5), wi, wo);
    T alpha(0.3), eta(1.5);
    if constexpr (std::is_same_v<T, Jet>) alpha.v[0] = 1, eta.v[1] = 1;
    const Rgb<T> f = eval_material(params<T>(i, alpha, eta), Vec3<T>(T(wi.x), T(wi.y), T(wi.z)),
                                   Vec3<T>(T(wo.x), T(wo.y), T(wo.z)));
    const double tol = std::is_same_v<T, float> ? 2e-6 : 1e-14;
    EXPECT_NEAR(value(f.x), ref.x, tol * std::max(1.0, ref.x)) << "variant " << i;
  }
}

TEST(JetDerivatives, MatchCentralDifferences) {
  const Vec3<double> wi(0.3, -0.2, std::sqrt(1 - 0.13)), wo(-0.5, 0.4, std::sqrt(1 - 0.41));
  for (int i = 0; i < 96; ++i) {
    Jet alpha(0.3), eta(1.5);
    alpha.v[0] = 1;
    eta.v[1] = 1;
    const Rgb<Jet> f =
        eval_material(params<Jet>(i, alpha, eta), Vec3<Jet>(Jet(wi.x), Jet(wi.y), Jet(wi.z)),
                      Vec3<Jet>(Jet(wo.x), Jet(wo.y), Jet(wo.z)));
    const double h = 1e-6;
    const double da = (eval_material(params<double>(i, 0.3 + h, 1.5), wi, wo).x -
                       eval_material(params<double>(i, 0.3 - h, 1.5), wi, wo).x) /
                      (2 * h);
    const double de = (eval_material(params<double>(i, 0.3, 1.5 + h), wi, wo).x -
                       eval_material(params<double>(i, 0.3, 1.5 - h), wi, wo).x) /
                      (2 * h);
    EXPECT_NEAR(f.x.v[0], da, 1e-6 * std::max(1.0, std::abs(da))) << "d/dalpha, variant " << i;
    EXPECT_NEAR(f.x.v[1], de, 1e-6 * std::max(1.0, std::abs(de))) << "d/deta, variant " << i;
  }
}

}  // namespace
