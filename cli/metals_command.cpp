// brdfkit metals: the metals of data/nk as F82-tint parameters (measured/metal.hpp), with the
// error of each F82 curve against the CIE-integrated exact conductor Fresnel.
#include <iostream>

#include "brdfkit/brdf/model.hpp"
#include "brdfkit/core/format.hpp"
#include "brdfkit/measured/metal.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace brdfkit::cli {

namespace {

std::string num(double v) {
  return core::format_number(v, 4);
}

/// Why a material JSON would refuse the metal's F82-tint parameters (f0 in [0, 1], the curve in
/// [0, 1]); empty: it takes them.
std::string refusal(const measured::MetalF82& m) {
  for (int ch = 0; ch < 3; ++ch)
    if (!kSchlickF0Param.valid.contains(m.f0[ch]))
      return std::string("f0_") + "rgb"[ch] + " " + core::format_number(m.f0[ch], 4) +
             " is outside [0, 1] (outside the sRGB gamut): a material refuses it as F82-tint "
             "(the conductor below takes it)";
  std::string why;
  return f82_tint_curve_valid(m.f0, m.tint, why) ? "" : why;
}

/// --json: one document of every metal's two descriptions.
void print_metals_json(const std::vector<measured::MetalF82>& metals,
                       const std::vector<measured::MetalConductor>& conductors) {
  nlohmann::json a = nlohmann::json::array();
  for (std::size_t i = 0; i < metals.size(); ++i) {
    const auto& m = metals[i];
    const auto& mc = conductors[i];
    a.push_back(
        {{"name", m.name},
         {"fresnel",
          {{"type", "f82_tint"}, {"f0", rgb_json(m.f0)}, {"f82_tint", rgb_json(m.tint)}}},
         {"max_error", m.max_error},
         {"max_error_cos", m.max_error_cos},
         {"max_error_channel", std::string(1, "rgb"[m.max_error_channel])},
         // why a material would refuse these parameters; null: it takes them
         {"refused", refusal(m).empty() ? nlohmann::json() : nlohmann::json(refusal(m))},
         {"conductor",
          {{"fresnel", {{"type", "conductor"}, {"eta", rgb_json(mc.eta)}, {"k", rgb_json(mc.k)}}},
           {"max_error", mc.max_error},
           {"max_error_cos", mc.max_error_cos},
           {"max_error_channel", std::string(1, "rgb"[mc.max_error_channel])}}}});
  }
  std::cout << json_text({{"schema", "brdfkit.metals/1"},
                          {"method",
                           "linear sRGB of the conductor reflectance under D65 (CIE 1931 "
                           "2-degree), 380-780 nm at 1 nm, white-balanced; f0 at cos 1, "
                           "tint at cos 1/7 over Schlick's; the conductor's eta, k per "
                           "channel by least squares at 65 cosines"},
                          {"metals", a}});
}

/// The two tables and how their numbers were made.
void print_metals_text(const std::vector<measured::MetalF82>& metals,
                       const std::vector<measured::MetalConductor>& conductors) {
  // one row of a table: the metal, its two parameters per channel, and its curve's error
  const auto row = [&](const auto& m, const Rgb<double>& a, const Rgb<double>& b) {
    auto three = [&](const Rgb<double>& v) { return num(v.x) + " " + num(v.y) + " " + num(v.z); };
    return std::vector<std::string>{m.name,
                                    three(a),
                                    three(b),
                                    num(m.max_error),
                                    num(m.max_error_cos),
                                    std::string(1, "rgb"[m.max_error_channel])};
  };
  std::vector<std::vector<std::string>> rows{
      {"metal", "f0 (r g b)", "f82_tint (r g b)", "max |F82 - exact|", "at cos", "channel"}};
  for (const auto& m : metals) rows.push_back(row(m, m.f0, m.tint));
  std::string refused;
  for (const auto& m : metals)
    if (const std::string why = refusal(m); !why.empty()) refused += m.name + ": " + why + "\n";
  std::vector<std::vector<std::string>> crows{
      {"metal", "eta (r g b)", "k (r g b)", "max |conductor - exact|", "at cos", "channel"}};
  for (const auto& m : conductors) crows.push_back(row(m, m.eta, m.k));
  std::cout << "As OpenPBR's F82-tint:\n"
            << render_table(rows) << refused
            << "f0 and the tint: the linear sRGB of the conductor reflectance under D65 (CIE 1931 "
               "2-degree observer,\n380-780 nm at 1 nm, white-balanced so that a mirror is 1), "
               "at cos 1 and at cos 1/7 (the tint\nis that over Schlick's F(1/7)). The error: "
               "the F82 curve against that reflectance at 1025 cosines.\n\n"
            << "As the exact conductor, one eta and k per channel:\n"
            << render_table(crows)
            << "eta and k: in each channel, least squares of the conductor's curve against that "
               "reflectance at 65\ncosines; no conductor reflects more than 1, so where the "
               "reflectance does (gold's red), the curve\nfalls short of it. The error: at 1025 "
               "cosines.\n\n"
            << "In a material: \"fresnel\": {\"type\": \"f82_tint\" or \"conductor\", "
               "\"material\": \"Cu\"} (the element, or the\ntable's name where an element has two: "
               "\"Al_Rakic\"), or the numbers: \"f0\" and \"f82_tint\", \"eta\" and \"k\"\n";
}

}  // namespace

void register_metals(CLI::App& app, int& exit_code) {
  auto json = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "metals",
      "The metals of data/nk (spectral n, k) as OpenPBR F82-tint Fresnel parameters (f0 and the "
      "tint from the CIE-integrated conductor reflectance at normal incidence and at cos = 1/7) "
      "and as the exact conductor with one eta, k per channel (least squares on that "
      "reflectance), each with its largest error against it. A material names one by "
      "\"material\": \"Cu\" in its Fresnel.");
  cmd->add_flag("--json", *json, "write one JSON document to stdout");
  cmd->callback([json, &exit_code] {
    const measured::Colorimetry c = measured::Colorimetry::load(measured::data_dir() / "cie");
    std::vector<measured::MetalF82> metals;
    std::vector<measured::MetalConductor> conductors;
    for (const std::string& file : measured::metal_tables()) {
      metals.push_back(measured::metal_f82(file, c));
      conductors.push_back(measured::metal_conductor(file, c));
    }
    if (metals.empty())
      throw core::InputError((measured::data_dir() / "nk").string(), "", "no .yml n, k tables");
    *json ? print_metals_json(metals, conductors) : print_metals_text(metals, conductors);
    exit_code = 0;
  });
}

}  // namespace brdfkit::cli
