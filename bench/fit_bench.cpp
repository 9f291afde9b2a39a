// A full MERL-grid material (the red plastic of data/materials/, 1% noise, 909,696 bins within
// 80 deg, x 3 channels): brdfkit's fitter against a naive Ceres setup, one AutoDiff residual
// block per sample with DENSE_QR, started from the same template, measured in the same run.
// Both report their final log-loss metric, so the times are compared at the same final error.
#include <benchmark/benchmark.h>

#include <chrono>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/residual.hpp"
#include "brdfkit/measured/gonio.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

const char* kTruth = R"({"name":"red_plastic","model":"cook_torrance","distribution":"beckmann","alpha":0.2,
  "masking":"smith_separable","smith_form":"rational","fresnel":{"type":"dielectric","eta":1.5},
  "kd":[0.45,0.06,0.04],"ks":0.55})";

const measured::Table& data() {
  static const measured::Table t = [] {
    measured::GonioOptions o;
    o.noise = 0.01;
    return measured::measure(AnalyticBrdf(parse_material(kTruth, "truth")), o, "red plastic");
  }();
  return t;
}

Material start() {
  Material m = parse_material(kTruth, "template");
  m.params.alpha_x = m.params.alpha_y = 0.35;
  m.params.kd = Rgb<double>(0.3);
  m.params.ks = Rgb<double>(0.3);
  m.params.eta = Rgb<double>(1.3);
  return m;
}

void BM_FitMerl_Brdfkit(benchmark::State& st) {
  const measured::Table& t = data();
  FitOptions o;
  FitResult r;
  for (auto _ : st) r = fit::fit(t, start(), o);
  st.counters["log_metric"] = r.metrics.log;
  st.counters["alpha"] = r.material.params.alpha_x;
  st.counters["samples"] = static_cast<double>(r.metrics.samples);
}
BENCHMARK(BM_FitMerl_Brdfkit)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_FitMerl_NaiveOneBlockPerSampleDenseQR(benchmark::State& st) {
  const measured::Table sel = select_samples(data(), 80);
  const std::vector<Prepared> prep = prepare(sel, Loss::log);
  const Material templ = start();
  std::vector<double> x;
  for (auto _ : st) {
    x = pack(templ.params);
    ceres::Problem problem;
    for (const auto& p : prep) problem.AddResidualBlock(make_naive_cost(templ.params, Loss::log, p), nullptr, x.data());
    problem.SetManifold(x.data(), new ceres::SubsetManifold(kParams, {kLogAlphaY, kFresnel1}));
    for (int i = 0; i < 6; ++i) problem.SetParameterLowerBound(x.data(), i, 0);
    problem.SetParameterLowerBound(x.data(), kFresnel0, 1.0001);
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.num_threads = 2;
    so.max_num_iterations = 50;
    so.logging_type = ceres::SILENT;
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    st.counters["iterations"] = static_cast<double>(sum.iterations.size());
  }
  const Metrics m = evaluate(sel, unpack(templ.params, x));
  st.counters["log_metric"] = m.log;
  st.counters["alpha"] = std::exp(x[kLogAlphaX]);
}
BENCHMARK(BM_FitMerl_NaiveOneBlockPerSampleDenseQR)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace
