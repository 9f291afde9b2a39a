// What every fuzz target shares: a private folder for the file a reader is given (the readers take
// paths), and checks that abort, so that libFuzzer saves the input, when what a reader returned
// is not what its documentation promises.
#pragma once

#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <system_error>

#include "brdfkit/core/scalar.hpp"

namespace brdfkit::fuzz {

/// A folder of this process's own (mkdtemp under $TMPDIR), removed at a normal exit. Two fuzzers
/// running side by side, or a fuzzer and a test, never write the same file.
inline const std::filesystem::path& private_dir() {
  struct Dir {
    std::filesystem::path path;
    Dir() {
      std::string t = (std::filesystem::temp_directory_path() / "brdfkit_fuzz_XXXXXX").string();
      if (!::mkdtemp(t.data())) {
        std::perror("brdfkit fuzz: mkdtemp");
        std::abort();
      }
      path = t;
    }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path;
}

/// Writes bytes to `name` in the private folder (the same file every iteration); its path.
inline std::filesystem::path write_input(const std::string& name, const std::uint8_t* data,
                                         std::size_t size) {
  const std::filesystem::path p = private_dir() / name;
  std::FILE* f = std::fopen(p.c_str(), "wb");
  if (!f || (size > 0 && std::fwrite(data, 1, size, f) != size) || std::fclose(f) != 0) {
    std::perror(("brdfkit fuzz: cannot write " + p.string()).c_str());
    std::abort();
  }
  return p;
}

/// An invariant of a reader's result; a failure aborts, which libFuzzer reports as a crash.
inline void require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "brdfkit fuzz: invariant failed: %s\n", what);
  std::abort();
}

inline bool finite(const Vec3<double>& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

inline bool unit(const Vec3<double>& v, double tolerance) {
  return finite(v) && std::abs(std::sqrt(v.x * v.x + v.y * v.y + v.z * v.z) - 1) <= tolerance;
}

}  // namespace brdfkit::fuzz
