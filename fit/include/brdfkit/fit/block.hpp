// The "fit" block that a fitted material carries (README.md, "The fit block"): where the data
// came from, the options, every metric, the sigmas, the parameters at a bound and the starts.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "brdfkit/fit/fit.hpp"

namespace brdfkit::fit {

/// A distinct optimum the starts found: its cost (on the first-pass samples), its ratio to the
/// best start's, and the starts (indices into FitResult::starts, best first) that ended in it.
/// Two starts share a basin when their costs agree to 1e-6 relative and every free parameter
/// to 1e-3 (relative, or absolute below 1).
struct Basin {
  double cost = 0, cost_ratio = 1;
  std::vector<std::size_t> starts;
};
std::vector<Basin> basins(const FitResult& r, const Structure& structure);

/// The block of fit result r of `templ` to `data`, read from `file` (named and hashed), with
/// the count of the file's samples outside the sRGB gamut (out_of_gamut_samples() of the whole
/// table, which `data` may be a selection of). The caller adds what it checked beyond the fit
/// (the CLI's "energy_check").
nlohmann::json fit_block(const FitResult& r, const Material& templ, const FitOptions& o,
                         const measured::Table& data, const std::filesystem::path& file,
                         std::size_t out_of_gamut);
/// The same with the file's SHA-256 (sha256_file(file)) already known: the CLI hashes the file
/// on its own thread while the fit runs.
nlohmann::json fit_block(const FitResult& r, const Material& templ, const FitOptions& o,
                         const measured::Table& data, const std::filesystem::path& file,
                         std::size_t out_of_gamut, const std::string& file_sha256);

/// Samples of `data` outside the sRGB gamut (a negative channel after colour conversion).
std::size_t out_of_gamut_samples(const measured::Table& data);

}  // namespace brdfkit::fit
