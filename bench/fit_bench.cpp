// A full MERL-grid material (the red plastic of data/materials/, 1% noise, 909,696 bins within
// 80 deg, x 3 channels): brdfkit's fitter against a naive Ceres setup, one AutoDiff residual
// block per sample, started from the same template, measured in the same run. The naive setup
// gets everything brdfkit's solver gets except brdfkit's own ideas: the same threads, linear
// solver (DENSE_NORMAL_CHOLESKY), tolerances, bounds and iteration budget (the starts' plus the
// polish's). The times compare only at the same final error: the run fails (the benchmark
// reports an error and the program exits 1) if the two final log metrics differ by more than
// 1e-6 relative.
#include <benchmark/benchmark.h>

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/residual.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/measured/merl.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::fit;

const char* kTruth =
    R"({"name":"red_plastic","model":"cook_torrance","distribution":"beckmann","alpha":0.2,
  "masking":"smith_separable","smith_form":"rational","fresnel":{"type":"dielectric","eta":1.5},
  "kd":[0.45,0.06,0.04],"ks":0.55})";

constexpr double kSameError = 1e-6;  // relative difference of the final log metrics
bool g_failed = false;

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

struct Timed {
  Metrics metrics;
  double seconds = 0;
};
std::optional<Timed> g_brdfkit;  // brdfkit's fit, from its benchmark (or run on demand)

Timed brdfkit_fit() {
  const auto t0 = std::chrono::steady_clock::now();
  const FitResult r = fit::fit(data(), start(), FitOptions{});
  return {r.metrics, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()};
}

void BM_FitMerl_Brdfkit(benchmark::State& st) {
  for (auto _ : st) g_brdfkit = brdfkit_fit();
  st.counters["log_metric"] = g_brdfkit->metrics.log;
  st.counters["samples"] = static_cast<double>(g_brdfkit->metrics.samples);
}
BENCHMARK(BM_FitMerl_Brdfkit)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

void BM_FitMerl_NaiveOneBlockPerSample(benchmark::State& st) {
  const measured::Table sel = select_samples(data(), 80);
  const std::vector<Prepared> prep = prepare(sel, Loss::log);
  const Material templ = start();
  const FitOptions o;
  std::vector<double> x;
  double seconds = 0;
  for (auto _ : st) {
    const auto t0 = std::chrono::steady_clock::now();
    x = pack(templ.params);
    ceres::Problem problem;
    for (const auto& p : prep)
      problem.AddResidualBlock(make_naive_cost(templ.params, Loss::log, p), nullptr, x.data());
    // brdfkit's free parameters and bounds
    const std::vector<bool> free = free_parameters(templ.params);
    std::vector<int> fixed;
    for (int i = 0; i < kParams; ++i)
      if (!free[static_cast<std::size_t>(i)]) fixed.push_back(i);
    problem.SetManifold(x.data(), new ceres::SubsetManifold(kParams, fixed));
    double lo[kParams], hi[kParams];
    parameter_bounds(templ.params, lo, hi);
    for (int i = 0; i < kParams; ++i)
      if (free[static_cast<std::size_t>(i)]) {
        problem.SetParameterLowerBound(x.data(), i, lo[i]);
        problem.SetParameterUpperBound(x.data(), i, hi[i]);
      }
    // brdfkit's solver settings: its threads, DENSE_NORMAL_CHOLESKY, the polish's tolerances,
    // and as many iterations as brdfkit's starts and polish together
    const ceres::Solver::Options so = solver_options(
        resolved_threads(o), o.max_iterations + o.polish_iterations, kPolishTolerance);
    ceres::Solver::Summary sum;
    ceres::Solve(so, &problem, &sum);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    st.counters["iterations"] = static_cast<double>(sum.iterations.size());
    st.counters["threads"] = so.num_threads;
  }
  const Metrics m = evaluate(sel, unpack(templ.params, x));
  if (!g_brdfkit) g_brdfkit = brdfkit_fit();  // when --benchmark_filter left it out
  const double ours = g_brdfkit->metrics.log, rel = std::abs(m.log - ours) / std::max(ours, 1e-300);
  st.counters["log_metric"] = m.log;
  st.counters["brdfkit_log_metric"] = ours;
  st.counters["relative_difference"] = rel;
  st.counters["alpha"] = std::exp(x[kLogAlphaX]);
  st.counters["time_ratio_naive_over_brdfkit"] = seconds / g_brdfkit->seconds;
  std::fprintf(stderr,
               "final log metric: brdfkit %.10g, naive %.10g, relative difference %.3g (limit "
               "%.0e); time %.2f s / %.2f s = %.2f\n",
               ours, m.log, rel, kSameError, seconds, g_brdfkit->seconds,
               seconds / g_brdfkit->seconds);
  if (!(rel <= kSameError)) {
    g_failed = true;
    st.SkipWithError("the two fits end at different errors: the times do not compare");
  }
}
BENCHMARK(BM_FitMerl_NaiveOneBlockPerSample)
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

