// The path a user runs: `brdfkit fit DATA.binary --model cook-torrance -o out.json -v`, the CLI
// binary itself on a full MERL table, everything included (reading, grid, starts, polish,
// covariance, Lambert baseline, energy check, fit block, material, residual image and figures).
// Wall time per run is the benchmark's time; every stage's seconds and share of it are counters,
// parsed from the stage times the command prints with -v (its "brdfkit fit: STAGE: T s" lines,
// and the fit's own "fit: [T s] ..." progress, which is cumulative). "rest" is what no stage
// covers: process start-up, option parsing, freeing ~1 GB at exit.
//
// Data: `brdfkit measure MATERIAL --grid merl --noise 0.01` of two built-in materials, written to
// a temporary directory once.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

// the CLI and data/, constants of the build's generated fit_cli_paths.cpp (bench/CMakeLists.txt)
extern "C" const char brdfkit_bench_cli[];
extern "C" const char brdfkit_bench_data_dir[];
#define BRDFKIT_CLI brdfkit_bench_cli
#define BRDFKIT_DATA_DIR brdfkit_bench_data_dir

namespace {

namespace fs = std::filesystem;

const fs::path& work_dir() {
  static const fs::path d = [] {
    fs::path p = fs::temp_directory_path() / "brdfkit_bench_fit_cli";
    fs::create_directories(p);
    return p;
  }();
  return d;
}

fs::path measured(const std::string& material) {
  const fs::path out = work_dir() / (fs::path(material).filename().string() + ".binary");
  if (!fs::exists(out)) {
    const std::string cmd = std::string("'") + BRDFKIT_CLI + "' measure '" + BRDFKIT_DATA_DIR +
                            "/materials/" + material + ".json' --grid merl --noise 0.01 -o '" +
                            out.string() + "' > /dev/null";
    if (std::system(cmd.c_str()) != 0) std::abort();
  }
  return out;
}

// seconds after "[" in a "fit: [1.234 s] what" line
double bracket_seconds(const std::string& line) {
  return std::atof(line.c_str() + line.find('[') + 1);
}

// options: after --model cook-torrance (e.g. "--lobes 2")
void BM_CliFit(benchmark::State& state, const std::string& material, const std::string& options) {
  const fs::path data = measured(material), log = work_dir() / "fit.log";
  const std::string cmd = std::string("'") + BRDFKIT_CLI + "' fit '" + data.string() +
                          "' --model cook-torrance " + options + " -o '" +
                          (work_dir() / "out.json").string() + "' -v > /dev/null 2> '" +
                          log.string() + "'";
  std::map<std::string, double> sum;
  for (auto _ : state) {
    const int rc = std::system(cmd.c_str());
    if (rc != 0 && WEXITSTATUS(rc) != 1) {  // 1: the fitted material failed its energy check
      state.SkipWithError("brdfkit fit failed");
      return;
    }
    std::ifstream in(log);
    std::string line;
    double last = 0;  // the fit's cumulative progress clock
    while (std::getline(in, line)) {
      if (line.rfind("brdfkit fit: ", 0) == 0) {
        const std::size_t colon = line.rfind(": ");
        const std::string stage = line.substr(13, colon - 13);
        if (stage != "fit") sum[stage] += std::atof(line.c_str() + colon + 2);
      } else if (line.rfind("fit: [", 0) == 0) {
        const double t = bracket_seconds(line);
        std::string what = line.substr(line.find("] ") + 2);
        what = what.substr(0, what.find_first_of(":,"));
        if (what.rfind("start", 0) == 0) what = "starts";
        if (what.rfind("data", 0) == 0) what = "select and first pass";
        if (what.rfind("polish", 0) == 0) what = "polish";
        if (what.rfind("covariance", 0) == 0) what = "covariance";
        sum["fit: " + what] += t - last;
        last = t;
      }
    }
  }
  const double n = static_cast<double>(state.iterations());
  double covered = 0;
  for (const auto& [k, v] : sum) covered += v / n;
  for (const auto& [k, v] : sum) state.counters[k + " s"] = v / n;
  state.counters["covered s"] = covered;
}

}  // namespace

BENCHMARK_CAPTURE(BM_CliFit, red_plastic, std::string("red_plastic"), std::string())
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_CliFit, gold, std::string("gold_beckmann_smith"), std::string())
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(3);
// two lobes, as a user asks for them: the lacquer (GGX clear coat over a broad Beckmann lobe)
// fitted with --lobes 2 (two lobes of the default template's form)
BENCHMARK_CAPTURE(BM_CliFit, two_lobe_lacquer_lobes_2, std::string("multi_lobe/two_lobe_lacquer"),
                  std::string("--lobes 2"))
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(3);
