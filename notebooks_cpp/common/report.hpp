// The notebooks' shared machinery: a Markdown report with tables, and plots drawn by gnuplot
// through tools::write_plot (the CLI's fit figures use the same). Every plot keeps its .gp
// script, its data inline, so it can be redrawn or inspected without rerunning the notebook.
#pragma once

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "brdfkit/tools/plot.hpp"
#include "paths.hpp"

namespace brdfkit::notebook {

inline std::string num(double v, int significant = 4) {
  std::ostringstream s;
  s.precision(significant);
  s << v;
  return s.str();
}

/// `git rev-parse --short HEAD` of the source tree, "+ uncommitted changes" when it is dirty.
inline std::string source_commit() {
  const std::string dir = std::filesystem::path(BRDFKIT_DATA_DIR).parent_path().string();
  auto run = [](const std::string& cmd) {
    std::string out;
    if (FILE* p = popen(cmd.c_str(), "r")) {
      char buf[256];
      while (std::fgets(buf, sizeof buf, p)) out += buf;
      pclose(p);
    }
    while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
    return out;
  };
  std::string c = run("git -C '" + dir + "' rev-parse --short HEAD 2>/dev/null");
  if (c.empty()) return "unknown (not a git checkout)";
  // the reports themselves change while the notebooks run: they do not count as changes
  if (!run("git -C '" + dir +
           "' status --porcelain --untracked-files=no -- . "
           "':(exclude,glob)notebooks_cpp/*/report/**' 2>/dev/null")
           .empty())
    c += " + uncommitted changes";
  return c;
}

class Report {
 public:
  static constexpr int kWidth = 900, kHeight = 560;  ///< a plot's size in pixels

  /// out_dir receives report.md, *.png, *.gp.
  Report(std::filesystem::path out_dir, std::string title) : dir_(std::move(out_dir)) {
    std::filesystem::create_directories(dir_);
    md_ << "# " << title << "\n\n";
  }

  std::ostringstream& md() { return md_; }
  const std::filesystem::path& dir() const { return dir_; }

  void table(const std::vector<std::string>& header,
             const std::vector<std::vector<std::string>>& rows) {
    md_ << "|";
    for (const auto& h : header) md_ << " " << h << " |";
    md_ << "\n|";
    for (std::size_t i = 0; i < header.size(); ++i) md_ << " --- |";
    md_ << "\n";
    for (const auto& r : rows) {
      md_ << "|";
      for (const auto& c : r) md_ << " " << c << " |";
      md_ << "\n";
    }
    md_ << "\n";
  }

  /// One data series: x, y columns (more columns allowed, for error bars).
  struct Series {
    explicit Series(std::string t, std::string st = "linespoints", std::string cols = "1:2")
        : title(std::move(t)), style(std::move(st)), using_cols(std::move(cols)) {}
    std::string title;
    std::vector<std::vector<double>> rows;
    std::string style;
    std::string using_cols;
  };

  /// Draws name.png through tools::write_plot (gnuplot, the plotting `brdfkit fit` draws its
  /// figures with), keeps the script with its data inline as name.gp (`gnuplot name.gp` in the
  /// report's folder redraws it), and links the image in the report.
  void plot(const std::string& name, const std::string& caption, const std::vector<Series>& series,
            const std::string& xlabel, const std::string& ylabel, const std::string& extra = "") {
    // ticks as %g (gnuplot's log-axis default printed "1000.0000000"); `extra` may set its own
    tools::PlotPanel panel{
        "", xlabel, ylabel, "set key outside right\nset format x '%g'\nset format y '%g'\n" + extra,
        {}, false};
    for (const Series& s : series) panel.series.push_back({s.title, s.style, s.using_cols, s.rows});
    {
      std::ofstream g(dir_ / (name + ".gp"));
      g << tools::plot_script({panel}, name + ".png", kWidth, kHeight);
      if (!g) throw std::runtime_error("cannot write " + (dir_ / (name + ".gp")).string());
    }
    tools::write_plot({panel}, dir_ / (name + ".png"), kWidth, kHeight);
    md_ << "![" << caption << "](" << name << ".png)\n\n*" << caption << "* (script and data: `"
        << name << ".gp`)\n\n";
  }

  /// Writes report.md, stamped with the commit of the source tree it was made from (and
  /// whether that tree had uncommitted changes).
  void write() {
    std::ofstream out(dir_ / "report.md");
    out << md_.str() << "\n---\nMade from commit " << source_commit() << ".\n";
    std::printf("wrote %s\n", (dir_ / "report.md").c_str());
  }

 private:
  std::filesystem::path dir_;
  std::ostringstream md_;
};

/// Best-of-k wall time of fn, in seconds.
template <class F>
double best_time(F&& fn, int k = 5) {
  double best = 1e300;
  for (int i = 0; i < k; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    fn();
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

/// The output directory: argv[1] if given, else the notebook's own report/ folder.
inline std::filesystem::path output_dir(int argc, char** argv, const char* default_dir) {
  return argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::path(default_dir);
}

}  // namespace brdfkit::notebook
