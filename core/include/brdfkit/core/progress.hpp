// One progress line on stderr, rewritten in place, for a command that runs long: "what k/n:
// label, about N s left". Shown only where stderr is a terminal (and the caller did not ask for
// quiet); otherwise it writes nothing, so logs and pipes see no carriage returns. The estimate
// is the mean time of the steps done so far times the steps left.
#pragma once

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>

namespace brdfkit::core {

class ProgressLine {
 public:
  /// on: whether to show it at all (e.g. !quiet); it shows only where stderr is a terminal too.
  ProgressLine(std::string what, std::size_t total, bool on)
      : what_(std::move(what)), total_(total), on_(on && ::isatty(2) == 1) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() { clear(); }

  /// The next step begins (`label`: what it is).
  void step(const std::string& label) {
    if (!on_) return;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::string line =
        what_ + " " + std::to_string(done_ + 1) + "/" + std::to_string(total_) + ": " + label;
    if (done_ > 0 && total_ > done_) {
      const double left =
          elapsed / static_cast<double>(done_) * static_cast<double>(total_ - done_);
      line += ", about " + std::to_string(static_cast<long>(std::ceil(left))) + " s left";
    }
    std::fprintf(stderr, "\r\033[K%s", line.c_str());
    std::fflush(stderr);
    shown_ = true;
    ++done_;
  }
  /// n steps ended without a line of their own (they counted, e.g. checks that were skipped).
  void advance(std::size_t n) { done_ += n; }
  /// Erases the line (the destructor does too), so that what follows starts on a clean one.
  void clear() {
    if (!shown_) return;
    std::fprintf(stderr, "\r\033[K");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  std::string what_;
  std::size_t total_, done_ = 0;
  bool on_, shown_ = false;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

}  // namespace brdfkit::core
