#include "brdfkit/tools/plot.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <stdexcept>
#include <string>

#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include "brdfkit/core/io.hpp"

namespace brdfkit::tools {
namespace {

std::string gp_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string plot_script(const std::vector<PlotPanel>& panels, const std::filesystem::path& png,
                        int width, int height) {
  std::ostringstream g;
  // the data first, as datablocks ($d0_0 ...): the script alone reproduces the figure. Numbers
  // as printf's %.9g writes them, through std::to_chars (a fit's two figures hold ~45,000 rows:
  // an ostream took 0.03 s for them, before gnuplot could start)
  std::string data;
  char buf[32];
  for (std::size_t p = 0; p < panels.size(); ++p)
    for (std::size_t s = 0; s < panels[p].series.size(); ++s) {
      data += "$d" + std::to_string(p) + "_" + std::to_string(s) + " << EOD\n";
      for (const auto& r : panels[p].series[s].rows) {
        for (std::size_t c = 0; c < r.size(); ++c) {
          if (c) data += ' ';
          if (std::isfinite(r[c])) {
            const auto res =
                std::to_chars(buf, buf + sizeof buf, r[c], std::chars_format::general, 9);
            data.append(buf, res.ptr);
          } else {
            data += "NaN";
          }
        }
        data += '\n';
      }
      data += "EOD\n";
    }
  g << data;
  g.precision(9);
  g << "set terminal pngcairo noenhanced size " << width << "," << height << " font 'Sans,10'\n"
    << "set output " << gp_quote(png.string()) << "\n";
  if (panels.size() > 1) g << "set multiplot layout 1," << panels.size() << "\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& pn = panels[p];
    g << "reset\nset grid\nset key top left\n"
      << "set title " << gp_quote(pn.title) << "\nset xlabel " << gp_quote(pn.xlabel)
      << "\nset ylabel " << gp_quote(pn.ylabel) << "\n"
      << pn.extra << "\n"
      << (pn.splot ? "splot " : "plot ");
    for (std::size_t s = 0; s < pn.series.size(); ++s)
      g << (s ? ", " : "") << "$d" << p << "_" << s << " using " << pn.series[s].columns << " with "
        << pn.series[s].style << " title " << gp_quote(pn.series[s].title);
    g << "\n";
  }
  if (panels.size() > 1) g << "unset multiplot\n";
  return g.str();
}

bool have_gnuplot() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "/usr/bin:/bin";
  for (std::size_t b = 0; b <= dirs.size();) {
    const std::size_t e = std::min(dirs.find(':', b), dirs.size());
    const std::string dir = e > b ? dirs.substr(b, e - b) : ".";
    if (::access((dir + "/gnuplot").c_str(), X_OK) == 0) return true;
    b = e + 1;
  }
  return false;
}

void write_plot(const std::vector<PlotPanel>& panels, const std::filesystem::path& png, int width,
                int height) {
  write_plots({{panels, png, width, height}});
}

