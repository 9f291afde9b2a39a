#include "brdfkit/tools/plot.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "brdfkit/core/io.hpp"

namespace brdfkit::tools {
namespace {

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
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
    << "set output " << quoted(png.string()) << "\n";
  if (panels.size() > 1) g << "set multiplot layout 1," << panels.size() << "\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const PlotPanel& pn = panels[p];
    g << "reset\nset grid\nset key top left\n"
      << "set title " << quoted(pn.title) << "\nset xlabel " << quoted(pn.xlabel) << "\nset ylabel "
      << quoted(pn.ylabel) << "\n"
      << pn.extra << "\n"
      << (pn.splot ? "splot " : "plot ");
    for (std::size_t s = 0; s < pn.series.size(); ++s)
      g << (s ? ", " : "") << "$d" << p << "_" << s << " using " << pn.series[s].columns << " with "
        << pn.series[s].style << " title " << quoted(pn.series[s].title);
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
    const std::string script = plot_script(panels, tmp, width, height);
    // gnuplot says nothing on our stdout (a --json run prints the material there)
    FILE* gp = ::popen("gnuplot > /dev/null 2>&1", "w");
    if (!gp) throw std::runtime_error("cannot write " + png.string() + ": cannot run gnuplot");
    const bool wrote = std::fwrite(script.data(), 1, script.size(), gp) == script.size();
    const int rc = ::pclose(gp);
    if (!wrote || rc != 0)
      throw std::runtime_error("cannot write " + png.string() + ": gnuplot failed (exit " +
                               std::to_string(rc) + "; is gnuplot installed?)");
  });
}

}  // namespace brdfkit::tools
