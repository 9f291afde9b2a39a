#include "brdfkit/tools/spirv.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace brdfkit::tools {
namespace {

void count(const std::filesystem::path& file, long& all, long& in_functions) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::uint32_t> words;
  std::uint32_t w;
  while (in.read(reinterpret_cast<char*>(&w), 4)) words.push_back(w);
  all = in_functions = 0;
  if (words.size() < 5 || words[0] != 0x07230203u) {
    all = in_functions = -1;
    return;
  }
  bool inside = false;
  for (std::size_t i = 5; i < words.size();) {
    const std::uint32_t n = words[i] >> 16, op = words[i] & 0xffffu;
    if (n == 0) break;
    ++all;
    if (op == 54) inside = true;  // OpFunction
    if (inside) ++in_functions;
    if (op == 56) inside = false;  // OpFunctionEnd
    i += n;
  }
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs argv[0] with its arguments, no shell, stdout and stderr to `log`; true if it exited 0.
bool run(const std::vector<std::string>& args, const std::filesystem::path& log) {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    std::ofstream(log) << "cannot run " << args[0] << ": " << std::strerror(rc) << "\n";
    return false;
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

}  // namespace

SpirvCount count_spirv(const std::string& source) {
  SpirvCount c;
  // a private directory (mode 0700, unpredictable name), and the tools run without a shell, so
  // neither $TMPDIR nor anyone else's files can change what runs or what is read
  std::string templ = (std::filesystem::temp_directory_path() / "brdfkit_spirv_XXXXXX").string();
  if (!::mkdtemp(templ.data())) {
    c.log = "cannot create a temporary directory: " + std::string(std::strerror(errno));
    return c;
  }
  const std::filesystem::path dir = templ;
  const auto frag = dir / "shader.frag", spv = dir / "shader.spv", opt = dir / "shader.opt.spv",
             log = dir / "log.txt";
  std::ofstream(frag) << source;
  if (!run({GLSLANG_VALIDATOR, "-G", "--auto-map-locations", "--auto-map-bindings", "-o",
            spv.string(), frag.string()},
           log)) {
    c.log = slurp(log);
  } else {
    count(spv, c.instructions, c.function_instructions);
    const std::string spirv_opt = SPIRV_OPT;
    if (!spirv_opt.empty()) {
      if (run({spirv_opt, "-O", spv.string(), "-o", opt.string()}, log)) {
        long all = 0;
        count(opt, all, c.optimized);
      } else {
        c.log = slurp(log);
      }
    }
  }
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  return c;
}

}  // namespace brdfkit::tools
