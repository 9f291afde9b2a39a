// File output that never leaves half a file behind, never writes through a link someone else
// planted, and changes nothing unless the whole run succeeded: each output goes to a fresh
// temporary created with O_CREAT | O_EXCL | O_NOFOLLOW and a short random name in the output's
// own directory; an OutputTransaction collects every output of a run and replaces them all, or
// none (see commit()). A SIGINT, SIGTERM or SIGHUP ends the helper processes that write into
// the temporaries (gnuplot), waits for them, and removes the pending temporaries.
#pragma once

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <new>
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
#include <sys/wait.h>
#include <unistd.h>

#include "brdfkit/core/error.hpp"

namespace brdfkit::core {

class OutputTransaction;

namespace detail {

// Temporaries the signal handler must remove, and helper processes it must end first. Fixed
// storage: the handler may only call async-signal-safe functions (kill, waitpid, unlink,
// signal, raise), so it cannot walk a std::vector.
struct PendingTemp {
  std::atomic<int> state{0};  // 0 free, 1 being filled, 2 armed
  std::array<char, 4096> path{};
};
inline constexpr int kMaxPendingTemps = 64;
inline std::array<PendingTemp, kMaxPendingTemps> g_pending_temps;
inline constexpr int kMaxHelpers = 16;
inline std::array<std::atomic<pid_t>, kMaxHelpers> g_helpers{};  // 0: free

extern "C" inline void remove_pending_temps_and_die(int sig) {
  // a helper (gnuplot) would write its output again after the temporary is removed: each is in
  // its own process group, which is ended and waited for first
  for (auto& h : g_helpers)
    if (const pid_t pid = h.load(); pid > 0) {
      ::kill(-pid, SIGKILL);
      while (::waitpid(pid, nullptr, 0) < 0 && errno == EINTR) {
      }
    }
  for (PendingTemp& t : g_pending_temps)
    if (t.state.load() == 2) ::unlink(t.path.data());
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

inline constexpr int kCleanupSignals[] = {SIGINT, SIGTERM, SIGHUP};

inline void install_temp_cleanup_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    for (int sig : kCleanupSignals) {
      struct sigaction old {};
      if (::sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;  // nohup
      struct sigaction sa {};
      sa.sa_handler = remove_pending_temps_and_die;
      sigemptyset(&sa.sa_mask);
      ::sigaction(sig, &sa, nullptr);
    }
  });
}

/// Blocks the cleanup signals for its lifetime: a file created and then registered, or a
/// process started and then registered, is never seen by the handler half done.
class CleanupSignalsBlocked {
 public:
  CleanupSignalsBlocked() {
    sigset_t set;
    sigemptyset(&set);
    for (int sig : kCleanupSignals) sigaddset(&set, sig);
    ::pthread_sigmask(SIG_BLOCK, &set, &old_);
  }
  ~CleanupSignalsBlocked() { ::pthread_sigmask(SIG_SETMASK, &old_, nullptr); }
  CleanupSignalsBlocked(const CleanupSignalsBlocked&) = delete;
  CleanupSignalsBlocked& operator=(const CleanupSignalsBlocked&) = delete;
  const sigset_t& previous() const { return old_; }

