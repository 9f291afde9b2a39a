// Temporary files for tests: one folder per test process under the system temp directory,
// removed at exit, so that parallel test processes (ctest -j, two build trees on one machine)
// never write the same file.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace brdfkit::test_support {

inline std::filesystem::path temp_path(const std::string& name) {
  struct Dir {
    std::filesystem::path path =
        std::filesystem::temp_directory_path() / ("brdfkit_test_" + std::to_string(::getpid()));
    Dir() { std::filesystem::create_directories(path); }
    ~Dir() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Dir dir;
  return dir.path / name;
}

}  // namespace brdfkit::test_support
