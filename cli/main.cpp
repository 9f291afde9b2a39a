// brdfkit <command> [options] <files>: see README.md, "CLI reference", or `brdfkit help`.
#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <new>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/merl.hpp"
#include "commands.hpp"
#include "output.hpp"

namespace {

namespace measured = brdfkit::measured;

// Levenshtein distance (the commands are a few letters: two rows suffice)
std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// "unknown command 'chek'; did you mean 'check'?" (the nearest command within 2 edits), else the
// list of commands
std::string unknown_command(const CLI::App& app, const std::string& word) {
  std::string best, all;
  std::size_t best_d = 3;
  for (const CLI::App* sub : app.get_subcommands({})) {
    const std::string& name = sub->get_name();
    all += (all.empty() ? "" : ", ") + name;
    const std::size_t d = edit_distance(word, name);
    if (d < best_d) best_d = d, best = name;
  }
  return "unknown command '" + word + "'; " +
         (best.empty() ? "the commands are " + all + " (brdfkit help)"
                       : "did you mean '" + best + "'? (brdfkit help " + best + ")");
}

// What a file that failed to parse as JSON is, by its content (empty: unknown): the reason a
// newcomer's `eval cayman.astm` fails is that it is a table, not a material.
std::string file_kind(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string head(4096, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.empty()) return "";
  auto starts = [&](std::string_view sig) { return head.compare(0, sig.size(), sig) == 0; };
  if (starts("\x89HDF\r\n\x1a\n")) return "an HDF5 file (a Neural-BRDF network is one)";
  if (starts("\x89PNG")) return "a PNG image";
  if (starts("\x76\x2f\x31\x01")) return "an OpenEXR image";
  // MERL: the reader's own size and its header's dims (3 x int32, little-endian)
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  auto dim = [&](int k) {
    const auto* b = reinterpret_cast<const unsigned char*>(head.data()) + 4 * k;
    return static_cast<std::int32_t>(b[0] | b[1] << 8 | b[2] << 16 |
                                     static_cast<std::uint32_t>(b[3]) << 24);
  };
  if (!ec && size == measured::kMerlFileBytes && head.size() >= 12 &&
      dim(0) == measured::kMerlThetaH && dim(1) == measured::kMerlThetaD &&
      dim(2) == measured::kMerlPhiD)
    return "a MERL .binary table";
  auto has_line = [&](std::string_view key) {
    return starts(key) || head.find("\n" + std::string(key)) != std::string::npos;
  };
  if (has_line("NUM_POINTS") || has_line("VARS") || has_line("LAB_NAME"))
    return "an ASTM E1392 table (measured data)";
  if (has_line("#DIM") || has_line("#PARAM_IN")) return "an ALTA table (measured data)";
  const std::string first = head.substr(0, head.find('\n'));
  if (first.find(',') != std::string::npos && first.find("theta") != std::string::npos)
    return "a CSV table (measured data)";
  if (has_line("v ") && has_line("f ")) return "an OBJ mesh";
  if (starts("#")) return "a text file (Markdown, say)";
  return "";
}

// The file a command takes, for the message beside file_kind().
std::string what_it_takes(const std::string& command) {
  if (command == "check")
    return "`check` takes a material JSON or a measured table (.binary, .astm, .csv, .dat, .alta, "
           ".h5)";
  if (command == "fit")
    return "`fit` takes a measured table, and --model a material JSON or a model name";
  if (command == "render")
    return "`render --material` takes a material JSON: the raster draws analytic materials "
           "through their GLSL, and brdfkit has no GLSL for measured data or a network; fit one "
           "and render the fit (brdfkit fit FILE --lobes 2 -o fit.json, then --material "
           "fit.json)";
  if (command.empty()) return "this command takes a material JSON";
  return "`" + command + "` takes a material JSON";
}

/// Every floating-point option of every command refuses NaN and infinities, naming the option
/// (CLI::Range lets NaN through: NaN compares false with both ends). Options are found by the
/// type CLI11 gives them, so an option added later gets the check too.
void refuse_non_finite_numbers(CLI::App& app) {
  const CLI::Validator finite(
      [](std::string& text) -> std::string {
        double x = 0;
        if (!CLI::detail::lexical_cast(text, x)) return "";  // not a number: CLI11 says so
        return std::isfinite(x) ? "" : "expected a finite number, found " + text;
      },
      "");
  for (CLI::App* sub : app.get_subcommands({}))
    for (CLI::Option* opt : sub->get_options())
      if (opt->get_type_name().rfind("FLOAT", 0) == 0) opt->check(finite);
}

/// `brdfkit help [COMMAND]`: the overview, or one command's usage ("Usage: brdfkit check ...").
void register_help(CLI::App& app, std::string& help_topic) {
  CLI::App* help = app.add_subcommand("help", "Show help for a command: brdfkit help <command>");
  help->add_option("COMMAND", help_topic, "command name");
  help->callback([&] {
    if (help_topic.empty()) {
      // app.help() would describe the selected subcommand, "help" itself
      std::cout << app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
      return;
    }
    CLI::App* sub = nullptr;
    try {
      sub = app.get_subcommand(help_topic);
    } catch (const CLI::OptionNotFound&) {
    }
    if (!sub) throw brdfkit::cli::UsageError("help: " + unknown_command(app, help_topic));
    std::cout << sub->help(app.get_name());  // "Usage: brdfkit check ..."
  });
}

/// A bad input's message: for a material file that is not JSON (malformed, nested too deep, or
/// too long: a MERL table's 35 MB is over a material file's 16 MB), what the file is by its
/// content and what the command takes.
void report_input_error(const brdfkit::core::InputError& e, const std::string& command) {
  const std::string what = e.what();
  const bool not_json = what.find("invalid JSON") != std::string::npos ||
                        what.find("JSON nested deeper") != std::string::npos ||
                        what.find("bytes a material file may have") != std::string::npos;
  const std::string kind = not_json ? file_kind(e.file()) : "";
  if (kind.empty()) {
    std::cerr << "brdfkit: " << what << "\n";
  } else {
    std::cerr << "brdfkit: " << e.file() << ": not a material JSON: it is " << kind << "; "
              << what_it_takes(command) << " (brdfkit help " << command << ")\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  using namespace brdfkit::cli;
  CLI::App app{"brdfkit: measure, validate, fit and export BRDFs", "brdfkit"};
  app.set_version_flag("--version", std::string("brdfkit ") + BRDFKIT_VERSION);
  app.require_subcommand(1);
  int exit_code = kExitOk;
  register_check(app, exit_code);
  register_eval(app, exit_code);
  register_albedo(app, exit_code);
  register_measure(app, exit_code);
  register_fit(app, exit_code);
  register_import(app, exit_code);
  register_glsl(app, exit_code);
  register_render(app, exit_code);
  register_metals(app, exit_code);
  refuse_non_finite_numbers(app);
  std::string help_topic;
  register_help(app, help_topic);
  // a file-size limit (ulimit -f) makes write() fail with EFBIG, which the writer reports
  // naming the output, instead of killing the process with its temporaries left behind
  std::signal(SIGXFSZ, SIG_IGN);
  // a FIFO whose reader went away: EPIPE, reported and rolled back, not a death mid-commit
  std::signal(SIGPIPE, SIG_IGN);
  if (argc < 2) {  // no command: the usage, and bad usage
    std::cerr << app.help();
    return kExitBadInput;
  }
  // a word where the command goes that names none (CLI11 would say "A subcommand is required")
  if (const std::string word = argv[1]; !word.empty() && word[0] != '-') {
    const auto subs = app.get_subcommands({});
    if (std::none_of(subs.begin(), subs.end(),
                     [&](const CLI::App* sub) { return sub->get_name() == word; })) {
      std::cerr << "brdfkit: " << unknown_command(app, word) << "\n";
      return kExitBadInput;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitBadInput;
  } catch (const brdfkit::core::InputError& e) {
    report_input_error(e, argc > 1 ? argv[1] : "");
    return kExitBadInput;
  } catch (const UsageError& e) {
    std::cerr << "brdfkit: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const std::bad_alloc&) {
    std::cerr << "brdfkit: error: out of memory\n";
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "brdfkit: error: " << e.what() << "\n";
    return kExitBadInput;
  }
  return exit_code;
}
