#include "brdfkit/fit/block.hpp"

#include "brdfkit/fit/sha256.hpp"

namespace brdfkit::fit {

std::size_t out_of_gamut_samples(const measured::Table& data) {
  std::size_t n = 0;
  for (const auto& s : data.samples) n += s.out_of_gamut;
  return n;
}

nlohmann::json fit_block(const FitResult& r, const Material& templ, const FitOptions& o,
                         const measured::Table& data, const std::filesystem::path& file) {
  nlohmann::json fj;
  fj["data"] = file.filename().string();
  fj["data_sha256"] = sha256_file(file);
  fj["format"] = data.format;
  fj["quantity"] = measured::to_string(data.quantity);
  fj["colour"] = data.colour;
  fj["loss"] = to_string(o.loss);
  fj["robust"] = to_string(o.robust);
  fj["cutoff_deg"] = o.cutoff_deg;
  fj["metrics"] = r.metrics.to_json();
  fj["quality"] = r.quality;
  fj["quality_metric"] = {{"name", FitResult::kQualityMetric},
                          {"value", r.metrics.log_ratio_rms},
                          {"floor", r.metrics.log_ratio_floor},
                          {"good_below", FitResult::kGoodBelow},
                          {"fair_below", FitResult::kFairBelow}};
  if (templ.params.model == Model::cook_torrance) {
    fj["lambert_baseline"] = r.lambert.to_json();
    fj["gain_over_lambert"] = r.gain_over_lambert;
  }
  if (const std::size_t gamut = out_of_gamut_samples(data)) fj["out_of_gamut_samples"] = gamut;
  fj["sigma"] = r.sigma;
  fj["at_bound"] = nlohmann::json::array();
  for (const auto& b : r.at_bound) fj["at_bound"].push_back(b.to_json());
  fj["iterations"] = r.iterations;
  fj["termination"] = r.termination;
  fj["seconds"] = r.seconds;
  fj["threads"] = o.threads;
  for (const auto& s : r.starts) {
    nlohmann::json sj{{"alpha0", s.alpha0}, {"cost", s.cost}, {"iterations", s.iterations}};
    Material m;
    m.params = unpack(templ.params, s.params);
    sj["material"] = material_to_json(m);
    fj["starts"].push_back(sj);
  }
  return fj;
}

}  // namespace brdfkit::fit
