// BRDF evaluation throughput: scalar (one templated call per pair) against the SoA batch
// kernel, float and double, for several term combinations; exact Fresnel against Schlick.
// Inputs: 8192 random pairs (L2-resident), 6% below the horizon, alpha = 0.3.
#include <benchmark/benchmark.h>

#include <chrono>
#include <random>
#include <type_traits>
#include <vector>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "brdfkit/brdf/batch.hpp"
#include "op_count.hpp"

namespace {

using namespace brdfkit;

/// The conductor every conductor variant uses: eta and k per channel, gold-like.
void gold_like_conductor(MaterialParams<double>& p) {
  p.fresnel = FresnelType::conductor;
  p.eta = {0.22, 0.43, 1.33};
  p.k = {3.2, 2.46, 1.87};
}

MaterialParams<double> variant(int v) {
  MaterialParams<double> p;
  p.alpha_x = p.alpha_y = 0.3;
  p.kd = {0.3, 0.2, 0.1};
  p.ks = {0.7, 0.8, 0.9};
  switch (v) {
    case 0:  // the research baseline: Beckmann, V-cavity, Schlick, + Lambert
      p.masking = Masking::v_cavity;
      p.fresnel = FresnelType::schlick;
      break;
    case 1:  // same with the exact dielectric Fresnel
      p.masking = Masking::v_cavity;
      p.fresnel = FresnelType::dielectric;
      break;
    case 2:  // exact conductor, height-correlated exact Smith
      p.masking = Masking::smith_correlated;
      gold_like_conductor(p);
      break;
    case 5:  // V-cavity with the exact conductor (the fused kernel's most expensive Fresnel)
      p.masking = Masking::v_cavity;
      gold_like_conductor(p);
      break;
    case 3:  // separable rational Smith, dielectric
      p.masking = Masking::smith_separable;
      p.smith_form = SmithForm::rational;
      p.fresnel = FresnelType::dielectric;
      break;
    case 6:  // GGX, height-correlated Smith, Schlick (the real-time default)
      p.distribution = Distribution::ggx;
      p.masking = Masking::smith_correlated;
      p.fresnel = FresnelType::schlick;
      break;
    case 7:  // GGX, height-correlated Smith, exact conductor
      p.distribution = Distribution::ggx;
      p.masking = Masking::smith_correlated;
      gold_like_conductor(p);
      break;
    case 8:  // the CLI's default template's terms: exact Smith, exact dielectric
      p.masking = Masking::smith_correlated;
      p.fresnel = FresnelType::dielectric;
      break;
    case 9:  // exact Smith with Schlick: what the Smith Lambda costs beside variant 10's
      p.masking = Masking::smith_correlated;
      p.fresnel = FresnelType::schlick;
      break;
    case 10:  // rational Smith, Schlick
      p.masking = Masking::smith_correlated;
      p.smith_form = SmithForm::rational;
      p.fresnel = FresnelType::schlick;
      break;
    case 11:  // rational Smith, exact conductor
      p.masking = Masking::smith_correlated;
      p.smith_form = SmithForm::rational;
      gold_like_conductor(p);
      break;
    case 12:  // variant 1 with an eta per channel: three Fresnel evaluations, not one
      p.masking = Masking::v_cavity;
      p.fresnel = FresnelType::dielectric;
      p.eta = {1.5, 1.6, 1.7};
      break;
    case 13:  // GGX, height-correlated Smith, OpenPBR's F82-tint (copper's, brdfkit metals)
      p.distribution = Distribution::ggx;
      p.masking = Masking::smith_correlated;
      p.fresnel = FresnelType::f82_tint;
      p.f0 = {0.9318, 0.6227, 0.5223};
      p.f82_tint = {0.9819, 0.9469, 0.9449};
      break;
    default:  // Lambert only
      p.model = Model::lambert;
      break;
  }
  update_derived(p);
  return p;
}
const char* kNames[] = {"vcavity_schlick",        "vcavity_dielectric",
                        "smith_conductor",        "smith_rational_dielectric",
                        "lambert_only",           "vcavity_conductor",
                        "ggx_smith_schlick",      "ggx_smith_conductor",
                        "smith_dielectric",       "smith_schlick",
                        "smith_rational_schlick", "smith_rational_conductor",
                        "vcavity_dielectric_rgb", "ggx_smith_f82_tint"};

template <class T>
struct Data {
  std::vector<T> c[6];
  std::vector<T> r, g, b;
  explicit Data(std::size_t n) : r(n), g(n), b(n) {
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(0, 1);
    for (std::size_t i = 0; i < n; ++i)
      for (int w = 0; w < 2; ++w) {
        const double z = u(rng) * 1.06 - 0.06, rr = std::sqrt(std::max(0.0, 1 - z * z)),
                     phi = 6.283185307 * u(rng);
        c[3 * w].push_back(T(rr * std::cos(phi)));
        c[3 * w + 1].push_back(T(rr * std::sin(phi)));
        c[3 * w + 2].push_back(T(z));
      }
  }
};

constexpr std::size_t kN = 8192;

template <class T>
void BM_Scalar(benchmark::State& st) {
  const MaterialParams<T> p = cast_params<T>(variant(static_cast<int>(st.range(0))));
  Data<T> d(kN);
  for (auto _ : st) {
    for (std::size_t j = 0; j < kN; ++j) {
      const Rgb<T> f = eval_material(p, Vec3<T>(d.c[0][j], d.c[1][j], d.c[2][j]),
                                     Vec3<T>(d.c[3][j], d.c[4][j], d.c[5][j]));
      d.r[j] = f.x;
      d.g[j] = f.y;
      d.b[j] = f.z;
    }
    benchmark::DoNotOptimize(d.r.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * kN));
  st.SetLabel(kNames[st.range(0)]);
}

#if defined(__x86_64__)
// 12 independent chains of FMAs; flops = 2 x lanes per instruction
__attribute__((target("avx512f"))) void fma_chains_512(std::int64_t reps, float* out) {
  __m512 a[12];
  for (int i = 0; i < 12; ++i) a[i] = _mm512_set1_ps(1.0f + i * 1e-3f);
  const __m512 b = _mm512_set1_ps(0.9999f), c = _mm512_set1_ps(1e-4f);
  for (std::int64_t k = 0; k < reps; ++k)
    for (int i = 0; i < 12; ++i) a[i] = _mm512_fmadd_ps(a[i], b, c);
  for (int i = 0; i < 12; ++i) {
    float lanes[16];
    _mm512_storeu_ps(lanes, a[i]);
    out[i] = lanes[0];
  }
}
__attribute__((target("avx2,fma"))) void fma_chains_256(std::int64_t reps, float* out) {
  __m256 a[12];
  for (int i = 0; i < 12; ++i) a[i] = _mm256_set1_ps(1.0f + i * 1e-3f);
  const __m256 b = _mm256_set1_ps(0.9999f), c = _mm256_set1_ps(1e-4f);
  for (std::int64_t k = 0; k < reps; ++k)
    for (int i = 0; i < 12; ++i) a[i] = _mm256_fmadd_ps(a[i], b, c);
  for (int i = 0; i < 12; ++i) {
    float lanes[8];
    _mm256_storeu_ps(lanes, a[i]);
    out[i] = lanes[0];
  }
}
#endif

/// This core's float FMA peak in flop/s (AVX-512 if the CPU has it, else AVX2 + FMA; 0 if
/// neither), the best of 5 timings of 2e6 x 12 FMAs, measured once per run.
double fma_peak_flops() {
  static const double peak = [] {
#if defined(__x86_64__)
    const bool wide = __builtin_cpu_supports("avx512f");
    if (!wide && !__builtin_cpu_supports("fma")) return 0.0;
    float sink[12];
    const std::int64_t reps = 2000000;
    double best = 1e300;
    for (int t = 0; t < 5; ++t) {
      const auto t0 = std::chrono::steady_clock::now();
      wide ? fma_chains_512(reps, sink) : fma_chains_256(reps, sink);
      best = std::min(best,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    benchmark::DoNotOptimize(sink);
    return static_cast<double>(reps) * 12 * (wide ? 32 : 16) / best;
#else
    return 0.0;
#endif
  }();
  return peak;
}

template <class T>
void BM_Batch(benchmark::State& st) {
  const MaterialParams<T> p = cast_params<T>(variant(static_cast<int>(st.range(0))));
  Data<T> d(kN);
  for (auto _ : st) {
    eval_batch(p, {d.c[0], d.c[1], d.c[2]}, {d.c[3], d.c[4], d.c[5]}, {d.r, d.g, d.b});
    benchmark::DoNotOptimize(d.r.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * kN));
  st.SetLabel(kNames[st.range(0)]);
  // float: flops per pair (op_count.hpp; at a valid pair, where every term runs: the batch
  // computes every pair's terms, valid or not), and that work as a share of this core's float
  // FMA peak, measured in this run (the column is a fraction; Google Benchmark prints every
  // rate with "/s")
  if constexpr (std::is_same_v<T, float>) {
    const double flops = bench::batch_flops_per_eval(variant(static_cast<int>(st.range(0))),
                                                     {0.3, 0.2, 0.93}, {-0.5, 0.1, 0.86});
    st.counters["flops_per_eval"] = flops;
    if (const double peak = fma_peak_flops(); peak > 0)
      st.counters["fma_peak_share"] = benchmark::Counter(
          static_cast<double>(st.iterations()) * kN * flops / peak, benchmark::Counter::kIsRate);
  }
}

BENCHMARK_TEMPLATE(BM_Scalar, double)->DenseRange(0, 13);
BENCHMARK_TEMPLATE(BM_Scalar, float)->DenseRange(0, 13);
BENCHMARK_TEMPLATE(BM_Batch, float)->DenseRange(0, 13);
BENCHMARK_TEMPLATE(BM_Batch, double)->DenseRange(0, 13);

// The float batch's Fresnel table (batch.hpp, detail::fresnel_table_report): its build and
// test, which a batch of 2048 pairs or more pays once per material and thread (then cached),
// for the conductor variant's three channels and the dielectric's one
void BM_FresnelTableBuild(benchmark::State& st) {
  const MaterialParams<float> p = cast_params<float>(variant(static_cast<int>(st.range(0))));
  for (auto _ : st) benchmark::DoNotOptimize(detail::fresnel_table_report(p).worst_error);
  st.SetLabel(kNames[st.range(0)]);
}
BENCHMARK(BM_FresnelTableBuild)->Arg(2)->Arg(8)->Unit(benchmark::kMicrosecond);

// Fresnel alone, one channel, cos spread evenly over [0, 1].
template <class T, int Kind>
void BM_Fresnel(benchmark::State& st) {
  std::vector<T> c(4096), out(4096);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = T((i + 0.5) / c.size());
  for (auto _ : st) {
    for (std::size_t i = 0; i < c.size(); ++i) {
      if constexpr (Kind == 0) out[i] = fresnel_schlick(c[i], T(0.04));
      if constexpr (Kind == 1) out[i] = fresnel_dielectric(c[i], T(1.5));
      if constexpr (Kind == 2) out[i] = fresnel_conductor(c[i], T(0.22), T(3.2));
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  st.SetItemsProcessed(static_cast<std::int64_t>(st.iterations() * c.size()));
}
BENCHMARK_TEMPLATE(BM_Fresnel, float, 0)->Name("BM_Fresnel<float>/schlick");
BENCHMARK_TEMPLATE(BM_Fresnel, float, 1)->Name("BM_Fresnel<float>/exact_dielectric");
BENCHMARK_TEMPLATE(BM_Fresnel, float, 2)->Name("BM_Fresnel<float>/exact_conductor");
BENCHMARK_TEMPLATE(BM_Fresnel, double, 0)->Name("BM_Fresnel<double>/schlick");
BENCHMARK_TEMPLATE(BM_Fresnel, double, 1)->Name("BM_Fresnel<double>/exact_dielectric");
BENCHMARK_TEMPLATE(BM_Fresnel, double, 2)->Name("BM_Fresnel<double>/exact_conductor");

}  // namespace

// This core's fp32 FMA throughput, measured in the same run with the chains fma_peak_flops()
// times: 12 independent chains of 512-bit (or 256-bit) FMAs, flops = 2 x 16 (or 8) per
// instruction.
#if defined(__x86_64__)
namespace {
template <int kLanes>
void peak_fma(benchmark::State& st) {
  if (!__builtin_cpu_supports(kLanes == 16 ? "avx512f" : "fma")) {
    st.SkipWithError(kLanes == 16 ? "no AVX-512" : "no FMA");
    return;
  }
  float sink[12];
  for (auto _ : st) {
    kLanes == 16 ? fma_chains_512(1000, sink) : fma_chains_256(1000, sink);
    benchmark::DoNotOptimize(sink);
  }
  st.counters["GFLOPs"] =
      benchmark::Counter(static_cast<double>(st.iterations()) * 1000 * 12 * 2 * kLanes,
                         benchmark::Counter::kIsRate, benchmark::Counter::kIs1000);
}
void BM_PeakFma512(benchmark::State& st) {
  peak_fma<16>(st);
}
void BM_PeakFma256(benchmark::State& st) {
  peak_fma<8>(st);
}
BENCHMARK(BM_PeakFma512);
BENCHMARK(BM_PeakFma256);

// Throughput of the 512-bit instructions the float batch's exact terms are made of, in FMA
// instruction times (fma_times_per_op: how many FMAs this core issues in the time it takes to
// issue one; 2 per cycle on this Zen 5 core): square root, division, and the reciprocal square
// root estimate (core::rsqrt). 8 independent sums of the op's results on 64 float vectors.
__attribute__((target("avx512f"))) inline __m512 issue_op(int op, __m512 x) {
  // the masked forms with every lane set: GCC 12's unmasked ones start from an undefined
  // vector, which -Wuninitialized reports
  return op == 0   ? _mm512_mask_sqrt_ps(x, 0xFFFF, x)
         : op == 1 ? _mm512_div_ps(_mm512_set1_ps(1.5f), x)
                   : _mm512_mask_rsqrt14_ps(x, 0xFFFF, x);
}
template <int kOp>
__attribute__((target("avx512f"))) float issue_chains(std::int64_t reps, const float* in) {
  __m512 s[8];
  for (int i = 0; i < 8; ++i) s[i] = _mm512_setzero_ps();
  for (std::int64_t k = 0; k < reps; ++k)
    for (int i = 0; i < 8; ++i)
      s[i] = _mm512_add_ps(s[i], issue_op(kOp, _mm512_loadu_ps(in + ((k * 8 + i) & 63) * 16)));
  float lanes[16], r = 0;
  for (int i = 0; i < 8; ++i) {
    _mm512_storeu_ps(lanes, s[i]);
    r += lanes[0];
  }
  return r;
}
template <int kOp>
void BM_Issue512(benchmark::State& st) {
  if (!__builtin_cpu_supports("avx512f")) {
    st.SkipWithError("no AVX-512");
    return;
  }
  std::vector<float> in(64 * 16);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 1.0f + 1e-3f * static_cast<float>(i);
  for (auto _ : st) benchmark::DoNotOptimize(issue_chains<kOp>(1000, in.data()));
  const double ops = static_cast<double>(st.iterations()) * 1000 * 8;
  st.counters["ops"] = benchmark::Counter(ops, benchmark::Counter::kIsRate);
  if (const double peak = fma_peak_flops(); peak > 0)  // FMA instructions per second: peak / 32
    st.counters["fma_times_per_op"] = benchmark::Counter(
        ops / (peak / 32), benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_TEMPLATE(BM_Issue512, 0)->Name("BM_Issue512/sqrt");
BENCHMARK_TEMPLATE(BM_Issue512, 1)->Name("BM_Issue512/div");
BENCHMARK_TEMPLATE(BM_Issue512, 2)->Name("BM_Issue512/rsqrt14");
}  // namespace
#endif
