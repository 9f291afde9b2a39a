#include "brdfkit/tools/plot.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <stdlib.h>
#include <unistd.h>

#include "brdfkit/core/io.hpp"

namespace brdfkit::tools {
namespace {

std::string gp_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

// for the shell: 'it''s' is gnuplot's escape, the shell's is 'it'\''s'
std::string sh_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

}  // namespace

std::string plot_script(const std::vector<PlotPanel>& panels, const std::filesystem::path& png,
                        int width, int height) {
  std::ostringstream g;
  g.precision(9);
  // the data first, as datablocks ($d0_0 ...): the script alone reproduces the figure
  for (std::size_t p = 0; p < panels.size(); ++p)
    for (std::size_t s = 0; s < panels[p].series.size(); ++s) {
      g << "$d" << p << "_" << s << " << EOD\n";
      for (const auto& r : panels[p].series[s].rows) {
        for (std::size_t c = 0; c < r.size(); ++c) {
          if (c) g << ' ';
          if (std::isfinite(r[c]))
            g << r[c];
          else
            g << "NaN";
        }
        g << '\n';
      }
      g << "EOD\n";
    }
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
  return std::system("gnuplot --version > /dev/null 2>&1") == 0;
}

void write_plot(const std::vector<PlotPanel>& panels, const std::filesystem::path& png, int width,
                int height) {
  core::write_atomically(png, [&](const std::filesystem::path& tmp) {
    // gnuplot reads a script file ~8x faster than the same script on a pipe (1.1 s against
    // 0.13 s for a 90 x 90 x 3 slice figure): the script goes to a temporary file
    std::string script_path =
        (std::filesystem::temp_directory_path() / "brdfkit-plot-XXXXXX.gp").string();
    const int fd = ::mkstemps(script_path.data(), 3);
    if (fd < 0)
      throw std::runtime_error("cannot write " + png.string() +
                               ": cannot create a temporary gnuplot script");
    const std::string script = plot_script(panels, tmp, width, height);
    FILE* f = ::fdopen(fd, "w");
    const bool wrote = f && std::fwrite(script.data(), 1, script.size(), f) == script.size();
    if (f) std::fclose(f);
    // gnuplot says nothing on our stdout (a --json run prints the material there)
    const int rc =
        wrote ? std::system(("gnuplot " + sh_quote(script_path) + " > /dev/null 2>&1").c_str())
              : -1;
    ::unlink(script_path.c_str());
    if (rc != 0)
      throw std::runtime_error("cannot write " + png.string() + ": gnuplot failed (status " +
                               std::to_string(rc) + "; is gnuplot installed?)");
  });
}

}  // namespace brdfkit::tools
