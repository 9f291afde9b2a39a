#include "brdfkit/fit/block.hpp"

#include <algorithm>
#include <cmath>

#include "brdfkit/fit/sha256.hpp"

namespace brdfkit::fit {

std::size_t out_of_gamut_samples(const measured::Table& data) {
  std::size_t n = 0;
  for (const auto& s : data.samples) n += s.out_of_gamut;
  return n;
}

std::vector<Basin> basins(const FitResult& r, const Structure& structure) {
  const std::vector<bool> free = free_parameters(structure);
  std::vector<std::size_t> order(r.starts.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return r.starts[a].cost < r.starts[b].cost;
  });
  auto same = [&](const StartResult& a, const StartResult& b) {
    if (std::abs(a.cost - b.cost) > 1e-6 * std::max(a.cost, b.cost)) return false;
    for (std::size_t k = 0; k < free.size(); ++k)
      if (free[k] &&
          std::abs(a.params[k] - b.params[k]) >
              1e-3 * std::max(1.0, std::max(std::abs(a.params[k]), std::abs(b.params[k]))))
        return false;
    return true;
  };
  std::vector<Basin> out;
  for (std::size_t i : order) {
    Basin* home = nullptr;
    for (Basin& b : out)
      if (same(r.starts[b.starts.front()], r.starts[i])) home = &b;
    if (home) {
      home->starts.push_back(i);
      continue;
    }
    const double best = r.starts[order.front()].cost;
    out.push_back({r.starts[i].cost, best > 0 ? r.starts[i].cost / best : 1.0, {i}});
  }
  return out;
}

nlohmann::json fit_block(const FitResult& r, const Material& templ, const FitOptions& o,
                         const measured::Table& data, const std::filesystem::path& file,
                         std::size_t out_of_gamut) {
  return fit_block(r, templ, o, data, file, out_of_gamut, sha256_file(file));
}

nlohmann::json fit_block(const FitResult& r, const Material& templ, const FitOptions& o,
                         const measured::Table& data, const std::filesystem::path& file,
                         std::size_t out_of_gamut, const std::string& file_sha256) {
  nlohmann::json fj;
  fj["data"] = file.filename().string();
  fj["data_sha256"] = file_sha256;
  fj["format"] = data.format;
  fj["quantity"] = measured::to_string(data.quantity);
  fj["colour"] = data.colour;
  fj["loss"] = to_string(o.loss);
  fj["robust"] = to_string(o.robust);
  fj["cutoff_deg"] = o.cutoff_deg;
  fj["metrics"] = r.metrics.to_json();
  fj["quality"] = r.quality;
  if (!r.underdetermined.empty()) fj["underdetermined"] = r.underdetermined;
  fj["free_parameters"] = r.free_parameters;
  fj["unknowns_per_channel"] = r.unknowns_per_channel;
  fj["quality_metric"] = {{"name", FitResult::kQualityMetric},
                          {"value", r.metrics.log_ratio_rms},
                          {"floor", r.metrics.log_ratio_floor},
                          {"good_below", FitResult::kGoodBelow},
                          {"fair_below", FitResult::kFairBelow}};
  if (templ.params.model == Model::cook_torrance) {
    fj["lambert_baseline"] = r.lambert.to_json();
    fj["gain_over_lambert"] = r.gain_over_lambert;
  }
  if (out_of_gamut) fj["out_of_gamut_samples"] = out_of_gamut;
  fj["sigma"] = r.sigma;
  fj["at_bound"] = nlohmann::json::array();
  for (const auto& b : r.at_bound) fj["at_bound"].push_back(b.to_json());
  // how far each sigma holds (fit.hpp, SigmaDrift): null where J^T J is singular at an end
  fj["sigma_drift"] = nlohmann::json::object();
  for (const auto& d : r.sigma_drift)
    fj["sigma_drift"][d.parameter] =
        std::isfinite(d.factor) ? nlohmann::json(d.factor) : nlohmann::json(nullptr);
  fj["iterations"] = r.iterations;
  fj["termination"] = r.termination;
  fj["seconds"] = r.seconds;
  fj["threads"] = o.threads;
  for (const auto& s : r.starts) {
    nlohmann::json sj{{"alpha0", s.alpha0}, {"cost", s.cost}, {"iterations", s.iterations}};
    if (s.alpha0_lobes.size() > 1) sj["alpha0_lobes"] = s.alpha0_lobes;
    Material m = unpack_material(templ, s.params);
    m.name.clear();
    m.description.clear();
    m.fit = nullptr;
    sj["material"] = material_to_json(m);
    fj["starts"].push_back(sj);
  }
  fj["basins"] = nlohmann::json::array();
  for (const Basin& b : basins(r, lobes_of(templ))) {
    Material m = unpack_material(templ, r.starts[b.starts.front()].params);
    m.name.clear();
    m.description.clear();
    m.fit = nullptr;
    fj["basins"].push_back({{"cost", b.cost},
                            {"cost_ratio", b.cost_ratio},
                            {"starts", b.starts},
                            {"material", material_to_json(m)}});
  }
  return fj;
}

}  // namespace brdfkit::fit
