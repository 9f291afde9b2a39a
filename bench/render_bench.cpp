// Frame time on llvmpipe of the full shader against the scene's pruned one, per built-in scene,
// as a ratio measured in the same iteration; SPIR-V instruction counts; the image error of each
// variant against the CPU reference; and shadow-map resolution / PCF size against error and time.
//   build/bench/bench_render
// Each iteration rasterizes 5 frames and reports their median (the first includes llvmpipe's JIT).
#include <benchmark/benchmark.h>
#include <algorithm>

#include <cstdio>
#include <map>

#include "brdfkit/gl/context.hpp"
#include "brdfkit/render/analysis.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "brdfkit/tools/spirv.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::render;

gl::GlContext* context() {
  static std::unique_ptr<gl::GlContext> ctx = [] {
    std::string why;
    auto c = gl::GlContext::create(gl::GlContext::Api::gl45_core, &why);
    if (!c) std::fprintf(stderr, "bench_render: no GL context: %s\n", why.c_str());
    return c;
  }();
  return ctx.get();
}

struct Prepared {
  Scene scene;
  ShadingTables tables, budget_tables;  // budget_tables: the pruned materials' albedo rows
  RenderBuffers reference;
  SceneShader full, pruned, budget;  // budget: pruned with --max-error 0.02
  std::string budget_steps;
};

const Prepared& prepared(const std::string& name) {
  static std::map<std::string, Prepared> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  Prepared p;
  p.scene = builtin_scene(name);
  p.tables = shading_tables(p.scene);
  p.reference = render_reference(p.scene, p.tables);
  p.full = generate_scene_shader(p.scene, {true, {}});
  p.pruned = generate_scene_shader(p.scene);
  const RenderBuffers g = render_raster(p.scene, p.tables, p.pruned);
  const PruneResult pr = prune(p.scene, p.tables, g, 0.02);
  for (const auto& s : pr.steps)
    if (s.accepted) p.budget_steps += s.material + ": " + s.change + "; ";
  p.budget = generate_scene_shader(p.scene, {false, pr.materials});
  p.budget_tables = shading_tables(p.scene, pr.materials);
  return cache.emplace(name, std::move(p)).first->second;
}

const SceneShader& variant(const Prepared& p, int v) {
  return v == 0 ? p.full : v == 1 ? p.pruned : p.budget;
}
const ShadingTables& tables(const Prepared& p, int v) {
  return v == 2 ? p.budget_tables : p.tables;
}
const char* variant_name(int v) {
  return v == 0 ? "full" : v == 1 ? "pruned" : "pruned+max-error-0.02";
}

void BM_Frame(benchmark::State& state, const std::string& name) {
  if (!context()) return state.SkipWithError("no GL context");
  const Prepared& p = prepared(name);
  const int v = static_cast<int>(state.range(0));
  const SceneShader& sh = variant(p, v);
  RenderBuffers img;
  for (auto _ : state) {
    RasterOptions o;
    o.frames = 5;
    img = render_raster(p.scene, tables(p, v), sh, o);
    state.SetIterationTime(img.frame_ms / 1000);
  }
  const ImageError e = compare_images(img, p.reference);
  const tools::SpirvCount c = tools::count_spirv(sh.fragment);
  state.counters["spirv"] = double(c.function_instructions);
  state.counters["spirv_opt"] = double(c.optimized);
  state.counters["rel_rms"] = e.rel_rms;
  state.counters["p99"] = e.p99;
  state.SetLabel(variant_name(v) + std::string(v == 2 ? " (" + p.budget_steps + ")" : ""));
}

// full / pruned frame time: each iteration renders both, interleaved; the counters are the
// medians over the iterations (of the two frame times and of their per-iteration ratio)
void BM_FullOverPruned(benchmark::State& state, const std::string& name) {
  if (!context()) return state.SkipWithError("no GL context");
  const Prepared& p = prepared(name);
  const int v = static_cast<int>(state.range(0));
  std::vector<double> full_ms, pruned_ms, ratio;
  for (auto _ : state) {
    RasterOptions o;
    o.frames = 5;
    full_ms.push_back(render_raster(p.scene, p.tables, p.full, o).frame_ms);
    pruned_ms.push_back(render_raster(p.scene, tables(p, v), variant(p, v), o).frame_ms);
    ratio.push_back(full_ms.back() / pruned_ms.back());
    state.SetIterationTime((full_ms.back() + pruned_ms.back()) / 1000);
  }
  auto median = [](std::vector<double> x) {
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    return x[x.size() / 2];
  };
  state.counters["full_ms"] = median(full_ms);
  state.counters["pruned_ms"] = median(pruned_ms);
  state.counters["ratio"] = median(ratio);
  state.SetLabel(variant_name(v));
}

// shadow-map resolution x PCF: error (incl. shadow edges) against frame time, sphere_point
void BM_ShadowMap(benchmark::State& state) {
  if (!context()) return state.SkipWithError("no GL context");
  const Prepared& base = prepared("sphere_point");
  Scene s = base.scene;
  s.shadow.resolution = static_cast<int>(state.range(0));
  s.shadow.pcf = static_cast<int>(state.range(1));
  const SceneShader sh = generate_scene_shader(s);
  RenderBuffers img;
  for (auto _ : state) {
    RasterOptions o;
    o.frames = 5;
    img = render_raster(s, base.tables, sh, o);
    state.SetIterationTime(img.frame_ms / 1000);
  }
  const ImageError e = compare_images(img, base.reference);
  state.counters["shadow_ms"] = img.shadow_ms;
  state.counters["rel_rms_shadow"] = e.rel_rms_with_shadow_edges;
  state.counters["shadow_edge_px"] = double(e.shadow_edge);
}

const bool registered = [] {
  for (const auto& n : builtin_scene_names()) {
    benchmark::RegisterBenchmark(("BM_Frame/" + n).c_str(), BM_Frame, n)
        ->DenseRange(0, 2)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(3);
    benchmark::RegisterBenchmark(("BM_FullOverPruned/" + n).c_str(), BM_FullOverPruned, n)
        ->DenseRange(1, 2)
        ->UseManualTime()
        ->Unit(benchmark::kMillisecond)
        ->Iterations(5);
  }
  benchmark::RegisterBenchmark("BM_ShadowMap", BM_ShadowMap)
      ->ArgsProduct({{256, 512, 1024, 2048, 4096}, {1, 3, 5}})
      ->UseManualTime()
      ->Unit(benchmark::kMillisecond)
      ->Iterations(3);
  return true;
}();

}  // namespace
