// File output that never leaves half a file behind: write to a temporary name in the same
// directory, then rename over the destination.
#pragma once

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <string_view>

#include <unistd.h>

namespace brdfkit {

/// Calls write(path_of_temporary) and renames the temporary over `path` only if it returns
/// normally; on any exception the temporary is removed and the exception propagates.
template <class Writer>
inline void write_atomically(const std::filesystem::path& path, Writer&& write) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  // ".<stem>.tmp<pid><ext>": the extension stays last, for writers that choose the format by it
  std::string name = ".";
  name += path.stem().string();
  name += ".tmp";
  name += std::to_string(::getpid());
  name += path.extension().string();
  const std::filesystem::path tmp = dir / name;
  try {
    write(tmp);
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

/// Writes bytes to `path` atomically; throws std::runtime_error naming the file on failure.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + path.string());
    out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + path.string());
  });
}

}  // namespace brdfkit
