// Notebook: the generated GLSL in rasterized scenes. Does the raster image agree with the CPU
// reference, what does each model variant cost, what does pruning a scene's shader buy, how
// does the shadow map trade error for time, and can a rendered image be measured back into
// the material that made it?
//
// Run: cmake --build build --target run_glsl_scenes   (needs EGL + Mesa: headless llvmpipe)
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "brdfkit/core/progress.hpp"
#include "brdfkit/fit/fit.hpp"
#include "brdfkit/fit/published.hpp"
#include "brdfkit/gl/context.hpp"
#include "brdfkit/glsl/codegen.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/render/analysis.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "brdfkit/tools/image_io.hpp"
#include "brdfkit/tools/spirv.hpp"
#include "report.hpp"

using namespace brdfkit;
using namespace brdfkit::render;
using notebook::num;

namespace {

std::filesystem::path material_file(const std::string& f) {
  return std::filesystem::path(BRDFKIT_DATA_DIR) / "materials" / f;
}

Image diff_image(const RenderBuffers& a, const RenderBuffers& b, double gain) {
  Image d(a.color.width, a.color.height, 3);
  for (std::size_t i = 0; i < d.data.size(); ++i)
    d.data[i] = static_cast<float>(gain * std::abs(a.color.data[i] - b.color.data[i]));
  return d;
}

std::string image(notebook::Report& rep, const std::string& name, const Image& img,
                  const std::string& caption, double ev = 0) {
  tools::write_tonemapped_png(rep.dir() / (name + ".png"), img, ev);
  rep.md() << "![" << caption << "](" << name << ".png)\n\n";
  return name + ".png";
}

Scene measuring_scene(const Material& m) {
  Scene s;
  s.name = "sphere_measure";
  s.camera.position = {0, 0, 6};
  s.camera.fov_y_deg = 24;
  s.camera.width = s.camera.height = 160;
  s.materials.emplace("m", m);
  Object ball;
  ball.material = "m";
  s.objects = {ball};
  Light l;
  l.type = Light::Type::directional;
  l.intensity = Rgb<double>(3);
  l.shadows = false;
  s.lights = {l};
  return s;
}

// 1. gallery and raster vs reference
void scene_gallery(notebook::Report& rep) {
  rep.md() << "## 1. Built-in scenes: raster, reference, difference\n\nDifference images are "
              "|raster - reference| x 20. "
              "Silhouettes (1 px) and shadow-map edges differ by construction: the raster sphere "
              "is 96 x 48 quads and its "
              "shadow is a 1024^2 shadow map with 3 x 3 PCF; the reference sphere is exact and its "
              "shadow is hard. The "
              "interior statistics exclude those pixels, which are counted separately.\n\n";
  std::vector<std::vector<std::string>> err_rows;
  core::ProgressLine progress_scenes("glsl_scenes: raster and reference",
                                     builtin_scene_names().size(), true);
  for (const auto& name : builtin_scene_names()) {
    progress_scenes.step(name);
    const Scene s = builtin_scene(name);
    const ShadingTables t = shading_tables(s);
    RasterOptions ro;
    ro.frames = 5;
    const RenderBuffers img = render_raster(s, t, generate_scene_shader(s), ro);
    const RenderBuffers ref = render_reference(s, t);
    rep.md() << "### " << name << "\n\n" << builtin_scene_description(name) << "\n\n";
    image(rep, name + "_raster", img.color, name + ": raster (generated GLSL)");
    image(rep, name + "_diff", diff_image(img, ref, 20), name + ": |raster - reference| x 20");
    const ImageError e = compare_images(img, ref);
    err_rows.push_back({name, std::to_string(e.interior), num(e.rel_rms, 3), num(e.p50, 3),
                        num(e.p95, 3), num(e.p99, 3), std::to_string(e.silhouette),
                        std::to_string(e.coverage_mismatch), std::to_string(e.shadow_edge),
                        num(e.rel_rms_all, 3), num(img.frame_ms, 3)});
  }
  progress_scenes.clear();
  rep.table({"scene", "interior px", "rel RMS", "p50", "p95", "p99", "silhouette px",
             "coverage differs", "shadow-edge px", "rel RMS all px", "frame ms"},
            err_rows);
  rep.md() << "Pixel error = max over channels |a - b| / (max over channels b + 1e-3 x the "
              "99th-percentile value). The test "
              "suite (render_tests, Raster.BuiltInScenesMatchTheReference) holds interior rel RMS "
              "<= 5e-3 and p99 <= 2e-2 "
              "at 200 x 150.\n\n";
}

// 2. fitted and imported materials in the grid scene
void fitted_materials(notebook::Report& rep) {
  rep.md() << "## 2. Fitted and published materials\n\nThe Cornell `cayman` ASTM measurement "
              "fitted by `brdfkit fit` "
              "(Cook-Torrance template), and two of Ngan et al. 2005's published Cook-Torrance "
              "fits imported by "
              "`brdfkit import`, each on the sphere_env scene via `--material`.\n\n";
  std::vector<std::pair<std::string, Material>> mats;
  const measured::Table cayman =
      measured::read_table(std::filesystem::path(BRDFKIT_DATA_DIR) / "measured" / "cayman.astm");
  fit::FitOptions fo;
  mats.push_back(
      {"cayman (fitted)", fit::fit(cayman, fit::default_template("cook-torrance"), fo).material});
  const auto ngan =
      std::filesystem::path(BRDFKIT_DATA_DIR) / "published_fits" / "ngan_cooktorrance.fit";
  for (const char* n : {"gold-metallic-paint", "blue-acrylic"}) {
    try {
      mats.push_back(
          {std::string(n) + " (Ngan 2005)", fit::import_ngan_cook_torrance(ngan, n, false)});
    } catch (const std::exception& ex) {
      rep.md() << "(" << n << ": " << ex.what() << ")\n\n";
    }
  }
  core::ProgressLine progress_mats("glsl_scenes: fitted and published materials", mats.size(),
                                   true);
  for (const auto& [label, m] : mats) {
    progress_mats.step(label);
    Scene s = builtin_scene("sphere_env");
    replace_materials(s, m);
    const ShadingTables t = shading_tables(s);
    const RenderBuffers img = render_raster(s, t, generate_scene_shader(s));
    const RenderBuffers ref = render_reference(s, t);
    const ImageError e = compare_images(img, ref);
    // the decision `render --compare` makes: every covered pixel within its own tolerance
    const PixelCheck pc = check_pixels(s, t, img, &ref);
    std::string file = label.substr(0, label.find(' '));
    image(rep, "fitted_" + file, img.color,
          label + ": raster; interior rel RMS vs reference " + num(e.rel_rms, 3));
    rep.md() << "*" << label << "*: " << describe(m.params) << "; pixel check "
             << (pc.passed() ? "pass" : "**FAIL**") << " (worst pixel " << num(pc.worst, 3)
             << " of its tolerance, " << pc.over << " of " << pc.pixels
             << " over); raster vs exact reference interior rel RMS " << num(e.rel_rms, 3)
             << ", p99 " << num(e.p99, 3) << " (the facets and the shadow map's blur)"
             << "\n\n";
  }
  progress_mats.clear();
}

// 3. variant cost
void variant_costs(notebook::Report& rep) {
  rep.md() << "## 3. What each model variant costs\n\nSPIR-V instructions of the material's "
              "function alone (glslangValidator "
              "-G, then spirv-opt -O), and the frame time of sphere_point with the material on "
              "every object (pruned "
              "scene shader, 320 x 240, median of 5 frames).\n\n";
  struct V {
    const char* label;
    const char* json;
  };
  const V variants[] = {
      {"Lambert", R"({"name":"v","model":"lambert","kd":0.5})"},
      {"Beckmann + V-cavity + Schlick",
       R"({"name":"v","model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"schlick","f0":0.04},"kd":0.3,"ks":0.7})"},
      {"Beckmann + V-cavity + dielectric",
       R"({"name":"v","model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"dielectric","eta":1.5},"kd":0.3,"ks":0.7})"},
      {"Beckmann + Smith rational + Schlick",
       R"({"name":"v","model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"smith_correlated","smith_form":"rational","fresnel":{"type":"schlick","f0":0.04},"kd":0.3,"ks":0.7})"},
      {"Beckmann + Smith exact + dielectric",
       R"({"name":"v","model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"smith_correlated","smith_form":"exact","fresnel":{"type":"dielectric","eta":1.5},"kd":0.3,"ks":0.7})"},
      {"Beckmann + Smith exact + conductor",
       R"({"name":"v","model":"cook_torrance","distribution":"beckmann","alpha":0.2,"masking":"smith_correlated","smith_form":"exact","fresnel":{"type":"conductor","eta":[0.2,0.4,1.3],"k":[3.2,2.5,1.9]},"kd":0,"ks":1})"},
      {"anisotropic Beckmann + Smith exact + conductor",
       R"({"name":"v","model":"cook_torrance","distribution":"beckmann","alpha_x":0.3,"alpha_y":0.1,"masking":"smith_correlated","smith_form":"exact","fresnel":{"type":"conductor","eta":[1.5,0.9,0.6],"k":[7.6,6.4,5.3]},"kd":0,"ks":1})"},
      {"Gaussian (notes) + V-cavity + dielectric",
       R"({"name":"v","model":"cook_torrance","distribution":"gaussian","alpha":0.2,"masking":"v_cavity","fresnel":{"type":"dielectric","eta":1.5},"kd":0.3,"ks":0.7})"},
  };
  std::vector<std::vector<std::string>> rows;
  core::ProgressLine progress_variants("glsl_scenes: model variants", std::size(variants), true);
  for (const auto& v : variants) {
    progress_variants.step(v.label);
    const Material m = parse_material(v.json, "variant.json");
    glsl::Options go;
    const std::string lib = glsl::generate_library({m}, go) +
                            "\nlayout(location = 0) out vec4 o;\nin vec3 a;\nin vec3 b;\nvoid "
                            "main() { o = vec4(bk_v(a, b), 1.0); }\n";
    const tools::SpirvCount c = tools::count_spirv(lib);
    Scene s = builtin_scene("sphere_point");
    replace_materials(s, m);
    RasterOptions ro;
    ro.frames = 5;
    const double ms = render_raster(s, shading_tables(s), generate_scene_shader(s), ro).frame_ms;
    rows.push_back({v.label, std::to_string(c.function_instructions), std::to_string(c.optimized),
                    num(ms, 3)});
  }
  progress_variants.clear();
  rep.table({"variant", "SPIR-V instructions", "after spirv-opt -O", "sphere_point frame ms"},
            rows);
}

