#include "brdfkit/render/spirv.hpp"

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

namespace brdfkit::io {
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
    if (op == 54) inside = true;    // OpFunction
    if (inside) ++in_functions;
    if (op == 56) inside = false;   // OpFunctionEnd
    i += n;
  }
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

SpirvCount count_spirv(const std::string& source) {
  SpirvCount c;
  const auto dir = std::filesystem::temp_directory_path() / ("brdfkit_spirv_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto frag = dir / "shader.frag", spv = dir / "shader.spv", opt = dir / "shader.opt.spv", log = dir / "log.txt";
  std::ofstream(frag) << source;
  const std::string cmd = std::string(GLSLANG_VALIDATOR) + " -G --auto-map-locations --auto-map-bindings -o " + spv.string() + " " +
                          frag.string() + " > " + log.string() + " 2>&1";
  if (std::system(cmd.c_str()) != 0) {
    c.log = slurp(log);
  } else {
    count(spv, c.instructions, c.function_instructions);
    const std::string spirv_opt = SPIRV_OPT;
    if (!spirv_opt.empty()) {
      const std::string o = spirv_opt + " -O " + spv.string() + " -o " + opt.string() + " > " + log.string() + " 2>&1";
      if (std::system(o.c_str()) == 0) {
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

}  // namespace brdfkit::io
