// File output that never leaves half a file behind, and never writes through a link someone else
// planted: each output goes to a fresh temporary created with O_CREAT | O_EXCL | O_NOFOLLOW and a
// random name in the output's own directory, and is renamed over the destination only when the
// whole run succeeded. A SIGINT, SIGTERM or SIGHUP removes the pending temporaries.
#pragma once

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "brdfkit/core/error.hpp"

namespace brdfkit::core {

class OutputTransaction;

namespace detail {

// Temporaries the signal handler must remove. Fixed storage: the handler may only call
// async-signal-safe functions (unlink, signal, raise), so it cannot walk a std::vector.
struct PendingTemp {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 armed
  std::array<char, 4096> path{};
};
inline constexpr int kMaxPendingTemps = 64;
inline std::array<PendingTemp, kMaxPendingTemps> g_pending_temps;

extern "C" inline void remove_pending_temps_and_die(int sig) {
  for (PendingTemp& t : g_pending_temps)
    if (t.state.load() == 2) ::unlink(t.path.data());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

inline void install_temp_cleanup_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // nohup
      struct sigaction sa {};
      sa.sa_handler = remove_pending_temps_and_die;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

/// Registers a temporary for removal on a signal; returns its slot, or -1 when all are taken
/// (the file is then still removed on every normal and exceptional path, only not on a signal).
inline int arm_pending_temp(const std::string& path) {
  install_temp_cleanup_handlers();
  if (path.size() >= PendingTemp{}.path.size()) return -1;
  for (int i = 0; i < kMaxPendingTemps; ++i) {
    int expected = 0;
    if (g_pending_temps[i].state.compare_exchange_strong(expected, 1)) {
      std::memcpy(g_pending_temps[i].path.data(), path.c_str(), path.size() + 1);
      g_pending_temps[i].state.store(2);
      return i;
    }
  }
  return -1;
}

inline void disarm_pending_temp(int slot) {
  if (slot >= 0) g_pending_temps[slot].state.store(0);
}

/// A new, empty regular file next to `path`, named ".<stem>.tmp<random><ext>" (the extension
/// stays last, for writers that choose the format by it), opened for writing. O_EXCL makes the
/// creation fail rather than follow a link or reuse a file that is already there.
struct Temp {
  std::filesystem::path path;
  int fd = -1;
  dev_t dev = 0;
  ino_t ino = 0;
  int slot = -1;
};

inline Temp create_temp_next_to(const std::filesystem::path& path) {
  const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  std::random_device rd;
  static constexpr char kAlphabet[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = "." + path.stem().string() + ".tmp";
    for (int i = 0; i < 12; ++i) name += kAlphabet[rd() % (sizeof kAlphabet - 1)];
    name += path.extension().string();
    Temp t;
    t.path = dir / name;
    t.fd = ::open(t.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (t.fd < 0) {
      if (errno == EEXIST) continue;
      throw std::runtime_error("cannot write " + path.string() +
                               ": cannot create a temporary file in " + dir.string() + ": " +
                               std::strerror(errno));
    }
    t.slot = arm_pending_temp(t.path.string());
    struct stat st {};
    if (::fstat(t.fd, &st) == 0) {
      t.dev = st.st_dev;
      t.ino = st.st_ino;
    }
    return t;
  }
  throw std::runtime_error("cannot write " + path.string() + ": no free temporary name in " +
                           dir.string());
}

inline void discard_temp(Temp& t) {
  if (t.fd >= 0) ::close(t.fd);
  t.fd = -1;
  ::unlink(t.path.c_str());
  disarm_pending_temp(t.slot);
  t.slot = -1;
}

/// The temporary must still be the file we created (a writer that reopens it by name must not
/// have been redirected through a link put in its place).
inline void check_temp_unchanged(const Temp& t, const std::filesystem::path& dest) {
  struct stat st {};
  if (::lstat(t.path.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_dev != t.dev ||
      st.st_ino != t.ino)
    throw std::runtime_error("cannot write " + dest.string() + ": its temporary file " +
                             t.path.string() + " was replaced while it was written");
}

inline thread_local core::OutputTransaction* g_current_transaction = nullptr;

}  // namespace detail

/// While one is alive on this thread, write_atomically() leaves each output in its temporary and
/// commit() renames them all; if the run fails before commit(), every temporary is removed and
/// every existing output is left as it was. A run with several outputs (an image and its PNG,
/// a fragment and a vertex shader, a fit and its residual images) uses one.
class OutputTransaction {
 public:
  OutputTransaction() : outer_(detail::g_current_transaction) {
    detail::g_current_transaction = this;
  }
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  ~OutputTransaction() {
    for (auto& [temp, dest] : staged_) detail::discard_temp(temp);
    detail::g_current_transaction = outer_;
  }

  void stage(detail::Temp temp, std::filesystem::path dest) {
    staged_.emplace_back(std::move(temp), std::move(dest));
  }

  /// Renames every staged output over its destination, in the order written.
  void commit() {
    for (std::size_t i = 0; i < staged_.size(); ++i) {
      auto& [temp, dest] = staged_[i];
      std::error_code ec;
      std::filesystem::rename(temp.path, dest, ec);
      if (ec) throw std::runtime_error("cannot write " + dest.string() + ": " + ec.message());
      detail::disarm_pending_temp(temp.slot);
      temp.slot = -1;
      temp.path.clear();
    }
    staged_.clear();
  }

 private:
  std::vector<std::pair<detail::Temp, std::filesystem::path>> staged_;
  OutputTransaction* outer_;
};

namespace detail {
inline void commit_or_stage(Temp t, const std::filesystem::path& path) {
  if (OutputTransaction* tx = g_current_transaction) {
    tx->stage(std::move(t), path);
    return;
  }
  OutputTransaction single;
  single.stage(std::move(t), path);
  single.commit();
}
}  // namespace detail

/// Calls write(path_of_temporary) and renames the temporary over `path` only if it returns
/// normally (or, inside an OutputTransaction, when the transaction commits); on any exception the
/// temporary is removed and the exception propagates.
template <class Writer>
inline void write_atomically(const std::filesystem::path& path, Writer&& write) {
  detail::Temp t = detail::create_temp_next_to(path);
  ::close(t.fd);
  t.fd = -1;
  try {
    write(t.path);
    detail::check_temp_unchanged(t, path);
  } catch (...) {
    detail::discard_temp(t);
    throw;
  }
  detail::commit_or_stage(std::move(t), path);
}

/// Writes bytes to `path` atomically, through the descriptor of the temporary it created (never
/// reopened by name); throws std::runtime_error naming the file on failure.
inline void write_file_atomically(const std::filesystem::path& path, std::string_view contents) {
  detail::Temp t = detail::create_temp_next_to(path);
  const char* p = contents.data();
  std::size_t left = contents.size();
  while (left > 0) {
    const ssize_t n = ::write(t.fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = n < 0 ? std::strerror(errno) : "short write";
      detail::discard_temp(t);
      throw std::runtime_error("cannot write " + path.string() + ": " + why);
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::close(t.fd) != 0) {
    const std::string why = std::strerror(errno);
    t.fd = -1;
    detail::discard_temp(t);
    throw std::runtime_error("cannot write " + path.string() + ": " + why);
  }
  t.fd = -1;
  detail::commit_or_stage(std::move(t), path);
}

/// The whole content of a file that a reader parses; InputError naming the file when it cannot
/// be opened or is not a regular file (a directory opens, then reads as nothing).
inline std::string read_input_file(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!ec && std::filesystem::is_directory(status))
    throw InputError(file.string(), "", "is a directory, expected a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), "", "cannot open the file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(file.string(), "", "cannot read the file");
  return s.str();
}

}  // namespace brdfkit::core