// 4. pruning
void pruning(notebook::Report& rep) {
  rep.md() << "## 4. Pruning the scene's shader\n\nFull: what a generic renderer ships (4 point + "
              "4 directional slots with "
              "uniform counts, shadow code for every slot, the environment compiled in, every "
              "material). Pruned: only what "
              "the scene uses. With `--max-error E` (`brdfkit glsl --scene NAME --max-error E`) a "
              "swap is kept only where the "
              "largest change over the scene's own shading points (from its G-buffer), relative to "
              "the material's peak "
              "radiance, stays within E. Each frame time is the median of 5 frames; \"full / "
              "this\" is the median over 5 "
              "interleaved (full, pruned) renders of their ratio. `build/bench/bench_render` "
              "measures the same with Google "
              "Benchmark.\n\n";
  std::vector<std::vector<std::string>> rows;
  core::ProgressLine progress_prune("glsl_scenes: pruning", builtin_scene_names().size(), true);
  for (const auto& name : builtin_scene_names()) {
    progress_prune.step(name);
    const Scene s = builtin_scene(name);
    const ShadingTables t = shading_tables(s);
    const RenderBuffers ref = render_reference(s, t);
    RasterOptions ro;
    ro.frames = 5;
    const SceneShader full = generate_scene_shader(s, {true, {}});
    const RenderBuffers rf = render_raster(s, t, full, ro);
    const tools::SpirvCount cf = tools::count_spirv(full.fragment);
    rows.push_back({name, "full", "", std::to_string(cf.function_instructions),
                    std::to_string(cf.optimized), num(rf.frame_ms, 3), "1",
                    num(compare_images(rf, ref).rel_rms, 3)});
    for (double budget : {0.0, 0.005, 0.02, 0.05}) {
      std::string changes;
      SceneShaderOptions so;
      if (budget > 0) {
        const PruneResult pr = prune(s, t, rf, budget);
        for (const auto& st : pr.steps)
          if (st.accepted)
            changes += st.material + ": " + st.change + " (" + num(st.error, 2) + "); ";
        so.overrides = pr.materials;
      }
      const SceneShader sh = generate_scene_shader(s, so);
      const ShadingTables tp = budget > 0 ? shading_tables(s, so.overrides) : t;
      // the ratio is the median over 5 interleaved (full, pruned) render pairs, each frame time
      // itself the median of 5 frames, so a drift of the machine's speed hits both alike
      std::vector<double> ratios, pruned_ms;
      RenderBuffers rp;
      for (int k = 0; k < 5; ++k) {
        const double full_ms = render_raster(s, t, full, ro).frame_ms;
        rp = render_raster(s, tp, sh, ro);
        ratios.push_back(full_ms / rp.frame_ms);
        pruned_ms.push_back(rp.frame_ms);
      }
      auto median = [](std::vector<double> v) {
        std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
        return v[v.size() / 2];
      };
      const tools::SpirvCount c = tools::count_spirv(sh.fragment);
      rows.push_back({name, "pruned, E = " + num(budget, 2), changes.empty() ? "-" : changes,
                      std::to_string(c.function_instructions), std::to_string(c.optimized),
                      num(median(pruned_ms), 3), num(median(ratios), 3),
                      num(compare_images(rp, ref).rel_rms, 3)});
    }
  }
  progress_prune.clear();
  rep.table({"scene", "shader", "swaps applied (measured error)", "SPIR-V instr.", "after -O",
             "frame ms", "full / this", "rel RMS vs reference"},
            rows);
}

