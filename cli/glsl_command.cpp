#include <iostream>
#include <map>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/core/progress.hpp"
#include "brdfkit/glsl/codegen.hpp"
#include "brdfkit/render/analysis.hpp"
#include "brdfkit/render/render.hpp"
#include "brdfkit/render/scene_shader.hpp"
#include "commands.hpp"
#include "output.hpp"
#include "scene_common.hpp"

namespace brdfkit::cli {

namespace {

struct GlslArgs {
  std::vector<std::string> files;
  std::string target = "330", interface = "baked", format = "glsl", out, scene, vertex;
  double max_error = 0;
  bool full = false;
  bool allow_paths_outside = false;
  bool quiet = false;
};

/// --max-error: the scene's materials with every cheaper term whose error over the scene's own
/// (wi, wo) pairs, from its G-buffer rendered with the shader as written, stays within it; each
/// step reported on stderr.
std::map<std::string, Material> pruned_materials(const render::Scene& s, const GlslArgs& a) {
  auto ctx = make_gl_context();
  const auto tables = render::shading_tables(s);
  const auto gbuffer = render::render_raster(s, tables, render::generate_scene_shader(s));
  core::ProgressLine progress("glsl --max-error", tables.materials.size(), !a.quiet);
  const auto pr = render::prune(s, tables, gbuffer, a.max_error,
                                [&](const std::string& key) { progress.step(key); });
  progress.clear();
  std::cerr << "pruning within max error " << a.max_error << " (max |change| / peak radiance over "
            << pr.points << " shading points of the G-buffer):\n";
  for (const auto& st : pr.steps) {
    // the scene's key and the material's own name ("m0 (gold)")
    const auto it = s.materials.find(st.material);
    const std::string label =
        it != s.materials.end() && !it->second.name.empty() && it->second.name != st.material
            ? st.material + " (" + it->second.name + ")"
            : st.material;
    std::cerr << "  " << (st.accepted ? "applied " : "kept    ") << label << ": " << st.change
              << "  error " << core::format_number(st.error, 3) << " (rms "
              << core::format_number(st.rms, 3) << ")" << (st.accepted ? "" : " > max error")
              << "\n";
  }
  return pr.materials;
}

/// `brdfkit glsl --scene`: the scene's shaders.
int run_glsl_scene(const GlslArgs& a) {
  if (!a.files.empty()) throw UsageError("glsl: give MATERIAL files or --scene, not both");
  if (a.target != "330" || a.interface != "baked" || a.format != "glsl")
    throw UsageError(
        "glsl --scene: the scene shader is GLSL 330 core with baked materials; --target, "
        "--interface and "
        "--format do not apply");
  if (a.full && a.max_error > 0)
    throw UsageError("glsl --scene: --max-error prunes; it does not apply to --full");
  render::Scene s = load_scene_arg(a.scene, a.allow_paths_outside);
  render::SceneShaderOptions so;
  so.full = a.full;
  if (a.max_error > 0 && !a.full) so.overrides = pruned_materials(s, a);
  const auto sh = render::generate_scene_shader(s, so);
  for (const auto& skip : sh.skipped) std::cerr << "  skipped: " << skip << "\n";
  core::OutputTransaction
      outputs;  // both shaders or neither, and an existing one is kept on failure
  if (!a.vertex.empty()) core::write_file_atomically(a.vertex, sh.vertex);
  if (!a.out.empty()) core::write_file_atomically(a.out, sh.fragment);
  outputs.commit();
  if (a.out.empty()) std::cout << sh.fragment;
  return kExitOk;
}

/// `brdfkit glsl`: its exit code.
int run_glsl(const GlslArgs& a) {
  if (!a.scene.empty()) return run_glsl_scene(a);
  if (a.files.empty()) throw UsageError("glsl: give MATERIAL file(s), or --scene");
  if (!a.vertex.empty() || a.max_error > 0 || a.full || a.allow_paths_outside)
    throw UsageError("glsl: --vertex, --max-error, --full and --allow-paths-outside need --scene");
  std::vector<Material> mats;
  for (const auto& f : a.files) mats.push_back(load_analytic(f)->material());
  std::string text;
  if (a.format == "brdf") {
    if (mats.size() != 1) throw UsageError("--format brdf takes exactly one material");
    text = glsl::generate_brdf_explorer(mats[0]);
  } else {
    glsl::Options o;
    o.target = glsl::target_from_string(a.target);
    o.interface = glsl::interface_from_string(a.interface);
    try {
      text = glsl::generate_library(mats, o);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
  }
  if (a.out.empty())
    std::cout << text;
  else
    core::write_file_atomically(a.out, text);
  return kExitOk;
}

}  // namespace

void register_glsl(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<GlslArgs>();
  CLI::App* cmd = app.add_subcommand("glsl",
                                     "Export materials as a self-contained GLSL library (one "
                                     "function per used term, named like its "
                                     "C++ twin, and vec3 bk_<material>(vec3 wi, vec3 wo) plus a "
                                     "world-space wrapper), or as a Disney "
                                     "BRDF Explorer .brdf file.");
  cmd->add_option("MATERIAL", a->files, "material JSON file(s)");
  cmd->add_option("--scene", a->scene,
                  "generate the scene's fragment shader instead (scene JSON or built-in name): "
                  "only the lights, shadows, "
                  "environment and materials it uses");
  cmd->add_option("--max-error", a->max_error,
                  "with --scene: allow cheaper terms (Schlick, rational Smith, dropped terms) "
                  "where the error over the "
                  "scene's own (wi, wo) pairs, from its rendered G-buffer, stays within this "
                  "fraction of the peak radiance")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--allow-paths-outside", a->allow_paths_outside,
                "with --scene: let the scene name files outside its folder and the data directory");
  cmd->add_flag("--full", a->full,
                "with --scene: the full shader (every light slot, shadows, environment)");
  cmd->add_option("--vertex", a->vertex, "with --scene: also write the vertex shader here");
  cmd->add_flag("--quiet", a->quiet,
                "with --max-error: no progress line on stderr (it is shown only where stderr is "
                "a terminal)");
  cmd->add_option("--target", a->target, "330 | 450 | es300")
      ->check(CLI::IsMember({"330", "450", "es300"}))
      ->capture_default_str();
  cmd->add_option("--interface", a->interface,
                  "baked (constants folded in) | uniforms (std140 block per material)")
      ->check(CLI::IsMember({"baked", "uniforms"}))
      ->capture_default_str();
  cmd->add_option("--format", a->format, "glsl | brdf (Disney BRDF Explorer; one material)")
      ->check(CLI::IsMember({"glsl", "brdf"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", a->out, "output file (default: stdout)");
  cmd->callback([a, &exit_code] { exit_code = run_glsl(*a); });
}

}  // namespace brdfkit::cli
