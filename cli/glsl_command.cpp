#include <iostream>

#include "brdfkit/error.hpp"
#include "brdfkit/glsl/codegen.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace brdfkit::cli {

void register_glsl(CLI::App& app, int& exit_code) {
  struct Args {
    std::vector<std::string> files;
    std::string target = "330", interface = "baked", format = "glsl", out;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "glsl", "Export materials as a self-contained GLSL library (one function per used term, named like its "
              "C++ twin, and vec3 bk_<material>(vec3 wi, vec3 wo) plus a world-space wrapper), or as a Disney "
              "BRDF Explorer .brdf file.");
  cmd->add_option("MATERIAL", a->files, "material JSON file(s)")->required();
  cmd->add_option("--target", a->target, "330 | 450 | es300")->check(CLI::IsMember({"330", "450", "es300"}))->capture_default_str();
  cmd->add_option("--interface", a->interface, "baked (constants folded in) | uniforms (std140 block per material)")
      ->check(CLI::IsMember({"baked", "uniforms"}))
      ->capture_default_str();
  cmd->add_option("--format", a->format, "glsl | brdf (Disney BRDF Explorer; one material)")
      ->check(CLI::IsMember({"glsl", "brdf"}))
      ->capture_default_str();
  cmd->add_option("-o,--output", a->out, "output file (default: stdout)");
  cmd->callback([a, &exit_code] {
    std::vector<Material> mats;
    for (const auto& f : a->files) mats.push_back(load_analytic(f)->material());
    std::string text;
    if (a->format == "brdf") {
      if (mats.size() != 1) throw UsageError("--format brdf takes exactly one material");
      text = glsl::generate_brdf_explorer(mats[0]);
    } else {
      glsl::Options o;
      o.target = glsl::target_from_string(a->target);
      o.interface = glsl::interface_from_string(a->interface);
      try {
        text = glsl::generate_library(mats, o);
      } catch (const std::invalid_argument& e) {
        throw UsageError(e.what());
      }
    }
    if (a->out.empty())
      std::cout << text;
    else
      write_file_atomically(a->out, text);
    exit_code = kExitOk;
  });
}

}  // namespace brdfkit::cli