// 5. shadow map
void shadow_maps(notebook::Report& rep) {
  rep.md() << "## 5. Shadow-map resolution and PCF: error against frame time\n\nsphere_point, "
              "error = rel RMS over all "
              "pixels but silhouettes (so shadow-map edges count) against the hard-shadow "
              "reference.\n\n";
  Scene s = builtin_scene("sphere_point");
  const ShadingTables t = shading_tables(s);
  const RenderBuffers ref = render_reference(s, t);
  std::vector<notebook::Report::Series> series;
  std::vector<std::vector<std::string>> rows;
  core::ProgressLine progress_pcf("glsl_scenes: shadow maps", 3, true);
  for (int pcf : {1, 3, 5}) {
    progress_pcf.step("PCF " + std::to_string(pcf));
    notebook::Report::Series ser("PCF " + std::to_string(pcf) + "x" + std::to_string(pcf));
    for (int res : {256, 512, 1024, 2048, 4096}) {
      s.shadow.resolution = res;
      s.shadow.pcf = pcf;
      RasterOptions ro;
      ro.frames = 5;
      const RenderBuffers img = render_raster(s, t, generate_scene_shader(s), ro);
      const ImageError e = compare_images(img, ref);
      ser.rows.push_back({img.frame_ms, e.rel_rms_with_shadow_edges});
      rows.push_back({std::to_string(res), std::to_string(pcf), num(img.frame_ms, 3),
                      num(img.shadow_ms, 3), num(e.rel_rms_with_shadow_edges, 3)});
    }
    series.push_back(ser);
  }
  progress_pcf.clear();
  rep.plot("shadow_error_vs_time",
           "shadow-map error against frame time (points: 256 .. 4096 texels)", series,
           "frame time (ms)", "rel RMS incl. shadow edges", "set logscale y");
  rep.table({"resolution", "PCF", "frame ms", "shadow pass ms", "rel RMS incl. shadow edges"},
            rows);
  rep.md() << "The error falls with resolution. Against a hard-shadow reference PCF adds error "
              "(it blurs the edge the "
              "reference keeps sharp) while it removes the staircase; it is the look, not the "
              "accuracy, that PCF buys.\n\n";
}

