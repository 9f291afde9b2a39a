// The brdfkit subcommands. Each registers itself on the CLI11 app and reports its exit code.
#pragma once

#include <filesystem>
#include <memory>

#include <CLI/CLI.hpp>

#include "brdfkit/brdf/analytic_brdf.hpp"
#include "brdfkit/brdf/brdf.hpp"

namespace brdfkit::cli {

void register_check(CLI::App& app, int& exit_code);
void register_eval(CLI::App& app, int& exit_code);
void register_albedo(CLI::App& app, int& exit_code);
void register_measure(CLI::App& app, int& exit_code);
void register_fit(CLI::App& app, int& exit_code);
void register_import(CLI::App& app, int& exit_code);
void register_glsl(CLI::App& app, int& exit_code);
void register_render(CLI::App& app, int& exit_code);
void register_metals(CLI::App& app, int& exit_code);

/// Loads any BRDF the CLI understands from a file (material JSON). Throws core::InputError.
std::unique_ptr<AnalyticBrdf> load_analytic(
    const std::filesystem::path& file, SpecularSampling sampling = SpecularSampling::automatic);

}  // namespace brdfkit::cli
