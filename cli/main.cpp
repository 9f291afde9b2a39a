// brdfkit <command> [options] <files>: see README.md, "CLI reference", or `brdfkit help`.
#include <cmath>
#include <csignal>
#include <iostream>
#include <new>

#include <CLI/CLI.hpp>

#include "brdfkit/core/error.hpp"
#include "commands.hpp"
#include "output.hpp"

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
  // Every floating-point option of every command refuses NaN and infinities, naming the option
  // (CLI::Range lets NaN through: NaN compares false with both ends). Options are found by the
  // type CLI11 gives them, so an option added later gets the check too.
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
  CLI::App* help = app.add_subcommand("help", "Show help for a command: brdfkit help <command>");
  std::string help_topic;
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
    if (!sub) throw UsageError("help: unknown command \"" + help_topic + "\"");
    std::cout << sub->help();
  });
  // a file-size limit (ulimit -f) makes write() fail with EFBIG, which the writer reports
  // naming the output, instead of killing the process with its temporaries left behind
  std::signal(SIGXFSZ, SIG_IGN);
  // a FIFO whose reader went away: EPIPE, reported and rolled back, not a death mid-commit
  std::signal(SIGPIPE, SIG_IGN);
  if (argc < 2) {  // no command: the usage, and bad usage
    std::cerr << app.help();
    return kExitBadInput;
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
    std::cerr << "brdfkit: " << e.what() << "\n";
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
