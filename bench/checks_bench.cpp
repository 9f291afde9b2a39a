// The whole `brdfkit check` suite on one material, and what plain uniform random sampling would
// need for the same albedo error: its per-sample variance and cost are measured here, then
// scaled to the number of samples that gives the suite's sigma (1e-4) at every angle.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/brdf/beckmann.hpp"
#include "brdfkit/core/erfinv.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/montecarlo/checks.hpp"
#include "brdfkit/montecarlo/integrate.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::montecarlo;

const char* kGold =
    R"({"name":"gold","model":"cook_torrance","distribution":"beckmann","alpha":0.25,
  "masking":"smith_correlated","fresnel":{"type":"conductor","eta":[0.2211,0.4283,1.3319],
  "k":[3.2154,2.4599,1.8693]}})";

void BM_CheckSuite(benchmark::State& st) {
  const AnalyticBrdf f(parse_material(kGold, "gold"));
  CheckOptions o;
  for (auto _ : st) benchmark::DoNotOptimize(run_checks(f, o));
}
BENCHMARK(BM_CheckSuite)->Unit(benchmark::kMillisecond);

void BM_EnergyCheck(benchmark::State& st) {
  const AnalyticBrdf f(parse_material(kGold, "gold"));
  CheckOptions o;
  for (auto _ : st) benchmark::DoNotOptimize(check_energy(f, o));
}
BENCHMARK(BM_EnergyCheck)->Unit(benchmark::kMillisecond);

// What the energy check spends most of a sample on for Beckmann: visible-normal sampling (an
// erfinv for the y-slope, and Halley steps safeguarded by bisection on the x-slope's CDF off
// the normal), at alpha 0.25 from theta_o = Arg degrees; and erfinv itself over (-1, 1).
void BM_SampleBeckmannVisible(benchmark::State& st) {
  const double t = static_cast<double>(st.range(0)) * 3.14159265358979323846 / 180;
  const Vec3<double> wo(std::sin(t), 0, std::cos(t));
  double u = 0.5, acc = 0;
  for (auto _ : st) {
    u = u + 0.6180339887498949 - (u >= 0.3819660112501051 ? 1.0 : 0.0);  // golden-ratio walk
    acc += sample_beckmann_visible(wo, {u, 1 - u}, 0.25, 0.25).z;
  }
  benchmark::DoNotOptimize(acc);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_SampleBeckmannVisible)->Arg(0)->Arg(60)->Arg(89);

void BM_Erfinv(benchmark::State& st) {
  double x = 0, acc = 0;
  for (auto _ : st) {
    x = x + 0.6180339887498949 - (x >= 0.3819660112501051 ? 1.0 : 0.0);
    acc += core::erfinv(2 * x - 1);
  }
  benchmark::DoNotOptimize(acc);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Erfinv);

// Solid-angle weights of a measured table with every sample at one incidence (a dense
// gonioreflectometer scan): 32,400 one-degree cells each go to the nearest measured direction.
void BM_SolidAngleWeights(benchmark::State& st) {
  const AnalyticBrdf f(parse_material(kGold, "gold"));
  measured::Table t =
      measured::measure(f, measured::parse_grid("random:" + std::to_string(st.range(0))), "bench");
  for (auto& s : t.samples) s.wi = Vec3<double>(0, 0, 1);
  for (auto _ : st) measured::assign_solid_angle_weights(t);
  st.SetItemsProcessed(st.iterations() * st.range(0));
}
BENCHMARK(BM_SolidAngleWeights)->Arg(1000)->Arg(60000)->Unit(benchmark::kMillisecond);

// Time the energy check would take with uniform random points and the uniform mapping, at the
// same sigma (1e-4) at every angle: sum over angles of N_needed x measured time per sample.
void BM_EnergyUniformRandomSameError(benchmark::State& st) {
  const AnalyticBrdf f(parse_material(kGold, "gold"));
  const CheckOptions o;
  double extrapolated = 0;
  for (auto _ : st) {
    extrapolated = 0;
    for (double td : o.energy_theta_deg) {
      const Vec3<double> wi = spherical_direction(td * core::kPi / 180, 0.3);
      IntegratorOptions io;
      io.points = PointSet::random;
      io.mapping = Mapping::uniform;
      io.samples = 1 << 16;
      io.replicates = 1;
      const auto t0 = std::chrono::steady_clock::now();
      const RgbEstimate e = reflected_energy(f, wi, io);
      const double dt =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double s = std::max({e.std_error.x, e.std_error.y, e.std_error.z});
      const double n_needed =
          static_cast<double>(io.samples) * (s / o.albedo_sigma) * (s / o.albedo_sigma);
      extrapolated += dt / static_cast<double>(io.samples) * n_needed;
    }
  }
  st.counters["uniform_random_seconds_for_sigma_1e-4"] = extrapolated;
}
BENCHMARK(BM_EnergyUniformRandomSameError)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
