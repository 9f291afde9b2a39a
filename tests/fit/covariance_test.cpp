// sandwich_sigma (covariance.cpp), the fit's 1-sigma, against the CR3 sandwich written out
// densely: the whole Jacobian (3 rows per sample) from the naive one-sample cost, which
// differentiates the full eval_material by Ceres' automatic differentiation (no blocks, no
// compression, no threads), then V = A^-1 B A^-1 with A = J^T J and B the sum over samples of
// g g^T, g = J_i^T (I - J_i A^-1 J_i^T)^-1 r_i. The two compute the same numbers by different
// routes, so they agree to rounding amplified by A's condition number; the plain sandwich
// (CR0, e = r) differs by the leverage, ~p / N, thousands of times that. Taking 0.9 of the
// leverage (I - 0.9 H) in covariance.cpp fails it at every parameter.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>

#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/residual.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "mutants.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

struct Dense {
  Eigen::VectorXd cr3, cr0;  ///< sigma of every free parameter, by both estimators
  double condition = 0;      ///< of A = J^T J
};

Dense dense_sandwich(const MaterialParams<double>& s, const std::vector<Prepared>& all,
                     const std::vector<double>& x, Loss loss, const std::vector<int>& fi) {
  const Eigen::Index n = static_cast<Eigen::Index>(all.size()), nf = Eigen::Index(fi.size());
  Eigen::MatrixXd j(3 * n, nf);
  Eigen::VectorXd r(3 * n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const std::unique_ptr<ceres::CostFunction> cf(
        make_naive_cost(s, loss, all[static_cast<std::size_t>(i)]));
    double ri[3], ji[3 * kParams];
    const double* params[] = {x.data()};
    double* jacs[] = {ji};
    EXPECT_TRUE(cf->Evaluate(params, ri, jacs));
    for (int c = 0; c < 3; ++c) {
      r(3 * i + c) = ri[c];
      for (Eigen::Index u = 0; u < nf; ++u) j(3 * i + c, u) = ji[c * kParams + fi[std::size_t(u)]];
    }
  }
  const Eigen::MatrixXd a = j.transpose() * j, ainv = a.inverse();
  Eigen::MatrixXd b3 = Eigen::MatrixXd::Zero(nf, nf), b0 = b3;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::MatrixXd ji = j.middleRows(3 * i, 3);
    const Eigen::VectorXd ri = r.segment(3 * i, 3);
    const Eigen::MatrixXd h = ji * ainv * ji.transpose();
    const Eigen::VectorXd g3 =
                              ji.transpose() * (Eigen::MatrixXd::Identity(3, 3) - h).inverse() * ri,
                          g0 = ji.transpose() * ri;
    b3 += g3 * g3.transpose();
    b0 += g0 * g0.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a);
  Dense d;
  d.condition = svd.singularValues()(0) / svd.singularValues()(nf - 1);
  d.cr3 = (ainv * b3 * ainv).diagonal().cwiseSqrt();
  d.cr0 = (ainv * b0 * ainv).diagonal().cwiseSqrt();
  return d;
}

TEST(SandwichSigma, IsTheDenseCr3Sandwich) {
  const char* kJson[] = {
      R"({"model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"smith_correlated","fresnel":{"type":"dielectric","eta":1.5},"kd":[0.4,0.2,0.1],"ks":[0.5,0.5,0.5]})",
      R"({"model":"cook_torrance","distribution":"ggx","alpha":0.1,"masking":"v_cavity","fresnel":{"type":"conductor","eta":[0.2,0.4,1.4],"k":[3.5,2.4,1.8]},"kd":0.05,"ks":0.9})",
  };
  for (const char* json : kJson) {
    const Material truth = test_support::material(json);
    measured::GonioOptions go = measured::parse_grid("merl");
    go.noise = 0.01;
    go.seed = 11;
    go.missing = 0.998;  // ~2,900 of MERL's bins: a dense reference of 3N x p stays small
    FitOptions o;
    o.loss = Loss::log;
    o.block_size = 97;  // several blocks, the last one short
    o.threads = 2;
    const std::vector<Prepared> all = prepare(
        select_samples(measured::measure(AnalyticBrdf(truth), go, "truth"), o.cutoff_deg), o.loss);
    const Structure s{truth.params};
    std::vector<double> x = pack(s);
    for (double& v : x) v *= 1.01;  // the estimator is defined at any x, not only at an optimum
    const std::vector<bool> free = free_parameters(s);
    std::vector<int> fi;
    for (int k = 0; k < slot_count(s); ++k)
      if (free[std::size_t(k)]) fi.push_back(k);
    const nlohmann::json got = sandwich_sigma(s, all, x, o);
    ASSERT_FALSE(got.contains("error")) << got.dump();
    const Dense want = dense_sandwich(truth.params, all, x, o.loss, fi);
    // rounding in J (~1e-15 relative, two routes) times A's condition number, with room for
    // the square root halving it and the sums' lengths; the CR0 estimator must lie outside
    const double tol = 1e-13 * want.condition;
    ASSERT_LT(tol, 1e-6) << "A too ill-conditioned for this comparison: " << want.condition;
    double cr0_gap = 0;
    for (std::size_t u = 0; u < fi.size(); ++u) {
      const std::string name = parameter_name(fi[u]);
      ASSERT_TRUE(got.contains(name)) << name;
      const double g = got[name].get<double>(), w3 = want.cr3(Eigen::Index(u)),
                   w0 = want.cr0(Eigen::Index(u));
      EXPECT_NEAR(g, w3, tol * w3) << json << ": " << name << ", cond(A) " << want.condition;
      cr0_gap = std::max(cr0_gap, std::abs(w0 - w3) / w3);
    }
    EXPECT_GT(cr0_gap, 100 * tol) << "CR0 and CR3 too close here to tell the estimators apart";
    std::printf("%zu samples, cond(A) %.3g, tolerance %.2g relative, CR0 off CR3 by up to %.2g\n",
                all.size(), want.condition, tol, cr0_gap);
  }
}

// A sample that alone determines a parameter has leverage 1: I - H_ii is singular, its
// jackknife residual is not defined, and so is the sigma. One Lambert sample: its three
// channels' kd are each fitted by that sample only (H_ii = I). The estimator must say so, not
// return a number (with e = r, CR0, it would: a finite sigma from a fit with no redundancy).
TEST(SandwichSigma, ASampleWithLeverageOneHasNoSigma) {
  const Material m = test_support::material(R"({"model":"lambert","kd":[0.4,0.2,0.1]})");
  measured::Table t;
  measured::Sample smp;
  smp.wi = Vec3<double>(0.3, 0.1, std::sqrt(1 - 0.1));
  smp.wo = Vec3<double>(-0.2, 0.4, std::sqrt(1 - 0.2));
  smp.value = Rgb<double>(0.15, 0.07, 0.03);
  t.samples = {smp};
  FitOptions o;
  o.loss = Loss::log;
  const std::vector<Prepared> one = prepare(t, o.loss);
  const Structure s{m.params};
  const nlohmann::json got = sandwich_sigma(s, one, pack(s), o);
  ASSERT_TRUE(got.contains("error")) << got.dump();
  EXPECT_NE(got["error"].get<std::string>().find("leverage 1"), std::string::npos) << got.dump();
  // two samples at other directions: leverage below 1, a sigma for every kd
  measured::Sample other = smp;
  other.wi = Vec3<double>(-0.5, 0.2, std::sqrt(1 - 0.29));
  other.value = Rgb<double>(0.11, 0.09, 0.02);
  t.samples.push_back(other);
  const nlohmann::json two = sandwich_sigma(s, prepare(t, o.loss), pack(s), o);
  ASSERT_FALSE(two.contains("error")) << two.dump();
  for (const char* k : {"kd_r", "kd_g", "kd_b"}) {
    ASSERT_TRUE(two.contains(k)) << two.dump();
    EXPECT_TRUE(std::isfinite(two[k].get<double>()) && two[k].get<double>() > 0) << k;
  }
}

}  // namespace