// 6. closed loop
void closed_loop(notebook::Report& rep) {
  rep.md() << "## 6. Closing the loop: measuring materials from their images\n\nA sphere of each "
              "material is rendered under a "
              "directional light at six angles from the camera (10 to 150 degrees), the G-buffer "
              "gives (wi, wo) per pixel, "
              "f = L / (E cos theta_i) gives the sample, and `brdfkit::fit::fit` fits the same "
              "model structure from a start "
              "away from the truth. (CLI: `brdfkit render SCENE --sweep 6 --samples-out s.csv && "
              "brdfkit fit s.csv --model "
              "M.json`.)\n\n";
  std::vector<std::vector<std::string>> rows;
  std::vector<Material> truths;
  for (const char* f : {"red_plastic.json", "schlick_ceramic.json", "copper_v_cavity.json",
                        "glass_gaussian.json", "gold_beckmann_smith.json"})
    truths.push_back(load_material(material_file(f)));
  // a conductor within the fitted model's reach: one n, k for every channel, coloured ks
  truths.push_back(parse_material(
      R"({"name":"grey_metal","model":"cook_torrance","distribution":"beckmann","alpha":0.25,
    "masking":"smith_correlated","fresnel":{"type":"conductor","eta":1.2,"k":3.0},"kd":0,"ks":[0.9,0.8,0.6]})",
      "grey_metal"));
  core::ProgressLine progress_loop("glsl_scenes: measuring from images", truths.size(), true);
  for (const Material& truth : truths) {
    progress_loop.step(truth.name);
    Scene s = measuring_scene(truth);
    const measured::Table all = sphere_samples(s, 6);  // as `brdfkit render --sweep 6`
    Material templ = truth;
    templ.params.alpha_x = templ.params.alpha_y = truth.params.alpha_x * 2.5;
    templ.params.kd = Rgb<double>(0.3);
    templ.params.ks = Rgb<double>(0.5);
    fit::FitOptions fo;
    const fit::FitResult r = fit::fit(all, templ, fo);
    const auto& p = r.material.params;
    const auto& q = truth.params;
    auto rgb = [](const Rgb<double>& c) {
      return num(c.x, 4) + " " + num(c.y, 4) + " " + num(c.z, 4);
    };
    rows.push_back(
        {truth.name, std::to_string(all.samples.size()),
         num(q.alpha_x, 4) + " / " + num(p.alpha_x, 5), rgb(q.kd) + " / " + rgb(p.kd),
         rgb(q.ks) + " / " + rgb(p.ks),
         q.fresnel == FresnelType::schlick ? rgb(q.f0) + " / " + rgb(p.f0)
         : q.fresnel == FresnelType::conductor
             ? rgb(q.eta) + " (k " + rgb(q.k) + ") / " + rgb(p.eta) + " (k " + rgb(p.k) + ")"
             : rgb(q.eta) + " / " + rgb(p.eta),
         num(r.metrics.rel_rmse, 3), r.quality});
  }
  progress_loop.clear();
  rep.table({"material", "samples", "alpha true / fit", "kd true / fit", "ks true / fit",
             "eta (k) or f0 true / fit", "rel RMSE", "quality"},
            rows);
  rep.md() << "Where the model structure can represent the material, the parameters come back to "
              "float precision, a "
              "conductor's n and k included (grey_metal). The fitter shares the Fresnel "
              "parameters across channels (so the "
              "scalar part of f is computed once per sample): a conductor with per-channel n, k "
              "(gold, copper) cannot be "
              "represented exactly, ks absorbs the difference, and alpha is still recovered.\n\n";
}

}  // namespace

int main(int argc, char** argv) {
  std::string why;
  auto ctx = gl::GlContext::create(gl::GlContext::Api::gl45_core, &why);
  if (!ctx) {
    std::fprintf(stderr, "glsl_scenes: no headless GL context: %s\n", why.c_str());
    return 1;
  }
  notebook::Report rep(notebook::output_dir(argc, argv, BRDFKIT_REPORT_DIR),
                       "GLSL in rasterized scenes");
  rep.md()
      << "Every image here is the generated GLSL running on " << ctx->renderer()
      << " with no display, compared with brdfkit's CPU reference: one ray per pixel centre, exact "
         "spheres and rectangles, exact hard shadows, the C++ BRDF in double. Both renderers share "
         "one shading "
         "definition (render/shading.hpp): lights times f cos, plus reflection mapping weighted by "
         "the lobe's "
         "directional albedo and the diffuse irradiance of the environment. Reproduce with "
         "`cmake --build build --target run_glsl_scenes`; single images with `brdfkit render NAME "
         "-o x.exr --compare`.\n\n";

  scene_gallery(rep);
  fitted_materials(rep);
  variant_costs(rep);
  pruning(rep);
  shadow_maps(rep);
  closed_loop(rep);
  rep.write();
  return 0;
}