namespace {

// One figure's gnuplot: its script's temporary file and its process, each registered with the
// cleanup signals (core/io.hpp) while it exists.
struct GnuplotRun {
  std::string script;
  pid_t pid = -1;
  int script_slot = -1, helper_slot = -1;
};

/// Writes the figure's script, which draws into png_tmp, to a temporary file of its own (gnuplot
/// reads a script file ~8x faster than the same script on a pipe: 1.1 s against 0.13 s for a
/// 90 x 90 x 3 slice figure). Returns the error, empty when written.
std::string write_script(GnuplotRun& run, const Figure& fig, const std::filesystem::path& png_tmp) {
  run.script = (std::filesystem::temp_directory_path() / "brdfkit-plot-XXXXXX.gp").string();
  int fd = -1;
  {
    const core::detail::CleanupSignalsBlocked blocked;
    fd = ::mkstemps(run.script.data(), 3);
    if (fd >= 0) run.script_slot = core::detail::arm_pending_temp(run.script);
  }
  if (fd < 0) {
    run.script.clear();
    return "cannot write " + fig.png.string() + ": cannot create a temporary gnuplot script";
  }
  const std::string script = plot_script(fig.panels, png_tmp, fig.width, fig.height);
  FILE* f = ::fdopen(fd, "w");
  const bool wrote = f && std::fwrite(script.data(), 1, script.size(), f) == script.size();
  const bool closed = f ? std::fclose(f) == 0 : ::close(fd) == 0;
  if (!wrote || !closed)
    return "cannot write " + fig.png.string() + ": cannot write its gnuplot script";
  return "";
}

/// Starts gnuplot on the run's script, in a process group of its own and silent on our stdout
/// (a --json run prints the material there). Returns the error, empty when started.
std::string spawn_gnuplot(GnuplotRun& run, const Figure& fig) {
  posix_spawn_file_actions_t io;
  posix_spawn_file_actions_init(&io);
  posix_spawn_file_actions_addopen(&io, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&io, 2, "/dev/null", O_WRONLY, 0);
  char* argv[] = {const_cast<char*>("gnuplot"), run.script.data(), nullptr};
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&attr, 0);  // its own group, led by itself
  int rc = 0;
  {
    // started and registered with the cleanup signals held back; gnuplot starts with none
    const core::detail::CleanupSignalsBlocked blocked;
    posix_spawnattr_setsigmask(&attr, &blocked.previous());
    rc = ::posix_spawnp(&run.pid, "gnuplot", &io, &attr, argv, environ);
    if (rc == 0) run.helper_slot = core::detail::arm_helper(run.pid);
  }
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&io);
  if (rc == 0) return "";
  run.pid = -1;
  return "cannot write " + fig.png.string() + ": cannot run gnuplot (" + std::strerror(rc) +
         "; is gnuplot installed?)";
}

/// Waits for every started gnuplot and removes every script; the first error, given or found.
std::string finish_runs(std::vector<GnuplotRun>& runs, const std::vector<Figure>& figures,
                        std::string error) {
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].pid > 0) {
      int status = 0;
      while (::waitpid(runs[i].pid, &status, 0) < 0 && errno == EINTR) {
      }
      core::detail::disarm_helper(runs[i].helper_slot);
      if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0) && error.empty())
        error = "cannot write " + figures[i].png.string() + ": gnuplot failed (status " +
                std::to_string(status) + ")";
    }
    if (!runs[i].script.empty()) ::unlink(runs[i].script.c_str());
    core::detail::disarm_pending_temp(runs[i].script_slot);
  }
  return error;
}

}  // namespace

void write_plots(const std::vector<Figure>& figures) {
  // Every figure's temporary is made (write_atomically, nested) before the processes start, so
  // each is committed, or discarded, like any other output of the run.
  std::vector<std::filesystem::path> temps;
  auto nest = [&](auto&& self, std::size_t k) -> void {
    if (k < figures.size()) {
      core::write_atomically(figures[k].png, [&](const std::filesystem::path& tmp) {
        temps.push_back(tmp);
        self(self, k + 1);
      });
      return;
    }
    // A signal (core/io.hpp's handler) ends each gnuplot, in its own process group, and waits
    // for it before it removes the temporaries, the scripts among them: a gnuplot left running
    // would write its PNG temporary again after it was removed.
    std::vector<GnuplotRun> runs(figures.size());
    std::string error;
    for (std::size_t i = 0; i < figures.size() && error.empty(); ++i) {
      error = write_script(runs[i], figures[i], temps[i]);
      if (error.empty()) error = spawn_gnuplot(runs[i], figures[i]);
    }
    error = finish_runs(runs, figures, error);
    if (!error.empty()) throw std::runtime_error(error);
  };
  nest(nest, 0);
}

}  // namespace brdfkit::tools
