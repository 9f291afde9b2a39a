// brdfkit metals: the metals of data/nk as F82-tint parameters (measured/metal.hpp), with the
// error of each F82 curve against the CIE-integrated exact conductor Fresnel.
#include <iostream>

#include "brdfkit/brdf/model.hpp"
#include "brdfkit/core/format.hpp"
#include "brdfkit/measured/metal.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace brdfkit::cli {

void register_metals(CLI::App& app, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "metals",
      "The metals of data/nk (spectral n, k) as OpenPBR F82-tint Fresnel parameters: f0 and the "
      "tint from the CIE-integrated conductor reflectance at normal incidence and at cos = 1/7, "
      "with the F82 curve's largest error against the CIE-integrated exact Fresnel.");
  cmd->add_flag("--json", *json, "write one JSON document to stdout");
  cmd->callback([json, &exit_code] {
    const measured::Colorimetry c = measured::Colorimetry::load(measured::data_dir() / "cie");
    std::vector<measured::MetalF82> metals;
    for (const std::string& file : measured::metal_tables())
      metals.push_back(measured::metal_f82(file, c));
    if (metals.empty())
      throw core::InputError((measured::data_dir() / "nk").string(), "", "no .yml n, k tables");
    const auto num = [](double v) { return core::format_number(v, 4); };
    // what a material JSON would say of the parameters (f0 in [0, 1], the curve in [0, 1])
    const auto usable = [](const measured::MetalF82& m) -> std::string {
      for (int ch = 0; ch < 3; ++ch)
        if (!kSchlickF0Param.valid.contains(m.f0[ch]))
          return std::string("f0_") + "rgb"[ch] + " " + core::format_number(m.f0[ch], 4) +
                 " is outside [0, 1] (outside the sRGB gamut): a material refuses it";
      std::string why;
      return f82_tint_curve_valid(m.f0, m.tint, why) ? "" : why;
    };
    if (*json) {
      nlohmann::json a = nlohmann::json::array();
      for (const auto& m : metals)
        a.push_back(
            {{"name", m.name},
             {"fresnel",
              {{"type", "f82_tint"}, {"f0", rgb_json(m.f0)}, {"f82_tint", rgb_json(m.tint)}}},
             {"max_error", m.max_error},
             {"max_error_cos", m.max_error_cos},
             {"max_error_channel", std::string(1, "rgb"[m.max_error_channel])},
             // why a material would refuse these parameters; null: it takes them
             {"refused", usable(m).empty() ? nlohmann::json() : nlohmann::json(usable(m))}});
      std::cout << json_text({{"schema", "brdfkit.metals/1"},
                              {"method",
                               "linear sRGB of the conductor reflectance under D65 (CIE 1931 "
                               "2-degree), 380-780 nm at 1 nm, white-balanced; f0 at cos 1, "
                               "tint at cos 1/7 over Schlick's"},
                              {"metals", a}});
      exit_code = 0;
      return;
    }
    std::vector<std::vector<std::string>> rows{
        {"metal", "f0 (r g b)", "f82_tint (r g b)", "max |F82 - exact|", "at cos", "channel"}};
    for (const auto& m : metals)
      rows.push_back({m.name, num(m.f0.x) + " " + num(m.f0.y) + " " + num(m.f0.z),
                      num(m.tint.x) + " " + num(m.tint.y) + " " + num(m.tint.z), num(m.max_error),
                      num(m.max_error_cos), std::string(1, "rgb"[m.max_error_channel])});
    std::string refused;
    for (const auto& m : metals)
      if (const std::string why = usable(m); !why.empty()) refused += m.name + ": " + why + "\n";
    std::cout
        << render_table(rows) << refused
        << "f0 and the tint: the linear sRGB of the conductor reflectance under D65 (CIE 1931 "
           "2-degree observer,\n380-780 nm at 1 nm, white-balanced so that a mirror is 1), "
           "at cos 1 and at cos 1/7 (the tint\nis that over Schlick's F(1/7)). The error: "
           "the F82 curve against that reflectance at 1025 cosines.\nIn a material: "
           "\"fresnel\": {\"type\": \"f82_tint\", \"f0\": [r, g, b], \"f82_tint\": [r, g, b]}\n";
    exit_code = 0;
  });
}

}  // namespace brdfkit::cli
