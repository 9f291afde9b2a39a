#include "brdfkit/tools/spirv.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

namespace {

using namespace brdfkit;

TEST(CountSpirv, ATemporaryDirectoryWithShellCharactersIsOnlyAPath) {
  // count_spirv used to build a shell command from $TMPDIR without quoting it
  const std::filesystem::path odd = std::filesystem::temp_directory_path() /
                                    ("brdfkit spirv; touch pwned " + std::to_string(::getpid()));
  std::filesystem::create_directories(odd);
  const char* old = std::getenv("TMPDIR");
  const std::string saved = old ? old : "";
  ::setenv("TMPDIR", odd.c_str(), 1);
  const auto c = tools::count_spirv(
      "#version 450\nlayout(location = 0) out vec4 o;\nvoid main() { o = vec4(1.0); }\n");
  if (old)
    ::setenv("TMPDIR", saved.c_str(), 1);
  else
    ::unsetenv("TMPDIR");
  EXPECT_GT(c.instructions, 0) << c.log;
  EXPECT_FALSE(std::filesystem::exists("pwned"));
  EXPECT_TRUE(std::filesystem::is_empty(odd));  // its private directory is removed
  std::filesystem::remove_all(odd);
}

}  // namespace