 private:
  sigset_t old_;
};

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

/// Registers a helper process (the leader of its own process group) to be ended on a signal;
/// returns its slot, or -1 when all are taken.
inline int arm_helper(pid_t pid) {
  install_temp_cleanup_handlers();
  for (int i = 0; i < kMaxHelpers; ++i) {
    pid_t expected = 0;
    if (g_helpers[i].compare_exchange_strong(expected, pid)) return i;
  }
  return -1;
}

inline void disarm_helper(int slot) {
  if (slot >= 0) g_helpers[slot].store(0);
}

/// A short random name in `dir`: ".brdfkit-<10 random>" and `ext`. Never derived from an
/// output's name, so a legal name of 255 bytes still has a temporary.
inline std::filesystem::path random_name_in(const std::filesystem::path& dir,
                                            const std::string& ext) {
  static thread_local std::random_device rd;
  static constexpr char kAlphabet[] =
      "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::string name = ".brdfkit-";
  for (int i = 0; i < 10; ++i) name += kAlphabet[rd() % (sizeof kAlphabet - 1)];
  return dir / (name + ext);
}

/// A new, empty regular file in the directory of `path`, opened for writing and armed for
/// removal on a signal. O_EXCL makes the creation fail rather than follow a link or reuse a file
/// that is already there. The output's extension, when it is a short one, stays last: writers
/// (OpenImageIO, gnuplot's png terminal) choose the format by it.
struct Temp {
  std::filesystem::path path;
  int fd = -1;
  dev_t dev = 0;
  ino_t ino = 0;
  int slot = -1;
};

inline Temp create_temp_next_to(const std::filesystem::path& path) {
  std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
  // a character device or FIFO (or a link to one: /dev/stdout) is written through, never
  // replaced: its temporary goes to $TMPDIR, not to /dev, where only root may create files
  struct stat target {};
  if (::stat(path.c_str(), &target) == 0 && (S_ISCHR(target.st_mode) || S_ISFIFO(target.st_mode)))
    dir = std::filesystem::temp_directory_path();
  std::string ext = path.extension().string();
  if (ext.size() > 16) ext.clear();
  for (int attempt = 0; attempt < 100; ++attempt) {
    Temp t;
    t.path = random_name_in(dir, ext);
    // armed before it exists, so that a signal delivered to any thread between the creation
    // and the registration still removes it (a name taken already, EEXIST, is disarmed again:
    // 10 random characters make that a chance of 62^-10)
    t.slot = arm_pending_temp(t.path.string());
    t.fd = ::open(t.path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
    if (t.fd < 0) {
      const int err = errno;
      disarm_pending_temp(t.slot);
      if (err == EEXIST) continue;
      throw std::runtime_error("cannot write " + path.string() +
                               ": cannot create a temporary file in " + dir.string() + ": " +
                               std::strerror(err));
    }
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
  if (!t.path.empty()) ::unlink(t.path.c_str());
  disarm_pending_temp(t.slot);
  t.slot = -1;
  t.path.clear();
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

/// The files this process has read as input (device and inode, and the name it was read by).
struct InputFile {
  dev_t dev;
  ino_t ino;
  std::string name;
};
inline std::mutex g_inputs_mutex;
inline std::vector<InputFile> g_inputs;

/// Where an output goes: a directory entry that does not exist yet or is a regular file (or a
/// link to one, which the rename replaces, never writing through it) is replaced by a rename; a
/// character device or a FIFO (/dev/null, a pipe, or a link to one such as /dev/stdout) is
/// written directly, as cp does; anything else is refused. Throws naming the output.
enum class DestKind { replace, write_through };

inline DestKind check_destination(const std::filesystem::path& dest) {
  struct stat st {};
  if (::lstat(dest.c_str(), &st) != 0) {
    if (errno == ENOENT) return DestKind::replace;
    throw std::runtime_error("cannot write " + dest.string() + ": " + std::strerror(errno));
  }
  struct stat target = st;
  if (S_ISLNK(st.st_mode) && ::stat(dest.c_str(), &target) != 0) target = st;  // dangling
  {
    const std::lock_guard lock(g_inputs_mutex);
    for (const InputFile& in : g_inputs)
      if (in.dev == target.st_dev && in.ino == target.st_ino)
        throw std::runtime_error("cannot write " + dest.string() + ": it is " +
                                 (in.name == dest.string()
                                      ? std::string("an input")
                                      : "the same file as the input " + in.name) +
                                 " of this run, which an output never replaces");
  }
  if (S_ISCHR(target.st_mode) || S_ISFIFO(target.st_mode)) return DestKind::write_through;
  if (S_ISREG(st.st_mode) || S_ISLNK(st.st_mode)) {
    if (S_ISLNK(st.st_mode) && S_ISDIR(target.st_mode))
      throw std::runtime_error("cannot write " + dest.string() + ": it is a directory");
    return DestKind::replace;
  }
  if (S_ISDIR(st.st_mode))
    throw std::runtime_error("cannot write " + dest.string() + ": it is a directory");
  throw std::runtime_error("cannot write " + dest.string() +
                           ": it is not a regular file, a character device or a FIFO");
}

/// The directory entry an output names, as one string: the real path of its directory and its
/// file name. Two outputs with the same entry would lose one.
inline std::string entry_of(const std::filesystem::path& dest) {
  const std::filesystem::path dir = dest.has_parent_path() ? dest.parent_path() : ".";
  std::error_code ec;
  const std::filesystem::path real = std::filesystem::canonical(dir, ec);
  return ((ec ? std::filesystem::absolute(dir) : real) / dest.filename()).lexically_normal();
}

/// Copies the temporary's bytes into a character device or FIFO (opened without O_CREAT or
/// O_TRUNC: nothing is created or replaced).
inline void write_through(const std::filesystem::path& temp, const std::filesystem::path& dest) {
  const int in = ::open(temp.c_str(), O_RDONLY | O_CLOEXEC);
  if (in < 0)
    throw std::runtime_error("cannot write " + dest.string() + ": " + std::strerror(errno));
  const int out = ::open(dest.c_str(), O_WRONLY | O_NOCTTY | O_CLOEXEC);
  if (out < 0) {
    const std::string why = std::strerror(errno);
    ::close(in);
    throw std::runtime_error("cannot write " + dest.string() + ": " + why);
  }
  std::string why;
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(in, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) why = std::strerror(errno);
    if (n <= 0) break;
    for (ssize_t done = 0; done < n && why.empty();) {
      const ssize_t w = ::write(out, buf + done, static_cast<std::size_t>(n - done));
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) why = w < 0 ? std::strerror(errno) : "short write";
      if (w > 0) done += w;
    }
    if (!why.empty()) break;
  }
  ::close(in);
  if (::close(out) != 0 && why.empty()) why = std::strerror(errno);
  if (!why.empty()) throw std::runtime_error("cannot write " + dest.string() + ": " + why);
}

inline thread_local core::OutputTransaction* g_current_transaction = nullptr;

}  // namespace detail

/// Records that this process reads `file` as input: no output of the run may then replace it
/// (same device and inode). Every brdfkit reader calls it when it opens a file, with the
/// descriptor it opened where it has one (what was opened, not what the name is now).
inline void note_input(const std::filesystem::path& file, int fd = -1) {
  struct stat st {};
  if ((fd >= 0 ? ::fstat(fd, &st) : ::stat(file.c_str(), &st)) != 0) return;
  const std::lock_guard lock(detail::g_inputs_mutex);
  for (const detail::InputFile& in : detail::g_inputs)
    if (in.dev == st.st_dev && in.ino == st.st_ino) return;
  detail::g_inputs.push_back({st.st_dev, st.st_ino, file.string()});
}

/// All outputs of a run as one transaction. While one is alive on this thread,
/// write_atomically() leaves each output in its temporary, and stage() refuses at once an
/// output that is an input of the run, a directory or another special file, or the same
/// directory entry as an output staged before. commit() then replaces them all, or none: it
/// checks every destination again, renames each temporary over its destination with a hard
/// link to the old file kept as a backup, and where a rename fails puts every replaced file back
/// from its backup (and removes the new ones that had no old file) before it throws. A
/// character device or FIFO is written last, directly. If the run fails before commit(), every
/// temporary is removed and every existing output is left as it was. A transaction opened
/// inside another joins it: the outermost one commits.
class OutputTransaction {
 public:
  OutputTransaction() : outer_(detail::g_current_transaction) {
    if (!outer_) detail::g_current_transaction = this;
  }
  OutputTransaction(const OutputTransaction&) = delete;
  OutputTransaction& operator=(const OutputTransaction&) = delete;
  ~OutputTransaction() {
    if (outer_) return;
    for (Staged& s : staged_) detail::discard_temp(s.temp);
    detail::g_current_transaction = nullptr;
  }

