#include <cmath>
#include <iostream>

#include "brdfkit/core/error.hpp"
#include "brdfkit/core/progress.hpp"
#include "brdfkit/measured/checks.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/nbrdf.hpp"
#include "brdfkit/montecarlo/checks.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace brdfkit::cli {

std::unique_ptr<AnalyticBrdf> load_analytic(const std::filesystem::path& file,
                                            SpecularSampling sampling) {
  Material m = load_material(file);
  try {
    return std::make_unique<AnalyticBrdf>(std::move(m), sampling);
  } catch (const std::invalid_argument& e) {
    throw core::InputError(file.string(), "", e.what());
  }
}

namespace {

struct CheckArgs {
  std::vector<std::string> files;
  bool json = false;
  std::size_t samples = 1 << 17;
  std::uint64_t seed = 1;
  double sigma = 1e-4;
  std::size_t energy_budget = std::size_t{1} << 20;
  std::string sampling = "auto";
  std::vector<std::string> skip;
  bool quiet = false;
};

SpecularSampling sampling_from(const std::string& s) {
  if (s == "auto") return SpecularSampling::automatic;
  if (s == "d") return SpecularSampling::d;
  return SpecularSampling::visible;
}

// The criterion as the check states it; from its bound and threshold where it states none.
std::string criterion_text(const montecarlo::CheckResult& c) {
  if (!c.criterion.empty()) return c.criterion;
  const std::string t = core::format_number(c.threshold, 6);
  switch (c.bound) {
    case montecarlo::CheckResult::Bound::near_one:
      return "|x - 1| <= " + t;
    case montecarlo::CheckResult::Bound::at_least:
      return ">= " + t;
    default:
      return "<= " + t;
  }
}

nlohmann::json report_json(const montecarlo::CheckReport& r, const std::string& file,
                           const std::string& model, const CheckArgs& a) {
  nlohmann::json j;
  j["schema"] = "brdfkit.check/1";
  j["file"] = file;
  j["material"] = r.brdf;
  j["model"] = model;
  j["seed"] = a.seed;
  j["samples"] = a.samples;
  j["albedo_sigma_target"] = a.sigma;
  j["energy_budget"] = a.energy_budget;
  j["passed"] = r.ok();
  j["seconds"] = r.seconds;
  for (const auto& c : r.checks) {
    nlohmann::json cj;
    cj["name"] = c.name;
    cj["state"] = c.state();
    cj["passed"] = c.passed;
    cj["inconclusive"] = c.inconclusive;
    cj["expected_pass"] = c.expected_pass;
    cj["as_expected"] = c.ok();
    cj["skipped"] = c.skipped;
    cj["value"] = c.value;
    cj["std_error"] = c.std_error;
    cj["threshold"] = c.threshold;
    cj["criterion"] = criterion_text(c);
    const double margin = c.margin_sigma();
    cj["margin_sigma"] = std::isnan(margin) ? nlohmann::json() : nlohmann::json(margin);
    cj["rule"] = c.rule;
    cj["detail"] = c.detail;
    cj["samples"] = c.samples;
    cj["seconds"] = c.seconds;
    j["checks"].push_back(cj);
  }
  for (const auto& p : r.energy_curve) {
    j["energy_curve"].push_back({{"theta_deg", p.theta_deg},
                                 {"energy", rgb_json(p.energy.value)},
                                 {"std_error", rgb_json(p.energy.std_error)},
                                 {"samples", p.energy.n}});
  }
  return j;
}

std::string report_table(const montecarlo::CheckReport& r, const std::string& model) {
  // each row: the value with its sigma (an exact check has none), the criterion written out, and
  // how far inside it the value is, in sigma (negative: outside)
  std::vector<std::vector<std::string>> rows{
      {"check", "result", "value +- sigma", "criterion", "margin"}};
  for (const auto& c : r.checks) {
    std::string result = c.state();
    // only isotropy is expected to fail, on a BRDF that declares itself anisotropic: its
    // failure is the expected answer, not a FAIL to read past
    if (!c.skipped && !c.inconclusive && !c.expected_pass)
      result = c.ok() ? "anisotropic (" + c.name + " not expected)"
                      : result + " (UNEXPECTED: the BRDF declares itself anisotropic)";
    if (c.skipped) {
      rows.push_back({c.name, result, "-", "-", "-"});
      continue;
    }
    const double m = c.margin_sigma();
    rows.push_back({c.name, result,
                    core::format_number(c.value, 8) +
                        (c.std_error > 0 ? " +- " + core::format_number(c.std_error, 3) : ""),
                    criterion_text(c), std::isnan(m) ? "-" : core::format_number(m, 3) + " sigma"});
  }
  std::string out = r.brdf + ": " + model + "\n" + render_table(rows);
  for (const auto& c : r.checks) {
    // a measured table's finite_nonnegative passes beside negative energies when colours fall
    // outside the sRGB gamut: its detail says so (counts after the "N samples" head), in the
    // table as well as in --json
    const bool caveat = c.passed && c.name == "finite_nonnegative" &&
                        c.detail.find("outside the") != std::string::npos;
    if (!c.skipped && (!c.passed || c.inconclusive || caveat))
      out += "  " + c.name + ": " + c.rule + "\n    " + c.detail + "\n";
  }
  // a skipped check proved nothing: it is counted apart, never as "as expected"
  int ok = 0, bad = 0, skipped = 0;
  for (const auto& c : r.checks) (c.skipped ? skipped : c.ok() ? ok : bad) += 1;
  out += (r.ok() ? "all checks as expected" : "CHECKS FAILED") + std::string(": ") +
         std::to_string(ok) + " as expected, " + std::to_string(bad) + " not, " +
         std::to_string(skipped) + " skipped (" + core::format_number(r.seconds, 3) + " s)\n";
  return out;
}

/// A measured table's energy by incidence, as a text table.
std::string energy_rows_table(const std::vector<measured::IncidenceEnergy>& rows) {
  std::vector<std::vector<std::string>> er{{"theta_i", "phi_i", "energy R", "G", "B", "sigma R",
                                            "G", "B", "lower bound R", "G", "B", "samples",
                                            "coverage", ""}};
  for (const auto& e : rows)
    er.push_back({core::format_number(e.theta_deg, 4), core::format_number(e.phi_deg, 4),
                  core::format_number(e.energy.x, 4), core::format_number(e.energy.y, 4),
                  core::format_number(e.energy.z, 4), core::format_number(e.sigma.x, 2),
                  core::format_number(e.sigma.y, 2), core::format_number(e.sigma.z, 2),
                  core::format_number(e.lower.x, 4), core::format_number(e.lower.y, 4),
                  core::format_number(e.lower.z, 4), std::to_string(e.samples),
                  core::format_number(e.coverage, 3), e.above_one ? "ABOVE 1" : ""});
  return "energy by measured incidence (sum of f cos x solid angle over the measured "
         "directions):\n" +
         render_table(er);
}

/// The checks of one file, printed (or appended to `many` with --json); whether it is as
/// expected. `per_file`: the progress steps a file counts for.
bool check_file(const std::string& file, const CheckArgs& a, core::ProgressLine& progress,
                std::size_t per_file, nlohmann::json& many) {
  const std::string stem = std::filesystem::path(file).filename().string();
  const char* const gap = a.files.size() > 1 ? "\n" : "";
  if (measured::is_measured_file(file)) {
    progress.step(stem + ": the measured-data checks");
    measured::TableCheckOptions to;
    to.mc.seed = a.seed;
    to.mc.samples = a.samples;
    to.mc.albedo_sigma = a.sigma;
    to.mc.energy_budget = a.energy_budget;
    std::vector<measured::IncidenceEnergy> rows;
    montecarlo::CheckReport r;
    std::string model;
    if (std::filesystem::path(file).extension() == ".binary") {
      const measured::MerlBrdf m(measured::Merl::read(file),
                                 std::filesystem::path(file).stem().string());
      r = measured::check_merl(m, to);
      model = "MERL table (" + std::to_string(m.merl().valid_count()) +
              " valid bins), interpolated lookup";
    } else {
      const measured::Table t = measured::read_table(file);
      r = measured::check_table(t, to, &rows);
      model = t.format + " table, " + std::to_string(t.samples.size()) + " samples (" +
              std::to_string(t.valid_count()) + " valid), " + measured::to_string(t.quantity) +
              ", " + t.colour;
    }
    progress.advance(per_file - 1);
    progress.clear();
    if (a.json) {
      nlohmann::json j = report_json(r, file, model, a);
      for (const auto& e : rows)
        j["energy_by_incidence"].push_back({{"theta_i_deg", e.theta_deg},
                                            {"phi_i_deg", e.phi_deg},
                                            {"energy", rgb_json(e.energy)},
                                            {"sigma", rgb_json(e.sigma)},
                                            {"lower_bound", rgb_json(e.lower)},
                                            {"samples", e.samples},
                                            {"coverage", e.coverage},
                                            {"above_one", e.above_one}});
      many.push_back(j);
    } else {
      std::cout << report_table(r, model) << (rows.empty() ? "" : energy_rows_table(rows)) << gap
                << std::flush;
    }
    return r.ok();
  }
  // a Neural-BRDF network or an analytic material: the BRDF check suite
  std::unique_ptr<Brdf> brdf;
  std::string model;
  if (measured::is_nbrdf_file(file)) {
    brdf = std::make_unique<measured::NeuralBrdf>(measured::read_nbrdf(file));
    model = "Neural-BRDF network (6-21-21-3 MLP, Sztrajman et al. 2021), cosine sampling";
  } else {
    auto analytic = load_analytic(file, sampling_from(a.sampling));
    model = describe(analytic->material());
    if (analytic->material().params.model == Model::cook_torrance)
      model += ", " + to_string(analytic->sampling()) + " sampling";
    brdf = std::move(analytic);
  }
  montecarlo::CheckOptions o;
  o.seed = a.seed;
  o.samples = a.samples;
  o.albedo_sigma = a.sigma;
  o.energy_budget = a.energy_budget;
  o.skip = a.skip;
  std::size_t announced = 0;
  o.on_check = [&](const std::string& check) {
    progress.step(stem + ": " + check);
    ++announced;
  };
  const montecarlo::CheckReport r = montecarlo::run_checks(*brdf, o);
  progress.advance(per_file - announced);  // the skipped ones
  progress.clear();
  if (a.json)
    many.push_back(report_json(r, file, model, a));
  else
    std::cout << report_table(r, model) << gap << std::flush;
  return r.ok();
}

/// `brdfkit check`: its exit code.
int run_check(const CheckArgs& a) {
  nlohmann::json many = nlohmann::json::array();
  bool all_ok = true;
  // one line for the whole run: each file's checks (a measured table counts as one step)
  const std::size_t per_file = montecarlo::check_names().size() - 1;  // chi2 + weights: one
  core::ProgressLine progress("check", a.files.size() * per_file, !a.quiet);
  for (const auto& file : a.files) all_ok = check_file(file, a, progress, per_file, many) && all_ok;
  if (a.json) {
    if (many.size() == 1)
      std::cout << json_text(many[0]);
    else
      std::cout << json_text(nlohmann::json{
          {"schema", "brdfkit.check-many/1"}, {"passed", all_ok}, {"reports", many}});
  }
  return all_ok ? kExitOk : kExitCheckFailed;
}

}  // namespace

