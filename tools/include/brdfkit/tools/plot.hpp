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

/// Whether a gnuplot executable runs here.
bool have_gnuplot();

}  // namespace brdfkit::tools