// Reading a MERL .binary (35 MB of float64) against what the file system costs, the same file
// in the same run, in the page cache for all: Merl::read (header and size checks, the data on
// two threads into huge pages, the non-finite scan) against one read() of the whole file, into
// fresh memory (/0: what a plain reader pays, the page faults included) and into a buffer
// touched before (/1: the page cache's copy alone, the floor of any reader).
const std::filesystem::path& merl_file() {
  static const std::filesystem::path p = [] {
    const auto f = std::filesystem::temp_directory_path() / "brdfkit_bench_fit_red_plastic.binary";
    measured::GonioOptions o;
    o.noise = 0.01;
    measured::measure_merl(AnalyticBrdf(parse_material(kTruth, "truth")), o).write(f);
    return f;
  }();
  return p;
}

void BM_MerlRead(benchmark::State& st) {
  const auto& f = merl_file();
  for (auto _ : st) {
    const measured::Merl m = measured::Merl::read(f);
    benchmark::DoNotOptimize(&m);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(measured::kMerlFileBytes));
}
BENCHMARK(BM_MerlRead)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_MerlRead_BaselineOneReadCall(benchmark::State& st) {
  const auto& f = merl_file();
  const std::size_t n = measured::kMerlFileBytes;
  const bool reuse = st.range(0) == 1;
  std::unique_ptr<char[]> kept;
  if (reuse) {
    kept.reset(new char[n]);
    std::fill_n(kept.get(), n, 0);
  }
  for (auto _ : st) {
    std::unique_ptr<char[]> fresh(reuse ? nullptr : new char[n]);
    char* buf = reuse ? kept.get() : fresh.get();
    const int fd = ::open(f.c_str(), O_RDONLY);
    std::size_t got = 0;
    for (ssize_t r; got < n && (r = ::read(fd, buf + got, n - got)) > 0;)
      got += static_cast<std::size_t>(r);
    ::close(fd);
    if (got != n) st.SkipWithError("short read");
    benchmark::DoNotOptimize(buf);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_MerlRead_BaselineOneReadCall)
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Reading a CSV table of 1e6 samples (random directions, red plastic at 1% noise, as
// write_csv writes them: ~80 MB) against one read() of the same file into fresh memory, in the
// same run (issue 37: the readers at >= 200 MB/s). read_csv includes the solid-angle weights,
// which every reader assigns.
const std::filesystem::path& csv_file() {
  static const std::filesystem::path p = [] {
    const auto f = std::filesystem::temp_directory_path() / "brdfkit_bench_fit_red_plastic.csv";
    measured::GonioOptions o = measured::parse_grid("random:1000000");
    o.noise = 0.01;
    measured::write_csv(measured::measure(AnalyticBrdf(parse_material(kTruth, "truth")), o, "t"),
                        f);
    return f;
  }();
  return p;
}

// One read() of the file into fresh memory: the readers' baseline.
void one_read_bench(benchmark::State& st, const std::filesystem::path& f) {
  const std::size_t n = std::filesystem::file_size(f);
  for (auto _ : st) {
    std::unique_ptr<char[]> buf(new char[n]);
    const int fd = ::open(f.c_str(), O_RDONLY);
    std::size_t got = 0;
    for (ssize_t r; got < n && (r = ::read(fd, buf.get() + got, n - got)) > 0;)
      got += static_cast<std::size_t>(r);
    ::close(fd);
    if (got != n) st.SkipWithError("short read");
    benchmark::DoNotOptimize(buf.get());
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) * static_cast<std::int64_t>(n));
}

void BM_CsvRead(benchmark::State& st) {
  const auto& f = csv_file();
  for (auto _ : st) {
    const measured::Table t = measured::read_csv(f);
    benchmark::DoNotOptimize(&t);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(std::filesystem::file_size(f)));
}
BENCHMARK(BM_CsvRead)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_CsvRead_BaselineOneReadCall(benchmark::State& st) {
  one_read_bench(st, csv_file());
}
BENCHMARK(BM_CsvRead_BaselineOneReadCall)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same for ASTM E1392: the RGB form write_astm writes (the 1e6 samples above, ~80 MB), and
// a spectral file as the Cornell measurements are (VARS 400nm ... 700nm, 31 value cells a row;
// 200,000 rows at random angles, ~120 MB), each against one read() of itself (issue 37).
const std::filesystem::path& astm_rgb_file() {
  static const std::filesystem::path p = [] {
    const auto f = std::filesystem::temp_directory_path() / "brdfkit_bench_fit_red_plastic.astm";
    measured::write_astm(measured::read_csv(csv_file()), f);
    return f;
  }();
  return p;
}

const std::filesystem::path& astm_spectral_file() {
  static const std::filesystem::path p = [] {
    const auto f = std::filesystem::temp_directory_path() / "brdfkit_bench_fit_spectral.astm";
    constexpr int kRows = 200000;
    std::string o = "SAMPLE_NAME spectral benchmark\nNUM_POINTS " + std::to_string(kRows) +
                    "\nVARS theta_i,phi_i,theta_s,phi_s";
    for (int nm = 400; nm <= 700; nm += 10) o += "," + std::to_string(nm) + "nm";
    o += "\n";
    std::uint64_t x = 38;
    auto u = [&x] {  // a 64-bit LCG's top 53 bits, in [0, 1)
      x = x * 6364136223846793005ull + 1442695040888963407ull;
      return static_cast<double>(x >> 11) * 0x1p-53;
    };
    char cell[32];
    for (int r = 0; r < kRows; ++r) {
      const double a[4] = {u() * 1.5, u() * 6.28, u() * 1.5, u() * 6.28};
      for (int k = 0; k < 4; ++k) {
        std::snprintf(cell, sizeof cell, k ? ",%.6f" : "%.6f", a[k]);
        o += cell;
      }
      for (int k = 0; k < 31; ++k) {
        std::snprintf(cell, sizeof cell, ",%.5g", 0.02 + 0.3 * u());
        o += cell;
      }
      o += "\n";
    }
    std::FILE* out = std::fopen(f.c_str(), "wb");
    std::fwrite(o.data(), 1, o.size(), out);
    std::fclose(out);
    return f;
  }();
  return p;
}

void read_astm_bench(benchmark::State& st, const std::filesystem::path& f) {
  for (auto _ : st) {
    const measured::Table t = measured::read_astm(f);
    benchmark::DoNotOptimize(&t);
  }
  st.SetBytesProcessed(static_cast<std::int64_t>(st.iterations()) *
                       static_cast<std::int64_t>(std::filesystem::file_size(f)));
}

void BM_AstmReadRgb(benchmark::State& st) {
  read_astm_bench(st, astm_rgb_file());
}
BENCHMARK(BM_AstmReadRgb)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_AstmReadRgb_BaselineOneReadCall(benchmark::State& st) {
  one_read_bench(st, astm_rgb_file());
}
BENCHMARK(BM_AstmReadRgb_BaselineOneReadCall)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_AstmReadSpectral(benchmark::State& st) {
  read_astm_bench(st, astm_spectral_file());
}
BENCHMARK(BM_AstmReadSpectral)->Unit(benchmark::kMillisecond)->UseRealTime();
void BM_AstmReadSpectral_BaselineOneReadCall(benchmark::State& st) {
  one_read_bench(st, astm_spectral_file());
}
BENCHMARK(BM_AstmReadSpectral_BaselineOneReadCall)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return g_failed ? 1 : 0;
}
