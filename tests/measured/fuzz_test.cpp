// Mutation fuzzing of every reader: truncations, byte flips, inserted garbage and repeated
// lines of valid files. Each reader must either read the file or throw core::InputError; nothing
// else (no crash, no other exception type, no hang).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "brdfkit/core/error.hpp"
#include "brdfkit/measured/formats.hpp"
#include "brdfkit/measured/gonio.hpp"
#include "brdfkit/measured/merl.hpp"
#include "mutants.hpp"
#include "temp.hpp"
#include "test_paths.hpp"

namespace {

using namespace brdfkit;
using namespace brdfkit::measured;

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string mutate(std::string s, std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 4);
  auto pos = [&] {
    return std::uniform_int_distribution<std::size_t>(0, s.empty() ? 0 : s.size() - 1)(rng);
  };
  const int n = 1 + static_cast<int>(rng() % 4);
  for (int k = 0; k < n && !s.empty(); ++k) switch (kind(rng)) {
      case 0:
        s.resize(pos());
        break;  // truncate
      case 1:
        s[pos()] = static_cast<char>(rng());
        break;  // flip a byte
      case 2:
        s.insert(pos(), std::string(1 + rng() % 8, static_cast<char>(rng())));
        break;  // insert garbage
      case 3:
        s.insert(pos(), "-1e999,nan,inf,  ,\n");
        break;  // hostile tokens
      default: {
        const std::size_t a = pos();
        s.erase(a, std::min<std::size_t>(s.size() - a, 1 + rng() % 64));
      }
    }
  return s;
}

void fuzz(const std::filesystem::path& good, int iterations, std::uint64_t seed) {
  const std::string bytes = slurp(good);
  const auto path = brdfkit::test_support::temp_path("brdfkit_fuzz" + good.extension().string());
  std::mt19937_64 rng(seed);
  int read_ok = 0, rejected = 0;
  for (int i = 0; i < iterations; ++i) {
    std::ofstream(path, std::ios::binary) << mutate(bytes, rng);
    try {
      read_table(path);
      ++read_ok;
    } catch (const core::InputError&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << good << " iteration " << i << ": " << typeid(e).name() << ": " << e.what();
    }
  }
  std::filesystem::remove(path);
  EXPECT_EQ(read_ok + rejected, iterations);
  EXPECT_GT(rejected, 0);
}

TEST(ReaderFuzz, AstmCsvAltaAndMerlNeverCrash) {
  const std::string d = std::string(BRDFKIT_DATA_DIR) + "/measured/";
  fuzz(d + "acryl_blue.astm", 150, 1);
  fuzz(d + "pink-felt-1d.alta", 400, 2);
  const AnalyticBrdf f(test_support::material(R"({"model":"lambert","kd":0.5})"));
  const auto csv = brdfkit::test_support::temp_path("brdfkit_fuzz_src.csv");
  write_csv(measure(f, parse_grid("random:200"), "fuzz"), csv);
  fuzz(csv, 400, 3);
  // MERL: header and size mutations (the payload is 35 MB, so a few hundred whole-file reads)
  const auto merl = brdfkit::test_support::temp_path("brdfkit_fuzz_src.binary");
  measure_merl(f, GonioOptions{}).write(merl);
  fuzz(merl, 12, 4);
  std::filesystem::remove(csv);
  std::filesystem::remove(merl);
}

}  // namespace
