#include <cmath>
#include <iostream>

#include "brdfkit/montecarlo/checks.hpp"
#include "brdfkit/montecarlo/quadrature.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace brdfkit::cli {
namespace {

std::string rgb_text(const Rgb<double>& c) {
  return "(" + core::format_number(c.x, 9) + ", " + core::format_number(c.y, 9) + ", " +
         core::format_number(c.z, 9) + ")";
}

}  // namespace

void register_eval(CLI::App& app, int& exit_code) {
  struct Args {
    std::string file, wi, wo;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "eval",
      "Evaluate f(wi, wo) per channel (cosine excluded) and its terms D, G and F. "
      "Directions are in the local frame (z = normal) and are normalised.");
  cmd->add_option("MATERIAL", a->file, "material JSON file")->required();
  cmd->add_option("--wi", a->wi, "direction toward the light, x,y,z")->required();
  cmd->add_option("--wo", a->wo, "direction toward the viewer, x,y,z")->required();
  cmd->add_flag("--json", a->json, "write one JSON document to stdout");
  cmd->callback([a, &exit_code] {
    auto brdf = load_analytic(a->file);
    const Vec3<double> wi = parse_direction(a->wi, "--wi"), wo = parse_direction(a->wo, "--wo");
    const Material& m = brdf->material();
    Terms<double> t = material_terms(m.params, wi, wo);
    std::vector<Terms<double>> more;  // the further specular lobes' terms
    for (const MaterialParams<double>& l : m.lobes) {
      more.push_back(material_terms(l, wi, wo));
      t.f += more.back().specular;
    }
    if (a->json) {
      nlohmann::json j{{"schema", "brdfkit.eval/1"},
                       {"material", brdf->name()},
                       {"wi", rgb_json(wi)},
                       {"wo", rgb_json(wo)},
                       {"f", rgb_json(t.f)},
                       {"D", t.d},
                       {"G", t.g},
                       {"F", rgb_json(t.fresnel)},
                       {"diffuse", rgb_json(t.diffuse)},
                       {"specular", rgb_json(t.specular)}};
      if (!more.empty()) {  // D, G, F and specular above are the first lobe's
        nlohmann::json lobes = nlohmann::json::array();
        for (const Terms<double>& l : more)
          lobes.push_back({{"D", l.d},
                           {"G", l.g},
                           {"F", rgb_json(l.fresnel)},
                           {"specular", rgb_json(l.specular)}});
        j["more_lobes"] = lobes;
      }
      std::cout << json_text(j);
    } else {
      std::cout << brdf->name() << ": " << describe(m) << "\n"
                << "wi = " << rgb_text(wi) << "  wo = " << rgb_text(wo) << "\n"
                << "f        = " << rgb_text(t.f) << "\n"
                << "diffuse  = " << rgb_text(t.diffuse) << "\n"
                << "specular = " << rgb_text(t.specular) << "\n"
                << "D = " << core::format_number(t.d, 9) << "  G = " << core::format_number(t.g, 9)
                << "  F = " << rgb_text(t.fresnel) << "\n";
      for (std::size_t i = 0; i < more.size(); ++i)
        std::cout << "lobe " << i + 2 << ": specular = " << rgb_text(more[i].specular)
                  << "  D = " << core::format_number(more[i].d, 9)
                  << "  G = " << core::format_number(more[i].g, 9)
                  << "  F = " << rgb_text(more[i].fresnel) << "\n";
    }
    exit_code = kExitOk;
  });
}

void register_albedo(CLI::App& app, int& exit_code) {
  struct Args {
    std::string file;
    double theta = 0, phi = 0, sigma = 1e-4;
    std::uint64_t seed = 1;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "albedo",
      "Directional albedo E(wo) = integral of f(wi, wo) cos(theta_i) dwi per channel, by "
      "importance-sampled Owen-Sobol Monte Carlo with its standard error, and by "
      "deterministic quadrature as a cross-check.");
  cmd->add_option("MATERIAL", a->file, "material JSON file")->required();
  cmd->add_option("--theta-o", a->theta, "viewing angle from the normal, degrees")
      ->required()
      ->check(CLI::Range(0.0, 90.0));
  cmd->add_option("--phi-o", a->phi, "viewing azimuth, degrees (anisotropic materials)")
      ->capture_default_str();
  cmd->add_option("--sigma", a->sigma, "target standard error")
      ->check(CLI::Range(1e-7, 1e-1))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed")->capture_default_str();
  cmd->add_flag("--json", a->json, "write one JSON document to stdout");
  cmd->callback([a, &exit_code] {
    // CLI::Range lets nan through (it compares false with both ends)
    if (!(a->theta >= 0 && a->theta <= 90))
      throw UsageError("--theta-o: expected degrees in [0, 90]");
    if (!(std::abs(a->phi) <= 360)) throw UsageError("--phi-o: expected degrees in [-360, 360]");
    auto brdf = load_analytic(a->file);
    const double d = core::kPi / 180;
    const Vec3<double> wo = spherical_direction(a->theta * d, a->phi * d);
    const montecarlo::RgbEstimate e = montecarlo::adaptive_albedo(*brdf, wo, a->sigma, a->seed);
    const montecarlo::RgbEstimate q = montecarlo::albedo_quadrature(
        *brdf, wo, brdf->material().params.model == Model::lambert ? 1.0 : brdf->width());
    if (a->json) {
      std::cout << json_text(nlohmann::json{{"schema", "brdfkit.albedo/1"},
                                            {"material", brdf->name()},
                                            {"theta_o_deg", a->theta},
                                            {"phi_o_deg", a->phi},
                                            {"albedo", rgb_json(e.value)},
                                            {"std_error", rgb_json(e.std_error)},
                                            {"samples", e.n},
                                            {"quadrature", rgb_json(q.value)},
                                            {"quadrature_error", rgb_json(q.std_error)}});
    } else {
      std::cout << brdf->name() << ": directional albedo at theta_o = " << a->theta << " deg\n";
      const char* ch[] = {"R", "G", "B"};
      for (int c = 0; c < 3; ++c)
        std::cout << "  " << ch[c] << "  " << core::format_number(e.value[c], 8) << " +- "
                  << core::format_number(e.std_error[c], 3) << "   (quadrature "
                  << core::format_number(q.value[c], 8) << " +- "
                  << core::format_number(q.std_error[c], 2) << ")\n";
      std::cout << "  " << e.n << " samples\n";
    }
    exit_code = kExitOk;
  });
}

}  // namespace brdfkit::cli
