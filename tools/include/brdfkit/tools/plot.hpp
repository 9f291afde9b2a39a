// Figures through gnuplot (the plotting the notebooks use), for the CLI: one self-contained
// script, the data inline as datablocks, written to a PNG atomically (core::write_atomically,
// so an OutputTransaction commits or discards it with the run's other outputs).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace brdfkit::tools {

struct PlotSeries {
  std::string title;
  std::string style = "points pt 7 ps 0.4";  ///< gnuplot's "with" clause
  std::string columns = "1:2";               ///< gnuplot's "using" clause
  std::vector<std::vector<double>> rows;
};

/// One panel: its series, axis labels and any gnuplot settings (`extra`, e.g. "set logscale xy").
/// splot = true draws the series with splot (a heat map: `set view map`, style "image").
struct PlotPanel {
  std::string title, xlabel, ylabel, extra;
  std::vector<PlotSeries> series;
  bool splot = false;
};

/// The gnuplot script that draws the panels side by side into `png` (PNG, width x height).
std::string plot_script(const std::vector<PlotPanel>& panels, const std::filesystem::path& png,
                        int width, int height);

/// Runs the script through gnuplot into `png`, atomically. Throws std::runtime_error naming the
/// file when gnuplot fails or is missing.
void write_plot(const std::vector<PlotPanel>& panels, const std::filesystem::path& png,
                int width = 900, int height = 560);

/// One figure of write_plots().
struct Figure {
  std::vector<PlotPanel> panels;
  std::filesystem::path png;
  int width = 900, height = 560;
};
/// write_plot() for each figure, their gnuplot processes running at the same time (a figure
/// takes gnuplot 0.25 s; a fit writes two). All are written or, on any failure, none (the
/// first failure is thrown once every process has ended).
void write_plots(const std::vector<Figure>& figures);

/// Whether an executable named gnuplot is on the PATH (looked up, not run).
bool have_gnuplot();

}  // namespace brdfkit::tools