  void stage(detail::Temp temp, std::filesystem::path dest) {
    if (outer_) {
      outer_->stage(std::move(temp), std::move(dest));
      return;
    }
    Staged s{std::move(temp), std::move(dest), detail::DestKind::replace, {}};
    try {
      s.kind = detail::check_destination(s.dest);
      s.entry = detail::entry_of(s.dest);
      // two outputs written through to one device (/dev/null twice) lose nothing
      for (const Staged& other : staged_)
        if (s.kind == detail::DestKind::replace && other.entry == s.entry)
          throw std::runtime_error("cannot write " + s.dest.string() + ": " +
                                   (other.dest == s.dest
                                        ? std::string("two outputs of this run")
                                        : "the output " + other.dest.string() + " and it") +
                                   " are the same file, and one would be lost");
    } catch (...) {
      detail::discard_temp(s.temp);
      throw;
    }
    staged_.push_back(std::move(s));
  }

  /// Replaces every staged output, all or none (see the class comment).
  void commit() {
    if (outer_) return;
    for (Staged& s : staged_) s.kind = detail::check_destination(s.dest);
    // The renames run with the cleanup signals held back in this thread (a signal to the
    // process meanwhile waits, or runs on another thread: then it removes only temporaries,
    // never a backup, which is not armed), so a destination is never left without its old file.
    const detail::CleanupSignalsBlocked blocked;
    struct Done {
      std::size_t index;
      std::filesystem::path backup;  // empty: the destination did not exist
      bool moved = false;  // the old file itself was moved to backup (no hard link possible)
    };
    std::vector<Done> done;
    done.reserve(staged_.size());
    std::string error;
    auto roll_back = [&] {
      for (auto it = done.rbegin(); it != done.rend(); ++it) {
        const std::filesystem::path& dest = staged_[it->index].dest;
        if (it->backup.empty()) {
          ::unlink(dest.c_str());
        } else if (::rename(it->backup.c_str(), dest.c_str()) != 0) {
          error +=
              "; the old " + dest.string() + " could not be put back: it is " + it->backup.string();
        }
      }
    };
    try {
      for (std::size_t i = 0; i < staged_.size() && error.empty(); ++i) {
        Staged& s = staged_[i];
        if (s.kind != detail::DestKind::replace) continue;
        Done d{i, {}, false};
        struct stat st {};
        if (::lstat(s.dest.c_str(), &st) == 0) {
          const std::filesystem::path dir = s.dest.has_parent_path() ? s.dest.parent_path() : ".";
          for (int attempt = 0; attempt < 100 && d.backup.empty() && error.empty(); ++attempt) {
            const std::filesystem::path b = detail::random_name_in(dir, ".bak");
            if (::link(s.dest.c_str(), b.c_str()) == 0) {
              d.backup = b;
            } else if (errno != EEXIST) {
              // no hard link here (FAT, protected_hardlinks, EMLINK): the old file is moved
              // aside instead, and moved back if the rename below fails
              if (::rename(s.dest.c_str(), b.c_str()) == 0) {
                d.backup = b;
                d.moved = true;
              } else {
                error = "cannot write " + s.dest.string() + ": cannot keep a backup of it (" +
                        std::strerror(errno) + ")";
              }
            }
          }
          if (error.empty() && d.backup.empty())
            error = "cannot write " + s.dest.string() + ": no free backup name";
          if (!error.empty()) break;
        }
        if (::rename(s.temp.path.c_str(), s.dest.c_str()) != 0) {
          error = "cannot write " + s.dest.string() + ": " + std::strerror(errno);
          if (d.moved)
            ::rename(d.backup.c_str(), s.dest.c_str());
          else if (!d.backup.empty())
            ::unlink(d.backup.c_str());
          break;
        }
        detail::disarm_pending_temp(s.temp.slot);
        s.temp.slot = -1;
        s.temp.path.clear();
        done.push_back(std::move(d));
      }
      for (std::size_t i = 0; i < staged_.size() && error.empty(); ++i) {
        Staged& s = staged_[i];
        if (s.kind == detail::DestKind::write_through)
          detail::write_through(s.temp.path, s.dest);  // throws naming the output
      }
    } catch (const std::exception& e) {
      if (error.empty()) error = e.what();
    }
    if (!error.empty()) {
      roll_back();
      for (Staged& s : staged_) detail::discard_temp(s.temp);
      staged_.clear();
      throw std::runtime_error(error);
    }
    for (Done& d : done)
      if (!d.backup.empty()) ::unlink(d.backup.c_str());
    for (Staged& s : staged_) detail::discard_temp(s.temp);  // the written-through ones
    staged_.clear();
  }

