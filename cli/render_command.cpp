#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/format.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/core/progress.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/render/analysis.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "brdfkit/tools/image_io.hpp"
#include "brdfkit/tools/plot.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "scene_common.hpp"

namespace brdfkit::cli {

render::Scene load_scene_arg(const std::string& arg, bool allow_paths_outside) {
  std::error_code ec;
  const std::filesystem::path p(arg);
  if (p.extension() == ".json" || std::filesystem::exists(p, ec))
    return render::load_scene(
        p, tools::read_image,
        allow_paths_outside ? render::PathPolicy::anywhere : render::PathPolicy::confined);
  for (const auto& n : render::builtin_scene_names())
    if (n == arg) return render::builtin_scene(n);
  std::string names;
  for (const auto& n : render::builtin_scene_names()) names += " " + n;
  throw UsageError("\"" + arg +
                   "\" is neither a scene file nor a built-in scene (built in:" + names + ")");
}

namespace {

// --compare's difference image (as pbrt's imgtool diff): the pixel error whose percentiles it
// prints (render::pixel_errors), log10 from 1e-6, in false colour with a colour bar; a pixel
// neither renderer covers is white (-7 on the bar: gnuplot's image reads its grid from the first
// rows, which may not be NaN).
void write_error_figure(const render::RenderBuffers& img, const render::RenderBuffers& ref,
                        const std::string& name, const std::filesystem::path& png) {
  const int w = ref.color.width, h = ref.color.height;
  const std::vector<double> pe = render::pixel_errors(img, ref);
  tools::PlotSeries e{"", "image", "1:2:3", {}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double v = pe[static_cast<std::size_t>(y) * w + x];
      e.rows.push_back(
          {double(x), double(h - 1 - y), std::isnan(v) ? -7.0 : std::log10(std::max(v, 1e-6))});
    }
  tools::write_plot({{name + ": |raster - reference| / reference (white: background)",
                      "x (pixels)",
                      "y (pixels)",
                      "set xrange [-0.5:" + std::to_string(w - 0.5) +
                          "]\nset yrange [-0.5:" + std::to_string(h - 0.5) +
                          "]\nset size ratio -1\nset cbrange [-7:0]\n"
                          "set palette defined (-7 'white', -6.01 'white', -6 'black', -4.5 "
                          "'blue', -3 'green', -2 'yellow', -1 'orange', 0 'red')\n"
                          "set cblabel 'log10 relative error' offset 1,0\n",
                      {e},
                      false}},
                    png, std::max(640, 2 * w + 240), std::max(420, 2 * h + 120));
}

}  // namespace

std::unique_ptr<gl::GlContext> make_gl_context() {
  std::string why;
  auto ctx = gl::GlContext::create(gl::GlContext::Api::gl45_core, &why);
  if (!ctx) throw std::runtime_error("no headless OpenGL 4.5 context: " + why);
  return ctx;
}

namespace {

struct RenderArgs {
  std::string scene, material, out, png, reference, samples_out;
  bool json = false;
  bool list = false, compare = false, full = false, allow_paths_outside = false, quiet = false;
  int shadow_res = 0, pcf = 0, width = 0, height = 0, frames = 1, sweep = 1;
  double exposure = 0, noise = 0;
  std::uint64_t seed = 1;
};

/// The options that do not go together, refused before anything is read.
void check_render_args(const RenderArgs& a) {
  if (a.scene.empty()) throw UsageError("render: give a SCENE (file or built-in name) or --list");
  if (a.out.empty() && a.samples_out.empty() && !a.compare)
    throw UsageError("render: give -o out.exr, --samples-out or --compare");
  if (!a.out.empty() && std::filesystem::path(a.out).extension() != ".exr")
    throw UsageError("-o: the image is written as EXR (.exr)");
  if (a.pcf && a.pcf % 2 == 0) throw UsageError("--pcf: the kernel size must be odd");
  if (!a.png.empty() && std::filesystem::path(a.png).extension() != ".png")
    throw UsageError("--png: the file must end in .png");
  if (!a.png.empty() && a.out.empty()) throw UsageError("--png needs -o out.exr");
  if (!a.reference.empty() && std::filesystem::path(a.reference).extension() != ".exr")
    throw UsageError("--reference: the reference image is written as EXR (.exr)");
  if (!std::isfinite(a.exposure) || std::abs(a.exposure) > 64)
    throw UsageError("--exposure: expected stops in [-64, 64]");
  if (a.sweep > 1 && a.samples_out.empty()) throw UsageError("--sweep needs --samples-out");
  if (a.noise > 0 && a.samples_out.empty()) throw UsageError("--noise needs --samples-out");
}

/// --samples-out: the sphere method's samples of the first object's material from --sweep
/// light positions, with --noise, as CSV. Returns how many.
std::size_t write_samples(const render::Scene& s, const RenderArgs& a, FILE* text) {
  if (s.lights.size() != 1 || s.environment)
    throw UsageError("--samples-out: the scene must have exactly one light and no environment");
  const std::string first = s.objects.front().material;
  core::ProgressLine progress("render --sweep", static_cast<std::size_t>(a.sweep),
                              !a.quiet && a.sweep > 1);
  // its description: the counts
  measured::Table all = render::sphere_samples(
      s, a.sweep, 0, nullptr, [&](const std::string& step) { progress.step(step); });
  progress.clear();
  all.description += " (" + std::to_string(a.sweep) + " light position(s), material \"" +
                     s.materials.at(first).name + "\"";
  if (a.noise > 0) {
    measured::add_noise(all, a.noise, a.seed);
    all.description += ", log-normal noise sigma " + core::format_number(a.noise) + " seed " +
                       std::to_string(a.seed);
  }
  all.description += ")";
  measured::write_csv(all, a.samples_out);
  std::fprintf(text, "wrote %s: %zu BRDF samples from %d image(s) of %s\n", a.samples_out.c_str(),
               all.samples.size(), a.sweep, s.name.c_str());
  return all.samples.size();
}

/// --compare and --reference: the CPU reference, its image error and difference figure, and the
/// pixel check (every covered pixel against the C++ shading at the raster's own geometry, within
/// the tolerance its causes give it: render::check_pixels), into `report`. Returns whether the
/// pixel check passed.
bool compare_with_reference(const render::Scene& s, const render::ShadingTables& tables,
                            const render::RenderBuffers& img, const RenderArgs& a, FILE* text,
                            nlohmann::json& report) {
  const auto ref = render::render_reference(s, tables);
  if (!a.reference.empty()) {
    tools::write_exr(a.reference, ref.color);
    std::fprintf(text, "wrote %s (CPU reference)\n", a.reference.c_str());
  }
  const auto e = render::compare_images(img, ref);
  std::fprintf(text, "raster vs reference: %s\n", e.summary().c_str());
  if (!a.out.empty()) {
    const std::filesystem::path o(a.out);
    const std::filesystem::path png = o.parent_path() / (o.stem().string() + "_error.png");
    if (tools::have_gnuplot()) {
      write_error_figure(img, ref, s.name, png);
      std::fprintf(text, "wrote %s (relative error against the reference, false colour)\n",
                   png.string().c_str());
    } else {
      std::fprintf(stderr, "brdfkit: warning: gnuplot not found: no %s\n", png.string().c_str());
    }
  }
  const render::PixelCheck pc = render::check_pixels(s, tables, img, &ref);
  std::fprintf(text, "image check (every covered pixel within its own tolerance): %s\n  %s\n",
               pc.passed() ? "pass" : "FAIL", pc.summary().c_str());
  report["error"] = {{"interior_pixels", e.interior},
                     {"rel_rms", e.rel_rms},
                     {"p50", e.p50},
                     {"p95", e.p95},
                     {"p99", e.p99},
                     {"max", e.max},
                     {"silhouette_pixels", e.silhouette},
                     {"coverage_mismatch", e.coverage_mismatch},
                     {"shadow_edge_pixels", e.shadow_edge},
                     {"rel_rms_with_shadow_edges", e.rel_rms_with_shadow_edges},
                     {"rel_rms_all", e.rel_rms_all}};
  report["pixel_check"] = {{"passed", pc.passed()},
                           {"pixels", pc.pixels},
                           {"over", pc.over},
                           {"worst_ratio", pc.worst},
                           {"shadow_edge_pixels", pc.shadow_edge},
                           {"tessellation", pc.tessellation},
                           {"worst_at", pc.where}};
  return pc.passed();
}

/// `brdfkit render`: its exit code (a failed pixel check: kExitCheckFailed).
int run_render(const RenderArgs& a) {
  if (a.list) {
    for (const auto& n : render::builtin_scene_names())
      std::printf("%-14s %s\n", n.c_str(), render::builtin_scene_description(n).c_str());
    return kExitOk;
  }
  // with --json, stdout holds the JSON document alone
  FILE* const text = a.json ? stderr : stdout;
  check_render_args(a);
  render::Scene s = load_scene_arg(a.scene, a.allow_paths_outside);
  if (!a.material.empty()) render::replace_materials(s, load_analytic(a.material)->material());
  if (a.shadow_res) s.shadow.resolution = a.shadow_res;
  if (a.pcf) s.shadow.pcf = a.pcf;
  if (a.width) s.camera.width = a.width;
  if (a.height) s.camera.height = a.height;
  auto ctx = make_gl_context();
  core::OutputTransaction outputs;  // every file of the run, or none (existing ones are kept)
  nlohmann::json report{
      {"schema", "brdfkit.render/1"}, {"scene", s.name}, {"renderer", ctx->renderer()}};
  if (!a.samples_out.empty()) {
    report["samples"] = write_samples(s, a, text);
    if (a.out.empty() && !a.compare) {
      outputs.commit();
      if (a.json) std::cout << json_text(report);
      return kExitOk;
    }
  }
  const auto tables = render::shading_tables(s);
  const auto shader = render::generate_scene_shader(s, {a.full, {}});
  render::RasterOptions ro;
  ro.frames = a.frames;
  const auto img = render::render_raster(s, tables, shader, ro);
  std::fprintf(text, "%s: %dx%d, %s shader, frame %.2f ms (shadow passes %.2f ms) on %s\n",
               s.name.c_str(), s.camera.width, s.camera.height, a.full ? "full" : "pruned",
               img.frame_ms, img.shadow_ms, ctx->renderer().c_str());
  for (const auto& skip : shader.skipped) std::fprintf(text, "  skipped: %s\n", skip.c_str());
  report["frame_ms"] = img.frame_ms;
  report["shadow_ms"] = img.shadow_ms;
  if (!a.out.empty()) {
    tools::write_exr(a.out, img.color);
    const std::string png =
        a.png.empty() ? std::filesystem::path(a.out).replace_extension(".png").string() : a.png;
    tools::write_tonemapped_png(png, img.color, a.exposure);
    std::fprintf(text, "wrote %s and %s\n", a.out.c_str(), png.c_str());
  }
  bool passed = true;
  if (a.compare || !a.reference.empty())
    passed = compare_with_reference(s, tables, img, a, text, report);
  outputs.commit();
  if (a.json) std::cout << json_text(report);
  return passed ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_render(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render",
                                     "Rasterize a scene (JSON file or built-in name) headless with "
                                     "the generated GLSL: linear EXR + tone-mapped "
                                     "PNG. --reference also renders the CPU ray-cast reference, "
                                     "--compare reports the image error.");
  cmd->add_option("SCENE", a->scene, "scene JSON file or built-in scene name (see --list)");
  cmd->add_flag("--list", a->list, "list the built-in scenes");
  cmd->add_flag("--allow-paths-outside", a->allow_paths_outside,
                "let the scene name files outside its folder and the data directory");
  cmd->add_option("--material", a->material,
                  "material JSON: replaces the material of every object");
  cmd->add_option("-o,--output", a->out, "output EXR (the PNG goes next to it)");
  cmd->add_option("--png", a->png, "tone-mapped PNG (default: the EXR's name with .png)");
  cmd->add_option("--exposure", a->exposure, "PNG exposure in stops")->capture_default_str();
  cmd->add_option("--reference", a->reference, "also render the CPU reference to this EXR");
  cmd->add_flag("--compare", a->compare,
                "check every covered pixel against the C++ shading at the raster's own geometry, "
                "within that pixel's own tolerance (README: \"GLSL and scenes\"); exit 1 when "
                "one is over. Also renders the exact reference and prints the image error "
                "against it");
  cmd->add_flag("--full", a->full,
                "use the full (unpruned) shader instead of the scene's pruned one");
  cmd->add_option("--shadow-res", a->shadow_res, "override the scene's shadow-map resolution")
      ->check(CLI::Range(16, 8192));
  cmd->add_option("--pcf", a->pcf, "override the PCF kernel (odd)")->check(CLI::Range(1, 15));
  cmd->add_option("--width", a->width, "override the image width")->check(CLI::Range(1, 8192));
  cmd->add_option("--height", a->height, "override the image height")->check(CLI::Range(1, 8192));
  cmd->add_option("--frames", a->frames, "frames to time (the median is reported)")
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--samples-out", a->samples_out,
                  "write BRDF samples read back from the image (sphere method: one light, no "
                  "environment) as CSV, "
                  "for the first object's material");
  cmd->add_option("--sweep", a->sweep,
                  "with --samples-out: render this many light positions, from beside the camera "
                  "to behind the object, and write all their samples")
      ->check(CLI::Range(1, 64));
  cmd->add_option("--noise", a->noise,
                  "with --samples-out: sigma of a camera's multiplicative noise on each sample, "
                  "as measure --noise applies it (0.01 = 1%)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "with --noise: the noise's seed")->capture_default_str();
  cmd->add_flag("--quiet", a->quiet,
                "with --sweep: no progress line on stderr (it is shown only where stderr is a "
                "terminal)");
  cmd->add_flag("--json", a->json,
                "write one JSON document (timings, image errors, the pixel check) to stdout; the "
                "text goes to stderr");
  cmd->callback([a, &exit_code] { exit_code = run_render(*a); });
}

}  // namespace brdfkit::cli
