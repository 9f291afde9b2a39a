#include <iostream>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/measured/nbrdf.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace brdfkit::cli {

void register_measure(CLI::App& app, int& exit_code) {
  struct Args {
    std::string file, grid = "merl", out;
    double noise = 0, missing = 0, max_theta = 90;
    std::uint64_t seed = 1;
  };
  auto a = std::make_shared<Args>();
  CLI::App* cmd = app.add_subcommand(
      "measure",
      "Virtual gonioreflectometer: tabulate a material on a measurement grid, with "
      "multiplicative (log-normal) noise, missing samples and a grazing cut-off.");
  cmd->add_option("MATERIAL", a->file, "material JSON file, or a Neural-BRDF network (.h5)")
      ->required();
  cmd->add_option("--grid", a->grid, "merl | astm-like | random:N")->capture_default_str();
  cmd->add_option("--noise", a->noise, "sigma of the multiplicative noise (0.01 = 1%)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--missing", a->missing, "fraction of samples dropped at random")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  cmd->add_option("--max-theta", a->max_theta,
                  "drop samples with theta_i or theta_o above this (deg)")
      ->check(CLI::Range(0.0, 90.0))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed")->capture_default_str();
  cmd->add_option("-o,--output", a->out, "output: .binary (merl grid), .astm or .csv")->required();
  cmd->callback([a, &exit_code] {
    std::unique_ptr<Brdf> brdf;
    std::string desc;
    if (measured::is_nbrdf_file(a->file)) {
      brdf = std::make_unique<measured::NeuralBrdf>(measured::read_nbrdf(a->file));
      desc = brdf->name() + ": Neural-BRDF network (Sztrajman et al. 2021)";
    } else {
      auto analytic = load_analytic(a->file);
      desc = analytic->name() + ": " + describe(analytic->material());
      brdf = std::move(analytic);
    }
    measured::GonioOptions o;
    try {
      o = measured::parse_grid(a->grid);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());
    }
    o.noise = a->noise;
    o.missing = a->missing;
    o.max_theta_deg = a->max_theta;
    o.seed = a->seed;
    const std::string ext = std::filesystem::path(a->out).extension().string();
    if (o.grid == measured::Grid::merl) {
      if (ext != ".binary")
        throw UsageError("-o: the merl grid is written as MERL .binary, found \"" + ext + "\"");
      const measured::Merl m = measured::measure_merl(*brdf, o);
      m.write(a->out);
      std::cerr << "wrote " << a->out << ": " << m.valid_count() << " valid bins of "
                << measured::kMerlSize << "\n";
    } else {
      const measured::Table t = measured::measure(*brdf, o, desc);
      if (ext == ".astm")
        measured::write_astm(t, a->out);
      else if (ext == ".csv")
        measured::write_csv(t, a->out);
      else
        throw UsageError("-o: expected .astm or .csv for this grid, found \"" + ext + "\"");
      std::cerr << "wrote " << a->out << ": " << t.valid_count() << " valid samples of "
                << t.samples.size() << "\n";
    }
    exit_code = kExitOk;
  });
}

}  // namespace brdfkit::cli