 private:
  struct Staged {
    detail::Temp temp;
    std::filesystem::path dest;
    detail::DestKind kind;
    std::string entry;
  };
  std::vector<Staged> staged_;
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
/// reopened by name); throws std::runtime_error naming the file on failure (a full disk, a
/// file-size limit: EFBIG, where SIGXFSZ is ignored as the CLI does).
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

/// The whole content of a file that a reader parses, at most `max_bytes` (a bound each format
/// sets: a material JSON is a few KB, never 16 MB), so that /dev/zero or a huge file is an error,
/// not the end of memory. Records the file as an input (note_input). InputError naming the file
/// when it cannot be opened, is a directory, is longer than the bound, or memory runs out.
inline std::string read_input_file(const std::filesystem::path& file, std::size_t max_bytes,
                                   std::string_view what = "file of this kind") {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (!ec && std::filesystem::is_directory(status))
    throw InputError(file.string(), "", "is a directory, expected a file");
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(file.string(), "", "cannot open the file");
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  note_input(file, fd);
  auto too_long = [&] {
    return InputError(file.string(), "byte " + std::to_string(max_bytes + 1),
                      "longer than the " + std::to_string(max_bytes) + " bytes a " +
                          std::string(what) + " may have");
  };
  std::string s;
  try {
    struct stat st {};
    if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode)) {
      if (static_cast<std::uint64_t>(st.st_size) > max_bytes) throw too_long();
      s.reserve(static_cast<std::size_t>(st.st_size));
    }
    char buf[1 << 16];
    for (;;) {
      const ssize_t n = ::read(fd, buf, sizeof buf);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw InputError(file.string(), "", "cannot read the file");
      if (n == 0) break;
      if (s.size() + static_cast<std::size_t>(n) > max_bytes) throw too_long();
      s.append(buf, static_cast<std::size_t>(n));
    }
  } catch (const std::bad_alloc&) {
    throw InputError(file.string(), "byte " + std::to_string(s.size() + 1),
                     "out of memory while reading it");
  }
  return s;
}

/// Bounds read_input_file's callers use: a JSON document brdfkit reads (a material with its
/// fit block, a scene, a Keras sidecar) and an OBJ mesh.
inline constexpr std::size_t kMaxJsonBytes = std::size_t{16} << 20;
inline constexpr std::size_t kMaxMeshBytes = std::size_t{1} << 30;

}  // namespace brdfkit::core