void register_check(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<CheckArgs>();
  CLI::App* cmd = app.add_subcommand(
      "check",
      "Run the property-check suite (reciprocity, energy, isotropy, D normalisation, white "
      "furnace, chi-square, sample weights, finiteness). Exit 0 if every check is as "
      "expected, 1 if any fails, 2 for bad input.");
  cmd->add_option("FILE", a->files, "material JSON or measured data (.binary, .astm, .csv, .dat)")
      ->required();
  cmd->add_flag("--json", a->json, "write one JSON document to stdout");
  cmd->add_option("--samples", a->samples,
                  "chi-square samples per direction and pairs for reciprocity/isotropy")
      ->check(CLI::Range(std::size_t{1000}, std::size_t{1} << 26))
      ->capture_default_str();
  cmd->add_option("--seed", a->seed, "seed of every random choice")->capture_default_str();
  cmd->add_option("--sigma", a->sigma,
                  "energy resolution: each angle's estimate is sampled until its interval is "
                  "decided, or its sigma reaches 3 sigma / (k + t_0.99), so that an energy 3 sigma "
                  "from 1 is decided right with probability 0.99")
      ->check(CLI::Range(1e-7, 1e-1))
      ->capture_default_str();
  cmd->add_option(
         "--energy-budget", a->energy_budget,
         "samples per replicate (16 replicates) the energy check may spend on one incidence "
         "angle; an interval that still straddles 1 by then makes the check inconclusive")
      ->check(CLI::Range(std::size_t{256}, std::size_t{1} << 26))
      ->capture_default_str();
  cmd->add_option("--sampling", a->sampling, "specular sampling: auto | d | visible")
      ->check(CLI::IsMember({"auto", "d", "visible"}))
      ->capture_default_str();
  cmd->add_option("--skip", a->skip, "skip a check by name (repeatable)")
      ->check(CLI::IsMember(montecarlo::check_names()));
  cmd->add_flag("--quiet", a->quiet,
                "no progress line on stderr (it is shown only where stderr is a terminal)");
  cmd->callback([a, &exit_code] { exit_code = run_check(*a); });
}

}  // namespace brdfkit::cli
