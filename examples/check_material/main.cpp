// A 10-line brdfkit consumer: load a material, run the property checks, print each verdict.
#include <brdfkit/brdf/analytic_brdf.hpp>
#include <brdfkit/montecarlo/checks.hpp>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: check_material MATERIAL.json\n"), 2;
  const brdfkit::AnalyticBrdf f(brdfkit::load_material(argv[1]));
  const auto report = brdfkit::montecarlo::run_checks(f, brdfkit::montecarlo::CheckOptions{});
  for (const auto& c : report.checks) std::printf("%-20s %s\n", c.name.c_str(), c.state().c_str());
  return report.ok() ? 0 : 1;
}
