// Small helpers shared by the CLI commands: number formatting, tables, atomic file output,
// and the exit-code conventions (0 pass, 1 a check failed, 2 bad usage or bad input).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "brdfkit/core/format.hpp"
#include "brdfkit/core/io.hpp"
#include "brdfkit/core/scalar.hpp"

namespace brdfkit::cli {

inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;

/// Thrown for bad command-line values; main() prints it and exits with 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Parses "x,y,z" into a unit vector; throws UsageError naming the option.
Vec3<double> parse_direction(const std::string& text, const std::string& option);

/// A plain text table with left-aligned columns.
std::string render_table(const std::vector<std::vector<std::string>>& rows);

nlohmann::json rgb_json(const Rgb<double>& c);

/// A JSON document as written to stdout or a file, indented, with a newline. A string that is
/// not UTF-8 (a file name) has its invalid bytes written as U+FFFD instead of throwing after
/// the work is done.
std::string json_text(const nlohmann::json& j);

}  // namespace brdfkit::cli
